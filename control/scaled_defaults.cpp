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
      {"mpc.weight_input", "1/N^2", 1e-9, -2.0, 0.0, "1 / (m g)^2",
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

// The control task rate: HyQReal's 250 Hz scaled as 1 / L (a smaller robot's swing, contact
// and attitude dynamics are faster, its trunk lighter against its legs), to the nearest (in
// ratio) of 250, 500 and 1000 Hz, which every MPC rate that divides 250 Hz divides too.
constexpr double kReferenceTaskRate = 250.0;  // [Hz]
double calcTaskRate(const RobotScale& scale) {
  const double scaled = kReferenceTaskRate * kReferenceLegLength / scale.leg_length;
  double best = kReferenceTaskRate;
  for (double rate : {250.0, 500.0, 1000.0}) {
    if (std::abs(std::log(scaled / rate)) < std::abs(std::log(scaled / best))) best = rate;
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
  out.push_back({"control_rate", "Hz", kReferenceTaskRate, calcTaskRate(scale),
                 "1 / L, to the nearest of 250, 500, 1000 Hz"});
  for (const Law& law : laws()) {
    out.push_back({law.key, law.unit, law.reference, calcValue(law, scale), law.law});
  }
  return out;
}

void resolveScaledDefaults(const RobotScale& scale, ControllerSettings& s) {
  if (isAuto(s.task_rate)) s.task_rate = calcTaskRate(scale);
  for (const Law& law : laws()) {
    double& v = law.field(s);
    if (isAuto(v)) v = calcValue(law, scale);
  }
}

double calcSimilarSpeed(const RobotScale& scale, double v_ref) {
  return v_ref * std::sqrt(scale.leg_length / kReferenceLegLength);
}

}  // namespace trotlab
