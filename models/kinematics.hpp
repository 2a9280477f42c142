#pragma once
// Leg kinematics in the trunk frame B, computed from the description alone (no Simbody):
// forward kinematics, the 3x3 foot Jacobian and its time derivative, and bounded inverse
// kinematics (Ceres, box constraints = URDF joint limits).
#include <string>

#include "core/settings.hpp"
#include "models/robot_description.hpp"

namespace trotlab {

/// A leg's chain at joint angles q in the trunk frame B: the joint origins and axes, each
/// link's rotation (link k: after joint k) and the foot centre. Computed in one pass
/// (LegKinematics::calcLegFrames); the queries that take it need no trigonometry.
struct LegFrames {
  std::array<Vec3, 3> o_B{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<Vec3, 3> a_B{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<Mat3, 3> R_BL{Mat3::Identity(), Mat3::Identity(), Mat3::Identity()};
  Vec3 p_BF = Vec3::Zero();
};

class LegKinematics {
 public:
  LegKinematics() = default;
  explicit LegKinematics(const LegDesc& leg);

  /// p_BF: foot centre F in the trunk frame B at joint angles q (HAA, HFE, KFE) [m].
  Vec3 calcFootPosition(const Vec3& q) const;
  /// J = d p_BF / dq (3x3).
  Mat3 calcFootJacobian(const Vec3& q) const;
  /// Jdot(q, qd) * qd: the velocity-product part of the foot acceleration [m/s^2].
  Vec3 calcFootBiasAcceleration(const Vec3& q, const Vec3& qd) const;
  /// The leg's first mass moment in B, sum_k m_k p_Bk(q) over its three links (p_Bk: link
  /// k's CoM) [kg m], and its Jacobian d/dq [kg m/rad].
  void calcMassMoment(const Vec3& q, Vec3& moment, Mat3& jacobian) const;
  /// The chain at q (joint origins and axes in B, link rotations, foot centre), and the
  /// queries above from it.
  LegFrames calcLegFrames(const Vec3& q) const;
  Mat3 calcFootJacobian(const LegFrames& f) const;
  Vec3 calcFootBiasAcceleration(const LegFrames& f, const Vec3& qd) const;
  void calcMassMoment(const LegFrames& f, Vec3& moment, Mat3& jacobian) const;

  const Vec3& lower() const { return lower_; }
  const Vec3& upper() const { return upper_; }
  /// HAA joint position in B.
  Vec3 getHipPosition() const { return X_PJ_[0].translation(); }
  /// Joint k's rotation in its parent at angle q, R_PJ Rot(a, q) = R_PJ + sin q R_PJ [a]x +
  /// (1 - cos q) R_PJ [a]x^2 (Rodrigues), from the three constant terms below.
  Mat3 calcJointRotation(int k, double q) const;
  /// Joint k's origin in its parent's frame [m] and its axis there (unit).
  const Vec3& getJointOrigin(int k) const { return p_PJ_[k]; }
  const Vec3& getJointAxisInParent(int k) const { return a_P_[k]; }

 private:
  std::array<Eigen::Isometry3d, 3> X_PJ_;
  std::array<Mat3, 3> R_PJ_;  ///< X_PJ_ split into rotation and translation
  std::array<Mat3, 3> R_PJ_K_, R_PJ_K2_;  ///< R_PJ [a]x and R_PJ [a]x^2
  std::array<Vec3, 3> a_P_;  ///< the joint axes in their parents, R_PJ a
  std::array<double, 3> mass_{};  ///< link masses [kg] and CoMs in the link frames [m]
  std::array<Vec3, 3> com_;
  std::array<Vec3, 3> p_PJ_;
  std::array<Vec3, 3> axis_;
  Vec3 p_LF_ = Vec3::Zero();
  Vec3 lower_ = Vec3::Zero(), upper_ = Vec3::Zero();
};

/// Settings of the inverse kinematics solver.
struct IkSettings {
  double tolerance = 1e-7;  ///< [m] a solution must put the foot this close to the target
  int max_iterations = 50;  ///< [-] Levenberg-Marquardt iterations per seed
  template <class V>
  void visit(V& v) {
    v.field("tolerance", tolerance, "m", Range::open(0.0, 0.01), "foot position tolerance");
    v.field("max_iterations", max_iterations, "-", Range::closed(1, 1000), "LM iterations");
  }
};

struct IkResult {
  Vec3 q = Vec3::Zero();
  double error = 0.0;  ///< |FK(q) - target| [m]
  bool success = false;
  Mat3 J = Mat3::Zero();  ///< the foot Jacobian at q (computed with the error)
  LegFrames frames;       ///< the chain at q
};

/// Bounded IK: argmin |FK(q) - p_BF|^2 s.t. lower <= q <= upper. A few projected Newton
/// steps from q_seed first (warm starts converge in 1-3); failing that, Ceres' bounded
/// Levenberg-Marquardt from q_seed, then from the nominal pose and the joint-range centre.
IkResult solveLegIk(const LegKinematics& kin, const Vec3& p_BF, const Vec3& q_seed,
                    const Vec3& q_nominal, const IkSettings& settings = {});

}  // namespace trotlab
