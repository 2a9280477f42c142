#pragma once
// The metrics of one rollout: one flat, named, documented record (units in the names), the
// same in summary.yaml, the study tables and the sweep CSVs.
#include <array>
#include <string>
#include <vector>

#include "sim/rollout.hpp"

namespace trotlab {

/// Outcome metrics depend only on the settings (byte-identical across machines and thread
/// counts, unless mpc.latency = measured); compute metrics are timings of this machine.
enum class MetricKind { Outcome, Compute };

/// Foothold prediction error (4.3) over the touchdowns in the window: the horizontal
/// distance between the touchdown point predicted at the swing apex and the actual one.
struct PredictionStats {
  long touchdowns = 0;
  double rms = 0.0, max = 0.0;  ///< [m] apex prediction
  double rms_swing_mean = 0.0;  ///< [m] RMS of each swing's mean prediction error
};

struct RolloutMetrics {
  RolloutStatus status = RolloutStatus::Ok;
  std::string reason;            ///< why it fell or diverged ("" when ok)
  double end_time = 0.0;         ///< [s] simulated time reached
  double window_start = 0.0, window_end = 0.0;  ///< [s] the window the metrics cover
  double distance = 0.0;         ///< [m] horizontal trunk displacement, start to end
  double mean_vx = 0.0, mean_vy = 0.0;  ///< [m/s] horizontal frame
  // Tracking errors v_cmd - v (horizontal frame) and yaw-rate error: signed mean, RMS, max |.|.
  double mean_verr_x = 0.0, rms_verr_x = 0.0, max_verr_x = 0.0;
  double mean_verr_y = 0.0, rms_verr_y = 0.0, max_verr_y = 0.0;
  double mean_verr_yaw_rate = 0.0, rms_verr_yaw_rate = 0.0, max_verr_yaw_rate = 0.0;
  double mean_verr = 0.0, rms_verr = 0.0, max_verr = 0.0;  ///< |v_cmd - v|_xy [m/s]
  double rms_roll = 0.0, max_roll = 0.0, rms_pitch = 0.0, max_pitch = 0.0;  ///< [rad]
  double rms_height_error = 0.0, max_height_error = 0.0;  ///< [m] trunk height vs nominal
  double rms_wl_force = 0.0, max_wl_force = 0.0;    ///< |w_l| (5.26) [N]
  double rms_wl_moment = 0.0, max_wl_moment = 0.0;  ///< [N m]
  std::array<PredictionStats, kNumLegs> prediction;
  PredictionStats prediction_all;  ///< over every leg's touchdowns
  long torque_clips = 0, mapper_failures = 0;
  long mpc_solves = 0, mpc_failures = 0;
  // Set by the batch runner: the finish line (rollout.finish_x) and, on a terrain, the
  // foothold evaluations (4.2.2).
  bool crossed = false;             ///< not fallen and (no finish line or trunk reached it)
  long foothold_evaluations = 0;
  double mean_feasible_footholds = 0.0;  ///< feasible cells per evaluation [-]
  long no_feasible_foothold = 0;    ///< evaluations without a feasible cell
  // Compute (this machine): the MPC's build + solve time per solve, solves longer than
  // the MPC period, the rollout's wall time and the plant's share of it.
  double mpc_solve_time_median = 0.0, mpc_solve_time_p99 = 0.0, mpc_solve_time_max = 0.0;
  long mpc_overruns = 0;
  double wall_time = 0.0, real_time_factor = 0.0;
  double plant_time = 0.0, plant_real_time_factor = 0.0;

  bool fell() const { return status != RolloutStatus::Ok; }

  /// Visits every metric in a fixed order: v.word(name, text, doc), v.number(name, unit,
  /// value, doc, kind, present), v.count(name, value, doc, kind). `present` is false for a
  /// value that does not exist in this run (fall_time of a run that did not fall).
  template <class V>
  void visit(V& v) const {
    const MetricKind O = MetricKind::Outcome, C = MetricKind::Compute;
    v.word("status", toString(status), "ok | fell | diverged");
    v.number("fall_time", "s", end_time, "when it fell or diverged (empty: it did not)", O,
             fell());
    v.word("reason", reason, "why it fell or diverged");
    v.number("end_time", "s", end_time, "simulated time reached", O, true);
    v.number("window_start", "s", window_start, "metrics window start", O, true);
    v.number("window_end", "s", window_end, "metrics window end", O, true);
    v.number("distance", "m", distance, "horizontal trunk displacement, start to end", O, true);
    v.number("mean_vx", "m/s", mean_vx, "mean forward velocity (horizontal frame)", O, true);
    v.number("mean_vy", "m/s", mean_vy, "mean sideways velocity", O, true);
    v.number("mean_verr_x", "m/s", mean_verr_x, "mean of vx_cmd - vx", O, true);
    v.number("rms_verr_x", "m/s", rms_verr_x, "RMS of vx_cmd - vx", O, true);
    v.number("max_verr_x", "m/s", max_verr_x, "max |vx_cmd - vx|", O, true);
    v.number("mean_verr_y", "m/s", mean_verr_y, "mean of vy_cmd - vy", O, true);
    v.number("rms_verr_y", "m/s", rms_verr_y, "RMS of vy_cmd - vy", O, true);
    v.number("max_verr_y", "m/s", max_verr_y, "max |vy_cmd - vy|", O, true);
    v.number("mean_verr_yaw_rate", "rad/s", mean_verr_yaw_rate, "mean yaw-rate error", O, true);
    v.number("rms_verr_yaw_rate", "rad/s", rms_verr_yaw_rate, "RMS yaw-rate error", O, true);
    v.number("max_verr_yaw_rate", "rad/s", max_verr_yaw_rate, "max |yaw-rate error|", O, true);
    v.number("mean_verr", "m/s", mean_verr, "mean |v_cmd - v|_xy", O, true);
    v.number("rms_verr", "m/s", rms_verr, "RMS |v_cmd - v|_xy", O, true);
    v.number("max_verr", "m/s", max_verr, "max |v_cmd - v|_xy", O, true);
    v.number("rms_roll", "rad", rms_roll, "RMS roll", O, true);
    v.number("max_roll", "rad", max_roll, "max |roll|", O, true);
    v.number("rms_pitch", "rad", rms_pitch, "RMS pitch", O, true);
    v.number("max_pitch", "rad", max_pitch, "max |pitch|", O, true);
    v.number("rms_height_error", "m", rms_height_error, "RMS trunk height - nominal", O, true);
    v.number("max_height_error", "m", max_height_error, "max |trunk height - nominal|", O, true);
    v.number("rms_wl_force", "N", rms_wl_force, "RMS |w_l| force (5.26)", O, true);
    v.number("max_wl_force", "N", max_wl_force, "max |w_l| force", O, true);
    v.number("rms_wl_moment", "N*m", rms_wl_moment, "RMS |w_l| moment", O, true);
    v.number("max_wl_moment", "N*m", max_wl_moment, "max |w_l| moment", O, true);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const std::string l(kLegNames[leg]);
      const PredictionStats& p = prediction[leg];
      v.count(("touchdowns_" + l).c_str(), p.touchdowns, "touchdowns in the window", O);
      v.number(("rms_pred_error_" + l).c_str(), "m", p.rms,
               "RMS foothold prediction error at the apex (4.3)", O, true);
      v.number(("max_pred_error_" + l).c_str(), "m", p.max, "max foothold prediction error", O,
               true);
      v.number(("rms_pred_swing_mean_" + l).c_str(), "m", p.rms_swing_mean,
               "RMS of the per-swing mean prediction error", O, true);
    }
    v.count("touchdowns", prediction_all.touchdowns, "touchdowns of all legs", O);
    v.number("rms_pred_error", "m", prediction_all.rms, "RMS prediction error, all legs", O,
             true);
    v.number("max_pred_error", "m", prediction_all.max, "max prediction error, all legs", O,
             true);
    v.count("torque_clips", torque_clips, "joint torques clipped to their effort limit", O);
    v.count("mapper_failures", mapper_failures, "ticks the torque mapper QP failed", O);
    v.count("crossed", crossed ? 1 : 0, "1: not fallen and the trunk reached rollout.finish_x "
            "(or no finish line)", O);
    v.count("foothold_evaluations", foothold_evaluations, "heightmap evaluations (4.2.2)", O);
    v.number("mean_feasible_footholds", "-", mean_feasible_footholds,
             "feasible cells per evaluation", O, true);
    v.count("no_feasible_foothold", no_feasible_foothold, "evaluations with no feasible cell",
            O);
    v.count("mpc_solves", mpc_solves, "MPC solves", O);
    v.count("mpc_failures", mpc_failures, "MPC solves that failed (plan held or PD fallback)",
            O);
    v.number("mpc_solve_time_median", "s", mpc_solve_time_median,
             "MPC build + solve time, median", C, true);
    v.number("mpc_solve_time_p99", "s", mpc_solve_time_p99, "MPC build + solve time, p99", C,
             true);
    v.number("mpc_solve_time_max", "s", mpc_solve_time_max, "MPC build + solve time, max", C,
             true);
    v.count("mpc_overruns", mpc_overruns, "MPC solves longer than the MPC period", C);
    v.number("wall_time", "s", wall_time, "the rollout's wall time", C, true);
    v.number("real_time_factor", "-", real_time_factor, "simulated time / wall time", C, true);
    v.number("plant_time", "s", plant_time,
             "wall time in the plant: applying the controller's output and advancing (the rest is "
             "the controller and the loop)", C,
             true);
    v.number("plant_real_time_factor", "-", plant_real_time_factor,
             "simulated time / plant time", C, true);
  }
};

/// Metrics over [from, to] of a rollout run on a robot of nominal trunk height
/// `nominal_height` [m], with the MPC at `mpc_rate` [Hz] (0: no MPC). A run that ended
/// before `from` is measured over all it ran (never an inverted window, never zeros).
RolloutMetrics calcRolloutMetrics(const RolloutResult& r, double nominal_height, double from,
                                  double to, double mpc_rate = 0.0);

/// Metrics over the run's own window (after settle and ramp, to its end).
RolloutMetrics calcRolloutMetrics(const RolloutResult& r, double nominal_height,
                                  double mpc_rate = 0.0);

/// The metric names as CSV headers ("rms_verr[m/s]"), of the kinds asked for.
std::vector<std::string> metricHeaders(bool outcome = true, bool compute = true);
/// One CSV row's cells, in the order of metricHeaders(outcome, compute).
std::vector<std::string> metricCells(const RolloutMetrics& m, bool outcome = true,
                                     bool compute = true);
/// The metrics as YAML lines "name: value  # [unit] doc".
std::string formatMetricsYaml(const RolloutMetrics& m);

}  // namespace trotlab
