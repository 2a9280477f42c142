#pragma once
// A primal-dual interior-point solver for stage-wise QPs (qp/stage_qp.hpp) whose Newton
// step is a Riccati recursion over the stages: cost linear in the horizon N, dense blocks
// of the stage sizes (nx, nu_k), no general sparse factorisation.
//
// Method: Mehrotra's predictor-corrector (as qp/sparse_qp.hpp; Nocedal & Wright, 2nd ed.,
// Sec. 16.6) with slacks s = C x + D u - d >= 0 and multipliers z >= 0. Eliminating s and z
// from the Newton equations leaves an equality-constrained LQ problem in (dx, du) with the
// stage Hessians [Q + C^T W C, (S + D^T W C)^T; S + D^T W C, R + D^T W D], W = diag(z / s),
// and the dynamics' residuals as affine terms. It is solved by the Riccati recursion in
// square-root form (backward, k = N-1..0, with P_{k+1} = L L^T, P_N = Q~_N):
//   M_k = [R~_k S~_k; S~_k^T Q~_k] + [L^T B_k, L^T A_k]^T [L^T B_k, L^T A_k]
//       = [L11 0; L21 L22] [L11 0; L21 L22]^T    (one Cholesky factorisation),
// F_k = L11 L11^T = R~_k + B_k^T P_{k+1} B_k, K_k = -F_k^{-1} G_k = -L11^{-T} L21^T and
// P_k = L22 L22^T (positive semidefinite by construction); for each right-hand side
// (predictor, corrector) the linear terms
//   h_k = r~_k + B_k^T (P_{k+1} c_k + p_{k+1}),  k_k = -F_k^{-1} h_k,
//   p_k = q~_k + A_k^T (P_{k+1} c_k + p_{k+1}) + K_k^T h_k,
// then forward du_k = K_k dx_k + k_k, dx_{k+1} = A_k dx_k + B_k du_k + c_k, and the
// dynamics' multiplier steps dlambda_k = P_{k+1} dx_{k+1} + p_{k+1}. One factorisation
// (N + 1 Cholesky factorisations of (nu_k + nx) x (nu_k + nx), in place; K_k is applied
// through the factor's blocks, never formed) per iteration; near the solution the steps
// are refined on the unreduced Newton equations. The slacks and multipliers start from
// Mehrotra's heuristic (the affine-scaling step from the primal guess, shifted positive and
// balanced). Constraint rows are kept compressed (an MPC's touch one foot's forces).
#include <memory>

#include "qp/stage_qp.hpp"

namespace trotlab {

struct RiccatiQpSettings {
  int max_iterations = 60;
  /// Relative KKT tolerance for "Solved": dynamics and inequality residuals
  /// <= tol (1 + data scale), stationarity <= tol (1 + gradient scale), and every
  /// complementarity product z_i s_i <= tol (1 + |objective|).
  double tolerance = 1e-10;
  /// Least fraction of the step to the boundary of s, z >= 0 that is taken (it tends to
  /// 1 as the complementarity vanishes).
  double step_fraction = 0.995;
  /// Added to the diagonal of each stage matrix M_k (absolute): keeps its Cholesky
  /// factorisation defined for positive semidefinite stage costs (an input or state the
  /// cost does not see); on failure it is raised relative to the diagonal, twice.
  double regularization = 1e-12;
  /// Relative tolerance of the (Farkas) infeasibility certificate on the multipliers:
  /// |A_eq^T lambda + A_in^T z| <= eps (b^T (lambda, z)) with b^T (lambda, z) > 0.
  double infeasibility_tolerance = 1e-8;
};

/// Reusable solver (keeps its stage workspaces between calls of the same sizes). Not
/// thread-safe: one per thread.
class RiccatiQpSolver {
 public:
  RiccatiQpSolver();
  ~RiccatiQpSolver();
  RiccatiQpSolver(RiccatiQpSolver&&) noexcept;
  RiccatiQpSolver& operator=(RiccatiQpSolver&&) noexcept;

  /// Solves `p`. `warm` (optional): a primal guess (x, u per stage, e.g. the previous MPC
  /// solution shifted); stages whose sizes differ are ignored. Slacks and multipliers start
  /// in the interior whatever the guess, so it never changes the answer. Returns Solved,
  /// Infeasible (a Farkas certificate on the iterate), NotConvex (F_k not positive
  /// definite) or MaxIterations. Throws std::invalid_argument on invalid data.
  StageQpSolution solve(const StageQp& p, const RiccatiQpSettings& s = {},
                        const StageQpSolution* warm = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trotlab
