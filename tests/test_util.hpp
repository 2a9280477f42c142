#pragma once
// Helpers shared by the unit tests: cached models, deterministic random states, moving a
// configuration along a generalised-speed direction, and momentum sums over the bodies.
//
// Everything here is written from the documented conventions (models/model.hpp) and
// textbook rigid-body mechanics, not from the implementation under test.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "control/locomotion_controller.hpp"
#include "control/scaled_defaults.hpp"
#include "models/model.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"

namespace trotlab::test {

/// The shipped robots every model-dependent test runs on.
/// The whole file as text ("" if unreadable).
inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline const std::vector<std::string>& robotNames() {
  static const std::vector<std::string> names{"hyq", "hyqreal"};
  return names;
}

/// Loaded once per process (Model is immutable and shareable).
inline std::shared_ptr<const Model> robot(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const Model>> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, Model::load(name)).first;
  return it->second;
}

/// A 10 s trot at 0.5 m/s on flat ground on the full plant with default settings under
/// configuration `config`; with `pushes`, the push study's three 700 N pushes of 0.1 s along
/// trunk x at 3, 5 and 7 s.
inline RolloutResult trotOnFlatGround(const std::string& robot_name, const std::string& config,
                                      const ControllerSettings& settings, double duration,
                                      bool pushes = false) {
  const auto model = Model::load(robot_name);
  LocomotionController ctrl(model, findConfiguration(config), settings, findGaitSequence("trot"));
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  RolloutSettings rs;
  rs.command.v_H = Vec3(0.5, 0, 0);
  rs.duration = duration;
  if (pushes) {
    for (double t : {3.0, 5.0, 7.0}) rs.pushes.push_back({700.0, t, 0.1, Vec3::UnitX(), true});
  }
  return runRollout(plant, ctrl, rs);
}
inline RolloutResult trotOnFlatGround(const std::string& robot_name, const std::string& config,
                                      bool pushes = false) {
  return trotOnFlatGround(robot_name, config, ControllerSettings{}, 10.0, pushes);
}

/// The controller's settings with their `auto` keys resolved for `model`, as a
/// LocomotionController resolves them.
inline ControllerSettings settingsFor(const Model& model, ControllerSettings s = {}) {
  resolveScaledDefaults(calcRobotScale(model), s);
  return s;
}

/// The torque mapper's settings for `model` (its force bounds resolved).
inline TorqueMapperSettings mapperSettingsFor(const Model& model) {
  return settingsFor(model).mapper;
}

/// The MPC's settings `s` for `model`: its `auto` keys resolved as the controller resolves
/// them (numbers stay).
inline MpcSettings mpcSettingsFor(const Model& model, MpcSettings s = {}) {
  const ControllerSettings cs = settingsFor(model);
  if (isAuto(s.weight_input)) s.weight_input = cs.mpc.weight_input;
  if (isAuto(s.rate)) s.rate = cs.mpc.rate;
  if (isAuto(s.f_min)) s.f_min = cs.mapper.f_min;
  if (isAuto(s.f_max)) s.f_max = cs.mapper.f_max;
  return s;
}

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Quat randomQuat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

/// Joint angles uniformly inside the URDF limits shrunk by `margin` on each side.
inline Vec12 randomJointAngles(const Model& m, std::mt19937& rng, double margin = 0.0) {
  const Vec12 lo = m.getJointLowerLimits(), hi = m.getJointUpperLimits();
  Vec12 q;
  for (int j = 0; j < kNumJoints; ++j) q[j] = uniform(rng, lo[j] + margin, hi[j] - margin);
  return q;
}

/// A random pose (arbitrary orientation), joints inside their limits, and, if
/// `with_speeds`, base speeds in [-2, 2] rad/s, m/s and joint speeds in [-5, 5] rad/s.
inline RobotState randomState(const Model& m, std::mt19937& rng, bool with_speeds = true) {
  RobotState x;
  for (int i = 0; i < 3; ++i) x.p_WB[i] = uniform(rng, -1.0, 1.0);
  x.quat_WB = randomQuat(rng);
  x.q = randomJointAngles(m, rng);
  if (with_speeds) {
    for (int i = 0; i < kNumBaseDofs; ++i) x.u[i] = uniform(rng, -2.0, 2.0);
    for (int i = kNumBaseDofs; i < kNumDofs; ++i) x.u[i] = uniform(rng, -5.0, 5.0);
  }
  return x;
}

/// The configuration reached by moving for a "time" s with constant generalised speeds
/// `dir` = [w_W; v_WBo_W; qd]: R(s) = exp(s [w]x) R(0) (w in World axes, so the rotation
/// multiplies from the left), p_WB(s) = p_WB + s v, q(s) = q + s qd. Its tangent at s = 0
/// is exactly `dir`, which is all a central difference needs. Speeds are left unchanged.
inline RobotState moveAlong(const RobotState& x, const Vec18& dir, double s) {
  RobotState y = x;
  const Vec3 w = dir.head<3>();
  const double wn = w.norm();
  if (wn > 0.0) {
    y.quat_WB = (Quat(Eigen::AngleAxisd(s * wn, w / wn)) * x.quat_WB).normalized();
  }
  y.p_WB += s * dir.segment<3>(3);
  y.q += s * dir.tail<12>();
  return y;
}

inline Vec18 unitSpeed(int i) {
  Vec18 e = Vec18::Zero();
  e[i] = 1.0;
  return e;
}

/// Total mass, CoM, linear momentum and angular momentum about the CoM, summed body by body:
/// P = sum m_b v_b, H_C = sum (r_b - c) x m_b v_b + I_b w_b. Also the per-body magnitudes,
/// used as the scale a cancelling sum is compared against.
struct Momentum {
  double mass = 0.0;
  Vec3 c = Vec3::Zero();
  Vec3 P = Vec3::Zero();
  Vec3 H = Vec3::Zero();
  std::vector<Vec3> P_b, H_b;  // each body's contribution
};

inline Momentum sumMomentum(const std::vector<BodyKinematics>& bodies) {
  Momentum m;
  for (const auto& b : bodies) {
    m.mass += b.mass;
    m.c += b.mass * b.p_WBcm;
  }
  m.c /= m.mass;
  for (const auto& b : bodies) {
    const Vec3 p = b.mass * b.v_WBcm;
    const Vec3 h = (b.p_WBcm - m.c).cross(p) + b.I_Bcm_W * b.w_WB;
    m.P_b.push_back(p);
    m.H_b.push_back(h);
    m.P += p;
    m.H += h;
  }
  return m;
}

inline Momentum momentumAt(const Model& model, Data& data, const RobotState& x) {
  setState(model, data, x);
  return sumMomentum(calcBodyKinematics(model, data));
}

}  // namespace trotlab::test
