// Sparse convex QP solver: Mehrotra predictor-corrector primal-dual interior-point method
// with CHOLMOD's simplicial LDL^T on the reduced quasi-definite KKT system (see
// qp/sparse_qp.hpp for the method and its references).
//
// Notation (one iteration):
//   r_d = H x + g - A_eq^T y - A_in^T z        (stationarity)
//   r_e = A_eq x - b_eq                        (equalities)
//   r_i = A_in x - s - b_in                    (inequalities with slacks)
//   w   = z ./ s                               (barrier scaling)
// Newton's equations for (dx, dy, ds, dz) with the complementarity right-hand side r_sz
// (s.*z in the predictor; s.*z + ds_aff.*dz_aff - sigma mu in the corrector):
//   H dx - A_eq^T dy - A_in^T dz = -r_d,   A_eq dx = -r_e,   A_in dx - ds = -r_i,
//   z.*ds + s.*dz = -r_sz.
// Eliminating ds = A_in dx + r_i and dz = -(r_sz + z.*ds) ./ s leaves, with v = -dy,
//   [ H + A_in^T W A_in   A_eq^T ] [dx]   [ -r_d - A_in^T (r_sz./s + w.*r_i) ]
//   [ A_eq                  0    ] [ v] = [ -r_e                             ]
// which is factorised with +rho I / -delta I added to the diagonal blocks (quasi-definite).
// Each step is refined iteratively on the full Newton equations above, which removes rho
// and delta and the rounding of the large entries of A_in^T W A_in.
#include "qp/sparse_qp.hpp"

#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace trotlab {

using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;
using RowSpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

namespace {

double infNorm(const VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

bool allFinite(const SpMat& m) {
  for (int k = 0; k < m.outerSize(); ++k)
    for (SpMat::InnerIterator it(m, k); it; ++it)
      if (!std::isfinite(it.value())) return false;
  return true;
}

/// The stored-entry pattern of a compressed column-major matrix.
struct Pattern {
  Eigen::Index rows = -1, cols = -1;
  std::vector<int> outer, inner;

  static Pattern of(const SpMat& m) {  // m compressed
    Pattern p;
    p.rows = m.rows();
    p.cols = m.cols();
    if (m.outerIndexPtr()) p.outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    if (m.nonZeros()) p.inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
    return p;
  }
  bool matches(const SpMat& m) const {  // m compressed
    if (rows != m.rows() || cols != m.cols() ||
        static_cast<Eigen::Index>(inner.size()) != m.nonZeros())
      return false;
    if (!outer.empty() && !std::equal(outer.begin(), outer.end(), m.outerIndexPtr())) return false;
    return inner.empty() || std::equal(inner.begin(), inner.end(), m.innerIndexPtr());
  }
};

/// m itself when compressed, else a compressed copy kept in storage.
const SpMat& compressed(const SpMat& m, SpMat& storage) {
  if (m.isCompressed()) return m;
  storage = m;
  storage.makeCompressed();
  return storage;
}

/// Rows whose stored values are all zero (or that store nothing).
std::vector<char> zeroRows(const RowSpMat& a) {
  std::vector<char> zero(static_cast<std::size_t>(a.rows()), 1);
  for (int i = 0; i < a.outerSize(); ++i)
    for (RowSpMat::InnerIterator it(a, i); it; ++it)
      if (it.value() != 0.0) zero[i] = 0;
  return zero;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Problem helpers

void SparseQpProblem::validate() const {
  const Eigen::Index n = g.size();
  if (H.rows() != n || H.cols() != n) throw std::invalid_argument("sparse QP: H must be n x n");
  if (A_eq.rows() != b_eq.size() || (A_eq.rows() > 0 && A_eq.cols() != n))
    throw std::invalid_argument("sparse QP: A_eq/b_eq sizes");
  if (A_in.rows() != b_in.size() || (A_in.rows() > 0 && A_in.cols() != n))
    throw std::invalid_argument("sparse QP: A_in/b_in sizes");
  if (!allFinite(H) || !g.allFinite() || !allFinite(A_eq) || !b_eq.allFinite() ||
      !allFinite(A_in) || !b_in.allFinite())
    throw std::invalid_argument("sparse QP: non-finite data");
}

QpProblem SparseQpProblem::toDense() const {
  const int n = numVariables();
  QpProblem d;
  d.H = Eigen::MatrixXd(H);
  d.g = g;
  d.A_eq = A_eq.rows() ? Eigen::MatrixXd(A_eq) : Eigen::MatrixXd(0, n);
  d.b_eq = b_eq;
  d.A_in = A_in.rows() ? Eigen::MatrixXd(A_in) : Eigen::MatrixXd(0, n);
  d.b_in = b_in;
  return d;
}

KktResiduals calcKktResiduals(const SparseQpProblem& p, const QpSolution& s) {
  KktResiduals r;
  VectorXd grad = p.H * s.x + p.g;
  if (p.A_eq.rows()) grad -= p.A_eq.transpose() * s.lambda_eq;
  if (p.A_in.rows()) grad -= p.A_in.transpose() * s.lambda_in;
  r.stationarity = infNorm(grad);
  if (p.A_eq.rows()) r.primal = infNorm(p.A_eq * s.x - p.b_eq);
  if (p.A_in.rows()) {
    const VectorXd slack = p.A_in * s.x - p.b_in;
    r.primal = std::max(r.primal, std::max(0.0, -slack.minCoeff()));
    r.dual = std::max(0.0, -s.lambda_in.minCoeff());
    r.complementarity = s.lambda_in.cwiseProduct(slack).cwiseAbs().maxCoeff();
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// Solver

struct SparseQpSolver::Impl {
  // CHOLMOD state: kept across solves.
  cholmod_common cc{};
  cholmod_sparse* K = nullptr;  ///< upper triangle (stype 1) of the regularised KKT matrix
  cholmod_factor* L = nullptr;  ///< symbolic analysis + numeric LDL^T
  cholmod_dense* B = nullptr;   ///< right-hand side
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;  ///< cholmod_solve2 workspace
  int n_analyses = 0, n_factorizations = 0;
  double factorization_seconds = 0.0;

  // Sparsity pattern the analysis was done for, and where each data entry goes in K.
  bool have_pattern = false;
  Pattern pat_H, pat_eq, pat_in;
  int n = 0, m_eq = 0, m_in = 0, N = 0;  // N = n + m_eq
  std::vector<int> h_slot;     ///< per stored H entry (CSC order): slot in K, -1 below diagonal
  std::vector<int> eq_slot;    ///< per stored A_eq entry (row-major order)
  std::vector<int> in_slot;    ///< per pair a <= b of stored entries of one A_in row
  std::vector<int> diag_slot;  ///< per KKT column

  // Per-solve data.
  const SparseQpSettings* set = nullptr;
  RowSpMat Aeq, Ain;              // row-major copies (for the row-wise assembly)
  std::vector<char> eq_zero_row;  ///< all-zero equality rows: ignored (y = 0 there)
  std::vector<double> base;       ///< values of K without the W and regularisation terms
  double rho = 0.0, delta = 0.0;  ///< regularisation in the current factorisation
  VectorXd sol, res, tmp;         ///< linear-solve workspace (size N)

  Impl() {
    cholmod_start(&cc);
    cc.print = 0;  // report through the return status only
    cc.error_handler = nullptr;
    cc.supernodal = CHOLMOD_SIMPLICIAL;  // simplicial LDL^T (works for indefinite matrices)
    cc.final_ll = 0;                     // keep LDL^T, do not convert to LL^T
    cc.nmethods = 1;                     // AMD only (no METIS/NESDIS trials)
    cc.method[0].ordering = CHOLMOD_AMD;
    cc.postorder = 1;
  }
  ~Impl() {
    freeFactor();
    cholmod_finish(&cc);
  }
  void freeFactor() {
    if (L) cholmod_free_factor(&L, &cc);
    if (K) cholmod_free_sparse(&K, &cc);
    if (B) cholmod_free_dense(&B, &cc);
    if (X) cholmod_free_dense(&X, &cc);
    if (Y) cholmod_free_dense(&Y, &cc);
    if (E) cholmod_free_dense(&E, &cc);
    have_pattern = false;
  }

  void analyse(const SpMat& H);
  void setValues(const SpMat& H);
  bool factorize(const VectorXd& w, int attempts = 3);
  bool inertiaOk() const;
  void ldlSolve(const VectorXd& rhs, VectorXd& out);
  void mulUnregularised(const VectorXd& u, VectorXd& out) const;
  void solveKkt(const VectorXd& rhs, VectorXd& out);
  QpSolution solve(const SparseQpProblem& p, const SparseQpSettings& s, const VectorXd* warm_x);
};

// Builds the pattern of the upper triangle of
//   [ H + A_in^T A_in + I   A_eq^T ]
//   [ A_eq                  -I     ]
// (diagonal always present), the slot maps, and runs the symbolic analysis (AMD ordering).
void SparseQpSolver::Impl::analyse(const SpMat& H) {
  freeFactor();
  N = n + m_eq;
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(N));
  for (int j = 0; j < N; ++j) rows[j].push_back(j);
  for (int c = 0; c < n; ++c)
    for (SpMat::InnerIterator it(H, c); it; ++it)
      if (it.row() <= c) rows[c].push_back(static_cast<int>(it.row()));
  const int* in_outer = Ain.outerIndexPtr();
  const int* in_inner = Ain.innerIndexPtr();
  for (int i = 0; i < m_in; ++i)
    for (int a = in_outer[i]; a < in_outer[i + 1]; ++a)
      for (int b = a; b < in_outer[i + 1]; ++b)
        rows[std::max(in_inner[a], in_inner[b])].push_back(std::min(in_inner[a], in_inner[b]));
  for (int i = 0; i < m_eq; ++i)
    for (RowSpMat::InnerIterator it(Aeq, i); it; ++it)
      rows[n + i].push_back(static_cast<int>(it.col()));
  std::size_t nnz = 0;
  for (auto& r : rows) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    nnz += r.size();
  }

  K = cholmod_allocate_sparse(N, N, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL,
                              &cc);
  if (!K) throw std::runtime_error("sparse QP: CHOLMOD could not allocate the KKT matrix");
  int* Kp = static_cast<int*>(K->p);
  int* Ki = static_cast<int*>(K->i);
  double* Kx = static_cast<double*>(K->x);
  Kp[0] = 0;
  for (int j = 0; j < N; ++j) {
    std::copy(rows[j].begin(), rows[j].end(), Ki + Kp[j]);
    Kp[j + 1] = Kp[j] + static_cast<int>(rows[j].size());
  }
  std::fill(Kx, Kx + nnz, 0.0);
  auto slot = [&](int r, int c) {
    return static_cast<int>(std::lower_bound(Ki + Kp[c], Ki + Kp[c + 1], r) - Ki);
  };

  h_slot.clear();
  for (int c = 0; c < n; ++c)
    for (SpMat::InnerIterator it(H, c); it; ++it)
      h_slot.push_back(it.row() <= c ? slot(static_cast<int>(it.row()), c) : -1);
  in_slot.clear();
  for (int i = 0; i < m_in; ++i)
    for (int a = in_outer[i]; a < in_outer[i + 1]; ++a)
      for (int b = a; b < in_outer[i + 1]; ++b)
        in_slot.push_back(
            slot(std::min(in_inner[a], in_inner[b]), std::max(in_inner[a], in_inner[b])));
  eq_slot.clear();
  for (int i = 0; i < m_eq; ++i)
    for (RowSpMat::InnerIterator it(Aeq, i); it; ++it)
      eq_slot.push_back(slot(static_cast<int>(it.col()), n + i));
  diag_slot.resize(N);
  for (int j = 0; j < N; ++j) diag_slot[j] = slot(j, j);

  L = cholmod_analyze(K, &cc);
  if (!L || cc.status < CHOLMOD_OK)
    throw std::runtime_error("sparse QP: CHOLMOD analysis failed (status " +
                             std::to_string(cc.status) + ")");
  ++n_analyses;
  B = cholmod_allocate_dense(N, 1, N, CHOLMOD_REAL, &cc);
  if (!B) throw std::runtime_error("sparse QP: CHOLMOD could not allocate a vector");
  have_pattern = true;
}

// The iteration-independent part of K's values: H's upper triangle and A_eq^T.
void SparseQpSolver::Impl::setValues(const SpMat& H) {
  base.assign(static_cast<std::size_t>(K->nzmax), 0.0);
  int t = 0;
  for (int c = 0; c < n; ++c)
    for (SpMat::InnerIterator it(H, c); it; ++it, ++t)
      if (h_slot[t] >= 0) base[h_slot[t]] += it.value();
  t = 0;
  for (int i = 0; i < m_eq; ++i)
    for (RowSpMat::InnerIterator it(Aeq, i); it; ++it, ++t) base[eq_slot[t]] += it.value();
}

// For a quasi-definite matrix the LDL^T of any symmetric permutation has D > 0 exactly at
// the x positions and D < 0 at the y positions (inertia (n, m_eq)).
bool SparseQpSolver::Impl::inertiaOk() const {
  const int* Lp = static_cast<const int*>(L->p);
  const int* perm = static_cast<const int*>(L->Perm);
  const double* Lx = static_cast<const double*>(L->x);
  for (int k = 0; k < N; ++k) {
    const double d = Lx[Lp[k]];
    if (perm[k] < n ? !(d > 0.0) : !(d < 0.0)) return false;
  }
  return true;
}

// Assembles K = [H + A_in^T W A_in + rho I, A_eq^T; A_eq, -delta I] into the fixed pattern
// and factorises it. If the LDL^T breaks down or has the wrong inertia (rounding with tiny
// pivots, or an H that is not PSD), rho and delta are raised x100 per further attempt;
// the refinement against the unregularised matrix keeps the solution accurate.
bool SparseQpSolver::Impl::factorize(const VectorXd& w, int attempts) {
  rho = set->regularization;
  delta = set->dual_regularization;
  double* Kx = static_cast<double*>(K->x);
  const int* in_outer = Ain.outerIndexPtr();
  const double* in_val = Ain.valuePtr();
  for (int attempt = 0; attempt < attempts; ++attempt) {
    std::copy(base.begin(), base.end(), Kx);
    for (int j = 0; j < n; ++j) Kx[diag_slot[j]] += rho;
    for (int j = n; j < N; ++j) Kx[diag_slot[j]] -= delta;
    int t = 0;
    for (int i = 0; i < m_in; ++i) {
      for (int a = in_outer[i]; a < in_outer[i + 1]; ++a) {
        const double wa = w[i] * in_val[a];
        for (int b = a; b < in_outer[i + 1]; ++b) Kx[in_slot[t++]] += wa * in_val[b];
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const int ok = cholmod_factorize(K, L, &cc);
    factorization_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++n_factorizations;
    if (!ok || cc.status < CHOLMOD_OK)
      throw std::runtime_error("sparse QP: CHOLMOD factorisation failed (status " +
                               std::to_string(cc.status) + ")");
    if (cc.status == CHOLMOD_OK && static_cast<int>(L->minor) == N && inertiaOk()) return true;
    rho = std::max(100.0 * rho, 1e-12);
    delta = std::max(100.0 * delta, 1e-12);
  }
  return false;
}

void SparseQpSolver::Impl::ldlSolve(const VectorXd& rhs, VectorXd& out) {
  std::copy(rhs.data(), rhs.data() + N, static_cast<double*>(B->x));
  if (!cholmod_solve2(CHOLMOD_A, L, B, nullptr, &X, nullptr, &Y, &E, &cc))
    throw std::runtime_error("sparse QP: CHOLMOD solve failed");
  const double* x = static_cast<const double*>(X->x);
  out = Eigen::Map<const VectorXd>(x, N);
}

// out = [H + A_in^T W A_in, A_eq^T; A_eq, 0] u, from K's stored upper triangle.
void SparseQpSolver::Impl::mulUnregularised(const VectorXd& u, VectorXd& out) const {
  const int* Kp = static_cast<const int*>(K->p);
  const int* Ki = static_cast<const int*>(K->i);
  const double* Kx = static_cast<const double*>(K->x);
  out.setZero(N);
  for (int j = 0; j < N; ++j) {
    double acc = 0.0;
    for (int p = Kp[j]; p < Kp[j + 1]; ++p) {
      const int i = Ki[p];
      out[i] += Kx[p] * u[j];
      if (i != j) acc += Kx[p] * u[i];
    }
    out[j] += acc;
  }
  out.head(n) -= rho * u.head(n);
  out.tail(m_eq) += delta * u.tail(m_eq);
}

// Solves the unregularised reduced system with the regularised factorisation plus
// iterative refinement, keeping the iterate with the smallest residual (for the initial
// point; the Newton steps refine on the full equations instead).
void SparseQpSolver::Impl::solveKkt(const VectorXd& rhs, VectorXd& out) {
  ldlSolve(rhs, out);
  if (set->refinement_steps <= 0) return;
  const double rhs_norm = infNorm(rhs);
  mulUnregularised(out, tmp);
  res = rhs - tmp;
  double res_norm = infNorm(res);
  for (int step = 0; step < set->refinement_steps; ++step) {
    // Rounding level of the residual itself: stop there.
    if (res_norm <= 1e-15 * (rhs_norm + infNorm(tmp))) break;
    ldlSolve(res, sol);
    sol += out;
    mulUnregularised(sol, tmp);
    VectorXd new_res = rhs - tmp;
    const double new_norm = infNorm(new_res);
    if (!(new_norm < res_norm)) break;  // no progress: keep the best
    out.swap(sol);
    res.swap(new_res);
    res_norm = new_norm;
  }
}

QpSolution SparseQpSolver::Impl::solve(const SparseQpProblem& p, const SparseQpSettings& s,
                                       const VectorXd* warm_x) {
  p.validate();
  if (warm_x && warm_x->size() != p.g.size())
    throw std::invalid_argument("sparse QP: warm start has the wrong size");
  if (s.max_iterations < 0 || !(s.tolerance > 0.0) || !(s.regularization > 0.0) ||
      !(s.dual_regularization > 0.0) || !(s.step_fraction > 0.0 && s.step_fraction < 1.0) ||
      !(s.infeasibility_tolerance > 0.0))
    throw std::invalid_argument("sparse QP: invalid settings");
  set = &s;
  n = p.numVariables();
  m_eq = static_cast<int>(p.A_eq.rows());
  m_in = static_cast<int>(p.A_in.rows());

  QpSolution out;
  out.x = VectorXd::Zero(n);
  out.lambda_eq = VectorXd::Zero(m_eq);
  out.lambda_in = VectorXd::Zero(m_in);

  SpMat H_store, eq_store, in_store;
  const SpMat& H = compressed(p.H, H_store);
  const SpMat& Aeq_c = compressed(p.A_eq, eq_store);
  const SpMat& Ain_c = compressed(p.A_in, in_store);
  Aeq = Aeq_c;
  Ain = Ain_c;
  if (Aeq.rows() == 0) Aeq.resize(0, n);
  if (Ain.rows() == 0) Ain.resize(0, n);

  // Zero rows: 0 = b_eq and 0 >= b_in must hold by themselves. Zero equality rows are then
  // dropped from the residuals (their multiplier stays 0); the -delta I block keeps the KKT
  // matrix nonsingular without them.
  const double feas_tol = s.tolerance * (1.0 + std::max(infNorm(p.b_eq), infNorm(p.b_in)));
  eq_zero_row = zeroRows(Aeq);
  for (int i = 0; i < m_eq; ++i)
    if (eq_zero_row[i] && std::abs(p.b_eq[i]) > feas_tol) {
      out.status = QpStatus::Infeasible;
      return out;
    }
  {
    const std::vector<char> in_zero = zeroRows(Ain);
    for (int i = 0; i < m_in; ++i)
      if (in_zero[i] && p.b_in[i] > feas_tol) {
        out.status = QpStatus::Infeasible;
        return out;
      }
  }
  if (n == 0) {  // nothing to optimise, the zero-row checks above decided feasibility
    out.status = QpStatus::Solved;
    return out;
  }
  auto maskEq = [&](VectorXd& v) {
    for (int i = 0; i < m_eq; ++i)
      if (eq_zero_row[i]) v[i] = 0.0;
  };

  if (!have_pattern || !pat_H.matches(H) || !pat_eq.matches(Aeq_c) || !pat_in.matches(Ain_c) ||
      N != n + m_eq) {
    analyse(H);
    pat_H = Pattern::of(H);
    pat_eq = Pattern::of(Aeq_c);
    pat_in = Pattern::of(Ain_c);
  }
  setValues(H);

  const SpMat AeqT = Aeq.transpose();  // for A_eq^T y (column access of the transpose)
  VectorXd b_eq = p.b_eq;
  maskEq(b_eq);
  const VectorXd& g = p.g;
  // Bound relaxation (as Ipopt's bound_relax_factor): A_in x >= b_in - eps (1 + |b_in|).
  // Constraints that are tight at every feasible point (friction cones of a leg whose force
  // is fixed to zero by equalities) have no interior otherwise: their slacks go to zero with
  // the primal residual while z stays O(1), and z / s overflows the factorisation.
  const double relax = s.bound_relaxation;
  const VectorXd b_in = p.b_in - relax * (VectorXd::Ones(m_in) + p.b_in.cwiseAbs());

  // ---- Convexity check: with W = 0 the matrix is [H + rho I, A_eq^T; A_eq, -delta I],
  // quasi-definite when H is PSD. Wrong inertia even with rho raised to 1e-6 (factorize())
  // means H has clearly negative curvature (on the null space of A_eq at least).
  VectorXd w = VectorXd::Zero(m_in);
  if (!factorize(w)) {
    out.status = QpStatus::NotConvex;
    return out;
  }

  // ---- Initial point (after CVXOPT's coneqp): with W = I solve
  //   min 1/2 x^T H x + g^T x + 1/2 |A_in x - b_in|^2  s.t.  A_eq x = b_eq,
  // then s = A_in x - b_in and z = -s (the multipliers of that problem), pushed to >= 1.
  VectorXd x(n), y(m_eq), s_(m_in), z(m_in);
  VectorXd rhs(N), step(N);
  w.setOnes();
  if (!factorize(w)) {
    out.status = QpStatus::NotConvex;
    return out;
  }
  rhs.head(n) = -g + Ain.transpose() * b_in;
  rhs.tail(m_eq) = b_eq;
  solveKkt(rhs, step);
  x = step.head(n);
  y = -step.tail(m_eq);
  maskEq(y);
  if (warm_x) x = *warm_x;
  if (m_in) {
    s_ = Ain * x - b_in;
    z = -s_;
    // Each slack and multiplier at least 1 (violated constraints: |s_i|), which keeps
    // a warm start on the boundary (s_i ~ 0) from blocking the first steps.
    s_ = s_.cwiseAbs().cwiseMax(1.0);
    z = z.cwiseAbs().cwiseMax(1.0);
  }

  // Scale of the data for the relative tests.
  const double b_scale = std::max(infNorm(b_eq), infNorm(b_in));
  const double g_scale = infNorm(g);
  const double eps_inf = s.infeasibility_tolerance;

  VectorXd r_d(n), r_e(m_eq), r_i(m_in), r_sz(m_in);
  VectorXd dx(n), dy(m_eq), ds(m_in), dz(m_in), dx_last = VectorXd::Zero(n);
  // One solve of the Newton equations with right-hand sides (rd, re, ri, rsz) through the
  // reduced system: a single LDL^T solve and the back-substitution for ds, dz.
  VectorXd t_in(m_in);
  auto reducedSolve = [&](const VectorXd& rd, const VectorXd& re, const VectorXd& ri,
                          const VectorXd& rsz, VectorXd& ox, VectorXd& oy, VectorXd& os,
                          VectorXd& oz) {
    if (m_in) t_in = rsz.cwiseQuotient(s_) + w.cwiseProduct(ri);
    rhs.head(n) = -rd - Ain.transpose() * t_in;
    rhs.tail(m_eq) = -re;
    ldlSolve(rhs, step);
    ox = step.head(n);
    oy = -step.tail(m_eq);
    maskEq(oy);
    os = Ain * ox + ri;
    oz = -(rsz + z.cwiseProduct(os)).cwiseQuotient(s_);
  };
  // Residuals of the full Newton equations (right-hand side minus left-hand side) and their
  // size relative to the problem's scales.
  double sc_p = 1.0, sc_d = 1.0, sc_c = 1.0;
  VectorXd e1(n), e2(m_eq), e3(m_in), e4(m_in);
  auto fullResidual = [&](const VectorXd& rsz, const VectorXd& ox, const VectorXd& oy,
                          const VectorXd& os, const VectorXd& oz) {
    e1 = -r_d - (H * ox - AeqT * oy - Ain.transpose() * oz);
    e2 = -r_e - Aeq * ox;
    maskEq(e2);
    e3 = -r_i - (Ain * ox - os);
    e4 = -rsz - (z.cwiseProduct(os) + s_.cwiseProduct(oz));
    return std::max(
        {infNorm(e1) / sc_d, std::max(infNorm(e2), infNorm(e3)) / sc_p, infNorm(e4) / sc_c});
  };
  // Newton step for the complementarity right-hand side rsz. Iterative refinement runs on
  // the full, unregularised equations: their residuals involve H, A, s and z but not
  // z / s, so they stay accurate when some z_i / s_i are huge, where refining the reduced
  // system would be limited by the rounding in H + A_in^T W A_in. This also removes the
  // effect of rho and delta.
  VectorXd qx(n), qy(m_eq), qs(m_in), qz(m_in);
  auto newtonStep = [&](const VectorXd& rsz) {
    reducedSolve(r_d, r_e, r_i, rsz, dx, dy, ds, dz);
    double res = fullResidual(rsz, dx, dy, ds, dz);
    for (int k = 0; k < s.refinement_steps && res > 1e-3 * s.tolerance; ++k) {
      reducedSolve(-e1, -e2, -e3, -e4, qx, qy, qs, qz);
      qx += dx;
      qy += dy;
      qs += ds;
      qz += dz;
      const VectorXd f1 = e1, f2 = e2, f3 = e3, f4 = e4;
      const double new_res = fullResidual(rsz, qx, qy, qs, qz);
      if (!(new_res < res)) {  // no progress: keep the previous solution
        e1 = f1, e2 = f2, e3 = f3, e4 = f4;
        break;
      }
      dx.swap(qx);
      dy.swap(qy);
      ds.swap(qs);
      dz.swap(qz);
      res = new_res;
    }
  };
  // Largest alpha in (0, 1] with v + alpha dv >= 0 (for s and z together).
  auto maxStep = [&]() {
    double a = 1.0;
    for (int i = 0; i < m_in; ++i) {
      if (ds[i] < 0.0) a = std::min(a, -s_[i] / ds[i]);
      if (dz[i] < 0.0) a = std::min(a, -z[i] / dz[i]);
    }
    return a;
  };

  // The last iterate that met the residual tolerances (see `converged` below).
  struct Iterate {
    VectorXd x, y, s, z;
  } best;
  bool have_best = false;
  auto finish = [&](QpStatus status, int iterations) {
    if (status != QpStatus::Solved || !have_best) {
      out.x = x;
      out.lambda_eq = y;
      out.lambda_in = z;
    } else {
      out.x = best.x;
      out.lambda_eq = best.y;
      out.lambda_in = best.z;
    }
    out.status = status;
    out.iterations = iterations;
    out.objective = 0.5 * out.x.dot(H * out.x) + g.dot(out.x);
  };

  // Infeasibility certificates at the relative tolerance eps, on the current iterate.
  auto certified = [&](double eps) {
    // Primal (Farkas): A_eq^T y + A_in^T z ~ 0 with z >= 0 and b_eq^T y + b_in^T z > 0. For
    // a feasible x_f, b^T (y, z) <= |x_f|_1 |A^T (y, z)|_inf, so this cannot hold on
    // feasible problems with |x_f|_1 < 1 / eps. On infeasible ones z diverges along the
    // certificate.
    const double c = b_eq.dot(y) + b_in.dot(z);
    if (c > 0.0 && infNorm(AeqT * y + Ain.transpose() * z) <= eps * c) return true;
    // Dual (unbounded below): a direction d with H d ~ 0, A_eq d ~ 0, A_in d >= ~0 and
    // g^T d < 0, tried on the last step and on the iterate (both align with d when x
    // diverges). Cannot hold on problems with a KKT point of |x|_1 + |y|_1 + |z|_1 < 1 / eps.
    for (const VectorXd* d : {&dx_last, &x}) {
      const double gd = g.dot(*d);
      if (!(gd < 0.0)) continue;
      const double lim = -eps * gd;
      VectorXd Aeq_d = Aeq * *d;
      maskEq(Aeq_d);
      if (infNorm(H * *d) <= lim && infNorm(Aeq_d) <= lim &&
          (m_in == 0 || (Ain * *d).minCoeff() >= -lim))
        return true;
    }
    return false;
  };
  // Ends the solve short of `decided`: Solved with the last converged iterate if there is
  // one; else Infeasible if a certificate holds at the looser tolerance sqrt(eps_inf)
  // (diverging iterates break the factorisation before they reach eps_inf); else
  // MaxIterations.
  auto stopEarly = [&](int it) {
    if (have_best)
      finish(QpStatus::Solved, it);
    else if (certified(std::sqrt(eps_inf)))
      finish(QpStatus::Infeasible, it);
    else
      finish(QpStatus::MaxIterations, it);
    return out;
  };

  for (int it = 0;; ++it) {
    // ---- Residuals and termination.
    const VectorXd Hx = H * x;
    const VectorXd Aeq_x = Aeq * x, Ain_x = Ain * x;
    const VectorXd AeqT_y = AeqT * y, AinT_z = Ain.transpose() * z;
    r_d = Hx + g - AeqT_y - AinT_z;
    r_e = Aeq_x - b_eq;
    maskEq(r_e);
    r_i = Ain_x - s_ - b_in;
    const double objective = 0.5 * x.dot(Hx) + g.dot(x);
    const double mu = m_in ? s_.dot(z) / m_in : 0.0;
    const double comp = m_in ? s_.cwiseProduct(z).maxCoeff() : 0.0;
    const double prim_scale =
        1.0 + std::max({b_scale, infNorm(Aeq_x), infNorm(Ain_x), infNorm(s_)});
    const double dual_scale =
        1.0 + std::max({g_scale, infNorm(Hx), infNorm(AeqT_y), infNorm(AinT_z)});
    sc_p = prim_scale;
    sc_d = dual_scale;
    sc_c = 1.0 + std::abs(objective);
    // Converged: residuals and the largest complementarity product within tolerance...
    const bool converged = std::max(infNorm(r_e), infNorm(r_i)) <= s.tolerance * prim_scale &&
                           infNorm(r_d) <= s.tolerance * dual_scale &&
                           comp <= s.tolerance * (1.0 + std::abs(objective));
    // ...and every pair (s_i, z_i) decided: min(s_i, z_i) <= tol (1 + max(s_i, z_i)). The
    // product test alone leaves a weakly active constraint (small z_i) with a slack up to
    // tol |f| / z_i, i.e. x off by up to ~1e-6; deciding costs a few more iterations.
    bool decided = true;
    for (int i = 0; i < m_in && decided; ++i)
      decided = std::min(s_[i], z[i]) <= s.tolerance * (1.0 + std::max(s_[i], z[i]));
    if (converged && decided) {
      finish(QpStatus::Solved, it);
      return out;
    }
    if (converged) {
      best = {x, y, s_, z};
      have_best = true;
    } else if (have_best) {
      // The extra iterations made things worse (rounding with huge z_i / s_i): the
      // numerical limit is reached, keep the converged iterate.
      finish(QpStatus::Solved, it);
      return out;
    }

    if (certified(eps_inf)) {
      finish(QpStatus::Infeasible, it);
      return out;
    }
    if (it >= s.max_iterations) return stopEarly(it);

    // ---- One Mehrotra predictor-corrector iteration.
    if (m_in) w = z.cwiseQuotient(s_);
    // Zero or wrong-sign pivots even with raised regularisation: with huge z_i / s_i the
    // pivots cancel in rounding. Once converged, the first such factorisation ends the solve.
    if (!factorize(w, have_best ? 1 : 3)) return stopEarly(it);
    double alpha = 1.0;
    if (m_in) {
      // Predictor (affine scaling, sigma = 0).
      r_sz = s_.cwiseProduct(z);
      newtonStep(r_sz);
      const double alpha_aff = maxStep();
      const double mu_aff = (s_ + alpha_aff * ds).dot(z + alpha_aff * dz) / m_in;
      const double sigma = std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), 3);
      // Corrector: centring sigma mu plus the second-order term ds_aff .* dz_aff.
      r_sz += ds.cwiseProduct(dz);
      r_sz.array() -= sigma * mu;
      newtonStep(r_sz);
      alpha = std::min(1.0, s.step_fraction * maxStep());
    } else {
      newtonStep(r_sz);  // equality-constrained QP: one Newton step solves it
    }
    // Stop when the step is unusable (non-finite) or, once converged, when x no longer
    // moves (the pairs left undecided are degenerate: s_i, z_i -> 0 together).
    const bool step_finite = std::isfinite(alpha) && dx.allFinite() && dy.allFinite() &&
                             ds.allFinite() && dz.allFinite();
    if (!step_finite ||
        (converged && alpha * infNorm(dx) <= 1e-2 * s.tolerance * (1.0 + infNorm(x))))
      return stopEarly(it);
    x += alpha * dx;
    y += alpha * dy;
    if (m_in) {
      s_ += alpha * ds;
      z += alpha * dz;
    }
    dx_last = dx;
  }
}

SparseQpSolver::SparseQpSolver() : impl_(std::make_unique<Impl>()) {}
SparseQpSolver::~SparseQpSolver() = default;
SparseQpSolver::SparseQpSolver(SparseQpSolver&&) noexcept = default;
SparseQpSolver& SparseQpSolver::operator=(SparseQpSolver&&) noexcept = default;

QpSolution SparseQpSolver::solve(const SparseQpProblem& p, const SparseQpSettings& s,
                                 const Eigen::VectorXd* warm_x) {
  return impl_->solve(p, s, warm_x);
}

int SparseQpSolver::analyses() const { return impl_->n_analyses; }
int SparseQpSolver::factorizations() const { return impl_->n_factorizations; }
double SparseQpSolver::factorizationSeconds() const { return impl_->factorization_seconds; }

}  // namespace trotlab
