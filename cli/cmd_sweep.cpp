// trotlab sweep: parameter sweeps over the settings tree (parallel, resumable, sharded).
#include <iostream>
#include <thread>

#include "analysis/sweep.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"

namespace trotlab::cli {

namespace {

/// "I/N" with 1 <= I <= N.
void parseShard(const std::string& text, int& shard, int& shards) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) {
    throw InputError("--shard '" + text + "': expected I/N, e.g. 2/4 (the second of four shards)");
  }
  shards = parseInteger("--shard '" + text + "' N", text.substr(slash + 1), 1, 100000);
  shard = parseInteger("--shard '" + text + "' I", text.substr(0, slash), 1, shards);
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Parameter sweep: every point of a spec's grid / zip / random / Latin-hypercube "
      "parameters x scenarios x robots x controllers x seeds as a rollout, on --jobs threads. "
      "Writes sweep_runs.csv (one row per run: its parameters and every metric), "
      "sweep_points.csv (per point, group and metric: mean, min, max over seeds; fall rate), "
      "sweep_timing.csv (this machine's timings), sweep_pareto.csv, plots and settings.yaml "
      "into --out; rows go to sweep_journal.csv as runs finish (--resume continues an "
      "interrupted sweep, --shard I/N runs every N-th run; 'sweep merge' joins the shards).");
  sub->footer(
      "Spec (YAML): base: FILE | settings: {TREE} | scenarios: [{name, set: {KEY: VALUE}}] | "
      "robots: [..] | controllers: [..] | seeds: [..] or trials: N | start_offset: {y, yaw} | "
      "parameters: {grid: {KEY: [values]}, zip: [{KEY: [..], KEY: [..]}], random|lhs: {count, "
      "seed, ranges: {KEY: {min, max, scale: linear|log}}}, points: {keys, values}} | plot: "
      "{metrics: [..]}. Any key of the settings tree (trotlab rollout --help) can be swept. "
      "Seed 0 = the base start pose; seed s > 0 offsets the start y and yaw uniformly within "
      "start_offset.");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto shard = std::make_shared<std::string>("1/1");
  auto jobs = std::make_shared<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto resume = std::make_shared<bool>(false);
  auto keep = std::make_shared<bool>(false);
  auto sets = std::make_shared<std::vector<std::string>>();
  sub->add_option("--config", *config, "sweep spec YAML (a sweep's settings.yaml is one)");
  sub->add_option("--set", *sets,
                  "KEY=VALUE: set one key of the runs' base settings tree after the spec's "
                  "settings, e.g. --set rollout.duration=4; repeatable");
  sub->add_option("--out", *out, "output directory");
  sub->add_option("--jobs", *jobs, "rollouts run in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_option("--shard", *shard, "I/N: run only runs I-1, I-1+N, I-1+2N, ... of the sweep")
      ->capture_default_str();
  sub->add_flag("--resume", *resume,
                "continue the interrupted sweep in --out: run only the runs its journal lacks");
  sub->add_flag("--keep-runs", *keep,
                "also write each run's rollout files (rollout.csv, summary.yaml, settings.yaml, "
                "...) into --out/runs/");
  CLI::App* merge = sub->add_subcommand(
      "merge", "Merge shard folders of one sweep into --out, as the unsharded sweep writes it.");
  auto merge_out = std::make_shared<std::string>();
  auto shard_dirs = std::make_shared<std::vector<std::string>>();
  merge->add_option("--out", *merge_out, "output directory")->required();
  merge->add_option("shards", *shard_dirs, "the shard folders")->required();
  merge->callback([merge_out, shard_dirs] {
    std::vector<std::filesystem::path> dirs(shard_dirs->begin(), shard_dirs->end());
    std::cout << mergeSweeps(dirs, *merge_out);
  });
  sub->callback([sub, merge, config, out, shard, jobs, resume, keep, sets] {
    if (merge->parsed()) return;
    if (config->empty()) throw InputError("--config: a sweep spec is required (see trotlab sweep --help)");
    if (out->empty()) throw InputError("--out: an output directory is required");
    SweepOptions o;
    o.jobs = *jobs;
    o.resume = *resume;
    o.keep_runs = *keep;
    parseShard(*shard, o.shard, o.shards);
    const SweepSpec spec = loadSweepSpec(*config, *sets);
    std::cout << runSweep(spec, *out, o);
    (void)sub;
  });
}

}  // namespace trotlab::cli
