#pragma once
// Convex quadratic programs and the solvers behind one small interface.
//   minimise  1/2 x^T H x + g^T x
//   s.t.      A_eq x  = b_eq
//             A_in x >= b_in
// H symmetric positive definite.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace trotlab {

struct QpProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A_eq;  ///< rows = equality constraints (may be empty)
  Eigen::VectorXd b_eq;
  Eigen::MatrixXd A_in;  ///< rows = inequality constraints A_in x >= b_in (may be empty)
  Eigen::VectorXd b_in;
  int numVariables() const { return static_cast<int>(g.size()); }
  /// Throws std::invalid_argument on inconsistent sizes or non-finite data.
  void validate() const;
};

enum class QpStatus { Solved, Infeasible, NotConvex, MaxIterations };
std::string toString(QpStatus s);

struct QpSolution {
  QpStatus status = QpStatus::MaxIterations;
  Eigen::VectorXd x;          ///< primal solution
  Eigen::VectorXd lambda_eq;  ///< multipliers of the equalities (free sign)
  Eigen::VectorXd lambda_in;  ///< multipliers of the inequalities (>= 0)
  double objective = 0.0;
  int iterations = 0;
  bool ok() const { return status == QpStatus::Solved; }
};

/// KKT residuals of a candidate solution (all in the infinity norm):
/// stationarity H x + g - A_eq^T l_eq - A_in^T l_in, primal infeasibility, negative
/// multipliers, and complementarity |l_in,i (A_in x - b_in)_i|.
struct KktResiduals {
  double stationarity = 0.0, primal = 0.0, dual = 0.0, complementarity = 0.0;
  double max() const;
};
KktResiduals calcKktResiduals(const QpProblem& p, const QpSolution& s);

struct DenseQpSettings {
  int max_iterations = 2000;    ///< active-set changes (adds and drops)
  double feasibility_tol = 1e-10;  ///< constraint violation accepted at the optimum
};

/// Goldfarb-Idnani dual active-set method (the method of QuadProg++, which the thesis'
/// torque mapper used). Exact up to rounding; reports Infeasible when no point satisfies
/// the constraints and NotConvex when H is not positive definite.
QpSolution solveDenseQp(const QpProblem& p, const DenseQpSettings& settings = {});

/// The same, warm-started from a guess of the active inequalities (e.g. the previous MPC
/// solve's, shifted): those among them that are violated are added first, most violated
/// first, which saves the wrong additions and drops a cold start makes. The optimum does
/// not depend on the guess.
QpSolution solveDenseQp(const QpProblem& p, const DenseQpSettings& settings,
                        const std::vector<int>& active_guess);

}  // namespace trotlab
