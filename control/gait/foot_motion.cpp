#include "control/gait/foot_motion.hpp"

#include <algorithm>

namespace trotlab {

std::array<FootReference, kNumLegs> calcNominalFootReferences(const Model& model,
                                                              const GaitSchedule& gait,
                                                              double step_height, bool walking,
                                                              double t, const Vec3& v_cmd_H) {
  std::array<FootReference, kNumLegs> refs;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3& p_nom = model.getNominalFootPositions()[leg];
    if (walking) {
      refs[leg] = calcFootReference(gait, step_height, leg, t, p_nom, v_cmd_H);
    } else {
      refs[leg] = FootReference{};
      refs[leg].p = p_nom;
    }
  }
  return refs;
}

FootMotion::FootMotion(std::shared_ptr<const Model> model, const IkSettings& ik,
                       double probe_speed, double probe_depth)
    : model_(std::move(model)), ik_(ik), probe_speed_(probe_speed), probe_depth_(probe_depth) {}

void FootMotion::reset(const Data& data) {
  q_ref_prev_ = model_->getNominalJointAngles();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    stance_W_[leg] = data.p_WF[leg];
    was_stance_[leg] = false;
  }
}

void FootMotion::calcJointReferences(const ControllerInput& in, const GaitSchedule& gait,
                                     const std::array<FootReference, kNumLegs>& nominal,
                                     const std::array<FootPlan, kNumLegs>& plans,
                                     const std::array<bool, kNumLegs>& stance, bool world_swing,
                                     const Mat3& R_WB, const Mat3& R_HB, const Data& data,
                                     ControllerOutput& out) {
  const Model& model = *model_;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const FootPlan& a = plans[leg];
    FootReference ref;
    if (world_swing && in.walking) {
      ref = calcWorldFootReference(in, leg, nominal[leg].phase, a, gait.getSwingDuration(),
                                   stance[leg], R_WB, data.p_WF[leg]);
    } else {
      ref = offsetFootReference(nominal[leg], gait.getSwingDuration(), a.from,
                                a.swing ? a.to : a.stance);
      ref.p = R_HB.transpose() * ref.p;  // trunk roll/pitch rates are neglected here
      ref.v = R_HB.transpose() * ref.v;
      ref.a = R_HB.transpose() * ref.a;
    }
    // Out of reach (or singular): the closest reachable pose, at rest.
    JointReference jr;
    tryCalcJointReference(model.legKinematics(leg), leg, ref, q_ref_prev_.segment<3>(3 * leg),
                          model.getNominalJointAngles().segment<3>(3 * leg), ik_, jr);
    out.q_d.segment<3>(3 * leg) = jr.q;
    out.qd_d.segment<3>(3 * leg) = jr.qd;
    out.qdd_d.segment<3>(3 * leg) = jr.qdd;
  }
  q_ref_prev_ = out.q_d;
}

FootReference FootMotion::calcWorldFootReference(const ControllerInput& in, int leg,
                                                 const LegPhase& phase, const FootPlan& plan,
                                                 double swing_duration, bool stance,
                                                 const Mat3& R_WB, const Vec3& p_WF) {
  const double r_foot = model_->description().legs[leg].foot_radius;
  // Foot centre reference in World.
  FootReference w;
  if (stance) {
    if (!was_stance_[leg]) stance_W_[leg] = p_WF;  // touchdown: hold this point
    w.p = stance_W_[leg];
  } else if (phase.swing) {
    w = calcSwingPath(plan.liftoff_W + r_foot * Vec3::UnitZ(),
                      plan.target_W + r_foot * Vec3::UnitZ(), plan.apex, phase.progress,
                      swing_duration);
  } else {
    // Late touchdown (the foothold is lower than planned): reach down for it.
    w.p = plan.target_W + r_foot * Vec3::UnitZ();
    w.p.z() -= std::min(probe_speed_ * phase.elapsed, probe_depth_);
    if (probe_speed_ * phase.elapsed < probe_depth_) w.v.z() = -probe_speed_;
  }
  was_stance_[leg] = stance;
  // Into the trunk frame through the measured trunk motion (its acceleration neglected).
  const Vec3 w_WB = in.x.u.head<3>(), v_WB = in.x.u.segment<3>(3);
  const Vec3 r = w.p - in.x.p_WB;
  FootReference b;
  b.phase = phase;
  b.p = R_WB.transpose() * r;
  b.v = R_WB.transpose() * (w.v - v_WB - w_WB.cross(r));
  b.a = R_WB.transpose() * w.a;
  return b;
}

}  // namespace trotlab
