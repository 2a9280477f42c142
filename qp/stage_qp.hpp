#pragma once
// Stage-wise (optimal-control) QPs, the structure of an MPC problem:
//   minimise  sum_{k=0}^{N-1} [ 1/2 x_k^T Q_k x_k + u_k^T S_k x_k + 1/2 u_k^T R_k u_k
//                               + q_k^T x_k + r_k^T u_k ]  +  1/2 x_N^T Q_N x_N + q_N^T x_N
//   s.t.      x_{k+1} = A_k x_k + B_k u_k + c_k      k = 0..N-1, x_0 given
//             C_k x_k + D_k u_k >= d_k               k = 0..N (stage N: C_N x_N >= d_N)
// Stage sizes may vary (nu_k = 0 is allowed: an MPC interval with every foot in swing; the
// swing feet's forces are simply not variables). The cost terms of x_0 are constants and
// ignored. QpSolution-like results hold (u, x) per stage.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "qp/qp.hpp"
#include "qp/sparse_qp.hpp"

namespace trotlab {

struct QpStage {
  Eigen::MatrixXd A, B;  ///< nx_{k+1} x nx_k, nx_{k+1} x nu_k (k < N; empty at k = N)
  Eigen::VectorXd c;     ///< nx_{k+1}
  Eigen::MatrixXd Q, S, R;  ///< nx x nx (sym.), nu x nx, nu x nu (sym.)
  Eigen::VectorXd q, r;
  Eigen::MatrixXd C, D;  ///< rows of C x + D u >= d (nc x nx, nc x nu)
  Eigen::VectorXd d;
  int nx() const { return static_cast<int>(Q.rows()); }
  int nu() const { return static_cast<int>(R.rows()); }
  int nc() const { return static_cast<int>(d.size()); }
};

struct StageQp {
  Eigen::VectorXd x0;
  std::vector<QpStage> stages;  ///< N + 1 stages; the last has no input and no dynamics
  int horizon() const { return static_cast<int>(stages.size()) - 1; }
  /// Throws std::invalid_argument on inconsistent sizes or non-finite data.
  void validate() const;
  /// Variables z = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N] of the same problem as a
  /// general sparse QP (x_0 substituted): dynamics as equality rows in stage order,
  /// inequalities in stage order. Same objective value up to the constant x_0 terms.
  SparseQpProblem toSparse() const;
  int numVariables() const;
};

struct StageQpSolution {
  QpStatus status = QpStatus::MaxIterations;
  std::vector<Eigen::VectorXd> x;       ///< x_0..x_N
  std::vector<Eigen::VectorXd> u;       ///< u_0..u_{N-1}
  std::vector<Eigen::VectorXd> lambda;  ///< multipliers of the dynamics, k = 0..N-1
  std::vector<Eigen::VectorXd> z;       ///< multipliers of the inequalities (>= 0), per stage
  double objective = 0.0;               ///< without the constant x_0 terms
  int iterations = 0;
  bool ok() const { return status == QpStatus::Solved; }
  /// As a solution of toSparse() (same variable and constraint order).
  QpSolution toSparse() const;
};

/// The objective of (x, u) (without the constant x_0 terms).
double calcStageObjective(const StageQp& p, const std::vector<Eigen::VectorXd>& x,
                          const std::vector<Eigen::VectorXd>& u);

/// KKT residuals of a stage solution, those of toSparse() (infinity norms, absolute).
KktResiduals calcKktResiduals(const StageQp& p, const StageQpSolution& s);

}  // namespace trotlab
