// trotlab leg-inertia: the leg-inertia wrench study (thesis 5.4.4).
#include <iostream>

#include "analysis/batch.hpp"
#include "analysis/leg_inertia.hpp"
#include "analysis/plot.hpp"
#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace trotlab::cli {

namespace {

void runLegInertiaCommand(const Settings& st, const std::vector<std::string>& sections,
                          const std::string& out_dir) {
  const std::string started = nowUtc();
  LegInertiaSettings s = st.leg_inertia;
  s.forward_velocity = st.rollout.command.v_H.x();
  s.lateral_velocity = st.rollout.command.v_H.y();
  s.gait = st.control.gait;
  s.rate = st.control.task_rate;
  const GaitSequence seq = findGaitSequence(st.control.gait.sequence);
  const std::vector<std::string> robots = resolveRobots(st.robot);

  // Everything is computed before anything is written: bad input leaves no file behind.
  std::vector<std::shared_ptr<const Model>> models;
  std::vector<std::vector<LegInertiaSample>> runs;
  std::vector<LegInertiaSummary> summary;
  for (const auto& r : robots) {
    models.push_back(Model::load(r));
    // Gait keys left auto take each robot's values.
    Settings robot_st = st;
    resolveRobotDefaults(*models.back(), robot_st);
    LegInertiaSettings rs = s;
    rs.gait = robot_st.control.gait;
    rs.rate = robot_st.control.task_rate;
    if (robots.size() == 1) s = rs;  // the values the heading below prints
    runs.push_back(runLegInertia(*models.back(), rs, seq));
    summary.push_back(summarizeLegInertia(*models.back(), runs.back()));
  }
  const std::filesystem::path dir(out_dir);
  ensureOutputDirectory(dir);
  std::string csvs, names;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const auto path = dir / ("leg_inertia_" + models[i]->name() + ".csv");
    writeLegInertiaCsv(*models[i], runs[i], path);
    csvs += (i ? " " : "") + path.string();
    names += (i ? " " : "") + models[i]->name();
  }
  renderPlot("leg_inertia.gp", {{"csvs", csvs}, {"names", names}}, dir / "leg_inertia.png");
  writeSettingsFile(dir, st, sections, started, robots);
  const std::string table = writeLegInertiaSummary(summary, dir / "leg_inertia_summary.csv");
  auto shown = [](double v, const char* unit) {
    return isAuto(v) ? std::string("auto (per robot)") : fmt(v) + " " + unit;
  };
  std::cout << "Leg-inertia wrench w_l = M_ua qdd_d (5.26): gait " << st.control.gait.sequence
            << ", V_f = " << s.forward_velocity << " m/s, f_s = "
            << shown(s.gait.step_frequency, "Hz") << ", D_f = " << s.gait.duty_factor
            << ", h_s = " << shown(s.gait.step_height, "m") << ", " << s.cycles
            << " cycles at " << shown(s.rate, "Hz") << "\n"
            << "ref = m g * half trunk length (hip x distance / 2)\n"
            << table;
  std::cout << "wrote " << dir.string() << "/{leg_inertia_*.csv, leg_inertia_summary.csv, "
            << "leg_inertia.png, settings.yaml}\n";
}

}  // namespace

void addLegInertiaCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "leg-inertia",
      "Leg-inertia wrench study (5.4.4): runs the gait kinematically (trunk level at the "
      "nominal height moving at V_f, feet on their swing/stance references) and evaluates "
      "w_l = M_ua qdd_d (5.26) at the task rate. Writes a CSV per robot, a summary CSV, a "
      "PNG and settings.yaml into --out.");
  Settings defaults;
  defaults.robot = "all";
  defaults.rollout.command.v_H.x() = 0.5;
  auto opts = std::make_shared<SettingsOptions>(
      *sub, defaults,
      std::vector<std::string>{"robot", "control_rate", "command", "gait", "leg_inertia"});
  opts->shorthand("--robot", "robot", "hyq, hyqreal, all, or a path to a URDF quadruped");
  opts->shorthand("--gait", "gait.sequence", "gait sequence G");
  opts->shorthand("--vf", "command.vf", "forward velocity V_f,x");
  opts->shorthand("--vy", "command.vy", "lateral velocity V_f,y");
  opts->shorthand("--fs", "gait.step_frequency", "step frequency f_s");
  opts->shorthand("--df", "gait.duty_factor", "duty factor D_f");
  opts->shorthand("--hs", "gait.step_height", "step height h_s");
  opts->shorthand("--rate", "control_rate", "sampling (control task) rate");
  opts->shorthand("--cycles", "leg_inertia.cycles", "gait cycles");
  auto out = std::make_shared<std::string>();
  sub->add_option("--out", *out, "output directory")->required();
  sub->callback([opts, out] { runLegInertiaCommand(opts->resolve(), opts->sections(), *out); });
}

}  // namespace trotlab::cli
