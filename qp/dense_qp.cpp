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

// Active set: constraint indices (equalities first: index i < 0 means equality -i-1).
struct ActiveSet {
  std::vector<int> ids;
  Eigen::VectorXd u;  // their multipliers
};

class GoldfarbIdnani {
 public:
  GoldfarbIdnani(const QpProblem& p, const DenseQpSettings& s) : p_(p), s_(s) {
    n_ = p.numVariables();
  }

  QpSolution solve() {
    QpSolution sol;
    const Eigen::LLT<Eigen::MatrixXd> llt(p_.H);
    if (llt.info() != Eigen::Success) {
      sol.status = QpStatus::NotConvex;
      return sol;
    }
    Linv_ = llt.matrixL().solve(Eigen::MatrixXd::Identity(n_, n_));  // L^-1
    // Unconstrained minimum.
    x_ = -llt.solve(p_.g);
    updateFactors();
    const int n_eq = static_cast<int>(p_.A_eq.rows());
    const int n_in = static_cast<int>(p_.A_in.rows());
    int iter = 0;
    // Equalities first, each by a full step (never dropped).
    for (int e = 0; e < n_eq; ++e) {
      if (!addConstraint(-e - 1, iter)) return finish(sol, iter, QpStatus::Infeasible);
    }
    while (true) {
      if (iter >= s_.max_iterations) return finish(sol, iter, QpStatus::MaxIterations);
      // Most violated inequality (scaled by its row norm).
      int p = -1;
      double worst = -s_.feasibility_tol;
      for (int i = 0; i < n_in; ++i) {
        if (isActive(i)) continue;
        const double norm = std::max(1.0, p_.A_in.row(i).norm());
        const double viol = (p_.A_in.row(i).dot(x_) - p_.b_in[i]) / norm;
        if (viol < worst) {
          worst = viol;
          p = i;
        }
      }
      if (p < 0) return finish(sol, iter, QpStatus::Solved);
      if (!addConstraint(p, iter)) return finish(sol, iter, QpStatus::Infeasible);
    }
  }

 private:
  Eigen::VectorXd normal(int id) const {
    return id < 0 ? Eigen::VectorXd(p_.A_eq.row(-id - 1).transpose())
                  : Eigen::VectorXd(p_.A_in.row(id).transpose());
  }
  double rhs(int id) const { return id < 0 ? p_.b_eq[-id - 1] : p_.b_in[id]; }
  bool isActive(int id) const {
    for (int a : act_.ids)
      if (a == id) return true;
    return false;
  }

  // J = L^-T Q with L^-1 N = Q [R; 0] for the active normals N.
  void updateFactors() {
    const int q = static_cast<int>(act_.ids.size());
    if (q == 0) {
      J_ = Linv_.transpose();
      R_.resize(0, 0);
      return;
    }
    Eigen::MatrixXd N(n_, q);
    for (int k = 0; k < q; ++k) N.col(k) = normal(act_.ids[k]);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Linv_ * N);
    const Eigen::MatrixXd Q = qr.householderQ();
    J_ = Linv_.transpose() * Q;
    R_ = qr.matrixQR().topLeftCorner(q, q).triangularView<Eigen::Upper>();
  }

  // One constraint into the active set, dropping others as needed (Goldfarb-Idnani step 2).
  // Returns false when the problem is infeasible.
  bool addConstraint(int p, int& iter) {
    const Eigen::VectorXd np = normal(p);
    const double inf = std::numeric_limits<double>::infinity();
    double u_p = 0.0;
    while (true) {
      ++iter;
      const int q = static_cast<int>(act_.ids.size());
      const Eigen::VectorXd d = J_.transpose() * np;
      const Eigen::VectorXd z = J_.rightCols(n_ - q) * d.tail(n_ - q);  // primal direction
      Eigen::VectorXd r(q);
      if (q > 0) r = R_.triangularView<Eigen::Upper>().solve(d.head(q));  // dual direction
      const double zn = z.dot(np);  // = |J2^T n|^2 >= 0
      const double slack = np.dot(x_) - rhs(p);
      const bool z_zero = zn <= 1e-14 * std::max(1.0, np.squaredNorm());
      if (p < 0) {
        // Equalities are added first (no inequality is active yet) with a full step of
        // either sign; a dependent equality must already hold.
        if (z_zero) {
          return std::abs(slack) <= s_.feasibility_tol * std::max(1.0, np.norm());
        }
        const double t = -slack / zn;
        x_ += t * z;
        if (q > 0) act_.u -= t * r;
        push(p, u_p + t);
        return true;
      }
      // Partial step: largest step keeping the active inequality multipliers >= 0.
      double t1 = inf;
      int drop = -1;
      for (int k = 0; k < q; ++k) {
        if (act_.ids[k] < 0 || r[k] <= 0.0) continue;
        const double t = act_.u[k] / r[k];
        if (t < t1) {
          t1 = t;
          drop = k;
        }
      }
      const double t2 = z_zero ? inf : -slack / zn;  // full step: p becomes active
      if (t1 == inf && t2 == inf) return false;     // no feasible point
      const double t = std::min(t1, t2);
      if (t2 < inf) x_ += t * z;
      if (q > 0) act_.u -= t * r;
      u_p += t;
      if (t2 <= t1) {
        push(p, u_p);
        return true;
      }
      // Partial step: constraint `drop` leaves the active set; try again.
      act_.ids.erase(act_.ids.begin() + drop);
      Eigen::VectorXd u(q - 1);
      for (int k = 0, m = 0; k < q; ++k)
        if (k != drop) u[m++] = act_.u[k];
      act_.u = u;
      updateFactors();
      if (iter >= s_.max_iterations) return true;  // caller reports MaxIterations
    }
  }

  void push(int id, double u_id) {
    const int q = static_cast<int>(act_.ids.size());
    act_.ids.push_back(id);
    Eigen::VectorXd u(q + 1);
    u.head(q) = act_.u;
    u[q] = u_id;
    act_.u = u;
    updateFactors();
  }

  QpSolution& finish(QpSolution& sol, int iter, QpStatus status) {
    sol.status = status;
    sol.iterations = iter;
    sol.x = x_;
    sol.lambda_eq = Eigen::VectorXd::Zero(p_.A_eq.rows());
    sol.lambda_in = Eigen::VectorXd::Zero(p_.A_in.rows());
    for (std::size_t k = 0; k < act_.ids.size(); ++k) {
      const int id = act_.ids[k];
      if (id < 0) sol.lambda_eq[-id - 1] = act_.u[k];
      else sol.lambda_in[id] = act_.u[k];
    }
    sol.objective = 0.5 * x_.dot(p_.H * x_) + p_.g.dot(x_);
    return sol;
  }

  const QpProblem& p_;
  const DenseQpSettings& s_;
  int n_ = 0;
  Eigen::MatrixXd Linv_, J_, R_;
  Eigen::VectorXd x_;
  ActiveSet act_;
};

}  // namespace

QpSolution solveDenseQp(const QpProblem& p, const DenseQpSettings& settings) {
  p.validate();
  GoldfarbIdnani gi(p, settings);
  return gi.solve();
}

}  // namespace trotlab
