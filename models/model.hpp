#pragma once
// The robot model (immutable, shareable across threads) and its scratch data (one per
// thread), after Pinocchio: algorithms are free functions f(model, data, ...).
// Simbody stays behind Impl so that no public header includes it.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "models/kinematics.hpp"
#include "models/robot_description.hpp"

namespace trotlab {

class Model {
 public:
  /// Loads a shipped model by name ("hyq", "hyqreal") or a URDF by path (InputError if bad).
  static std::shared_ptr<const Model> load(const std::string& name_or_path);
  explicit Model(RobotDescription desc);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const RobotDescription& description() const { return desc_; }
  const std::string& name() const { return desc_.name; }
  double getTotalMass() const { return total_mass_; }
  double getLegMass(int leg) const { return desc_.legMass(leg); }
  double getLegsMass() const;
  const LegKinematics& legKinematics(int leg) const { return legs_[leg]; }
  /// Nominal standing joint angles, 12 in trotlab order [rad].
  Vec12 getNominalJointAngles() const;
  /// Trunk-origin height above flat ground when standing in the nominal pose, level [m].
  double getNominalTrunkHeight() const { return nominal_height_; }
  /// Nominal foot centre positions in the trunk frame B (nominal pose) [m].
  const std::array<Vec3, kNumLegs>& getNominalFootPositions() const { return p_BF_nominal_; }
  /// Half the distance between front and hind hip joints along x [m].
  double getHalfTrunkLength() const;
  /// "LF_HAA", ... (12, trotlab order).
  std::vector<std::string> jointLabels() const;
  /// Joint names as in the URDF (12, trotlab order).
  std::vector<std::string> urdfJointNames() const;
  Vec12 getJointLowerLimits() const;
  Vec12 getJointUpperLimits() const;
  Vec12 getJointEffortLimits() const;

  struct Impl;  ///< Simbody system and indices (models/multibody.hpp)
  const Impl& impl() const { return *impl_; }
  /// A number no other Model of this process has had: a key for results memoised per model.
  std::uint64_t getInstanceId() const { return instance_id_; }

 private:
  std::uint64_t instance_id_ = 0;
  RobotDescription desc_;
  std::array<LegKinematics, kNumLegs> legs_;
  std::array<Vec3, kNumLegs> p_BF_nominal_;
  double total_mass_ = 0.0;
  double nominal_height_ = 0.0;
  std::unique_ptr<Impl> impl_;
};

/// Sum of the reference counts of the Model's Simbody body handles. They are not atomic,
/// so nothing that worker threads run may copy them: the sum then never changes (tested
/// under concurrent use).
int findBodyHandleCount(const Model& model);

/// Floating-base state. Speeds in Simbody's Free-mobilizer order: u = [w_WB_W; v_WBo_W; qd]
/// (angular velocity of the trunk, then linear velocity of the trunk origin, both in World
/// axes), then the 12 joint speeds in trotlab order.
struct RobotState {
  Vec3 p_WB = Vec3::Zero();         ///< trunk origin in World [m]
  Quat quat_WB = Quat::Identity();  ///< trunk orientation (unit)
  Vec12 q = Vec12::Zero();          ///< joint angles [rad]
  Vec18 u = Vec18::Zero();          ///< generalised speeds [rad/s, m/s]
};

/// Per-body kinematics in World, for checks that need them body by body.
struct BodyKinematics {
  std::string name;
  double mass = 0.0;
  Vec3 p_WBcm = Vec3::Zero();   ///< CoM position [m]
  Vec3 v_WBcm = Vec3::Zero();   ///< CoM velocity [m/s]
  Vec3 w_WB = Vec3::Zero();     ///< angular velocity [rad/s]
  Mat3 I_Bcm_W = Mat3::Zero();  ///< inertia about the CoM in World axes [kg m^2]
};

/// One body's motion in World at the state set (setState): its frame, CoM and velocities.
struct BodyState {
  Mat3 R_WL = Mat3::Identity();   ///< body frame L in World
  Vec3 p_WL = Vec3::Zero();       ///< body frame origin (a link's: its joint's origin) [m]
  Vec3 v_WL = Vec3::Zero();       ///< velocity of that origin [m/s]
  Vec3 w_WL = Vec3::Zero();       ///< angular velocity [rad/s]
  Vec3 axis_W = Vec3::Zero();     ///< a link's joint axis in World (unit; the trunk: zero)
  double mass = 0.0;              ///< [kg]
  Vec3 p_WLcm = Vec3::Zero();     ///< CoM [m]
  Vec3 v_WLcm = Vec3::Zero();     ///< CoM velocity [m/s]
  Mat3 I_Lcm_W = Mat3::Zero();    ///< inertia about the CoM in World axes [kg m^2]
};

/// Index of leg `leg`'s k-th link (0 HAA child ... 2 KFE child) in Data::bodies.
constexpr int linkIndex(int leg, int k) { return 1 + kJointsPerLeg * leg + k; }

/// Scratch data for one thread. Results of the calc* functions are stored here.
class Data {
 public:
  explicit Data(const Model& model);
  ~Data();
  Data(const Data&) = delete;
  Data& operator=(const Data&) = delete;

  Mat18 M = Mat18::Zero();          ///< joint-space inertia matrix (2.3)
  Vec18 h = Vec18::Zero();          ///< Coriolis, centrifugal and gravity: tau = M udot + h
  Mat12x18 J_c = Mat12x18::Zero();  ///< stacked foot-centre Jacobians, v_WF = J_c u
  Vec12 Jdot_u = Vec12::Zero();     ///< Jdot_c u: a_WF = J_c udot + Jdot_u
  std::array<Vec3, kNumLegs> p_WF;  ///< foot centres in World [m]
  Vec3 p_WC = Vec3::Zero();         ///< robot CoM in World [m]
  Vec3 v_WC = Vec3::Zero();         ///< robot CoM velocity in World [m/s]
  Vec3 p_WB = Vec3::Zero();         ///< trunk origin in World [m]
  RobotState x;                     ///< the state set
  std::array<BodyState, kNumBodies> bodies;  ///< trunk, then links in trotlab joint order

  /// The Simbody State, realised on demand by the Simbody-backed queries (which may do so
  /// through a const Data: like every Data, one per thread).
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Sets the state and computes every body's motion (data.bodies: forward kinematics),
/// p_WC, v_WC and p_WB (models/forward_kinematics.cpp). InputError if the quaternion is not
/// unit (|norm - 1| > 1e-6) or a value is not finite.
void setState(const Model& model, Data& data, const RobotState& x);
/// data.M, 18x18, by the composite-rigid-body algorithm (models/crba.cpp). After setState.
void calcMassMatrix(const Model& model, Data& data);
/// data.h = C(q, u) u + g(q): tau = M udot + h, by recursive Newton-Euler at udot = 0
/// (models/rnea.cpp). After setState.
void calcBiasForces(const Model& model, Data& data);
/// data.p_WF, data.J_c and data.Jdot_u for the four foot centres (analytic; equal to
/// Simbody's station Jacobian and its bias, see tests).
void calcFootKinematics(const Model& model, Data& data);
/// M, h and the foot kinematics at the state already set.
void calcDynamics(const Model& model, Data& data);

/// Partitions of (2.3)/(5.24), from data.M and data.h (rows/cols 0-5 base, 6-17 joints).
inline auto M_u(const Data& d) { return d.M.topLeftCorner<6, 6>(); }
inline auto M_ua(const Data& d) { return d.M.topRightCorner<6, 12>(); }
inline auto M_au(const Data& d) { return d.M.bottomLeftCorner<12, 6>(); }
inline auto M_a(const Data& d) { return d.M.bottomRightCorner<12, 12>(); }
inline auto h_u(const Data& d) { return d.h.head<6>(); }
inline auto h_a(const Data& d) { return d.h.tail<12>(); }

/// (5.25)/(5.26) w_l = M_ua qdd, as a wrench [force; moment] in World axes about the robot
/// CoM (the point and axes of w_MPC in (5.23)). Uses data.M (calcMassMatrix first).
/// The base rows of M_ua qdd are [moment about the trunk origin; force]; the moment
/// is shifted to the CoM: n_C = n_B - (p_WC - p_WB) x f.
Wrench calcLegInertiaWrench(const Model& model, const Data& data, const Vec12& qdd);

/// Kinetic energy from Simbody's own tree (0.5 u^T M u) [J]: a reference for the tests.
double calcKineticEnergy(const Model& model, const Data& data);
/// Per-body mass, CoM and velocities in World, at the state set (from data.bodies).
std::vector<BodyKinematics> calcBodyKinematics(const Model& model, const Data& data);
/// Forward dynamics with no contact: udot for joint torques tau (gravity as in the model,
/// `gravity` false switches it off) — used by tests and the kinematic studies.
Vec18 calcForwardDynamics(const Model& model, Data& data, const Vec12& tau, bool gravity = true);

}  // namespace trotlab
