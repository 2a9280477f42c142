#include "control/footholds/foothold_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace trotlab {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rodrigues: rotation of v about the unit axis a by the angle with cosine c and sine s.
inline Vec3 rotate(const Vec3& a, double c, double s, const Vec3& v) {
  return v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c));
}

// The heights of one map and what the collision checks need of them.
struct Grid {
  const double* h;  // row-major heights
  const double* mx; // max filter: highest column within `w` cells (window)
  int n;
  double res, half, inv_res;
  double x0, y0;  // centre of cell (0, 0), hip frame
  double h_max;
  const double* rt = nullptr;  // row sparse tables: rt[b * n * n + i * n + j] = max of row i,
                               // columns j .. j + 2^b - 1 (b = 0..3), or null
  int levels = 0;

  // Highest column whose square meets the xy box [xa, xb] x [ya, yb] (-inf if none).
  double rectMax(double xa, double xb, double ya, double yb) const {
    int j0 = static_cast<int>(std::floor((xa - x0) * inv_res + 0.5));
    int j1 = static_cast<int>(std::floor((xb - x0) * inv_res + 0.5));
    int i0 = static_cast<int>(std::floor((ya - y0) * inv_res + 0.5));
    int i1 = static_cast<int>(std::floor((yb - y0) * inv_res + 0.5));
    j0 = std::max(j0, 0);
    i0 = std::max(i0, 0);
    j1 = std::min(j1, n - 1);
    i1 = std::min(i1, n - 1);
    if (j0 > j1 || i0 > i1) return -1e300;
    const int len = j1 - j0 + 1;
    int b = 0;
    while (b + 1 < levels && (2 << b) <= len) ++b;
    const double* t = rt + static_cast<std::size_t>(b) * n * n;
    const int j2 = j1 - (1 << b) + 1;
    double m = -1e300;
    for (int i = i0; i <= i1; ++i) m = std::max(m, std::max(t[i * n + j0], t[i * n + j2]));
    return m;
  }

  // Does a sphere of radius R (already reduced by the tolerance) at p hit a column?
  bool sphereHits(double x, double y, double z, double R) const {
    if (R <= 0.0) return false;
    // Quick reject: nothing within reach is higher than the sphere's bottom.
    int ic = static_cast<int>(std::floor((y - y0) * inv_res + 0.5));
    int jc = static_cast<int>(std::floor((x - x0) * inv_res + 0.5));
    ic = std::clamp(ic, 0, n - 1);
    jc = std::clamp(jc, 0, n - 1);
    if (z - R >= mx[ic * n + jc]) return false;
    int jlo = static_cast<int>(std::floor((x - R - x0) * inv_res + 0.5));
    int jhi = static_cast<int>(std::floor((x + R - x0) * inv_res + 0.5));
    int ilo = static_cast<int>(std::floor((y - R - y0) * inv_res + 0.5));
    int ihi = static_cast<int>(std::floor((y + R - y0) * inv_res + 0.5));
    jlo = std::max(jlo, 0);
    ilo = std::max(ilo, 0);
    jhi = std::min(jhi, n - 1);
    ihi = std::min(ihi, n - 1);
    const double R2 = R * R;
    for (int i = ilo; i <= ihi; ++i) {
      const double dy = std::max(0.0, std::abs(y - (y0 + i * res)) - half);
      const double dy2 = dy * dy;
      if (dy2 >= R2) continue;
      const double* row = h + i * n;
      for (int j = jlo; j <= jhi; ++j) {
        const double dz = z - row[j];
        if (dz - R >= 0.0) continue;
        const double dx = std::max(0.0, std::abs(x - (x0 + j * res)) - half);
        const double d2 = dx * dx + dy2;
        if (d2 >= R2) continue;
        if (dz <= 0.0 || d2 + dz * dz < R2) return true;
      }
    }
    return false;
  }

  // Tube of radius R (reduced by the tolerance) from the foot centre F (minus the foot
  // sphere of radius r) to the knee K, sampled every `spacing`; pieces of the tube whose
  // box holds no column high enough are skipped whole.
  bool shinHits(const Vec3& F, const Vec3& K, double r, double R, double spacing) const {
    if (R <= 0.0) return false;
    const Vec3 d = K - F;
    const double len = d.norm();
    if (!(len > r)) return false;
    const Vec3 u = d / len;
    const Vec3 start = F + r * u;
    const double l = len - r;
    auto boxMax = [&](const Vec3& a, const Vec3& b) {
      return rectMax(std::min(a.x(), b.x()) - R, std::max(a.x(), b.x()) + R,
                     std::min(a.y(), b.y()) - R, std::max(a.y(), b.y()) + R);
    };
    if (std::min(start.z(), K.z()) - R >= h_max) return false;
    // Rising tube: only its part with the axis below h_max + R can meet a column.
    const Vec3 top = u.z() > 0.0 ? start + std::min(l, (h_max + R - start.z()) / u.z()) * u : K;
    if (boxMax(start, top) <= std::min(start.z(), top.z()) - R) return false;
    constexpr double kPiece = 0.04;
    const int pieces = std::max(1, static_cast<int>(std::ceil(l / kPiece)));
    const double pl = l / pieces;
    const int per = std::max(1, static_cast<int>(std::ceil(pl / spacing)));
    for (int q = 0; q < pieces; ++q) {
      const Vec3 pa = start + (q * pl) * u, pb = start + ((q + 1) * pl) * u;
      const double low = std::min(pa.z(), pb.z()) - R;
      if (low >= h_max) {
        if (u.z() >= 0.0) break;  // rising: every further piece is higher
        continue;
      }
      if (boxMax(pa, pb) <= low) continue;
      for (int k = (q == 0 ? 0 : 1); k <= per; ++k) {
        const Vec3 p = pa + (k * pl / per) * u;
        if (sphereHits(p.x(), p.y(), p.z(), R)) return true;
      }
    }
    return false;
  }
};

}  // namespace

// ---- FootholdMap ---------------------------------------------------------------------------

Vec3 FootholdMap::cellPoint(int i, int j) const {
  const double c = 0.5 * (cells - 1);
  return Vec3(centre.x() + (j - c) * resolution, centre.y() + (i - c) * resolution, height(i, j));
}

Vec3 FootholdMap::toWorld(const Vec3& p_hip) const { return p_W_hip + calcYawRotation(yaw) * p_hip; }

Vec3 FootholdMap::fromWorld(const Vec3& p_W) const {
  return calcYawRotation(yaw).transpose() * (p_W - p_W_hip);
}

FootholdMap extractFootholdMap(const Terrain& terrain, const Vec3& p_W_hip, double yaw,
                               const Vec2& p_W_nominal, int cells, double resolution) {
  require(cells >= 1 && cells % 2 == 1 && cells <= 1001,
          "foothold map: cells = " + std::to_string(cells) + " must be odd, in [1, 1001]");
  require(std::isfinite(resolution) && resolution > 0.0,
          "foothold map: resolution = " + fmt(resolution) + " m must be > 0");
  require(p_W_hip.allFinite() && std::isfinite(yaw) && p_W_nominal.allFinite(),
          "foothold map: hip position, yaw and nominal foothold must be finite");
  FootholdMap m;
  m.cells = cells;
  m.resolution = resolution;
  m.p_W_hip = p_W_hip;
  m.yaw = yaw;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const Vec2 d = p_W_nominal - p_W_hip.head<2>();
  m.centre = Vec2(cy * d.x() + sy * d.y(), -sy * d.x() + cy * d.y());
  m.heights.resize(static_cast<std::size_t>(cells) * cells);
  const double c = 0.5 * (cells - 1);
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const double u = (j - c) * resolution, v = (i - c) * resolution;
      const double x = p_W_nominal.x() + cy * u - sy * v;
      const double y = p_W_nominal.y() + sy * u + cy * v;
      m.heights[static_cast<std::size_t>(i) * cells + j] = terrain.findHeight(x, y) - p_W_hip.z();
    }
  }
  return m;
}

Vec3 calcNominalHipPosition(const Model& model, int leg, const Vec3& p_W_foothold, double yaw) {
  require(leg >= 0 && leg < kNumLegs, "leg index " + std::to_string(leg) + " not in 0..3");
  const Vec3 p_B_hip = model.legKinematics(leg).getHipPosition();
  const Vec3 p_B_foot = model.getNominalFootPositions()[leg];
  const double r = model.description().legs[leg].foot_radius;
  return p_W_foothold + Vec3(0, 0, r) + calcYawRotation(yaw) * (p_B_hip - p_B_foot);
}

int FootholdEvaluation::feasibleCount() const {
  return static_cast<int>(std::count(feasible.begin(), feasible.end(), std::uint8_t{1}));
}

// ---- FootholdEvaluator ---------------------------------------------------------------------

FootholdEvaluator::FootholdEvaluator(const Model& model, int leg,
                                     const FootholdEvaluationSettings& settings)
    : s_(settings), leg_(leg) {
  require(leg >= 0 && leg < kNumLegs, "foothold evaluation: leg index " + std::to_string(leg) +
                                          " not in 0..3");
  checkSettings(s_, "footholds.");
  require(std::isfinite(s_.step_height) && s_.step_height >= 0.0,
          "foothold evaluation: step height " + fmt(s_.step_height) +
              " m (an unresolved auto gait.step_height?)");
  require(s_.cells % 2 == 1, "footholds.cells = " + std::to_string(s_.cells) +
                                 " must be odd (the nominal foothold is the centre cell)");
  require(s_.margin <= (s_.cells - 1) / 2,
          "footholds.margin = " + std::to_string(s_.margin) +
              " cells is larger than the map (at most (cells - 1) / 2 = " +
              std::to_string((s_.cells - 1) / 2) + ")");
  kin_ = model.legKinematics(leg);
  q_nominal_ = model.description().legs[leg].q_nominal;
  r_foot_ = model.description().legs[leg].foot_radius;
  p_B_hip_ = kin_.getHipPosition();
  if (s_.roughness_threshold > 0.0) {
    threshold_ = s_.roughness_threshold;
  } else {
    const double theta = std::min(std::asin(std::min(1.0, s_.resolution / (2.0 * r_foot_))),
                                  kPi / 3.0);
    threshold_ = std::tan(theta);
  }

  // Closed-form IK: HFE and KFE axes parallel (or antiparallel).
  const LegFrames f = kin_.calcLegFrames(Vec3::Zero());
  const auto& o = f.o_B;
  const auto& a = f.a_B;
  const Vec3& p = f.p_BF;
  knee_reach_ = (o[1] - o[0]).norm() + (o[2] - o[1]).norm();
  shin_length_ = (p - o[2]).norm();
  o0_ = o[0];
  a0_ = a[0].normalized();
  o1_ = o[1];
  a1_ = a[1].normalized();
  const Vec3 a2 = a[2].normalized();
  if (a1_.cross(a2).norm() < 1e-9) {
    s2_ = a1_.dot(a2) > 0.0 ? 1.0 : -1.0;
    const Vec3 d12 = o[2] - o1_;
    a1o2_ = a1_.dot(d12);
    const Vec3 plan = d12 - a1o2_ * a1_;
    L1_ = plan.norm();
    if (L1_ > 1e-9) {
      e1_ = plan / L1_;
      e2_ = a1_.cross(e1_);
      const Vec3 d2f = p - o[2];
      U1_ = Vec2(L1_, 0.0);
      U2_ = Vec2(e1_.dot(d2f), e2_.dot(d2f));
      L2_ = U2_.norm();
      if (L2_ > 1e-9) {
        cos_b0_ = U2_.x() / L2_;
        sin_b0_ = U2_.y() / L2_;
        c_prime_ = a1_.dot(p - o0_);
        a01_ = a0_.dot(a1_);
        a0xa1_ = a0_.cross(a1_);
        f1_ = e1_.cross(a0_);
        f2_ = e2_.cross(a0_);
        e1a0_ = e1_.dot(a0_);
        e2a0_ = e2_.dot(a0_);
        e1d01_ = e1_.dot(o0_ - o1_);
        e2d01_ = e2_.dot(o0_ - o1_);
        inv_2L1L2_ = 1.0 / (2.0 * L1_ * L2_);
        closed_form_ = true;
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double lo = kin_.lower()[k], hi = kin_.upper()[k];
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    cmid_[k] = std::cos(mid);
    smid_[k] = std::sin(mid);
    chalf_[k] = half >= kPi ? -2.0 : std::cos(half) - 1e-12;
    cnom_[k] = std::cos(q_nominal_[k]);
    snom_[k] = std::sin(q_nominal_[k]);
  }

  // Swing samples theta_k = pi k / N, k = 1..N-1; the shin is checked at
  // shin_swing_samples of them, evenly spread.
  const int NS = s_.swing_samples;
  swing_c_.assign(NS + 1, 0.0);
  swing_s_.assign(NS + 1, 0.0);
  shin_sample_.assign(NS + 1, 0);
  for (int k = 1; k < NS; ++k) {
    const double th = kPi * k / NS;
    swing_c_[k] = 0.5 * (1.0 - std::cos(th));
    swing_s_[k] = std::sin(th);
  }
  for (int q = 1; q <= s_.shin_swing_samples; ++q) {
    const int k = static_cast<int>(
        std::lround(static_cast<double>(NS) * q / (s_.shin_swing_samples + 1)));
    if (k >= 1 && k < NS) shin_sample_[k] = 1;
  }

  const int n = s_.cells, c = (n - 1) / 2;
  order_.resize(static_cast<std::size_t>(n) * n);
  std::iota(order_.begin(), order_.end(), 0);
  auto d2 = [&](int k) {
    const int i = k / n - c, j = k % n - c;
    return i * i + j * j;
  };
  // Ties: the smaller sideways offset first (a sideways shift of the support moves the
  // trunk sideways; an index tie-break would bias it to one side), then the lower index.
  auto lateral = [&](int k) { return std::abs(k / n - c); };
  std::stable_sort(order_.begin(), order_.end(), [&](int x, int y) {
    return d2(x) != d2(y) ? d2(x) < d2(y) : lateral(x) < lateral(y);
  });
}

bool FootholdEvaluator::calcReach(const Vec3& p_BF, Vec3* p_B_knee) const {
  if (!closed_form_) {
    const IkResult r = solveLegIk(kin_, p_BF, q_nominal_, q_nominal_);
    if (r.success && p_B_knee) *p_B_knee = r.frames.o_B[2];
    return r.success;
  }
  auto inRange = [&](int k, double c, double s) {
    return c * cmid_[k] + s * smid_[k] >= chalf_[k];
  };
  // Seven dot products of the target; everything else is scalar.
  const Vec3 v = p_BF - o0_;
  const double a0v = a0_.dot(v);
  const double A = a1_.dot(v) - a01_ * a0v;
  const double B = a0xa1_.dot(v);
  const double C = c_prime_ - a01_ * a0v;
  const double rho2 = A * A + B * B;
  if (!(rho2 > 1e-18)) return false;
  double disc = rho2 - C * C;
  if (disc < 0.0) {
    if (disc < -1e-12 * rho2) return false;
    disc = 0.0;
  }
  const double S = std::sqrt(disc), inv_rho2 = 1.0 / rho2;
  const double e1v = e1_.dot(v), e2v = e2_.dot(v), f1v = f1_.dot(v), f2v = f2_.dot(v);
  bool found = false;
  double best = -1e300;
  for (int sg0 = 0; sg0 < 2; ++sg0) {
    if (sg0 == 1 && S == 0.0) break;
    const double sgn = sg0 == 0 ? 1.0 : -1.0;
    const double c0 = (A * C + sgn * B * S) * inv_rho2;
    const double s0 = (B * C - sgn * A * S) * inv_rho2;
    if (!inRange(0, c0, s0)) continue;
    // w = R0(-q0) v: e.(w + o0 - o1) with e.(a0 x v) = v.(e x a0).
    const double k1 = a0v * (1.0 - c0);
    const double Tx = c0 * e1v - s0 * f1v + e1a0_ * k1 + e1d01_;
    const double Ty = c0 * e2v - s0 * f2v + e2a0_ * k1 + e2d01_;
    const double D2 = Tx * Tx + Ty * Ty;
    if (!(D2 > 1e-18)) continue;
    double kappa = (D2 - L1_ * L1_ - L2_ * L2_) * inv_2L1L2_;
    if (std::abs(kappa) > 1.0) {
      if (std::abs(kappa) > 1.0 + 1e-12) continue;
      kappa = kappa > 0 ? 1.0 : -1.0;
    }
    const double sb = std::sqrt(std::max(0.0, 1.0 - kappa * kappa));
    const double inv_D2 = 1.0 / D2;
    for (int sg2 = 0; sg2 < 2; ++sg2) {
      if (sg2 == 1 && sb == 0.0) break;
      const double sbeta = sg2 == 0 ? sb : -sb;
      const double c2 = kappa * cos_b0_ + sbeta * sin_b0_;   // cos(phi2), phi2 = beta - b0
      const double sp2 = sbeta * cos_b0_ - kappa * sin_b0_;  // sin(phi2)
      if (!inRange(2, c2, s2_ * sp2)) continue;
      const double Sx = L1_ + c2 * U2_.x() - sp2 * U2_.y();
      const double Sy = sp2 * U2_.x() + c2 * U2_.y();
      const double c1 = (Sx * Tx + Sy * Ty) * inv_D2;
      const double s1 = (Sx * Ty - Sy * Tx) * inv_D2;
      if (!inRange(1, c1, s1)) continue;
      if (!p_B_knee) return true;
      const double score = c0 * cnom_[0] + s0 * snom_[0] + c1 * cnom_[1] + s1 * snom_[1] +
                           c2 * cnom_[2] + s2_ * sp2 * snom_[2];
      if (score > best) {
        best = score;
        const Vec3 k0 = o1_ + a1o2_ * a1_ + e1_ * (L1_ * c1) + e2_ * (L1_ * s1);
        *p_B_knee = o0_ + rotate(a0_, c0, s0, k0 - o0_);
      }
      found = true;
    }
  }
  return found;
}

FootholdEvaluation FootholdEvaluator::evaluate(const FootholdMap& map,
                                               const FootholdQuery& query) const {
  FootholdEvaluation out;
  evaluate(map, query, out);
  return out;
}

// Flattened: the per-cell checks inline calcReach and the grid queries (BM_FootholdEvaluation
// p99 100-101 us against 105-108 us without, measured one after the other).
[[gnu::flatten]] void FootholdEvaluator::evaluate(const FootholdMap& map,
                                                  const FootholdQuery& query,
                                                  FootholdEvaluation& out) const {
  const int n = s_.cells;
  const std::size_t N = static_cast<std::size_t>(n) * n;
  if (map.cells != n || map.heights.size() != N) {
    throw InputError("foothold evaluation: the heightmap has " +
                     std::to_string(map.heights.size()) + " heights (cells = " +
                     std::to_string(map.cells) + "); the settings need " + std::to_string(n) +
                     " x " + std::to_string(n));
  }
  if (!(std::abs(map.resolution - s_.resolution) <= 1e-9 * s_.resolution)) {
    throw InputError("foothold evaluation: heightmap resolution " + fmt(map.resolution) +
                     " m differs from the settings' " + fmt(s_.resolution) + " m");
  }
  const double* h = map.heights.data();
  double h_max = -1e300;
  for (std::size_t k = 0; k < N; ++k) {
    if (!std::isfinite(h[k])) {
      throw InputError("foothold evaluation: height of cell (" + std::to_string(k / n) + ", " +
                       std::to_string(k % n) + ") is " + fmt(h[k]) + "; heights must be finite");
    }
    h_max = std::max(h_max, h[k]);
  }
  require(map.centre.allFinite(), "foothold evaluation: map centre is not finite");
  require(query.R_HB.allFinite(), "foothold evaluation: R_HB is not finite");

  out.cells = n;
  out.feasible.assign(N, 0);
  out.reasons.assign(N, 0);
  out.roughness.resize(N);

  const double res = s_.resolution, inv_res = 1.0 / res;
  const int m = s_.margin;
  // Scratch: SATs of the edge slopes and their squares, the max filter, a row buffer.
  const int n1 = n + 1;
  const std::size_t sat = static_cast<std::size_t>(n1) * n1;
  out.scratch.resize(4 * sat + 6 * N);
  double* Sx = out.scratch.data();   // horizontal edges (i, j)-(i, j+1): (n) x (n-1)
  double* Sx2 = Sx + sat;
  double* Sy = Sx2 + sat;            // vertical edges (i, j)-(i+1, j): (n-1) x (n)
  double* Sy2 = Sy + sat;
  double* mx = Sy2 + sat;
  double* tmp = mx + N;
  double* rt = tmp + N;  // 4 levels of row sparse tables

  // ---- g_t: roughness by summed-area tables --------------------------------------------------
  // S[(i+1) * n1 + (j+1)] = sum over edges with row <= i, col <= j.
  auto buildSat = [&](double* S, double* S2, int rows, int cols, bool horizontal) {
    for (int j = 0; j <= cols; ++j) S[j] = S2[j] = 0.0;
    for (int i = 0; i < rows; ++i) {
      double run = 0.0, run2 = 0.0;
      S[(i + 1) * n1] = S2[(i + 1) * n1] = 0.0;
      for (int j = 0; j < cols; ++j) {
        const double dh = horizontal ? h[i * n + j + 1] - h[i * n + j]
                                     : h[(i + 1) * n + j] - h[i * n + j];
        const double g = std::abs(dh) * inv_res;
        run += g;
        run2 += g * g;
        S[(i + 1) * n1 + j + 1] = S[i * n1 + j + 1] + run;
        S2[(i + 1) * n1 + j + 1] = S2[i * n1 + j + 1] + run2;
      }
    }
  };
  buildSat(Sx, Sx2, n, n - 1, true);
  buildSat(Sy, Sy2, n - 1, n, false);
  auto rect = [&](const double* S, int r0, int r1, int c0, int c1) {  // inclusive, may be empty
    if (r1 < r0 || c1 < c0) return 0.0;
    return S[(r1 + 1) * n1 + c1 + 1] - S[r0 * n1 + c1 + 1] - S[(r1 + 1) * n1 + c0] +
           S[r0 * n1 + c0];
  };
  for (int i = 0; i < n; ++i) {
    const int i0 = std::max(0, i - m), i1 = std::min(n - 1, i + m);
    for (int j = 0; j < n; ++j) {
      const int j0 = std::max(0, j - m), j1 = std::min(n - 1, j + m);
      const int count = (i1 - i0 + 1) * (j1 - j0) + (i1 - i0) * (j1 - j0 + 1);
      double rough = 0.0;
      if (count > 0) {
        const double sum = rect(Sx, i0, i1, j0, j1 - 1) + rect(Sy, i0, i1 - 1, j0, j1);
        const double sum2 = rect(Sx2, i0, i1, j0, j1 - 1) + rect(Sy2, i0, i1 - 1, j0, j1);
        const double mean = sum / count;
        const double var = std::max(0.0, sum2 / count - mean * mean);
        rough = std::max(0.0, mean) + std::sqrt(var);
      }
      out.roughness[i * n + j] = rough;
      if (rough > threshold_) out.reasons[i * n + j] |= kRoughness;
    }
  }

  // ---- collision model: max filter over the reach of the largest sphere ---------------------
  const double rho = 0.5 * s_.shin_diameter;
  const double R_foot = r_foot_ - s_.collision_tolerance;
  const double R_shin = rho - s_.collision_tolerance;
  const int w = std::min(n - 1, static_cast<int>(std::floor(std::max(R_foot, R_shin) / res)) + 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double v = -1e300;
      for (int jj = std::max(0, j - w); jj <= std::min(n - 1, j + w); ++jj) v = std::max(v, h[i * n + jj]);
      tmp[i * n + j] = v;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double v = -1e300;
      for (int ii = std::max(0, i - w); ii <= std::min(n - 1, i + w); ++ii) v = std::max(v, tmp[ii * n + j]);
      mx[i * n + j] = v;
    }
  }
  const double c = 0.5 * (n - 1);
  Grid g{h, mx, n, res, 0.5 * res, inv_res, map.centre.x() - c * res, map.centre.y() - c * res,
         h_max};
  // Row sparse tables for box maxima (shin tube), built on first need.
  auto ensureTables = [&] {
    if (g.rt) return;
    std::copy(h, h + N, rt);
    int levels = 1;
    for (int b = 1; b < 4 && (1 << b) <= n; ++b, ++levels) {
      const double* prev = rt + (b - 1) * N;
      double* cur = rt + b * N;
      const int half = 1 << (b - 1);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j + (1 << b) <= n; ++j)
          cur[i * n + j] = std::max(prev[i * n + j], prev[i * n + j + half]);
    }
    g.rt = rt;
    g.levels = levels;
  };

  // Lift-off foot centre (hip frame).
  const Vec2 lift_xy = query.liftoff ? *query.liftoff
                                     : Vec2(map.centre.x() - s_.liftoff_distance, map.centre.y());
  require(lift_xy.allFinite(), "foothold evaluation: lift-off point is not finite");
  const int li = std::clamp(static_cast<int>(std::floor((lift_xy.y() - g.y0) * inv_res + 0.5)), 0, n - 1);
  const int lj = std::clamp(static_cast<int>(std::floor((lift_xy.x() - g.x0) * inv_res + 0.5)), 0, n - 1);
  const double lift_z = query.liftoff_height ? *query.liftoff_height : h[li * n + lj];
  require(std::isfinite(lift_z), "foothold evaluation: lift-off height is not finite");
  const Vec3 L(lift_xy.x(), lift_xy.y(), lift_z + r_foot_);

  const Mat3 R_BH = query.R_HB.transpose();
  auto toTrunk = [&](const Vec3& p_hip) -> Vec3 { return R_BH * p_hip + p_B_hip_; };
  auto fromTrunk = [&](const Vec3& p_B) -> Vec3 { return query.R_HB * (p_B - p_B_hip_); };

  // The shin tube's axis runs from the foot sphere's surface to the knee, which lies on the
  // sphere of radius shin_length_ about p and within knee_reach_ of the hip (the
  // hip frame's origin; triangle inequality over the HAA-HFE offset and the thigh): a cap
  // of that sphere about the direction to the hip. Its lowest point bounds the knee's
  // height from below, so the tube can meet a column only if canHitShin(p).
  const double z_col = h_max + R_shin;
  const double L2 = shin_length_, Lr2 = knee_reach_ * knee_reach_;
  auto kneeFloor = [&](const Vec3& p) {
    const double f2 = p.squaredNorm(), f = std::sqrt(f2);
    if (!(f > 1e-9)) return p.z() - L2;
    const double cb = std::min(1.0, (f2 + L2 * L2 - Lr2) / (2.0 * f * L2));  // cap: cos
    const double se = -p.z() / f;  // sine of the elevation of the direction to the hip
    if (cb < -se) return p.z() - L2;  // the cap holds the straight-down direction
    const double ce = std::sqrt(std::max(0.0, 1.0 - se * se));
    return p.z() + L2 * (se * cb - ce * std::sqrt(std::max(0.0, 1.0 - cb * cb)));
  };
  // (The axis is the segment p + t u, t in [r_foot, shin_length_]: its lowest point is at
  // least p.z if it rises, the knee's height if it falls.)
  auto canHitShin = [&](const Vec3& p) {
    if (p.z() < z_col) return true;
    return -knee_reach_ < z_col && kneeFloor(p) < z_col;
  };
  // The same as a bound on the foot centre's height alone (any direction to the hip):
  // swing samples at or above z_shin need no shin check.
  const double z_shin = z_col > -knee_reach_ ? z_col + L2 : z_col;
  const int NS = s_.swing_samples;
  const double* cs = swing_c_.data();
  const double* sn = swing_s_.data();
  const std::uint8_t* shin_sample = shin_sample_.data();
  const double hs = s_.step_height;
  const bool all = s_.all_reasons != 0;

  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const std::size_t idx = static_cast<std::size_t>(i) * n + j;
      std::uint8_t& why = out.reasons[idx];
      if (!all && why) continue;
      // g_k and the stance knee.
      const Vec3 T(g.x0 + j * res, g.y0 + i * res, h[idx] + r_foot_);
      Vec3 knee_B;
      const bool shin_low = canHitShin(T);  // else the shin is above every column
      const bool reach = calcReach(toTrunk(T), shin_low ? &knee_B : nullptr);
      if (!reach) {
        why |= kKinematics;
        if (!all) continue;
      }
      // g_l at stance.
      if (reach && shin_low) {
        ensureTables();
        if (g.shinHits(T, fromTrunk(knee_B), r_foot_, R_shin, s_.shin_spacing)) {
          why |= kLegCollision;
          if (!all) continue;
        }
      }
      // Swing: samples low enough to matter form a prefix and a suffix of k (z is unimodal).
      const Vec3 D = T - L;
      auto sample = [&](int k) {
        return Vec3(L.x() + D.x() * cs[k], L.y() + D.y() * cs[k], L.z() + D.z() * cs[k] + hs * sn[k]);
      };
      // Foot: only columns near the chord matter (box maximum, computed only if the global
      // bound leaves samples to check); shin: any column (its knee is unknown).
      const bool shin_swing = s_.shin_swing_samples > 0;
      double z_foot = h_max + R_foot;
      {
        const double z_glob = shin_swing ? std::max(z_foot, z_shin) : z_foot;
        if (!(sample(1).z() < z_glob || sample(NS - 1).z() < z_glob)) continue;
      }
      ensureTables();
      z_foot = g.rectMax(std::min(L.x(), T.x()) - R_foot, std::max(L.x(), T.x()) + R_foot,
                         std::min(L.y(), T.y()) - R_foot, std::max(L.y(), T.y()) + R_foot) +
               R_foot;
      const double z_low = shin_swing ? std::max(z_foot, z_shin) : z_foot;
      int k_end = 1;  // prefix [1, k_end)
      while (k_end < NS && sample(k_end).z() < z_low) ++k_end;
      int k_beg = NS - 1;  // suffix (k_beg, NS-1]
      while (k_beg >= k_end && sample(k_beg).z() < z_low) --k_beg;
      // Foot samples first (cheap), then the shin at its samples (an IK each): with early
      // outs a foot collision spares the shin checks; the reason bits are the same.
      auto footHits = [&](int k) {
        const Vec3 p = sample(k);
        return p.z() < z_foot && g.sphereHits(p.x(), p.y(), p.z(), R_foot);
      };
      for (int k = 1; k < k_end && !(why & kFootCollision); ++k)
        if (footHits(k)) why |= kFootCollision;
      for (int k = NS - 1; k > k_beg && !(why & kFootCollision); --k)
        if (footHits(k)) why |= kFootCollision;
      if (!all && why) continue;
      auto shinHits = [&](int k) {
        if (!shin_sample[k]) return false;
        const Vec3 p = sample(k);
        if (!canHitShin(p)) return false;
        Vec3 kb;
        return calcReach(toTrunk(p), &kb) &&
               g.shinHits(p, fromTrunk(kb), r_foot_, R_shin, s_.shin_spacing);
      };
      for (int k = 1; k < k_end && !(why & kLegCollision); ++k)
        if (shinHits(k)) why |= kLegCollision;
      for (int k = NS - 1; k > k_beg && !(why & kLegCollision); --k)
        if (shinHits(k)) why |= kLegCollision;
    }
  }

  // ---- g(H) and h(H) --------------------------------------------------------------------------
  for (std::size_t k = 0; k < N; ++k) out.feasible[k] = out.reasons[k] == 0 ? 1 : 0;
  out.found = false;
  int best = static_cast<int>((N - 1) / 2);
  for (int k : order_) {
    if (out.feasible[k]) {
      best = k;
      out.found = true;
      break;
    }
  }
  out.optimal_row = best / n;
  out.optimal_col = best % n;
  out.p_hip_optimal = map.cellPoint(out.optimal_row, out.optimal_col);
  out.p_W_optimal = map.toWorld(out.p_hip_optimal);
}

FootholdEvaluation evaluateFootholds(const Model& model, int leg, const FootholdMap& map,
                                     const FootholdEvaluationSettings& settings,
                                     const FootholdQuery& query) {
  return FootholdEvaluator(model, leg, settings).evaluate(map, query);
}

}  // namespace trotlab
