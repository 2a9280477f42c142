#pragma once
// The batch runner: fully specified rollouts (each a settings tree) run on a pool of
// threads, one immutable Model per robot shared by all, a Data, Plant and controller per
// run. Results do not depend on the number of threads.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/rollout_metrics.hpp"
#include "analysis/settings_tree.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

/// A rollout ready to run: everything its settings name, built and checked before any
/// thread starts (bad input is an InputError here, never on a worker).
struct RolloutJob {
  std::string label;
  Settings settings;  ///< the run's complete settings (`trotlab rollout --config` replays it)
  std::shared_ptr<const Model> model;
  std::shared_ptr<const Terrain> terrain;  ///< flat ground when settings.scenario is ""
  ControlConfiguration configuration;
  RolloutSettings rollout;  ///< settings.rollout with its pushes parsed
  std::vector<ConfigurationSwitch> switches;
  bool uses_mpc() const;    ///< the configuration or one of its switches runs the MPC
};

/// Builds jobs from settings, loading each robot and scenario once (shared by the jobs).
class RolloutJobBuilder {
 public:
  RolloutJob build(const Settings& settings, const std::string& label);

 private:
  std::map<std::string, std::shared_ptr<const Model>> models_;
  std::map<std::string, std::shared_ptr<const Terrain>> terrains_;
};

/// A finished run: its result (samples dropped unless kept) and its metrics.
struct RolloutOutcome {
  RolloutResult result;
  RolloutMetrics metrics;
  double wall_time = 0.0;  ///< [s] the whole run: plant and controller set-up, rollout, metrics
};

struct BatchOptions {
  int jobs = 1;               ///< worker threads
  bool keep_results = true;   ///< false: each result's samples are freed after on_done
  std::string progress_label; ///< "" = no progress; else shown on stderr when a terminal
  bool progress_summary = false;  ///< a one-line summary on stderr also when not a terminal
  /// Called once per finished run, serialised (never two at once), in completion order:
  /// for writing a run's files or a journal row while the batch goes on.
  std::function<void(std::size_t index, const RolloutJob&, const RolloutOutcome&)> on_done;
};

/// Runs one job on the calling thread.
RolloutOutcome runJob(const RolloutJob& job);

/// Runs every job; outcome i belongs to job i. The first error a run throws is rethrown
/// after the running ones have finished.
std::vector<RolloutOutcome> runBatch(const std::vector<RolloutJob>& jobs,
                                     const BatchOptions& options);

/// Sets the settings' `auto` keys (control/scaled_defaults.hpp, plant.time_step) to their
/// values for this robot; numbers stay as given.
void resolveRobotDefaults(const Model& model, Settings& s);

/// "FORCE@START+DURATION@frame:x,y,z", the text parsePush() reads.
std::string formatPush(const Push& p);

}  // namespace trotlab
