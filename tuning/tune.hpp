#pragma once
// Tuning gains and weights against simulated trot rollouts: a spec (base settings,
// parameters with bounds and scales, an objective of weighted rollout metrics over scenarios
// and seeds, constraints, the NLopt algorithm and its budget, held-out validation), the
// rollout objective on the batch runner with an evaluation cache (resume), and the outputs.
//
// The spec (YAML):
//   base: FILE | settings: {TREE}               # the runs' base tree (controller, robot, ...)
//   scenarios: [{name, set: {KEY: VALUE}}]      # e.g. flat, pushes; default one "default"
//   seeds: [1, 2] | trials: N                   # start offsets as in a sweep (start_offset)
//   parameters:
//     - {key: mpc.weight_orientation, min: 0.01, max: 100, scale: log, init: 1}
//     - {keys: [legs.stance_kp, ...], min: .., max: ..}      # tied: moved together
//   objective:
//     metrics: {rms_verr: 1, rms_pitch: 0.5}    # weights (scaled to sum 1); each metric
//                                               # over its initial value: the start costs 1
//     fall_penalty: 10                          # a fall: this + the fraction missed
//   constraints: [{metric: mpc_solve_time_p99, max: 0.04}, {metric: fall_rate, max: 0}]
//   algorithm: {name: LN_BOBYQA, local: LN_BOBYQA, max_evals: 60, max_time: 0,
//               xtol_rel: 1e-4, ftol_rel: 1e-6, seed: 1}
//   validation: {scenarios: [...], seeds: [...]}  # held out: initial vs best
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/rollout_metrics.hpp"
#include "analysis/settings_tree.hpp"
#include "analysis/spec_reading.hpp"
#include "tuning/tuner.hpp"

namespace trotlab {

struct TuneSpec {
  Settings base;
  std::vector<SpecScenario> scenarios, validation_scenarios;
  std::vector<int> seeds, validation_seeds;
  double offset_y = 0.05, offset_yaw = 0.05;
  std::vector<TuneParameter> parameters;
  std::vector<std::string> units;  ///< of each parameter's first key
  std::vector<std::pair<std::string, double>> objective;  ///< metric, weight
  double fall_penalty = 10.0;  ///< a fallen run's cost (+ the fraction of the run it missed)
  std::vector<std::pair<std::string, double>> constraints;  ///< metric, max
  TunerSettings tuner;
  std::string text, hash;  ///< canonical spec and its SHA-256
};

/// Reads and checks a spec. `sets`: --set on the base tree; `max_evals` / `max_time` >= 0
/// and a non-empty `algorithm` override the spec's (the flags).
TuneSpec loadTuneSpec(const std::filesystem::path& file, const std::vector<std::string>& sets,
                      int max_evals = -1, double max_time = -1.0,
                      const std::string& algorithm = "");

/// A run's cost in the objective (5 metrics, weights w, normalisers m0): a standing run
/// costs min(sum w_k m_k / m0_k, P), a fallen one P + the fraction of the run it missed, so
/// that every fallen run ranks after every standing one. m0_k <= 0: the metric itself.
double calcRunCost(const std::vector<double>& metrics, const std::vector<double>& m0,
                   const std::vector<double>& weights, double penalty, bool fell,
                   double missing_fraction);

struct TuneOptions {
  int jobs = 1;
  bool resume = false;
};

/// Tunes into `dir`: tune_log.csv, tune_runs.csv, best.yaml, validation.csv, tune.png,
/// settings.yaml (last); the evaluation cache tune_cache.csv as runs finish. Returns the
/// summary text.
std::string runTuning(const TuneSpec& spec, const std::filesystem::path& dir,
                      const TuneOptions& options);

}  // namespace trotlab
