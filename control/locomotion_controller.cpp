#include "control/locomotion_controller.hpp"

#include <chrono>
#include <cmath>

#include "control/scaled_defaults.hpp"
#include "core/error.hpp"
#include "models/composite_inertia.hpp"

namespace trotlab {

namespace {

Mat3 rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

// [R_d R^T]x^-1 of (2.16), taken as the exact rotation vector of R_d R^T.
Vec3 orientationError(const Mat3& R_d, const Mat3& R) {
  const Eigen::AngleAxisd aa(R_d * R.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

namespace {
ControllerSettings withScaledDefaults(const Model& model, ControllerSettings s) {
  resolveScaledDefaults(calcRobotScale(model), s);
  return s;
}
}  // namespace

std::string findControllerSettingsError(const ControllerSettings& s, const ControlConfiguration& c) {
  try {
    ControllerSettings t = s;
    checkSettings(t.gait, "gait.");
    checkSettings(t.trunk, "trunk.");
    checkSettings(t.mapper, "mapper.");
    checkSettings(t.legs, "legs.");
    checkSettings(t.ik, "ik.");
    checkSettings(t.mpc, "mpc.");
    checkRange("task rate", t.task_rate, "Hz", Range::closed(1.0, 1e4).orAuto());
  } catch (const InputError& e) {
    return e.what();
  }
  if (!isAuto(s.mapper.f_min) && !isAuto(s.mapper.f_max) && !(s.mapper.f_min < s.mapper.f_max)) {
    return "mapper.f_min must be below mapper.f_max";
  }
  try {
    const double df_min = calcSmallestSupportingDutyFactor(findGaitSequence(s.gait.sequence));
    if (s.gait.duty_factor < df_min - 1e-9) {
      return "gait.duty_factor = " + fmt(s.gait.duty_factor) + " cannot support the " +
             s.gait.sequence + ": two of its swing groups would be in the air at once (too few "
             "feet on the ground); allowed: gait.duty_factor >= " + fmt(df_min) +
             " for the " + s.gait.sequence;
    }
  } catch (const InputError& e) {
    return e.what();
  }
  if (!c.mpc) return "";
  const double ratio = s.task_rate / s.mpc.rate;
  if (s.mpc.rate > s.task_rate + 1e-9) {
    return "mpc.rate = " + fmt(s.mpc.rate) + " Hz is above the task rate " + fmt(s.task_rate) +
           " Hz";
  }
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    return "mpc.rate = " + fmt(s.mpc.rate) + " Hz does not divide the task rate " +
           fmt(s.task_rate) + " Hz";
  }
  return "";
}

LocomotionController::LocomotionController(std::shared_ptr<const Model> model,
                                           ControlConfiguration config,
                                           ControllerSettings settings, GaitSequence sequence)
    : model_(std::move(model)),
      config_(std::move(config)),
      settings_(withScaledDefaults(*model_, std::move(settings))),
      gait_(std::move(sequence), settings_.gait.step_frequency, settings_.gait.duty_factor),
      data_(std::make_unique<Data>(*model_)) {
  const std::string error = findControllerSettingsError(settings_, ControlConfiguration{});
  if (!error.empty()) throw InputError(error);
  // The MPC rate matters only to configurations that run the MPC (checkConfiguration).
  ControlConfiguration with_mpc;
  with_mpc.mpc = true;
  mpc_rate_error_ = findControllerSettingsError(settings_, with_mpc);
  const double ratio = settings_.task_rate / settings_.mpc.rate;
  ticks_per_solve_ = std::max(1, static_cast<int>(std::lround(ratio)));
  measured_latency_ = settings_.mpc.latency == "measured";
  fixed_latency_ = measured_latency_ ? 0.0 : std::stod(settings_.mpc.latency);  // checked above
  checkConfiguration(config_);
  // Centroidal inertia and CoM height at the nominal standing pose (level trunk).
  RobotState x;
  x.p_WB.z() = model_->getNominalTrunkHeight();
  x.q = model_->getNominalJointAngles();
  setState(*model_, *data_, x);
  com_height_ = data_->p_WC.z();
  I_B_ = calcCompositeInertia(*model_, *data_).I_C_W;
  const Vec12 effort = model_->getJointEffortLimits();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    auto reachOf = [&](const FootLoad* load) {
      return calcVerticalReach(model_->legKinematics(leg), model_->getNominalFootPositions()[leg],
                               x.q.segment<3>(3 * leg), settings_.trunk.workspace_stride,
                               settings_.ik, load);
    };
    const Vec2 reach = reachOf(nullptr);
    // A foot on a beam flexes its knee: no higher than where it can still push its share of
    // the weight within the torque limits (if not even at the nominal pose: no higher).
    double up = reach.x();
    FootLoad load;
    load.f_z = settings_.trunk.workspace_load * model_->getTotalMass() * kGravity;
    load.tau_max = settings_.mapper.torque_limit * effort.segment<3>(3 * leg);
    if (load.f_z > 0.0 && (load.tau_max.array() > 0.0).all()) up = std::min(up, reachOf(&load).x());
    // Foot up by `up` = CoM that much lower above it; margins inside both ends.
    const double m = std::min(settings_.trunk.workspace_margin, 0.5 * (up + reach.y()));
    com_above_foot_[leg] = Vec2(com_height_ - up + m, com_height_ + reach.y() - m);
  }
  terrain_ = std::make_shared<FlatTerrain>(0.0);
  // One friction pyramid and one pair of normal-force bounds for the mapper and the MPC.
  MpcSettings mpc = settings_.mpc;
  mpc.friction = settings_.mapper.friction;
  mpc.f_min = settings_.mapper.f_min;
  mpc.f_max = settings_.mapper.f_max;
  mpc_ = std::make_unique<MpcController>(model_->getTotalMass(), I_B_, com_height_,
                                         model_->getNominalFootPositions(), gait_, mpc,
                                         findMpcFormulation(mpc.formulation));
  mpc_->setHeightBounds(com_above_foot_);
  reset(x);
}

LocomotionController::~LocomotionController() = default;

void LocomotionController::reset(const RobotState& x0) {
  setState(*model_, *data_, x0);
  r_ref_ = data_->p_WC;
  r_ref_.z() = com_height_;
  yaw_ref_ = yawOf(x0.quat_WB.toRotationMatrix());
  last_t_ = -1.0;
  q_ref_prev_ = model_->getNominalJointAngles();
  for (auto& t : track_) t = SwingTrack{};
  tick_ = 0;
  have_solution_ = false;
  pending_.reset();
  mpc_log_.clear();
  // Footholds: where the feet stand now; the ground reference is their mean height.
  ground_ = 0.0;
  height_lo_ = -1e300;
  height_hi_ = 1e300;
  calcFootKinematics(*model_, *data_);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3& p = data_->p_WF[leg];
    adapt_[leg] = Adaptation{};
    adapt_[leg].target_W = Vec3(p.x(), p.y(), terrain_->findHeight(p.x(), p.y()));
    liftoff_W_[leg] = adapt_[leg].target_W;
    ground_ += 0.25 * adapt_[leg].target_W.z();
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    adapt_[leg].stance.z() = adapt_[leg].target_W.z() - ground_;
    adapt_[leg].to = adapt_[leg].stance;
  }
  r_ref_.z() = ground_ + com_height_;
  z_ref_ = r_ref_.z();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    stance_W_[leg] = data_->p_WF[leg];
    was_stance_[leg] = false;
  }
}

void LocomotionController::setTerrain(std::shared_ptr<const Terrain> terrain,
                                      FootholdAdjuster adjuster) {
  terrain_ = terrain ? std::move(terrain) : std::make_shared<FlatTerrain>(0.0);
  adjuster_ = std::move(adjuster);
  world_swing_ = true;
  mpc_->setFootholdFunction([this](int leg, const Vec3& p) { return findFoothold(leg, p, false); });
}

Vec3 LocomotionController::findFoothold(int leg, const Vec3& p_nominal_W,
                                        bool current_swing) const {
  if (adjuster_) {
    // A later touchdown lifts off from the current one: no known lift-off point then.
    return adjuster_(leg, p_nominal_W, yaw_now_, current_swing ? &liftoff_W_[leg] : nullptr,
                     v_cmd_W_);
  }
  return Vec3(p_nominal_W.x(), p_nominal_W.y(),
              terrain_->findHeight(p_nominal_W.x(), p_nominal_W.y()));
}

void LocomotionController::updateAdaptation(const ControllerInput& in,
                                            const std::array<LegPhase, kNumLegs>& phase,
                                            const Mat3& R_WH) {
  yaw_now_ = yawOf(R_WH);
  if (!in.walking) return;
  const Model& model = *model_;
  const Vec3 v_cmd_W = R_WH * Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0);
  v_cmd_W_ = v_cmd_W;
  const Vec3 half_step = 0.5 * gait_.getStanceDuration() * v_cmd_W;  // l_s / 2
  const Vec3 v_xy(in.x.u[3], in.x.u[4], 0.0);
  // Footstep velocity feedback: the capture-point offset sqrt(dz/g) (v - v_cmd) of the
  // linear inverted pendulum. Plain (4.3) puts the foot under the hip at touchdown whatever
  // the velocity error, and a trot's diagonal support line cannot stop a sideways drift.
  const Vec3 capture = settings_.legs.capture_gain * std::sqrt(com_height_ / kGravity) *
                       (v_xy - v_cmd_W);
  double ground = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Adaptation& a = adapt_[leg];
    if (phase[leg].swing && !a.swing) {  // lift-off
      const Vec3& f = data_->p_WF[leg];
      liftoff_W_[leg] = Vec3(f.x(), f.y(), f.z() - model.description().legs[leg].foot_radius);
      a.from = a.stance;
      a.frozen = false;
      a.swing = true;
    } else if (!phase[leg].swing && a.swing) {  // touchdown (schedule)
      a.stance = a.to;
      a.swing = false;
    }
    if (a.swing && !a.frozen) {
      // (4.3) nominal touchdown, then the adjusted foothold (4.3.3); offsets in H.
      Vec3 p_hat = in.x.p_WB + R_WH * model.getNominalFootPositions()[leg] + half_step +
                   phase[leg].remaining * v_xy;
      p_hat.z() = 0.0;
      a.target_W = findFoothold(leg, p_hat + capture, true);
      const Vec3 d = R_WH.transpose() * (a.target_W - p_hat);
      a.to = Vec3(d.x(), d.y(), a.to.z());
      if (world_swing_) {
        const Vec3 up = model.description().legs[leg].foot_radius * Vec3::UnitZ();
        a.apex = calcSwingApexHeight(*terrain_, liftoff_W_[leg] + up, a.target_W + up,
                                     up.z(), settings_.gait.step_height,
                                     settings_.legs.swing_clearance,
                                     std::max(settings_.gait.step_height,
                                              settings_.legs.max_step_height));
      }
      // The correction is collected from lift-off to the apex only (4.3.4).
      if (phase[leg].progress >= 0.5) a.frozen = true;
    }
    ground += 0.25 * (a.swing ? a.target_W.z()
                              : (out_.stance[leg] ? data_->p_WF[leg].z() -
                                                        model.description().legs[leg].foot_radius
                                                  : a.target_W.z()));
  }
  // CoM heights that keep every foot within reach (a foot on a beam needs the trunk higher
  // than the mean ground height says).
  std::array<double, kNumLegs> z_feet;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Adaptation& a = adapt_[leg];
    z_feet[leg] = a.swing || !out_.stance[leg]
                      ? a.target_W.z()
                      : data_->p_WF[leg].z() - model.description().legs[leg].foot_radius;
  }
  findHeightBounds(z_feet, com_above_foot_, height_lo_, height_hi_);
  // Heights relative to the ground reference under the robot.
  const double dg = ground - ground_;
  ground_ = ground;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Adaptation& a = adapt_[leg];
    a.stance.z() -= dg;
    a.from.z() -= dg;
    a.to.z() = a.target_W.z() - ground_;
  }
}

const ControllerOutput& LocomotionController::update(const ControllerInput& in) {
  const Model& model = *model_;
  Data& data = *data_;
  const ControllerSettings& s = settings_;
  out_.touchdowns.clear();
  const double dt = last_t_ < 0.0 ? 0.004 : std::max(0.0, in.t - last_t_);
  last_t_ = in.t;

  setState(model, data, in.x);
  calcDynamics(model, data);
  const Mat3 R_WB = in.x.quat_WB.normalized().toRotationMatrix();
  const double yaw = yawOf(R_WB);
  const Mat3 R_WH = rotZ(yaw);
  const Mat3 R_HB = R_WH.transpose() * R_WB;
  const Vec3 v_cmd_H = in.walking ? Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0)
                                  : Vec3::Zero();

  // --- Motion generation: references in H, adjusted footholds, joint space through IK.
  std::array<LegPhase, kNumLegs> phase;
  std::array<FootReference, kNumLegs> refs;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3& p_nom = model.getNominalFootPositions()[leg];
    if (in.walking) {
      refs[leg] = calcFootReference(gait_, s.gait.step_height, leg, in.gait_time, p_nom, v_cmd_H);
    } else {
      refs[leg] = FootReference{};
      refs[leg].p = p_nom;
    }
    phase[leg] = refs[leg].phase;
  }
  updateAdaptation(in, phase, R_WH);

  // Stance set: scheduled stance in contact, or an early touchdown late in the swing. On
  // terrain an early contact must also be near the target's height: a foot that brushes a
  // front face below the foothold is still swinging.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double r_foot = model.description().legs[leg].foot_radius;
    bool early = phase[leg].swing && phase[leg].progress >= s.legs.touchdown_progress;
    if (early && world_swing_) {
      early = data.p_WF[leg].z() - r_foot >=
              adapt_[leg].target_W.z() - s.legs.touchdown_height_tolerance;
    }
    out_.stance[leg] = in.contact[leg] && (!phase[leg].swing || early);
  }

  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Adaptation& a = adapt_[leg];
    FootReference ref;
    if (world_swing_ && in.walking) {
      ref = calcWorldFootReference(in, leg, phase[leg], R_WB);
    } else {
      ref = offsetFootReference(refs[leg], gait_.getSwingDuration(), a.from,
                                a.swing ? a.to : a.stance);
      ref.p = R_HB.transpose() * ref.p;  // trunk roll/pitch rates are neglected here
      ref.v = R_HB.transpose() * ref.v;
      ref.a = R_HB.transpose() * ref.a;
    }
    // Out of reach (or singular): the closest reachable pose, at rest.
    JointReference jr;
    tryCalcJointReference(model.legKinematics(leg), leg, ref, q_ref_prev_.segment<3>(3 * leg),
                          model.getNominalJointAngles().segment<3>(3 * leg), s.ik, jr);
    out_.q_d.segment<3>(3 * leg) = jr.q;
    out_.qd_d.segment<3>(3 * leg) = jr.qd;
    out_.qdd_d.segment<3>(3 * leg) = jr.qdd;
  }
  q_ref_prev_ = out_.q_d;
  out_.p_WF = data.p_WF;
  predictFootholds(in, phase);

  // Contact points on the ground.
  std::array<Vec3, kNumLegs> p_contact, normals;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p_contact[leg] = data.p_WF[leg] - model.description().legs[leg].foot_radius * Vec3::UnitZ();
    normals[leg] = Vec3::UnitZ();
  }
  // --- Trunk controller: the PD controller (2.15)-(2.16) or the MPC (5.22)-(5.23).
  out_.w_d = Wrench{};
  out_.mpc_solved = false;
  out_.trunk_source = 0;
  if (config_.mpc) {
    updateMpc(in, p_contact);
    out_.w_d = out_.w_mpc;
  } else if (config_.qp) {
    out_.w_d = calcPdWrench(in, dt, R_WB, R_WH, config_.gc);
  }
  ++tick_;
  // Leg inertia compensation (5.26)-(5.27).
  out_.w_l = Wrench{};
  if (config_.ic) {
    out_.w_l = calcLegInertiaWrench(model, data, out_.qdd_d);
    out_.w_d.force += out_.w_l.force;
    out_.w_d.moment += out_.w_l.moment;
  }

  // --- Torque mapper (5.2) on the stance feet, within the actuators' limits if it can be.
  ActuatorLimits limits;
  if (s.mapper.torque_limit > 0.0) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int c = 6 + 3 * leg;
      limits.J[leg] = data.J_c.block<3, 3>(3 * leg, c);
      Vec3 bias = data.h.segment<3>(c);
      if (config_.li) {
        bias += s.legs.stance_kp * (out_.q_d.segment<3>(3 * leg) - in.x.q.segment<3>(3 * leg)) +
                s.legs.stance_kd * (out_.qd_d.segment<3>(3 * leg) - in.x.u.segment<3>(c));
      }
      limits.bias[leg] = bias;
      for (int j = 0; j < 3; ++j) {
        limits.tau_max[leg][j] =
            s.mapper.torque_limit * model.description().legs[leg].joints[j].effort;
      }
    }
  }
  TorqueMapperResult tm = solveTorqueMapper(s.mapper, out_.w_d, p_contact, data.p_WC,
                                            out_.stance, normals,
                                            s.mapper.torque_limit > 0.0 ? &limits : nullptr);
  if (tm.status != QpStatus::Solved && s.mapper.torque_limit > 0.0) {
    // Limits and the friction cone cannot all hold: the unlimited distribution (clipped).
    tm = solveTorqueMapper(s.mapper, out_.w_d, p_contact, data.p_WC, out_.stance, normals);
  }
  out_.mapper_status = tm.status;
  out_.F_d = tm.F;

  // --- Leg control.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int c = 6 + 3 * leg;
    const Vec3 q = in.x.q.segment<3>(3 * leg);
    const Vec3 qd = in.x.u.segment<3>(c);
    const Vec3 e = out_.q_d.segment<3>(3 * leg) - q;
    const Vec3 ed = out_.qd_d.segment<3>(3 * leg) - qd;
    Vec3 tau = Vec3::Zero();
    out_.F_c[leg] = Vec3::Zero();
    if (out_.stance[leg]) {
      const Mat3 J = data.J_c.block<3, 3>(3 * leg, c);
      tau = -J.transpose() * out_.F_d[leg];  // (5.3)
      out_.F_c[leg] = out_.F_d[leg];
      if (config_.li) {
        const Vec3 tau_li = s.legs.stance_kp * e + s.legs.stance_kd * ed;
        tau += tau_li;
        const Vec3 F_li = J.transpose().fullPivLu().solve(-tau_li);
        if (F_li.allFinite()) out_.F_c[leg] += F_li;
      }
    } else {
      // Swing: joint PD shaped by the leg's own inertia (so that one natural frequency suits
      // light and heavy joints at the 250 Hz hold), plus the inertial feed-forward.
      const double wn = s.legs.swing_frequency, zeta = s.legs.swing_damping_ratio;
      tau = data.M.block<3, 3>(c, c) *
            (out_.qdd_d.segment<3>(3 * leg) + wn * wn * e + 2.0 * zeta * wn * ed);
    }
    // The legs' own gravity and velocity terms h_a: (5.3) maps the GRFs through massless
    // legs, so every configuration adds them (the MPC's g state and GC hold the trunk).
    tau += data.h.segment<3>(c);
    out_.tau.segment<3>(3 * leg) = tau;
  }
  return out_;
}

FootReference LocomotionController::calcWorldFootReference(const ControllerInput& in, int leg,
                                                          const LegPhase& phase,
                                                          const Mat3& R_WB) {
  const double r_foot = model_->description().legs[leg].foot_radius;
  const Vec3& p_WF = data_->p_WF[leg];
  // Foot centre reference in World.
  FootReference w;
  if (out_.stance[leg]) {
    if (!was_stance_[leg]) stance_W_[leg] = p_WF;  // touchdown: hold this point
    w.p = stance_W_[leg];
  } else if (phase.swing) {
    w = calcSwingPath(liftoff_W_[leg] + r_foot * Vec3::UnitZ(),
                      adapt_[leg].target_W + r_foot * Vec3::UnitZ(),
                      adapt_[leg].apex, phase.progress, gait_.getSwingDuration());
  } else {
    // Late touchdown (the foothold is lower than planned): reach down for it.
    const double v_probe = settings_.legs.probe_speed;
    w.p = adapt_[leg].target_W + r_foot * Vec3::UnitZ();
    w.p.z() -= std::min(v_probe * phase.elapsed, settings_.legs.probe_depth);
    if (v_probe * phase.elapsed < settings_.legs.probe_depth) w.v.z() = -v_probe;
  }
  was_stance_[leg] = out_.stance[leg];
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

Wrench LocomotionController::calcPdWrench(const ControllerInput& in, double dt, const Mat3& R_WB,
                                          const Mat3& R_WH, bool gravity) {
  const ControllerSettings& s = settings_;
  const Data& data = *data_;
  const double m = model_->getTotalMass();
  const Vec3 v_d_W = R_WH * (in.walking ? Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0)
                                        : Vec3::Zero());
  r_ref_.head<2>() += dt * v_d_W.head<2>();
  // The trunk follows the ground under the feet through a first-order lag (the ground
  // reference steps when a foothold target moves onto or off an obstacle).
  const double tau = s.trunk.height_time_constant;
  const double z_target = clampToBounds(ground_ + com_height_, height_lo_, height_hi_);
  z_ref_ += (tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0) * (z_target - z_ref_);
  r_ref_.z() = z_ref_;
  const Vec2 lag = r_ref_.head<2>() - data.p_WC.head<2>();
  if (lag.norm() > s.trunk.max_position_error) {
    r_ref_.head<2>() = data.p_WC.head<2>() + lag.normalized() * s.trunk.max_position_error;
  }
  yaw_ref_ += dt * (in.walking ? in.command.yaw_rate : 0.0);
  const Vec3 e_p = R_WH.transpose() * (r_ref_ - data.p_WC);
  const Vec3 e_v = R_WH.transpose() * (v_d_W - data.v_WC);
  const Vec3 rdd_H(s.trunk.kp_xy * e_p.x() + s.trunk.kd_xy * e_v.x(),
                   s.trunk.kp_xy * e_p.y() + s.trunk.kd_xy * e_v.y(),
                   s.trunk.kp_z * e_p.z() + s.trunk.kd_z * e_v.z());  // (2.15)
  const Vec3 e_R = R_WH.transpose() * orientationError(rotZ(yaw_ref_), R_WB);
  const Vec3 e_w = R_WH.transpose() *
                   (Vec3(0, 0, in.walking ? in.command.yaw_rate : 0.0) - in.x.u.head<3>());
  const Vec3 wd_H(s.trunk.kp_rp * e_R.x() + s.trunk.kd_rp * e_w.x(),
                  s.trunk.kp_rp * e_R.y() + s.trunk.kd_rp * e_w.y(),
                  s.trunk.kp_yaw * e_R.z() + s.trunk.kd_yaw * e_w.z());  // (2.16)
  Wrench w;
  w.force = m * (R_WH * rdd_H);
  if (gravity) w.force.z() += m * kGravity;  // GC
  w.moment = R_WB * I_B_ * R_WB.transpose() * (R_WH * wd_H);
  return w;
}

void LocomotionController::updateMpc(const ControllerInput& in,
                                     const std::array<Vec3, kNumLegs>& p_contact) {
  const Data& data = *data_;
  const bool solve_now = !pending_ && (!have_solution_ || tick_ % ticks_per_solve_ == 0);
  bool applied_now = false;
  if (solve_now) {
    const auto t0 = std::chrono::steady_clock::now();
    MpcInput mi;
    mi.gait_time = in.gait_time;
    mi.walking = in.walking;
    const Mat3 R_WB = in.x.quat_WB.normalized().toRotationMatrix();
    mi.rpy = Vec3(std::atan2(R_WB(2, 1), R_WB(2, 2)), std::asin(std::clamp(-R_WB(2, 0), -1.0, 1.0)),
                  std::atan2(R_WB(1, 0), R_WB(0, 0)));
    mi.p_WC = data.p_WC;
    mi.v_WC = data.v_WC;
    mi.w_WB = in.x.u.head<3>();
    mi.v_WB = in.x.u.segment<3>(3);
    mi.p_WB = in.x.p_WB;
    mi.stance = out_.stance;
    mi.p_contact = p_contact;
    for (int leg = 0; leg < kNumLegs; ++leg) mi.next_foothold[leg] = adapt_[leg].target_W;
    mi.has_next_foothold = in.walking;
    mi.v_cmd_H = in.walking ? in.command.v_H : Vec3::Zero();
    mi.yaw_rate = in.walking ? in.command.yaw_rate : 0.0;
    const MpcProblem pb = mpc_->buildProblem(mi);
    MpcResult r = mpc_->solve(pb);
    out_.mpc_solved = true;
    MpcSolveRecord rec;
    rec.t = in.t;
    rec.status = r.status;
    rec.variables = r.qp_variables;
    rec.iterations = r.qp_iterations;
    rec.dt = pb.dt;
    rec.solve_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (log_mpc_) {
      rec.x_ref = pb.x_ref;
      rec.x_pred = r.status == QpStatus::Solved ? r.x_pred
                   : have_solution_            ? last_.x_pred
                                               : std::vector<MpcState>{};
    }
    if (r.status == QpStatus::Solved) {
      const double latency = measured_latency_ ? rec.solve_time : fixed_latency_;
      pending_ = PendingPlan{std::move(r), in.t, in.t + latency, latency};
    } else {
      rec.fallback = true;
    }
    mpc_log_.push_back(std::move(rec));
  }
  if (pending_ && in.t + 1e-9 >= pending_->t_apply) {
    // The plan's latency has passed: it replaces the one in use, indexed from the time of
    // the state it was solved from.
    last_ = std::move(pending_->result);
    t_solution_ = pending_->t_state;
    plan_latency_ = pending_->latency;
    have_solution_ = true;
    applied_now = true;
    pending_.reset();
  }
  // (5.23) from the input in force now: the newest solution's first input, or, after a
  // failed solve, the last good solution shifted to the current time.
  std::array<Vec3, kNumLegs> F;
  F.fill(Vec3::Zero());
  out_.trunk_source = 1;
  bool ok = have_solution_;
  if (ok) {
    const int j = static_cast<int>(std::floor((in.t - t_solution_) / mpc_->getSamplingTime() + 1e-9));
    // An open-loop plan goes stale: it is used for two MPC periods at most.
    const double age = in.t - t_solution_;
    if (j >= static_cast<int>(last_.forces.size()) ||
        age > 2.0 / settings_.mpc.rate + plan_latency_ + 1e-9) {
      ok = false;
    }
    else {
      F = last_.forces[j];
      if (j > 0 || (solve_now && mpc_log_.back().fallback)) out_.trunk_source = 2;
    }
  }
  if (!ok) {
    // No usable MPC solution: the baseline PD trunk controller with gravity compensation.
    const Mat3 R_WB = in.x.quat_WB.normalized().toRotationMatrix();
    const Mat3 R_WH = rotZ(yawOf(R_WB));
    out_.w_mpc = calcPdWrench(in, 1.0 / settings_.task_rate, R_WB, R_WH, true);
    out_.trunk_source = 3;
    return;
  }
  if (solve_now || applied_now || out_.trunk_source == 2) {
    // Held (zero-order hold) until the next solve: w_MPC about the CoM at solve time.
    std::array<Vec3, kNumLegs> p = p_contact;
    out_.w_mpc = calcMpcWrench(F, p, data.p_WC);
  }
}

void LocomotionController::predictFootholds(const ControllerInput& in,
                                            const std::array<LegPhase, kNumLegs>& phase) {
  const Model& model = *model_;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SwingTrack& tr = track_[leg];
    const Vec3 p_contact =
        data_->p_WF[leg] - model.description().legs[leg].foot_radius * Vec3::UnitZ();
    const bool swinging = in.walking && phase[leg].swing && !out_.stance[leg];
    if (swinging) {
      // The predicted touchdown (4.3), adjusted on the terrain (4.3.3) and frozen after the
      // apex (4.3.4), as computed by updateAdaptation().
      const Vec3 p_hat = adapt_[leg].target_W;
      if (!tr.in_swing) {
        tr = SwingTrack{};
        tr.in_swing = true;
        tr.t_liftoff = in.t;
        tr.at_liftoff = p_hat;
      }
      if (!tr.have_apex && phase[leg].progress >= 0.5) {
        tr.at_apex = p_hat;
        tr.have_apex = true;
      }
      tr.history.push_back(p_hat);
      out_.foothold[leg] = p_hat;
    } else {
      if (tr.in_swing && out_.stance[leg]) {
        TouchdownEvent ev;
        ev.leg = leg;
        ev.t_liftoff = tr.t_liftoff;
        ev.t_touchdown = in.t;
        ev.predicted_at_liftoff = tr.at_liftoff;
        ev.predicted_at_apex = tr.have_apex ? tr.at_apex : tr.history.back();
        ev.actual = p_contact;
        auto herr = [&](const Vec3& p) { return (p - p_contact).head<2>().norm(); };
        ev.error_apex = herr(ev.predicted_at_apex);
        ev.error_liftoff = herr(ev.predicted_at_liftoff);
        double sum = 0.0;
        for (const Vec3& p : tr.history) sum += herr(p);
        ev.error_mean = tr.history.empty() ? 0.0 : sum / tr.history.size();
        out_.touchdowns.push_back(ev);
        tr.in_swing = false;
      }
      if (!tr.in_swing) out_.foothold[leg] = p_contact;
      else if (!tr.history.empty()) out_.foothold[leg] = tr.history.back();
    }
  }
}

}  // namespace trotlab
