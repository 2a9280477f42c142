// trotlab study compensation | push: the control studies of thesis 5.5.
#include <iostream>

#include "analysis/margin_study.hpp"
#include "analysis/studies.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "terrain/scenario.hpp"

namespace trotlab::cli {

namespace {

struct StudyArgs {
  std::string robot;
  std::vector<std::string> controllers;
  std::string config, out;
  std::string formulation = "condensed";
  std::string scenario;
  int trials = 3;
  int seed = 1;
  StudySettings flags;
};

/// Reads a study's config: the keys every study takes plus `extra` (a key that the study
/// would not use is an unknown key, not silently ignored).
void loadStudyConfig(const CLI::App& app, StudyArgs& a, StudySettings& s, StudyBase& base,
                     const std::vector<std::string>& extra) {
  if (!a.config.empty()) {
    std::vector<std::string> keys{"robot", "study", "gait", "trunk", "mapper", "legs",
                                  "ik",    "mpc",   "plant", "mpc_formulation"};
    keys.insert(keys.end(), extra.begin(), extra.end());
    const YAML::Node cfg = loadConfig(a.config, keys);
    const std::string w = a.config + ": ";
    if (cfg["robot"] && !given(app, "--robot")) a.robot = configScalar(cfg, "robot", "--config " + a.config);
    if (cfg["controllers"] && !given(app, "--controllers")) {
      a.controllers = configList(cfg, "controllers", "--config " + a.config, "[C1, C5]");
    }
    if (cfg["gait"]) base.sequence = configScalar(cfg, "gait", "--config " + a.config);
    if (cfg["scenario"] && !given(app, "--scenario")) a.scenario = configScalar(cfg, "scenario", "--config " + a.config);
    if (cfg["trials"] && !given(app, "--trials")) a.trials = configInteger(cfg, "trials", "--config " + a.config, 1, 1000);
    if (cfg["seed"] && !given(app, "--seed")) a.seed = configInteger(cfg, "seed", "--config " + a.config, 0, 2147483647);
    if (cfg["mpc_formulation"] && !given(app, "--mpc-formulation"))
      a.formulation = configScalar(cfg, "mpc_formulation", "--config " + a.config);
    readSettings(cfg["study"], w + "study", s);
    readSettings(cfg["trunk"], w + "trunk", base.controller.trunk);
    readSettings(cfg["mapper"], w + "mapper", base.controller.mapper);
    readSettings(cfg["legs"], w + "legs", base.controller.legs);
    readSettings(cfg["ik"], w + "ik", base.controller.ik);
    readSettings(cfg["mpc"], w + "mpc", base.controller.mpc);
    readSettings(cfg["plant"], w + "plant", base.plant);
    readSettings(cfg["footholds"], w + "footholds", base.footholds);
    readSettings(cfg["swing_reach"], w + "swing_reach", base.swing_reach);
  }
  const StudySettings& f = a.flags;
  if (given(app, "--vf")) s.vf = f.vf;
  if (given(app, "--fs")) s.fs = f.fs;
  if (given(app, "--df")) s.df = f.df;
  if (given(app, "--duration")) s.duration = f.duration;
  if (given(app, "--segment")) s.segment = f.segment;
  if (given(app, "--jobs")) s.jobs = f.jobs;
  checkSettings(s, "--");
  base.controller.mpc_formulation = findMpcFormulation(a.formulation);
  findGaitSequence(base.sequence);
}

void addCommonFlags(CLI::App& sub, StudyArgs& a) {
  addNumber(sub, "--vf", a.flags.vf, "m/s", "forward velocity V_f");
  addNumber(sub, "--fs", a.flags.fs, "Hz", "step frequency f_s, > 0");
  addNumber(sub, "--df", a.flags.df, "-", "duty factor D_f, in (0, 1)");
  addNumber(sub, "--duration", a.flags.duration, "s", "walking time of each run, > 0");
  addInteger(sub, "--jobs", a.flags.jobs, "-", "rollouts run in parallel",
             findSettingRange(StudySettings{}, "jobs"));
  sub.add_option("--mpc-formulation", a.formulation, "condensed or sparse")
      ->capture_default_str();
  sub.add_option("--config", a.config,
                 "YAML: robot, controllers, gait, mpc_formulation and sections study, trunk, "
                 "mapper, legs, ik, mpc, plant, footholds and swing_reach (terrain runs); flags "
                 "override it");
  sub.add_option("--out", a.out, "output directory")->required();
  StudySettings s;
  sub.footer("study section (key [unit] = default  range  meaning):\n" + documentSettings(s));
}

struct MarginArgs {
  std::string robot = "hyq", leg = "LF";
  std::string scenario, path, touchdowns, config, out;
  MarginStudySettings flags;
};

void runMarginCommand(const CLI::App& app, MarginArgs a) {
  MarginStudySettings s;
  MarginStudyInput in;
  in.footholds.all_reasons = 0;
  if (!a.config.empty()) {
    const YAML::Node cfg = loadConfig(
        a.config, {"robot", "leg", "scenario", "path", "touchdowns", "study", "footholds"});
    if (cfg["robot"] && !given(app, "--robot")) a.robot = configScalar(cfg, "robot", "--config " + a.config);
    if (cfg["leg"] && !given(app, "--leg")) a.leg = configScalar(cfg, "leg", "--config " + a.config);
    if (cfg["scenario"] && !given(app, "--scenario")) a.scenario = configScalar(cfg, "scenario", "--config " + a.config);
    if (cfg["path"] && !given(app, "--path")) {
      a.path.clear();
      if (cfg["path"].IsSequence()) {
        for (const auto& x : configList(cfg, "path", "--config " + a.config, "[0, 0, 4, 0]"))
          a.path += (a.path.empty() ? "" : ",") + x;
      } else {
        a.path = configScalar(cfg, "path", "--config " + a.config);
      }
    }
    if (cfg["touchdowns"] && !given(app, "--touchdowns"))
      a.touchdowns = configScalar(cfg, "touchdowns", "--config " + a.config);
    readSettings(cfg["study"], a.config + ": study", s);
    readSettings(cfg["footholds"], a.config + ": footholds", in.footholds);
  }
  const MarginStudySettings& f = a.flags;
  if (given(app, "--maps")) s.maps = f.maps;
  if (given(app, "--seed")) s.seed = f.seed;
  if (given(app, "--max-margin")) s.max_margin = f.max_margin;
  if (given(app, "--quantile")) s.quantile = f.quantile;
  if (given(app, "--map-drift")) s.map_drift = f.map_drift;
  if (given(app, "--tracking")) s.tracking = f.tracking;
  checkSettings(s, "--");
  in.robot = a.robot;
  in.leg = findLegIndex(a.leg);
  in.touchdowns = a.touchdowns;
  require(a.scenario.empty() == a.path.empty(), "--scenario and --path go together");
  if (!a.scenario.empty()) {
    const auto v = parseDoubleList("--path", a.path, 4, 1e4);
    ScenarioPath p;
    p.terrain = loadScenario(a.scenario);
    p.from = Vec2(v[0], v[1]);
    p.to = Vec2(v[2], v[3]);
    in.paths.push_back(p);
  }
  Model::load(a.robot);  // bad robots fail before any work
  std::cout << runMarginStudy(in, s, a.out);
}

}  // namespace

void addStudyCommand(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "Control studies (thesis 5.5)");
  study->require_subcommand(1);

  auto c = std::make_shared<StudyArgs>();
  c->robot = "all";
  CLI::App* comp = study->add_subcommand(
      "compensation",
      "Leg-inertia compensation: trot on flat ground under every configuration C1-C6 (separate "
      "runs of equal length after settling) and the switching protocol C1 -> ... -> C6; per "
      "robot and configuration RMS/max velocity error, RMS roll/pitch, RMS/max |w_l|; CSV per "
      "run and a PNG of the velocity error per robot.");
  comp->add_option("--robot", c->robot, "hyq, hyqreal, all or a URDF path")->capture_default_str();
  addNumber(*comp, "--segment", c->flags.segment, "s", "protocol time per configuration");
  addCommonFlags(*comp, *c);
  comp->callback([c, comp] {
    StudyArgs a = *c;
    StudySettings s;
    StudyBase base;
    loadStudyConfig(*comp, a, s, base, {});
    const std::vector<std::string> robots = resolveRobots(a.robot);
    std::cout << runCompensationStudy(robots, s, base, a.out);
  });

  auto t = std::make_shared<StudyArgs>();
  t->robot = "all";
  t->controllers = {"C1", "C5"};
  t->scenario = "examples/scenario_beams.yaml";
  t->flags.vf = 0.4;
  t->flags.duration = 14.0;
  CLI::App* terr = study->add_subcommand(
      "terrain",
      "Terrain crossing: trot across a scenario (default the beam scenario of Fig. 5.7) at "
      "0.4 m/s, f_s = 1.4 Hz, D_f = 0.6 with C1 and C5 on both robots, several trials with "
      "seeded start offsets; success, distance, velocity, pitch, height variation and max "
      "foothold prediction error per trial; CSV per run.");
  terr->add_option("--robot", t->robot, "hyq, hyqreal, all or a URDF path")->capture_default_str();
  terr->add_option("--controllers", t->controllers, "configurations")->capture_default_str();
  terr->add_option("--scenario", t->scenario, "scenario YAML")->capture_default_str();
  addInteger(*terr, "--trials", t->trials, "-", "trials per robot and configuration",
             Range::closed(1, 1000));
  addInteger(*terr, "--seed", t->seed, "-", "seed of the start offsets", kSeedRange);
  addCommonFlags(*terr, *t);
  terr->callback([t, terr] {
    StudyArgs a = *t;
    StudySettings s;
    s.vf = 0.4;
    s.duration = 14.0;
    s.line_gain = 1.0;     // an operator keeps the robot on the course
    s.heading_gain = 1.0;
    StudyBase base;
    loadStudyConfig(*terr, a, s, base,
                    {"controllers", "scenario", "trials", "seed", "footholds", "swing_reach"});
    checkRange("--trials", a.trials, "", Range::closed(1, 1000));
    for (const auto& c : a.controllers) findConfigurationFor("--controllers", c);
    const std::vector<std::string> robots = resolveRobots(a.robot);
    loadScenario(a.scenario);  // bad scenarios fail before any work
    std::cout << runTerrainStudy(robots, a.controllers, a.scenario, a.trials,
                                 static_cast<unsigned>(a.seed), s, base, a.out);
  });

  auto p = std::make_shared<StudyArgs>();
  p->robot = "hyqreal";
  p->controllers = {"C1", "C5"};
  CLI::App* push = study->add_subcommand(
      "push",
      "Push recovery: pushes along trunk x while trotting (default three of 700 N for 0.1 s), "
      "for C1 and C5; RMS/max foothold prediction error per leg, velocity error, roll and "
      "pitch; CSV per run and a PNG with the push times marked.");
  push->add_option("--robot", p->robot, "hyq, hyqreal or a URDF path")->capture_default_str();
  push->add_option("--controllers", p->controllers, "configurations to compare")
      ->capture_default_str();
  addCommonFlags(*push, *p);
  push->callback([p, push] {
    StudyArgs a = *p;
    StudySettings s;
    StudyBase base;
    loadStudyConfig(*push, a, s, base, {"controllers"});
    for (const auto& c : a.controllers) findConfigurationFor("--controllers", c);
    Model::load(a.robot);
    std::cout << runPushStudy(a.robot, a.controllers, s, base, a.out);
  });

  auto mg = std::make_shared<MarginArgs>();
  CLI::App* margin = study->add_subcommand(
      "margin",
      "Uncertainty margin (thesis 4.2.2, Remark 2, Fig. 4.8): feasible footholds per margin "
      "0..M cells over generated obstacle maps (seeded) and/or maps cut every path_step along "
      "straight paths through a scenario; the fraction of maps with no feasible foothold; "
      "with --touchdowns (a rollout's touchdowns.csv) the smallest margin covering the "
      "prediction-error quantile + map drift + tracking, and what it costs. Writes "
      "margin.csv, margin_maps.csv, margin_errors.csv and margin.png.");
  margin->add_option("--robot", mg->robot, "hyq, hyqreal or a URDF path")->capture_default_str();
  margin->add_option("--leg", mg->leg, "LF, RF, LH or RH")->capture_default_str();
  addInteger(*margin, "--maps", mg->flags.maps, "-", "generated obstacle maps (0: none)",
             findSettingRange(MarginStudySettings{}, "maps"));
  addInteger(*margin, "--seed", mg->flags.seed, "-", "seed of the generated maps",
             findSettingRange(MarginStudySettings{}, "seed"));
  addInteger(*margin, "--max-margin", mg->flags.max_margin, "cells", "largest margin, <= 7",
             findSettingRange(MarginStudySettings{}, "max_margin"));
  addNumber(*margin, "--quantile", mg->flags.quantile, "-", "prediction-error quantile");
  addNumber(*margin, "--map-drift", mg->flags.map_drift, "m", "map-drift term");
  addNumber(*margin, "--tracking", mg->flags.tracking, "m", "tracking-error term");
  margin->add_option("--scenario", mg->scenario, "scenario YAML to cut maps from (with --path)");
  margin->add_option("--path", mg->path, "x0,y0,x1,y1: straight path through the scenario [m]");
  margin->add_option("--touchdowns", mg->touchdowns, "touchdowns.csv of a rollout (error_apex[m])");
  margin->add_option("--config", mg->config,
                     "YAML: robot, leg, scenario, path, touchdowns, study and footholds "
                     "sections; flags override");
  margin->add_option("--out", mg->out, "output directory")->required();
  {
    MarginStudySettings ms;
    FootholdEvaluationSettings fs;
    margin->footer("study section (key [unit] = default  range  meaning):\n" +
                   documentSettings(ms) + "footholds section:\n" + documentSettings(fs));
  }
  margin->callback([mg, margin] { runMarginCommand(*margin, *mg); });
}

}  // namespace trotlab::cli
