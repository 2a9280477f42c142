#include "analysis/studies.hpp"

#include <cstdio>
#include <cmath>
#include <cstdarg>
#include <functional>
#include <mutex>
#include <thread>

#include "analysis/plot.hpp"
#include "analysis/settings_file.hpp"
#include "analysis/settings_tree.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "control/terrain_awareness.hpp"
#include "terrain/scenario.hpp"

#include <random>

namespace trotlab {

namespace {

struct Run {
  std::string robot, config, label;
  std::shared_ptr<const Model> model;
  RolloutSettings rollout;
  std::vector<ConfigurationSwitch> switches;
  RolloutResult result;
  std::shared_ptr<const Terrain> terrain;  ///< null: flat ground
  std::string robot_spec;                  ///< as given: a shipped name or a URDF path
};

/// The settings of one run as a rollout's (`trotlab rollout --config` replays it).
Settings runSettings(const Settings& st, const Run& run) {
  Settings r = st;
  r.robot = run.robot_spec;
  r.controller = run.config;
  r.rollout = run.rollout;
  r.scenario = run.terrain ? st.scenario : "";
  r.pushes.clear();
  for (const Push& p : run.rollout.pushes) {
    r.pushes.push_back(formatShortestNumber(p.magnitude) + "@" + formatShortestNumber(p.start) + "+" +
                       formatShortestNumber(p.duration) + "@" + (p.body_frame ? "body:" : "world:") +
                       formatShortestNumber(p.direction.x()) + "," + formatShortestNumber(p.direction.y()) +
                       "," + formatShortestNumber(p.direction.z()));
  }
  r.rollout.pushes.clear();  // given as text above
  r.switches.clear();
  for (const auto& sw : run.switches) {
    r.switches.push_back(sw.configuration.name + "@" + formatShortestNumber(sw.t));
  }
  return r;
}

/// Writes a run's rollout outputs and its settings (DIR/<label>_settings.yaml).
void writeRunOutputs(const std::filesystem::path& dir, const Settings& st, const Run& run,
                     const std::string& started, const std::string& controller_text) {
  writeRolloutOutputs(dir, run.label + "_", *run.model, run.result, run.rollout, controller_text);
  writeSettingsFile(dir, runSettings(st, run), kRolloutSections, started, {run.robot_spec},
                    run.label + "_settings.yaml");
}

// Space-separated lists for plots/*.gp: the rollout CSV of every run that `take` accepts
// and its label in the plot.
struct PlotInputs {
  std::string csvs, names;
};
PlotInputs collectPlotInputs(const std::vector<Run>& runs, const std::filesystem::path& dir,
                             const std::function<std::string(const Run&)>& name,
                             const std::function<bool(const Run&)>& take = {}) {
  PlotInputs in;
  for (const Run& run : runs) {
    if (take && !take(run)) continue;
    in.csvs += (in.csvs.empty() ? "" : " ") + (dir / (run.label + "_rollout.csv")).string();
    in.names += (in.names.empty() ? "" : " ") + name(run);
  }
  return in;
}

void executeRun(Run& run, const StudyBase& base) {
  const ControllerSettings& cs = base.controller;
  const std::shared_ptr<const Terrain> terrain =
      run.terrain ? run.terrain : std::make_shared<FlatTerrain>();
  Plant plant(run.model, terrain, base.plant);
  LocomotionController controller(run.model, findConfiguration(run.config), cs,
                                  findGaitSequence(cs.gait.sequence));
  if (run.terrain) setupTerrainAwareness(controller, run.model, run.terrain, base.footholds,
                                        base.swing_reach);
  run.result = runRollout(plant, controller, run.rollout, run.switches);
}

// Runs independent rollouts on `jobs` threads; results do not depend on the thread count.
void executeAll(std::vector<Run>& runs, const StudyBase& base, const StudySettings& s) {
  std::vector<std::exception_ptr> errors(runs.size());
  std::size_t next = 0;
  std::mutex m;
  auto worker = [&] {
    while (true) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(m);
        if (next >= runs.size()) return;
        i = next++;
      }
      try {
        executeRun(runs[i], base);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const int n = std::max(1, std::min<int>(s.jobs, static_cast<int>(runs.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

RolloutSettings baseRollout(const StudyBase& base, double duration) {
  RolloutSettings r = base.rollout;
  r.duration = duration;
  return r;
}

std::string tableRow(const char* fmt_, ...) __attribute__((format(printf, 1, 2)));
std::string tableRow(const char* fmt_, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt_);
  std::vsnprintf(buf, sizeof buf, fmt_, ap);
  va_end(ap);
  return buf;
}

}  // namespace

StudyBase makeStudyBase(const Settings& st) {
  StudyBase b;
  b.controller = st.control;
  b.plant = st.plant;
  b.rollout = st.rollout;
  b.footholds = st.footholds;
  b.footholds.step_height = st.control.gait.step_height;
  b.swing_reach = st.swing_reach;
  return b;
}

std::string runCompensationStudy(const std::vector<std::string>& robots, const Settings& st,
                                 const std::filesystem::path& dir) {
  const std::string started = nowUtc();
  const StudyBase base = makeStudyBase(st);
  const StudySettings& s = st.study;
  const std::vector<std::string> configs = configurationNames();
  std::vector<Run> runs;
  for (const auto& robot : robots) {
    const auto model = Model::load(robot);
    for (const auto& c : configs) {
      Run r{model->name(), c, model->name() + "_" + c, model, baseRollout(base, base.rollout.duration), {}, {},
            nullptr, robot};
      runs.push_back(std::move(r));
    }
    // The thesis' protocol: one continuous trot switching C1 -> C2 -> ... -> C6.
    Run p{model->name(), "C1", model->name() + "_protocol", model,
          baseRollout(base, s.segment * configs.size()), {}, {}, nullptr, robot};
    for (std::size_t i = 1; i < configs.size(); ++i) {
      p.switches.push_back({p.rollout.settle + s.segment * i, findConfiguration(configs[i])});
    }
    runs.push_back(std::move(p));
  }
  executeAll(runs, base, s);

  ensureOutputDirectory(dir);
  CsvWriter csv(dir / "compensation_summary.csv",
                {"robot", "run", "configuration", "components", "status", "t_from[s]",
                 "t_to[s]", "rms_verr[m/s]", "max_verr[m/s]", "rms_roll[rad]", "rms_pitch[rad]",
                 "rms_wl_force[N]", "max_wl_force[N]", "rms_wl_moment[N*m]",
                 "max_wl_moment[N*m]", "mean_vx[m/s]"});
  std::string text = tableRow("%-8s %-9s %-4s %-14s %-6s %9s %9s %9s %9s %9s %9s %9s\n",
                              "robot", "run", "cfg", "components", "status", "rmsVerr",
                              "maxVerr", "rmsRoll", "rmsPitch", "rms|wl|", "max|wl|", "meanVx");
  auto addRow = [&](const Run& run, const std::string& config, const std::string& kind,
                    double from, double to) {
    const RolloutMetrics m =
        calcRolloutMetrics(run.result, run.model->getNominalTrunkHeight(), from, to);
    const std::string status = run.result.end_time + 1e-9 < to ? run.result.status : "ok";
    const std::string comp = findConfiguration(config).describe();
    csv.rowCells({run.robot, kind, config, comp, status, formatNumber(from, 6),
                  formatNumber(to, 6), formatNumber(m.rms_velocity_error, 6),
                  formatNumber(m.max_velocity_error, 6), formatNumber(m.rms_roll, 6),
                  formatNumber(m.rms_pitch, 6), formatNumber(m.rms_wl_force, 6),
                  formatNumber(m.max_wl_force, 6), formatNumber(m.rms_wl_moment, 6),
                  formatNumber(m.max_wl_moment, 6), formatNumber(m.mean_vx, 6)});
    text += tableRow("%-8s %-9s %-4s %-14s %-6s %9.4f %9.4f %9.5f %9.5f %9.2f %9.2f %9.4f\n",
                     run.robot.c_str(), kind.c_str(), config.c_str(), comp.c_str(),
                     status.c_str(), m.rms_velocity_error, m.max_velocity_error, m.rms_roll,
                     m.rms_pitch, m.rms_wl_force, m.max_wl_force, m.mean_vx);
  };
  for (const Run& run : runs) {
    if (run.switches.empty()) {
      addRow(run, run.config, "separate", run.result.metrics_start,
             run.rollout.settle + run.rollout.duration);
    } else {
      for (std::size_t i = 0; i < configs.size(); ++i) {
        const double t0 = run.rollout.settle + s.segment * i +
                          (i == 0 ? std::max(run.rollout.ramp, s.transition) : s.transition);
        addRow(run, configs[i], "protocol", t0, run.rollout.settle + s.segment * (i + 1) - 1e-6);
      }
    }
  }
  for (Run& run : runs) {
    writeRunOutputs(dir, st, run, started, run.switches.empty() ? run.config : "protocol C1-C6");
  }
  csv.commit();  // the summary after every per-run file
  for (const auto& robot : robots) {
    const std::string name = Model::load(robot)->name();
    const PlotInputs in = collectPlotInputs(
        runs, dir, [](const Run& r) { return r.config; },
        [&](const Run& r) { return r.robot == name && r.switches.empty(); });
    renderPlot("compensation.gp",
               {{"csvs", in.csvs}, {"names", in.names},
                {"title", name + ": velocity error, C1-C6"}},
               dir / ("compensation_" + name + ".png"));
  }
  return text;
}

std::string runTerrainStudy(const std::vector<std::string>& robots, const Settings& st,
                            const std::filesystem::path& dir) {
  const std::string started = nowUtc();
  const StudyBase base = makeStudyBase(st);
  const StudySettings& s = st.study;
  const std::vector<std::string>& configs = st.controllers;
  const std::filesystem::path scenario = st.scenario;
  require(!st.scenario.empty(), "scenario: the terrain study needs a scenario file");
  require(!configs.empty(), "controllers: at least one configuration is needed (e.g. C1, C5)");
  require(!robots.empty(), "robot: at least one robot is needed");
  const std::shared_ptr<const Terrain> terrain = loadScenario(scenario);
  std::mt19937 rng(static_cast<unsigned>(s.seed));
  const int trials = s.trials;
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Vec3> starts;
  for (int k = 0; k < trials; ++k) {
    // Drawn in sequence: the order of evaluation of two draws in one argument list is
    // unspecified, and the starts must not depend on the compiler.
    const double y = 0.05 * U(rng);
    const double yaw = 0.05 * U(rng);
    starts.push_back(Vec3(0.0, y, yaw));
  }
  std::vector<Run> runs;
  for (const auto& robot : robots) {
    const auto model = Model::load(robot);
    for (const auto& c : configs) {
      for (int k = 0; k < trials; ++k) {
        Run r{model->name(), c, model->name() + "_terrain_" + c + "_" + std::to_string(k),
              model, baseRollout(base, base.rollout.duration), {}, {}, terrain, robot};
        r.rollout.start = base.rollout.start + starts[k];
        runs.push_back(std::move(r));
      }
    }
  }
  executeAll(runs, base, s);
  ensureOutputDirectory(dir);
  CsvWriter csv(dir / "terrain_summary.csv",
                {"robot", "configuration", "trial", "status", "crossed[-]", "end_time[s]",
                 "distance[m]", "mean_vx[m/s]", "rms_pitch[rad]", "max_pitch[rad]",
                 "height_std[m]", "max_prediction_error[m]", "reason"});
  std::string text = tableRow("%-8s %-4s %5s %-8s %7s %8s %8s %9s %9s %9s %9s\n", "robot",
                              "cfg", "trial", "status", "crossed", "dist[m]", "vx", "rmsPitch",
                              "maxPitch", "heightStd", "maxPred");
  int crossed_count = 0;
  for (Run& run : runs) {
    const RolloutResult& r = run.result;
    const RolloutMetrics m = calcRolloutMetrics(r, run.model->getNominalTrunkHeight(),
                                                r.metrics_start, r.end_time);
    // Trunk height above the terrain: its spread over the crossing.
    double sum = 0.0, sum2 = 0.0;
    long n = 0;
    for (const RolloutSample& smp : r.samples) {
      if (smp.t < r.metrics_start) continue;
      const double h = smp.x.p_WB.z() - terrain->findHeight(smp.x.p_WB.x(), smp.x.p_WB.y());
      sum += h;
      sum2 += h * h;
      ++n;
    }
    const double height_std = n ? std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))) : 0.0;
    double max_pred = 0.0;
    for (const auto& p : m.prediction) max_pred = std::max(max_pred, p.max_apex);
    const double dist = r.samples.empty() ? 0.0
                                          : r.samples.back().x.p_WB.x() - run.rollout.start.x();
    const int trial = std::stoi(run.label.substr(run.label.rfind('_') + 1));
    const bool crossed = r.status == "ok" && (s.finish_x <= 0.0 || (!r.samples.empty() &&
                                                                   r.samples.back().x.p_WB.x() >=
                                                                       s.finish_x));
    crossed_count += crossed;
    csv.rowCells({run.robot, run.config, std::to_string(trial), r.status, crossed ? "1" : "0",
                  formatNumber(r.end_time, 6), formatNumber(dist, 6), formatNumber(m.mean_vx, 6),
                  formatNumber(m.rms_pitch, 6), formatNumber(m.max_pitch, 6),
                  formatNumber(height_std, 6), formatNumber(max_pred, 6), r.reason});
    text += tableRow("%-8s %-4s %5d %-8s %7d %8.3f %8.3f %9.4f %9.4f %9.4f %9.4f\n",
                     run.robot.c_str(), run.config.c_str(), trial, r.status.c_str(),
                     crossed ? 1 : 0, dist, m.mean_vx, m.rms_pitch, m.max_pitch, height_std,
                     max_pred);
    writeRunOutputs(dir, st, run, started, run.config);
  }
  csv.commit();
  text += tableRow("crossed: %d of %zu trials%s\n", crossed_count, runs.size(),
                   s.finish_x > 0.0 ? (" (trunk at x >= " + formatNumber(s.finish_x, 6) +
                                       " m without falling)").c_str()
                                    : " (not fallen; no finish line)");
  const PlotInputs in = collectPlotInputs(runs, dir, [](const Run& r) { return r.label; });
  renderPlot("terrain.gp",
             {{"csvs", in.csvs}, {"names", in.names},
              {"title", "terrain crossing: " + scenario.filename().string()}},
             dir / "terrain.png");
  return text;
}

std::string runPushStudy(const Settings& st, const std::filesystem::path& dir) {
  const std::string started = nowUtc();
  const StudyBase base = makeStudyBase(st);
  const StudySettings& s = st.study;
  const std::vector<std::string>& configs = st.controllers;
  const std::string& robot = st.robot;
  require(!configs.empty(), "controllers: at least one configuration is needed (e.g. C1, C5)");
  const auto model = Model::load(robot);
  std::vector<Run> runs;
  for (const auto& c : configs) {
    Run r{model->name(), c, model->name() + "_push_" + c, model, baseRollout(base, base.rollout.duration), {},
          {}, nullptr, robot};
    for (int k = 0; k < s.pushes; ++k) {
      Push p;
      p.magnitude = s.push_force;
      p.start = s.push_first + k * s.push_interval;
      p.duration = s.push_duration;
      r.rollout.pushes.push_back(p);
    }
    runs.push_back(std::move(r));
  }
  executeAll(runs, base, s);
  ensureOutputDirectory(dir);
  CsvWriter csv(dir / "push_summary.csv",
                {"robot", "configuration", "status", "leg", "touchdowns[-]",
                 "rms_prediction_error[m]", "max_prediction_error[m]",
                 "rms_swing_mean_error[m]", "rms_verr[m/s]", "max_verr[m/s]", "rms_roll[rad]",
                 "max_roll[rad]", "rms_pitch[rad]", "max_pitch[rad]"});
  std::string text = tableRow("%-8s %-4s %-6s %-4s %5s %9s %9s %9s %9s %9s %9s\n", "robot",
                              "cfg", "status", "leg", "n", "rmsPred", "maxPred", "rmsVerr",
                              "maxVerr", "maxRoll", "maxPitch");
  std::string pushes;
  for (const Push& p : runs.front().rollout.pushes)
    pushes += (pushes.empty() ? "" : " ") + formatNumber(p.start, 6);
  for (Run& run : runs) {
    const RolloutMetrics m = calcRolloutMetrics(run.result, model->getNominalTrunkHeight(),
                                                run.result.metrics_start, run.result.end_time);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const auto& p = m.prediction[leg];
      csv.rowCells({run.robot, run.config, run.result.status, std::string(kLegNames[leg]),
                    std::to_string(p.touchdowns), formatNumber(p.rms_apex, 6),
                    formatNumber(p.max_apex, 6), formatNumber(p.rms_mean, 6),
                    formatNumber(m.rms_velocity_error, 6), formatNumber(m.max_velocity_error, 6),
                    formatNumber(m.rms_roll, 6), formatNumber(m.max_roll, 6),
                    formatNumber(m.rms_pitch, 6), formatNumber(m.max_pitch, 6)});
      text += tableRow("%-8s %-4s %-6s %-4s %5d %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n",
                       run.robot.c_str(), run.config.c_str(), run.result.status.c_str(),
                       std::string(kLegNames[leg]).c_str(), p.touchdowns, p.rms_apex,
                       p.max_apex, m.rms_velocity_error, m.max_velocity_error, m.max_roll,
                       m.max_pitch);
    }
    writeRunOutputs(dir, st, run, started, run.config);
  }
  csv.commit();
  const PlotInputs in = collectPlotInputs(runs, dir, [](const Run& r) { return r.config; });
  renderPlot("push.gp",
             {{"csvs", in.csvs}, {"names", in.names}, {"pushes", pushes},
              {"title", model->name() + ": " + std::to_string(s.pushes) + " pushes of " +
                            formatNumber(s.push_force, 6) + " N for " +
                            formatNumber(s.push_duration, 6) + " s along trunk x"}},
             dir / "push.png");
  return text;
}

}  // namespace trotlab
