// trotlab rollout: one closed-loop trot rollout on the full (Simbody) or the reduced plant.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "analysis/batch.hpp"
#include "analysis/replay.hpp"
#include "analysis/rollout_report.hpp"
#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "terrain/scenario.hpp"

namespace trotlab::cli {

namespace {

void runRolloutCommand(const Settings& st, const std::map<std::string, std::string>& given,
                       const std::string& out_dir, bool replay) {
  const std::string started = nowUtc();
  RolloutJobBuilder builder;
  const RolloutJob job = builder.build(st, "rollout");
  if (!job.uses_mpc()) {
    // MPC keys set on the command line would have no effect: say so (a config file may
    // well carry an mpc section for other configurations).
    for (const auto& [key, where] : given) {
      if (key.rfind("mpc.", 0) == 0) {
        std::fprintf(stderr,
                     "trotlab: warning: %s (%s) has no effect: controller %s and its switches "
                     "do not run the MPC (C4-C7 do)\n",
                     where.c_str(), key.c_str(), st.controller.c_str());
      }
    }
  }
  const RolloutOutcome r = runJob(job);
  ensureOutputDirectory(out_dir);
  writeSettingsFile(out_dir, st, kRolloutSections, started, {st.robot});
  const std::string summary =
      writeRolloutOutputs(out_dir, "", *job.model, r.result, r.metrics, job.rollout, st.controller);
  if (replay) {
    const ReplayRun run{out_dir, "", hasMpcLog(r.result)};
    writeReplay(run, *job.model, *job.terrain, ReplaySettings{},
                std::filesystem::path(out_dir) / "replay.html");
  }
  std::cout << summary;
}

}  // namespace

void addRolloutCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "rollout",
      "Closed-loop trot rollout on the full multibody plant (Simbody) or the reduced one "
      "(--plant srb) (flat ground or a --scenario, foot contact, 250 Hz control, zero-order "
      "hold). Writes rollout.csv, touchdowns.csv, "
      "summary.yaml, rollout.png and settings.yaml (feed it back with --config to replay) "
      "into --out.");
  auto opts = std::make_shared<SettingsOptions>(
      *sub, Settings{},
      kRolloutSections);
  opts->shorthand("--robot", "robot", "hyq, hyqreal or a path to a URDF quadruped");
  opts->shorthand("--controller", "controller",
                  "C1 = QP+LI+GC, C2 = QP+LI+GC+IC, C3 = QP+LI+IC, C4 = LI+IC+MPC, C5 = IC+MPC, "
                  "C6 = MPC, C7 = MPC+WBC, C8 = PD+GC+WBC (whole-body control)");
  opts->shorthand("--gait", "gait.sequence", "gait sequence G");
  opts->shorthand("--vf", "command.vf", "forward velocity command V_f");
  opts->shorthand("--vy", "command.vy", "lateral velocity command");
  opts->shorthand("--yaw-rate", "command.yaw_rate", "yaw rate command");
  opts->shorthand("--fs", "gait.step_frequency", "step frequency f_s");
  opts->shorthand("--df", "gait.duty_factor", "duty factor D_f");
  opts->shorthand("--hs", "gait.step_height", "step height h_s");
  opts->shorthand("--duration", "rollout.duration", "walking time after settling");
  opts->shorthand("--settle", "rollout.settle", "standing time before the gait");
  opts->shorthand("--rate", "control_rate", "control task rate");
  opts->shorthand("--dt", "plant.time_step", "plant integration step");
  opts->shorthand("--plant", "plant.model",
                  "simbody (full multibody) or srb (the MPC's single rigid body, CVODE)");
  opts->listShorthand("--push", "pushes",
                      "push FORCE@START+DURATION [N@s+s], body-x by default, e.g. 700@2.0+0.1; "
                      "append @body:x,y,z or @world:x,y,z for another direction");
  opts->shorthand("--scenario", "scenario",
                  "terrain scenario YAML (examples/scenario_*.yaml): foot contact on it and "
                  "terrain-aware footholds (4.2-4.3, 5.3)");
  opts->listShorthand("--switch", "switches",
                  "configuration switches CONFIG@TIME [s], e.g. C2@3.0 (the thesis' protocol)");
  opts->shorthand("--mpc-rate", "mpc.rate", "MPC solves per second (divides --rate)");
  opts->shorthand("--mpc-samples", "mpc.samples",
                  "MPC horizon samples N (solve cost grows as N^3 condensed, N sparse)");
  opts->shorthand("--mpc-cycles", "mpc.horizon_cycles", "MPC horizon in gait cycles");
  opts->shorthand("--mpc-dt", "mpc.sample_time",
                  "MPC sampling time dt_s; > 0 overrides --mpc-samples (N = horizon / dt_s)");
  opts->shorthand("--mpc-weight-input", "mpc.weight_input", "MPC input weight K");
  opts->shorthand("--mpc-formulation", "mpc.formulation",
                  "condensed (dense), sparse (Riccati interior point) or auto (by N)");
  opts->switchShorthand("--mpc-log", "rollout.log_mpc",
                        "write mpc.csv: each solve's CoM reference and predicted trajectory");
  opts->shorthand("--export-qp", "rollout.export_qp_at",
                  "write mpc_qp.json: the MPC QP solved first at or after this time");
  auto out = std::make_shared<std::string>();
  sub->add_option("--out", *out, "output directory")->required();
  auto replay = std::make_shared<bool>(false);
  sub->add_flag("--replay", *replay,
                "also write replay.html: the run in 3D in the browser (trotlab replay, with "
                "its default replay.* settings)");
  sub->callback([opts, out, replay] {
    const Settings st = opts->resolve();
    runRolloutCommand(st, opts->givenKeys(), *out, *replay);
  });
}

}  // namespace trotlab::cli
