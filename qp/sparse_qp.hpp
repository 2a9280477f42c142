#pragma once
// Sparse convex QPs and a primal-dual interior-point solver for them.
//   minimise  1/2 x^T H x + g^T x
//   s.t.      A_eq x  = b_eq
//             A_in x >= b_in
// H symmetric positive semidefinite. Meant for the sparse ("states kept as variables") MPC
// formulation, whose KKT matrix is banded; the dense Goldfarb-Idnani solver (qp/qp.hpp)
// solves the same problems through QpProblem.
//
// Method: Mehrotra's predictor-corrector primal-dual interior-point method (S. Mehrotra,
// "On the implementation of a primal-dual interior point method", SIAM J. Optim. 2(4), 1992;
// in the QP form of Nocedal & Wright, Numerical Optimization, 2nd ed., Sec. 16.6). With the
// slacks s = A_in x - b_in >= 0, multipliers z >= 0 of the inequalities and y of the
// equalities, each iteration solves the reduced (quasi-definite) Newton system
//   [ H + A_in^T diag(z/s) A_in + rho I    A_eq^T   ] [ dx ]   [ r1 ]
//   [ A_eq                                -delta I  ] [ -dy] = [ r2 ]
// twice (predictor and corrector) with one sparse LDL^T factorisation (SuiteSparse CHOLMOD,
// simplicial, AMD ordering, analysed once per sparsity pattern). Quasi-definite matrices
// (Vanderbei 1995) have an LDL^T factorisation for every symmetric permutation, so no
// pivoting is needed. Each step is refined iteratively on the full (unreduced,
// unregularised) Newton equations, which removes the small static regularisations rho,
// delta and the rounding of the large entries z_i / s_i near the solution.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

#include "qp/qp.hpp"

namespace trotlab {

struct SparseQpProblem {
  Eigen::SparseMatrix<double> H;  ///< n x n, symmetric PSD, full storage (both triangles;
                                  ///< the solver reads the upper one)
  Eigen::VectorXd g;
  Eigen::SparseMatrix<double> A_eq;  ///< m_eq x n (m_eq may be 0). All-zero rows are allowed
  Eigen::VectorXd b_eq;              ///< (their b_eq must be 0, else the QP is infeasible)
  Eigen::SparseMatrix<double> A_in;  ///< m_in x n, rows of A_in x >= b_in (m_in may be 0)
  Eigen::VectorXd b_in;
  int numVariables() const { return static_cast<int>(g.size()); }
  /// Throws std::invalid_argument on inconsistent sizes or non-finite data.
  void validate() const;
  /// The same problem with dense matrices (for the dense solver and the KKT residuals).
  QpProblem toDense() const;
};

/// KKT residuals of a candidate solution, as calcKktResiduals(QpProblem, ...) (infinity
/// norms, absolute), computed with sparse products.
KktResiduals calcKktResiduals(const SparseQpProblem& p, const QpSolution& s);

struct SparseQpSettings {
  /// Interior-point iterations; each costs one numeric factorisation and two to eight
  /// triangular solves (predictor, corrector, refinement). 12-22 are typical for the MPC.
  int max_iterations = 50;
  /// Relative KKT tolerance for "Solved": primal residuals <= tol (1 + data/iterate scale),
  /// stationarity <= tol (1 + gradient scale), max_i z_i s_i <= tol (1 + |objective|), and
  /// every pair decided, min(s_i, z_i) <= tol (1 + max(s_i, z_i)), so that weakly active
  /// constraints do not leave x off by ~tol |objective| / z_i. Where rounding stops the
  /// pairs from being decided (degenerate pairs, z_i / s_i beyond ~1e16), the last iterate
  /// that met the residual tests is returned as Solved.
  double tolerance = 1e-10;
  /// rho: static primal regularisation added to the (1,1) block (absolute). Makes the
  /// block positive definite for PSD H; removed by iterative refinement.
  double regularization = 1e-10;
  /// delta: static dual regularisation, -delta I in the (2,2) block (absolute). Makes the
  /// matrix quasi-definite even with dependent or all-zero equality rows.
  double dual_regularization = 1e-10;
  /// Iterative-refinement steps (at most) per Newton step, on the full Newton equations;
  /// stops early once their residual is below 1e-3 tolerance (relative).
  int refinement_steps = 3;
  /// Fraction of the step to the boundary of s, z >= 0 that is taken (tau in (0, 1)).
  double step_fraction = 0.99;
  /// The inequalities are relaxed to A_in x >= b_in - bound_relaxation (1 + |b_in|), which
  /// gives constraints without interior (tight at every feasible point, e.g. the friction
  /// cone of a swing leg whose force is fixed to zero) room for their slacks; the returned
  /// x may violate active inequalities by that much. Keep it below `tolerance`.
  double bound_relaxation = 1e-12;
  /// Relative tolerance eps of the infeasibility certificates, checked every iteration on
  /// the iterate: Farkas |A_eq^T y + A_in^T z| <= eps (b_eq^T y + b_in^T z) with z >= 0;
  /// unboundedness |H d|, |A_eq d|, max(0, -A_in d) <= eps |g^T d| with g^T d < 0 for d the
  /// last step or x. Neither can hold for a feasible (bounded) problem whose solution
  /// (x, y, z) has 1-norms below 1 / eps. When the iteration stops early without having
  /// converged (factorisation breakdown: z_i / s_i overflows on diverging iterates, or
  /// max_iterations), the certificates are tried once more with sqrt(eps).
  double infeasibility_tolerance = 1e-8;
};

/// Reusable sparse interior-point QP solver. Keeps the CHOLMOD workspace and the symbolic
/// analysis (AMD ordering, elimination tree, pattern of L) between calls. Not thread-safe:
/// use one solver per thread. Movable (a moved-from solver may only be assigned or destroyed).
class SparseQpSolver {
 public:
  SparseQpSolver();
  ~SparseQpSolver();
  SparseQpSolver(SparseQpSolver&&) noexcept;
  SparseQpSolver& operator=(SparseQpSolver&&) noexcept;
  SparseQpSolver(const SparseQpSolver&) = delete;
  SparseQpSolver& operator=(const SparseQpSolver&) = delete;

  /// Solves p. If the sparsity pattern of H, A_eq and A_in (stored entries, explicit zeros
  /// included) equals the previous call's, the symbolic analysis is reused and only numeric
  /// factorisations are done. warm_x (optional, size n) initialises x; slacks and
  /// multipliers are still pushed into the interior (>= 1), so it changes little for an IPM
  /// but never the answer. Returns Solved (lambda_in > 0 everywhere, tiny where inactive),
  /// Infeasible (primal infeasible, or dual infeasible, i.e. unbounded below; also all-zero
  /// rows with b_eq != 0 or b_in > 0), NotConvex (H + rho I, bordered by A_eq, has the wrong
  /// inertia even with rho raised to 1e-6: H not PSD) or MaxIterations. Throws
  /// std::invalid_argument on invalid data or settings.
  QpSolution solve(const SparseQpProblem& p, const SparseQpSettings& s = {},
                   const Eigen::VectorXd* warm_x = nullptr);

  /// Symbolic analyses done so far (one per new sparsity pattern).
  int analyses() const;
  /// Numeric factorisations done so far (one per IPM iteration, two per solve for the
  /// convexity check and the initial point, plus retries with raised regularisation).
  int factorizations() const;
  /// Wall-clock seconds spent in the numeric factorisations so far.
  double factorizationSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trotlab
