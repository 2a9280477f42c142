// trotlab tune: gains and weights tuned with NLopt against simulated trot rollouts.
#include <iostream>
#include <thread>

#include "cli/common.hpp"
#include "core/error.hpp"
#include "tuning/tune.hpp"

namespace trotlab::cli {

void addTuneCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "tune",
      "Tune settings-tree keys (gains, MPC weights, ...) with NLopt: minimise a weighted sum of "
      "rollout metrics, each relative to its value at the initial point, over the spec's "
      "scenarios and seeds (a fall costs a fixed penalty plus the fraction of the run it "
      "missed). Writes tune_log.csv (every evaluation), tune_runs.csv (every run's metrics), "
      "best.yaml (the tuned settings: rollout --config takes it), validation.csv (initial vs "
      "best on held-out scenarios and seeds), tune.png and settings.yaml into --out; runs are "
      "cached in tune_cache.csv as they finish, so --resume continues a killed tuning.");
  sub->footer(
      "Spec (YAML): base | settings | scenarios | seeds or trials | start_offset (as for sweep) "
      "| parameters: [{key or keys (tied), min, max, scale: linear|log, init}] | objective: "
      "{metrics: {NAME: WEIGHT}, fall_penalty} | constraints: [{metric, max}] (metric or "
      "fall_rate; NLopt's constraints where the algorithm takes them, penalties otherwise) | "
      "algorithm: {name (LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, LN_SBPLX, GN_DIRECT_L, GN_CRS2_LM, "
      "GN_ISRES, G_MLSL_LDS, ...), local, max_evals, max_time, xtol_rel, ftol_rel, seed} | "
      "validation: {scenarios, seeds}.");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto resume = std::make_shared<bool>(false);
  auto max_evals = std::make_shared<int>(-1);
  auto max_time = std::make_shared<double>(-1.0);
  auto sets = std::make_shared<std::vector<std::string>>();
  auto algorithm = std::make_shared<std::string>();
  sub->add_option("--config", *config, "tune spec YAML (a tuning's settings.yaml is one)")->required();
  sub->add_option("--out", *out, "output directory")->required();
  sub->add_option("--jobs", *jobs, "rollouts of one evaluation run in parallel")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_flag("--resume", *resume, "continue the tuning in --out from its evaluation cache");
  sub->add_option("--max-evals", *max_evals, "evaluations (overrides algorithm.max_evals)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--max-time", *max_time, "[s] stop after (overrides algorithm.max_time)")
      ->check(CLI::Range(0.0, 1e7));
  sub->add_option("--algorithm", *algorithm, "NLopt algorithm (overrides algorithm.name)");
  sub->add_option("--set", *sets, "KEY=VALUE on the runs' base settings tree; repeatable");
  sub->callback([=] {
    const TuneSpec spec = loadTuneSpec(*config, *sets, *max_evals, *max_time, *algorithm);
    TuneOptions o;
    o.jobs = *jobs;
    o.resume = *resume;
    std::cout << runTuning(spec, *out, o);
  });
}

}  // namespace trotlab::cli
