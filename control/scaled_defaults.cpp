#include "control/scaled_defaults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

namespace trotlab {

namespace {

struct Law {
  const char* key;
  const char* unit;
  double reference;      ///< HyQReal's value
  double mass_exponent;  ///< b
  double length_exponent;  ///< a
  const char* law;
  std::function<double&(ControllerSettings&)> field;
};

// The one table of scaled keys.
const std::vector<Law>& laws() {
  static const std::vector<Law> table{
      {"gait.step_frequency", "Hz", 1.4, 0.0, -0.5, "sqrt(g / L)",
       [](ControllerSettings& s) -> double& { return s.gait.step_frequency; }},
      {"gait.step_height", "m", 0.10, 0.0, 1.0, "L",
       [](ControllerSettings& s) -> double& { return s.gait.step_height; }},
      {"legs.swing_frequency", "rad/s", 40.0, 0.0, -0.5, "sqrt(g / L)",
       [](ControllerSettings& s) -> double& { return s.legs.swing_frequency; }},
      {"legs.stance_kp", "N*m/rad", 60.0, 1.0, 1.0, "m g L",
       [](ControllerSettings& s) -> double& { return s.legs.stance_kp; }},
      {"legs.stance_kd", "N*m*s/rad", 4.0, 1.0, 1.5, "m g L sqrt(L / g)",
       [](ControllerSettings& s) -> double& { return s.legs.stance_kd; }},
      {"mapper.f_min", "N", 10.0, 1.0, 0.0, "m g",
       [](ControllerSettings& s) -> double& { return s.mapper.f_min; }},
      {"mapper.f_max", "N", 2000.0, 1.0, 0.0, "m g",
       [](ControllerSettings& s) -> double& { return s.mapper.f_max; }},
      {"mpc.weight_input", "1/N^2", 1e-9, -2.0, 0.0,
       "1 / (m g)^2, x (dt_ref / dt_s)^2 where the MPC samples finer than dt_ref = 1 / (10 f_s)",
       [](ControllerSettings& s) -> double& { return s.mpc.weight_input; }},
  };
  return table;
}

/// x to 3 significant digits, as the decimal it prints as (the reference robot gets its
/// reference values bit for bit).
double roundToSignificant(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) return x;
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", x);
  return std::strtod(text, nullptr);
}

// The control and MPC rates: HyQReal's 250 Hz and 25 Hz times the one of 1, 2, 4 nearest (in
// ratio) to (L_HyQReal / L)^2, so that the MPC rate keeps dividing the control rate. Not a
// similarity law (that would be sqrt(g / L)): a small robot's trunk is light against its
// legs and turns fast under a held force, and needs shorter holds and replans than its
// Froude number says.
constexpr double kReferenceTaskRate = 250.0;  // [Hz]
constexpr double kReferenceMpcRate = 25.0;    // [Hz]
double calcRateFactor(const RobotScale& scale) {
  const double scaled = std::pow(kReferenceLegLength / scale.leg_length, 2.0);
  double best = 1.0;
  for (double f : {1.0, 2.0, 4.0}) {
    if (std::abs(std::log(scaled / f)) < std::abs(std::log(scaled / best))) best = f;
  }
  return best;
}

double calcValue(const Law& law, const RobotScale& scale) {
  return roundToSignificant(law.reference * std::pow(scale.mass / kReferenceMass, law.mass_exponent) *
                            std::pow(scale.leg_length / kReferenceLegLength, law.length_exponent));
}

}  // namespace

std::vector<ScaledDefault> calcScaledDefaults(const RobotScale& scale) {
  std::vector<ScaledDefault> out;
  out.push_back({"control_rate", "Hz", kReferenceTaskRate,
                 kReferenceTaskRate * calcRateFactor(scale), "1 / L^2, nearest of x1, x2, x4"});
  out.push_back({"mpc.rate", "Hz", kReferenceMpcRate, kReferenceMpcRate * calcRateFactor(scale),
                 "1 / L^2, nearest of x1, x2, x4"});
  for (const Law& law : laws()) {
    out.push_back({law.key, law.unit, law.reference, calcValue(law, scale), law.law});
  }
  return out;
}

double calcInputWeightSamplingFactor(const ControllerSettings& s) {
  const double f_s = s.gait.step_frequency;
  if (isAuto(f_s) || !(f_s > 0.0) || s.mpc.samples < 1 || s.mpc.horizon_cycles < 1) return 1.0;
  const double horizon = s.mpc.horizon_cycles / f_s;
  const double dt_s = horizon / std::max(1.0, findMpcSampleCount(s.mpc, horizon));
  const double dt_ref = 2.0 / (20.0 * f_s);  // the thesis: N = 20 over two cycles
  // (The thesis sampling itself, computed two ways, must give exactly 1.)
  return dt_s < dt_ref * (1.0 - 1e-9) ? (dt_ref / dt_s) * (dt_ref / dt_s) : 1.0;
}

void resolveScaledDefaults(const RobotScale& scale, ControllerSettings& s) {
  const bool input_weight_auto = isAuto(s.mpc.weight_input);
  if (isAuto(s.task_rate)) s.task_rate = kReferenceTaskRate * calcRateFactor(scale);
  if (isAuto(s.mpc.rate)) s.mpc.rate = kReferenceMpcRate * calcRateFactor(scale);
  for (const Law& law : laws()) {
    double& v = law.field(s);
    if (isAuto(v)) v = calcValue(law, scale);
  }
  if (input_weight_auto) s.mpc.weight_input *= calcInputWeightSamplingFactor(s);
}

double calcSimilarSpeed(const RobotScale& scale, double v_ref) {
  return v_ref * std::sqrt(scale.leg_length / kReferenceLegLength);
}

}  // namespace trotlab
