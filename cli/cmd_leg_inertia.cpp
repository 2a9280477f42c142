// trotlab leg-inertia: the leg-inertia wrench study (thesis 5.4.4).
#include <iostream>

#include "analysis/leg_inertia.hpp"
#include "analysis/plot.hpp"
#include "cli/common.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace trotlab::cli {

namespace {

struct LegInertiaArgs {
  std::string robot = "all";
  std::string sequence = "trot";
  std::string config;
  std::string out;
  LegInertiaSettings settings;
  LegInertiaSettings from_flags;  // values given on the command line
};

void runLegInertiaCommand(const CLI::App& app, LegInertiaArgs a) {
  LegInertiaSettings s;
  if (!a.config.empty()) {
    const YAML::Node cfg = loadConfig(a.config, {"robot", "gait", "leg_inertia"});
    if (cfg["robot"] && !given(app, "--robot")) a.robot = configScalar(cfg, "robot", "--config " + a.config);
    if (cfg["gait"] && !given(app, "--gait")) a.sequence = configScalar(cfg, "gait", "--config " + a.config);
    readSettings(cfg["leg_inertia"], a.config + ": leg_inertia", s);
  }
  // Flags given on the command line override the config file.
  const LegInertiaSettings& f = a.from_flags;
  if (given(app, "--vf")) s.forward_velocity = f.forward_velocity;
  if (given(app, "--vy")) s.lateral_velocity = f.lateral_velocity;
  if (given(app, "--fs")) s.gait.step_frequency = f.gait.step_frequency;
  if (given(app, "--df")) s.gait.duty_factor = f.gait.duty_factor;
  if (given(app, "--hs")) s.gait.step_height = f.gait.step_height;
  if (given(app, "--rate")) s.rate = f.rate;
  if (given(app, "--cycles")) s.cycles = f.cycles;
  checkSettings(s, "--");
  const GaitSequence seq = findGaitSequence(a.sequence);

  const std::vector<std::string> robots = resolveRobots(a.robot);

  // Everything is computed before anything is written: bad input leaves no file behind.
  std::vector<std::shared_ptr<const Model>> models;
  std::vector<std::vector<LegInertiaSample>> runs;
  std::vector<LegInertiaSummary> summary;
  for (const auto& r : robots) {
    models.push_back(Model::load(r));
    runs.push_back(runLegInertia(*models.back(), s, seq));
    summary.push_back(summarizeLegInertia(*models.back(), runs.back()));
  }
  const std::filesystem::path dir(a.out);
  ensureOutputDirectory(dir);
  std::string csvs, names;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const auto path = dir / ("leg_inertia_" + models[i]->name() + ".csv");
    writeLegInertiaCsv(*models[i], runs[i], path);
    csvs += (i ? " " : "") + path.string();
    names += (i ? " " : "") + models[i]->name();
  }
  const std::string table = writeLegInertiaSummary(summary, dir / "leg_inertia_summary.csv");
  std::cout << "Leg-inertia wrench w_l = M_ua qdd_d (5.26): gait " << a.sequence
            << ", V_f = " << s.forward_velocity << " m/s, f_s = " << s.gait.step_frequency
            << " Hz, D_f = " << s.gait.duty_factor << ", h_s = " << s.gait.step_height
            << " m, " << s.cycles << " cycles at " << s.rate << " Hz\n"
            << "ref = m g * half trunk length (hip x distance / 2)\n"
            << table;
  renderPlot("leg_inertia.gp", {{"csvs", csvs}, {"names", names}}, dir / "leg_inertia.png");
  std::cout << "wrote " << dir.string() << "/{leg_inertia_*.csv, leg_inertia_summary.csv, "
            << "leg_inertia.png}\n";
}

}  // namespace

void addLegInertiaCommand(CLI::App& app) {
  auto args = std::make_shared<LegInertiaArgs>();
  CLI::App* sub = app.add_subcommand(
      "leg-inertia",
      "Leg-inertia wrench study (5.4.4): runs the gait kinematically (trunk level at the "
      "nominal height moving at V_f, feet on their swing/stance references) and evaluates "
      "w_l = M_ua qdd_d (5.26) at the task rate. Writes a CSV per robot, a summary CSV and a "
      "PNG into --out.");
  LegInertiaSettings& f = args->from_flags;
  sub->add_option("--robot", args->robot, "hyq, hyqreal, all, or a path to a URDF quadruped")
      ->capture_default_str();
  sub->add_option("--gait", args->sequence, "gait sequence G: trot, pace, bound, crawl")
      ->capture_default_str();
  addNumber(*sub, "--vf", f.forward_velocity, "m/s", "forward velocity V_f,x");
  addNumber(*sub, "--vy", f.lateral_velocity, "m/s", "lateral velocity V_f,y");
  addNumber(*sub, "--fs", f.gait.step_frequency, "Hz", "step frequency f_s, > 0");
  addNumber(*sub, "--df", f.gait.duty_factor, "-", "duty factor D_f, in (0, 1)");
  addNumber(*sub, "--hs", f.gait.step_height, "m", "step height h_s");
  addNumber(*sub, "--rate", f.rate, "Hz", "sampling (control task) rate");
  addInteger(*sub, "--cycles", f.cycles, "-", "gait cycles",
             findSettingRange(LegInertiaSettings{}, "cycles"));
  sub->add_option("--config", args->config,
                  "YAML file with keys robot, gait and leg_inertia: {vf, vy, fs, df, hs, rate, "
                  "cycles}; flags override it");
  sub->add_option("--out", args->out, "output directory")->required();
  sub->callback([args, sub] { runLegInertiaCommand(*sub, *args); });
}

}  // namespace trotlab::cli
