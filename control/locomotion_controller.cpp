#include "control/locomotion_controller.hpp"

#include <cmath>

#include "core/error.hpp"

namespace trotlab {

namespace {

Mat3 rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// [R_d R^T]x^-1 of (2.16), taken as the exact rotation vector of R_d R^T.
Vec3 orientationError(const Mat3& R_d, const Mat3& R) {
  const Eigen::AngleAxisd aa(R_d * R.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

LocomotionController::LocomotionController(std::shared_ptr<const Model> model,
                                           ControlConfiguration config,
                                           ControllerSettings settings, GaitSequence sequence)
    : model_(std::move(model)),
      config_(std::move(config)),
      settings_(settings),
      gait_(std::move(sequence), settings.gait.step_frequency, settings.gait.duty_factor),
      data_(std::make_unique<Data>(*model_)) {
  checkSettings(settings_.gait, "gait.");
  checkSettings(settings_.trunk, "trunk.");
  checkSettings(settings_.mapper, "mapper.");
  checkSettings(settings_.legs, "legs.");
  checkSettings(settings_.ik, "ik.");
  require(settings_.mapper.f_min < settings_.mapper.f_max,
          "mapper.f_min must be below mapper.f_max");
  // Centroidal inertia and CoM height at the nominal standing pose (level trunk).
  RobotState x;
  x.p_WB.z() = model_->getNominalTrunkHeight();
  x.q = model_->getNominalJointAngles();
  setState(*model_, *data_, x);
  com_height_ = data_->p_WC.z();
  I_B_.setZero();
  for (const BodyKinematics& b : calcBodyKinematics(*model_, *data_)) {
    const Mat3 S = skew(b.p_WBcm - data_->p_WC);
    I_B_ += b.I_Bcm_W + b.mass * S.transpose() * S;
  }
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
  const Vec3 w_W = in.x.u.head<3>();
  const Vec3 v_cmd_H = in.walking ? Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0)
                                  : Vec3::Zero();
  const Vec3 v_d_W = R_WH * v_cmd_H;

  // --- Motion generation: references in H, then joint space through IK.
  std::array<LegPhase, kNumLegs> phase;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    FootReference ref;
    const Vec3& p_nom = model.getNominalFootPositions()[leg];
    if (in.walking) {
      ref = calcFootReference(gait_, s.gait.step_height, leg, in.gait_time, p_nom, v_cmd_H);
    } else {
      ref.p = p_nom;
    }
    phase[leg] = ref.phase;
    ref.p = R_HB.transpose() * ref.p;  // trunk roll/pitch rates are neglected here
    ref.v = R_HB.transpose() * ref.v;
    ref.a = R_HB.transpose() * ref.a;
    JointReference jr;
    try {
      jr = calcJointReference(model.legKinematics(leg), leg, ref,
                              q_ref_prev_.segment<3>(3 * leg),
                              model.getNominalJointAngles().segment<3>(3 * leg), s.ik);
    } catch (const InputError&) {
      jr.q = q_ref_prev_.segment<3>(3 * leg);  // unreachable: hold the last reference
    }
    out_.q_d.segment<3>(3 * leg) = jr.q;
    out_.qd_d.segment<3>(3 * leg) = jr.qd;
    out_.qdd_d.segment<3>(3 * leg) = jr.qdd;
  }
  q_ref_prev_ = out_.q_d;

  // Stance set: scheduled stance in contact, or an early touchdown late in the swing.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const bool late_swing = phase[leg].swing && phase[leg].progress >= s.legs.touchdown_progress;
    out_.stance[leg] = in.contact[leg] && (!phase[leg].swing || late_swing);
  }
  predictFootholds(in, phase, R_WH, in.x.u.segment<3>(3));

  // --- Trunk controller: PD workspace control (2.15)-(2.16) -> desired wrench.
  const double m = model.getTotalMass();
  out_.w_d = Wrench{};
  if (config_.qp) {
    r_ref_.head<2>() += dt * v_d_W.head<2>();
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
    const Vec3 e_w =
        R_WH.transpose() * (Vec3(0, 0, in.walking ? in.command.yaw_rate : 0.0) - w_W);
    const Vec3 wd_H(s.trunk.kp_rp * e_R.x() + s.trunk.kd_rp * e_w.x(),
                    s.trunk.kp_rp * e_R.y() + s.trunk.kd_rp * e_w.y(),
                    s.trunk.kp_yaw * e_R.z() + s.trunk.kd_yaw * e_w.z());  // (2.16)
    out_.w_d.force = m * (R_WH * rdd_H);
    if (config_.gc) out_.w_d.force.z() += m * kGravity;  // GC
    out_.w_d.moment = R_WB * I_B_ * R_WB.transpose() * (R_WH * wd_H);
  }
  // Leg inertia compensation (5.26)-(5.27).
  out_.w_l = Wrench{};
  if (config_.ic) {
    out_.w_l = calcLegInertiaWrench(model, data, out_.qdd_d);
    out_.w_d.force += out_.w_l.force;
    out_.w_d.moment += out_.w_l.moment;
  }

  // --- Torque mapper (5.2) on the stance feet, contact points on the ground.
  std::array<Vec3, kNumLegs> p_contact, normals;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p_contact[leg] = data.p_WF[leg] - model.description().legs[leg].foot_radius * Vec3::UnitZ();
    normals[leg] = Vec3::UnitZ();
  }
  const TorqueMapperResult tm =
      solveTorqueMapper(s.mapper, out_.w_d, p_contact, data.p_WC, out_.stance, normals);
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
    if (out_.stance[leg]) {
      tau = -data.J_c.block<3, 3>(3 * leg, c).transpose() * out_.F_d[leg];  // (5.3)
      if (config_.li) tau += s.legs.stance_kp * e + s.legs.stance_kd * ed;
    } else {
      // Swing: joint PD shaped by the leg's own inertia (so that one natural frequency suits
      // light and heavy joints at the 250 Hz hold), plus the inertial feed-forward.
      const double wn = s.legs.swing_frequency, zeta = s.legs.swing_damping_ratio;
      tau = data.M.block<3, 3>(c, c) *
            (out_.qdd_d.segment<3>(3 * leg) + wn * wn * e + 2.0 * zeta * wn * ed);
    }
    if (config_.gc) tau += data.h.segment<3>(c);
    out_.tau.segment<3>(3 * leg) = tau;
  }
  return out_;
}

void LocomotionController::predictFootholds(const ControllerInput& in,
                                            const std::array<LegPhase, kNumLegs>& phase,
                                            const Mat3& R_WH, const Vec3& v_W) {
  const Model& model = *model_;
  const Vec3 v_cmd_W =
      R_WH * Vec3(in.walking ? in.command.v_H.x() : 0.0, in.walking ? in.command.v_H.y() : 0.0, 0);
  const Vec3 half_step = 0.5 * gait_.getStanceDuration() * v_cmd_W;  // l_s / 2
  const Vec3 v_xy(v_W.x(), v_W.y(), 0.0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SwingTrack& tr = track_[leg];
    const Vec3 p_contact =
        data_->p_WF[leg] - model.description().legs[leg].foot_radius * Vec3::UnitZ();
    const bool swinging = in.walking && phase[leg].swing && !out_.stance[leg];
    if (swinging) {
      // (4.3) p_hat = p_bar + l_s / 2 + Delta t_i r_dot, p_bar the ellipse centre now.
      Vec3 p_bar = in.x.p_WB + R_WH * model.getNominalFootPositions()[leg];
      p_bar.z() = 0.0;
      Vec3 p_hat = p_bar + half_step + phase[leg].remaining * v_xy;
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
