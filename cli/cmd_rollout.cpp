// trotlab rollout: one closed-loop trot rollout on the Simbody plant.
#include <iostream>

#include "analysis/rollout_report.hpp"
#include "cli/common.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "control/terrain_awareness.hpp"
#include "terrain/scenario.hpp"

namespace trotlab::cli {

namespace {

struct RolloutArgs {
  std::string robot = "hyqreal";
  std::string controller = "C1";
  std::string sequence = "trot";
  std::string config;
  std::string out;
  std::vector<std::string> pushes;
  std::vector<std::string> switches;
  std::string formulation = "condensed";
  std::string scenario;
  double export_qp_at = -1.0;
  bool mpc_log = false;
  MpcSettings mpc;
  RolloutSettings rollout;
  GaitSettings gait;
  PlantSettings plant;
};

void runRolloutCommand(const CLI::App& app, RolloutArgs a) {
  RolloutSettings rs;
  ControllerSettings cs;
  PlantSettings ps;
  std::vector<std::string> pushes;
  if (!a.config.empty()) {
    const YAML::Node cfg =
        loadConfig(a.config, {"robot", "controller", "gait", "rollout", "gait_timing", "trunk",
                              "mapper", "legs", "ik", "plant", "pushes", "mpc", "switches",
                              "mpc_formulation", "scenario"});
    if (cfg["robot"] && !given(app, "--robot")) a.robot = configScalar(cfg, "robot", "--config " + a.config);
    if (cfg["controller"] && !given(app, "--controller"))
      a.controller = configScalar(cfg, "controller", "--config " + a.config);
    if (cfg["gait"] && !given(app, "--gait")) a.sequence = configScalar(cfg, "gait", "--config " + a.config);
    if (cfg["scenario"] && !given(app, "--scenario"))
      a.scenario = configScalar(cfg, "scenario", "--config " + a.config);
    const std::string w = a.config + ": ";
    readSettings(cfg["rollout"], w + "rollout", rs);
    readSettings(cfg["gait_timing"], w + "gait_timing", cs.gait);
    readSettings(cfg["trunk"], w + "trunk", cs.trunk);
    readSettings(cfg["mapper"], w + "mapper", cs.mapper);
    readSettings(cfg["legs"], w + "legs", cs.legs);
    readSettings(cfg["ik"], w + "ik", cs.ik);
    readSettings(cfg["plant"], w + "plant", ps);
    readSettings(cfg["mpc"], w + "mpc", cs.mpc);
    if (cfg["mpc_formulation"] && !given(app, "--mpc-formulation"))
      a.formulation = configScalar(cfg, "mpc_formulation", "--config " + a.config);
    if (cfg["switches"] && !given(app, "--switch")) {
      a.switches = configList(cfg, "switches", "--config " + a.config, "[C2@3.0, C3@6.0]");
    }
    if (cfg["pushes"]) {
      pushes = configList(cfg, "pushes", "--config " + a.config, "[700@2.0+0.1]");
    }
  }
  // Flags given on the command line override the config file.
  if (given(app, "--vf")) rs.command.v_H.x() = a.rollout.command.v_H.x();
  if (given(app, "--vy")) rs.command.v_H.y() = a.rollout.command.v_H.y();
  if (given(app, "--yaw-rate")) rs.command.yaw_rate = a.rollout.command.yaw_rate;
  if (given(app, "--duration")) rs.duration = a.rollout.duration;
  if (given(app, "--settle")) rs.settle = a.rollout.settle;
  if (given(app, "--rate")) rs.control_rate = a.rollout.control_rate;
  if (given(app, "--fs")) cs.gait.step_frequency = a.gait.step_frequency;
  if (given(app, "--df")) cs.gait.duty_factor = a.gait.duty_factor;
  if (given(app, "--hs")) cs.gait.step_height = a.gait.step_height;
  if (given(app, "--dt")) ps.time_step = a.plant.time_step;
  if (given(app, "--push")) pushes = a.pushes;
  if (given(app, "--mpc-rate")) cs.mpc.rate = a.mpc.rate;
  if (given(app, "--mpc-samples")) cs.mpc.samples = a.mpc.samples;
  if (given(app, "--mpc-cycles")) cs.mpc.horizon_cycles = a.mpc.horizon_cycles;
  if (given(app, "--mpc-weight-input")) cs.mpc.weight_input = a.mpc.weight_input;
  if (given(app, "--mpc-dt")) cs.mpc.sample_time = a.mpc.sample_time;
  checkRange("--mpc-dt", cs.mpc.sample_time, "s", Range::closed(0.0, 100.0));
  checkRange("--mpc-samples", cs.mpc.samples, "", Range::closed(1, kMaxMpcSamples));
  checkRange("--mpc-rate", cs.mpc.rate, "Hz", Range::openLow(0.0, 1e4));
  checkRange("--mpc-weight-input", cs.mpc.weight_input, "1/N^2", Range::openLow(0.0, 1e3));
  cs.mpc_formulation = findMpcFormulation(a.formulation);
  cs.task_rate = rs.control_rate;
  rs.export_qp_at = a.export_qp_at;
  rs.log_mpc = a.mpc_log;
  checkRange("--duration", rs.duration, "s", Range::openLow(0.0, 3600.0));
  checkRange("--rate", rs.control_rate, "Hz", Range::closed(10.0, 10000.0));
  checkRange("--dt", ps.time_step, "s", Range::closed(1e-5, 2e-3));
  checkRange("--fs", cs.gait.step_frequency, "Hz", kStepFrequencyRange);
  checkRange("--df", cs.gait.duty_factor, "", kDutyFactorRange);
  checkRange("--hs", cs.gait.step_height, "m", kStepHeightRange);
  checkSettings(rs, "rollout.");
  for (const auto& p : pushes) rs.pushes.push_back(parsePush(p));
  const ControlConfiguration config = findConfigurationFor("--controller", a.controller);
  std::vector<ConfigurationSwitch> switches;
  for (const auto& sw : a.switches) {
    const auto at = sw.find('@');
    if (at == std::string::npos) {
      throw InputError("--switch '" + sw + "': expected CONFIG@TIME, e.g. C2@3.0 [s]");
    }
    switches.push_back({parseDouble("--switch '" + sw + "' time", sw.substr(at + 1)),
                        findConfigurationFor("--switch '" + sw + "'", sw.substr(0, at))});
  }
  const GaitSequence seq = findGaitSequence(a.sequence);
  const auto model = Model::load(a.robot);
  std::shared_ptr<const Terrain> terrain = std::make_shared<FlatTerrain>();
  if (!a.scenario.empty()) terrain = loadScenario(a.scenario);
  Plant plant(model, terrain, ps);
  LocomotionController controller(model, config, cs, seq);
  if (!a.scenario.empty()) setupTerrainAwareness(controller, model, terrain);
  const RolloutResult r = runRollout(plant, controller, rs, switches);
  ensureOutputDirectory(a.out);
  const std::string summary = writeRolloutOutputs(a.out, "", *model, r, rs, a.controller);
  std::cout << summary;
}

}  // namespace

void addRolloutCommand(CLI::App& app) {
  auto a = std::make_shared<RolloutArgs>();
  CLI::App* sub = app.add_subcommand(
      "rollout",
      "Closed-loop trot rollout on the Simbody plant (flat ground, foot contact, 250 Hz "
      "control, zero-order hold). Writes rollout.csv (250 Hz), touchdowns.csv, summary.yaml "
      "and rollout.png into --out.");
  sub->add_option("--robot", a->robot, "hyq, hyqreal or a path to a URDF quadruped")
      ->capture_default_str();
  sub->add_option("--controller", a->controller,
                  "control configuration: C1 = QP+LI+GC, C2 = QP+LI+GC+IC, C3 = QP+LI+IC, "
                  "C4 = LI+IC+MPC, C5 = IC+MPC, C6 = MPC")
      ->capture_default_str();
  sub->add_option("--gait", a->sequence, "gait sequence G: trot, pace, bound, crawl")
      ->capture_default_str();
  addNumber(*sub, "--vf", a->rollout.command.v_H.x(), "m/s", "forward velocity command V_f");
  addNumber(*sub, "--vy", a->rollout.command.v_H.y(), "m/s", "lateral velocity command");
  addNumber(*sub, "--yaw-rate", a->rollout.command.yaw_rate, "rad/s", "yaw rate command");
  addNumber(*sub, "--fs", a->gait.step_frequency, "Hz", "step frequency f_s, > 0");
  addNumber(*sub, "--df", a->gait.duty_factor, "-", "duty factor D_f, in (0, 1)");
  addNumber(*sub, "--hs", a->gait.step_height, "m", "step height h_s");
  addNumber(*sub, "--duration", a->rollout.duration, "s", "walking time after settling, > 0");
  addNumber(*sub, "--settle", a->rollout.settle, "s", "standing time before the gait");
  addNumber(*sub, "--rate", a->rollout.control_rate, "Hz", "control task rate");
  addNumber(*sub, "--dt", a->plant.time_step, "s", "plant integration step");
  sub->add_option("--push", a->pushes,
                  "push FORCE@START+DURATION [N@s+s], body-x by default, e.g. 700@2.0+0.1; "
                  "append @body:x,y,z or @world:x,y,z for another direction; repeatable");
  sub->add_option("--scenario", a->scenario,
                  "terrain scenario YAML (examples/scenario_*.yaml): foot contact on it and "
                  "terrain-aware footholds (4.2-4.3, 5.3); default flat ground");
  sub->add_option("--switch", a->switches,
                  "switch configuration at a time, CONFIG@TIME [s], e.g. C2@3.0; repeatable "
                  "(the thesis' C1 -> C2 -> ... protocol)");
  addNumber(*sub, "--mpc-rate", a->mpc.rate, "Hz", "MPC solves per second (divides --rate)");
  addInteger(*sub, "--mpc-samples", a->mpc.samples, "-",
             "MPC horizon samples N, 1.." + std::to_string(kMaxMpcSamples) +
                 " (solve cost grows as N^3 condensed, N sparse)",
             findSettingRange(MpcSettings{}, "samples"));
  addInteger(*sub, "--mpc-cycles", a->mpc.horizon_cycles, "-", "MPC horizon in gait cycles",
             findSettingRange(MpcSettings{}, "horizon_cycles"));
  addNumber(*sub, "--mpc-dt", a->mpc.sample_time, "s",
            "MPC sampling time dt_s; > 0 overrides --mpc-samples (N = horizon / dt_s)");
  addNumber(*sub, "--mpc-weight-input", a->mpc.weight_input, "1/N^2", "MPC input weight K");
  sub->add_option("--mpc-formulation", a->formulation, "condensed (dense) or sparse (CHOLMOD)")
      ->capture_default_str();
  sub->add_flag("--mpc-log", a->mpc_log,
                "write mpc.csv: each solve's CoM reference and predicted trajectory (Fig. 5.4)");
  addNumber(*sub, "--export-qp", a->export_qp_at, "s",
            "write mpc_qp.json: the MPC QP solved first at or after this time");
  sub->add_option("--config", a->config,
                  "YAML file: robot, controller, gait, pushes, and sections rollout, "
                  "gait_timing, trunk, mapper, legs, ik, plant (keys below); flags override");
  sub->add_option("--out", a->out, "output directory")->required();
  ControllerSettings cs;
  PlantSettings ps;
  RolloutSettings rs;
  sub->footer("Config sections (key [unit] = default  range  meaning):\nrollout:\n" +
              documentSettings(rs) + "gait_timing:\n" + documentSettings(cs.gait) +
              "trunk:\n" + documentSettings(cs.trunk) + "mapper:\n" +
              documentSettings(cs.mapper) + "legs:\n" + documentSettings(cs.legs) + "ik:\n" +
              documentSettings(cs.ik) + "mpc:\n" + documentSettings(cs.mpc) + "plant:\n" +
              documentSettings(ps));
  sub->callback([a, sub] { runRolloutCommand(*sub, *a); });
}

}  // namespace trotlab::cli
