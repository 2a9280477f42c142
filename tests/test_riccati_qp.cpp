// The Riccati interior point on stage-wise QPs against the dense Goldfarb-Idnani solver on
// the same problem in its general form (toSparse().toDense()): same optimum, KKT residuals
// of the stage solution, infeasibility reported, warm starts that leave the optimum alone.
#include <random>

#include <gtest/gtest.h>

#include "qp/qp.hpp"
#include "qp/riccati_qp.hpp"
#include "qp/stage_qp.hpp"

namespace trotlab {
namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

Mat randomMatrix(std::mt19937& rng, int r, int c, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  Mat m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = n(rng);
  return m;
}

/// A random stage QP with a strictly feasible point: inputs of varying size (0 to 3),
/// input boxes, polytopic state rows, cross terms; dense or sparse dynamics (the solver
/// takes the products with a sparse A by its columns). Its optimum is unique (R > 0, Q >= 0).
StageQp randomStageQp(std::mt19937& rng, int N, int nx, bool sparse_dynamics = false) {
  std::uniform_int_distribution<int> nu_of(0, 3);
  std::uniform_real_distribution<double> U(0.2, 1.0);
  StageQp p;
  p.x0 = randomMatrix(rng, nx, 1);
  p.stages.resize(N + 1);
  std::vector<Vec> xf(N + 1), uf(N);  // the feasible point the constraints are built around
  xf[0] = p.x0;
  for (int k = 0; k <= N; ++k) {
    QpStage& s = p.stages[k];
    const int nu = k < N ? nu_of(rng) : 0;
    // The stage Hessian [Q S^T; S R] = M M^T + diag(0, I): positive semidefinite, R > 0.
    const Mat M = randomMatrix(rng, nx + nu, nx + nu, 0.7);
    Mat H = M * M.transpose();
    H.bottomRightCorner(nu, nu) += Mat::Identity(nu, nu);
    s.Q = H.topLeftCorner(nx, nx);
    s.R = H.bottomRightCorner(nu, nu);
    s.S = H.bottomLeftCorner(nu, nx);
    s.q = randomMatrix(rng, nx, 1);
    s.r = randomMatrix(rng, nu, 1);
    if (k < N) {
      uf[k] = randomMatrix(rng, nu, 1, 0.3);
      s.A = Mat::Identity(nx, nx) + randomMatrix(rng, nx, nx, 0.2);
      if (sparse_dynamics) {  // the identity and one integrator entry per row (the solver's
                              // sparse-A path)
        std::uniform_int_distribution<int> col(0, nx - 1);
        s.A = Mat::Identity(nx, nx);
        for (int i = 0; i < nx; ++i) s.A(i, col(rng)) += randomMatrix(rng, 1, 1, 0.3)(0, 0);
      }
      s.B = randomMatrix(rng, nx, nu);
      s.c = randomMatrix(rng, nx, 1, 0.1);
      xf[k + 1] = s.A * xf[k] + s.B * uf[k] + s.c;
    }
    // Box |u_i| <= bound (around the feasible point), two state rows C x >= d.
    const int nc_x = 2;
    s.C = Mat::Zero(2 * nu + nc_x, nx);
    s.D = Mat::Zero(2 * nu + nc_x, nu);
    s.d = Vec::Zero(2 * nu + nc_x);
    for (int i = 0; i < nu; ++i) {
      const double b = std::abs(uf[k][i]) + U(rng);
      s.D(2 * i, i) = 1.0;
      s.D(2 * i + 1, i) = -1.0;
      s.d[2 * i] = -b;
      s.d[2 * i + 1] = -b;
    }
    const Mat Cx = randomMatrix(rng, nc_x, nx);
    s.C.bottomRows(nc_x) = Cx;
    for (int i = 0; i < nc_x; ++i) s.d[2 * nu + i] = Cx.row(i).dot(xf[k]) - U(rng);
  }
  p.validate();
  return p;
}

double relativeDifference(double a, double b) { return std::abs(a - b) / (1.0 + std::abs(b)); }

TEST(RiccatiQp, ReachesTheDenseOptimumOnRandomStageQps) {
  std::mt19937 rng(7);
  RiccatiQpSolver solver;
  int active_seen = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int N = 1 + trial % 12, nx = 2 + trial % 5;
    const StageQp p = randomStageQp(rng, N, nx, trial % 2 == 1);
    const StageQpSolution s = solver.solve(p);
    ASSERT_EQ(s.status, QpStatus::Solved) << "trial " << trial << ": " << toString(s.status)
                                          << " after " << s.iterations;
    const QpProblem dense = p.toSparse().toDense();
    const QpSolution ref = solveDenseQp(dense);
    ASSERT_TRUE(ref.ok()) << "trial " << trial;
    // The dense objective of toSparse() equals the stage objective (no constant terms but
    // those of x_0, which neither has).
    EXPECT_LT(relativeDifference(s.objective, ref.objective), 1e-8) << "trial " << trial;
    const KktResiduals r = calcKktResiduals(p, s);
    EXPECT_LT(r.max(), 1e-8) << "trial " << trial << ": stationarity " << r.stationarity
                             << " primal " << r.primal << " dual " << r.dual
                             << " complementarity " << r.complementarity;
    for (Eigen::Index i = 0; i < ref.lambda_in.size(); ++i) active_seen += ref.lambda_in[i] > 1e-9;
  }
  EXPECT_GT(active_seen, 40);  // the constraints matter: many are active at the optima
}

TEST(RiccatiQp, WithoutConstraintsOneNewtonStepIsTheLqrSolution) {
  // An LQ problem (no inequalities): the first Newton step solves it exactly.
  std::mt19937 rng(3);
  StageQp p = randomStageQp(rng, 10, 4);
  for (QpStage& s : p.stages) {
    s.C.resize(0, s.nx());
    s.D.resize(0, s.nu());
    s.d.resize(0);
  }
  RiccatiQpSolver solver;
  const StageQpSolution s = solver.solve(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_LE(s.iterations, 2);
  const QpSolution ref = solveDenseQp(p.toSparse().toDense());
  EXPECT_LT(relativeDifference(s.objective, ref.objective), 1e-10);
}

/// A scalar problem x_{k+1} = x_k + u_k, k = 0..N-1, cost x^2 + u^2, no constraints yet.
StageQp scalarChain(int N) {
  StageQp p;
  p.x0 = Vec::Zero(1);
  p.stages.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    QpStage& s = p.stages[k];
    const int nu = k < N ? 1 : 0;
    s.Q = Mat::Identity(1, 1);
    s.q = Vec::Zero(1);
    s.R = Mat::Identity(nu, nu);
    s.r = Vec::Zero(nu);
    if (k < N) {
      s.A = Mat::Identity(1, 1);
      s.B = Mat::Identity(1, 1);
      s.c = Vec::Zero(1);
    }
    s.C = Mat::Zero(0, 1);
    s.D = Mat::Zero(0, nu);
    s.d = Vec::Zero(0);
  }
  return p;
}

TEST(RiccatiQp, ReportsInfeasibleProblems) {
  RiccatiQpSolver solver;
  // In one stage: u_1 >= 1 and u_1 <= 0.
  {
    StageQp p = scalarChain(2);
    QpStage& s = p.stages[1];
    s.C = Mat::Zero(2, 1);
    s.D = Mat(2, 1);
    s.D << 1, -1;
    s.d = Vec(2);
    s.d << 1.0, 0.0;
    EXPECT_EQ(solver.solve(p).status, QpStatus::Infeasible);
    EXPECT_FALSE(solveDenseQp(p.toSparse().toDense()).ok());  // the reference agrees
  }
  // Through the dynamics: x_2 = x_0 + u_0 + u_1 with |u| <= 1 cannot reach x_2 >= 5.
  {
    StageQp p = scalarChain(2);
    for (int k = 0; k < 2; ++k) {
      QpStage& s = p.stages[k];
      s.C = Mat::Zero(2, 1);
      s.D = Mat(2, 1);
      s.D << 1, -1;
      s.d = Vec::Constant(2, -1.0);
    }
    p.stages[2].C = Mat::Identity(1, 1);
    p.stages[2].D = Mat::Zero(1, 0);
    p.stages[2].d = Vec::Constant(1, 5.0);
    EXPECT_EQ(solver.solve(p).status, QpStatus::Infeasible);
    EXPECT_FALSE(solveDenseQp(p.toSparse().toDense()).ok());
    p.stages[2].d[0] = 1.5;  // reachable: solved, on the bound
    const StageQpSolution s = solver.solve(p);
    ASSERT_TRUE(s.ok());
    EXPECT_NEAR(s.x[2][0], 1.5, 1e-8);
  }
}

TEST(RiccatiQp, WarmStartsNeverChangeTheOptimum) {
  std::mt19937 rng(11);
  RiccatiQpSolver solver;
  for (int trial = 0; trial < 10; ++trial) {
    const StageQp p = randomStageQp(rng, 8, 3);
    const StageQpSolution cold = solver.solve(p);
    ASSERT_TRUE(cold.ok());
    StageQpSolution guess = cold;  // the optimum, and a poor guess
    StageQpSolution bad = cold;
    for (auto& u : bad.u) u = randomMatrix(rng, static_cast<int>(u.size()), 1, 5.0);
    for (const StageQpSolution* w : {&guess, &bad}) {
      const StageQpSolution warm = solver.solve(p, {}, w);
      ASSERT_TRUE(warm.ok());
      EXPECT_LT(relativeDifference(warm.objective, cold.objective), 1e-9);
      for (std::size_t k = 0; k < cold.u.size(); ++k)
        EXPECT_LT((warm.u[k] - cold.u[k]).lpNorm<Eigen::Infinity>(), 1e-6);
    }
  }
}

TEST(RiccatiQp, RejectsInconsistentData) {
  std::mt19937 rng(1);
  StageQp p = randomStageQp(rng, 3, 2);
  p.stages[1].A.resize(3, 2);
  RiccatiQpSolver solver;
  EXPECT_THROW(solver.solve(p), std::invalid_argument);
  StageQp q = randomStageQp(rng, 3, 2);
  q.stages[0].c[0] = std::nan("");
  EXPECT_THROW(solver.solve(q), std::invalid_argument);
}

}  // namespace
}  // namespace trotlab
