// The MPC's QP solvers on exported closed-loop QPs: HyQReal under C5 trotting at 0.5 m/s,
// the QP solved first after 1 s of walking, for N in {10, 20, 40, 80, 160}, with the
// default input weight (weights:0; `auto`, raised where the sampling is finer than N = 20
// over two cycles) and with the thesis' K = 1e-9 at every N (weights:1: the forces weighted
// only by the tiny K, the harder, worse-conditioned QPs). Each solver
// solves the same problem cold on one thread: dense Goldfarb-Idnani on the condensed QP,
// the CHOLMOD interior point and the Riccati interior point on the stage QP (its general
// sparse form and its stage form). Counters: median and p99 solve time, iterations, and the
// objective's relative difference to the Riccati solution (in the stage form's measure).
// The condensed QP of N = 160 is not generated (its dense export is beyond the QP file
// reader's size cap): dense is not run there.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "analysis/batch.hpp"
#include "qp/qp_file.hpp"
#include "qp/riccati_qp.hpp"

namespace {

using namespace trotlab;

/// The exported QP of a short closed-loop rollout (generated once per N and formulation).
const QpFile& exportedQp(int N, const std::string& formulation, bool thesis_weight) {
  static std::map<std::tuple<int, std::string, bool>, QpFile> cache;
  const auto key = std::make_tuple(N, formulation, thesis_weight);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Settings st;
  st.robot = "hyqreal";
  st.controller = "C5";
  st.rollout.command.v_H.x() = 0.5;
  st.rollout.settle = 0.3;
  st.rollout.duration = 1.2;
  st.rollout.export_qp_at = 1.3;
  st.control.mpc.samples = N;
  st.control.mpc.formulation = formulation;
  if (thesis_weight) st.control.mpc.weight_input = 1e-9;
  RolloutJobBuilder builder;
  const RolloutOutcome out = runJob(builder.build(st, "bench"));
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() /
                                    ("trotlab_bench_qp_" + std::to_string(::getpid()) + ".json");
  std::ofstream(tmp) << out.result.qp_export;
  QpFile f = readQpFile(tmp, "bench");
  std::filesystem::remove(tmp);
  return cache.emplace(key, std::move(f)).first->second;
}

enum Solver { kDense = 0, kSparseIpm = 1, kRiccati = 2 };

void BM_QpSolvers(benchmark::State& st) {
  const int N = static_cast<int>(st.range(0));
  const auto solver = static_cast<Solver>(st.range(1));
  if (solver == kDense && N > 80) {
    st.SkipWithError("no condensed export at N = 160 (beyond the QP file size cap)");
    for (auto _ : st) {
    }
    return;
  }
  const QpFile& f = exportedQp(N, N > 80 ? "sparse" : "condensed", st.range(2) == 1);
  const SparseQpProblem sparse_form = f.stages.toSparse();
  const QpProblem dense_form = solver == kDense ? f.flat.toDense() : QpProblem{};
  RiccatiQpSolver riccati;
  SparseQpSolver cholmod;
  const StageQpSolution reference = riccati.solve(f.stages);
  const double f_ref = reference.objective;
  std::vector<double> times;
  int iterations = 0;
  double objective = 0.0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Eigen::VectorXd> xs, us;
    if (solver == kDense) {
      const QpSolution s = solveDenseQp(dense_form);
      times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      iterations = s.iterations;
      splitFlatSolution(f, s.x, xs, us);
      objective = calcStageObjective(f.stages, xs, us);
    } else if (solver == kSparseIpm) {
      const QpSolution s = cholmod.solve(sparse_form);
      times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      iterations = s.iterations;
      objective = s.objective;
    } else {
      const StageQpSolution s = riccati.solve(f.stages);
      times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      iterations = s.iterations;
      objective = s.objective;
    }
  }
  std::sort(times.begin(), times.end());
  st.counters["median_us"] = times[times.size() / 2];
  st.counters["p99_us"] = times[static_cast<std::size_t>(0.99 * (times.size() - 1))];
  st.counters["iterations"] = iterations;
  st.counters["rel_obj_diff"] = std::abs(objective - f_ref) / (1.0 + std::abs(f_ref));
}

BENCHMARK(BM_QpSolvers)
    ->ArgsProduct({{10, 20, 40, 80, 160}, {kDense, kSparseIpm, kRiccati}, {0, 1}})
    ->ArgNames({"N", "solver", "weights"})
    ->Iterations(30)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
