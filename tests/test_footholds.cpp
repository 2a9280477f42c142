// Foothold evaluation (thesis 4.2.2): each criterion on constructed maps, kinematics against
// the numeric IK, the optimal foothold against brute force, invariance and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "control/footholds/foothold_evaluation.hpp"
#include "control/gait/swing.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "control/trunk/workspace.hpp"
#include "core/error.hpp"
#include "terrain/scenario.hpp"
#include <yaml-cpp/yaml.h>
#include "test_util.hpp"

namespace trotlab {
namespace {

using test::robot;

constexpr int kN = 15, kC = 7;

// A leg standing on flat ground at z = 0 with the nominal foothold at the origin: the map
// in its hip frame (flat at the ground), heights editable.
struct LegMap {
  std::shared_ptr<const Model> model;
  int leg;
  Vec3 hip;
  FootholdMap map;
  LegMap(const std::string& name = "hyq", int leg_ = LF) : model(robot(name)), leg(leg_) {
    hip = calcNominalHipPosition(*model, leg, Vec3::Zero(), 0.0);
    map = extractFootholdMap(FlatTerrain(0.0), hip, 0.0, Vec2::Zero());
  }
  double& z(int i, int j) { return map.heights[i * kN + j]; }
  double ground() const { return -hip.z(); }  // ground height in the hip frame
};

FootholdEvaluationSettings allReasons(int margin = 3) {
  FootholdEvaluationSettings s;
  s.margin = margin;
  s.all_reasons = 1;
  return s;
}

TEST(Footholds, NominalHipPutsTheCentreCellUnderTheNominalFoot) {
  for (const auto& name : test::robotNames()) {
    LegMap st(name);
    const Vec3 p = st.map.cellPoint(kC, kC);
    const Vec3 foot_B = st.model->getNominalFootPositions()[LF];
    const Vec3 hip_B = st.model->legKinematics(LF).getHipPosition();
    EXPECT_NEAR((p + Vec3(0, 0, st.model->description().legs[LF].foot_radius) -
                 (foot_B - hip_B)).norm(), 0.0, 1e-12);
  }
}

TEST(Footholds, FlatMapAllFeasibleWithinReachAndOptimalIsNominal) {
  for (const auto& name : test::robotNames()) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      LegMap st(name, leg);
      // A tolerance off the 1 mm grid: with round radii a sphere's reach can end exactly on
      // a column's edge, where the two computations may round to different sides.
      FootholdEvaluationSettings s = allReasons();
      s.collision_tolerance = 0.00213;
      const FootholdEvaluator ev(*st.model, leg, s);
      EXPECT_TRUE(ev.usesClosedFormIk());
      const FootholdEvaluation e = ev.evaluate(st.map);
      for (int i = 0; i < kN; ++i) {
        for (int j = 0; j < kN; ++j) {
          const Vec3 T = st.map.cellPoint(i, j) + Vec3(0, 0, ev.getFootRadius());
          const bool reach = ev.calcReach(T + ev.getHipInTrunk());
          EXPECT_EQ(e.reason(i, j), reach ? 0 : kKinematics) << name << " leg " << leg << " cell "
                                                             << i << "," << j;
          EXPECT_EQ(e.roughness[i * kN + j], 0.0);
        }
      }
      EXPECT_TRUE(e.found);
      EXPECT_EQ(e.optimal_row, kC);
      EXPECT_EQ(e.optimal_col, kC);
      EXPECT_NEAR(e.p_W_optimal.norm(), 0.0, 1e-12);  // the nominal foothold, World
    }
  }
}

TEST(Footholds, StepDiscardsExactlyTheCellsWithinTheMarginOfTheEdge) {
  for (int margin : {1, 2, 3, 5}) {
    LegMap st;
    for (int i = 0; i < kN; ++i)
      for (int j = 10; j < kN; ++j) st.z(i, j) += 0.10;  // edge between columns 9 and 10
    const FootholdEvaluation e =
        FootholdEvaluator(*st.model, LF, allReasons(margin)).evaluate(st.map);
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kN; ++j) {
        const bool near = j >= 10 - margin && j <= 9 + margin;
        EXPECT_EQ((e.reason(i, j) & kRoughness) != 0, near)
            << "margin " << margin << " cell " << i << "," << j;
      }
    }
  }
  // A low step (1 cm, below the foot radius) is not rough.
  LegMap st;
  for (int i = 0; i < kN; ++i)
    for (int j = 10; j < kN; ++j) st.z(i, j) += 0.01;
  const FootholdEvaluation e = FootholdEvaluator(*st.model, LF, allReasons()).evaluate(st.map);
  for (int k = 0; k < kN * kN; ++k) EXPECT_EQ(e.reasons[k] & kRoughness, 0) << k;
}

TEST(Footholds, TiltedPlaneRoughnessIsItsSlope) {
  LegMap st;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) st.z(i, j) += 0.3 * j * 0.02;
  const FootholdEvaluation e = FootholdEvaluator(*st.model, LF, allReasons()).evaluate(st.map);
  // Interior cell: half the edges have slope 0.3, half 0: mean 0.15 + std 0.15.
  EXPECT_NEAR(e.roughness[kC * kN + kC], 0.3, 1e-9);
  EXPECT_EQ(e.reason(kC, kC) & kRoughness, 0);  // 0.3 < 0.52 (HyQ)
}

TEST(Footholds, GapNarrowerThanTheFootIsDiscarded) {
  for (int margin : {0, 3}) {
    LegMap st;
    for (int i = 0; i < kN; ++i) st.z(i, 10) -= 0.10;  // one cell (2 cm) wide, 10 cm deep
    const FootholdEvaluation e =
        FootholdEvaluator(*st.model, LF, allReasons(margin)).evaluate(st.map);
    for (int i = 0; i < kN; ++i) EXPECT_FALSE(e.isFeasible(i, 10)) << "margin " << margin;
    if (margin == 0) {
      EXPECT_NE(e.reason(kC, 10) & (kFootCollision | kLegCollision), 0);
      EXPECT_TRUE(e.isFeasible(kC, kC));
    }
  }
}

TEST(Footholds, KinematicLimitsAgreeWithNumericIkOnEveryCell) {
  IkSettings ik;
  for (const auto& name : test::robotNames()) {
    for (int leg : {LF, RH}) {
      const auto model = robot(name);
      const FootholdEvaluator ev(*model, leg, allReasons());
      const LegKinematics& kin = model->legKinematics(leg);
      const Vec3 qn = model->description().legs[leg].q_nominal;
      int mixed = 0, checked = 0;
      for (double dz : {-0.25, 0.0, 0.08, 0.12, 0.16, 0.2}) {
        for (double pitch : {0.0, 0.25}) {
          LegMap st(name, leg);
          for (double& z : st.map.heights) z -= dz;  // ground further below the hip
          FootholdQuery q;
          q.R_HB = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
          const FootholdEvaluation e = ev.evaluate(st.map, q);
          int reach_count = 0;
          for (int i = 0; i < kN; ++i) {
            for (int j = 0; j < kN; ++j) {
              const Vec3 T = st.map.cellPoint(i, j) + Vec3(0, 0, ev.getFootRadius());
              const Vec3 p_B = q.R_HB.transpose() * T + ev.getHipInTrunk();
              const IkResult r = solveLegIk(kin, p_B, qn, qn, ik);
              EXPECT_EQ((e.reason(i, j) & kKinematics) == 0, r.success)
                  << name << " leg " << leg << " dz " << dz << " pitch " << pitch << " cell "
                  << i << "," << j << " ik error " << r.error;
              if (r.success) {
                ++reach_count;
                Vec3 knee;
                ASSERT_TRUE(ev.calcReach(p_B, &knee));
                EXPECT_NEAR((knee - kin.calcLegFrames(r.q).o_B[2]).norm(), 0.0, 1e-6);
              }
              ++checked;
            }
          }
          if (reach_count > 0 && reach_count < kN * kN) ++mixed;
        }
      }
      EXPECT_GT(mixed, 0) << name << ": no map at the workspace boundary";
      EXPECT_EQ(checked, 6 * 2 * kN * kN);
    }
  }
}

TEST(Footholds, WallInFrontOfTheLiftoffPointIsAFrontalCollision) {
  LegMap st;
  // Lift-off at column 0 (centre - 14 cm); a wall 15 cm high on columns 5-6, all rows.
  for (int i = 0; i < kN; ++i)
    for (int j = 5; j <= 6; ++j) st.z(i, j) += 0.15;
  FootholdEvaluationSettings s = allReasons(0);
  const FootholdEvaluation low = FootholdEvaluator(*st.model, LF, s).evaluate(st.map);
  for (int j = 8; j < kN; ++j) EXPECT_NE(low.reason(kC, j) & kFootCollision, 0) << j;
  for (int j = 0; j <= 2; ++j) EXPECT_EQ(low.reason(kC, j) & kFootCollision, 0) << j;
  // Stepping high enough clears it.
  s.step_height = 0.30;
  const FootholdEvaluation high = FootholdEvaluator(*st.model, LF, s).evaluate(st.map);
  for (int j = 8; j < kN; ++j) EXPECT_EQ(high.reason(kC, j) & kFootCollision, 0) << j;
  // Without the wall nothing collides.
  LegMap flat;
  const FootholdEvaluation none = FootholdEvaluator(*flat.model, LF, s).evaluate(flat.map);
  for (auto r : none.reasons) EXPECT_EQ(r & (kFootCollision | kLegCollision), 0);
}

// A controller knows where the foot stands: a lift-off point off the map (18 cm behind the
// centre, on the ground) with its true height turns stepping onto a 15 cm platform that
// fills the map into frontal collisions at the platform's front cells; with the height
// of the nearest map cell (the platform top, the default) the same swing starts at the
// platform's height and nothing collides.
TEST(Footholds, LiftoffHeightOffTheMapIsUsed) {
  LegMap st;
  for (double& z : st.map.heights) z += 0.15;
  FootholdEvaluationSettings s = allReasons(0);
  const FootholdEvaluator ev(*st.model, LF, s);
  FootholdQuery q;
  q.liftoff = Vec2(st.map.centre.x() - 0.18, st.map.centre.y());
  const FootholdEvaluation top = ev.evaluate(st.map, q);
  for (int j = 0; j < kN; ++j) EXPECT_EQ(top.reason(kC, j) & kFootCollision, 0) << j;
  q.liftoff_height = st.ground();
  const FootholdEvaluation ground = ev.evaluate(st.map, q);
  for (int j = 0; j <= 2; ++j) EXPECT_NE(ground.reason(kC, j) & kFootCollision, 0) << j;
  q.liftoff_height = std::nan("");
  EXPECT_THROW(ev.evaluate(st.map, q), InputError);
}

TEST(Footholds, TallBarAtShinHeightNextToTheCandidateIsALegCollision) {
  for (const auto& name : test::robotNames()) {
    LegMap st(name);
    const FootholdEvaluator ev(*st.model, LF, allReasons(0));
    const Vec3 T = st.map.cellPoint(kC, kC) + Vec3(0, 0, ev.getFootRadius());
    Vec3 knee_B;
    ASSERT_TRUE(ev.calcReach(T + ev.getHipInTrunk(), &knee_B));
    const Vec3 knee = knee_B - ev.getHipInTrunk();
    // The shin point 8 cm above the foot centre; the cell under it gets a bar up to it.
    const double t = 0.08 / (knee.z() - T.z());
    const Vec3 p = T + t * (knee - T);
    const int i = static_cast<int>(std::lround((p.y() - st.map.centre.y()) / 0.02)) + kC;
    const int j = static_cast<int>(std::lround((p.x() - st.map.centre.x()) / 0.02)) + kC;
    ASSERT_TRUE(i >= 0 && i < kN && j >= 0 && j < kN) << name;
    ASSERT_GE(std::abs(i - kC) + std::abs(j - kC), 2) << name << ": shin too close to the foot";
    EXPECT_EQ(ev.evaluate(st.map).reason(kC, kC), 0);
    st.z(i, j) = p.z();  // bar top at the tube axis
    const FootholdEvaluation e = ev.evaluate(st.map);
    EXPECT_NE(e.reason(kC, kC) & kLegCollision, 0) << name;
    EXPECT_FALSE(e.isFeasible(kC, kC));
    // A bar well below the tube is harmless for the stance (the foot stays clear too).
    st.z(i, j) = st.ground() + 0.02;
    const FootholdEvaluation e2 = ev.evaluate(st.map);
    EXPECT_EQ(e2.reason(kC, kC) & kLegCollision, 0) << name;
  }
}

// Random obstacle maps (boxes, gaps, steps) in the hip frame of HyQ's LF leg.
FootholdMap randomMap(const LegMap& st, std::mt19937& rng) {
  FootholdMap m = st.map;
  std::uniform_int_distribution<int> cell(0, kN - 1), kind(0, 3);
  std::uniform_real_distribution<double> hgt(-0.15, 0.25);
  const int obstacles = std::uniform_int_distribution<int>(0, 3)(rng);
  for (int o = 0; o < obstacles; ++o) {
    int i0 = cell(rng), i1 = cell(rng), j0 = cell(rng), j1 = cell(rng);
    if (i0 > i1) std::swap(i0, i1);
    if (j0 > j1) std::swap(j0, j1);
    const double dz = hgt(rng);
    const int k = kind(rng);
    for (int i = i0; i <= i1; ++i)
      for (int j = (k == 3 ? j0 : j0); j <= (k == 3 ? kN - 1 : j1); ++j)
        m.heights[i * kN + j] += dz;
  }
  return m;
}

TEST(Footholds, OptimalIsTheNearestFeasibleCell) {
  LegMap st;
  std::mt19937 rng(7);
  int none = 0, offcentre = 0, ties = 0;
  for (int margin : {0, 2, 3}) {
    const FootholdEvaluator ev(*st.model, LF, allReasons(margin));
    for (int trial = 0; trial < 150; ++trial) {
      const FootholdMap m = randomMap(st, rng);
      const FootholdEvaluation e = ev.evaluate(m);
      // Brute force: nearest, ties by the smaller sideways offset, then the lower index.
      int best = -1, best_k = -1;
      for (int k = 0; k < kN * kN; ++k) {
        if (!e.feasible[k]) continue;
        const int d = (k / kN - kC) * (k / kN - kC) + (k % kN - kC) * (k % kN - kC);
        if (best < 0 || d < best ||
            (d == best && std::abs(k / kN - kC) < std::abs(best_k / kN - kC))) {
          best = d;
          best_k = k;
        }
      }
      if (best < 0) {
        EXPECT_FALSE(e.found);
        EXPECT_EQ(e.optimal_row, kC);
        EXPECT_EQ(e.optimal_col, kC);
        ++none;
      } else {
        EXPECT_TRUE(e.found);
        EXPECT_TRUE(e.isFeasible(e.optimal_row, e.optimal_col));
        const int d = (e.optimal_row - kC) * (e.optimal_row - kC) +
                      (e.optimal_col - kC) * (e.optimal_col - kC);
        EXPECT_EQ(d, best);
        EXPECT_EQ(e.optimal_row * kN + e.optimal_col, best_k);
        if (d > 0) ++offcentre;
        for (int k = 0; k < kN * kN; ++k) {  // count maps where the tie rule decided
          const int dk = (k / kN - kC) * (k / kN - kC) + (k % kN - kC) * (k % kN - kC);
          if (e.feasible[k] && dk == best && k / kN != e.optimal_row) {
            ++ties;
            break;
          }
        }
      }
      EXPECT_NEAR((e.p_W_optimal - m.toWorld(m.cellPoint(e.optimal_row, e.optimal_col))).norm(),
                  0.0, 1e-12);
      for (int k = 0; k < kN * kN; ++k) EXPECT_EQ(e.feasible[k] == 1, e.reasons[k] == 0);
    }
  }
  EXPECT_GT(offcentre, 10);
  EXPECT_GT(ties, 0);  // the tie rule was exercised
  EXPECT_GT(none + offcentre, 0);
}

TEST(Footholds, EarlyOutsGiveTheSameFeasibleMask) {
  LegMap st;
  std::mt19937 rng(11);
  FootholdEvaluationSettings fast;
  const FootholdEvaluator a(*st.model, LF, allReasons()), b(*st.model, LF, fast);
  FootholdEvaluation ea, eb;
  for (int trial = 0; trial < 300; ++trial) {
    const FootholdMap m = randomMap(st, rng);
    a.evaluate(m, {}, ea);
    b.evaluate(m, {}, eb);
    EXPECT_EQ(ea.feasible, eb.feasible) << trial;
    EXPECT_EQ(ea.optimal_row * kN + ea.optimal_col, eb.optimal_row * kN + eb.optimal_col);
    for (int k = 0; k < kN * kN; ++k) EXPECT_EQ(eb.reasons[k] & ~ea.reasons[k], 0);
  }
}

// The collision criteria g_f and g_l by their definition (foothold_evaluation.hpp), with
// none of the evaluator's pruning (max filter, box maxima, low-sample ranges, tube pieces
// skipped, the tube clipped at the highest column): every sphere against every column.
// The knee comes from the evaluator's closed-form IK, checked against the numeric IK above.
struct NaiveCollisions {
  const FootholdEvaluator& ev;
  const FootholdMap& m;
  Mat3 R_HB;
  // A sphere of radius R at p (hip frame) penetrates a column of the map.
  bool sphere(const Vec3& p, double R) const {
    if (R <= 0.0) return false;
    const double half = 0.5 * m.resolution;
    for (int i = 0; i < m.cells; ++i) {
      for (int j = 0; j < m.cells; ++j) {
        const Vec3 c = m.cellPoint(i, j);
        const double dx = std::max(0.0, std::abs(p.x() - c.x()) - half);
        const double dy = std::max(0.0, std::abs(p.y() - c.y()) - half);
        const double d2 = dx * dx + dy * dy, dz = p.z() - c.z();
        if (d2 < R * R && (dz <= 0.0 || d2 + dz * dz < R * R)) return true;
      }
    }
    return false;
  }
  // The shin tube from the foot centre F (minus the foot sphere) to the knee K, spheres
  // evenly spaced at most shin_spacing apart in 4 cm pieces, as the file comment says.
  bool tube(const Vec3& F, const Vec3& K) const {
    const auto& s = ev.settings();
    const double r = ev.getFootRadius(), R = 0.5 * s.shin_diameter - s.collision_tolerance;
    const double len = (K - F).norm();
    if (!(len > r)) return false;
    const Vec3 u = (K - F) / len;
    const double l = len - r;
    const int pieces = std::max(1, static_cast<int>(std::ceil(l / 0.04)));
    const int per = std::max(1, static_cast<int>(std::ceil(l / pieces / s.shin_spacing)));
    for (int q = 0; q <= pieces * per; ++q)
      if (sphere(F + (r + l * q / (pieces * per)) * u, R)) return true;
    return false;
  }
  bool knee(const Vec3& p_hip, Vec3& K) const {
    Vec3 K_B;
    if (!ev.calcReach(R_HB.transpose() * p_hip + ev.getHipInTrunk(), &K_B)) return false;
    K = R_HB * (K_B - ev.getHipInTrunk());
    return true;
  }
  // kFootCollision | kLegCollision bits of cell (i, j), lift-off at the default point.
  std::uint8_t reasons(int i, int j) const {
    const auto& s = ev.settings();
    const double r = ev.getFootRadius();
    const Vec3 T = m.cellPoint(i, j) + Vec3(0, 0, r);
    const double c = 0.5 * (m.cells - 1);
    const Vec2 lift(m.centre.x() - s.liftoff_distance, m.centre.y());
    const int li = std::clamp(static_cast<int>(std::lround((lift.y() - m.centre.y()) / m.resolution + c)), 0, m.cells - 1);
    const int lj = std::clamp(static_cast<int>(std::lround((lift.x() - m.centre.x()) / m.resolution + c)), 0, m.cells - 1);
    const Vec3 L(lift.x(), lift.y(), m.height(li, lj) + r);
    std::uint8_t why = 0;
    Vec3 K;
    if (knee(T, K) && tube(T, K)) why |= kLegCollision;
    const int N = s.swing_samples;
    std::vector<int> shin_at;
    for (int q = 1; q <= s.shin_swing_samples; ++q)
      shin_at.push_back(static_cast<int>(std::lround(static_cast<double>(N) * q / (s.shin_swing_samples + 1))));
    for (int k = 1; k < N; ++k) {
      const double th = M_PI * k / N;
      const Vec3 p = L + (T - L) * (0.5 * (1.0 - std::cos(th))) + Vec3(0, 0, s.step_height * std::sin(th));
      if (sphere(p, r - s.collision_tolerance)) why |= kFootCollision;
      if (std::count(shin_at.begin(), shin_at.end(), k) && knee(p, K) && tube(p, K))
        why |= kLegCollision;
    }
    return why;
  }
};

TEST(Footholds, CollisionChecksAgreeWithANaiveReference) {
  std::mt19937 rng(5);
  int foot = 0, shin = 0, cells = 0;
  for (const auto& name : test::robotNames()) {
    for (int leg : {LF, RH}) {
      LegMap st(name, leg);
      // A tolerance off the 1 mm grid: with round radii a sphere's reach can end exactly on
      // a column's edge, where the two computations may round to different sides.
      FootholdEvaluationSettings s = allReasons();
      s.collision_tolerance = 0.00213;
      const FootholdEvaluator ev(*st.model, leg, s);
      for (int trial = 0; trial < 25; ++trial) {
        const FootholdMap m = randomMap(st, rng);
        FootholdQuery q;
        q.R_HB = Eigen::AngleAxisd(0.1 * (trial % 3 - 1), Vec3::UnitY()).toRotationMatrix();
        const FootholdEvaluation e = ev.evaluate(m, q);
        const NaiveCollisions naive{ev, m, q.R_HB};
        for (int i = 0; i < kN; ++i) {
          for (int j = 0; j < kN; ++j) {
            const std::uint8_t want = naive.reasons(i, j);
            ASSERT_EQ(e.reason(i, j) & (kFootCollision | kLegCollision), want)
                << name << " leg " << leg << " trial " << trial << " cell " << i << "," << j;
            foot += (want & kFootCollision) != 0;
            shin += (want & kLegCollision) != 0;
            ++cells;
          }
        }
      }
    }
  }
  // The maps exercise both criteria (neither is vacuous).
  EXPECT_GT(foot, cells / 20);
  EXPECT_GT(shin, cells / 50);
}

// A procedural terrain (ramps, a box, a trench), shifted by dz.
class TestTerrain final : public Terrain {
 public:
  explicit TestTerrain(double dz) : dz_(dz) {}
  double findHeight(double x, double y) const override {
    double z = 0.05 * std::sin(7.0 * x) * std::cos(5.0 * y);
    if (x > 0.05 && x < 0.12 && y > -0.1 && y < 0.04) z = 0.12;
    if (x > -0.09 && x < -0.06) z = -0.1;
    return z + dz_;
  }
  Vec3 findNormal(double, double) const override { return Vec3::UnitZ(); }

 private:
  double dz_;
};

TEST(Footholds, InvariantToAConstantHeightOffsetOfMapAndRobot) {
  const auto model = robot("hyq");
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec2 nominal(0.05, -0.03);
    const double yaw = 0.3;
    FootholdQuery q;
    q.R_HB = Eigen::AngleAxisd(0.1, Vec3::UnitY()).toRotationMatrix();
    const FootholdEvaluator ev(*model, leg, allReasons());
    const Vec3 hip0 = calcNominalHipPosition(*model, leg, Vec3(nominal.x(), nominal.y(), 0.0), yaw);
    const FootholdEvaluation e0 =
        ev.evaluate(extractFootholdMap(TestTerrain(0.0), hip0, yaw, nominal), q);
    int infeasible = 0;
    for (auto r : e0.reasons) infeasible += r != 0;
    EXPECT_GT(infeasible, 0);
    for (double dz : {0.37, -1.25, 12.5}) {
      const Vec3 hip = hip0 + Vec3(0, 0, dz);
      const FootholdEvaluation e =
          ev.evaluate(extractFootholdMap(TestTerrain(dz), hip, yaw, nominal), q);
      EXPECT_EQ(e.reasons, e0.reasons) << "dz " << dz;
      EXPECT_EQ(e.feasible, e0.feasible);
      EXPECT_NEAR((e.p_W_optimal - e0.p_W_optimal - Vec3(0, 0, dz)).norm(), 0.0, 1e-9);
    }
  }
}

TEST(Footholds, ExtractionSamplesCellCentresInTheYawedFrame) {
  const Vec3 hip(1.0, 2.0, 0.6);
  const Vec2 nominal(1.3, 1.8);
  const double yaw = 0.7;
  const TestTerrain t(0.0);
  const FootholdMap m = extractFootholdMap(t, hip, yaw, nominal);
  ASSERT_EQ(m.heights.size(), 225u);
  EXPECT_NEAR((m.toWorld(m.cellPoint(kC, kC)).head<2>() - nominal).norm(), 0.0, 1e-12);
  for (int i : {0, 3, 14}) {
    for (int j : {0, 9, 14}) {
      const Vec3 pw = m.toWorld(m.cellPoint(i, j));
      EXPECT_NEAR(pw.z(), t.findHeight(pw.x(), pw.y()), 1e-12);
      const Vec2 d = pw.head<2>() - nominal;
      // Column j runs along the heading (cos yaw, sin yaw), row i to its left.
      EXPECT_NEAR(d.dot(Vec2(std::cos(yaw), std::sin(yaw))), (j - kC) * 0.02, 1e-12);
      EXPECT_NEAR(d.dot(Vec2(-std::sin(yaw), std::cos(yaw))), (i - kC) * 0.02, 1e-12);
      EXPECT_NEAR((m.fromWorld(pw) - m.cellPoint(i, j)).norm(), 0.0, 1e-12);
    }
  }
}

// calcVerticalReach against the evaluation's closed-form reach (an IK independent of the
// numeric one it uses): 1 mm inside the returned heights the foot is reachable at every
// fore-aft offset -s/2, 0, s/2; 1 mm outside at least one offset is not.
TEST(Workspace, VerticalReachAgreesWithTheClosedFormReach) {
  const double stride = 0.2;
  for (const std::string& name : test::robotNames()) {
    const auto model = robot(name);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const FootholdEvaluator ev(*model, leg);
      ASSERT_TRUE(ev.usesClosedFormIk());
      const Vec3 p0 = model->getNominalFootPositions()[leg];
      const Vec2 reach = calcVerticalReach(model->legKinematics(leg), p0,
                                           model->getNominalJointAngles().segment<3>(3 * leg),
                                           stride);
      EXPECT_GT(reach.x(), 0.05) << name << " leg " << leg;
      EXPECT_GT(reach.y(), 0.05) << name << " leg " << leg;
      auto all = [&](double dz) {
        bool ok = true;
        for (double dx : {-0.5 * stride, 0.0, 0.5 * stride}) ok &= ev.calcReach(p0 + Vec3(dx, 0, dz));
        return ok;
      };
      EXPECT_TRUE(all(reach.x() - 1e-3)) << name << " leg " << leg;
      EXPECT_FALSE(all(reach.x() + 1e-3)) << name << " leg " << leg;
      EXPECT_TRUE(all(-reach.y() + 1e-3)) << name << " leg " << leg;
      EXPECT_FALSE(all(-reach.y() - 1e-3)) << name << " leg " << leg;
    }
  }
}

// The memoised reach is calcVerticalReach's value bit for bit, for each argument set (a
// second call, a load, another stride) and for another instance of the same robot, also
// when threads ask for it at the same time.
TEST(Workspace, MemoisedReachIsTheComputedOne) {
  const auto a = robot("hyqreal");
  const auto b = Model::load("hyqreal");  // another instance: its own entries
  ASSERT_NE(a->getInstanceId(), b->getInstanceId());
  FootLoad load;
  load.f_z = 0.5 * a->getTotalMass() * kGravity;
  load.tau_max = 0.95 * a->getJointEffortLimits().head<3>();
  for (const double stride : {0.2, 0.3}) {
    for (const FootLoad* l : {static_cast<const FootLoad*>(nullptr), static_cast<const FootLoad*>(&load)}) {
      const Vec2 ref = calcVerticalReach(a->legKinematics(LF), a->getNominalFootPositions()[LF],
                                         a->getNominalJointAngles().head<3>(), stride, {}, l);
      std::vector<Vec2> got(4);
      std::vector<std::thread> threads;
      for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] { got[t] = findVerticalReach(t % 2 ? *b : *a, LF, stride, {}, l); });
      }
      for (auto& t : threads) t.join();
      for (const Vec2& g : got) EXPECT_EQ(g, ref) << "stride " << stride;
      EXPECT_EQ(findVerticalReach(*a, LF, stride, {}, l), ref);
    }
  }
  // Different arguments are different entries.
  EXPECT_NE(findVerticalReach(*a, LF, 0.2, {}, &load), findVerticalReach(*a, LF, 0.2));
}

// Height bounds by hand: CoM 0.4-0.7 m above each foot; feet at 0, 0, 0.2, 0 m give
// [0.6, 0.7]; a foot at 0.35 m crosses them and the middle is taken.
// With a load, the up reach ends where a foot pushing f_z needs more than the torque
// limits at some stride offset. Torques by virtual work, tau_i = f_z dz/dq_i with the
// derivative by central differences of the foot position (not the Jacobian), at the IK
// solution. HyQReal (effort limits from the URDF): half its weight, 95 % of the limits.
TEST(Workspace, LoadedReachEndsAtTheTorqueLimits) {
  const auto model = robot("hyqreal");
  const double stride = 0.2;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegKinematics& kin = model->legKinematics(leg);
    const Vec3 p0 = model->getNominalFootPositions()[leg];
    const Vec3 q0 = model->getNominalJointAngles().segment<3>(3 * leg);
    FootLoad load;
    load.f_z = 0.5 * model->getTotalMass() * kGravity;
    load.tau_max = 0.95 * model->getJointEffortLimits().segment<3>(3 * leg);
    const Vec2 free = calcVerticalReach(kin, p0, q0, stride);
    const Vec2 loaded = calcVerticalReach(kin, p0, q0, stride, {}, &load);
    // The torques bind before the joint limits going up; going down they do not.
    EXPECT_LT(loaded.x(), free.x() - 0.05) << leg;
    EXPECT_GT(loaded.x(), 0.05) << leg;
    EXPECT_NEAR(loaded.y(), free.y(), 1e-9) << leg;
    auto carries = [&](double dz) {
      for (double dx : {-0.5 * stride, 0.0, 0.5 * stride}) {
        const IkResult ik = solveLegIk(kin, p0 + Vec3(dx, 0, dz), q0, q0);
        if (!ik.success) return false;
        for (int i = 0; i < 3; ++i) {
          Vec3 dq = Vec3::Zero();
          dq[i] = 1e-6;
          const double dzdq = (kin.calcFootPosition(ik.q + dq).z() -
                               kin.calcFootPosition(ik.q - dq).z()) / 2e-6;
          if (std::abs(load.f_z * dzdq) > load.tau_max[i]) return false;
        }
      }
      return true;
    };
    EXPECT_TRUE(carries(loaded.x() - 1e-3)) << leg;
    EXPECT_FALSE(carries(loaded.x() + 1e-3)) << leg;
    std::printf("[ info ] hyqreal leg %d: up reach %.3f m, %.3f m carrying %.0f N\n", leg,
                free.x(), loaded.x(), load.f_z);
  }
}

TEST(Workspace, HeightBoundsByHand) {
  const std::array<Vec2, kNumLegs> b{Vec2(0.4, 0.7), Vec2(0.4, 0.7), Vec2(0.4, 0.7),
                                     Vec2(0.4, 0.7)};
  double lo, hi;
  findHeightBounds({0.0, 0.0, 0.2, 0.0}, b, lo, hi);
  EXPECT_NEAR(lo, 0.6, 1e-12);
  EXPECT_NEAR(hi, 0.7, 1e-12);
  EXPECT_NEAR(clampToBounds(0.55, lo, hi), 0.6, 1e-12);
  EXPECT_NEAR(clampToBounds(0.65, lo, hi), 0.65, 1e-12);
  EXPECT_NEAR(clampToBounds(0.9, lo, hi), 0.7, 1e-12);
  findHeightBounds({0.0, 0.0, 0.35, 0.0}, b, lo, hi);
  EXPECT_NEAR(clampToBounds(0.6, lo, hi), 0.725, 1e-12);
}

// The adjuster's swing-reach lookahead on a 20 cm step up for HyQ's LF leg, nominal
// foothold 8 cm in front of the face, trotting at 0.4 m/s: the plain evaluation's optimum
// leaves a next swing HyQ's front leg cannot follow (HFE stops at +70 deg), checked here
// with the numeric IK at the lookahead's sample points of each swing; with the lookahead the
// foothold it returns passes the same check.
TEST(Footholds, SwingReachLookaheadAvoidsAFootholdItCannotLeave) {
  const auto model = robot("hyq");
  const auto terrain = std::shared_ptr<const Terrain>(buildScenario(YAML::Load(R"(
resolution: 0.02
extent: [-1.0, -1.0, 2.0, 1.0]
obstacles:
  - {type: step, x: 0.5, y: 0.0, yaw: 0.0, height: 0.20}
)"), "test"));
  ControllerSettings cs = test::settingsFor(*model);
  cs.gait.step_height = 0.15;
  const int leg = LF;
  const Vec3 v(0.4, 0.0, 0.0);
  const double T = 1.0 / cs.gait.step_frequency, T_st = cs.gait.duty_factor * T,
               T_sw = T - T_st;
  const Vec3 nominal(0.42, model->getNominalFootPositions()[leg].y(), 0.0);
  const Vec3 liftoff = nominal - Vec3(T * v.x(), 0, 0);
  auto plain = makeFootholdAdjuster(model, terrain, cs, {}, SwingReachSettings{0});
  auto look = makeFootholdAdjuster(model, terrain, cs, {}, SwingReachSettings{});
  const Vec3 c0 = plain(leg, nominal, 0.0, &liftoff, v);
  const Vec3 c1 = look(leg, nominal, 0.0, &liftoff, v);
  // Independent check: both swings around c (from the lift-off, and on to the next nominal
  // foothold one stride ahead), hip moving with the nominal trot over the nominal foothold,
  // at the mean height of each swing's ends.
  const double r = model->description().legs[leg].foot_radius;
  const Vec3 up(0, 0, r);
  const Vec3 p_B_hip = model->legKinematics(leg).getHipPosition();
  auto reachable = [&](const Vec3& c) {
    auto hip = [&](double z) {
      return calcNominalHipPosition(*model, leg, Vec3(nominal.x(), nominal.y(), z), 0);
    };
    const Vec3 next(nominal.x() + T * v.x(), nominal.y(),
                    terrain->findHeight(nominal.x() + T * v.x(), nominal.y()));
    const std::array<std::array<Vec3, 3>, 2> swings{
        std::array<Vec3, 3>{liftoff, c, hip(0.5 * c.z()) - 0.5 * T_st * v - T_sw * v},
        std::array<Vec3, 3>{c, next, hip(0.5 * (c.z() + next.z())) + 0.5 * T_st * v}};
    for (const auto& sw : swings) {
      const double apex = calcSwingApexHeight(*terrain, sw[0] + up, sw[1] + up, r,
                                              cs.gait.step_height, cs.legs.swing_clearance,
                                              cs.legs.max_step_height);
      const int n = SwingReachSettings{}.reach_samples;
      for (int k = 1; k <= n; ++k) {
        const double s = static_cast<double>(k) / (n + 1);
        const Vec3 p = calcSwingPath(sw[0] + up, sw[1] + up, apex, s, 1.0).p;
        const Vec3 p_BF = p - (sw[2] + s * T_sw * v) + p_B_hip;
        const IkResult ik = solveLegIk(model->legKinematics(leg), p_BF,
                                       model->getNominalJointAngles().segment<3>(3 * leg),
                                       model->getNominalJointAngles().segment<3>(3 * leg));
        if (!ik.success) return false;
      }
    }
    return true;
  };
  std::printf("[ info ] plain optimum x %.3f z %.3f, with the lookahead x %.3f z %.3f (face at "
              "0.5)\n", c0.x(), c0.z(), c1.x(), c1.z());
  EXPECT_FALSE(reachable(c0));
  EXPECT_TRUE(reachable(c1));
}

// A 10 cm gap across x = 0 of the given depth, flat ground elsewhere.
std::shared_ptr<const Terrain> gapTerrain(double depth) {
  return std::shared_ptr<const Terrain>(buildScenario(
      YAML::Load("resolution: 0.02\nextent: [-1.0, -1.0, 1.0, 1.0]\nobstacles:\n"
                 "  - {type: gap, x: 0.0, y: 0.0, yaw: 0.0, length: 0.10, width: 2.0, depth: " +
                 std::to_string(depth) + "}\n"),
      "test"));
}

// The evaluation the adjuster runs for `nominal`, with the hip over the nominal foothold as
// if the ground there were at z_ground, and the lift-off point given.
FootholdEvaluation evaluateWithHipOver(const FootholdEvaluator& ev, const Model& model,
                                       const Terrain& terrain, const Vec3& nominal,
                                       const Vec3& liftoff, double z_ground, FootholdMap& fm) {
  const Vec3 ground(nominal.x(), nominal.y(), z_ground);
  fm = extractFootholdMap(terrain, calcNominalHipPosition(model, ev.leg(), ground, 0.0), 0.0,
                          nominal.head<2>());
  FootholdQuery q;
  const Vec3 l = fm.fromWorld(liftoff);
  q.liftoff = Vec2(l.x(), l.y());
  q.liftoff_height = l.z();
  return ev.evaluate(fm, q);
}

// With no cell feasible, the adjuster takes the nearest cell that is smooth and reachable
// (only collisions discard it), not the nominal: a 10 cm gap under the nominal foothold and
// a shin tube so thick (0.5 m) that it meets the ground at every cell.
TEST(Footholds, AdjusterWithNoFeasibleCellAvoidsTheGap) {
  const auto model = robot("hyq");
  const auto terrain = gapTerrain(0.3);
  ControllerSettings cs = test::settingsFor(*model);
  FootholdEvaluationSettings fs;
  fs.shin_diameter = 0.5;
  const int leg = LF;
  const Vec3 nominal(0.0, model->getNominalFootPositions()[leg].y(), 0.0);
  const Vec3 liftoff(-0.14, nominal.y(), 0.0);
  auto adjust = makeFootholdAdjuster(model, terrain, cs, fs, SwingReachSettings{0});
  const Vec3 c = adjust(leg, nominal, 0.0, &liftoff, Vec3(0.4, 0, 0));
  // The same map evaluated directly, the hip over the ground around the gap (where the
  // adjuster looks once nothing is feasible with the hip over the gap's bottom): nothing
  // feasible, and c is the first cell in the search order that only collisions discard.
  fs.step_height = cs.gait.step_height;
  const FootholdEvaluator ev(*model, leg, fs);
  FootholdMap fm;
  const FootholdEvaluation e = evaluateWithHipOver(ev, *model, *terrain, nominal, liftoff, 0.0, fm);
  ASSERT_FALSE(e.found);
  int want = -1;
  for (int k : ev.getCellOrder()) {
    if ((e.reasons[k] & (kRoughness | kKinematics)) == 0) {
      want = k;
      break;
    }
  }
  ASSERT_GE(want, 0);
  const Vec3 expected = fm.toWorld(fm.cellPoint(want / kN, want % kN));
  EXPECT_NEAR((c - expected).norm(), 0.0, 1e-12);
  EXPECT_GT(std::abs(c.x()), 0.05 + ev.getFootRadius()) << "in the gap";
  EXPECT_NEAR(c.z(), 0.0, 1e-12);
}

// A nominal foothold in a 10 cm gap 50 cm deep: with the hip placed over the gap's bottom
// the ground around is out of reach and nothing is feasible; the adjuster then looks with
// the hip over the terrain around (the map's median, the ground) and lands beside the gap,
// on the cell that evaluation finds optimal.
TEST(Footholds, AdjusterLooksAgainWithTheHipOverTheGroundAroundAGap) {
  const auto model = robot("hyq");
  const auto terrain = gapTerrain(0.5);
  ControllerSettings cs = test::settingsFor(*model);
  const int leg = RF;
  const Vec3 nominal(0.0, model->getNominalFootPositions()[leg].y(), 0.0);
  const Vec3 liftoff(-0.2, nominal.y(), 0.0);
  auto adjust = makeFootholdAdjuster(model, terrain, cs, {}, SwingReachSettings{0});
  const Vec3 c = adjust(leg, nominal, 0.0, &liftoff, Vec3(0.4, 0, 0));
  FootholdEvaluationSettings fs;
  fs.step_height = cs.gait.step_height;
  const FootholdEvaluator ev(*model, leg, fs);
  FootholdMap fm;
  EXPECT_FALSE(evaluateWithHipOver(ev, *model, *terrain, nominal, liftoff, -0.5, fm).found);
  const FootholdEvaluation e = evaluateWithHipOver(ev, *model, *terrain, nominal, liftoff, 0.0, fm);
  ASSERT_TRUE(e.found);
  EXPECT_NEAR((c - e.p_W_optimal).norm(), 0.0, 1e-12);
  EXPECT_GT(std::abs(c.x()), 0.05 + ev.getFootRadius()) << "in the gap";
  EXPECT_NEAR(c.z(), 0.0, 1e-12);
}

TEST(Footholds, BadInputIsAnInputError) {
  LegMap st;
  const FootholdEvaluator ev(*st.model, LF);
  FootholdMap m = st.map;
  m.heights.pop_back();
  EXPECT_THROW(ev.evaluate(m), InputError);
  m = st.map;
  m.cells = 13;
  m.heights.resize(169);
  EXPECT_THROW(ev.evaluate(m), InputError);
  m = st.map;
  m.heights[17] = std::nan("");
  EXPECT_THROW(ev.evaluate(m), InputError);
  m = st.map;
  m.heights[3] = INFINITY;
  EXPECT_THROW(ev.evaluate(m), InputError);
  m = st.map;
  m.resolution = 0.03;
  EXPECT_THROW(ev.evaluate(m), InputError);
  FootholdEvaluationSettings s;
  s.margin = 8;  // (15 - 1) / 2 = 7 is the largest
  EXPECT_THROW(FootholdEvaluator(*st.model, LF, s), InputError);
  s.margin = 7;
  EXPECT_NO_THROW(FootholdEvaluator(*st.model, LF, s).evaluate(st.map));
  s = {};
  s.cells = 14;
  EXPECT_THROW(FootholdEvaluator(*st.model, LF, s), InputError);
  s = {};
  s.resolution = -0.02;
  EXPECT_THROW(FootholdEvaluator(*st.model, LF, s), InputError);
  EXPECT_THROW(FootholdEvaluator(*st.model, 4), InputError);
}

}  // namespace
}  // namespace trotlab
