// The dense Goldfarb-Idnani QP solver (qp/qp.hpp) and the torque mapper QP built on it
// (control/distribution/torque_mapper.hpp). Problems come from fixed-seed std::mt19937, so every run sees
// the same numbers. Optimality is judged independently of the solver: KKT residuals computed
// here from the problem data, objective comparisons against feasible points (convexity) and,
// for tiny problems, against a brute-force enumeration of all active sets. Tolerances are
// stated, with their reason, next to each check.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "control/distribution/torque_mapper.hpp"
#include "qp/qp.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double objective(const QpProblem& p, const VectorXd& x) {
  return 0.5 * x.dot(p.H * x) + p.g.dot(x);
}

/// KKT residuals computed here from the problem data (not through calcKktResiduals), all in
/// the infinity norm.
struct OwnKkt {
  double stationarity = 0.0, primal = 0.0, dual = 0.0, complementarity = 0.0;
  double max() const { return std::max({stationarity, primal, dual, complementarity}); }
};

OwnKkt ownKkt(const QpProblem& p, const QpSolution& s) {
  OwnKkt r;
  const int n = p.numVariables();
  VectorXd grad = p.H * s.x + p.g;
  for (int i = 0; i < p.A_eq.rows(); ++i) {
    grad -= s.lambda_eq[i] * p.A_eq.row(i).transpose();
    r.primal = std::max(r.primal, std::abs(p.A_eq.row(i).dot(s.x) - p.b_eq[i]));
  }
  for (int i = 0; i < p.A_in.rows(); ++i) {
    grad -= s.lambda_in[i] * p.A_in.row(i).transpose();
    const double slack = p.A_in.row(i).dot(s.x) - p.b_in[i];
    r.primal = std::max(r.primal, -slack);
    r.dual = std::max(r.dual, -s.lambda_in[i]);
    r.complementarity = std::max(r.complementarity, std::abs(s.lambda_in[i] * slack));
  }
  for (int j = 0; j < n; ++j) r.stationarity = std::max(r.stationarity, std::abs(grad[j]));
  return r;
}

VectorXd randn(std::mt19937& rng, int n) {
  std::normal_distribution<double> N(0.0, 1.0);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = N(rng);
  return v;
}

MatrixXd randn(std::mt19937& rng, int r, int c) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = N(rng);
  return m;
}

/// A random convex QP that is feasible by construction: H = A^T A + 0.1 I with A's entries
/// N(0, 1/n) (eigenvalues in [0.1, ~4]), g ~ N(0, 1); equalities and inequalities with unit
/// rows through or around a known point x0 ~ N(0, 1): A_eq x0 = b_eq exactly, and
/// A_in x0 - b_in = slack >= 0 with a third of the slacks zero (tight at x0) and the rest in
/// [0, 1]. Everything is O(1).
struct RandomQp {
  QpProblem p;
  VectorXd x0;  ///< a feasible point
};

RandomQp makeRandomQp(std::mt19937& rng, int n, int m_eq, int m_in) {
  RandomQp r;
  const MatrixXd A = randn(rng, n, n) / std::sqrt(double(n));
  r.p.H = A.transpose() * A + 0.1 * MatrixXd::Identity(n, n);
  r.p.g = randn(rng, n);
  r.x0 = randn(rng, n);
  r.p.A_eq = randn(rng, m_eq, n);
  for (int i = 0; i < m_eq; ++i) r.p.A_eq.row(i).normalize();
  r.p.b_eq = r.p.A_eq * r.x0;
  r.p.A_in = randn(rng, m_in, n);
  for (int i = 0; i < m_in; ++i) r.p.A_in.row(i).normalize();
  VectorXd slack(m_in);
  for (int i = 0; i < m_in; ++i) slack[i] = (i % 3 == 0) ? 0.0 : test::uniform(rng, 0.0, 1.0);
  r.p.b_in = r.p.A_in * r.x0 - slack;
  return r;
}

/// A basis of the directions d with A_eq d = 0 and a_i d = 0 for the inequalities with
/// slack <= tol (a zero column if there is none).
MatrixXd keepingRows(const QpProblem& p, const VectorXd& slack, double tol) {
  const int n = p.numVariables();
  std::vector<int> rows;
  for (int i = 0; i < slack.size(); ++i)
    if (slack[i] <= tol) rows.push_back(i);
  const int m = static_cast<int>(p.A_eq.rows() + rows.size());
  if (m == 0) return MatrixXd::Identity(n, n);
  MatrixXd C(m, n);
  if (p.A_eq.rows()) C.topRows(p.A_eq.rows()) = p.A_eq;
  for (std::size_t k = 0; k < rows.size(); ++k) C.row(p.A_eq.rows() + k) = p.A_in.row(rows[k]);
  const Eigen::FullPivLU<MatrixXd> lu(C);
  if (lu.rank() >= n) return MatrixXd::Zero(n, 1);
  return lu.kernel();
}

/// Largest t in [0, t_max] with A_in (x + t d) >= b_in (ratio test; x assumed feasible).
double maxFeasibleStep(const QpProblem& p, const VectorXd& x, const VectorXd& d, double t_max) {
  double t = t_max;
  for (int i = 0; i < p.A_in.rows(); ++i) {
    const double ad = p.A_in.row(i).dot(d);
    if (ad < -1e-14) {
      const double slack = std::max(0.0, p.A_in.row(i).dot(x) - p.b_in[i]);
      t = std::min(t, slack / -ad);
    }
  }
  return t;
}

/// Whether x satisfies the constraints of p within tol.
bool isFeasible(const QpProblem& p, const VectorXd& x, double tol) {
  if (p.A_eq.rows() && (p.A_eq * x - p.b_eq).cwiseAbs().maxCoeff() > tol) return false;
  if (p.A_in.rows() && (p.A_in * x - p.b_in).minCoeff() < -tol) return false;
  return true;
}

// ---------------------------------------------------------------------------------------
// 1. Random feasible problems: Solved, KKT, and no feasible point does better.
TEST(DenseQp, RandomFeasibleProblemsSatisfyKkt) {
  std::mt19937 rng(1001);
  std::uniform_int_distribution<int> dim(2, 40);
  constexpr int kProblems = 300;
  int with_active = 0, with_inactive = 0, total_face_moves = 0;
  for (int k = 0; k < kProblems; ++k) {
    const int n = dim(rng);
    const int m_eq = std::uniform_int_distribution<int>(0, n / 3)(rng);
    const int m_in = std::uniform_int_distribution<int>(0, 3 * n)(rng);
    const RandomQp rq = makeRandomQp(rng, n, m_eq, m_in);
    const QpProblem& p = rq.p;
    const QpSolution s = solveDenseQp(p);
    ASSERT_EQ(s.status, QpStatus::Solved) << "problem " << k << " n " << n;
    ASSERT_EQ(s.x.size(), n);
    ASSERT_EQ(s.lambda_eq.size(), m_eq);
    ASSERT_EQ(s.lambda_in.size(), m_in);
    // KKT: data, solution and multipliers are O(1) (multipliers up to ~10 for nearly
    // dependent active rows), so rounding in H x + g - A^T l is ~1e-14; the solver's
    // own acceptance threshold for a violated constraint is feasibility_tol = 1e-10.
    // 1e-8 leaves margin for ill-conditioned active sets while any wrong active set, sign
    // or step length gives O(1e-2..1) residuals.
    EXPECT_LE(calcKktResiduals(p, s).max(), 1e-8) << "problem " << k << " n " << n;
    const OwnKkt own = ownKkt(p, s);
    EXPECT_LE(own.max(), 1e-8) << "problem " << k << " n " << n << " stat " << own.stationarity
                               << " primal " << own.primal << " dual " << own.dual
                               << " compl " << own.complementarity;
    // The reported objective is the objective of x (rounding, O(1) values).
    EXPECT_NEAR(s.objective, objective(p, s.x), 1e-10 * (1.0 + std::abs(s.objective)));

    // Convexity check, without the multipliers: for a convex problem x* is optimal iff
    // f(x* + t (y - x*)) >= f(x*) for every feasible y and t in (0, 1] (the segment stays
    // feasible). Feasible points y: the known x0, and x0 moved along random directions that
    // keep the equalities and the constraints tight at x0 (ratio test for the others).
    // Feasible directions at x* itself: random directions keeping the equalities and the
    // constraints active at x*, as far as the inactive ones allow.
    const double f_star = objective(p, s.x);
    // f is O(1..100); rounding in evaluating it is ~1e-13. Along feasible directions a
    // KKT point with residuals <= 1e-10 can only lose ~1e-10 * |d|, so 1e-9 (1 + |f|) is
    // below any real sub-optimality a wrong active set would leave (>> 1e-6).
    const double f_tol = 1e-9 * (1.0 + std::abs(f_star));
    const VectorXd slack0 = m_in ? VectorXd(p.A_in * rq.x0 - p.b_in) : VectorXd();
    const VectorXd slack_star = m_in ? VectorXd(p.A_in * s.x - p.b_in) : VectorXd();
    std::vector<VectorXd> ys{rq.x0};
    const MatrixXd Z0 = keepingRows(p, slack0, 1e-12);
    const MatrixXd Zs = keepingRows(p, slack_star, 1e-9);
    for (int trial = 0; trial < 10; ++trial) {
      const VectorXd d = Z0 * randn(rng, static_cast<int>(Z0.cols()));
      const double t = maxFeasibleStep(p, rq.x0, d, 1.0);
      if (t > 1e-6) ys.push_back(rq.x0 + 0.9 * t * d);
    }
    for (const VectorXd& y : ys) {
      ASSERT_TRUE(isFeasible(p, y, 1e-10));
      for (double t : {1.0, 0.1, 1e-3}) {
        const double f = objective(p, s.x + t * (y - s.x));
        EXPECT_GE(f, f_star - f_tol) << "problem " << k << " t " << t;
      }
    }
    for (int trial = 0; trial < 10; ++trial) {
      const VectorXd d = Zs * randn(rng, static_cast<int>(Zs.cols()));
      const double t = maxFeasibleStep(p, s.x, d, 1.0);
      if (!(t > 0.0) || d.norm() == 0.0) continue;
      ++total_face_moves;
      for (double f_t : {1.0, 0.1, 1e-3}) {
        const double f = objective(p, s.x + f_t * t * d);
        EXPECT_GE(f, f_star - f_tol) << "problem " << k << " face step " << f_t * t;
      }
    }
    int active = 0, inactive = 0;
    for (int i = 0; i < m_in; ++i) {
      const double slack = p.A_in.row(i).dot(s.x) - p.b_in[i];
      if (s.lambda_in[i] > 1e-9) ++active;
      else if (slack > 1e-6) ++inactive;
    }
    with_active += active > 0;
    with_inactive += inactive > 0;
  }
  // The problem family must exercise both kinds of inequality: most problems have some
  // active (multiplier > 0) and some clearly inactive ones (measured: ~90% of them).
  std::printf("[ info ] %d/%d problems with active, %d with inactive inequalities; %d face moves\n",
              with_active, kProblems, with_inactive, total_face_moves);
  EXPECT_GE(with_active, kProblems / 2);
  EXPECT_GE(with_inactive, kProblems / 2);
}

/// Brute force for tiny problems: every subset of the inequalities taken as equalities
/// (with all equalities), solved from its KKT system; the minimum objective over the
/// candidates that satisfy all constraints is the global minimum (the optimum is the
/// equality-constrained minimum of its own active set).
double bruteForceMinimum(const QpProblem& p) {
  const int n = p.numVariables();
  const int m_eq = static_cast<int>(p.A_eq.rows());
  const int m_in = static_cast<int>(p.A_in.rows());
  double best = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << m_in); ++mask) {
    std::vector<int> rows;
    for (int i = 0; i < m_in; ++i)
      if (mask & (1 << i)) rows.push_back(i);
    const int m = m_eq + static_cast<int>(rows.size());
    if (m > n) continue;
    MatrixXd C(m, n);
    VectorXd d(m);
    if (m_eq) {
      C.topRows(m_eq) = p.A_eq;
      d.head(m_eq) = p.b_eq;
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
      C.row(m_eq + k) = p.A_in.row(rows[k]);
      d[m_eq + k] = p.b_in[rows[k]];
    }
    MatrixXd K = MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = p.H;
    K.topRightCorner(n, m) = C.transpose();
    K.bottomLeftCorner(m, n) = C;
    VectorXd rhs(n + m);
    rhs << -p.g, d;
    const Eigen::FullPivLU<MatrixXd> lu(K);
    if (!lu.isInvertible()) continue;
    const VectorXd x = lu.solve(rhs).head(n);
    if (!isFeasible(p, x, 1e-10)) continue;
    best = std::min(best, objective(p, x));
  }
  return best;
}

TEST(DenseQp, TinyProblemsMatchActiveSetEnumeration) {
  std::mt19937 rng(1002);
  for (int k = 0; k < 300; ++k) {
    const int n = std::uniform_int_distribution<int>(1, 3)(rng);
    const int m_eq = std::uniform_int_distribution<int>(0, n - 1)(rng);
    const int m_in = std::uniform_int_distribution<int>(0, 6)(rng);
    RandomQp rq = makeRandomQp(rng, n, m_eq, m_in);
    // A larger linear term moves the unconstrained minimum away, so the constraints bite.
    rq.p.g *= 3.0;
    const QpSolution s = solveDenseQp(rq.p);
    ASSERT_EQ(s.status, QpStatus::Solved) << "problem " << k;
    const double f_bf = bruteForceMinimum(rq.p);
    ASSERT_TRUE(std::isfinite(f_bf)) << "problem " << k;
    // Both are exact up to rounding on O(1) data (~1e-14); 1e-9 relative leaves room for
    // ill-conditioned KKT matrices of the enumeration, while a wrong active set changes the
    // optimum by O(1e-3..1).
    EXPECT_NEAR(s.objective, f_bf, 1e-9 * (1.0 + std::abs(f_bf))) << "problem " << k;
    EXPECT_LE(calcKktResiduals(rq.p, s).max(), 1e-8) << "problem " << k;
  }
}

// 2. No constraints: the unconstrained minimiser x = -H^-1 g.
TEST(DenseQp, UnconstrainedIsNewtonStep) {
  std::mt19937 rng(1003);
  for (int k = 0; k < 50; ++k) {
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    RandomQp rq = makeRandomQp(rng, n, 0, 0);
    const QpSolution s = solveDenseQp(rq.p);
    ASSERT_EQ(s.status, QpStatus::Solved);
    const VectorXd x_ref = -rq.p.H.fullPivLu().solve(rq.p.g);
    // cond(H) <= ~40 here, so both solves are accurate to ~40 eps |x| ~ 1e-14 |x|; 1e-12
    // relative is two orders above rounding.
    EXPECT_LE((s.x - x_ref).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + x_ref.norm()))
        << "n " << n;
    EXPECT_EQ(s.lambda_eq.size(), 0);
    EXPECT_EQ(s.lambda_in.size(), 0);
  }
  // Also with inequalities that are all inactive at -H^-1 g (x >= x_ref - 1): same answer.
  const int n = 5;
  RandomQp rq = makeRandomQp(rng, n, 0, 0);
  const VectorXd x_ref = -rq.p.H.fullPivLu().solve(rq.p.g);
  rq.p.A_in = MatrixXd::Identity(n, n);
  rq.p.b_in = x_ref - VectorXd::Ones(n);
  const QpSolution s = solveDenseQp(rq.p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_LE((s.x - x_ref).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + x_ref.norm()));
  EXPECT_EQ(s.lambda_in.cwiseAbs().maxCoeff(), 0.0);
}

// 3. Infeasible constraint sets.
TEST(DenseQp, ContradictoryBoundsAreInfeasible) {
  // x >= 1 and -x >= 0 (x <= 0), one variable and as one coordinate of three.
  for (int n : {1, 3}) {
    QpProblem p;
    p.H = MatrixXd::Identity(n, n);
    p.g = VectorXd::Zero(n);
    p.A_eq.resize(0, n);
    p.b_eq.resize(0);
    p.A_in = MatrixXd::Zero(2, n);
    p.A_in(0, 0) = 1.0;
    p.A_in(1, 0) = -1.0;
    p.b_in = Eigen::Vector2d(1.0, 0.0);
    EXPECT_EQ(solveDenseQp(p).status, QpStatus::Infeasible) << "n " << n;
  }
}

TEST(DenseQp, RandomContradictionIsInfeasible) {
  std::mt19937 rng(1004);
  for (int k = 0; k < 100; ++k) {
    const int n = std::uniform_int_distribution<int>(2, 20)(rng);
    const int m_eq = std::uniform_int_distribution<int>(0, n / 3)(rng);
    const int m_in = std::uniform_int_distribution<int>(1, 2 * n)(rng);
    RandomQp rq = makeRandomQp(rng, n, m_eq, m_in);
    QpProblem& p = rq.p;
    // Append -a x >= -b + 1 for an existing row a x >= b: a x <= b - 1 contradicts it.
    const int r = std::uniform_int_distribution<int>(0, m_in - 1)(rng);
    p.A_in.conservativeResize(m_in + 1, n);
    p.b_in.conservativeResize(m_in + 1);
    p.A_in.row(m_in) = -p.A_in.row(r);
    p.b_in[m_in] = -p.b_in[r] + 1.0;
    // Shuffle the rows so the contradicting pair is not always last.
    std::vector<int> perm(m_in + 1);
    for (int i = 0; i <= m_in; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    MatrixXd A = p.A_in;
    VectorXd b = p.b_in;
    for (int i = 0; i <= m_in; ++i) {
      p.A_in.row(i) = A.row(perm[i]);
      p.b_in[i] = b[perm[i]];
    }
    EXPECT_EQ(solveDenseQp(p).status, QpStatus::Infeasible) << "problem " << k << " n " << n;
  }
}

TEST(DenseQp, InconsistentEqualitiesAreInfeasible) {
  std::mt19937 rng(1005);
  for (int k = 0; k < 50; ++k) {
    const int n = std::uniform_int_distribution<int>(2, 20)(rng);
    RandomQp rq = makeRandomQp(rng, n, 2, 0);
    QpProblem& p = rq.p;
    // Third equality = sum of the first two with the right-hand side off by 0.5.
    p.A_eq.conservativeResize(3, n);
    p.b_eq.conservativeResize(3);
    p.A_eq.row(2) = p.A_eq.row(0) + p.A_eq.row(1);
    p.b_eq[2] = p.b_eq[0] + p.b_eq[1] + 0.5;
    EXPECT_EQ(solveDenseQp(p).status, QpStatus::Infeasible) << "problem " << k;
  }
  // The same equality twice with different right-hand sides.
  QpProblem p;
  p.H = MatrixXd::Identity(2, 2);
  p.g = VectorXd::Zero(2);
  p.A_eq = (MatrixXd(2, 2) << 1, 1, 1, 1).finished();
  p.b_eq = Eigen::Vector2d(1.0, 2.0);
  p.A_in.resize(0, 2);
  p.b_in.resize(0);
  EXPECT_EQ(solveDenseQp(p).status, QpStatus::Infeasible);
  // Consistent but dependent equalities are fine (control: the check above is not simply
  // "dependent rows -> infeasible").
  p.b_eq = Eigen::Vector2d(1.0, 1.0);
  const QpSolution s = solveDenseQp(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_NEAR(s.x[0] + s.x[1], 1.0, 1e-12);
}

// 4. H not positive definite.
TEST(DenseQp, IndefiniteHessianIsNotConvex) {
  std::mt19937 rng(1006);
  auto make = [](const MatrixXd& H) {
    QpProblem p;
    const int n = static_cast<int>(H.rows());
    p.H = H;
    p.g = VectorXd::Ones(n);
    p.A_eq.resize(0, n);
    p.b_eq.resize(0);
    p.A_in = MatrixXd::Identity(n, n);  // x >= -10: bounded, so only convexity is wrong
    p.b_in = VectorXd::Constant(n, -10.0);
    return p;
  };
  EXPECT_EQ(solveDenseQp(make(Eigen::Vector2d(1.0, -1.0).asDiagonal().toDenseMatrix())).status,
            QpStatus::NotConvex);
  EXPECT_EQ(solveDenseQp(make(-MatrixXd::Identity(3, 3))).status, QpStatus::NotConvex);
  // Random symmetric with one negative eigenvalue.
  for (int k = 0; k < 20; ++k) {
    const int n = std::uniform_int_distribution<int>(2, 20)(rng);
    const MatrixXd Q = randn(rng, n, n).householderQr().householderQ();
    VectorXd ev(n);
    for (int i = 0; i < n; ++i) ev[i] = test::uniform(rng, 0.5, 2.0);
    ev[std::uniform_int_distribution<int>(0, n - 1)(rng)] = -0.5;
    const MatrixXd H = Q * ev.asDiagonal() * Q.transpose();
    EXPECT_EQ(solveDenseQp(make(0.5 * (H + H.transpose()))).status, QpStatus::NotConvex)
        << "n " << n;
  }
}

// ---------------------------------------------------------------------------------------
// 5. Torque mapper.

struct MapperCase {
  std::array<Vec3, kNumLegs> p_WF;
  Vec3 p_WC;
  std::array<bool, kNumLegs> stance;
  std::array<Vec3, kNumLegs> normals;
  std::array<Vec3, kNumLegs> F_star;  ///< strictly feasible forces (zero on swing legs)
};

/// Feet at (+-0.45, +-0.25, 0) +- 5 cm (2 cm in z) under a CoM 0.5 m up (+- 5 cm), a random
/// nonempty stance set, and forces strictly inside the friction pyramids and normal bounds:
/// F_z in [50, 600] N, |F_x|, |F_y| <= 0.8 mu F_z.
MapperCase makeMapperCase(std::mt19937& rng, const TorqueMapperSettings& s) {
  MapperCase c;
  const double sx[kNumLegs] = {1, 1, -1, -1}, sy[kNumLegs] = {1, -1, 1, -1};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    c.p_WF[leg] = Vec3(0.45 * sx[leg] + test::uniform(rng, -0.05, 0.05),
                       0.25 * sy[leg] + test::uniform(rng, -0.05, 0.05),
                       test::uniform(rng, -0.02, 0.02));
    c.normals[leg] = Vec3::UnitZ();
  }
  c.p_WC = Vec3(test::uniform(rng, -0.05, 0.05), test::uniform(rng, -0.05, 0.05),
                0.5 + test::uniform(rng, -0.05, 0.05));
  int mask = std::uniform_int_distribution<int>(1, 15)(rng);
  for (int leg = 0; leg < kNumLegs; ++leg) c.stance[leg] = (mask >> leg) & 1;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    c.F_star[leg] = Vec3::Zero();
    if (!c.stance[leg]) continue;
    const double fz = test::uniform(rng, 50.0, 600.0);
    c.F_star[leg] = Vec3(0.8 * s.friction * fz * test::uniform(rng, -1, 1),
                         0.8 * s.friction * fz * test::uniform(rng, -1, 1), fz);
  }
  return c;
}

Wrench wrenchOf(const std::array<Vec3, kNumLegs>& F, const std::array<Vec3, kNumLegs>& p_WF,
                const Vec3& p_WC, const std::array<bool, kNumLegs>& stance) {
  Wrench w;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    w.force += F[leg];
    w.moment += (p_WF[leg] - p_WC).cross(F[leg]);
  }
  return w;
}

/// Pyramid and bounds of one foot on flat ground (normal z): slack >= 0 when satisfied.
double worstFlatViolation(const TorqueMapperSettings& s, const Vec3& F) {
  const double mu = s.friction;
  return std::max({F.x() - mu * F.z(), -F.x() - mu * F.z(), F.y() - mu * F.z(),
                   -F.y() - mu * F.z(), s.f_min - F.z(), F.z() - s.f_max});
}

TEST(TorqueMapper, AchievableWrenchIsReproduced) {
  std::mt19937 rng(1101);
  const TorqueMapperSettings s = test::mapperSettingsFor(*test::robot("hyqreal"));  // K = 1e-6, L = (1, 20), mu = 0.6, F in [10, 2000] N
  double worst_rel = 0.0;
  for (int k = 0; k < 300; ++k) {
    const MapperCase c = makeMapperCase(rng, s);
    const Wrench w_d = wrenchOf(c.F_star, c.p_WF, c.p_WC, c.stance);
    const TorqueMapperResult r =
        solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals);
    ASSERT_EQ(r.status, QpStatus::Solved) << "case " << k;
    double F_star_norm = 0.0;
    for (const Vec3& F : c.F_star) F_star_norm += F.squaredNorm();
    F_star_norm = std::sqrt(F_star_norm);
    // Achieved wrench recomputed here from the forces (rounding on ~1e3 N values).
    const Wrench w_F = wrenchOf(r.F, c.p_WF, c.p_WC, c.stance);
    EXPECT_LE((w_F.stacked() - r.achieved.stacked()).norm(), 1e-9 * w_d.stacked().norm());
    // Tolerance: with the regularisation the optimum is not exact. F* is feasible with
    // cost K |F*|^2, so the optimum has |B F - w_d|_L^2 + K |F|^2 <= K |F*|^2, i.e.
    // |B F - w_d| <= sqrt(K / min L) |F*| = 1e-3 |F*| (L >= 1): that bound is what an
    // optimal answer guarantees, and |F*| <= 1.25 |w_d| here (all F_z > 0, |F_t| <= 0.68
    // F_z), hence 1e-3 relative up to that factor. Measured: <= 1e-6 relative (the
    // unconstrained first-order estimate K |F| / (L sigma_min(B)^2)).
    const double err = (w_F.stacked() - w_d.stacked()).norm();
    EXPECT_LE(err, std::sqrt(s.regularization) * F_star_norm) << "case " << k;
    EXPECT_LE(err, 1e-3 * w_d.stacked().norm()) << "case " << k;
    worst_rel = std::max(worst_rel, err / w_d.stacked().norm());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!c.stance[leg]) {
        EXPECT_EQ(r.F[leg], Vec3::Zero()) << "case " << k << " swing leg " << leg;
        continue;
      }
      // Constraint satisfaction: the solver accepts 1e-10 scaled violations; forces are
      // O(1e2..1e3) N with unit-ish rows, so 1e-8 N is rounding plus margin.
      EXPECT_LE(worstFlatViolation(s, r.F[leg]), 1e-8) << "case " << k << " leg " << leg;
    }
    // The QP itself: KKT of the built problem. Its data are large (H ~ 40, g ~ 1e4,
    // x ~ 1e3), but rounding in H x + g is ~1e-16 * 1e5 ~ 1e-11; 1e-8 as in the brief.
    const QpProblem qp = buildTorqueMapperQp(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals);
    const QpSolution sol = solveDenseQp(qp);
    ASSERT_EQ(sol.status, QpStatus::Solved);
    EXPECT_LE(calcKktResiduals(qp, sol).max(), 1e-8) << "case " << k;
    EXPECT_LE(ownKkt(qp, sol).max(), 1e-8) << "case " << k;
    // Its variables are the stance feet's forces in leg order.
    int col = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!c.stance[leg]) continue;
      EXPECT_LE((sol.x.segment<3>(col) - r.F[leg]).norm(), 1e-9 * F_star_norm);
      col += 3;
    }
    EXPECT_EQ(col, sol.x.size());
  }
  RecordProperty("worst_relative_wrench_error", std::to_string(worst_rel));
  std::printf("[ info ] torque mapper: worst relative wrench error %.3g\n", worst_rel);
}

TEST(TorqueMapper, TiltedNormalsKeepForcesInTheirCones) {
  // Terrain normals tilted up to ~17 deg: forces must satisfy F.n in [f_min, f_max] and lie
  // inside the pyramid around n, whose tangent directions are the mapper's choice; every
  // such pyramid lies inside the cone |F_t| <= sqrt(2) mu F_n and contains |F_t| <= mu F_n.
  std::mt19937 rng(1102);
  const TorqueMapperSettings s = test::mapperSettingsFor(*test::robot("hyqreal"));
  for (int k = 0; k < 100; ++k) {
    MapperCase c = makeMapperCase(rng, s);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      c.normals[leg] = Vec3(test::uniform(rng, -0.3, 0.3), test::uniform(rng, -0.3, 0.3), 1.0)
                           .normalized();
      if (!c.stance[leg]) continue;
      // F* with |F*_t| <= 0.7 mu F*_n: inside any pyramid orientation.
      const Vec3& n = c.normals[leg];
      const Vec3 a = n.unitOrthogonal(), b = n.cross(a);
      const double fn = test::uniform(rng, 50.0, 600.0);
      const double ang = test::uniform(rng, 0.0, 2.0 * M_PI), rad = test::uniform(rng, 0, 0.7);
      c.F_star[leg] = fn * n + rad * s.friction * fn * (std::cos(ang) * a + std::sin(ang) * b);
    }
    const Wrench w_d = wrenchOf(c.F_star, c.p_WF, c.p_WC, c.stance);
    const TorqueMapperResult r = solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals);
    ASSERT_EQ(r.status, QpStatus::Solved);
    // Same bound as above (optimal cost <= K |F*|^2).
    const Wrench w_F = wrenchOf(r.F, c.p_WF, c.p_WC, c.stance);
    EXPECT_LE((w_F.stacked() - w_d.stacked()).norm(), 1e-3 * w_d.stacked().norm());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!c.stance[leg]) {
        EXPECT_EQ(r.F[leg], Vec3::Zero());
        continue;
      }
      const Vec3& n = c.normals[leg];
      const double fn = r.F[leg].dot(n);
      const double ft = (r.F[leg] - fn * n).norm();
      EXPECT_GE(fn, s.f_min - 1e-8) << "case " << k << " leg " << leg;
      EXPECT_LE(fn, s.f_max + 1e-8);
      EXPECT_LE(ft, std::sqrt(2.0) * s.friction * fn + 1e-8) << "case " << k << " leg " << leg;
    }
  }
}

TEST(TorqueMapper, UnachievablePullStaysFeasible) {
  std::mt19937 rng(1103);
  const TorqueMapperSettings s = test::mapperSettingsFor(*test::robot("hyqreal"));
  for (int k = 0; k < 50; ++k) {
    const MapperCase c = makeMapperCase(rng, s);
    Wrench w_d;
    w_d.force = Vec3(test::uniform(rng, -100, 100), test::uniform(rng, -100, 100),
                     -test::uniform(rng, 100.0, 1000.0));  // pulling the robot down
    w_d.moment = Vec3(test::uniform(rng, -50, 50), test::uniform(rng, -50, 50),
                      test::uniform(rng, -50, 50));
    const TorqueMapperResult r = solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals);
    ASSERT_EQ(r.status, QpStatus::Solved) << "case " << k;
    int n_st = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!c.stance[leg]) {
        EXPECT_EQ(r.F[leg], Vec3::Zero());
        continue;
      }
      ++n_st;
      EXPECT_GE(r.F[leg].z(), s.f_min - 1e-8) << "case " << k << " leg " << leg;
      EXPECT_LE(worstFlatViolation(s, r.F[leg]), 1e-8) << "case " << k << " leg " << leg;
    }
    // The normal force the feet can give is at least n_st f_min.
    EXPECT_GE(r.achieved.force.z(), n_st * s.f_min - 1e-7);
    const QpProblem qp = buildTorqueMapperQp(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals);
    // KKT, scaled: here the lower bounds are active with multipliers ~ |g| ~ 1e3 (the cost
    // of the missed pull), so complementarity |lambda_i slack_i| with slack rounding
    // ~1e-11 N reaches ~3e-8 (measured); scaling 1e-8 by max(1, |g|_inf) makes it the
    // relative 1e-8 of the achievable case.
    const QpSolution sol = solveDenseQp(qp);
    ASSERT_EQ(sol.status, QpStatus::Solved);
    const double scale = std::max(1.0, qp.g.lpNorm<Eigen::Infinity>());
    EXPECT_LE(calcKktResiduals(qp, sol).max(), 1e-8 * scale) << "case " << k;
    EXPECT_LE(ownKkt(qp, sol).max(), 1e-8 * scale) << "case " << k;
  }
}

// Actuator limits (ActuatorLimits, mapper.torque_limit): on 200 random stance sets with
// random leg Jacobians and biases, limits set to 60 % of the torques the unlimited solution
// needs hold to 1e-6 N m, and the achieved wrench error is never smaller than without
// limits (they only remove choices); limits 10 times those torques change nothing (1e-6 N).
TEST(TorqueMapper, ActuatorLimitsHoldAndCostOnlyWhenActive) {
  std::mt19937 rng(2207);
  const TorqueMapperSettings s = test::mapperSettingsFor(*test::robot("hyqreal"));
  int active = 0, binding = 0;
  for (int k = 0; k < 200; ++k) {
    const MapperCase c = makeMapperCase(rng, s);
    const Wrench w_d = wrenchOf(c.F_star, c.p_WF, c.p_WC, c.stance);
    const TorqueMapperResult free = solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals);
    ASSERT_EQ(free.status, QpStatus::Solved);
    ActuatorLimits tight, loose;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Mat3 J;
      for (int i = 0; i < 9; ++i) J(i / 3, i % 3) = test::uniform(rng, -0.5, 0.5);
      const Vec3 bias(test::uniform(rng, -5, 5), test::uniform(rng, -5, 5),
                      test::uniform(rng, -5, 5));
      const Vec3 tau = (-J.transpose() * free.F[leg] + bias).cwiseAbs();
      tight.J[leg] = loose.J[leg] = J;
      tight.bias[leg] = loose.bias[leg] = bias;
      tight.tau_max[leg] = (0.6 * tau).cwiseMax(Vec3::Constant(6.0));  // |bias| <= 5 stays feasible
      loose.tau_max[leg] = 10.0 * tau + Vec3::Constant(1.0);
    }
    auto error = [&](const TorqueMapperResult& r) {
      const Vec6 e = r.achieved.stacked() - w_d.stacked();
      return e.head<3>().squaredNorm() * s.weight_force + e.tail<3>().squaredNorm() * s.weight_moment;
    };
    const TorqueMapperResult lim =
        solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals, &tight);
    if (lim.status != QpStatus::Solved) continue;  // limits and cones incompatible: skipped
    ++active;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!c.stance[leg]) continue;
      const Vec3 tau = -tight.J[leg].transpose() * lim.F[leg] + tight.bias[leg];
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(tau[j]), tight.tau_max[leg][j] + 1e-6) << k << " " << leg << " " << j;
      }
    }
    EXPECT_GE(error(lim), error(free) - 1e-6 * (1.0 + error(free))) << k;
    double moved = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) moved += (lim.F[leg] - free.F[leg]).norm();
    binding += moved > 1e-3;
    const TorqueMapperResult same =
        solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals, &loose);
    ASSERT_EQ(same.status, QpStatus::Solved);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_NEAR((same.F[leg] - free.F[leg]).norm(), 0.0, 1e-6) << k << " " << leg;
    }
  }
  // Limits no force within the cones can meet (1 mN m against F_z >= F_min = 10 N through
  // a unit Jacobian) are reported as infeasible, which is what the controller's fallback to
  // the unlimited QP relies on.
  {
    const MapperCase c = makeMapperCase(rng, s);
    const Wrench w_d = wrenchOf(c.F_star, c.p_WF, c.p_WC, c.stance);
    ActuatorLimits none;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      none.J[leg] = Mat3::Identity();
      none.bias[leg] = Vec3::Zero();
      none.tau_max[leg] = Vec3::Constant(1e-3);
    }
    EXPECT_NE(solveTorqueMapper(s, w_d, c.p_WF, c.p_WC, c.stance, c.normals, &none).status,
              QpStatus::Solved);
  }
  std::printf("[ info ] actuator limits: %d of 200 cases solved with the tight limits, %d of "
              "them moved by the limits\n", active, binding);
  EXPECT_GT(active, 100);
  EXPECT_GT(binding, active / 2);
}

TEST(TorqueMapper, NoStanceLegsGivesZeroForces) {
  const TorqueMapperSettings s = test::mapperSettingsFor(*test::robot("hyqreal"));
  std::array<Vec3, kNumLegs> p, nrm;
  p.fill(Vec3::Zero());
  nrm.fill(Vec3::UnitZ());
  std::array<bool, kNumLegs> stance{};
  Wrench w_d;
  w_d.force.z() = 500.0;
  const TorqueMapperResult r = solveTorqueMapper(s, w_d, p, Vec3(0, 0, 0.5), stance, nrm);
  for (const Vec3& F : r.F) EXPECT_EQ(F, Vec3::Zero());
}

}  // namespace
}  // namespace trotlab
