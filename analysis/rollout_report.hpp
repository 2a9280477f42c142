#pragma once
// Metrics and output files of a rollout.
#include <filesystem>
#include <string>

#include "sim/rollout.hpp"

namespace trotlab {

struct LegPredictionStats {
  int touchdowns = 0;
  double rms_apex = 0.0, max_apex = 0.0;  ///< [m] horizontal error of the apex prediction
  double rms_mean = 0.0;                  ///< [m] RMS of the per-swing mean error
};

struct RolloutMetrics {
  double window_start = 0.0, window_end = 0.0;  ///< [s]
  double mean_vx = 0.0, mean_vy = 0.0;          ///< [m/s] horizontal frame
  double rms_velocity_error = 0.0, max_velocity_error = 0.0;  ///< |v_cmd - v|_xy [m/s]
  double rms_roll = 0.0, rms_pitch = 0.0, max_roll = 0.0, max_pitch = 0.0;  ///< [rad]
  double rms_height_error = 0.0;  ///< [m] trunk height vs nominal
  double rms_wl_force = 0.0, max_wl_force = 0.0;  ///< |w_l| applied [N]
  double rms_wl_moment = 0.0, max_wl_moment = 0.0;
  std::array<LegPredictionStats, kNumLegs> prediction;
};

/// Metrics over [from, to] (default: after settle and ramp to the end); a run that ended
/// before `from` is measured from its start.
RolloutMetrics calcRolloutMetrics(const RolloutResult& r, double nominal_height, double from,
                                  double to);

/// Writes DIR/<prefix>rollout.csv, <prefix>touchdowns.csv, <prefix>summary.yaml and
/// <prefix>rollout.png. Returns the summary text.
std::string writeRolloutOutputs(const std::filesystem::path& dir, const std::string& prefix,
                                const Model& model, const RolloutResult& r,
                                const RolloutSettings& s, const std::string& controller);

}  // namespace trotlab
