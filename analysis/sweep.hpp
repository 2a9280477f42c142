#pragma once
// Parameter sweeps: a spec (base settings, scenarios, robots, controllers, seeds and the
// swept keys of the settings tree) expanded into fully specified rollouts, run by the batch
// runner with a journal that makes them resumable and shardable.
//
// The spec (YAML):
//   base: other.yaml                  # optional settings file (paths relative to the spec)
//   settings: {rollout: {duration: 6}, mpc: {latency: 0.01}}   # optional overrides of it
//   scenarios:                        # optional; default one scenario "default"
//     - {name: flat}
//     - {name: push, set: {pushes: ["700@3+0.1"], rollout.duration: 6}}
//   robots: [hyq, hyqreal]            # default: settings.robot
//   controllers: [C5]                 # default: settings.controller
//   seeds: [1, 2, 3]                  # or trials: 3 (= seeds 1..3); default [0]
//   start_offset: {y: 0.05, yaw: 0.05}   # seed s > 0: start y, yaw offset uniform in +-these
//   parameters:
//     grid: {mpc.samples: [10, 20, 40], mpc.horizon_cycles: [1, 2]}   # every combination
//     zip: [{mpc.rate: [25, 50], control_rate: [250, 500]}]   # keys varied together
//     random: {count: 20, seed: 1, ranges: {mpc.weight_input: {min: 1e-9, max: 1e-5, scale: log}}}
//     lhs: {...as random, Latin hypercube}
//     points: {keys: [a, b], values: [[1, 2], [3, 4]]}   # an explicit list (optionally
//             axes: [[a], [b]], sampled_axis: -1: how the points are laid out, for plots)
//   plot: {metrics: [rms_verr, rms_pitch, rms_pred_error], x: KEY, y: KEY}
// The points are the product of the grid, each zip group and the sampled (random, lhs or
// explicit) points. Runs: point x scenario x robot x controller x seed, in that order.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/settings_tree.hpp"
#include "analysis/spec_reading.hpp"

namespace trotlab {

struct SweepSpec {
  using Scenario = SpecScenario;
  Settings base;  ///< base file + settings overrides, paths resolved
  std::vector<Scenario> scenarios;
  std::vector<std::string> robots, controllers;
  std::vector<int> seeds;
  double offset_y = 0.05, offset_yaw = 0.05;  ///< [m], [rad]
  std::vector<std::string> keys;                 ///< swept keys, in column order
  std::vector<std::string> units;                ///< their units ("-" when none)
  std::vector<std::vector<std::string>> points;  ///< per point: one value text per key
  /// The points' axes (indices into keys): a grid key, a zip group (keys that move
  /// together) or the sampled keys (random, lhs, explicit points: axis `sampled_axis`).
  /// The plots draw over the first one (lines) or two (heatmaps) axes; plot: {x, y} puts
  /// the axes of those keys first.
  std::vector<std::vector<std::size_t>> axes;
  int sampled_axis = -1;
  std::vector<std::string> plot_metrics;
  std::string text;  ///< the canonical spec (complete base tree, expanded points)
  std::string hash;  ///< SHA-256 of text: identifies the sweep for resume and merge
};

/// Reads and checks a spec; InputError naming the key and what is allowed. `sets`:
/// KEY=VALUE assignments (--set) applied to the base tree after the spec's settings.
SweepSpec loadSweepSpec(const std::filesystem::path& file,
                        const std::vector<std::string>& sets = {});

struct SweepRun {
  std::size_t index = 0, point = 0, scenario = 0, robot = 0, controller = 0;
  int seed = 0;
  Settings settings;
  std::string key;  ///< hash of the run's fully resolved settings
};

/// Every run of the spec, in canonical order.
std::vector<SweepRun> expandSweep(const SweepSpec& spec);

struct SweepOptions {
  int jobs = 1;
  int shard = 1, shards = 1;  ///< run every shards-th run, starting with run shard - 1
  bool resume = false;
  bool keep_runs = false;     ///< write each run's rollout files into DIR/runs/
};

/// Runs the sweep (or its shard) into `dir`: the journal sweep_journal.csv as runs finish,
/// then sweep_runs.csv, sweep_timing.csv and, for a whole sweep, sweep_points.csv, the
/// plots and settings.yaml (last). Returns a one-paragraph summary.
std::string runSweep(const SweepSpec& spec, const std::filesystem::path& dir,
                     const SweepOptions& options);

/// Merges the journals of shard folders of one spec into `dir` (as runSweep of the whole
/// sweep would have written it); InputError if specs differ or runs are missing.
std::string mergeSweeps(const std::vector<std::filesystem::path>& shards,
                        const std::filesystem::path& dir);

}  // namespace trotlab
