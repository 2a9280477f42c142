// trotlab study compensation | terrain | push | mismatch | margin: the control studies.
#include <iostream>

#include "analysis/margin_study.hpp"
#include "analysis/studies.hpp"
#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "terrain/scenario.hpp"

namespace trotlab::cli {

namespace {

/// The keys every rollout-running study takes; `extra` adds the study's own.
std::vector<std::string> studySections(std::vector<std::string> extra) {
  std::vector<std::string> keys{"robot", "control_rate", "command", "gait", "trunk", "mapper",
                                "legs", "ik", "mpc", "plant", "rollout", "study"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

/// The flags the rollout-running studies share (shorthands for their keys).
void addStudyShorthands(SettingsOptions& o) {
  o.shorthand("--vf", "command.vf", "forward velocity V_f");
  o.shorthand("--fs", "gait.step_frequency", "step frequency f_s");
  o.shorthand("--df", "gait.duty_factor", "duty factor D_f");
  o.shorthand("--duration", "rollout.duration", "walking time of each run");
  o.shorthand("--jobs", "study.jobs", "rollouts run in parallel");
  o.shorthand("--mpc-formulation", "mpc.formulation", "condensed, sparse or auto");
  o.shorthand("--plant", "plant.model", "simbody (full multibody) or srb (single rigid body)");
}

/// --replay: each run's 3D replay, DIR/<label>_replay.html.
std::shared_ptr<bool> addReplayFlag(CLI::App& sub) {
  auto replay = std::make_shared<bool>(false);
  sub.add_flag("--replay", *replay,
               "also write each run's <label>_replay.html: the run in 3D in the browser "
               "(trotlab replay, with its default replay.* settings)");
  return replay;
}

void runMarginCommand(const Settings& st, const std::vector<std::string>& sections,
                      const std::string& out) {
  const std::string started = nowUtc();
  MarginStudyInput in;
  in.footholds = st.footholds;
  in.footholds.step_height = st.control.gait.step_height;
  in.footholds.all_reasons = 0;
  in.robot = st.robot;
  in.leg = findLegIndex(st.leg);
  in.touchdowns = st.margin_inputs.touchdowns;
  require(st.scenario.empty() == st.margin_inputs.path.empty(),
          "--scenario and --path (scenario and margin_inputs.path) go together");
  if (!st.scenario.empty()) {
    const auto v = parseDoubleList("--path (margin_inputs.path)", st.margin_inputs.path, 4, 1e4);
    ScenarioPath p;
    p.terrain = loadScenario(st.scenario);
    p.from = Vec2(v[0], v[1]);
    p.to = Vec2(v[2], v[3]);
    in.paths.push_back(p);
  }
  Model::load(st.robot);  // bad robots fail before any work
  const std::string text = runMarginStudy(in, st.margin, out);
  writeSettingsFile(out, st, sections, started, {st.robot});
  std::cout << text;
}

}  // namespace

void addStudyCommand(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "Control studies (thesis 5.5)");
  study->require_subcommand(1);

  {
    CLI::App* comp = study->add_subcommand(
        "compensation",
        "Leg-inertia compensation: trot on flat ground under every configuration C1-C8 "
        "(separate runs of equal length after settling) and the switching protocol C1 -> ... "
        "-> C6; per robot and configuration RMS/max velocity error, RMS roll/pitch, RMS/max "
        "|w_l| and the trunk disturbance decomposed along the control chain "
        "(compensation_summary.csv, compensation_disturbance.png); CSV and settings per run, "
        "a PNG of the velocity error per robot.");
    Settings d;
    d.robot = "all";
    d.rollout.command.v_H.x() = 0.5;
    auto o = std::make_shared<SettingsOptions>(*comp, d, studySections({}));
    o->shorthand("--robot", "robot", "hyq, hyqreal, all or a URDF path");
    o->shorthand("--segment", "study.segment", "protocol time per configuration");
    addStudyShorthands(*o);
    auto out = std::make_shared<std::string>();
    comp->add_option("--out", *out, "output directory")->required();
    auto replay = addReplayFlag(*comp);
    comp->callback([o, out, replay] {
      const Settings st = o->resolve();
      const std::string started = nowUtc();
      const std::vector<std::string> robots = resolveRobots(st.robot);
      const std::string text = runCompensationStudy(robots, st, *out, *replay);
      writeSettingsFile(*out, st, o->sections(), started, robots);
      std::cout << text;
    });
  }
  {
    CLI::App* terr = study->add_subcommand(
        "terrain",
        "Terrain crossing: trot across a scenario (default the beam scenario of Fig. 5.7) at "
        "0.4 m/s, f_s = 1.4 Hz, D_f = 0.6 with C1 and C5 on both robots, several trials with "
        "seeded start offsets, an operator steering onto the start line (rollout.line_gain, "
        "heading_gain = 1); success, distance, velocity, pitch, height variation and max "
        "foothold prediction error per trial; CSV and settings per run.");
    Settings d;
    d.robot = "all";
    d.scenario = findDataPath("examples/scenario_beams.yaml").string();
    d.rollout.command.v_H.x() = 0.4;
    d.rollout.duration = 14.0;
    d.rollout.line_gain = 1.0;  // an operator keeps the robot on the course
    d.rollout.heading_gain = 1.0;
    auto o = std::make_shared<SettingsOptions>(
        *terr, d, studySections({"controllers", "scenario", "footholds", "swing_reach"}));
    o->shorthand("--robot", "robot", "hyq, hyqreal, all or a URDF path");
    o->listShorthand("--controllers", "controllers", "configurations");
    o->shorthand("--scenario", "scenario", "scenario YAML");
    o->shorthand("--trials", "study.trials", "trials per robot and configuration");
    o->shorthand("--seed", "study.seed", "seed of the start offsets");
    addStudyShorthands(*o);
    auto out = std::make_shared<std::string>();
    terr->add_option("--out", *out, "output directory")->required();
    auto replay = addReplayFlag(*terr);
    terr->callback([o, out, replay] {
      const Settings st = o->resolve();
      const std::string started = nowUtc();
      require(!st.controllers.empty(), "controllers: at least one configuration is needed");
      for (const auto& c : st.controllers) findConfigurationFor("controllers", c);
      const std::vector<std::string> robots = resolveRobots(st.robot);
      loadScenario(st.scenario);  // bad scenarios fail before any work
      const std::string text = runTerrainStudy(robots, st, *out, *replay);
      writeSettingsFile(*out, st, o->sections(), started, robots);
      std::cout << text;
    });
  }
  {
    CLI::App* push = study->add_subcommand(
        "push",
        "Push recovery: pushes along trunk x while trotting (default three of 700 N for 0.1 s), "
        "for C1 and C5; RMS/max foothold prediction error per leg, velocity error, roll and "
        "pitch; CSV and settings per run and a PNG with the push times marked.");
    Settings d;
    d.robot = "hyqreal";
    d.rollout.command.v_H.x() = 0.5;
    auto o = std::make_shared<SettingsOptions>(*push, d, studySections({"controllers"}));
    o->shorthand("--robot", "robot", "hyq, hyqreal or a URDF path");
    o->listShorthand("--controllers", "controllers", "configurations to compare");
    addStudyShorthands(*o);
    auto out = std::make_shared<std::string>();
    push->add_option("--out", *out, "output directory")->required();
    auto replay = addReplayFlag(*push);
    push->callback([o, out, replay] {
      const Settings st = o->resolve();
      const std::string started = nowUtc();
      require(!st.controllers.empty(), "controllers: at least one configuration is needed");
      for (const auto& c : st.controllers) findConfigurationFor("controllers", c);
      Model::load(st.robot);
      const std::string text = runPushStudy(st, *out, *replay);
      writeSettingsFile(*out, st, o->sections(), started, {st.robot});
      std::cout << text;
    });
  }
  {
    CLI::App* mis = study->add_subcommand(
        "mismatch",
        "Model mismatch: each configuration (default C1-C6) on both robots, flat trot and "
        "under pushes (study.pushes of study.push_force along trunk x), on the full plant "
        "(Simbody multibody) and on the reduced plant (the MPC's single rigid body, massless "
        "legs, CVODE): every metric side by side (mismatch_summary.csv: full, reduced, "
        "difference), the share of the velocity and attitude error the reduced plant removes "
        "(mismatch_share.csv, mismatch_bars.png), and velocity error and attitude over time "
        "on both plants (mismatch_<robot>.png); CSV and settings per run.");
    Settings d;
    d.robot = "all";
    d.controllers = {"C1", "C2", "C3", "C4", "C5", "C6"};  // the thesis' configurations
    d.rollout.command.v_H.x() = 0.5;
    auto o = std::make_shared<SettingsOptions>(*mis, d, studySections({"controllers"}));
    o->shorthand("--robot", "robot", "hyq, hyqreal, all or a URDF path");
    o->listShorthand("--controllers", "controllers", "configurations to compare");
    addStudyShorthands(*o);
    auto out = std::make_shared<std::string>();
    mis->add_option("--out", *out, "output directory")->required();
    auto replay = addReplayFlag(*mis);
    mis->callback([o, out, replay] {
      const Settings st = o->resolve();
      const std::string started = nowUtc();
      require(!st.controllers.empty(), "controllers: at least one configuration is needed");
      for (const auto& c : st.controllers) findConfigurationFor("controllers", c);
      const std::vector<std::string> robots = resolveRobots(st.robot);
      const std::string text = runMismatchStudy(robots, st, *out, *replay);
      writeSettingsFile(*out, st, o->sections(), started, robots);
      std::cout << text;
    });
  }
  {
    CLI::App* margin = study->add_subcommand(
        "margin",
        "Uncertainty margin (thesis 4.2.2, Remark 2, Fig. 4.8): feasible footholds per margin "
        "0..M cells over generated obstacle maps (seeded) and/or maps cut every path_step "
        "along straight paths through a scenario; the fraction of maps with no feasible "
        "foothold; with --touchdowns (a rollout's touchdowns.csv) the smallest margin covering "
        "the prediction-error quantile + map drift + tracking, and what it costs. Writes "
        "margin.csv, margin_maps.csv, margin_errors.csv, margin.png and settings.yaml.");
    Settings d;
    d.robot = "hyq";
    auto o = std::make_shared<SettingsOptions>(
        *margin, d,
        std::vector<std::string>{"robot", "leg", "scenario", "gait", "footholds", "margin",
                                 "margin_inputs"});
    o->shorthand("--robot", "robot", "hyq, hyqreal or a URDF path");
    o->shorthand("--leg", "leg", "LF, RF, LH or RH");
    o->shorthand("--maps", "margin.maps", "generated obstacle maps (0: none)");
    o->shorthand("--seed", "margin.seed", "seed of the generated maps");
    o->shorthand("--max-margin", "margin.max_margin", "largest margin");
    o->shorthand("--quantile", "margin.quantile", "prediction-error quantile");
    o->shorthand("--map-drift", "margin.map_drift", "map-drift term");
    o->shorthand("--tracking", "margin.tracking", "tracking-error term");
    o->shorthand("--scenario", "scenario", "scenario YAML to cut maps from (with --path)");
    o->shorthand("--path", "margin_inputs.path", "x0,y0,x1,y1: straight path through it [m]");
    o->shorthand("--touchdowns", "margin_inputs.touchdowns",
                 "touchdowns.csv of a rollout (error_apex[m])");
    auto out = std::make_shared<std::string>();
    margin->add_option("--out", *out, "output directory")->required();
    margin->callback([o, out] { runMarginCommand(o->resolve(), o->sections(), *out); });
  }
}

}  // namespace trotlab::cli
