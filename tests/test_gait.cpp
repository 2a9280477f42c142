// Gait timing (control/gait/gait.hpp) against the thesis' Tables 5.1/5.2, and the swing and
// joint references (control/gait/swing.hpp) against finite differences and the documented
// formulas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "control/gait/gait.hpp"
#include "control/locomotion_controller.hpp"
#include "control/gait/swing.hpp"
#include "core/error.hpp"
#include "models/model.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

// The thesis prints times rounded to 0.01 s (e.g. 1/1.4 = 0.714 printed as 0.72), so the
// table comparison allows 0.01 s.
constexpr double kTableTol = 0.01;

// 10. Table 5.1 (per-leg lift-off/touchdown) and Table 5.2 (ordered stance changes).
TEST(Gait, ThesisTables51And52) {
  const GaitSchedule g(findGaitSequence("trot"), 1.4, 0.65);
  // Table 5.1: lift-off times of cycles 0 and 1; touchdown times of those swings.
  const double liftoff[4][2] = {{0.0, 0.72}, {0.36, 1.07}, {0.36, 1.07}, {0.0, 0.72}};
  const double touchdown[4][2] = {{0.25, 0.97}, {0.61, 1.32}, {0.61, 1.32}, {0.25, 0.97}};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int n = 0; n < 2; ++n) {
      const double lo = g.findLiftoffTime(leg, n);
      EXPECT_NEAR(lo, liftoff[leg][n], kTableTol) << kLegNames[leg] << " cycle " << n;
      EXPECT_NEAR(lo + g.getSwingDuration(), touchdown[leg][n], kTableTol)
          << kLegNames[leg] << " cycle " << n;
      // Exact values from the definitions: trot offsets LF = RH = 0, RF = LH = 1/2 cycle
      // (thesis: LF and RH start), swing lasting (1 - D_f) / f_s. Rounding only: 1e-12 s.
      const double offset = (leg == LF || leg == RH) ? 0.0 : 0.5;
      EXPECT_NEAR(lo, (n + offset) / 1.4, 1e-12);
    }
  }
  EXPECT_NEAR(g.getSwingDuration(), 0.35 / 1.4, 1e-12);
  EXPECT_NEAR(g.getStanceDuration(), 0.65 / 1.4, 1e-12);
  EXPECT_NEAR(g.getPeriod(), 1.0 / 1.4, 1e-12);

  // Table 5.2 (k = 6..9, elided there, come from Table 5.1).
  const std::vector<std::string> labels{"L_LF", "L_RH", "T_LF", "T_RH", "L_RF", "L_LH",
                                        "T_RF", "T_LH", "L_LF", "L_RH", "T_LF", "T_RH",
                                        "L_RF", "L_LH", "T_RF", "T_LH"};
  const std::vector<double> dts{0,    0,    0.25, 0.25, 0.36, 0.36, 0.61, 0.61,
                                0.72, 0.72, 0.97, 0.97, 1.07, 1.07, 1.32, 1.32};
  const auto changes = g.calcStanceChanges(0.0, 2);
  ASSERT_EQ(changes.size(), 16u);
  for (std::size_t k = 0; k < changes.size(); ++k) {
    EXPECT_EQ(changes[k].label(), labels[k]) << "k = " << k;
    EXPECT_NEAR(changes[k].dt, dts[k], kTableTol) << "k = " << k;
    EXPECT_NEAR(changes[k].t, changes[k].dt, 1e-12) << "k = " << k;  // t0 = 0
    EXPECT_EQ(changes[k].liftoff, labels[k][0] == 'L');
  }

  // From a later query time the same events appear shifted (dt measured from t0).
  const double t0 = 0.3;
  const auto later = g.calcStanceChanges(t0, 2);
  ASSERT_EQ(later.size(), 16u);
  for (std::size_t k = 0; k + 1 < later.size(); ++k) EXPECT_LE(later[k].t, later[k + 1].t);
  for (const auto& c : later) {
    EXPECT_GE(c.t, t0);
    EXPECT_LT(c.t, t0 + 2 / 1.4);
    EXPECT_NEAR(c.dt, c.t - t0, 1e-12);
  }
  EXPECT_EQ(later.front().label(), "L_RF");  // first event after 0.3 s: L_RF/L_LH at 0.357
}

// 11. findLegPhase against an independent reading of the schedule; bad input.
TEST(Gait, LegPhaseConsistencyAndBadInput) {
  std::mt19937 rng(1111);
  for (const std::string name : {"trot", "pace", "bound", "crawl"}) {
    const GaitSequence seq = findGaitSequence(name);
    const double fs = 1.7, df = 0.6;
    const GaitSchedule g(seq, fs, df);
    const double T = 1.0 / fs, T_sw = (1 - df) * T, T_st = df * T;
    for (int k = 0; k < 200; ++k) {
      const double t = test::uniform(rng, -2.0, 5.0);
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const LegPhase p = g.findLegPhase(leg, t);
        // Last lift-off at or before t, from the header's definition t = (n + o) / f_s.
        const double n = std::floor(t * fs - seq.offsets[leg]);
        const double since = t - (n + seq.offsets[leg]) * T;  // in [0, T)
        const bool swing = since < T_sw;
        // Away from phase boundaries (1e-9 s) the classification is unambiguous.
        if (std::abs(since - T_sw) < 1e-9 || since < 1e-9 || T - since < 1e-9) continue;
        EXPECT_EQ(p.swing, swing) << name << " leg " << leg << " t " << t;
        const double dur = swing ? T_sw : T_st;
        const double el = swing ? since : since - T_sw;
        // Times of order 1 s: rounding 1e-15; 1e-12 s.
        EXPECT_NEAR(p.elapsed, el, 1e-12);
        EXPECT_NEAR(p.remaining, dur - el, 1e-12);
        EXPECT_NEAR(p.progress, el / dur, 1e-11);
        EXPECT_GE(p.progress, 0.0);
        EXPECT_LT(p.progress, 1.0);
      }
    }
  }
  // Exactly at a lift-off the leg is swinging with progress 0; at touchdown it stands.
  const GaitSchedule trot(findGaitSequence("trot"), 1.4, 0.65);
  EXPECT_TRUE(trot.findLegPhase(LF, 0.0).swing);
  EXPECT_NEAR(trot.findLegPhase(LF, 0.0).progress, 0.0, 1e-12);
  EXPECT_FALSE(trot.findLegPhase(LF, 0.25 + 1e-9).swing);
  EXPECT_FALSE(trot.findLegPhase(RF, 0.1).swing);

  const GaitSequence seq = findGaitSequence("trot");
  EXPECT_THROW(GaitSchedule(seq, 0.0, 0.6), InputError);
  EXPECT_THROW(GaitSchedule(seq, -1.0, 0.6), InputError);
  EXPECT_THROW(GaitSchedule(seq, 1.4, 0.0), InputError);
  EXPECT_THROW(GaitSchedule(seq, 1.4, 1.0), InputError);
  EXPECT_THROW(GaitSchedule(seq, 1.4, -0.2), InputError);
  EXPECT_THROW(GaitSchedule(seq, 1.4, 1.5), InputError);
  EXPECT_THROW(GaitSchedule(seq, std::nan(""), 0.6), InputError);
  EXPECT_THROW(GaitSchedule(seq, 1.4, std::nan("")), InputError);
  EXPECT_NO_THROW(GaitSchedule(seq, 1.4, 0.65));
  EXPECT_THROW(findGaitSequence("gallop"), InputError);
  EXPECT_THROW(findGaitSequence(""), InputError);
  EXPECT_THROW(findGaitSequence("Trot"), InputError);
}

// The documented swing formula (control/gait/swing.hpp header), written out independently.
Vec3 swingFormula(const Vec3& p_nom, const Vec3& v, double T_sw, double T_st, double h_s,
                  double s) {
  const double sigma = 10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5);
  const Vec3 vh(v.x(), v.y(), 0.0);
  const Vec3 l_s = vh * T_st;
  Vec3 p = p_nom - std::cos(M_PI * sigma) * 0.5 * l_s - vh * T_sw * (s - sigma);
  p.z() = p_nom.z() + h_s * std::sin(M_PI * sigma);
  return p;
}

struct SwingCase {
  GaitSchedule gait;
  double h_s;
  Vec3 p_nom, v;
};

// 12. Swing reference: derivatives, continuity, apex and touchdown.
TEST(Swing, FootReferenceDerivativesContinuityApexTouchdown) {
  const std::vector<SwingCase> cases{
      {GaitSchedule(findGaitSequence("trot"), 1.4, 0.65), 0.10, Vec3(0.37, 0.32, -0.57),
       Vec3(0.5, 0.1, 0.0)},
      {GaitSchedule(findGaitSequence("crawl"), 2.0, 0.7), 0.15, Vec3(-0.4, -0.25, -0.46),
       Vec3(-0.3, 0.2, 0.3)},  // v_H.z must be ignored
  };
  std::mt19937 rng(1212);
  for (const SwingCase& c : cases) {
    const GaitSchedule& g = c.gait;
    const double T_sw = g.getSwingDuration(), T_st = g.getStanceDuration();
    const Vec3 vh(c.v.x(), c.v.y(), 0.0);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      auto ref = [&](double t) { return calcFootReference(g, c.h_s, leg, t, c.p_nom, c.v); };
      // Derivatives by central differences at random times inside a phase (at least 1e-4 s
      // from its ends). Step 1e-6 s: truncation eps^2 p''' / 6 with |p'''| <~ 1e4 m/s^3
      // -> 2e-9; rounding 1e-16 * 1 m / 1e-6 s = 1e-10. Tolerance 1e-6 (m/s, m/s^2).
      const double eps = 1e-6;
      for (int k = 0; k < 100; ++k) {
        const double t = test::uniform(rng, 0.0, 2.0 * g.getPeriod());
        const FootReference r = ref(t);
        if (r.phase.elapsed < 1e-4 || r.phase.remaining < 1e-4) continue;
        const FootReference rp = ref(t + eps), rm = ref(t - eps);
        ASSERT_EQ(rp.phase.swing, r.phase.swing);
        ASSERT_EQ(rm.phase.swing, r.phase.swing);
        EXPECT_LE((r.v - (rp.p - rm.p) / (2 * eps)).norm(), 1e-6) << "leg " << leg << " t " << t;
        EXPECT_LE((r.a - (rp.v - rm.v) / (2 * eps)).norm(), 1e-6) << "leg " << leg << " t " << t;
        // Position against the documented formula (stance: straight line at -v from
        // +l_s/2 to -l_s/2 about p_nom). Same arithmetic, rounding only: 1e-12 m.
        const Vec3 p_doc =
            r.phase.swing
                ? swingFormula(c.p_nom, c.v, T_sw, T_st, c.h_s, r.phase.progress)
                : Vec3(c.p_nom + 0.5 * T_st * vh - r.phase.elapsed * vh);
        EXPECT_LE((r.p - p_doc).norm(), 1e-12) << "leg " << leg << " t " << t;
      }
      // Continuity at lift-off and touchdown: C2 by design, so across t_e -+ 1e-7 s the
      // position changes by |v| dt ~ 1e-7, the velocity by |a| dt ~ 1e-5, and the
      // acceleration by the jerk step (<= 60 pi h_s / T_sw^3 ~ 2e3 m/s^3) x dt ~ 2e-4.
      // Tolerances 1e-5 m, 1e-4 m/s, 1e-2 m/s^2; a real step (e.g. sigma' != 0 at the
      // ends, or a sign error in the -v T_sw (s - sigma) term) is O(0.1-10).
      for (int n = 0; n < 2; ++n) {
        const double lo = g.findLiftoffTime(leg, n);
        for (const double te : {lo, lo + T_sw}) {
          const FootReference a = ref(te - 1e-7), b = ref(te + 1e-7);
          EXPECT_NE(a.phase.swing, b.phase.swing) << "leg " << leg << " t " << te;
          EXPECT_LE((a.p - b.p).norm(), 1e-5) << "leg " << leg << " t " << te;
          EXPECT_LE((a.v - b.v).norm(), 1e-4) << "leg " << leg << " t " << te;
          EXPECT_LE((a.a - b.a).norm(), 1e-2) << "leg " << leg << " t " << te;
          // The foot is still in World at both ends: velocity in H = -v, acceleration 0.
          EXPECT_LE((a.v + vh).norm(), 1e-4);
          EXPECT_LE(a.a.norm(), 1e-2);
        }
        // Apex: at mid-swing z = z_nom + h_s, and xy = p_nom (symmetric ellipse).
        const FootReference mid = ref(lo + 0.5 * T_sw);
        ASSERT_TRUE(mid.phase.swing);
        EXPECT_NEAR(mid.p.z(), c.p_nom.z() + c.h_s, 1e-12);
        EXPECT_NEAR(mid.p.x(), c.p_nom.x(), 1e-12);
        EXPECT_NEAR(mid.p.y(), c.p_nom.y(), 1e-12);
        EXPECT_NEAR(mid.v.z(), 0.0, 1e-9);
        // ... and it is the highest point of the swing.
        for (int i = 1; i < 50; ++i) {
          EXPECT_LE(ref(lo + i * T_sw / 50).p.z(), mid.p.z() + 1e-12);
        }
        // Touchdown at p_nom + l_s/2 (l_s = v T_st), lift-off at p_nom - l_s/2.
        const Vec3 half = 0.5 * T_st * vh;
        EXPECT_LE((ref(lo + T_sw).p - (c.p_nom + half)).norm(), 1e-12);
        EXPECT_LE((ref(lo + T_sw - 1e-9).p - (c.p_nom + half)).norm(), 1e-8);
        EXPECT_LE((ref(lo + 1e-9).p - (c.p_nom - half)).norm(), 1e-8);
      }
    }
  }
}

// 13. Joint reference: consistent with the leg kinematics and with its own time derivatives.
class JointRef : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Robots, JointRef, ::testing::ValuesIn(test::robotNames()),
                         [](const auto& info) { return info.param; });

TEST_P(JointRef, MapsToFootMotionAndMatchesTimeDerivatives) {
  const auto model = test::robot(GetParam());
  const GaitSchedule g(findGaitSequence("trot"), 1.4, 0.65);
  const double h_s = 0.1;
  const Vec3 v(0.4, 0.1, 0.0);
  // A tight IK tolerance makes q(t) smooth to ~1e-11 rad so that it can be differentiated
  // numerically (the default 1e-7 m would leave ~3e-7 rad of noise).
  IkSettings ik;
  ik.tolerance = 1e-11;
  ik.max_iterations = 200;
  const Vec12 q_nom = model->getNominalJointAngles();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegKinematics& kin = model->legKinematics(leg);
    const Vec3 p_nom = model->getNominalFootPositions()[leg];
    const Vec3 qn = q_nom.segment<3>(3 * leg);
    auto jref = [&](double t, const Vec3& seed) {
      return calcJointReference(kin, leg, calcFootReference(g, h_s, leg, t, p_nom, v), seed, qn,
                                ik);
    };
    const double lo = g.findLiftoffTime(leg, 0);
    Vec3 seed = qn;
    for (int i = 0; i <= 40; ++i) {
      const double t = lo + (i + 0.5) * g.getPeriod() / 41;  // swing and stance
      const FootReference fr = calcFootReference(g, h_s, leg, t, p_nom, v);
      const JointReference jr = calcJointReference(kin, leg, fr, seed, qn, ik);
      seed = jr.q;
      // Mapped back through the kinematics: FK(q) = p, J qd = v, J qdd + Jdot qd = a.
      // Linear solves with cond(J) ~ 10: rounding ~1e-14; tolerance 1e-8 (m, m/s, m/s^2).
      const Mat3 J = kin.calcFootJacobian(jr.q);
      EXPECT_LE((kin.calcFootPosition(jr.q) - fr.p).norm(), 1e-8) << "leg " << leg << " t " << t;
      EXPECT_LE((J * jr.qd - fr.v).norm(), 1e-8) << "leg " << leg << " t " << t;
      EXPECT_LE((J * jr.qdd + kin.calcFootBiasAcceleration(jr.q, jr.qd) - fr.a).norm(), 1e-8)
          << "leg " << leg << " t " << t;
      for (int j = 0; j < 3; ++j) {
        EXPECT_GE(jr.q[j], kin.lower()[j]);
        EXPECT_LE(jr.q[j], kin.upper()[j]);
      }
      // Time derivatives by central differences (step 1e-5 s): IK noise ~1e-11 rad / 1e-5
      // = 1e-6 rad/s; truncation eps^2 |q'''| / 6 with |q'''| <~ 1e4 rad/s^3 -> 2e-7. qdd is
      // differenced from qd (itself smooth to ~1e-10). Tolerance 1e-4 x max(1, |value|).
      if (!fr.phase.swing || fr.phase.elapsed < 1e-4 || fr.phase.remaining < 1e-4) continue;
      const double eps = 1e-5;
      const JointReference jp = jref(t + eps, jr.q), jm = jref(t - eps, jr.q);
      const Vec3 qd_fd = (jp.q - jm.q) / (2 * eps);
      const Vec3 qdd_fd = (jp.qd - jm.qd) / (2 * eps);
      EXPECT_LE((qd_fd - jr.qd).norm(), 1e-4 * std::max(1.0, jr.qd.norm()))
          << "leg " << leg << " t " << t;
      EXPECT_LE((qdd_fd - jr.qdd).norm(), 1e-4 * std::max(1.0, jr.qdd.norm()))
          << "leg " << leg << " t " << t;
    }
  }
  // Out of reach: a foot reference 2 m below the hip throws InputError.
  FootReference far;
  far.p = model->legKinematics(LF).getHipPosition() - Vec3(0, 0, 2.0);
  EXPECT_THROW(calcJointReference(model->legKinematics(LF), LF, far, q_nom.head<3>(),
                                  q_nom.head<3>()),
               InputError);
  // Without throwing: the closest reachable pose, at rest. The leg then points straight
  // down as far as its joint ranges allow, so the foot is nearer the target than at the
  // nominal pose; the joints are inside their limits.
  far.v = Vec3(0.3, 0.0, -0.2);
  JointReference jr;
  std::string why;
  EXPECT_FALSE(tryCalcJointReference(model->legKinematics(LF), LF, far, q_nom.head<3>(),
                                     q_nom.head<3>(), IkSettings{}, jr, &why));
  EXPECT_NE(why.find("out of reach"), std::string::npos) << why;
  EXPECT_EQ(jr.qd, Vec3::Zero());
  EXPECT_EQ(jr.qdd, Vec3::Zero());
  const LegKinematics& kin = model->legKinematics(LF);
  EXPECT_LT((kin.calcFootPosition(jr.q) - far.p).norm(),
            (kin.calcFootPosition(q_nom.head<3>()) - far.p).norm() - 0.1);
  const Vec12 lo = model->getJointLowerLimits(), hi = model->getJointUpperLimits();
  for (int j = 0; j < 3; ++j) {
    EXPECT_GE(jr.q[j], lo[j] - 1e-9);
    EXPECT_LE(jr.q[j], hi[j] + 1e-9);
  }
}

// The joint reference's singularity test: the smallest singular value of the foot Jacobian
// must exceed 1e-4 m/rad. The leg is the robot's LF with its knee range widened to all
// angles (URDF ranges stop short of the straight knee). At the knee angle where hip, knee
// and foot line up (found by minimising sigma_min, to ~1e-9 rad) the target is refused and
// the message names sigma_min; 0.05 rad away (sigma_min ~1e-2 m/rad) it is accepted; and on
// both sides of the threshold (sigma_min = 1e-4 x (1 -+ 2 %)) the decision is the
// definition's, with sigma_min from the SVD.
TEST_P(JointRef, RefusesASingularLegAndDecidesAtTheThreshold) {
  const auto model = test::robot(GetParam());
  LegDesc desc = model->description().legs[LF];
  desc.joints[2].lower = -3.1;
  desc.joints[2].upper = 3.1;
  const LegKinematics kin(desc);
  const Vec3 q_nom = model->getNominalJointAngles().head<3>();
  auto pose = [&](double knee) { return Vec3(q_nom[0], q_nom[1], knee); };
  auto sigmaMin = [&](double knee) {
    return Eigen::JacobiSVD<Mat3>(kin.calcFootJacobian(pose(knee))).singularValues()[2];
  };
  // The straight knee: the grid's smallest sigma_min, refined by golden section.
  double best = 0.0;
  for (double k = -3.0; k <= 3.0; k += 1e-3) {
    if (sigmaMin(k) < sigmaMin(best)) best = k;
  }
  double a = best - 1e-3, b = best + 1e-3;
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (sigmaMin(c) < sigmaMin(d)) {
      b = d;
    } else {
      a = c;
    }
  }
  const double straight = 0.5 * (a + b);
  ASSERT_LT(sigmaMin(straight), 1e-6) << "the leg has a straight-knee singularity";
  auto decide = [&](double knee, std::string* why) {
    FootReference ref;
    ref.p = kin.calcFootPosition(pose(knee));
    JointReference jr;
    // Seeded at the pose itself: the IK returns it, so J is the one at `knee`.
    return tryCalcJointReference(kin, LF, ref, pose(knee), pose(knee), IkSettings{}, jr, why);
  };
  std::string why;
  EXPECT_FALSE(decide(straight, &why));
  EXPECT_NE(why.find("singular at the foot target"), std::string::npos) << why;
  EXPECT_TRUE(decide(straight + 0.05, nullptr));
  EXPECT_TRUE(decide(straight - 0.05, nullptr));
  // Knee angles where sigma_min crosses 1e-4 (by bisection on each side), then 2 % off.
  for (double side : {-1.0, 1.0}) {
    double lo = straight, hi = straight + side * 0.05;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (sigmaMin(mid) < 1e-4 ? lo : hi) = mid;
    }
    const double k_in = straight + 0.98 * (lo - straight);
    const double k_out = straight + 1.02 * (lo - straight);
    ASSERT_LT(sigmaMin(k_in), 1e-4);
    ASSERT_GT(sigmaMin(k_out), 1e-4);
    EXPECT_FALSE(decide(k_in, nullptr)) << "sigma_min " << sigmaMin(k_in);
    EXPECT_TRUE(decide(k_out, nullptr)) << "sigma_min " << sigmaMin(k_out);
  }
}

// The World swing path (calcSwingPath): ends at rest on the two footholds, apex h above the
// chord midpoint at mid-swing, and v, a the time derivatives of p (central differences,
// step 1e-6 s: truncation <~ 2e-9, rounding 1e-10; tolerance 1e-6).
TEST(Swing, WorldPathEndsAtRestApexAndDerivatives) {
  const Vec3 L(0.1, -0.2, 0.02), T(0.45, -0.15, 0.17);
  const double h = 0.12, Tsw = 0.3;
  for (double s : {0.0, 1.0}) {
    const FootReference r = calcSwingPath(L, T, h, s, Tsw);
    EXPECT_NEAR((r.p - (s == 0.0 ? L : T)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.v.norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.a.norm(), 0.0, 1e-12);
  }
  const FootReference mid = calcSwingPath(L, T, h, 0.5, Tsw);
  EXPECT_NEAR((mid.p - (0.5 * (L + T) + h * Vec3::UnitZ())).norm(), 0.0, 1e-12);
  const double eps = 1e-6;
  for (double s = 0.03; s < 1.0; s += 0.07) {
    auto at = [&](double t) { return calcSwingPath(L, T, h, t / Tsw, Tsw); };
    const double t = s * Tsw;
    const FootReference r = at(t);
    EXPECT_NEAR((r.v - (at(t + eps).p - at(t - eps).p) / (2 * eps)).norm(), 0.0, 1e-6) << s;
    EXPECT_NEAR((r.a - (at(t + eps).v - at(t - eps).v) / (2 * eps)).norm(), 0.0, 1e-6) << s;
  }
}

// A wall across the path: x in [x0, x1], height H, zero elsewhere.
class Wall final : public Terrain {
 public:
  Wall(double x0, double x1, double H) : x0_(x0), x1_(x1), H_(H) {}
  double findHeight(double x, double) const override { return x >= x0_ && x <= x1_ ? H_ : 0.0; }
  Vec3 findNormal(double, double) const override { return Vec3::UnitZ(); }

 private:
  double x0_, x1_, H_;
};

// Clearance of the foot sphere over the wall along the path (exact point-to-rectangle
// distance in the x-z plane, the path being straight in y).
double wallClearance(const Vec3& L, const Vec3& T, double h, double x0, double x1, double H,
                     double r) {
  double d = 1e9;
  for (int k = 0; k <= 4000; ++k) {
    const Vec3 p = calcSwingPath(L, T, h, k / 4000.0, 0.3).p;
    const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
    const bool inside = dx == 0.0 && p.z() <= H;
    d = std::min(d, inside ? p.z() - H : std::hypot(dx, std::max(0.0, p.z() - H)));
  }
  return d - r;
}

// calcSwingApexHeight against the geometry: with the returned apex the sphere clears a wall
// by the requested clearance (to 5 mm: the terrain is sampled every 1 cm, the footprint at
// 5 points) and is at most 40 % above the exact minimum for walls away from the footholds (the footprint test is a square
// of half-side r + clearance around the sphere's clearance disc); on flat ground the apex is h_s; stepping onto a
// step the edge is cleared; the cap holds.
TEST(Swing, ApexHeightClearsWallsAndIsNotLarger) {
  const double r = 0.02, hs = 0.08, clearance = 0.03;
  const Vec3 L(0.0, 0.0, r), T(0.36, 0.0, r);
  EXPECT_DOUBLE_EQ(calcSwingApexHeight(FlatTerrain(0.0), L, T, r, hs, clearance, 1.0), hs);
  struct Case {
    double x0, x1, H;
  };
  for (const Case& c : {Case{0.10, 0.14, 0.15}, Case{0.20, 0.28, 0.12}, Case{0.05, 0.31, 0.10}}) {
    const Wall wall(c.x0, c.x1, c.H);
    const double h = calcSwingApexHeight(wall, L, T, r, hs, clearance, 1.0);
    EXPECT_GT(h, hs);
    EXPECT_GE(wallClearance(L, T, h, c.x0, c.x1, c.H, r), clearance - 0.005) << c.x0;
    if (c.x0 - L.x() < 0.1 || T.x() - c.x1 < 0.1) continue;  // minimum only for inner walls
    // Not much higher than needed: the exact smallest apex (bisection on the clearance).
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 50; ++it) {
      const double m = 0.5 * (lo + hi);
      (wallClearance(L, T, m, c.x0, c.x1, c.H, r) >= clearance ? hi : lo) = m;
    }
    std::printf("[ info ] wall [%.2f, %.2f] x %.2f m: apex %.4f m, exact minimum %.4f m\n", c.x0,
                c.x1, c.H, h, hi);
    EXPECT_LE(h, 1.4 * hi) << c.x0;
  }
  // Onto a step (the target's own surface is no obstacle) and the cap.
  const Wall step(0.30, 10.0, 0.15);
  const Vec3 T_up(0.36, 0.0, 0.15 + r);
  const double h_up = calcSwingApexHeight(step, L, T_up, r, hs, clearance, 1.0);
  EXPECT_GE(wallClearance(L, T_up, h_up, 0.30, 0.30, 0.15, r), clearance - 0.005);  // edge
  EXPECT_LT(wallClearance(L, T_up, 0.85 * h_up, 0.30, 0.30, 0.15, r), clearance);
  EXPECT_DOUBLE_EQ(calcSwingApexHeight(Wall(0.1, 0.2, 2.0), L, T, r, hs, clearance, 0.3), 0.3);
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

// The smallest duty factor that keeps one swing group in the air at a time, checked against
// the schedule itself: at that D_f (and above) no instant of the cycle has legs of two phase
// offsets swinging; 0.02 below it some instant has.
TEST(GaitSupport, SmallestSupportingDutyFactor) {
  const std::map<std::string, double> expected{{"trot", 0.5}, {"pace", 0.5}, {"bound", 0.5},
                                               {"crawl", 0.75}};
  for (const auto& [name, df] : expected) {
    const GaitSequence seq = findGaitSequence(name);
    EXPECT_NEAR(calcSmallestSupportingDutyFactor(seq), df, 1e-12) << name;
    auto worstSupport = [&](double duty) {  // fewest stance legs over a sampled cycle
      const GaitSchedule g(seq, 1.0, duty);
      int fewest = kNumLegs;
      for (int i = 0; i < 4000; ++i) {
        int stance = 0;
        for (int leg = 0; leg < kNumLegs; ++leg) stance += !g.findLegPhase(leg, (i + 0.5) / 4000.0).swing;
        fewest = std::min(fewest, stance);
      }
      return fewest;
    };
    const int design = name == "crawl" ? 3 : 2;
    EXPECT_GE(worstSupport(df + 1e-6), design) << name;
    EXPECT_GE(worstSupport(std::min(0.99, df + 0.1)), design) << name;
    EXPECT_LT(worstSupport(df - 0.02), design) << name;
  }
  // Groups not evenly spaced: the smallest gap binds.
  EXPECT_NEAR(calcSmallestSupportingDutyFactor({"custom", {0.0, 0.3, 0.3, 0.0}}), 0.7, 1e-12);
  // A rollout refuses a duty factor below it, naming the smallest that works.
  ControllerSettings cs;
  cs.gait.sequence = "crawl";
  cs.gait.duty_factor = 0.6;
  const std::string error = findControllerSettingsError(cs, ControlConfiguration{});
  EXPECT_NE(error.find("gait.duty_factor >= 0.75"), std::string::npos) << error;
  cs.gait.duty_factor = 0.75;
  EXPECT_EQ(findControllerSettingsError(cs, ControlConfiguration{}), "");
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

// Scaled defaults: the reference robot (HyQReal) gets the values it was tuned with, bit for
// bit; another robot gets them moved by dynamic similarity, value_ref (m / 130 kg)^b
// (L / 0.74 m)^a to 3 significant digits, with its mass and leg length (HFE to KFE plus KFE
// to foot centre) read here from the description; numbers given stay.
TEST(ScaledDefaults, ReferenceRobotKeepsItsValuesOthersScaleByDynamicSimilarity) {
  const ControllerSettings ref = test::settingsFor(*test::robot("hyqreal"));
  EXPECT_EQ(ref.task_rate, 250.0);
  EXPECT_EQ(ref.mpc.rate, 25.0);
  EXPECT_EQ(ref.gait.step_frequency, 1.4);
  EXPECT_EQ(ref.gait.step_height, 0.10);
  EXPECT_EQ(ref.legs.swing_frequency, 40.0);
  EXPECT_EQ(ref.legs.stance_kp, 60.0);
  EXPECT_EQ(ref.legs.stance_kd, 4.0);
  EXPECT_EQ(ref.mapper.f_min, 10.0);
  EXPECT_EQ(ref.mapper.f_max, 2000.0);
  EXPECT_EQ(ref.mpc.weight_input, 1e-9);

  const auto hyq = test::robot("hyq");
  double L = 0.0;
  for (const LegDesc& leg : hyq->description().legs) {
    L += 0.25 * (leg.joints[2].X_PJ.translation().norm() + leg.p_LF.norm());
  }
  EXPECT_NEAR(L, 0.35 + 0.341, 1e-12);  // HyQ's thigh and shank lengths
  const double m = hyq->getTotalMass();
  auto scaled = [&](double value, double b, double a) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2e", value * std::pow(m / 130.0, b) * std::pow(L / 0.74, a));
    return std::strtod(text, nullptr);
  };
  ControllerSettings given;
  given.legs.stance_kd = 7.0;  // a number overrides its scaled default
  const ControllerSettings s = test::settingsFor(*hyq, given);
  EXPECT_EQ(s.gait.step_frequency, scaled(1.4, 0, -0.5));
  EXPECT_EQ(s.gait.step_height, scaled(0.10, 0, 1));
  EXPECT_EQ(s.legs.swing_frequency, scaled(40, 0, -0.5));
  EXPECT_EQ(s.legs.stance_kp, scaled(60, 1, 1));
  EXPECT_EQ(s.legs.stance_kd, 7.0);
  EXPECT_EQ(s.mapper.f_min, scaled(10, 1, 0));
  EXPECT_EQ(s.mapper.f_max, scaled(2000, 1, 0));
  EXPECT_EQ(s.mpc.weight_input, scaled(1e-9, -2, 0));
  EXPECT_EQ(s.task_rate, 250.0);  // (0.74 / 0.691)^2 = 1.15 is nearest to 1 of 1, 2, 4
  EXPECT_EQ(s.mpc.rate, 25.0);
  // The swing PD keeps its frequency ratio to the stepping: both scale as sqrt(g / L).
  EXPECT_NEAR(s.legs.swing_frequency / s.gait.step_frequency, 40.0 / 1.4, 0.02 * 40.0 / 1.4);
}

// An `auto` input weight is raised as (dt_ref / dt_s)^2 where the MPC samples finer than the
// thesis' N = 20 over two cycles (dt_ref = 1 / (10 f_s)); coarser sampling and a number keep it.
TEST(ScaledDefaults, AutoInputWeightRisesWithFinerSampling) {
  const Model& model = *test::robot("hyqreal");
  auto weight = [&](int samples, int cycles, double sample_time = 0.0, double given = kAuto) {
    ControllerSettings cs;
    cs.mpc.samples = samples;
    cs.mpc.horizon_cycles = cycles;
    cs.mpc.sample_time = sample_time;
    cs.mpc.weight_input = given;
    return test::settingsFor(model, cs).mpc.weight_input;
  };
  EXPECT_EQ(weight(20, 2), 1e-9);
  EXPECT_EQ(weight(10, 2), 1e-9);                 // coarser: unchanged
  EXPECT_NEAR(weight(160, 2), 64e-9, 1e-21);      // 8 times finer
  EXPECT_NEAR(weight(80, 3), 1e-9 * (80.0 / 30.0) * (80.0 / 30.0), 1e-21);
  EXPECT_NEAR(weight(20, 1), 4e-9, 1e-21);        // half the horizon, same N
  // mpc.sample_time: N = round(horizon / dt_s), dt_s = horizon / N (2 cycles at 1.4 Hz / 100).
  EXPECT_NEAR(weight(20, 2, 2.0 / 1.4 / 100.0), 25e-9, 1e-21);
  EXPECT_EQ(weight(160, 2, 0.0, 1e-9), 1e-9);     // a number stays
  // The thesis sampling keeps every robot's scaled K exactly (HyQ: its own step frequency).
  const Model& hyq = *test::robot("hyq");
  ControllerSettings cs;
  const ControllerSettings resolved = test::settingsFor(hyq, cs);
  EXPECT_EQ(calcInputWeightSamplingFactor(resolved), 1.0);
}

}  // namespace
}  // namespace trotlab
