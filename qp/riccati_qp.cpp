#include "qp/riccati_qp.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

namespace trotlab {

namespace {

// Stage-sized blocks: dynamic, or bounded (stack storage, no heap, the sizes of an MPC's
// stages: nx <= 12, nu <= 12, nc <= 24) where every stage fits.
struct DynamicSizes {
  using VecX = Eigen::VectorXd;
  using VecU = Eigen::VectorXd;
  using VecC = Eigen::VectorXd;
  using MatXX = Eigen::MatrixXd;
  using MatXU = Eigen::MatrixXd;
  using MatUX = Eigen::MatrixXd;
  using MatUU = Eigen::MatrixXd;
  using MatCX = Eigen::MatrixXd;
  using MatCU = Eigen::MatrixXd;
  using MatMM = Eigen::MatrixXd;
  using MatXM = Eigen::MatrixXd;
};
template <int NX, int NU, int NC>
struct BoundedSizes {
  static constexpr int kNx = NX, kNu = NU, kNc = NC;
  template <int R, int C>
  using M = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, R, C>;
  template <int R>
  using V = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, R, 1>;
  using VecX = V<NX>;
  using VecU = V<NU>;
  using VecC = V<NC>;
  using MatXX = M<NX, NX>;
  using MatXU = M<NX, NU>;
  using MatUX = M<NU, NX>;
  using MatUU = M<NU, NU>;
  using MatCX = M<NC, NX>;
  using MatCU = M<NC, NU>;
  using MatMM = M<NU + NX, NU + NX>;
  using MatXM = M<NX, NU + NX>;
};
using MpcSizes = BoundedSizes<12, 12, 24>;

/// The rows of a stage's constraint matrix C or D, compressed (the nonzeros of row i are
/// entries start[i] .. start[i + 1] - 1): an MPC's constraint rows touch a few variables
/// each (a friction pyramid row: one foot's three forces), so the products with them and
/// the Gauss-Newton terms C^T W C, D^T W C, D^T W D cost their nonzeros, not nc x n.
struct SparseRows {
  std::vector<int> start, index;
  std::vector<double> value;
  template <class M>
  void assign(const M& m, int rows) {
    start.assign(1, 0);
    index.clear();
    value.clear();
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < m.cols() && m.rows() == rows; ++j) {
        if (m(i, j) != 0.0) {
          index.push_back(j);
          value.push_back(m(i, j));
        }
      }
      start.push_back(static_cast<int>(index.size()));
    }
  }
  /// out += scale M x.
  template <class VX, class VO>
  void addProduct(const VX& x, VO& out, double scale = 1.0) const {
    for (std::size_t i = 0; i + 1 < start.size(); ++i) {
      double sum = 0.0;
      for (int e = start[i]; e < start[i + 1]; ++e) sum += value[e] * x[index[e]];
      out[i] += scale * sum;
    }
  }
  /// out += scale M^T y.
  template <class VY, class VO>
  void addTransposeProduct(const VY& y, VO& out, double scale = 1.0) const {
    for (std::size_t i = 0; i + 1 < start.size(); ++i) {
      const double yi = scale * y[i];
      for (int e = start[i]; e < start[i + 1]; ++e) out[index[e]] += value[e] * yi;
    }
  }
};

/// The dynamics matrix A_k, dense, or by columns where it is sparse (an MPC's discretised
/// model is the identity plus a few integrator blocks): the products with it then cost its
/// nonzeros.
struct DynamicsMatrix {
  const Eigen::MatrixXd* dense = nullptr;
  bool sparse = false;
  std::vector<int> start, row;  // column j: entries start[j] .. start[j + 1] - 1
  std::vector<double> value;
  void assign(const Eigen::MatrixXd& A) {
    dense = &A;
    start.assign(1, 0);
    row.clear();
    value.clear();
    for (Eigen::Index j = 0; j < A.cols(); ++j) {
      for (Eigen::Index i = 0; i < A.rows(); ++i) {
        if (A(i, j) != 0.0) {
          row.push_back(static_cast<int>(i));
          value.push_back(A(i, j));
        }
      }
      start.push_back(static_cast<int>(row.size()));
    }
    sparse = static_cast<double>(value.size()) <= 0.4 * static_cast<double>(A.size());
  }
  /// out = A x + c.
  template <class VX, class VC, class VO>
  void product(const VX& x, const VC& c, VO& out) const {
    if (!sparse) {
      out = *dense * x + c;
      return;
    }
    out = c;
    for (std::size_t j = 0; j + 1 < start.size(); ++j) {
      const double xj = x[j];
      for (int e = start[j]; e < start[j + 1]; ++e) out[row[e]] += value[e] * xj;
    }
  }
  /// out += A^T y.
  template <class VY, class VO>
  void addTransposeProduct(const VY& y, VO& out) const {
    if (!sparse) {
      out.noalias() += dense->transpose() * y;
      return;
    }
    for (std::size_t j = 0; j + 1 < start.size(); ++j) {
      double sum = 0.0;
      for (int e = start[j]; e < start[j + 1]; ++e) sum += value[e] * y[row[e]];
      out[j] += sum;
    }
  }
  /// out = L^T A for a lower triangular L (its strict upper part is not read).
  template <class ML, class MO>
  void leftTriangularProduct(const ML& L, MO&& out) const {
    if (!sparse) {
      out.noalias() = L.transpose().template triangularView<Eigen::Upper>() * *dense;
      return;
    }
    out.setZero();
    for (std::size_t j = 0; j + 1 < start.size(); ++j) {
      for (int e = start[j]; e < start[j + 1]; ++e) {
        const int i = row[e];
        const double v = value[e];
        for (int r = 0; r <= i; ++r) out(r, j) += v * L(i, r);  // (L^T)(r, i) = L(i, r)
      }
    }
  }
};

/// out += Ma^T diag(w) Mb, for rows of the same constraints.
template <class VW, class MO>
void addWeightedProduct(const SparseRows& Ma, const VW& w, const SparseRows& Mb, MO& out) {
  for (std::size_t i = 0; i + 1 < Ma.start.size(); ++i) {
    for (int a = Ma.start[i]; a < Ma.start[i + 1]; ++a) {
      const double wa = w[i] * Ma.value[a];
      for (int b = Mb.start[i]; b < Mb.start[i + 1]; ++b) {
        out(Ma.index[a], Mb.index[b]) += wa * Mb.value[b];
      }
    }
  }
}

/// One stage's data (referenced), iterate, residuals and factorisation (kept between solves).
template <class T>
struct Work {
  using VecX = typename T::VecX;
  using VecU = typename T::VecU;
  using VecC = typename T::VecC;
  int nx = 0, nu = 0, nc = 0, nx1 = 0;  // nx1 = nx of the next stage (0 at k = N)
  const QpStage* data = nullptr;        // the stage's data (the problem outlives the solve)
  const Eigen::MatrixXd& A() const { return data->A; }
  const Eigen::MatrixXd& B() const { return data->B; }
  const Eigen::MatrixXd& Q() const { return data->Q; }
  const Eigen::MatrixXd& S() const { return data->S; }
  const Eigen::MatrixXd& R() const { return data->R; }
  const Eigen::VectorXd& c() const { return data->c; }
  const Eigen::VectorXd& q() const { return data->q; }
  const Eigen::VectorXd& r() const { return data->r; }
  const Eigen::VectorXd& d() const { return data->d; }
  SparseRows C, D;                      // the constraint rows (C x + D u >= d), compressed
  DynamicsMatrix Ad;                    // A, for its products
  VecX x, lam;                          // lam: multiplier of x_{k+1} = A x + B u + c
  VecU u;
  VecC s, z;
  VecX rd, rx;                          // dynamics, stationarity in x
  VecU ru;                              // stationarity in u
  VecC rI, w;                           // inequalities, z / s
  typename T::MatMM M;                  // the stage matrix, factorised in place
  VecC e;                               // scratch
  VecX p, qt, Pc;                       // linear terms of one right-hand side
  VecU kff, rt, h;
  VecX dx, dl, dx0, dl0;
  VecU du, du0;
  VecC ds, dz, ds0, dz0;
  VecU bu;                              // right-hand sides of the Newton equations
  VecX bx, bd;
  VecC bI, bc;
  VecC ds_aff, dz_aff;
  VecC Cx_Du;                           // C x + D u
  VecC rc;                              // complementarity right-hand side (s z + ...)
  struct Iterate {
    VecX x, lam;
    VecU u;
    VecC s, z;
  } saved;                              // the last iterate that met the residual tests
  // Blocks of the factorised stage matrix [L11 0; L21 L22] (lower triangles): the factor
  // of F_k (nu x nu), L21 (nx x nu; k > 0) and the factor of P_k (nx x nx; k > 0).
  auto factorF() const { return M.topLeftCorner(nu, nu); }
  auto factorG() const { return M.bottomLeftCorner(nx, nu); }
  auto factorP() const { return M.bottomRightCorner(nx, nx); }
};

template <class V>
double normInf(const V& v) {
  return v.size() ? v.cwiseAbs().maxCoeff() : 0.0;
}

/// C x (C may be empty: zero) and D u likewise, added.
template <class W, class VX, class VU, class VC>
void addProducts(const W& st, const VX& x, const VU& u, VC& out) {
  out.setZero(st.nc);
  if (x.size()) st.C.addProduct(x, out);
  if (u.size()) st.D.addProduct(u, out);
}

template <class T>
StageQpSolution solveStages(const StageQp& p, const RiccatiQpSettings& set,
                            const StageQpSolution* warm, std::vector<Work<T>>& W);

}  // namespace

struct RiccatiQpSolver::Impl {
  std::vector<Work<MpcSizes>> bounded;
  std::vector<Work<DynamicSizes>> dynamic;
};

RiccatiQpSolver::RiccatiQpSolver() : impl_(std::make_unique<Impl>()) {}
RiccatiQpSolver::~RiccatiQpSolver() = default;
RiccatiQpSolver::RiccatiQpSolver(RiccatiQpSolver&&) noexcept = default;
RiccatiQpSolver& RiccatiQpSolver::operator=(RiccatiQpSolver&&) noexcept = default;

StageQpSolution RiccatiQpSolver::solve(const StageQp& p, const RiccatiQpSettings& set,
                                       const StageQpSolution* warm) {
  p.validate();
  bool fits = p.x0.size() <= MpcSizes::kNx;
  for (const QpStage& st : p.stages) {
    fits = fits && st.nx() <= MpcSizes::kNx && st.nu() <= MpcSizes::kNu &&
           st.nc() <= MpcSizes::kNc;
  }
  return fits ? solveStages(p, set, warm, impl_->bounded)
              : solveStages(p, set, warm, impl_->dynamic);
}

namespace {

template <class T>
StageQpSolution solveStages(const StageQp& p, const RiccatiQpSettings& set,
                            const StageQpSolution* warm, std::vector<Work<T>>& W) {
  using VecX = typename T::VecX;
  using VecU = typename T::VecU;
  using VecC = typename T::VecC;
  const int N = p.horizon();
  W.resize(N + 1);
  int m = 0;  // inequalities in all
  for (int k = 0; k <= N; ++k) {
    Work<T>& a = W[k];
    const QpStage& st = p.stages[k];
    a.nx = k == 0 ? static_cast<int>(p.x0.size()) : st.nx();
    a.nu = st.nu();
    a.nc = st.nc();
    a.nx1 = k < N ? p.stages[k + 1].nx() : 0;
    m += a.nc;
    a.data = &st;
    a.C.assign(st.C, a.nc);
    a.D.assign(st.D, a.nc);
    a.Ad.assign(st.A);
  }

  // Scales of the data, for the relative stopping tests.
  double scale_p = normInf(p.x0), scale_d = 0.0;
  for (const QpStage& st : p.stages) {
    scale_p = std::max({scale_p, normInf(st.c), normInf(st.d)});
    scale_d = std::max({scale_d, normInf(st.q), normInf(st.r)});
  }

  // Initial point: the guess (or zero inputs), states by the dynamics, slacks and
  // multipliers in the interior.
  for (int k = 0; k <= N; ++k) {
    Work<T>& a = W[k];
    const bool use_warm = warm && static_cast<int>(warm->u.size()) == N &&
                          static_cast<int>(warm->x.size()) == N + 1 &&
                          (k == N || warm->u[k].size() == a.nu);
    if (k < N && use_warm) a.u = warm->u[k];
    else a.u = VecU::Zero(a.nu);
  }
  W[0].x = p.x0;
  for (int k = 0; k < N; ++k) {
    const Work<T>& st = W[k];
    W[k + 1].x = st.A() * W[k].x + st.c();
    if (W[k].nu) W[k + 1].x.noalias() += st.B() * W[k].u;
  }
  for (int k = 0; k <= N; ++k) {
    Work<T>& a = W[k];
    addProducts(W[k], a.x, a.u, a.Cx_Du);
    a.s = (a.Cx_Du - a.d()).cwiseMax(1.0);
    a.z = VecC::Ones(a.nc);
    a.lam = VecX::Zero(a.nx1);
  }

  StageQpSolution sol;
  sol.status = QpStatus::MaxIterations;
  auto finish = [&](QpStatus status, int iterations) {
    sol.status = status;
    sol.iterations = iterations;
    sol.x.resize(N + 1);
    sol.u.resize(N);
    sol.lambda.resize(N);
    sol.z.resize(N + 1);
    for (int k = 0; k <= N; ++k) {
      sol.x[k] = W[k].x;
      if (k < N) {
        sol.u[k] = W[k].u;
        sol.lambda[k] = W[k].lam;
      }
      sol.z[k] = W[k].z;
    }
    sol.objective = calcStageObjective(p, sol.x, sol.u);
    return sol;
  };

  // Residuals of the current iterate; returns the max-norms (primal, dual) and mu.
  // Also the objective, from the gradients' cost parts g_u = R u + S x + r and
  // g_x = Q x + S^T u + q: 1/2 (u^T g_u + x^T g_x + r^T u + q^T x) per stage (at k = 0, x_0 is
  // data: 1/2 (u^T g_u + r^T u + u^T S x_0)).
  auto residuals = [&](double& primal, double& dual, double& mu, double& max_sz,
                       double& objective) {
    primal = dual = objective = 0.0;
    double sz = 0.0;
    max_sz = 0.0;
    for (int k = 0; k <= N; ++k) {
      Work<T>& a = W[k];
      const Work<T>& st = W[k];
      if (k < N) {
        st.Ad.product(a.x, st.c(), a.rd);
        a.rd -= W[k + 1].x;
        if (a.nu) a.rd.noalias() += st.B() * a.u;
        primal = std::max(primal, normInf(a.rd));
      } else {
        a.rd.resize(0);  // (none: a workspace kept from a longer horizon must not show one)
      }
      addProducts(st, a.x, a.u, a.Cx_Du);
      a.rI = a.Cx_Du - st.d() - a.s;
      primal = std::max(primal, normInf(a.rI));
      if (a.nu) {
        a.ru = st.R() * a.u + st.r();
        if (st.S().size()) a.ru.noalias() += st.S() * a.x;
        objective += 0.5 * (a.u.dot(a.ru) + st.r().dot(a.u));
        if (k == 0 && st.S().size()) objective += 0.5 * a.u.dot(st.S() * a.x);
        if (k < N) a.ru.noalias() += st.B().transpose() * a.lam;
        st.D.addTransposeProduct(a.z, a.ru, -1.0);
        dual = std::max(dual, normInf(a.ru));
      } else {
        a.ru.resize(0);
      }
      if (k > 0) {
        a.rx = st.Q() * a.x + st.q();
        if (a.nu && st.S().size()) a.rx.noalias() += st.S().transpose() * a.u;
        objective += 0.5 * (a.x.dot(a.rx) + st.q().dot(a.x));
        a.rx -= W[k - 1].lam;
        if (k < N) st.Ad.addTransposeProduct(a.lam, a.rx);
        st.C.addTransposeProduct(a.z, a.rx, -1.0);
        dual = std::max(dual, normInf(a.rx));
      } else {
        a.rx.resize(0);  // x_0 is data
      }
      if (a.nc) {
        sz += a.s.dot(a.z);
        max_sz = std::max(max_sz, a.s.cwiseProduct(a.z).maxCoeff());
      }
    }
    mu = m ? sz / m : 0.0;
  };

  // Farkas: lambda, z certify that no point satisfies the constraints.
  auto infeasible = [&](double eps) {
    double v = 0.0, by = 0.0, scale = 0.0;
    for (int k = 0; k <= N; ++k) {
      const Work<T>& a = W[k];
      const Work<T>& st = W[k];
      if (a.nu) {
        VecU g = VecU::Zero(a.nu);
        if (k < N) g.noalias() -= st.B().transpose() * a.lam;
        st.D.addTransposeProduct(a.z, g);
        v = std::max(v, normInf(g));
      }
      if (k > 0) {
        VecX g = W[k - 1].lam;
        if (k < N) g.noalias() -= st.A().transpose() * a.lam;
        st.C.addTransposeProduct(a.z, g);
        v = std::max(v, normInf(g));
      }
      if (k < N) {
        by += st.c().dot(a.lam);
        if (k == 0) by += (st.A() * p.x0).dot(a.lam);
        scale = std::max(scale, normInf(a.lam));
      }
      if (a.nc) {
        VecC d = st.d();
        if (k == 0) st.C.addProduct(p.x0, d, -1.0);
        by += d.dot(a.z);
        scale = std::max(scale, normInf(a.z));
      }
    }
    return scale > 0.0 && by > 0.0 && v <= eps * by;
  };

  // The Riccati factorisation at W = z / s; false if some F_k is not positive definite.
  //
  // Square-root form: with P_{k+1} = L L^T, the stage matrix
  //   M_k = [R~ S~; S~^T Q~] + [L^T B, L^T A]^T [L^T B, L^T A],
  //   R~ = R + D^T W D,  S~ = S + D^T W C,  Q~ = Q + C^T W C,
  // is factorised once, in place, M_k = [L11 0; L21 L22] [L11 0; L21 L22]^T: L11 L11^T = F_k,
  // K_k = -L11^{-T} L21^T (never formed: the solves apply it through L11 and L21) and
  // L22 L22^T = P_k. P stays positive semidefinite by construction (the plain update
  // subtracts and loses definiteness to rounding once z / s is large). A tiny diagonal shift
  // keeps the factorisation defined where P_k is singular (unweighted states).
  double w_max = 0.0;  // the largest z_i / s_i of the last factorisation
  // M_k of stage k, lower triangle (all the Cholesky factorisation reads); nx = 0 at k = 0
  // (P_0 is not needed).
  typename T::MatXM LBA;  // [L^T B, L^T A] of the stage being formed (scratch)
  auto formStageMatrix = [&](int k) {
    Work<T>& a = W[k];
    const int nu = a.nu, nx = k > 0 ? a.nx : 0;
    auto& M = a.M;
    M.resize(nu + nx, nu + nx);
    if (nu) M.topLeftCorner(nu, nu) = a.R();
    if (nx) M.bottomRightCorner(nx, nx) = a.Q();
    if (nu && nx) {
      if (a.S().size()) M.bottomLeftCorner(nx, nu) = a.S().transpose();
      else M.bottomLeftCorner(nx, nu).setZero();
    }
    if (a.nc) {
      if (nu) {
        auto Mu = M.topLeftCorner(nu, nu);
        addWeightedProduct(a.D, a.w, a.D, Mu);
      }
      if (nx) {
        auto Mx = M.bottomRightCorner(nx, nx);
        addWeightedProduct(a.C, a.w, a.C, Mx);
        if (nu) {
          auto Mxu = M.bottomLeftCorner(nx, nu);
          addWeightedProduct(a.C, a.w, a.D, Mxu);
        }
      }
    }
    if (k < N) {
      // + [L^T B, L^T A]^T [L^T B, L^T A]: L^T is upper triangular (half the products), and
      // only the lower triangle is formed (a rank update).
      const auto L1 = W[k + 1].factorP();
      LBA.resize(a.nx1, nu + nx);
      if (nu) LBA.leftCols(nu).noalias() = L1.transpose().template triangularView<Eigen::Upper>() * a.B();
      if (nx) a.Ad.leftTriangularProduct(L1, LBA.rightCols(nx));
      M.template selfadjointView<Eigen::Lower>().rankUpdate(LBA.transpose());
    }
  };
  auto factorize = [&]() {
    w_max = 0.0;
    for (Work<T>& a : W) {
      a.w = a.z.cwiseQuotient(a.s);
      if (a.nc) w_max = std::max(w_max, a.w.maxCoeff());
    }
    for (int k = N; k >= 0; --k) {
      Work<T>& a = W[k];
      formStageMatrix(k);
      a.M.diagonal().array() += set.regularization;
      if (Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>(a.M).info() == Eigen::Success) continue;
      // Rounding (z / s beyond ~1e12 near the solution): shifted relative to the diagonal.
      bool ok = false;
      for (double rel : {1e-14, 1e-11}) {
        formStageMatrix(k);
        const double scale = a.M.diagonal().cwiseAbs().maxCoeff();
        a.M.diagonal().array() += set.regularization + rel * scale;
        if ((ok = Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>(a.M).info() == Eigen::Success)) break;
      }
      if (!ok) return false;
    }
    return true;
  };

  // The Newton equations for right-hand sides b (per stage bu, bx, bd, bI, bc):
  //   R du + S dx + B^T dl_k - D^T dz + bu = 0,
  //   Q dx + S^T du + A^T dl_k - dl_{k-1} - C^T dz + bx = 0,
  //   A dx + B du + bd - dx_{k+1} = 0,   C dx + D du - ds + bI = 0,   Z ds + S dz + bc = 0,
  // solved through the Riccati factorisation; writes dx, du, dl, ds, dz.
  auto solveNewton = [&]() {
    for (int k = 0; k <= N; ++k) {
      Work<T>& a = W[k];
      VecC& e = a.e;  // S^{-1} bc + W bI
      if (a.nc) e = a.bc.cwiseQuotient(a.s) + a.w.cwiseProduct(a.bI);
      if (a.nu) {
        a.rt = a.bu;
        if (a.nc) a.D.addTransposeProduct(e, a.rt);
      }
      if (k > 0) {
        a.qt = a.bx;
        if (a.nc) a.C.addTransposeProduct(e, a.qt);
      }
    }
    // Backward: h_k = r~_k + B^T (P_{k+1} c_k + p_{k+1}), y_k = L11^{-1} h_k (k_k = -F^{-1} h_k
    // = -L11^{-T} y_k), p_k = q~_k + A^T (P_{k+1} c_k + p_{k+1}) - L21 y_k (K_k^T h_k = -L21 y_k).
    W[N].p = W[N].qt;
    for (int k = N - 1; k >= 0; --k) {
      Work<T>& a = W[k];
      const auto L1 = W[k + 1].factorP();
      a.Pc = L1.template triangularView<Eigen::Lower>() *
             (L1.transpose().template triangularView<Eigen::Upper>() * a.bd);
      a.Pc += W[k + 1].p;
      if (a.nu) {
        a.h = a.rt;
        a.h.noalias() += a.B().transpose() * a.Pc;
        a.kff = a.factorF().template triangularView<Eigen::Lower>().solve(a.h);
      }
      if (k > 0) {
        a.p = a.qt;
        a.Ad.addTransposeProduct(a.Pc, a.p);
        if (a.nu) a.p.noalias() -= a.factorG() * a.kff;
      }
    }
    // Forward: du_k = K_k dx_k + k_k = -L11^{-T} (L21^T dx_k + y_k).
    W[0].dx = VecX::Zero(W[0].nx);
    for (int k = 0; k < N; ++k) {
      Work<T>& a = W[k];
      if (a.nu) {
        a.du = a.kff;
        if (k > 0) a.du.noalias() += a.factorG().transpose() * a.dx;
        a.factorF().transpose().template triangularView<Eigen::Upper>().solveInPlace(a.du);
        a.du = -a.du;
      } else {
        a.du.resize(0);
      }
      a.Ad.product(a.dx, a.bd, W[k + 1].dx);
      if (a.nu) W[k + 1].dx.noalias() += a.B() * a.du;
      const auto L1 = W[k + 1].factorP();
      a.dl = L1.template triangularView<Eigen::Lower>() *
             (L1.transpose().template triangularView<Eigen::Upper>() * W[k + 1].dx);
      a.dl += W[k + 1].p;
    }
    W[N].du.resize(0);
    W[N].dl.resize(0);
    for (int k = 0; k <= N; ++k) {
      Work<T>& a = W[k];
      if (!a.nc) {
        a.ds.resize(0);
        a.dz.resize(0);
        continue;
      }
      addProducts(W[k], a.dx, a.du, a.ds);  // C dx + D du
      a.ds += a.bI;
      a.dz = -(a.bc + a.z.cwiseProduct(a.ds)).cwiseQuotient(a.s);
    }
  };
  // The residuals of the Newton equations at the current direction for right-hand sides
  // (bu ... bc), written into (bu ... bc); returns their max-norm.
  auto newtonResidual = [&]() {
    double r = 0.0;
    for (int k = 0; k <= N; ++k) {
      Work<T>& a = W[k];
      const Work<T>& st = W[k];
      if (a.nu) {
        a.bu.noalias() += st.R() * a.du;
        if (st.S().size() && k > 0) a.bu.noalias() += st.S() * a.dx;
        if (k < N) a.bu.noalias() += st.B().transpose() * a.dl;
        if (a.nc) st.D.addTransposeProduct(a.dz, a.bu, -1.0);
        r = std::max(r, normInf(a.bu));
      }
      if (k > 0) {
        a.bx.noalias() += st.Q() * a.dx;
        a.bx -= W[k - 1].dl;
        if (a.nu && st.S().size()) a.bx.noalias() += st.S().transpose() * a.du;
        if (k < N) a.bx.noalias() += st.A().transpose() * a.dl;
        if (a.nc) st.C.addTransposeProduct(a.dz, a.bx, -1.0);
        r = std::max(r, normInf(a.bx));
      }
      if (k < N) {
        a.bd.noalias() += st.A() * a.dx;
        if (a.nu) a.bd.noalias() += st.B() * a.du;
        a.bd -= W[k + 1].dx;
        r = std::max(r, normInf(a.bd));
      }
      if (a.nc) {
        addProducts(st, a.dx, a.du, a.e);
        a.bI += a.e - a.ds;
        a.bc += a.z.cwiseProduct(a.ds) + a.s.cwiseProduct(a.dz);
        r = std::max({r, normInf(a.bI), normInf(a.bc)});
      }
    }
    return r;
  };
  // One Newton direction for the complementarity right-hand side rc (s z + corrector
  // terms - sigma mu), refined on the unreduced equations: large z / s near the solution
  // costs the reduced (Riccati) solve accuracy in the multipliers, which the refinement
  // gives back.
  double mu_now = 0.0;  // the iterate's mean complementarity (a residual scale)
  auto direction = [&]() {
    auto setRhs = [&]() {
      for (int k = 0; k <= N; ++k) {
        Work<T>& a = W[k];
        a.bu = a.ru;
        a.bx = a.rx;
        a.bd = a.rd;
        a.bI = a.rI;
        a.bc = a.rc;
      }
    };
    setRhs();
    solveNewton();
    // While z / s stays moderate the reduced solve is accurate: no refinement needed.
    if (w_max < 1e6) return;
    for (int step = 0; step < 2; ++step) {
      setRhs();
      const double r = newtonResidual();
      double scale = mu_now;
      for (const Work<T>& a : W) {
        scale = std::max({scale, normInf(a.ru), normInf(a.rx), normInf(a.rd), normInf(a.rI)});
      }
      // Accurate enough: far below the iterate's own residuals (the step need not be
      // more exact than the distance to the solution), or at the rounding floor.
      if (r <= 1e-3 * scale || r <= 1e-3 * set.tolerance * (1.0 + scale)) break;
      for (Work<T>& a : W) {  // keep the direction, solve for its correction
        a.dx0 = a.dx;
        a.du0 = a.du;
        a.dl0 = a.dl;
        a.ds0 = a.ds;
        a.dz0 = a.dz;
      }
      solveNewton();
      for (Work<T>& a : W) {
        a.dx += a.dx0;
        a.du += a.du0;
        a.dl += a.dl0;
        a.ds += a.ds0;
        a.dz += a.dz0;
      }
    }
  };

  auto maxStep = [&]() {  // the largest step keeping s, z >= 0 (may exceed 1)
    double alpha = std::numeric_limits<double>::infinity();
    for (const Work<T>& a : W) {
      for (int i = 0; i < a.nc; ++i) {
        if (a.ds[i] < 0.0) alpha = std::min(alpha, -a.s[i] / a.ds[i]);
        if (a.dz[i] < 0.0) alpha = std::min(alpha, -a.z[i] / a.dz[i]);
      }
    }
    return alpha;
  };

  // The last iterate that met the residual tests: x, u, lambda, s, z per stage.
  int saved_at = -1, first_met = -1;
  auto save = [&]() {
    for (Work<T>& a : W) a.saved = {a.x, a.lam, a.u, a.s, a.z};
  };
  auto restoreSaved = [&]() {
    if (saved_at < 0) return false;
    for (Work<T>& a : W) {
      a.x = a.saved.x;
      a.u = a.saved.u;
      a.lam = a.saved.lam;
      a.s = a.saved.s;
      a.z = a.saved.z;
    }
    return true;
  };
  // Mehrotra's starting point for the slacks and multipliers (Nocedal & Wright, 2nd ed.,
  // Sec. 14.2, there for LPs): the affine-scaling step from the interior point above, moved
  // into the positive orthant (by 1.5 times the most negative component) and balanced so
  // that no product s_i z_i starts far from the others. The primal guess is kept.
  if (m > 0) {
    double primal, dual, mu, max_sz, objective;
    residuals(primal, dual, mu, max_sz, objective);
    mu_now = mu;
    if (factorize()) {
      for (Work<T>& a : W) a.rc = a.s.cwiseProduct(a.z);
      direction();
      double min_s = 0.0, min_z = 0.0;
      for (Work<T>& a : W) {
        if (!a.nc) continue;
        a.s += a.ds;
        a.z += a.dz;
        min_s = std::min(min_s, a.s.minCoeff());
        min_z = std::min(min_z, a.z.minCoeff());
      }
      const double shift_s = -1.5 * min_s, shift_z = -1.5 * min_z;
      double sz = 0.0, sum_s = 0.0, sum_z = 0.0;
      for (Work<T>& a : W) {
        if (!a.nc) continue;
        a.s.array() += shift_s;
        a.z.array() += shift_z;
        sz += a.s.dot(a.z);
        sum_s += a.s.sum();
        sum_z += a.z.sum();
      }
      const double bal_s = sum_z > 0.0 ? 0.5 * sz / sum_z : 1.0;
      const double bal_z = sum_s > 0.0 ? 0.5 * sz / sum_s : 1.0;
      for (Work<T>& a : W) {
        if (!a.nc) continue;
        // Strictly positive whatever the step (a degenerate guess: both shifts zero).
        a.s = (a.s.array() + bal_s).cwiseMax(1e-8);
        a.z = (a.z.array() + bal_z).cwiseMax(1e-8);
      }
    } else {
      for (Work<T>& a : W) {  // back to the interior point above
        addProducts(a, a.x, a.u, a.Cx_Du);
        a.s = (a.Cx_Du - a.d()).cwiseMax(1.0);
        a.z = VecC::Ones(a.nc);
      }
    }
  }
  for (int it = 0; it <= set.max_iterations; ++it) {
    double primal, dual, mu, max_sz, objective;
    residuals(primal, dual, mu, max_sz, objective);
    // Every pair decided as well: min(s_i, z_i) <= tol (1 + max(s_i, z_i)), so that a
    // weakly active constraint does not leave the inputs off by ~tol / z_i where the cost
    // barely sees them (an MPC's input weight is tiny).
    bool decided = true;
    for (const Work<T>& a : W) {
      for (int i = 0; i < a.nc && decided; ++i) {
        decided = std::min(a.s[i], a.z[i]) <= set.tolerance * (1.0 + std::max(a.s[i], a.z[i]));
      }
    }
    const bool residuals_met = primal <= set.tolerance * (1.0 + scale_p) &&
                               dual <= set.tolerance * (1.0 + scale_d) &&
                               max_sz <= set.tolerance * (1.0 + std::abs(objective));
    const bool converged = residuals_met && decided;
    // Where rounding keeps a pair from being decided (a degenerate constraint: s_i and
    // z_i both tend to 0), the last iterate that met the residual tests is the answer,
    // a few iterations after the first one did.
    if (residuals_met) {
      save();
      saved_at = it;
      if (first_met < 0) first_met = it;
    }
    if (!converged && first_met >= 0 && it - first_met >= 6) {
      restoreSaved();
      return finish(QpStatus::Solved, saved_at);
    }
    if (converged) return finish(QpStatus::Solved, it);
    if (it >= 3 && it % 3 == 0 && infeasible(set.infeasibility_tolerance)) {
      return finish(QpStatus::Infeasible, it);
    }
    if (it == set.max_iterations) break;
    mu_now = mu;
    if (!factorize()) {
      if (restoreSaved()) return finish(QpStatus::Solved, saved_at);
      return finish(QpStatus::NotConvex, it);
    }
    // Predictor (affine scaling).
    for (Work<T>& a : W) a.rc = a.s.cwiseProduct(a.z);
    direction();
    const double alpha_aff = std::min(1.0, maxStep());
    double mu_aff = 0.0;
    for (Work<T>& a : W) {
      if (!a.nc) continue;
      mu_aff += (a.s + alpha_aff * a.ds).dot(a.z + alpha_aff * a.dz);
      a.ds_aff = a.ds;
      a.dz_aff = a.dz;
    }
    mu_aff = m ? mu_aff / m : 0.0;
    const double sigma = mu > 0.0 ? std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), 3) : 0.0;
    // Corrector.
    for (int k = 0; k <= N; ++k) {
      Work<T>& a = W[k];
      if (!a.nc) continue;
      a.rc = a.s.cwiseProduct(a.z) + a.ds_aff.cwiseProduct(a.dz_aff) -
              VecC::Constant(a.nc, sigma * mu);
    }
    direction();
    // The fraction to the boundary tends to 1 with mu (superlinear convergence at the end).
    const double tau = std::clamp(1.0 - 10.0 * mu / (1.0 + std::abs(objective)),
                                  set.step_fraction, 1.0 - 1e-8);
    const double alpha = std::min(1.0, tau * maxStep());
    for (int k = 0; k <= N; ++k) {
      Work<T>& a = W[k];
      if (k > 0) a.x += alpha * a.dx;
      if (a.nu) a.u += alpha * a.du;
      if (k < N) a.lam += alpha * a.dl;
      if (a.nc) {
        a.s += alpha * a.ds;
        a.z += alpha * a.dz;
      }
    }
    if (!(alpha > 0.0) || !std::isfinite(alpha)) break;
  }
  if (restoreSaved()) return finish(QpStatus::Solved, saved_at);
  if (infeasible(std::sqrt(set.infeasibility_tolerance))) {
    return finish(QpStatus::Infeasible, set.max_iterations);
  }
  return finish(QpStatus::MaxIterations, set.max_iterations);
}

}  // namespace

}  // namespace trotlab
