#include "qp/stage_qp.hpp"

#include <stdexcept>

namespace trotlab {

namespace {
void require(bool ok, int k, const char* what) {
  if (!ok) throw std::invalid_argument("StageQp: stage " + std::to_string(k) + ": " + what);
}
bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }
}  // namespace

void StageQp::validate() const {
  if (stages.empty()) throw std::invalid_argument("StageQp: no stages");
  if (!x0.allFinite()) throw std::invalid_argument("StageQp: x0 is not finite");
  const int N = horizon();
  for (int k = 0; k <= N; ++k) {
    const QpStage& s = stages[k];
    const int nx = k == 0 ? static_cast<int>(x0.size()) : s.nx();
    const int nu = s.nu();
    if (k > 0) require(s.Q.cols() == nx && s.q.size() == nx, k, "Q and q must be nx x nx, nx");
    require(s.R.cols() == nu && s.r.size() == nu, k, "R and r must be nu x nu, nu");
    require(nu == 0 || (s.S.rows() == nu && s.S.cols() == nx) || s.S.size() == 0, k,
            "S must be nu x nx (or empty: zero)");
    require(s.C.rows() == s.nc() && (s.C.cols() == nx || s.C.size() == 0), k,
            "C must be nc x nx (or empty: zero)");
    require(s.D.rows() == s.nc() && (s.D.cols() == nu || s.D.size() == 0), k,
            "D must be nc x nu (or empty: zero)");
    if (k < N) {
      const int nx1 = stages[k + 1].nx();
      require(s.A.rows() == nx1 && s.A.cols() == nx && s.B.rows() == nx1 && s.B.cols() == nu &&
                  s.c.size() == nx1,
              k, "A, B, c must be nx' x nx, nx' x nu, nx'");
    } else {
      require(nu == 0, k, "the last stage has no input");
    }
    for (const Eigen::MatrixXd* m : {&s.A, &s.B, &s.Q, &s.S, &s.R, &s.C, &s.D})
      require(finite(*m), k, "a matrix is not finite");
    for (const Eigen::VectorXd* v : {&s.c, &s.q, &s.r, &s.d})
      require(v->allFinite(), k, "a vector is not finite");
  }
}

int StageQp::numVariables() const {
  int n = 0;
  for (int k = 0; k < horizon(); ++k) n += stages[k].nu() + stages[k + 1].nx();
  return n;
}

SparseQpProblem StageQp::toSparse() const {
  validate();
  const int N = horizon();
  std::vector<int> iu(N), ix(N + 1, -1);
  int n = 0;
  for (int k = 0; k < N; ++k) {
    iu[k] = n;
    n += stages[k].nu();
    ix[k + 1] = n;
    n += stages[k + 1].nx();
  }
  SparseQpProblem p;
  p.g = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double>> tH, tE, tI;
  auto addBlock = [](std::vector<Eigen::Triplet<double>>& t, int r0, int c0,
                     const Eigen::MatrixXd& m, double sign = 1.0) {
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j)
        if (m(i, j) != 0.0) t.emplace_back(r0 + i, c0 + j, sign * m(i, j));
  };
  int m_eq = 0, m_in = 0;
  for (int k = 0; k <= N; ++k) {
    m_in += stages[k].nc();
    if (k < N) m_eq += stages[k + 1].nx();
  }
  p.b_eq = Eigen::VectorXd::Zero(m_eq);
  p.b_in = Eigen::VectorXd::Zero(m_in);
  int re = 0, ri = 0;
  for (int k = 0; k <= N; ++k) {
    const QpStage& s = stages[k];
    const int nu = s.nu();
    if (nu > 0) {
      addBlock(tH, iu[k], iu[k], s.R);
      p.g.segment(iu[k], nu) = s.r;
    }
    if (k > 0) {
      addBlock(tH, ix[k], ix[k], s.Q);
      p.g.segment(ix[k], s.nx()) += s.q;
      if (nu > 0 && s.S.size()) {
        addBlock(tH, iu[k], ix[k], s.S);
        addBlock(tH, ix[k], iu[k], s.S.transpose());
      }
    } else if (nu > 0 && s.S.size()) {
      p.g.segment(iu[0], nu) += s.S * x0;  // u_0^T S_0 x_0 is linear in u_0
    }
    if (k < N) {  // x_{k+1} - A x_k - B u_k = c_k (+ A_0 x_0)
      const int nx1 = stages[k + 1].nx();
      addBlock(tE, re, ix[k + 1], Eigen::MatrixXd::Identity(nx1, nx1));
      if (nu > 0) addBlock(tE, re, iu[k], s.B, -1.0);
      if (k > 0) addBlock(tE, re, ix[k], s.A, -1.0);
      p.b_eq.segment(re, nx1) = s.c + (k == 0 ? Eigen::VectorXd(s.A * x0) : Eigen::VectorXd::Zero(nx1));
      re += nx1;
    }
    if (s.nc() > 0) {
      if (nu > 0 && s.D.size()) addBlock(tI, ri, iu[k], s.D);
      Eigen::VectorXd d = s.d;
      if (s.C.size()) {
        if (k > 0) addBlock(tI, ri, ix[k], s.C);
        else d -= s.C * x0;
      }
      p.b_in.segment(ri, s.nc()) = d;
      ri += s.nc();
    }
  }
  p.H.resize(n, n);
  p.H.setFromTriplets(tH.begin(), tH.end());
  p.A_eq.resize(m_eq, n);
  p.A_eq.setFromTriplets(tE.begin(), tE.end());
  p.A_in.resize(m_in, n);
  p.A_in.setFromTriplets(tI.begin(), tI.end());
  return p;
}

QpSolution StageQpSolution::toSparse() const {
  QpSolution s;
  s.status = status;
  s.objective = objective;
  s.iterations = iterations;
  int n = 0, m_eq = 0, m_in = 0;
  for (std::size_t k = 0; k < u.size(); ++k) n += static_cast<int>(u[k].size() + x[k + 1].size());
  for (const auto& l : lambda) m_eq += static_cast<int>(l.size());
  for (const auto& zz : z) m_in += static_cast<int>(zz.size());
  s.x.resize(n);
  s.lambda_eq.resize(m_eq);
  s.lambda_in.resize(m_in);
  int i = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    s.x.segment(i, u[k].size()) = u[k];
    i += static_cast<int>(u[k].size());
    s.x.segment(i, x[k + 1].size()) = x[k + 1];
    i += static_cast<int>(x[k + 1].size());
  }
  i = 0;
  for (const auto& l : lambda) {
    s.lambda_eq.segment(i, l.size()) = l;
    i += static_cast<int>(l.size());
  }
  i = 0;
  for (const auto& zz : z) {
    s.lambda_in.segment(i, zz.size()) = zz;
    i += static_cast<int>(zz.size());
  }
  return s;
}

double calcStageObjective(const StageQp& p, const std::vector<Eigen::VectorXd>& x,
                          const std::vector<Eigen::VectorXd>& u) {
  double f = 0.0;
  const int N = p.horizon();
  for (int k = 0; k <= N; ++k) {
    const QpStage& s = p.stages[k];
    if (k < N && s.nu() > 0) {
      f += 0.5 * u[k].dot(s.R * u[k]) + s.r.dot(u[k]);
      if (s.S.size()) f += u[k].dot(s.S * x[k]);
    }
    if (k > 0) f += 0.5 * x[k].dot(s.Q * x[k]) + s.q.dot(x[k]);
  }
  return f;
}

KktResiduals calcKktResiduals(const StageQp& p, const StageQpSolution& s) {
  return calcKktResiduals(p.toSparse(), s.toSparse());
}

}  // namespace trotlab
