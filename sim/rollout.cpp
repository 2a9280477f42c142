#include "sim/rollout.hpp"

#include <chrono>
#include <cmath>
#include <ostream>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/progress.hpp"

namespace trotlab {

namespace {
// Beyond these the state is a numerical blow-up ("diverged"), not a fall: no trot comes
// near them.
constexpr double kDivergedSpeed = 50.0;   // [m/s] trunk speed
constexpr double kDivergedTravel = 10.0;  // [m] vertical distance from the start height
constexpr double kDivergedLoad = 100.0;   // [-] one foot's contact force / robot weight
}  // namespace

Push parsePush(const std::string& text) {
  const std::string what = "--push '" + text + "'";
  const auto at = text.find('@');
  const auto plus = text.find('+', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || plus == std::string::npos) {
    throw InputError(what + ": expected FORCE@START+DURATION, e.g. 700@2.0+0.1 [N@s+s], "
                     "optionally @body:x,y,z or @world:x,y,z for the direction");
  }
  Push p;
  p.magnitude = parseDouble(what + " force", text.substr(0, at));
  const auto at2 = text.find('@', plus);
  p.start = parseDouble(what + " start", text.substr(at + 1, plus - at - 1));
  p.duration = parseDouble(what + " duration",
                           text.substr(plus + 1, at2 == std::string::npos ? std::string::npos
                                                                          : at2 - plus - 1));
  if (at2 != std::string::npos) {
    const std::string dir = text.substr(at2 + 1);
    const auto colon = dir.find(':');
    const std::string frame = dir.substr(0, colon);
    if (colon == std::string::npos || (frame != "body" && frame != "world")) {
      throw InputError(what + ": direction must be body:x,y,z or world:x,y,z");
    }
    p.body_frame = frame == "body";
    const auto d = parseDoubleList(what + " direction", dir.substr(colon + 1), 3, 1e6);
    p.direction = Vec3(d[0], d[1], d[2]);
    if (!(p.direction.norm() > 0.0)) throw InputError(what + ": direction is zero");
    p.direction.normalize();
  }
  // The same bounds as a study's pushes (study.push_force, push_first, push_duration).
  checkRange(what + " force", p.magnitude, "N", Range::closed(0.0, 1e5));
  checkRange(what + " start", p.start, "s", Range::closed(0.0, 3600.0));
  checkRange(what + " duration", p.duration, "s", Range::openLow(0.0, 10.0));
  return p;
}

Vec3 rollPitchYaw(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
              std::atan2(R(1, 0), R(0, 0)));
}

const char* toString(RolloutStatus s) {
  switch (s) {
    case RolloutStatus::Ok: return "ok";
    case RolloutStatus::Fell: return "fell";
    case RolloutStatus::Diverged: return "diverged";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& os, RolloutStatus s) { return os << toString(s); }

RobotState standingState(const Model& model) {
  RobotState x;
  x.q = model.getNominalJointAngles();
  x.p_WB.z() = model.getNominalTrunkHeight();
  return x;
}

RolloutResult runRollout(Plant& plant, LocomotionController& controller,
                         const RolloutSettings& s, const std::vector<ConfigurationSwitch>& switches,
                         bool show_progress) {
  RolloutSettings checked = s;
  checkSettings(checked, "");
  const double t_end = s.settle + s.duration;
  for (const Push& p : s.pushes) {
    if (p.start < 0.0 || p.start + p.duration > t_end + 1e-9) {
      throw InputError("push (--push, pushes) at " + fmt(p.start) + " s for " + fmt(p.duration) +
                       " s is outside the rollout [0, " + fmt(t_end) + "] s (settle " +
                       fmt(s.settle) + " s + duration " + fmt(s.duration) + " s)");
    }
  }
  for (const auto& sw : switches) {
    controller.checkConfiguration(sw.configuration);
    if (sw.t < 0.0 || sw.t > t_end) {
      throw InputError("configuration switch (--switch, switches) at " + fmt(sw.t) +
                       " s is outside the rollout [0, " + fmt(t_end) + "] s (settle " +
                       fmt(s.settle) + " s + duration " + fmt(s.duration) + " s)");
    }
  }
  const Model& model = plant.model();
  RolloutResult res;
  res.metrics_start = s.settle + s.ramp;
  const auto wall0 = std::chrono::steady_clock::now();
  RobotState x0 = standingState(model);
  x0.p_WB.x() = s.start.x();
  x0.p_WB.y() = s.start.y();
  x0.quat_WB = Quat(Eigen::AngleAxisd(s.start.z(), Vec3::UnitZ()));
  // Stand on the highest ground under the feet (the feet settle onto it).
  double ground = plant.terrain().findHeight(x0.p_WB.x(), x0.p_WB.y());
  for (const Vec3& p : model.getNominalFootPositions()) {
    const Vec3 f = x0.p_WB + x0.quat_WB * p;
    ground = std::max(ground, plant.terrain().findHeight(f.x(), f.y()));
  }
  x0.p_WB.z() += ground;
  plant.reset(x0);
  controller.reset(x0);
  const double rate = controller.getTaskRate();  // torques held between ticks
  const double dt = 1.0 / rate;
  const long n = std::lround(std::ceil(t_end * rate - 1e-9));
  res.samples.reserve(n + 1);
  const double h_nom = model.getNominalTrunkHeight();
  std::size_t next_switch = 0;
  controller.setLogMpc(s.log_mpc);
  Progress progress("rollout " + model.name() + " " + controller.configuration().name, n,
                    show_progress);
  for (long k = 0; k <= n; ++k) {
    const double t = k * dt;
    while (next_switch < switches.size() && switches[next_switch].t <= t + 1e-12) {
      controller.setConfiguration(switches[next_switch].configuration);
      ++next_switch;
    }
    RolloutSample smp;
    smp.t = t;
    smp.x = plant.getState();
    smp.contact = plant.getContacts();
    const Mat3 R_WB = smp.x.quat_WB.normalized().toRotationMatrix();
    smp.rpy = rollPitchYaw(R_WB);
    // Failure detection.
    if (!plant.isFinite()) {
      res.status = RolloutStatus::Diverged;
      res.reason = "non-finite state at t = " + fmt(t) + " s";
      break;
    }
    // A numerical blow-up is not a fall: bounds far beyond any trot.
    {
      const double speed = smp.x.u.segment<3>(3).norm();
      const double travel = std::abs(smp.x.p_WB.z() - x0.p_WB.z());
      double max_force = 0.0;
      for (const auto& c : smp.contact) max_force = std::max(max_force, c.force_W.norm());
      const double weight = model.getTotalMass() * kGravity;
      if (speed > kDivergedSpeed || travel > kDivergedTravel || max_force > kDivergedLoad * weight) {
        res.status = RolloutStatus::Diverged;
        res.reason = "state beyond any trot (a numerical blow-up) at t = " + fmt(t) + " s: trunk speed " + fmt(speed) +
                     " m/s, height change " + fmt(travel) + " m, contact force " + fmt(max_force) +
                     " N (bounds " + fmt(kDivergedSpeed) + " m/s, " + fmt(kDivergedTravel) +
                     " m, " + fmt(kDivergedLoad) + " x weight)";
        break;
      }
    }
    // Height above the ground under the feet (obstacles under the trunk do not count).
    double ground = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vec3& f = smp.contact[leg].active ? smp.contact[leg].point_W : smp.x.p_WB;
      ground += 0.25 * plant.terrain().findHeight(f.x(), f.y());
    }
    const double above = smp.x.p_WB.z() - ground;
    if (above < s.fall_height_ratio * h_nom) {
      res.status = RolloutStatus::Fell;
      res.reason = "trunk " + fmt(above) + " m above the ground at t = " + fmt(t) +
                   " s, below " + fmt(s.fall_height_ratio * h_nom) + " m";
      break;
    }
    if (std::abs(smp.rpy.x()) > s.max_tilt || std::abs(smp.rpy.y()) > s.max_tilt) {
      res.status = RolloutStatus::Fell;
      res.reason = "tilt above " + fmt(s.max_tilt) + " rad at t = " + fmt(t) + " s";
      break;
    }
    ControllerInput in;
    in.t = t;
    in.walking = t >= s.settle;
    in.gait_time = std::max(0.0, t - s.settle);
    smp.gait_time = in.gait_time;
    in.x = smp.x;
    for (int leg = 0; leg < kNumLegs; ++leg) in.contact[leg] = smp.contact[leg].active;
    const double ramp = s.ramp > 0.0 ? std::clamp(in.gait_time / s.ramp, 0.0, 1.0) : 1.0;
    in.command = s.command;
    in.command.v_H *= ramp;
    in.command.yaw_rate *= ramp;
    if (in.walking) {  // operator steering back onto the line (terrain crossings)
      const double e_y = smp.x.p_WB.y() - s.start.y(), e_yaw = smp.rpy.z();
      const double c = std::cos(e_yaw), sn = std::sin(e_yaw);
      // Sideways World velocity -k e_y, into the horizontal frame (heading e_yaw).
      const double vy_W = std::clamp(-s.line_gain * e_y, -s.max_steer_velocity,
                                     s.max_steer_velocity);
      in.command.v_H += Vec3(sn * vy_W, c * vy_W, 0.0);
      in.command.yaw_rate += std::clamp(-s.heading_gain * e_yaw, -s.max_steer_yaw_rate,
                                        s.max_steer_yaw_rate);
    }
    const bool want_export = res.qp_export.empty() && s.export_qp_at >= 0.0 &&
                             t + 1e-12 >= s.export_qp_at && controller.configuration().mpc;
    if (want_export) controller.mpc()->requestQpExport();
    const ControllerOutput& out = controller.update(in);
    if (want_export) res.qp_export = controller.mpc()->takeQpExport();
    for (const auto& ev : out.touchdowns) res.touchdowns.push_back(ev);
    res.mapper_failures += out.mapper_status != QpStatus::Solved;
    smp.ctrl = out;
    smp.ctrl.touchdowns.clear();
    smp.configuration = controller.configuration().name;
    const double yaw = smp.rpy.z();
    const Mat3 R_WH = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    smp.v_cmd_H = in.walking ? in.command.v_H : Vec3::Zero();
    smp.yaw_rate_cmd = in.walking ? in.command.yaw_rate : 0.0;
    smp.v_H = R_WH.transpose() * smp.x.u.segment<3>(3);
    if (k == n) {  // last sample: state only
      res.samples.push_back(smp);
      break;
    }
    // The plant's time: applying the output (the reduced plant's contact law and effort
    // limits) and advancing.
    const auto p0 = std::chrono::steady_clock::now();
    res.torque_clips += plant.applyControl(out);
    res.plant_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
    smp.tau_applied = plant.getAppliedTorques();
    Vec3 f = Vec3::Zero();
    for (const Push& p : s.pushes) {
      if (t + 1e-12 >= p.start && t < p.start + p.duration - 1e-12) {
        f += p.magnitude * (p.body_frame ? Vec3(R_WB * p.direction) : p.direction);
      }
    }
    smp.push_W = f;
    plant.setExternalForce(f);
    res.samples.push_back(smp);
    try {
      const auto p1 = std::chrono::steady_clock::now();
      plant.advance(dt);
      res.plant_time +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - p1).count();
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      // Simbody refuses a state it cannot integrate (e.g. a NaN in a body's inertia after
      // a blow-up): the run diverged; its first line says why.
      std::string why = e.what();
      why = why.substr(0, why.find('\n'));
      res.status = RolloutStatus::Diverged;
      res.reason = "the plant failed at t = " + fmt(t) + " s: " + why;
      break;
    }
    progress.update(k + 1);
  }
  progress.finish();
  res.mpc_solves = controller.getMpcLog();
  res.end_time = res.samples.empty() ? 0.0 : res.samples.back().t;
  res.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace trotlab
