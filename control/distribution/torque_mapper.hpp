#pragma once
// Torque mapper (5.1)-(5.3): ground reaction forces of the stance feet that best produce a
// desired trunk wrench, within friction pyramids and normal-force bounds, mapped to torques.
#include <array>

#include "core/settings.hpp"
#include "core/types.hpp"
#include "qp/qp.hpp"

namespace trotlab {

struct TorqueMapperSettings {
  double friction = 0.55;      ///< mu of the pyramid (5.2) [-]: its corners, at mu sqrt(2) =
                               ///< 0.78, stay inside the plant's cone (mu 0.8)
  double f_min = kAuto;        ///< F_min [N], lower bound of a stance foot's normal force
  double f_max = kAuto;        ///< F_max [N] (auto: scaled with the robot's weight)
  double weight_force = 1.0;   ///< L on the force rows [1/N^2]
  double weight_moment = 20.0;  ///< L on the moment rows [1/(N m)^2]
  double regularization = 1e-6;  ///< K on the forces [1/N^2]
  double torque_limit = 0.95;  ///< [-] share of each joint's effort limit the stance torques
                               ///< of (5.3) may use (0 = no actuator limits in the QP)
  template <class V>
  void visit(V& v) {
    v.field("friction", friction, "-", Range::openLow(0.0, 3.0),
            "friction coefficient mu of the pyramid (the mapper's and the MPC's)");
    v.field("f_min", f_min, "N", Range::closed(0.0, 1e4).orAuto(),
            "minimum normal force of a stance foot (mapper and MPC); "
            "auto: scaled with the robot (robot check prints the value and its law)");
    v.field("f_max", f_max, "N", Range::openLow(0.0, 1e5).orAuto(),
            "maximum normal force of a stance foot (mapper and MPC); "
            "auto: scaled with the robot (robot check prints the value and its law)");
    v.field("weight_force", weight_force, "1/N^2", Range::closed(0.0, 1e6), "L (force rows)");
    v.field("weight_moment", weight_moment, "1/(N*m)^2", Range::closed(0.0, 1e6),
            "L (moment rows)");
    v.field("regularization", regularization, "1/N^2", Range::openLow(0.0, 1e3), "K");
    v.field("torque_limit", torque_limit, "-", Range::closed(0.0, 1.0),
            "share of the joints' effort limits the stance torques may use (0 = unlimited)");
  }
};

struct TorqueMapperResult {
  std::array<Vec3, kNumLegs> F;  ///< GRF on each foot, World axes [N] (zero if swinging)
  Wrench achieved;               ///< B F [N, N m] about the CoM
  QpStatus status = QpStatus::Solved;
};

/// Actuator limits of the stance legs: the joint torques tau_i = -J_i^T F_i + bias_i of
/// (5.3) (J_i the leg's 3x3 block of J_c, bias_i the other torque terms such as h_a) must
/// stay within +-tau_max_i.
struct ActuatorLimits {
  std::array<Mat3, kNumLegs> J;         ///< foot Jacobian blocks (World, w.r.t. the leg's q)
  std::array<Vec3, kNumLegs> bias;      ///< [N m]
  std::array<Vec3, kNumLegs> tau_max;   ///< [N m] > 0
};

/// Solves (5.2): min |B F - w_d|_L^2 + |F|_K^2 s.t. |F_x|, |F_y| <= mu F_z,
/// F_min <= F_z <= F_max for the feet with stance[i]; world-z normals (flat ground) or the
/// given terrain normals. p_WF: foot positions, p_WC: CoM, w_d about the CoM in World.
/// With `limits`, also |-J_i^T F_i + bias_i| <= tau_max_i per joint.
TorqueMapperResult solveTorqueMapper(const TorqueMapperSettings& s, const Wrench& w_d,
                                     const std::array<Vec3, kNumLegs>& p_WF, const Vec3& p_WC,
                                     const std::array<bool, kNumLegs>& stance,
                                     const std::array<Vec3, kNumLegs>& normals,
                                     const ActuatorLimits* limits = nullptr);

/// Writes one stance foot's friction pyramid and normal-force bounds of (5.2) on its force
/// F, the columns [col, col + 3) of A, as the 6 rows A x >= b from `row` on (A zero there
/// already); returns the next row.
int addContactForceRows(const TorqueMapperSettings& s, const Vec3& normal, int col, int row,
                        Eigen::MatrixXd& A, Eigen::VectorXd& b);

/// Builds the QP of (5.2) (for tests and export); variables are the stance feet's forces.
QpProblem buildTorqueMapperQp(const TorqueMapperSettings& s, const Wrench& w_d,
                              const std::array<Vec3, kNumLegs>& p_WF, const Vec3& p_WC,
                              const std::array<bool, kNumLegs>& stance,
                              const std::array<Vec3, kNumLegs>& normals,
                              const ActuatorLimits* limits = nullptr);

}  // namespace trotlab
