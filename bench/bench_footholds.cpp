// Exact foothold evaluation (thesis 4.2.2) of one 15 x 15 heightmap, all four criteria,
// HyQ LF. The maps are the generated obstacle family (bars, gaps, steps, pallets at any yaw,
// 10% flat; analysis/margin_study.hpp), cycled. Google Benchmark's repetitions report the
// mean/median of the per-iteration mean; the counters med_us / p99_us / max_us are the
// median, 99th percentile and maximum of 10000 single evaluations timed one by one.
//   trotlab_bench --benchmark_filter=Foothold --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "analysis/margin_study.hpp"
#include "control/scaled_defaults.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "terrain/scenario.hpp"

namespace {

using namespace trotlab;

struct Maps {
  std::shared_ptr<const Model> model = Model::load("hyq");
  std::vector<FootholdMap> maps;
  Maps() {
    MapRng rng(2024);
    FootholdEvaluationSettings s;
    for (int k = 0; k < 1000; ++k) {
      const auto t = generateObstacleTerrain(rng, s.resolution);
      maps.push_back(footholdMapAt(*model, LF, *t, Vec2::Zero(), 0.0, 0.0, s));
    }
  }
};

// Times `calls` single calls of f(i) one by one; puts their median, 99th percentile and
// maximum into the counters med_us, p99_us, max_us.
template <class F>
void timeSingleCalls(benchmark::State& st, int calls, F f) {
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(calls));
  for (int i = 0; i < calls; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f(i);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(us.begin(), us.end());
  st.counters["med_us"] = us[us.size() / 2];
  st.counters["p99_us"] = us[static_cast<std::size_t>(0.99 * us.size())];
  st.counters["max_us"] = us.back();
}

const Maps& maps() {
  static const Maps m;
  return m;
}

void BM_FootholdEvaluation(benchmark::State& st) {
  const Maps& m = maps();
  FootholdEvaluationSettings s;
  s.all_reasons = static_cast<int>(st.range(0));
  const FootholdEvaluator ev(*m.model, LF, s);
  FootholdEvaluation out;
  std::size_t k = 0;
  for (auto _ : st) {
    ev.evaluate(m.maps[k], {}, out);
    benchmark::DoNotOptimize(out.optimal_row);
    if (++k == m.maps.size()) k = 0;
  }
  // Single evaluations timed one by one: median and tail.
  timeSingleCalls(st, 10000, [&](int i) {
    ev.evaluate(m.maps[i % m.maps.size()], {}, out);
    benchmark::DoNotOptimize(out.optimal_row);
  });
  double feasible = 0;
  for (const auto& map : m.maps) feasible += ev.evaluate(map).feasibleCount();
  st.counters["feasible_per_map"] = feasible / m.maps.size();
}
BENCHMARK(BM_FootholdEvaluation)->Arg(0)->Arg(1)->ArgName("all_reasons")
    ->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The flat map alone (every cell reachable: the most collision work with no early out).
void BM_FootholdEvaluationFlat(benchmark::State& st) {
  const Maps& m = maps();
  FootholdEvaluationSettings s;
  const FootholdEvaluator ev(*m.model, LF, s);
  const FootholdMap flat = footholdMapAt(*m.model, LF, FlatTerrain(0.0), Vec2::Zero(), 0.0, 0.0, s);
  FootholdEvaluation out;
  for (auto _ : st) {
    ev.evaluate(flat, {}, out);
    benchmark::DoNotOptimize(out.optimal_row);
  }
}
BENCHMARK(BM_FootholdEvaluationFlat)->Unit(benchmark::kMicrosecond)->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The controller's foothold adjuster (setupTerrainAwareness): extraction of the map, the
// evaluation and the swing-reach lookahead (reach_samples 0 = off, 16 = default), HyQ LF
// trotting at 0.4 m/s along the beam course of examples/scenario_beams.yaml: nominal
// footholds every 1 cm from x = 1.0 to 5.3 m at y = 0.2, lift-off one stride behind. Same
// counters as above, over the 430 footholds cycled.
void BM_FootholdAdjuster(benchmark::State& st) {
  const auto model = Model::load("hyq");
  const std::shared_ptr<const Terrain> terrain =
      loadScenario(std::filesystem::path(__FILE__).parent_path().parent_path() / "examples" /
                   "scenario_beams.yaml");
  ControllerSettings cs;
  cs.gait.step_height = 0.15;
  resolveScaledDefaults(calcRobotScale(*model), cs);  // the stride below reads f_s
  SwingReachSettings reach;
  reach.reach_samples = static_cast<int>(st.range(0));
  FootholdEvaluationSettings fs;
  fs.margin = 2;
  auto adjust = makeFootholdAdjuster(model, terrain, cs, fs, reach);
  const Vec3 v(0.4, 0.0, 0.0);
  const double stride = v.x() / cs.gait.step_frequency;
  std::vector<Vec3> nominal, liftoff;
  for (double x = 1.0; x < 5.3; x += 0.01) {
    nominal.emplace_back(x, 0.2, 0.0);
    liftoff.emplace_back(x - stride, 0.2, terrain->findHeight(x - stride, 0.2));
  }
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(adjust(LF, nominal[k], 0.0, &liftoff[k], v));
    if (++k == nominal.size()) k = 0;
  }
  timeSingleCalls(st, 4300, [&](int i) {
    const std::size_t j = static_cast<std::size_t>(i) % nominal.size();
    benchmark::DoNotOptimize(adjust(LF, nominal[j], 0.0, &liftoff[j], v));
  });
}
BENCHMARK(BM_FootholdAdjuster)->Arg(0)->Arg(16)->ArgName("reach_samples")
    ->Unit(benchmark::kMicrosecond)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
