#include "analysis/studies.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdarg>
#include <functional>
#include <mutex>
#include <thread>

#include "analysis/batch.hpp"
#include "analysis/disturbance.hpp"
#include "analysis/plot.hpp"
#include "analysis/replay.hpp"
#include "analysis/rollout_report.hpp"
#include "analysis/settings_file.hpp"
#include "analysis/settings_tree.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "terrain/scenario.hpp"

#include <random>

namespace trotlab {

namespace {

struct Run {
  std::string robot, config, label;  ///< robot name, configuration (the first), file label
  RolloutJob job;
  RolloutOutcome outcome;
  const RolloutResult& result() const { return outcome.result; }
  const Model& model() const { return *job.model; }
};

/// A run of a study: the study's settings with this run's robot, configuration and
/// changes; built (and checked) at once.
Run makeRun(RolloutJobBuilder& builder, Settings r, const std::string& robot_spec,
            const std::string& config, const std::string& label_suffix) {
  r.robot = robot_spec;
  r.controller = config;
  Run run;
  run.config = config;
  run.job = builder.build(r, "");
  run.robot = run.job.model->name();
  run.label = run.robot + "_" + label_suffix;
  run.job.label = run.label;
  return run;
}

/// The study's settings as a plain rollout's: no pushes, switches or scenario of its own.
Settings plainRollout(const Settings& st) {
  Settings r = st;
  r.scenario.clear();
  r.pushes.clear();
  r.switches.clear();
  return r;
}

/// The study's pushes (study.pushes of study.push_force along trunk x, from push_first every
/// push_interval) added to a run's settings.
void addStudyPushes(Settings& r, const StudySettings& s) {
  for (int k = 0; k < s.pushes; ++k) {
    Push p;
    p.magnitude = s.push_force;
    p.start = s.push_first + k * s.push_interval;
    p.duration = s.push_duration;
    r.pushes.push_back(formatPush(p));
  }
}

/// Writes a run's rollout outputs and its settings (DIR/<label>_settings.yaml), and with
/// `replay` its 3D replay (DIR/<label>_replay.html).
void writeRunOutputs(const std::filesystem::path& dir, const Run& run, const std::string& started,
                     const std::string& controller_text, bool replay) {
  writeRolloutOutputs(dir, run.label + "_", run.model(), run.result(), run.outcome.metrics,
                      run.job.rollout, controller_text);
  writeSettingsFile(dir, run.job.settings, kRolloutSections, started, {run.job.settings.robot},
                    run.label + "_settings.yaml");
  if (replay) {
    const ReplayRun r{dir, run.label + "_", hasMpcLog(run.result())};
    writeReplay(r, run.model(), *run.job.terrain, ReplaySettings{},
                dir / (run.label + "_replay.html"));
  }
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

// Runs the study's rollouts on study.jobs threads; results do not depend on the count.
void executeAll(std::vector<Run>& runs, const StudySettings& s) {
  std::vector<RolloutJob> jobs;
  for (const Run& r : runs) jobs.push_back(r.job);
  BatchOptions options;
  options.jobs = s.jobs;
  options.progress_label = "study";
  std::vector<RolloutOutcome> outcomes = runBatch(jobs, options);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].outcome = std::move(outcomes[i]);
}

std::string tableRow(const char* fmt_, ...) __attribute__((format(printf, 1, 2)));
std::string tableRow(const char* fmt_, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt_);
  std::vsnprintf(buf, sizeof buf, fmt_, ap);
  va_end(ap);
  return buf;
}

}  // namespace

std::string runCompensationStudy(const std::vector<std::string>& robots, const Settings& st,
                                 const std::filesystem::path& dir, bool replay) {
  const std::string started = nowUtc();
  const StudySettings& s = st.study;
  const std::vector<std::string> configs = configurationNames();
  // The thesis' protocol: one continuous trot switching C1 -> C2 -> ... -> C6.
  const std::vector<std::string> protocol(configs.begin(), configs.begin() + 6);
  RolloutJobBuilder builder;
  const Settings plain = plainRollout(st);
  std::vector<Run> runs;
  for (const auto& robot : robots) {
    for (const auto& c : configs) runs.push_back(makeRun(builder, plain, robot, c, c));
    Settings p = plain;
    p.rollout.duration = s.segment * protocol.size();
    for (std::size_t i = 1; i < protocol.size(); ++i) {
      p.switches.push_back(protocol[i] + "@" +
                           formatShortestNumber(p.rollout.settle + s.segment * i));
    }
    runs.push_back(makeRun(builder, p, robot, "C1", "protocol"));
  }
  executeAll(runs, s);

  ensureOutputDirectory(dir);
  std::vector<std::string> header{"robot", "run", "configuration", "components"};
  for (const auto& h : metricHeaders(true, false)) header.push_back(h);
  const std::size_t disturbance_col = header.size() + 1;  // 1-based
  for (const auto& h : disturbanceHeaders()) header.push_back(h);
  CsvWriter csv(dir / "compensation_summary.csv", header);
  std::string text = tableRow("%-8s %-9s %-4s %-14s %-6s %9s %9s %9s %9s %9s %9s %9s\n",
                              "robot", "run", "cfg", "components", "status", "rmsVerr",
                              "maxVerr", "rmsRoll", "rmsPitch", "rms|wl|", "max|wl|", "meanVx");
  std::string disturbance_text = tableRow(
      "\ntrunk disturbance, RMS: horizontal force |f_xy| [N] | roll/pitch moment |m_xy| [N m]"
      " | moment about the two-foot support line asked by w_trunk, w_ic, both [N m]\n"
      "%-8s %-9s %-4s %8s %8s %8s %8s %8s %8s | %7s %7s %7s %7s %7s %7s | %7s %7s %7s\n",
      "robot", "run", "cfg", "resid", "e_map", "w_li", "e_ic", "e_plant", "w_l_a", "resid",
      "e_map", "w_li", "e_ic", "e_plant", "w_l_a", "trunk", "ic", "both");
  auto addRow = [&](const Run& run, const std::string& config, const std::string& kind,
                    double from, double to) {
    RolloutMetrics m = calcRolloutMetrics(run.result(), run.model().getNominalTrunkHeight(),
                                          from, to, run.job.uses_mpc() ? run.job.settings.control.mpc.rate : 0.0);
    if (run.result().end_time + 1e-9 >= to) {  // the run outlived this segment
      m.status = RolloutStatus::Ok;
      m.reason.clear();
    }
    const std::string comp = findConfiguration(config).describe();
    std::vector<std::string> cells{run.robot, kind, config, comp};
    for (auto& c : metricCells(m, true, false)) cells.push_back(std::move(c));
    const TrunkDisturbance d = calcTrunkDisturbance(run.model(), run.result(), from, to);
    for (auto& c : disturbanceCells(d)) cells.push_back(std::move(c));
    csv.rowCells(cells);
    // Horizontal force and roll/pitch moment, the components that move the velocity and
    // the attitude.
    auto fxy = [&](int q) { return d.rms[q].head<2>().norm(); };
    auto mxy = [&](int q) { return d.rms[q].segment<2>(3).norm(); };
    disturbance_text += tableRow(
        "%-8s %-9s %-4s %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f | %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f"
        " | %7.1f %7.1f %7.1f\n",
        run.robot.c_str(), kind.c_str(), config.c_str(), fxy(10), fxy(7), fxy(5), fxy(8),
        fxy(9), fxy(3), mxy(10), mxy(7), mxy(5), mxy(8), mxy(9), mxy(3), d.rms_line_trunk,
        d.rms_line_ic, d.rms_line_total);
    text += tableRow("%-8s %-9s %-4s %-14s %-6s %9.4f %9.4f %9.5f %9.5f %9.2f %9.2f %9.4f\n",
                     run.robot.c_str(), kind.c_str(), config.c_str(), comp.c_str(),
                     toString(m.status), m.rms_verr, m.max_verr, m.rms_roll, m.rms_pitch,
                     m.rms_wl_force, m.max_wl_force, m.mean_vx);
  };
  for (const Run& run : runs) {
    const RolloutSettings& rs = run.job.rollout;
    if (run.job.switches.empty()) {
      addRow(run, run.config, "separate", run.result().metrics_start, rs.settle + rs.duration);
    } else {
      for (std::size_t i = 0; i < protocol.size(); ++i) {
        const double t0 = rs.settle + s.segment * i +
                          (i == 0 ? std::max(rs.ramp, s.transition) : s.transition);
        addRow(run, protocol[i], "protocol", t0, rs.settle + s.segment * (i + 1) - 1e-6);
      }
    }
  }
  for (Run& run : runs) {
    writeRunOutputs(dir, run, started, run.job.switches.empty() ? run.config : "protocol C1-C6",
                    replay);
  }
  csv.commit();  // the summary after every per-run file
  // The answer: RMS velocity error, roll and pitch per configuration and robot, as bars.
  {
    std::string names;
    for (const Run& run : runs)
      if (names.find(run.robot) == std::string::npos) names += (names.empty() ? "" : " ") + run.robot;
    const std::vector<std::string> h = metricHeaders(true, false);
    auto col = [&](const std::string& name) {  // 1-based, after the 4 identity columns
      return std::to_string(5 + (std::find(h.begin(), h.end(), name) - h.begin()));
    };
    renderPlot("compensation_bars.gp",
               {{"csv", (dir / "compensation_summary.csv").string()}, {"robots", names},
                {"vcol", col("rms_verr[m/s]")}, {"rcol", col("rms_roll[rad]")},
                {"pcol", col("rms_pitch[rad]")},
                {"title", "leg-inertia compensation: C1-C8, separate runs (" +
                              formatNumber(st.rollout.duration, 4) + " s at " +
                              formatNumber(st.rollout.command.v_H.x(), 3) + " m/s)"}},
               dir / "compensation_bars.png");
    // Where the trunk disturbance comes from, per configuration (the decomposition's
    // horizontal force and roll/pitch moment).
    const std::vector<std::string>& q = disturbanceQuantities();
    auto qcol = [&](const std::string& name) {  // 1-based column of the quantity's fx
      return std::to_string(disturbance_col +
                            6 * (std::find(q.begin(), q.end(), name) - q.begin()));
    };
    renderPlot("compensation_disturbance.gp",
               {{"csv", (dir / "compensation_summary.csv").string()}, {"robots", names},
                {"cols", qcol("residual") + " " + qcol("e_map") + " " + qcol("w_li") + " " +
                             qcol("e_ic") + " " + qcol("e_plant") + " " + qcol("w_l_a")},
                {"title", "trunk disturbance by link of the chain, separate runs (RMS over " +
                              formatNumber(st.rollout.duration, 4) + " s at " +
                              formatNumber(st.rollout.command.v_H.x(), 3) + " m/s)"}},
               dir / "compensation_disturbance.png");
  }
  for (const auto& robot : robots) {
    const std::string name = Model::load(robot)->name();
    const PlotInputs in = collectPlotInputs(
        runs, dir, [](const Run& r) { return r.config; },
        [&](const Run& r) { return r.robot == name && r.job.switches.empty(); });
    renderPlot("compensation.gp",
               {{"csvs", in.csvs}, {"names", in.names},
                {"title", name + ": velocity error, C1-C8"}},
               dir / ("compensation_" + name + ".png"));
  }
  return text + disturbance_text;
}

std::string runTerrainStudy(const std::vector<std::string>& robots, const Settings& st,
                            const std::filesystem::path& dir, bool replay) {
  const std::string started = nowUtc();
  const StudySettings& s = st.study;
  const std::vector<std::string>& configs = st.controllers;
  const std::filesystem::path scenario = st.scenario;
  require(!st.scenario.empty(), "scenario: the terrain study needs a scenario file");
  require(!configs.empty(), "controllers: at least one configuration is needed (e.g. C1, C5)");
  require(!robots.empty(), "robot: at least one robot is needed");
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
  RolloutJobBuilder builder;
  Settings base = st;
  base.pushes.clear();
  base.switches.clear();
  std::vector<Run> runs;
  std::vector<int> trial_of;
  for (const auto& robot : robots) {
    for (const auto& c : configs) {
      for (int k = 0; k < trials; ++k) {
        Settings r = base;
        r.rollout.start = st.rollout.start + starts[k];
        runs.push_back(makeRun(builder, r, robot, c, "terrain_" + c + "_" + std::to_string(k)));
        trial_of.push_back(k);
      }
    }
  }
  executeAll(runs, s);
  ensureOutputDirectory(dir);
  std::vector<std::string> header{"robot", "configuration", "trial", "height_std[m]"};
  for (const auto& h : metricHeaders(true, false)) header.push_back(h);
  CsvWriter csv(dir / "terrain_summary.csv", header);
  std::string text = tableRow("%-8s %-4s %5s %-8s %7s %8s %8s %9s %9s %9s %9s\n", "robot",
                              "cfg", "trial", "status", "crossed", "dist[m]", "vx", "rmsPitch",
                              "maxPitch", "heightStd", "maxPred");
  int crossed_count = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run& run = runs[i];
    const RolloutResult& r = run.result();
    const RolloutMetrics& m = run.outcome.metrics;
    const Terrain& terrain = *run.job.terrain;
    // Trunk height above the terrain: its spread over the crossing.
    double sum = 0.0, sum2 = 0.0;
    long n = 0;
    for (const RolloutSample& smp : r.samples) {
      if (smp.t < r.metrics_start) continue;
      const double h = smp.x.p_WB.z() - terrain.findHeight(smp.x.p_WB.x(), smp.x.p_WB.y());
      sum += h;
      sum2 += h * h;
      ++n;
    }
    const double height_std = n ? std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))) : 0.0;
    const int trial = trial_of[i];
    const bool crossed = m.crossed;
    crossed_count += crossed;
    std::vector<std::string> cells{run.robot, run.config, std::to_string(trial),
                                   formatNumber(height_std, 6)};
    for (auto& c : metricCells(m, true, false)) cells.push_back(std::move(c));
    csv.rowCells(cells);
    text += tableRow("%-8s %-4s %5d %-8s %7d %8.3f %8.3f %9.4f %9.4f %9.4f %9.4f\n",
                     run.robot.c_str(), run.config.c_str(), trial, toString(m.status),
                     crossed ? 1 : 0, m.distance, m.mean_vx, m.rms_pitch, m.max_pitch,
                     height_std, m.prediction_all.max);
    writeRunOutputs(dir, run, started, run.config, replay);
  }
  csv.commit();
  text += tableRow("crossed: %d of %zu trials%s\n", crossed_count, runs.size(),
                   st.rollout.finish_x > 0.0 ? (" (trunk at x >= " + formatNumber(st.rollout.finish_x, 6) +
                                       " m without falling)").c_str()
                                    : " (not fallen; no finish line)");
  // The course for the plot: the ground along the start line (the line the operator
  // steers onto) and a top view of the terrain under every trial's path.
  double x_lo = 0.0, x_hi = std::max(st.rollout.finish_x, 1.0), y_lo = 0.0, y_hi = 0.0;
  for (const Run& run : runs) {
    for (const RolloutSample& smp : run.result().samples) {
      x_lo = std::min(x_lo, smp.x.p_WB.x());
      x_hi = std::max(x_hi, smp.x.p_WB.x());
      y_lo = std::min(y_lo, smp.x.p_WB.y());
      y_hi = std::max(y_hi, smp.x.p_WB.y());
    }
  }
  x_lo -= 0.5;
  x_hi += 0.5;
  const double y_line = st.rollout.start.y();
  y_lo = std::min(y_lo, y_line) - 0.6;
  y_hi = std::max(y_hi, y_line) + 0.6;
  const Terrain& ground = *runs.front().job.terrain;
  {
    CsvWriter profile(dir / "terrain_profile.csv", {"x[m]", "y[m]", "ground_z[m]"});
    const double h = 0.01;  // [m]
    for (double x = x_lo; x <= x_hi + 1e-9; x += h) profile.row({x, y_line, ground.findHeight(x, y_line)});
    CsvWriter top(dir / "terrain_map.csv", {"x[m]", "y[m]", "ground_z[m]"});
    const double g = 0.02;  // [m]
    for (double y = y_lo; y <= y_hi + 1e-9; y += g)
      for (double x = x_lo; x <= x_hi + 1e-9; x += g) top.row({x, y, ground.findHeight(x, y)});
    profile.commit();
    top.commit();
  }
  // Styles: a colour per robot and configuration, a dash pattern per trial.
  std::string colors, dashes;
  {
    std::vector<std::string> groups;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string g = runs[i].robot + " " + runs[i].config;
      auto it = std::find(groups.begin(), groups.end(), g);
      if (it == groups.end()) it = groups.insert(groups.end(), g);
      colors += (i ? " " : "") + std::to_string(1 + (it - groups.begin()));
      dashes += (i ? " " : "") + std::to_string(1 + trial_of[i] % 5);
    }
  }
  std::size_t index = 0;
  const PlotInputs in = collectPlotInputs(runs, dir, [&](const Run& r) {
    return r.robot + "_" + r.config + "_" + std::to_string(trial_of[index++]);
  });
  renderPlot("terrain.gp",
             {{"csvs", in.csvs}, {"names", in.names}, {"colors", colors}, {"dashes", dashes},
              {"profile", (dir / "terrain_profile.csv").string()},
              {"map", (dir / "terrain_map.csv").string()},
              {"finish", st.rollout.finish_x > 0.0 ? formatNumber(st.rollout.finish_x, 6) : ""},
              {"title", "terrain crossing: " + scenario.filename().string()}},
             dir / "terrain.png");
  return text;
}

std::string runPushStudy(const Settings& st, const std::filesystem::path& dir, bool replay) {
  const std::string started = nowUtc();
  const StudySettings& s = st.study;
  const std::vector<std::string>& configs = st.controllers;
  const std::string& robot = st.robot;
  require(!configs.empty(), "controllers: at least one configuration is needed (e.g. C1, C5)");
  RolloutJobBuilder builder;
  Settings base = plainRollout(st);
  addStudyPushes(base, s);
  std::vector<Run> runs;
  for (const auto& c : configs) runs.push_back(makeRun(builder, base, robot, c, "push_" + c));
  const Model& model = runs.front().model();
  executeAll(runs, s);
  ensureOutputDirectory(dir);
  CsvWriter csv(dir / "push_summary.csv",
                {"robot", "configuration", "status", "leg", "touchdowns[-]",
                 "rms_pred_error[m]", "max_pred_error[m]",
                 "rms_pred_swing_mean[m]", "rms_verr[m/s]", "max_verr[m/s]", "rms_roll[rad]",
                 "max_roll[rad]", "rms_pitch[rad]", "max_pitch[rad]"});
  std::string text = tableRow("%-8s %-4s %-6s %-4s %5s %9s %9s %9s %9s %9s %9s\n", "robot",
                              "cfg", "status", "leg", "n", "rmsPred", "maxPred", "rmsVerr",
                              "maxVerr", "maxRoll", "maxPitch");
  std::string pushes;
  for (const Push& p : runs.front().job.rollout.pushes)
    pushes += (pushes.empty() ? "" : " ") + formatNumber(p.start, 6);
  for (Run& run : runs) {
    const RolloutMetrics& m = run.outcome.metrics;
    for (int leg = 0; leg <= kNumLegs; ++leg) {  // each leg, then all legs
      const PredictionStats& p = leg < kNumLegs ? m.prediction[leg] : m.prediction_all;
      const std::string name = leg < kNumLegs ? std::string(kLegNames[leg]) : "all";
      csv.rowCells({run.robot, run.config, toString(m.status), name,
                    std::to_string(p.touchdowns), formatNumber(p.rms, 6),
                    formatNumber(p.max, 6), formatNumber(p.rms_swing_mean, 6),
                    formatNumber(m.rms_verr, 6), formatNumber(m.max_verr, 6),
                    formatNumber(m.rms_roll, 6), formatNumber(m.max_roll, 6),
                    formatNumber(m.rms_pitch, 6), formatNumber(m.max_pitch, 6)});
      text += tableRow("%-8s %-4s %-6s %-4s %5ld %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n",
                       run.robot.c_str(), run.config.c_str(), toString(m.status),
                       name.c_str(), p.touchdowns, p.rms, p.max, m.rms_verr, m.max_verr,
                       m.max_roll, m.max_pitch);
    }
    writeRunOutputs(dir, run, started, run.config, replay);
  }
  csv.commit();
  // The answer: the foothold prediction error per leg and configuration, as bars (the
  // summary's columns 6 and 7: rms_pred_error, max_pred_error).
  std::string names;
  for (const Run& run : runs) names += (names.empty() ? "" : " ") + run.config;
  renderPlot("push_bars.gp",
             {{"csv", (dir / "push_summary.csv").string()}, {"configs", names},
              {"title", model.name() + ": foothold prediction error under " +
                            std::to_string(s.pushes) + " pushes of " +
                            formatNumber(s.push_force, 6) + " N"}},
             dir / "push_bars.png");
  const PlotInputs in = collectPlotInputs(runs, dir, [](const Run& r) { return r.config; });
  renderPlot("push.gp",
             {{"csvs", in.csvs}, {"names", in.names}, {"pushes", pushes},
              {"title", model.name() + ": " + std::to_string(s.pushes) + " pushes of " +
                            formatNumber(s.push_force, 6) + " N for " +
                            formatNumber(s.push_duration, 6) + " s along trunk x"}},
             dir / "push.png");
  return text;
}

namespace {

// The outcome metrics of a run as (name, unit, value) with words kept as text: what the
// mismatch study puts side by side.
struct MetricValue {
  std::string name, unit, text;
  double value = 0.0;
  bool numeric = false, present = true;
};
struct MetricValueCollector {
  std::vector<MetricValue> out;
  void word(const char* name, const std::string& v, const char*) {
    out.push_back({name, "", v, 0.0, false, true});
  }
  void number(const char* name, const char* unit, double v, const char*, MetricKind k,
              bool present) {
    if (k == MetricKind::Outcome) out.push_back({name, unit, "", v, true, present});
  }
  void count(const char* name, long v, const char*, MetricKind k) {
    if (k == MetricKind::Outcome) out.push_back({name, "-", "", double(v), true, true});
  }
};
std::vector<MetricValue> metricValues(const RolloutMetrics& m) {
  MetricValueCollector c;
  m.visit(c);
  return c.out;
}
double attitudeRms(const RolloutMetrics& m) { return std::hypot(m.rms_roll, m.rms_pitch); }
/// The share of `full` that the reduced plant removes: 1 - reduced / full.
double removedShare(double full, double reduced) { return full > 0.0 ? 1.0 - reduced / full : 0.0; }

}  // namespace

std::string runMismatchStudy(const std::vector<std::string>& robots, const Settings& st,
                             const std::filesystem::path& dir, bool replay) {
  const std::string started = nowUtc();
  const StudySettings& s = st.study;
  const std::vector<std::string>& configs = st.controllers;
  require(!configs.empty(), "controllers: at least one configuration is needed (e.g. C1, C5)");
  require(!robots.empty(), "robot: at least one robot is needed");
  require(st.plant.model == PlantSettings{}.model,
          "plant.model = " + st.plant.model + ": the mismatch study runs every configuration on "
          "both plants itself (allowed: leave plant.model at its default, " +
          PlantSettings{}.model + ")");
  RolloutJobBuilder builder;
  const Settings flat = plainRollout(st);
  Settings pushed = flat;
  addStudyPushes(pushed, s);
  const std::vector<std::string> scenarios =
      s.pushes > 0 ? std::vector<std::string>{"flat", "pushes"} : std::vector<std::string>{"flat"};
  const std::vector<std::string> plants{"simbody", "srb"};
  std::vector<Run> runs;  // robot x configuration x scenario x plant (full, reduced)
  for (const auto& robot : robots) {
    for (const auto& c : configs) {
      for (const auto& scenario : scenarios) {
        for (const auto& plant : plants) {
          Settings r = scenario == "flat" ? flat : pushed;
          r.plant.model = plant;
          runs.push_back(makeRun(builder, r, robot, c, c + "_" + scenario + "_" + plant));
        }
      }
    }
  }
  executeAll(runs, s);
  ensureOutputDirectory(dir);

  // Every outcome metric side by side: <name>_full, <name>_reduced, <name>_diff (reduced -
  // full; words have no difference).
  const std::vector<MetricValue> names = metricValues(RolloutMetrics{});
  std::vector<std::string> header{"robot", "configuration", "scenario"};
  for (const MetricValue& v : names) {
    const std::string unit = v.numeric ? "[" + v.unit + "]" : "";
    header.push_back(v.name + "_full" + unit);
    header.push_back(v.name + "_reduced" + unit);
    if (v.numeric) header.push_back(v.name + "_diff" + unit);
  }
  CsvWriter table(dir / "mismatch_summary.csv", header);
  CsvWriter share(dir / "mismatch_share.csv",
                  {"robot", "configuration", "scenario", "status_full", "status_reduced",
                   "rms_verr_full[m/s]", "rms_verr_reduced[m/s]", "verr_removed[-]",
                   "rms_attitude_full[rad]", "rms_attitude_reduced[rad]", "attitude_removed[-]",
                   "rms_roll_full[rad]", "rms_roll_reduced[rad]", "rms_pitch_full[rad]",
                   "rms_pitch_reduced[rad]"});
  std::string text = tableRow("%-8s %-4s %-7s %-6s %-6s %9s %9s %8s %9s %9s %8s\n", "robot",
                              "cfg", "case", "full", "srb", "rmsVerr", "rmsVerr", "removed",
                              "rmsAtt", "rmsAtt", "removed");
  text += tableRow("%-8s %-4s %-7s %-6s %-6s %9s %9s %8s %9s %9s %8s\n", "", "", "", "status",
                   "status", "full", "srb", "", "full[deg]", "srb[deg]", "");
  struct Mean {
    double verr = 0.0, att = 0.0;
    int n = 0;
  };
  std::vector<std::pair<std::string, Mean>> per_robot;  // in the order of the robots
  for (std::size_t i = 0; i + 1 < runs.size(); i += 2) {
    const Run& full = runs[i];
    const Run& red = runs[i + 1];
    const RolloutMetrics& mf = full.outcome.metrics;
    const RolloutMetrics& mr = red.outcome.metrics;
    const std::string scenario = full.job.rollout.pushes.empty() ? "flat" : "pushes";
    std::vector<std::string> cells{full.robot, full.config, scenario};
    const std::vector<MetricValue> vf = metricValues(mf), vr = metricValues(mr);
    for (std::size_t k = 0; k < vf.size(); ++k) {
      auto cell = [](const MetricValue& v) {
        return !v.numeric ? v.text : v.present ? formatNumber(v.value, 6) : std::string();
      };
      cells.push_back(cell(vf[k]));
      cells.push_back(cell(vr[k]));
      if (vf[k].numeric) {
        cells.push_back(vf[k].present && vr[k].present ? formatNumber(vr[k].value - vf[k].value, 6)
                                                       : std::string());
      }
    }
    table.rowCells(cells);
    const double verr_removed = removedShare(mf.rms_verr, mr.rms_verr);
    const double att_removed = removedShare(attitudeRms(mf), attitudeRms(mr));
    share.rowCells({full.robot, full.config, scenario, toString(mf.status), toString(mr.status),
                    formatNumber(mf.rms_verr, 6), formatNumber(mr.rms_verr, 6),
                    formatNumber(verr_removed, 4), formatNumber(attitudeRms(mf), 6),
                    formatNumber(attitudeRms(mr), 6), formatNumber(att_removed, 4),
                    formatNumber(mf.rms_roll, 6), formatNumber(mr.rms_roll, 6),
                    formatNumber(mf.rms_pitch, 6), formatNumber(mr.rms_pitch, 6)});
    text += tableRow("%-8s %-4s %-7s %-6s %-6s %9.4f %9.4f %7.0f%% %9.3f %9.3f %7.0f%%\n",
                     full.robot.c_str(), full.config.c_str(), scenario.c_str(),
                     toString(mf.status), toString(mr.status), mf.rms_verr, mr.rms_verr,
                     100.0 * verr_removed, attitudeRms(mf) * 180.0 / M_PI,
                     attitudeRms(mr) * 180.0 / M_PI, 100.0 * att_removed);
    if (per_robot.empty() || per_robot.back().first != full.robot) per_robot.push_back({full.robot, {}});
    Mean& mean = per_robot.back().second;
    mean.verr += verr_removed;
    mean.att += att_removed;
    ++mean.n;
  }
  for (const auto& [robot, mean] : per_robot) {
    text += tableRow("%s: the reduced plant removes on average %.0f%% of the RMS velocity error "
                     "and %.0f%% of the RMS attitude error (%d runs of each plant)\n",
                     robot.c_str(), 100.0 * mean.verr / mean.n, 100.0 * mean.att / mean.n,
                     mean.n);
  }
  for (Run& run : runs) writeRunOutputs(dir, run, started, run.config, replay);
  table.commit();
  share.commit();  // the summaries after every per-run file
  // The answer: RMS velocity error and attitude per configuration on both plants.
  std::string robot_names, config_names;
  for (const auto& [robot, mean] : per_robot) robot_names += (robot_names.empty() ? "" : " ") + robot;
  for (const auto& c : configs) config_names += (config_names.empty() ? "" : " ") + c;
  renderPlot("mismatch_bars.gp",
             {{"csv", (dir / "mismatch_share.csv").string()}, {"robots", robot_names},
              {"configs", config_names},
              {"title", "model mismatch: full multibody plant against the MPC's single rigid "
                        "body (" + formatNumber(st.rollout.duration, 4) + " s at " +
                        formatNumber(st.rollout.command.v_H.x(), 3) + " m/s)"}},
             dir / "mismatch_bars.png");
  // Over time: velocity error and attitude of a PD and an MPC configuration on both plants
  // (C1 and C5 when the study has them), in the pushed runs when there are pushes.
  std::vector<std::string> shown;
  for (const char* c : {"C1", "C5"})
    if (std::find(configs.begin(), configs.end(), c) != configs.end()) shown.push_back(c);
  for (std::size_t i = 0; shown.size() < 2 && i < configs.size(); ++i)
    if (std::find(shown.begin(), shown.end(), configs[i]) == shown.end()) shown.push_back(configs[i]);
  std::string pushes;
  for (const Push& p : runs.front().job.rollout.pushes.empty() ? runs.back().job.rollout.pushes
                                                               : runs.front().job.rollout.pushes)
    pushes += (pushes.empty() ? "" : " ") + formatNumber(p.start, 6);
  const std::string scenario = scenarios.back();
  for (const auto& [robot, mean] : per_robot) {
    const PlotInputs in = collectPlotInputs(
        runs, dir,
        [](const Run& r) { return r.config + (r.job.settings.plant.model == "srb" ? "_srb" : "_full"); },
        [&](const Run& r) {
          return r.robot == robot &&
                 std::find(shown.begin(), shown.end(), r.config) != shown.end() &&
                 (r.job.rollout.pushes.empty() == (scenario == "flat"));
        });
    renderPlot("mismatch.gp",
               {{"csvs", in.csvs}, {"names", in.names}, {"pushes", scenario == "flat" ? "" : pushes},
                {"title", robot + ": full plant (solid) and reduced plant (dashed), " +
                              (scenario == "flat" ? std::string("flat trot")
                                                  : std::to_string(s.pushes) + " pushes of " +
                                                        formatNumber(s.push_force, 6) + " N")}},
               dir / ("mismatch_" + robot + ".png"));
  }
  return text;
}

}  // namespace trotlab
