#include "control/gait/swing.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace trotlab {

namespace {
struct TimeLaw {
  double s, d, dd;  // sigma, dsigma/ds, d2sigma/ds2
};
TimeLaw quintic(double s) {
  return {s * s * s * (10.0 - 15.0 * s + 6.0 * s * s), 30.0 * s * s * (1.0 - s) * (1.0 - s),
          60.0 * s - 180.0 * s * s + 120.0 * s * s * s};
}
}  // namespace

FootReference calcFootReference(const GaitSchedule& gait, double step_height, int leg, double t,
                                const Vec3& p_nom_H, const Vec3& v_H) {
  FootReference r;
  r.phase = gait.findLegPhase(leg, t);
  const Vec3 v(v_H.x(), v_H.y(), 0.0);
  const Vec3 half_step = 0.5 * gait.getStanceDuration() * v;  // l_s / 2
  if (!r.phase.swing) {
    r.p = p_nom_H + half_step - r.phase.elapsed * v;
    r.v = -v;
    r.a.setZero();
    return r;
  }
  const double T = gait.getSwingDuration();
  const double s = r.phase.progress;
  const TimeLaw law = quintic(s);
  const double c = -std::cos(M_PI * law.s);
  const double dc = M_PI * std::sin(M_PI * law.s) * law.d;
  const double ddc = M_PI * M_PI * std::cos(M_PI * law.s) * law.d * law.d +
                     M_PI * std::sin(M_PI * law.s) * law.dd;
  const double e = std::sin(M_PI * law.s);
  const double de = M_PI * std::cos(M_PI * law.s) * law.d;
  const double dde = -M_PI * M_PI * std::sin(M_PI * law.s) * law.d * law.d +
                     M_PI * std::cos(M_PI * law.s) * law.dd;
  r.p = p_nom_H + c * half_step - T * (s - law.s) * v;
  r.v = (dc * half_step - T * (1.0 - law.d) * v) / T;
  r.a = (ddc * half_step + T * law.dd * v) / (T * T);
  r.p.z() += step_height * e;
  r.v.z() += step_height * de / T;
  r.a.z() += step_height * dde / (T * T);
  return r;
}

FootReference offsetFootReference(const FootReference& ref, double swing_duration,
                                  const Vec3& from, const Vec3& to) {
  FootReference r = ref;
  if (!ref.phase.swing) {
    r.p += to;
    return r;
  }
  const double s = ref.phase.progress, T = swing_duration;
  // Horizontal: the quintic law over the whole swing.
  const TimeLaw law = quintic(s);
  const Vec3 d = to - from;
  r.p.head<2>() += from.head<2>() + law.s * d.head<2>();
  r.v.head<2>() += law.d / T * d.head<2>();
  r.a.head<2>() += law.dd / (T * T) * d.head<2>();
  // Vertical: stepping up, reach the new height in the first half (the apex then clears it
  // by the step height); stepping down, hold the old height through the first half.
  const bool up = d.z() > 0.0;
  const double u = up ? std::min(1.0, 2.0 * s) : std::max(0.0, 2.0 * s - 1.0);
  const bool moving = up ? s < 0.5 : s > 0.5;
  const TimeLaw lz = quintic(u);
  r.p.z() += from.z() + lz.s * d.z();
  if (moving) {
    r.v.z() += 2.0 * lz.d / T * d.z();
    r.a.z() += 4.0 * lz.dd / (T * T) * d.z();
  }
  return r;
}

FootReference calcSwingPath(const Vec3& p_L, const Vec3& p_T, double step_height, double s,
                            double swing_duration) {
  const TimeLaw law = quintic(std::clamp(s, 0.0, 1.0));
  const double th = M_PI * law.s, dth = M_PI * law.d, ddth = M_PI * law.dd;  // d/ds
  const double c = std::cos(th), sn = std::sin(th);
  const Vec3 half = 0.5 * (p_T - p_L);
  const double T = swing_duration;
  FootReference r;
  r.p = p_L + (1.0 - c) * half;
  r.v = sn * dth / T * half;
  r.a = (c * dth * dth + sn * ddth) / (T * T) * half;
  r.p.z() += step_height * sn;
  r.v.z() += step_height * c * dth / T;
  r.a.z() += step_height * (-sn * dth * dth + c * ddth) / (T * T);
  return r;
}

double calcSwingApexHeight(const Terrain& terrain, const Vec3& p_L, const Vec3& p_T,
                           double r_foot, double step_height, double clearance,
                           double max_height) {
  const Vec2 d = (p_T - p_L).head<2>();
  const double len = d.norm();
  if (!(len > 1e-6)) return std::min(step_height, max_height);
  const Vec2 u = d / len, n(-u.y(), u.x());
  const double zL = p_L.z() - r_foot, zT = p_T.z() - r_foot;  // foothold surfaces
  const double reach = r_foot + clearance;  // horizontal reach of the clearance requirement
  const int K = std::max(2, static_cast<int>(std::ceil(len / 0.01)));
  double h = step_height;
  for (int k = 1; k < K; ++k) {
    const double f = static_cast<double>(k) / K;
    const Vec2 c = p_L.head<2>() + f * d;
    const std::array<Vec2, 5> pts{c, c + reach * u, c - reach * u, c + reach * n, c - reach * n};
    // Near a foothold its own surface is where the foot leaves or lands, not an obstacle.
    const bool near_L = f * len <= reach, near_T = (1.0 - f) * len <= reach;
    double z = -1e300;
    for (const Vec2& p : pts) {
      const double zp = terrain.findHeight(p.x(), p.y());
      if ((near_L && zp <= zL + 1e-3) || (near_T && zp <= zT + 1e-3)) continue;
      z = std::max(z, zp);
    }
    const double chord = zL + f * (zT - zL);
    if (z <= chord) continue;
    // At chord fraction f, (1 - cos theta) / 2 = f, so sin theta = 2 sqrt(f (1 - f)): the
    // foot centre, h sin theta above the chord's centre line, is r + clearance above z.
    h = std::max(h, (z + clearance - chord) / (2.0 * std::sqrt(f * (1.0 - f))));
  }
  return std::min(h, max_height);
}

bool tryCalcJointReference(const LegKinematics& kin, int leg, const FootReference& ref,
                           const Vec3& q_seed, const Vec3& q_nominal, const IkSettings& ik,
                           JointReference& out, std::string* why) {
  const IkResult sol = solveLegIk(kin, ref.p, q_seed, q_nominal, ik);
  out = JointReference{};
  out.q = sol.q.allFinite() ? sol.q : q_seed;
  if (!sol.success) {
    if (why) {
      *why = "leg " + std::string(kLegNames[leg]) + ": foot target (" + fmt(ref.p.x()) + ", " +
             fmt(ref.p.y()) + ", " + fmt(ref.p.z()) +
             ") m in the trunk frame is out of reach within the joint limits (closest " +
             fmt(sol.error) + " m away)";
    }
    return false;
  }
  const Mat3& J = sol.J;
  // The smallest singular value of J must exceed kMinSingularValue: J^T J - sigma^2 I is
  // positive definite exactly then, which a Cholesky factorisation decides to rounding
  // (backward stable; ~1e-16 lambda_max against the threshold's 1e-8 m^2/rad^2). The value
  // itself, for the message only, from the iterative eigenvalue solver (the closed-form 3x3
  // one is only accurate to ~1e-8 lambda_max, the threshold's own size).
  constexpr double kMinSingularValue = 1e-4;  // [m/rad]
  const Mat3 A = J.transpose() * J - kMinSingularValue * kMinSingularValue * Mat3::Identity();
  if (!J.allFinite() || Eigen::LLT<Mat3>(A).info() != Eigen::Success) {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(J.transpose() * J, Eigen::EigenvaluesOnly);
    const double sigma_min = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
    if (why) {
      *why = "leg " + std::string(kLegNames[leg]) +
             ": singular at the foot target (smallest singular value of J " + fmt(sigma_min) +
             " m/rad)";
    }
    return false;
  }
  const Eigen::PartialPivLU<Mat3> lu(J);
  out.qd = lu.solve(ref.v);
  out.qdd = lu.solve(ref.a - kin.calcFootBiasAcceleration(sol.frames, out.qd));
  return true;
}

JointReference calcJointReference(const LegKinematics& kin, int leg, const FootReference& ref,
                                  const Vec3& q_seed, const Vec3& q_nominal, const IkSettings& ik) {
  JointReference jr;
  std::string why;
  if (!tryCalcJointReference(kin, leg, ref, q_seed, q_nominal, ik, jr, &why)) {
    throw InputError(why);
  }
  return jr;
}

}  // namespace trotlab
