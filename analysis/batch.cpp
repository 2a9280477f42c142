#include "analysis/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "control/scaled_defaults.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "core/parse.hpp"
#include "core/progress.hpp"
#include "terrain/scenario.hpp"

namespace trotlab {

bool RolloutJob::uses_mpc() const {
  return configuration.mpc ||
         std::any_of(switches.begin(), switches.end(),
                     [](const ConfigurationSwitch& w) { return w.configuration.mpc; });
}

namespace {
std::vector<ControlConfiguration> configurations(const RolloutJob& job) {
  std::vector<ControlConfiguration> c{job.configuration};
  for (const auto& w : job.switches) c.push_back(w.configuration);
  return c;
}
}  // namespace

void resolveRobotDefaults(const Model& model, Settings& s) {
  resolveScaledDefaults(calcRobotScale(model), s.control);
  resolvePlantDefaults(model, s.plant);
}

std::string formatPush(const Push& p) {
  auto n = [](double v) { return formatShortestNumber(v); };
  return n(p.magnitude) + "@" + n(p.start) + "+" + n(p.duration) + "@" +
         (p.body_frame ? "body:" : "world:") + n(p.direction.x()) + "," + n(p.direction.y()) +
         "," + n(p.direction.z());
}

RolloutJob RolloutJobBuilder::build(const Settings& st, const std::string& label) {
  RolloutJob job;
  job.label = label;
  job.settings = st;
  job.rollout = st.rollout;
  job.rollout.pushes.clear();
  for (const auto& p : st.pushes) job.rollout.pushes.push_back(parsePush(p));
  try {
    job.configuration = findConfiguration(st.controller);
  } catch (const InputError& e) {
    throw InputError(std::string("controller: ") + e.what());
  }
  for (const auto& sw : st.switches) {
    const auto at = sw.find('@');
    if (at == std::string::npos) {
      throw InputError("switches '" + sw + "': expected CONFIG@TIME, e.g. C2@3.0 [s]");
    }
    ConfigurationSwitch w;
    w.t = parseDouble("switches '" + sw + "' time", sw.substr(at + 1));
    try {
      w.configuration = findConfiguration(sw.substr(0, at));
    } catch (const InputError& e) {
      throw InputError("switches '" + sw + "': " + e.what());
    }
    job.switches.push_back(w);
  }
  const RolloutSettings& rs = job.rollout;
  if (!job.uses_mpc() && (rs.log_mpc || rs.export_qp_at >= 0.0)) {
    throw InputError(std::string(rs.log_mpc ? "--mpc-log (rollout.log_mpc)"
                                            : "--export-qp (rollout.export_qp_at)") +
                     " has no effect: controller " + st.controller +
                     " and its switches do not run the MPC (C4-C7 do)");
  }
  if (rs.export_qp_at >= 0.0 && rs.export_qp_at > rs.settle + rs.duration) {
    throw InputError("--export-qp (rollout.export_qp_at) = " + fmt(rs.export_qp_at) +
                     " s is after the end of the run (" + fmt(rs.settle + rs.duration) + " s)");
  }
  findGaitSequence(st.control.gait.sequence);
  auto& model = models_[st.robot];
  if (!model) model = Model::load(st.robot);
  job.model = model;
  resolveRobotDefaults(*model, job.settings);  // the run's settings hold numbers only
  if (!st.scenario.empty()) {
    auto& terrain = terrains_[st.scenario];
    if (!terrain) terrain = loadScenario(st.scenario);
    job.terrain = terrain;
  } else {
    job.terrain = std::make_shared<FlatTerrain>();
  }
  // What the controller's constructor would refuse, refused here, on this thread.
  for (const ControlConfiguration& c : configurations(job)) {
    const std::string error = findControllerSettingsError(job.settings.control, c);
    if (!error.empty()) throw InputError(error);
  }
  PlantSettings plant = job.settings.plant;
  checkSettings(plant, "plant.");
  if (const std::string error = findPlantSettingsError(*model, plant); !error.empty()) {
    throw InputError(error);
  }
  RolloutSettings rollout = job.rollout;
  checkSettings(rollout, "rollout.");
  return job;
}

namespace {
RolloutOutcome execute(const RolloutJob& job, bool show_progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const Settings& st = job.settings;
  const std::unique_ptr<Plant> plant_ptr = makePlant(job.model, job.terrain, st.plant);
  Plant& plant = *plant_ptr;
  LocomotionController controller(job.model, job.configuration, st.control,
                                  findGaitSequence(st.control.gait.sequence));
  std::shared_ptr<const FootholdAdjusterStats> footholds;
  if (!st.scenario.empty()) {
    FootholdEvaluationSettings fs = st.footholds;
    fs.step_height = st.control.gait.step_height;  // one key: gait.step_height
    footholds = setupTerrainAwareness(controller, job.model, job.terrain, fs, st.swing_reach);
  }
  RolloutOutcome out;
  const RolloutResult& r = out.result =
      runRollout(plant, controller, job.rollout, job.switches, show_progress);
  RolloutMetrics& m = out.metrics = calcRolloutMetrics(
      r, job.model->getNominalTrunkHeight(), job.uses_mpc() ? st.control.mpc.rate : 0.0);
  const double finish = job.rollout.finish_x;
  m.crossed = !m.fell() && (finish <= 0.0 || (!r.samples.empty() &&
                                              r.samples.back().x.p_WB.x() >= finish));
  if (footholds) {
    m.foothold_evaluations = footholds->evaluations;
    m.no_feasible_foothold = footholds->none_feasible;
    m.mean_feasible_footholds =
        footholds->evaluations ? double(footholds->feasible_cells) / footholds->evaluations : 0.0;
  }
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

RolloutOutcome runJob(const RolloutJob& job) { return execute(job, true); }

std::vector<RolloutOutcome> runBatch(const std::vector<RolloutJob>& jobs,
                                     const BatchOptions& options) {
  std::vector<RolloutOutcome> outcomes(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::size_t next = 0;
  long done = 0, failed = 0;
  std::mutex queue, report;
  std::unique_ptr<BatchProgress> progress;
  if (!options.progress_label.empty()) {
    progress = std::make_unique<BatchProgress>(options.progress_label,
                                               static_cast<long>(jobs.size()),
                                               options.progress_summary);
  }
  std::atomic<bool> stop{false};
  auto worker = [&] {
    while (!stop) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(queue);
        if (next >= jobs.size()) return;
        i = next++;
      }
      try {
        outcomes[i] = execute(jobs[i], false);
        std::lock_guard<std::mutex> lock(report);
        if (options.on_done) options.on_done(i, jobs[i], outcomes[i]);
        if (!options.keep_results) outcomes[i].result = RolloutResult{};
        ++done;
        failed += outcomes[i].metrics.fell();
        if (progress) progress->update(done, failed);
      } catch (...) {
        errors[i] = std::current_exception();
        stop = true;
      }
    }
  };
  const int n = std::max(1, std::min<int>(options.jobs, static_cast<int>(jobs.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  if (progress) progress->finish();
  return outcomes;
}

}  // namespace trotlab
