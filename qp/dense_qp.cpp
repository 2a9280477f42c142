#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "qp/qp.hpp"

namespace trotlab {

std::string toString(QpStatus s) {
  switch (s) {
    case QpStatus::Solved: return "solved";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::NotConvex: return "not_convex";
    case QpStatus::MaxIterations: return "max_iterations";
  }
  return "unknown";
}

void QpProblem::validate() const {
  const Eigen::Index n = g.size();
  if (H.rows() != n || H.cols() != n) throw std::invalid_argument("QP: H must be n x n");
  if (A_eq.rows() != b_eq.size() || (A_eq.rows() > 0 && A_eq.cols() != n))
    throw std::invalid_argument("QP: A_eq/b_eq sizes");
  if (A_in.rows() != b_in.size() || (A_in.rows() > 0 && A_in.cols() != n))
    throw std::invalid_argument("QP: A_in/b_in sizes");
  if (!H.allFinite() || !g.allFinite() || !A_eq.allFinite() || !b_eq.allFinite() ||
      !A_in.allFinite() || !b_in.allFinite())
    throw std::invalid_argument("QP: non-finite data");
}

double KktResiduals::max() const {
  return std::max(std::max(stationarity, primal), std::max(dual, complementarity));
}

KktResiduals calcKktResiduals(const QpProblem& p, const QpSolution& s) {
  KktResiduals r;
  Eigen::VectorXd grad = p.H * s.x + p.g;
  if (p.A_eq.rows()) grad -= p.A_eq.transpose() * s.lambda_eq;
  if (p.A_in.rows()) grad -= p.A_in.transpose() * s.lambda_in;
  r.stationarity = grad.lpNorm<Eigen::Infinity>();
  if (p.A_eq.rows()) r.primal = (p.A_eq * s.x - p.b_eq).lpNorm<Eigen::Infinity>();
  if (p.A_in.rows()) {
    const Eigen::VectorXd slack = p.A_in * s.x - p.b_in;
    r.primal = std::max(r.primal, std::max(0.0, -slack.minCoeff()));
    r.dual = std::max(0.0, -s.lambda_in.minCoeff());
    r.complementarity = s.lambda_in.cwiseProduct(slack).cwiseAbs().maxCoeff();
  }
  return r;
}

namespace {

// Goldfarb-Idnani dual active-set method with the factor updates of the original paper:
// with H = L L^T and the active normals N, L^-1 N = Q [R; 0] and J = L^-T Q. Adding a
// constraint rotates d = J^T n (Givens) and appends a column to R; dropping one removes a
// column of R and restores its triangular form by Givens rotations, applied to Q as well
// (J itself is never formed: its products are a triangular solve with L and one with Q).
// Each active-set change costs O(n^2). J is formed only once a constraint is violated at the
// unconstrained minimum (the common case in the MPC needs just one Cholesky solve).
class GoldfarbIdnani {
 public:
  GoldfarbIdnani(const QpProblem& p, const DenseQpSettings& s,
                 const std::vector<int>* guess = nullptr)
      : p_(p), s_(s), n_(p.numVariables()), guess_(guess) {}

  QpSolution solve() {
    QpSolution sol;
    llt_.compute(p_.H);
    if (llt_.info() != Eigen::Success || !(llt_.matrixLLT().diagonal().array() > 0.0).all()) {
      sol.status = QpStatus::NotConvex;
      return sol;
    }
    x_ = -llt_.solve(p_.g);  // unconstrained minimum
    const int n_eq = static_cast<int>(p_.A_eq.rows());
    int iter = 0;
    for (int e = 0; e < n_eq; ++e) {
      if (!addConstraint(-e - 1, iter)) return finish(sol, iter, QpStatus::Infeasible);
    }
    // Warm start: the guessed active constraints first, while any of them is violated.
    if (guess_) {
      while (iter < s_.max_iterations) {
        int p = -1;
        double worst = -s_.feasibility_tol;
        for (int i : *guess_) {
          if (i < 0 || i >= p_.A_in.rows() || isActive(i)) continue;
          const double viol = (p_.A_in.row(i).dot(x_) - p_.b_in[i]) /
                              std::max(1.0, p_.A_in.row(i).norm());
          if (viol < worst) {
            worst = viol;
            p = i;
          }
        }
        if (p < 0) break;
        if (!addConstraint(p, iter)) return finish(sol, iter, QpStatus::Infeasible);
      }
    }
    while (true) {
      if (iter >= s_.max_iterations) return finish(sol, iter, QpStatus::MaxIterations);
      const int p = mostViolated();
      if (p < 0) return finish(sol, iter, QpStatus::Solved);
      if (!addConstraint(p, iter)) return finish(sol, iter, QpStatus::Infeasible);
    }
  }

 private:
  int mostViolated() const {
    int p = -1;
    double worst = -s_.feasibility_tol;
    const Eigen::Index m = p_.A_in.rows();
    if (m == 0) return -1;
    const Eigen::VectorXd slack = p_.A_in * x_ - p_.b_in;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (slack[i] >= -s_.feasibility_tol) continue;  // satisfied (before the row norm)
      const double viol = slack[i] / std::max(1.0, p_.A_in.row(i).norm());
      if (viol < worst && !isActive(static_cast<int>(i))) {
        worst = viol;
        p = static_cast<int>(i);
      }
    }
    return p;
  }
  Eigen::VectorXd normal(int id) const {
    return id < 0 ? Eigen::VectorXd(p_.A_eq.row(-id - 1).transpose())
                  : Eigen::VectorXd(p_.A_in.row(id).transpose());
  }
  double rhs(int id) const { return id < 0 ? p_.b_eq[-id - 1] : p_.b_in[id]; }
  bool isActive(int id) const {
    for (int a : ids_)
      if (a == id) return true;
    return false;
  }

  void formQ() {
    if (have_Q_) return;
    // J = L^-T Q is kept as its orthogonal factor Q (here: Q = I): products with J are
    // a triangular solve with L and a product with Q, so L^-T (an n^3 / 3 solve, most of a
    // condensed MPC solve's time) is never formed.
    Q_ = Eigen::MatrixXd::Identity(n_, n_);
    R_ = Eigen::MatrixXd::Zero(n_, n_);
    have_Q_ = true;
  }

  // Appends normal `d = J^T n` to the factors; false if n depends on the active normals.
  bool appendFactor(Eigen::VectorXd& d) {
    const int q = static_cast<int>(ids_.size());
    for (int j = n_ - 1; j > q; --j) {
      const double a = d[j - 1], b = d[j];
      if (b == 0.0) continue;
      const double h = std::hypot(a, b);
      const double c = a / h, s = b / h;
      d[j - 1] = h;
      d[j] = 0.0;
      for (int k = 0; k < n_; ++k) {
        const double u = Q_(k, j - 1), v = Q_(k, j);
        Q_(k, j - 1) = c * u + s * v;
        Q_(k, j) = -s * u + c * v;
      }
    }
    if (std::abs(d[q]) <= 1e-12 * std::max(1.0, d.norm())) return false;
    R_.col(q).head(q + 1) = d.head(q + 1);
    return true;
  }

  // Removes the active constraint at position k and restores R's triangular form.
  void removeFactor(int k) {
    const int q = static_cast<int>(ids_.size());
    for (int c = k; c < q - 1; ++c) R_.col(c).head(c + 2) = R_.col(c + 1).head(c + 2);
    R_.col(q - 1).setZero();
    for (int i = k; i < q - 1; ++i) {
      const double a = R_(i, i), b = R_(i + 1, i);
      if (b == 0.0) continue;
      const double h = std::hypot(a, b);
      const double c = a / h, s = b / h;
      for (int col = i; col < q - 1; ++col) {
        const double u = R_(i, col), v = R_(i + 1, col);
        R_(i, col) = c * u + s * v;
        R_(i + 1, col) = -s * u + c * v;
      }
      for (int r = 0; r < n_; ++r) {
        const double u = Q_(r, i), v = Q_(r, i + 1);
        Q_(r, i) = c * u + s * v;
        Q_(r, i + 1) = -s * u + c * v;
      }
    }
    ids_.erase(ids_.begin() + k);
    Eigen::VectorXd u(q - 1);
    for (int i = 0, m = 0; i < q; ++i)
      if (i != k) u[m++] = u_[i];
    u_ = u;
  }

  // One constraint into the active set, dropping others as needed (Goldfarb-Idnani step 2).
  // Returns false when the problem is infeasible.
  bool addConstraint(int p, int& iter) {
    formQ();
    const Eigen::VectorXd np = normal(p);
    const double inf = std::numeric_limits<double>::infinity();
    double u_p = 0.0;
    while (true) {
      ++iter;
      const int q = static_cast<int>(ids_.size());
      // d = J^T n = Q^T L^-1 n; primal direction z = J2 d2 = L^-T Q2 d2.
      Eigen::VectorXd d = Q_.transpose() * llt_.matrixL().solve(np);
      const Eigen::VectorXd z = llt_.matrixU().solve(Q_.rightCols(n_ - q) * d.tail(n_ - q));
      Eigen::VectorXd r(q);
      if (q > 0) {
        r = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solve(d.head(q));
      }
      const double zn = z.dot(np);  // = |J2^T n|^2 >= 0
      const double slack = np.dot(x_) - rhs(p);
      const bool z_zero = zn <= 1e-14 * std::max(1.0, np.squaredNorm());
      if (p < 0) {
        // Equalities come first (no inequality is active yet): a full step of either sign;
        // a dependent equality must already hold.
        if (z_zero) return std::abs(slack) <= s_.feasibility_tol * std::max(1.0, np.norm());
        const double t = -slack / zn;
        x_ += t * z;
        if (q > 0) u_ -= t * r;
        if (!appendFactor(d)) return false;
        push(p, u_p + t);
        return true;
      }
      // Partial step: the largest step keeping the active inequality multipliers >= 0.
      double t1 = inf;
      int drop = -1;
      for (int k = 0; k < q; ++k) {
        if (ids_[k] < 0 || r[k] <= 0.0) continue;
        const double t = u_[k] / r[k];
        if (t < t1) {
          t1 = t;
          drop = k;
        }
      }
      const double t2 = z_zero ? inf : -slack / zn;  // full step: p becomes active
      if (t1 == inf && t2 == inf) return false;     // no feasible point
      const double t = std::min(t1, t2);
      if (t2 < inf) x_ += t * z;
      if (q > 0) u_ -= t * r;
      u_p += t;
      if (t2 <= t1) {
        if (!appendFactor(d)) return false;
        push(p, u_p);
        return true;
      }
      removeFactor(drop);  // partial step: `drop` leaves the active set; try again
      if (iter >= s_.max_iterations) return true;  // the caller reports MaxIterations
    }
  }

  void push(int id, double u_id) {
    const int q = static_cast<int>(ids_.size());
    ids_.push_back(id);
    Eigen::VectorXd u(q + 1);
    u.head(q) = u_;
    u[q] = u_id;
    u_ = u;
  }

  QpSolution& finish(QpSolution& sol, int iter, QpStatus status) {
    sol.status = status;
    sol.iterations = iter;
    sol.x = x_;
    sol.lambda_eq = Eigen::VectorXd::Zero(p_.A_eq.rows());
    sol.lambda_in = Eigen::VectorXd::Zero(p_.A_in.rows());
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const int id = ids_[k];
      if (id < 0) sol.lambda_eq[-id - 1] = u_[k];
      else sol.lambda_in[id] = u_[k];
    }
    sol.objective = 0.5 * x_.dot(p_.H * x_) + p_.g.dot(x_);
    return sol;
  }

  const QpProblem& p_;
  const DenseQpSettings& s_;
  int n_ = 0;
  const std::vector<int>* guess_ = nullptr;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  bool have_Q_ = false;
  Eigen::MatrixXd Q_, R_;  // J = L^-T Q_; the active normals L^-1 N = Q_ [R_; 0]
  Eigen::VectorXd x_;
  std::vector<int> ids_;  // active constraints (equality e as -e-1)
  Eigen::VectorXd u_;     // their multipliers
};

}  // namespace

QpSolution solveDenseQp(const QpProblem& p, const DenseQpSettings& settings,
                        const std::vector<int>& active_guess) {
  p.validate();
  GoldfarbIdnani gi(p, settings, &active_guess);
  return gi.solve();
}

QpSolution solveDenseQp(const QpProblem& p, const DenseQpSettings& settings) {
  p.validate();
  GoldfarbIdnani gi(p, settings);
  return gi.solve();
}

}  // namespace trotlab
