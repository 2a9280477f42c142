// trotlab qp solve: an exported QP solved by one of trotlab's solvers, timed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/common.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "qp/qp_file.hpp"
#include "qp/riccati_qp.hpp"

namespace trotlab::cli {

namespace {

struct QpArgs {
  std::string file, solver = "riccati-ipm", out;
  int repeat = 1;
};

struct Outcome {
  QpStatus status = QpStatus::MaxIterations;
  int iterations = 0;
  double objective = 0.0;        ///< of the problem solved
  KktResiduals kkt;              ///< of the problem solved
  Eigen::VectorXd x;             ///< flat solution (dense, sparse-ipm) or stage solution as flat
  std::vector<Eigen::VectorXd> xs, us;  ///< stage form (when the file has it)
};

void runQpSolve(const QpArgs& a) {
  const QpFile f = readQpFile(a.file, "qp solve");
  if (a.solver == "riccati-ipm" && !f.has_stages) {
    throw InputError("qp solve: '" + a.file + "' has no stage_qp (the stage structure the "
                     "Riccati solver needs; export it again with this version): use --solver "
                     "dense or sparse-ipm");
  }
  std::vector<double> times;
  Outcome o;
  QpProblem dense;
  if (a.solver == "dense") dense = f.flat.toDense();
  SparseQpSolver sparse;
  RiccatiQpSolver riccati;
  for (int k = 0; k < a.repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    if (a.solver != "riccati-ipm") {
      const QpSolution s = a.solver == "dense" ? solveDenseQp(dense) : sparse.solve(f.flat);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      o.status = s.status;
      o.iterations = s.iterations;
      o.objective = s.objective;
      o.x = s.x;
      if (k == 0) o.kkt = a.solver == "dense" ? calcKktResiduals(dense, s) : calcKktResiduals(f.flat, s);
    } else {
      const StageQpSolution s = riccati.solve(f.stages);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      o.status = s.status;
      o.iterations = s.iterations;
      o.objective = s.objective;
      o.xs = s.x;
      o.us = s.u;
      if (k == 0) o.kkt = calcKktResiduals(f.stages, s);
    }
  }
  if (a.solver != "riccati-ipm" && f.has_stages && o.x.size()) splitFlatSolution(f, o.x, o.xs, o.us);
  std::sort(times.begin(), times.end());
  const double median = times[times.size() / 2];
  const bool ok = o.status == QpStatus::Solved;
  std::printf("qp solve: %s, solver %s (%s form)\n", a.file.c_str(), a.solver.c_str(),
              a.solver == "riccati-ipm" ? "stage" : f.formulation.c_str());
  std::printf("status: %s\niterations: %d\n", toString(o.status).c_str(), o.iterations);
  if (ok) {
    std::printf("objective: %.12g  (of the problem solved)\n", o.objective);
    if (f.has_stages && !o.us.empty()) {
      std::printf("objective_stage_form: %.12g  (comparable across solvers and forms)\n",
                  calcStageObjective(f.stages, o.xs, o.us));
    }
    std::printf("kkt: stationarity %.3g, primal %.3g, dual %.3g, complementarity %.3g\n",
                o.kkt.stationarity, o.kkt.primal, o.kkt.dual, o.kkt.complementarity);
  }
  std::printf("time: median %.6f s over %d solves (cold, one thread)\n", median, a.repeat);
  if (!a.out.empty()) {
    JsonWriter j;
    j.beginObject();
    j.key("file").value(a.file);
    j.key("solver").value(a.solver);
    j.key("status").value(toString(o.status));
    j.key("iterations").value(o.iterations);
    j.key("median_time_s").value(median);
    if (ok) {
      j.key("objective").value(o.objective);
      if (o.x.size()) j.key("x").value(o.x);
      if (!o.us.empty()) {
        j.key("u").beginArray();
        for (const auto& u : o.us) j.value(u);
        j.endArray();
        j.key("x_stages").beginArray();
        for (const auto& x : o.xs) j.value(x);
        j.endArray();
      }
    }
    j.endObject();
    writeFileAtomically(a.out, j.str());
  }
}

}  // namespace

void addQpCommand(CLI::App& app) {
  CLI::App* qp = app.add_subcommand("qp", "QP tools: solve an exported MPC QP");
  qp->require_subcommand(1);
  CLI::App* solve = qp->add_subcommand(
      "solve",
      "Solve a QP exported by `trotlab rollout --export-qp T` (mpc_qp.json) with one of "
      "trotlab's solvers: dense (Goldfarb-Idnani on the exported form), sparse-ipm (interior "
      "point with CHOLMOD on the exported form) or riccati-ipm (interior point with a Riccati "
      "recursion on the stage structure). Prints status, objective, KKT residuals, "
      "iterations and the median time of --repeat cold solves.");
  auto a = std::make_shared<QpArgs>();
  solve->add_option("FILE", a->file, "exported QP (JSON)")->required();
  solve->add_option("--solver", a->solver, "dense, sparse-ipm or riccati-ipm")
      ->check(CLI::IsMember({"dense", "sparse-ipm", "riccati-ipm"}))
      ->capture_default_str();
  addInteger(*solve, "--repeat", a->repeat, "-", "solves to time (the median is printed)",
             Range::closed(1, 100000));
  solve->add_option("--out", a->out, "write the solution as JSON");
  solve->callback([a, solve] {
    require(!(given(*solve, "--out") && a->out.empty()), "--out: empty path (give a file)");
    runQpSolve(*a);
  });
}

}  // namespace trotlab::cli
