#pragma once
// Defaults that scale with the robot. The controller's gains and gait were tuned on HyQReal;
// for any robot, a key left `auto` takes HyQReal's value moved by dynamic similarity (equal
// Froude number: lengths scale as the leg length L, times as sqrt(L / g), forces as the
// weight m g), rounded to 3 significant digits:
//   value = value_HyQReal (m / m_HyQReal)^b (L / L_HyQReal)^a;
// the control and MPC rates (HyQReal's 250 and 25 Hz) are multiplied by the one of 1, 2, 4
// nearest to (L_HyQReal / L)^2 instead.
// The table of keys, reference values and exponents is written once, in scaled_defaults.cpp;
// `trotlab robot check` prints it for a robot, and any key set to a number overrides it.
#include <string>
#include <vector>

#include "control/locomotion_controller.hpp"
#include "models/robot_scale.hpp"

namespace trotlab {

/// The reference robot of the scaling (HyQReal): mass [kg] and leg length [m].
inline constexpr double kReferenceMass = 130.0;
inline constexpr double kReferenceLegLength = 0.74;
/// The reference forward speed [m/s] (HyQReal's trot in the studies), for
/// calcSimilarSpeed.
inline constexpr double kReferenceSpeed = 0.5;

struct ScaledDefault {
  std::string key;   ///< dotted settings key
  std::string unit;
  double reference;  ///< HyQReal's value
  double value;      ///< this robot's
  std::string law;   ///< "m g L", "sqrt(g / L)", ...
};

/// Every scaled key with its value for a robot of this size.
std::vector<ScaledDefault> calcScaledDefaults(const RobotScale& scale);

/// The factor on an `auto` MPC input weight K for the sampling of `s` (its step frequency
/// resolved): (dt_ref / dt_s)^2 where the MPC samples finer than the thesis' N = 20 over
/// two gait cycles (dt_ref = 1 / (10 f_s)), else 1. The thesis' K was tuned at that sampling,
/// whose holds limit the plan's bandwidth; sampled finer, the plan tends to the continuous
/// LQR of its weights, whose attitude loop at that K is far faster than a 25 Hz MPC with a
/// solve's latency can hold. The raised K keeps the loop near the reference sampling's.
double calcInputWeightSamplingFactor(const ControllerSettings& s);

/// Sets every `auto` key of `s` to its value for this robot (numbers stay as given); an
/// `auto` input weight also takes calcInputWeightSamplingFactor.
void resolveScaledDefaults(const RobotScale& scale, ControllerSettings& s);

/// The forward speed of equal Froude number v^2 / (g L) as HyQReal's at `v_ref` [m/s].
double calcSimilarSpeed(const RobotScale& scale, double v_ref = kReferenceSpeed);

}  // namespace trotlab
