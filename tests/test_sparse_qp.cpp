// The sparse interior-point QP solver (qp/sparse_qp.hpp) on MPC-shaped problems: random
// linear dynamics x[k+1] = A x[k] + B u[k] + c kept as equality constraints, inputs grouped
// in "legs" of three forces (f_x, f_y, f_z) with unilateral, bounded normal force and a
// friction pyramid, box bounds on some states, swing legs forced to zero force by equality
// rows that are all-zero for stance legs (fixed sparsity pattern). Problems come from
// fixed-seed std::mt19937. The reference is the dense Goldfarb-Idnani solver (exact up to
// rounding) on the same data; optimality is also judged by KKT residuals computed here.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "qp/qp.hpp"
#include "qp/sparse_qp.hpp"

namespace trotlab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

double infNorm(const VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

/// KKT residuals relative to the size of the terms they are made of (infinity norms).
struct RelKkt {
  double stationarity = 0.0, primal = 0.0, dual = 0.0, complementarity = 0.0;
  double max() const { return std::max({stationarity, primal, dual, complementarity}); }
};

RelKkt relativeKkt(const SparseQpProblem& p, const QpSolution& s) {
  RelKkt r;
  const VectorXd Hx = p.H * s.x;
  const VectorXd ATy = p.A_eq.transpose() * s.lambda_eq;
  const VectorXd ATz = p.A_in.transpose() * s.lambda_in;
  const VectorXd grad = Hx + p.g - ATy - ATz;
  r.stationarity =
      infNorm(grad) / (1.0 + std::max({infNorm(Hx), infNorm(p.g), infNorm(ATy), infNorm(ATz)}));
  const VectorXd Ax_eq = p.A_eq * s.x, Ax_in = p.A_in * s.x;
  const double scale =
      1.0 + std::max({infNorm(Ax_eq), infNorm(p.b_eq), infNorm(Ax_in), infNorm(p.b_in)});
  r.primal = infNorm(Ax_eq - p.b_eq) / scale;
  if (p.A_in.rows()) {
    const VectorXd slack = Ax_in - p.b_in;
    r.primal = std::max(r.primal, std::max(0.0, -slack.minCoeff()) / scale);
    r.dual = std::max(0.0, -s.lambda_in.minCoeff());
    const double f = 0.5 * s.x.dot(Hx) + p.g.dot(s.x);
    r.complementarity = s.lambda_in.cwiseProduct(slack).cwiseAbs().maxCoeff() / (1.0 + std::abs(f));
  }
  return r;
}

/// Options of the random MPC problem.
struct MpcShape {
  int nx = 12, legs = 4, N = 10;
  bool psd = false;         ///< some zero state weights (H only PSD)
  bool empty_rows = false;  ///< also structurally empty equality rows (no stored entries)
};

/// A feasible MPC QP by construction: u = 0 satisfies the input constraints and the swing
/// equalities, and the state bounds enclose the free (u = 0) trajectory with a margin; the
/// reference state lies outside the bounds and large normal forces pay off, so state bounds,
/// force limits and friction cones become active. Variables per step: [u_k, x_{k+1}].
/// `contact[k][l]` says whether leg l is in stance at step k.
SparseQpProblem makeMpcQp(std::mt19937& rng, const MpcShape& shape,
                          const std::vector<std::vector<bool>>& contact) {
  const int nx = shape.nx, nu = 3 * shape.legs, N = shape.N, nb = nx + nu, n = N * nb;
  const double dt = 0.04, mu = 0.6, f_max = 3.0;
  MatrixXd A = MatrixXd::Identity(nx, nx), Bm(nx, nu);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) A(i, j) += dt * nd(rng) * 0.5;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nu; ++j) Bm(i, j) = dt * nd(rng);
  VectorXd c(nx), x0(nx);
  for (int i = 0; i < nx; ++i) {
    c[i] = 0.02 * nd(rng);
    x0[i] = nd(rng);
  }
  auto u_at = [&](int k) { return k * nb; };
  auto x_at = [&](int k) { return (k - 1) * nb + nu; };  // x_k, k = 1..N

  SparseQpProblem p;
  // Cost: sum_k (x_{k+1} - x_ref)^T Q (x_{k+1} - x_ref) / 2 + u_k^T R u_k / 2 - f_z bonus.
  VectorXd q(nx), r(nu), x_ref(nx);
  for (int i = 0; i < nx; ++i) {
    q[i] = (shape.psd && i % 3 == 2) ? 0.0 : uniform(rng, 0.5, 10.0);
    x_ref[i] = 3.0 * nd(rng);
  }
  for (int j = 0; j < nu; ++j) r[j] = uniform(rng, 0.01, 0.5);
  Triplets th;
  p.g = VectorXd::Zero(n);
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < nu; ++j) {
      th.emplace_back(u_at(k) + j, u_at(k) + j, r[j]);
      p.g[u_at(k) + j] = (j % 3 == 2) ? -0.5 : 0.1 * nd(rng);
    }
    for (int i = 0; i < nx; ++i) {
      if (q[i] != 0.0) th.emplace_back(x_at(k + 1) + i, x_at(k + 1) + i, q[i]);
      p.g[x_at(k + 1) + i] = -q[i] * x_ref[i];
    }
    // A small coupling between consecutive inputs (off-diagonal, symmetric).
    if (k > 0)
      for (int j = 0; j < nu; ++j) {
        th.emplace_back(u_at(k) + j, u_at(k - 1) + j, -0.2 * r[j]);
        th.emplace_back(u_at(k - 1) + j, u_at(k) + j, -0.2 * r[j]);
      }
  }
  p.H.resize(n, n);
  p.H.setFromTriplets(th.begin(), th.end());

  // Equalities: dynamics, then per step and leg three swing rows (coefficient 0 in stance),
  // then optionally structurally empty rows.
  const int n_empty = shape.empty_rows ? 3 : 0;
  const int m_eq = N * nx + N * nu + n_empty;
  Triplets te;
  p.b_eq = VectorXd::Zero(m_eq);
  for (int k = 0; k < N; ++k) {
    const int row = k * nx;
    for (int i = 0; i < nx; ++i) {
      te.emplace_back(row + i, x_at(k + 1) + i, 1.0);
      for (int j = 0; j < nu; ++j) te.emplace_back(row + i, u_at(k) + j, -Bm(i, j));
      if (k > 0)
        for (int j = 0; j < nx; ++j) te.emplace_back(row + i, x_at(k) + j, -A(i, j));
    }
    p.b_eq.segment(row, nx) = c + (k == 0 ? VectorXd(A * x0) : VectorXd::Zero(nx));
  }
  for (int k = 0; k < N; ++k)
    for (int l = 0; l < shape.legs; ++l)
      for (int a = 0; a < 3; ++a) {
        const int row = N * nx + k * nu + 3 * l + a;
        te.emplace_back(row, u_at(k) + 3 * l + a, contact[k][l] ? 0.0 : 1.0);
      }
  p.A_eq.resize(m_eq, n);
  p.A_eq.setFromTriplets(te.begin(), te.end());

  // Free trajectory (u = 0) for the state bounds.
  VectorXd lo = VectorXd::Constant(nx, 1e300), hi = VectorXd::Constant(nx, -1e300);
  VectorXd xk = x0;
  for (int k = 0; k < N; ++k) {
    xk = A * xk + c;
    lo = lo.cwiseMin(xk);
    hi = hi.cwiseMax(xk);
  }
  // Inequalities: per step and leg f_z >= 0, f_z <= f_max, mu f_z -+ f_x >= 0,
  // mu f_z -+ f_y >= 0; bounds lo - 0.3 <= x_i <= hi + 0.3 on every other state.
  Triplets ti;
  std::vector<double> b;
  auto add = [&](std::initializer_list<std::pair<int, double>> row, double rhs) {
    const int i = static_cast<int>(b.size());
    for (auto [col, v] : row) ti.emplace_back(i, col, v);
    b.push_back(rhs);
  };
  for (int k = 0; k < N; ++k) {
    for (int l = 0; l < shape.legs; ++l) {
      const int fx = u_at(k) + 3 * l, fy = fx + 1, fz = fx + 2;
      add({{fz, 1.0}}, 0.0);
      add({{fz, -1.0}}, -f_max);
      add({{fz, mu}, {fx, -1.0}}, 0.0);
      add({{fz, mu}, {fx, 1.0}}, 0.0);
      add({{fz, mu}, {fy, -1.0}}, 0.0);
      add({{fz, mu}, {fy, 1.0}}, 0.0);
    }
    for (int i = 0; i < nx; i += 2) {
      add({{x_at(k + 1) + i, 1.0}}, lo[i] - 0.3);
      add({{x_at(k + 1) + i, -1.0}}, -(hi[i] + 0.3));
    }
  }
  p.A_in.resize(static_cast<int>(b.size()), n);
  p.A_in.setFromTriplets(ti.begin(), ti.end());
  p.b_in = Eigen::Map<const VectorXd>(b.data(), static_cast<int>(b.size()));
  return p;
}

/// A trot-like contact schedule: diagonal pairs alternate every `phase` steps, with some
/// steps of full stance.
std::vector<std::vector<bool>> trotSchedule(int N, int legs, int phase, int offset) {
  std::vector<std::vector<bool>> c(N, std::vector<bool>(legs, true));
  for (int k = 0; k < N; ++k) {
    const int ph = ((k + offset) / phase) % 3;  // 0: pair A swings, 1: pair B, 2: all stance
    for (int l = 0; l < legs; ++l)
      if (ph < 2 && (l % 2 == (l / 2 + ph) % 2)) c[k][l] = false;
  }
  return c;
}

/// The dense reference adds every equality and active inequality one by one.
const DenseQpSettings kDenseSettings{100000, 1e-10};

struct Stats {
  double worst_x = 0.0, worst_kkt = 0.0;
  int problems = 0, active = 0, max_iter = 0;
};

/// Solves p with both solvers and compares: Solved, relative KKT <= 1e-9, x and the
/// objective equal to the dense optimum.
void compareWithDense(SparseQpSolver& solver, const SparseQpProblem& p, Stats& st,
                      const char* what) {
  const QpSolution sparse = solver.solve(p);
  const QpProblem dp = p.toDense();
  const QpSolution dense = solveDenseQp(dp, kDenseSettings);
  ASSERT_EQ(dense.status, QpStatus::Solved) << what;
  ASSERT_EQ(sparse.status, QpStatus::Solved) << what << " iterations " << sparse.iterations;
  ASSERT_EQ(sparse.x.size(), p.g.size());
  ASSERT_EQ(sparse.lambda_eq.size(), p.A_eq.rows());
  ASSERT_EQ(sparse.lambda_in.size(), p.A_in.rows());
  // Both are optimal: the interior-point method stops at relative residuals <= 1e-10, the
  // active-set method is exact up to rounding. H is positive definite, so the minimiser is
  // unique; the IPM's distance to it is ~ (residual / curvature) on O(1..10) data, well below
  // the required 1e-6 relative (a wrong active set moves x by O(1e-2..1)).
  const double dx = infNorm(sparse.x - dense.x) / (1.0 + infNorm(dense.x));
  EXPECT_LE(dx, 1e-6) << what;
  EXPECT_NEAR(sparse.objective, dense.objective, 1e-8 * (1.0 + std::abs(dense.objective))) << what;
  const RelKkt kkt = relativeKkt(p, sparse);
  EXPECT_LE(kkt.max(), 1e-9) << what << " stat " << kkt.stationarity << " primal " << kkt.primal
                             << " dual " << kkt.dual << " compl " << kkt.complementarity;
  // The library's absolute residuals agree with the dense problem's.
  EXPECT_NEAR(calcKktResiduals(p, sparse).max(), calcKktResiduals(dp, sparse).max(), 1e-9);
  st.worst_x = std::max(st.worst_x, dx);
  st.worst_kkt = std::max(st.worst_kkt, kkt.max());
  st.max_iter = std::max(st.max_iter, sparse.iterations);
  ++st.problems;
  for (int i = 0; i < dense.lambda_in.size(); ++i) st.active += dense.lambda_in[i] > 1e-9;
}

// ---------------------------------------------------------------------------------------
// 1. MPC problems against the dense solver: quadruped-sized (12-15 states, 4 legs, up to
// n = 540 at N = 20) and smaller ones (2-6 states, 1-2 legs) for N up to 40, so that the
// dense reference (O(n^2) per active-set change) stays fast.
TEST(SparseQp, MpcProblemsMatchDenseSolver) {
  std::mt19937 rng(2001);
  SparseQpSolver solver;
  Stats st;
  struct Case {
    int nx, legs, N, reps;
  };
  const std::vector<Case> cases{{12, 4, 5, 3}, {12, 4, 10, 2}, {6, 2, 10, 3}, {15, 4, 20, 2},
                                {3, 1, 25, 2}, {6, 2, 40, 1},  {2, 1, 40, 2}};
  for (const Case& c : cases) {
    for (int rep = 0; rep < c.reps; ++rep) {
      MpcShape shape;
      shape.nx = c.nx;
      shape.legs = c.legs;
      shape.N = c.N;
      const auto contact = trotSchedule(c.N, c.legs, 3, rep);
      const SparseQpProblem p = makeMpcQp(rng, shape, contact);
      char what[96];
      std::snprintf(what, sizeof what, "nx %d legs %d N %d rep %d", c.nx, c.legs, c.N, rep);
      compareWithDense(solver, p, st, what);
    }
  }
  std::printf(
      "[ info ] %d problems: max |x - x_dense| / (1 + |x_dense|) = %.2e, max relative "
      "KKT %.2e, max %d iterations, %d active inequalities\n",
      st.problems, st.worst_x, st.worst_kkt, st.max_iter, st.active);
  // The problems must exercise the inequalities (bounds, force limits, cones).
  EXPECT_GE(st.active, 5 * st.problems);
}

// 2. Quadruped-sized horizons without the dense reference: KKT residuals only, including a
// PSD Hessian (zero weights on a third of the states).
TEST(SparseQp, LongHorizonsAndPsdHessianSatisfyKkt) {
  std::mt19937 rng(2002);
  SparseQpSolver solver;
  for (int N : {20, 40}) {
    for (bool psd : {false, true}) {
      MpcShape shape;
      shape.N = N;
      shape.psd = psd;
      const SparseQpProblem p = makeMpcQp(rng, shape, trotSchedule(N, 4, 4, 0));
      const QpSolution s = solver.solve(p);
      ASSERT_EQ(s.status, QpStatus::Solved) << "N " << N << " psd " << psd;
      const RelKkt kkt = relativeKkt(p, s);
      EXPECT_LE(kkt.max(), 1e-9) << "N " << N << " psd " << psd << " stat " << kkt.stationarity
                                 << " primal " << kkt.primal << " compl " << kkt.complementarity;
      EXPECT_LE(s.iterations, 40);
    }
  }
}

// 3. All-zero equality rows (explicit zeros from the swing/stance rows, plus rows with no
// stored entries): solved, with zero multipliers there, and the same optimum as without
// those rows. A zero row with b != 0 is infeasible.
TEST(SparseQp, AllZeroEqualityRowsAreHarmless) {
  std::mt19937 rng(2003);
  MpcShape shape;
  shape.nx = 6;
  shape.legs = 2;
  shape.N = 8;
  shape.empty_rows = true;
  std::vector<std::vector<bool>> all_stance(shape.N, std::vector<bool>(shape.legs, true));
  const SparseQpProblem p = makeMpcQp(rng, shape, all_stance);  // every swing row is zero
  SparseQpSolver solver;
  const QpSolution s = solver.solve(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  const int n_dyn = shape.N * shape.nx;
  for (int i = n_dyn; i < p.A_eq.rows(); ++i) EXPECT_EQ(s.lambda_eq[i], 0.0) << "row " << i;
  EXPECT_LE(relativeKkt(p, s).max(), 1e-9);

  // Reference: the same problem with only the dynamics rows.
  SparseQpProblem q = p;
  q.A_eq = p.A_eq.topRows(n_dyn);
  q.b_eq = p.b_eq.head(n_dyn);
  const QpSolution dense = solveDenseQp(q.toDense(), kDenseSettings);
  ASSERT_EQ(dense.status, QpStatus::Solved);
  EXPECT_LE(infNorm(s.x - dense.x), 1e-6 * (1.0 + infNorm(dense.x)));
  Stats st;
  compareWithDense(solver, p, st, "zero rows");  // the dense solver skips them as well

  // Inconsistent zero row: 0 = 1.
  SparseQpProblem bad = p;
  bad.b_eq[p.A_eq.rows() - 1] = 1.0;
  EXPECT_EQ(solver.solve(bad).status, QpStatus::Infeasible);
}

// 4. Infeasible problems.
TEST(SparseQp, InfeasibleProblemsAreDetected) {
  SparseQpSolver solver;
  // x_0 >= 1 and x_0 <= 0 (with and without other variables).
  for (int n : {1, 3}) {
    SparseQpProblem p;
    p.H.resize(n, n);
    p.H.setIdentity();
    p.g = VectorXd::Zero(n);
    p.A_eq.resize(0, n);
    p.b_eq.resize(0);
    p.A_in.resize(2, n);
    p.A_in.insert(0, 0) = 1.0;
    p.A_in.insert(1, 0) = -1.0;
    p.b_in = Eigen::Vector2d(1.0, 0.0);
    const QpSolution s = solver.solve(p);
    EXPECT_EQ(s.status, QpStatus::Infeasible) << "n " << n << " iterations " << s.iterations;
  }
  // Inconsistent equalities: x0 + x1 = 1 and x0 + x1 = 2.
  {
    SparseQpProblem p;
    p.H.resize(2, 2);
    p.H.setIdentity();
    p.g = VectorXd::Zero(2);
    const MatrixXd A = (MatrixXd(2, 2) << 1, 1, 1, 1).finished();
    p.A_eq = A.sparseView();
    p.b_eq = Eigen::Vector2d(1.0, 2.0);
    p.A_in.resize(0, 2);
    p.b_in.resize(0);
    const QpSolution s = solver.solve(p);
    EXPECT_EQ(s.status, QpStatus::Infeasible) << "iterations " << s.iterations;
  }
  // MPC whose states must leave their bounds: a random step's state bound is moved to the
  // wrong side of the opposite bound (lo > hi), and an MPC with an unreachable terminal state.
  std::mt19937 rng(2004);
  for (int rep = 0; rep < 6; ++rep) {
    MpcShape shape;
    shape.nx = rep < 3 ? 12 : 4;
    shape.legs = rep < 3 ? 4 : 1;
    shape.N = 10 + 5 * rep;
    SparseQpProblem p = makeMpcQp(rng, shape, trotSchedule(shape.N, shape.legs, 3, rep));
    ASSERT_EQ(solver.solve(p).status, QpStatus::Solved) << "rep " << rep;  // as generated
    if (rep % 2 == 0) {
      // The last inequality is -x_i >= -(hi + 0.3); the one before it x_i >= lo - 0.3.
      const int m = static_cast<int>(p.b_in.size());
      p.b_in[m - 2] = -p.b_in[m - 1] + 1.0;  // x_i >= hi + 1.3 > hi + 0.3
    } else {
      // Terminal state x_N = 100 (the inputs are bounded by f_max, so it is unreachable).
      const int n = p.numVariables(), nx = shape.nx;
      const int m = static_cast<int>(p.A_eq.rows());
      Triplets t;
      for (int k = 0; k < p.A_eq.outerSize(); ++k)
        for (SpMat::InnerIterator it(p.A_eq, k); it; ++it)
          t.emplace_back(it.row(), it.col(), it.value());
      for (int i = 0; i < nx; ++i) t.emplace_back(m + i, n - nx + i, 1.0);
      p.A_eq.resize(m + nx, n);
      p.A_eq.setFromTriplets(t.begin(), t.end());
      p.b_eq.conservativeResize(m + nx);
      p.b_eq.tail(nx).setConstant(100.0);
    }
    const QpSolution s = solver.solve(p);
    EXPECT_EQ(s.status, QpStatus::Infeasible) << "rep " << rep << " iterations " << s.iterations;
  }
  // Dual infeasible (unbounded below): H = diag(1, 0), g = (0, -1), x_1 >= 0 only.
  {
    SparseQpProblem p;
    p.H.resize(2, 2);
    p.H.insert(0, 0) = 1.0;
    p.g = Eigen::Vector2d(0.0, -1.0);
    p.A_eq.resize(0, 2);
    p.b_eq.resize(0);
    p.A_in.resize(1, 2);
    p.A_in.insert(0, 1) = 1.0;
    p.b_in = VectorXd::Zero(1);
    const QpSolution s = solver.solve(p);
    EXPECT_EQ(s.status, QpStatus::Infeasible) << "iterations " << s.iterations;
  }
}

// 5. Pattern reuse: one symbolic analysis for any number of solves with the same pattern
// (different values, including different contact schedules); a new pattern analyses again.
TEST(SparseQp, SamePatternReusesTheAnalysis) {
  std::mt19937 rng(2005);
  MpcShape shape;
  shape.nx = 6;
  shape.legs = 2;
  shape.N = 10;
  SparseQpSolver solver;
  EXPECT_EQ(solver.analyses(), 0);
  Stats st;
  const SparseQpProblem p1 = makeMpcQp(rng, shape, trotSchedule(shape.N, 2, 3, 0));
  compareWithDense(solver, p1, st, "first");
  EXPECT_EQ(solver.analyses(), 1);
  const SparseQpProblem p2 = makeMpcQp(rng, shape, trotSchedule(shape.N, 2, 3, 1));
  compareWithDense(solver, p2, st, "second");
  EXPECT_EQ(solver.analyses(), 1);
  const int factorizations = solver.factorizations();
  EXPECT_GE(factorizations, 4);
  shape.N = 11;
  const SparseQpProblem p3 = makeMpcQp(rng, shape, trotSchedule(shape.N, 2, 3, 1));
  compareWithDense(solver, p3, st, "new pattern");
  EXPECT_EQ(solver.analyses(), 2);
  // Back to the first pattern: the solver keeps only the latest analysis.
  compareWithDense(solver, p1, st, "first again");
  EXPECT_EQ(solver.analyses(), 3);
}

// 6. Warm starts change nothing in the answer (from the optimum and from a poor point).
TEST(SparseQp, WarmStartKeepsTheOptimum) {
  std::mt19937 rng(2006);
  MpcShape shape;
  shape.nx = 12;
  shape.legs = 4;
  shape.N = 6;
  const SparseQpProblem p = makeMpcQp(rng, shape, trotSchedule(shape.N, 4, 3, 0));
  SparseQpSolver solver;
  const QpSolution cold = solver.solve(p);
  ASSERT_EQ(cold.status, QpStatus::Solved);
  const VectorXd far = VectorXd::Constant(p.numVariables(), 50.0);
  for (const VectorXd* warm : {&cold.x, &far}) {
    const QpSolution s = solver.solve(p, {}, warm);
    ASSERT_EQ(s.status, QpStatus::Solved);
    EXPECT_LE(infNorm(s.x - cold.x), 1e-7 * (1.0 + infNorm(cold.x)));
    EXPECT_LE(relativeKkt(p, s).max(), 1e-9);
  }
  EXPECT_EQ(solver.analyses(), 1);
}

// 7. Special cases: no constraints (x = -H^-1 g), equalities only (one Newton step), and
// inequalities only; matrices passed uncompressed.
TEST(SparseQp, UnconstrainedAndEqualityOnlyProblems) {
  std::mt19937 rng(2007);
  const int n = 30;
  MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = (std::abs(i - j) <= 2) ? uniform(rng, -1, 1) : 0.0;
  const MatrixXd Hd = M.transpose() * M + MatrixXd::Identity(n, n);
  SparseQpProblem p;
  p.H = Hd.sparseView();
  p.g = VectorXd::Random(n);
  p.A_eq.resize(0, n);
  p.b_eq.resize(0);
  p.A_in.resize(0, n);
  p.b_in.resize(0);
  SparseQpSolver solver;
  QpSolution s = solver.solve(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  const VectorXd x_ref = -Hd.llt().solve(p.g);
  EXPECT_LE(infNorm(s.x - x_ref), 1e-12 * (1.0 + infNorm(x_ref)));

  // Equalities only: 5 random sparse rows; compare with the dense KKT solve.
  MatrixXd C = MatrixXd::Zero(5, n);
  for (int i = 0; i < 5; ++i)
    for (int j = 3 * i; j < 3 * i + 6; ++j) C(i, j) = uniform(rng, -1, 1);
  p.A_eq = C.sparseView();
  p.b_eq = VectorXd::Random(5);
  p.A_eq.uncompress();
  s = solver.solve(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_LE(s.iterations, 2);
  MatrixXd K = MatrixXd::Zero(n + 5, n + 5);
  K.topLeftCorner(n, n) = Hd;
  K.topRightCorner(n, 5) = C.transpose();
  K.bottomLeftCorner(5, n) = C;
  VectorXd rhs(n + 5);
  rhs << -p.g, p.b_eq;
  const VectorXd ref = K.fullPivLu().solve(rhs);
  EXPECT_LE(infNorm(s.x - ref.head(n)), 1e-11 * (1.0 + infNorm(ref)));
  EXPECT_LE(infNorm(s.lambda_eq + ref.tail(5)), 1e-10 * (1.0 + infNorm(ref)));

  // Inequalities only: x >= 0.2 (box), against the dense solver.
  p.A_eq.resize(0, n);
  p.b_eq.resize(0);
  p.A_in.resize(n, n);
  p.A_in.setIdentity();
  p.b_in = VectorXd::Constant(n, 0.2);
  Stats st;
  compareWithDense(solver, p, st, "box");
}

// 8. An indefinite H is reported (the convexity check factorises H + rho I, bordered by
// A_eq); a PSD H with a zero eigenvalue is fine.
TEST(SparseQp, IndefiniteHessianIsNotConvex) {
  SparseQpSolver solver;
  SparseQpProblem p;
  p.H.resize(3, 3);
  p.H.insert(0, 0) = 1.0;
  p.H.insert(1, 1) = -1.0;
  p.H.insert(2, 2) = 2.0;
  p.g = VectorXd::Ones(3);
  p.A_eq.resize(0, 3);
  p.b_eq.resize(0);
  p.A_in.resize(6, 3);  // |x_i| <= 10: bounded, so only convexity is wrong
  for (int i = 0; i < 3; ++i) {
    p.A_in.insert(2 * i, i) = 1.0;
    p.A_in.insert(2 * i + 1, i) = -1.0;
  }
  p.b_in = VectorXd::Constant(6, -10.0);
  EXPECT_EQ(solver.solve(p).status, QpStatus::NotConvex);
  p.H.coeffRef(1, 1) = 0.0;  // PSD: x_1 goes to its bound -10 (g_1 = 1)
  const QpSolution s = solver.solve(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_NEAR(s.x[1], -10.0, 1e-9);
  EXPECT_NEAR(s.lambda_in[2], 1.0, 1e-9);  // x_1 >= -10 carries g_1
}

// 9. Invalid input is rejected.
TEST(SparseQp, InvalidInputThrows) {
  SparseQpProblem p;
  p.H.resize(2, 2);
  p.H.setIdentity();
  p.g = VectorXd::Zero(3);
  SparseQpSolver solver;
  EXPECT_THROW(solver.solve(p), std::invalid_argument);
  p.g = VectorXd::Zero(2);
  p.A_in.resize(1, 2);
  p.A_in.insert(0, 0) = std::nan("");
  p.b_in = VectorXd::Zero(1);
  EXPECT_THROW(solver.solve(p), std::invalid_argument);
  p.A_in.coeffRef(0, 0) = 1.0;
  const VectorXd wrong = VectorXd::Zero(5);
  EXPECT_THROW(solver.solve(p, {}, &wrong), std::invalid_argument);
  EXPECT_EQ(solver.solve(p).status, QpStatus::Solved);
}

}  // namespace
}  // namespace trotlab
