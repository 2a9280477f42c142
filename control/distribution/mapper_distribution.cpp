#include "control/distribution/mapper_distribution.hpp"

namespace trotlab {

MapperDistribution::MapperDistribution(std::shared_ptr<const Model> model,
                                       const TorqueMapperSettings& mapper,
                                       const LegGainSettings& legs)
    : model_(std::move(model)), mapper_(mapper), legs_(legs) {}

void MapperDistribution::calcTorques(const DistributionInput& d, ControllerOutput& out) {
  const Model& model = *model_;
  const Data& data = *d.data;
  const ControllerInput& in = *d.in;
  // Torque mapper (5.2) on the stance feet, within the actuators' limits if it can be.
  ActuatorLimits limits;
  const bool limited = mapper_.torque_limit > 0.0;
  if (limited) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int c = 6 + 3 * leg;
      limits.J[leg] = data.J_c.block<3, 3>(3 * leg, c);
      Vec3 bias = data.h.segment<3>(c);
      if (d.leg_impedance) {
        bias += legs_.stance_kp * (d.q_d.segment<3>(3 * leg) - in.x.q.segment<3>(3 * leg)) +
                legs_.stance_kd * (d.qd_d.segment<3>(3 * leg) - in.x.u.segment<3>(c));
      }
      limits.bias[leg] = bias;
      for (int j = 0; j < 3; ++j) {
        limits.tau_max[leg][j] = mapper_.torque_limit * model.description().legs[leg].joints[j].effort;
      }
    }
  }
  TorqueMapperResult tm = solveTorqueMapper(mapper_, d.w_d, d.p_contact, data.p_WC, d.stance,
                                            d.normals, limited ? &limits : nullptr);
  if (tm.status != QpStatus::Solved && limited) {
    // Limits and the friction cone cannot all hold: the unlimited distribution (clipped).
    tm = solveTorqueMapper(mapper_, d.w_d, d.p_contact, data.p_WC, d.stance, d.normals);
  }
  out.mapper_status = tm.status;
  out.F_d = tm.F;

  // Leg control.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int c = 6 + 3 * leg;
    const Vec3 q = in.x.q.segment<3>(3 * leg);
    const Vec3 qd = in.x.u.segment<3>(c);
    const Vec3 e = d.q_d.segment<3>(3 * leg) - q;
    const Vec3 ed = d.qd_d.segment<3>(3 * leg) - qd;
    Vec3 tau = Vec3::Zero();
    out.F_c[leg] = Vec3::Zero();
    if (d.stance[leg]) {
      const Mat3 J = data.J_c.block<3, 3>(3 * leg, c);
      tau = -J.transpose() * out.F_d[leg];  // (5.3)
      out.F_c[leg] = out.F_d[leg];
      if (d.leg_impedance) {
        const Vec3 tau_li = legs_.stance_kp * e + legs_.stance_kd * ed;
        tau += tau_li;
        const Vec3 F_li = J.transpose().fullPivLu().solve(-tau_li);
        if (F_li.allFinite()) out.F_c[leg] += F_li;
      }
    } else {
      // Swing: joint PD shaped by the leg's own inertia (so that one natural frequency suits
      // light and heavy joints at the control tick's hold), plus the inertial feed-forward.
      const double wn = legs_.swing_frequency, zeta = legs_.swing_damping_ratio;
      tau = data.M.block<3, 3>(c, c) *
            (d.qdd_d.segment<3>(3 * leg) + wn * wn * e + 2.0 * zeta * wn * ed);
    }
    // The legs' own gravity and velocity terms h_a: (5.3) maps the GRFs through massless
    // legs, so every configuration adds them (the MPC's g state and GC hold the trunk).
    tau += data.h.segment<3>(c);
    out.tau.segment<3>(3 * leg) = tau;
  }
}

}  // namespace trotlab
