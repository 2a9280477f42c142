#pragma once
// Whole-body control: one QP per control tick over the generalised accelerations udot (18)
// and the stance feet's contact forces F, with the joint torques tau = M_a udot + h_a -
// J_c,a^T F eliminated through the actuated rows of the full dynamics
//   M udot + h = S^T tau + J_c^T F.
// Two priority levels.
//   1. Constraints: the floating-base rows of the dynamics; no acceleration of the stance
//      feet (J_c udot + Jdot_c u = 0); the swing legs' joint accelerations
//      qdd = qdd_ref = qdd_d + w^2 e + 2 zeta w e_dot (the IK's references, the swing PD
//      gains of legs.*); friction pyramids and normal-force bounds (the mapper's); torque
//      limits (mapper.torque_limit of the joints' effort limits).
//   2. Weighted tasks in the remaining freedom (the stance forces and the trunk's motion):
//      the trunk's acceleration, the one the desired wrench w_d would give the MPC's single
//      rigid body, for the trunk point at the robot's CoM, its error weighted as a wrench
//      error (force rows m (a - a_d), moment rows I_W (wdot - wdot_d); wbc.weight_force and
//      wbc.weight_moment: the moment rows weigh less than in the torque mapper, whose
//      diagonal support cannot make every moment anyway); regularisation: the mapper's K
//      on F, small weights on tau and udot.
// Where level 1 cannot hold (a leg at its torque limits), the swing accelerations become a
// weighted task (wbc.weight_swing on M_leg (qdd - qdd_ref)) for that tick, and if that is
// still infeasible the torque limits are dropped for the tick.
// The swing legs are the first level because a weighted trade lets the QP steer the trunk
// with the legs' reaction and leaves the swing feet scuffing the ground after a push.
// The WBC sees the legs' inertia: it needs no leg-inertia compensation (5.26)-(5.27).
#include <memory>

#include "control/distribution/mapper_distribution.hpp"
#include "control/distribution/torque_mapper.hpp"
#include "control/distribution/wrench_distribution.hpp"
#include "control/leg_settings.hpp"
#include "core/settings.hpp"
#include "qp/qp.hpp"

namespace trotlab {

struct WbcSettings {
  double weight_force = 1.0;   ///< [1/N^2] on the trunk task's force rows m (a - a_d)
  double weight_moment = 5.0;  ///< [1/(N m)^2] on its moment rows I_W (wdot - wdot_d)
  double weight_swing = 100.0;      ///< [1/(N m)^2] on M_leg (qdd - qdd_ref) of swing legs
                                    ///< when their accelerations cannot be constraints
  double weight_torque = 1e-6;      ///< [1/(N m)^2] on every joint torque
  double weight_acceleration = 1e-6;  ///< [s^4] on every generalised acceleration
  template <class V>
  void visit(V& v) {
    v.field("weight_force", weight_force, "1/N^2", Range::closed(0, 1e6),
            "trunk task: weight on the force rows m (a - a_d), a_d = w_d.force / m + g");
    v.field("weight_moment", weight_moment, "1/(N*m)^2", Range::closed(0, 1e6),
            "trunk task: weight on the moment rows I_W (wdot - wdot_d)");
    v.field("weight_swing", weight_swing, "1/(N*m)^2", Range::closed(0, 1e6),
            "swing legs, on a tick where their accelerations cannot be constraints (torque "
            "limits): weight on M_leg (qdd - qdd_ref), qdd_ref the IK's qdd_d plus the swing PD "
            "of legs.swing_frequency and legs.swing_damping_ratio");
    v.field("weight_torque", weight_torque, "1/(N*m)^2", Range::closed(0, 1e3),
            "regularisation: weight on every joint torque");
    v.field("weight_acceleration", weight_acceleration, "s^4", Range::openLow(0, 1e3),
            "regularisation: weight on every generalised acceleration (> 0: keeps the QP "
            "strictly convex)");
  }
};

/// One WBC solution.
struct WbcSolution {
  QpStatus status = QpStatus::Solved;
  bool swing_hard = true;      ///< swing accelerations as constraints (false: weighted)
  bool torque_limited = true;  ///< solved with the torque limits (false: none set, or
                               ///< dropped this tick)
  Vec18 udot = Vec18::Zero();  ///< [rad/s^2, m/s^2]
  Vec12 tau = Vec12::Zero();   ///< [N m]
  std::array<Vec3, kNumLegs> F;  ///< contact forces on the feet, World [N] (zero in swing)
  int iterations = 0;
};

class WholeBodyController final : public WrenchDistribution {
 public:
  /// mass [kg] and I_B (centroidal inertia in the trunk frame [kg m^2]): the single rigid
  /// body that turns the desired wrench into the trunk's desired acceleration.
  WholeBodyController(std::shared_ptr<const Model> model, const TorqueMapperSettings& mapper,
                      const LegGainSettings& legs, const WbcSettings& wbc, double mass,
                      const Mat3& I_B);
  /// Fills out.tau, out.F_d = out.F_c (the WBC's forces) and out.mapper_status; if no
  /// solution exists even without torque limits, the torque mapper's distribution, with
  /// out.mapper_status the WBC's failure (a rollout counts it in mapper_failures).
  void calcTorques(const DistributionInput& d, ControllerOutput& out) override;
  /// The QP of one tick: variables [udot (18); F of the stance feet, leg order].
  QpProblem buildQp(const DistributionInput& d, bool torque_limits, bool swing_hard) const;
  WbcSolution solve(const DistributionInput& d) const;

 private:
  std::shared_ptr<const Model> model_;
  TorqueMapperSettings mapper_;
  LegGainSettings legs_;
  WbcSettings wbc_;
  double mass_;
  Mat3 I_B_;
  Vec12 tau_max_;
  MapperDistribution fallback_;
};

}  // namespace trotlab
