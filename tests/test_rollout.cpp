// Closed-loop acceptance: the locomotion controller trotting on the Simbody plant
// (sim/rollout.hpp), pushes, the other QP configurations, and the push parser. Rollouts are
// deterministic (no random input at all), so each check sees the same trajectory every run.
// Thresholds are acceptance criteria, stated with the measured values they were set against.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "analysis/rollout_report.hpp"
#include "control/configuration.hpp"
#include "control/gait/gait.hpp"
#include "control/locomotion_controller.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "core/error.hpp"
#include "sim/simbody_plant.hpp"
#include "sim/rollout.hpp"
#include "terrain/scenario.hpp"
#include "terrain/terrain.hpp"
#include <yaml-cpp/yaml.h>
#include "test_util.hpp"

namespace trotlab {
namespace {

struct RunResult {
  RolloutResult result;
  RolloutMetrics metrics;
  double max_roll = 0.0, max_pitch = 0.0;  // over the metrics window, from the samples
};

RunResult rollout(const std::string& robot, const std::string& config, double vf, double duration,
            const std::vector<Push>& pushes = {}, double fs = 1.4, double df = 0.6) {
  const auto model = test::robot(robot);
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  ControllerSettings cs;
  cs.gait.step_frequency = fs;
  cs.gait.duty_factor = df;
  LocomotionController ctrl(model, findConfiguration(config), cs, findGaitSequence("trot"));
  RolloutSettings rs;
  rs.duration = duration;
  rs.command.v_H.x() = vf;
  rs.pushes = pushes;
  RunResult r;
  r.result = runRollout(plant, ctrl, rs);
  r.metrics = calcRolloutMetrics(r.result, model->getNominalTrunkHeight(),
                                 r.result.metrics_start, r.result.end_time);
  for (const RolloutSample& s : r.result.samples) {
    if (s.t < r.result.metrics_start) continue;
    r.max_roll = std::max(r.max_roll, std::abs(s.rpy.x()));
    r.max_pitch = std::max(r.max_pitch, std::abs(s.rpy.y()));
  }
  std::printf("[ info ] %s %s vf %.2f: status %s%s%s, end %.2f s, mean vx %.4f m/s, max |roll| "
              "%.4f rad, max |pitch| %.4f rad, rms height err %.4f m, mapper failures %ld, "
              "torque clips %ld\n",
              robot.c_str(), config.c_str(), vf, toString(r.result.status),
              r.result.reason.empty() ? "" : ": ", r.result.reason.c_str(), r.result.end_time,
              r.metrics.mean_vx, r.max_roll, r.max_pitch, r.metrics.rms_height_error,
              r.result.mapper_failures, r.result.torque_clips);
  return r;
}

class Acceptance : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Robots, Acceptance, ::testing::ValuesIn(test::robotNames()),
                         [](const auto& info) { return info.param; });

// 10. C1 trot at 0.5 m/s for 10 s.
TEST_P(Acceptance, C1TrotsAtCommandedSpeed) {
  const RunResult r = rollout(GetParam(), "C1", 0.5, 10.0, {}, 1.4, 0.6);
  ASSERT_EQ(r.result.status, RolloutStatus::Ok) << r.result.reason;
  // The whole rollout was simulated: settle 0.5 s + 10 s.
  EXPECT_NEAR(r.result.end_time, 10.5, 1e-9);
  // Velocity tracking: the default window starts after settle and ramp, so the mean of
  // v_x should be the command; 10% (0.05 m/s) is the acceptance bound from the brief.
  EXPECT_NEAR(r.metrics.mean_vx, 0.5, 0.05);
  // Attitude: measured ~0.005-0.03 rad; 0.05 rad is the acceptance bound.
  EXPECT_LT(r.max_roll, 0.05);
  EXPECT_LT(r.max_pitch, 0.05);
  // The report's metrics agree with the samples (same window, max of |angle|).
  EXPECT_NEAR(r.metrics.max_roll, r.max_roll, 1e-12);
  EXPECT_NEAR(r.metrics.max_pitch, r.max_pitch, 1e-12);
  // It walked: every leg touched down repeatedly (1.4 Hz over 9 s of metrics window).
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_GE(r.metrics.prediction[leg].touchdowns, 10);
  EXPECT_EQ(r.result.mapper_failures, 0);
}

// 11. Three 700 N, 0.1 s pushes along body x.
TEST(Acceptance, HyqRealC1RecoversFromPushes) {
  std::vector<Push> pushes;
  for (const char* p : {"700@3+0.1", "700@5+0.1", "700@7+0.1"}) pushes.push_back(parsePush(p));
  const RunResult r = rollout("hyqreal", "C1", 0.5, 10.0, pushes);
  ASSERT_EQ(r.result.status, RolloutStatus::Ok) << r.result.reason;
  EXPECT_NEAR(r.result.end_time, 10.5, 1e-9);
  // The pushes were applied: 0.1 s at 250 Hz = 25 ticks each with |f| = 700 N.
  int pushed = 0;
  for (const RolloutSample& s : r.result.samples) {
    if (s.push_W.norm() > 0.0) {
      ++pushed;
      EXPECT_NEAR(s.push_W.norm(), 700.0, 1e-9);
    }
  }
  EXPECT_EQ(pushed, 75);
  // ... and reached the robot: over the 0.1 s of a push the trunk's forward velocity gains
  // about the impulse over the mass, J / m = 70 N s / m, beyond what the same rollout
  // without pushes does at that time (the gait itself swings v_x by ~0.1 m/s). The soft xy
  // PD (kp_xy = 10 1/s^2) and the stance legs take back part of it within 0.1 s: measured
  // ~0.67 J / m; at least half is required.
  const RunResult quiet = rollout("hyqreal", "C1", 0.5, 7.0);  // identical up to the pushes
  ASSERT_EQ(quiet.result.status, RolloutStatus::Ok);
  const double m = test::robot("hyqreal")->getTotalMass();
  auto at = [](const RolloutResult& res, double t) -> const RolloutSample* {
    for (const RolloutSample& s : res.samples)
      if (s.t >= t - 1e-9) return &s;
    return nullptr;
  };
  for (double t0 : {3.0, 5.0, 7.0}) {  // push starts (rollout time, settle included)
    const RolloutSample *b = at(r.result, t0), *a = at(r.result, t0 + 0.1);
    const RolloutSample *qb = at(quiet.result, t0), *qa = at(quiet.result, t0 + 0.1);
    ASSERT_TRUE(a && b && qa && qb);
    // Before the first push both runs are bit-identical (deterministic, same input).
    if (t0 == 3.0) {
      EXPECT_EQ(b->v_H.x(), qb->v_H.x());
    }
    const double gain = (a->v_H.x() - b->v_H.x()) - (qa->v_H.x() - qb->v_H.x());
    std::printf("[ info ] push at %.1f s: forward velocity gain over the unpushed run %.3f "
                "m/s (J / m = %.3f m/s)\n", t0, gain, 70.0 / m);
    EXPECT_GT(gain, 0.5 * 70.0 / m) << "push at " << t0;
  }
}

// 12. C2 and C3 walk 5 s without falling.
TEST_P(Acceptance, C2AndC3Walk) {
  for (const char* c : {"C2", "C3"}) {
    const RunResult r = rollout(GetParam(), c, 0.5, 5.0);
    EXPECT_EQ(r.result.status, RolloutStatus::Ok) << c << ": " << r.result.reason;
    EXPECT_NEAR(r.result.end_time, 5.5, 1e-9) << c;
  }
}

// 13. The push parser and the push time check.
TEST(Push, ParsesValidSpecifications) {
  const Push a = parsePush("700@2.0+0.1");
  EXPECT_EQ(a.magnitude, 700.0);
  EXPECT_EQ(a.start, 2.0);
  EXPECT_EQ(a.duration, 0.1);
  EXPECT_TRUE(a.body_frame);
  EXPECT_EQ(a.direction, Vec3::UnitX());
  const Push b = parsePush("700@2+0.1@world:0,1,0");
  EXPECT_EQ(b.magnitude, 700.0);
  EXPECT_EQ(b.start, 2.0);
  EXPECT_EQ(b.duration, 0.1);
  EXPECT_FALSE(b.body_frame);
  EXPECT_EQ(b.direction, Vec3::UnitY());
  const Push c = parsePush("50@1.5+0.25@body:3,0,4");
  EXPECT_TRUE(c.body_frame);
  // The direction is normalised (rounding only).
  EXPECT_LE((c.direction - Vec3(0.6, 0.0, 0.8)).norm(), 1e-15);
}

TEST(Push, RejectsMalformedSpecifications) {
  for (const char* bad : {"700", "x@1+1", "700@1+-1", "700@1+1@foo:1,0,0", "", "700@1",
                          "700@-1+1", "-5@1+1", "700@1+0", "700@1+1@world:0,0,0",
                          "700@1+1@world:1,0", "700@1+1@world", "700@1+1x"}) {
    EXPECT_THROW(parsePush(bad), InputError) << "'" << bad << "'";
  }
}

TEST(Push, OutsideTheRolloutIsAnInputError) {
  const auto model = test::robot("hyqreal");
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  LocomotionController ctrl(model, findConfiguration("C1"), ControllerSettings{},
                            findGaitSequence("trot"));
  RolloutSettings rs;
  rs.duration = 1.0;  // rollout spans [0, settle + duration] = [0, 1.5] s
  for (const char* bad : {"700@20+0.1", "700@1.45+0.1", "700@1.5+0.1"}) {
    rs.pushes = {parsePush(bad)};
    EXPECT_THROW(runRollout(plant, ctrl, rs), InputError) << bad;
  }
  Push neg = parsePush("700@0.5+0.1");
  neg.start = -0.1;  // parsePush rejects this; the rollout must too
  rs.pushes = {neg};
  EXPECT_THROW(runRollout(plant, ctrl, rs), InputError);
  // Inside (ends exactly at the end): accepted. Short rollout, no walking needed.
  rs.duration = 0.2;
  rs.pushes = {parsePush("10@0.6+0.1")};
  EXPECT_NO_THROW(runRollout(plant, ctrl, rs));
}

// The logged gait time is zero while settling and t - settle afterwards (the CSV column
// gait_t[s]).
TEST(RolloutLog, GaitTimeStartsAfterSettling) {
  const RolloutResult r = rollout("hyqreal", "C1", 0.0, 0.5).result;
  ASSERT_EQ(r.status, RolloutStatus::Ok);
  for (const RolloutSample& smp : r.samples) {
    EXPECT_NEAR(smp.gait_time, std::max(0.0, smp.t - RolloutSettings{}.settle), 1e-12) << smp.t;
  }
  EXPECT_GT(r.samples.back().gait_time, 0.4);
}

// The logged foot centres (ControllerOutput::p_WF, the controller's own kinematics) agree
// with the plant's (Simbody's) contact points on flat ground, p + r z, in every sample with
// contact of a 2 s trot: to 1 mm, because the plant evaluates contact at the start of its
// last 1 ms step (measured up to 0.25 mm; a wrong link offset would be centimetres).
TEST(RolloutLog, FootCentresAgreeWithThePlantsContactPoints) {
  const auto model = test::robot("hyqreal");
  const RolloutResult r = rollout("hyqreal", "C1", 0.4, 2.0).result;
  ASSERT_EQ(r.status, RolloutStatus::Ok);
  int checked = 0;
  for (const RolloutSample& smp : r.samples) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!smp.contact[leg].active) continue;
      const double rf = model->description().legs[leg].foot_radius;
      EXPECT_LT((smp.ctrl.p_WF[leg] - (smp.contact[leg].point_W + rf * Vec3::UnitZ())).norm(),
                1e-3)
          << smp.t << " " << leg;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

// Stance feet stay put on beam tops: HyQ with C5 trotting onto the beam course of
// examples/scenario_beams.yaml (the first two beams, 5 s). A foot flexed under a beam-top
// stance has little effective mass, and the explicit normal damper then zeroes the normal
// force every other plant step; the Coulomb bound must not follow it down, or the stiction
// anchor is dragged and the loaded foot creeps off the beam (with that bound: 21 cm, and the
// robot fell). Every stance: the foot centre moves less than 1.5 cm in World (measured
// 0.8 cm).
TEST(Terrain, StanceFeetDoNotCreepOnBeamTops) {
  const auto terrain = std::shared_ptr<const Terrain>(
      loadScenario(std::filesystem::path(__FILE__).parent_path().parent_path() / "examples" /
                   "scenario_beams.yaml"));
  const auto model = test::robot("hyq");
  SimbodyPlant plant(model, terrain, PlantSettings{});
  ControllerSettings cs;
  cs.gait.step_height = 0.15;
  cs.mpc.attitude_gain = 0.0;
  LocomotionController ctrl(model, findConfiguration("C5"), cs, findGaitSequence("trot"));
  FootholdEvaluationSettings fs;
  fs.margin = 2;
  setupTerrainAwareness(ctrl, model, terrain, fs);
  RolloutSettings rs;
  rs.duration = 5.0;
  rs.command.v_H.x() = 0.4;
  rs.line_gain = rs.heading_gain = 1.0;
  rs.start = Vec3(0.0, -0.0236129159, -0.0191987233);  // y, yaw: one of the study's starts
  const RolloutResult r = runRollout(plant, ctrl, rs);
  double max_slip = 0.0;
  int stances = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    bool in = false;
    Vec3 start = Vec3::Zero();
    for (const RolloutSample& smp : r.samples) {
      if (smp.ctrl.stance[leg] && !in) start = smp.ctrl.p_WF[leg], ++stances;
      if (smp.ctrl.stance[leg]) {
        max_slip = std::max(max_slip, (smp.ctrl.p_WF[leg] - start).head<2>().norm());
      }
      in = smp.ctrl.stance[leg];
    }
  }
  std::printf("[ info ] hyq C5 onto the beams: %s, %d stances, max stance foot travel %.4f m\n",
              toString(r.status), stances, max_slip);
  EXPECT_EQ(r.status, RolloutStatus::Ok) << r.reason;
  EXPECT_GT(stances, 25);
  EXPECT_LT(max_slip, 0.015);
}

// Operator steering (RolloutSettings::line_gain, heading_gain): started on the line y = 0
// but yawed by 0.1 rad, HyQReal C1 trotting at 0.4 m/s on flat ground comes back onto the
// line heading +x: after 8 s |y| < 2 cm and |yaw| < 0.02 rad (measured 1.3 cm, 0.0004 rad);
// without steering the heading error stays (|yaw| > 0.05 rad; 0.100) and y grows past 10 cm
// (0.29 m).
TEST(RolloutSteering, BringsTheTrunkBackOntoTheLine) {
  const auto model = test::robot("hyqreal");
  for (double gain : {0.0, 1.0}) {
    SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
    LocomotionController ctrl(model, findConfiguration("C1"), ControllerSettings{},
                              findGaitSequence("trot"));
    RolloutSettings rs;
    rs.duration = 8.0;
    rs.command.v_H.x() = 0.4;
    rs.start = Vec3(0.0, 0.0, 0.1);
    rs.line_gain = rs.heading_gain = gain;
    const RolloutResult r = runRollout(plant, ctrl, rs);
    ASSERT_EQ(r.status, RolloutStatus::Ok) << r.reason;
    const RolloutSample& last = r.samples.back();
    std::printf("[ info ] steering gain %.1f: y %.4f m, yaw %.4f rad after %.1f s\n", gain,
                last.x.p_WB.y(), last.rpy.z(), last.t);
    if (gain > 0.0) {
      EXPECT_LT(std::abs(last.x.p_WB.y()), 0.02);
      EXPECT_LT(std::abs(last.rpy.z()), 0.02);
    } else {
      EXPECT_GT(std::abs(last.rpy.z()), 0.05);
      EXPECT_GT(std::abs(last.x.p_WB.y()), 0.10);
    }
  }
}

// Footstep velocity feedback (legs.capture_gain): with a velocity error v - v_cmd the
// predicted touchdown of a swinging foot is the (4.3) prediction
//   p_WB + p_nom + v_cmd T_st / 2 + Delta t v    (xy, trunk level, heading 0)
// moved by capture_gain sqrt(z_c / g) (v - v_cmd), z_c the nominal CoM height: the capture
// point offset of the linear inverted pendulum. Checked against the formula on both robots,
// to 1e-9 m, for gains 0, 1 and 2.
TEST(Footholds, CaptureGainMovesThePredictionByTheCapturePointOffset) {
  for (const std::string& robot : test::robotNames()) {
    const auto model = test::robot(robot);
    RobotState x;
    x.p_WB = Vec3(0.3, -0.1, model->getNominalTrunkHeight());
    x.q = model->getNominalJointAngles();
    Data data(*model);
    setState(*model, data, x);
    const double z_c = data.p_WC.z();
    const Vec3 v(0.5, -0.2, 0.0), v_cmd(0.2, 0.1, 0.0);
    x.u[3] = v.x();
    x.u[4] = v.y();
    const int leg = 0;  // LF
    ControllerSettings cs = test::settingsFor(*model);
    const GaitSchedule gait(findGaitSequence("trot"), cs.gait.step_frequency,
                            cs.gait.duty_factor);
    const double t = gait.findLiftoffTime(leg, 2) + 0.25 * gait.getSwingDuration();
    const LegPhase ph = gait.findLegPhase(leg, t);
    ASSERT_TRUE(ph.swing);
    ControllerInput in;
    in.t = in.gait_time = t;
    in.walking = true;
    in.x = x;
    in.command.v_H = v_cmd;
    for (int l = 0; l < kNumLegs; ++l) in.contact[l] = !gait.findLegPhase(l, t).swing;
    Vec2 plain = (x.p_WB + model->getNominalFootPositions()[leg] +
                  0.5 * gait.getStanceDuration() * v_cmd + ph.remaining * v)
                     .head<2>();
    for (double gain : {0.0, 1.0, 2.0}) {
      cs.legs.capture_gain = gain;
      LocomotionController ctrl(model, findConfiguration("C1"), cs, findGaitSequence("trot"));
      ctrl.reset(x);
      const ControllerOutput& out = ctrl.update(in);
      const Vec2 expected =
          plain + gain * std::sqrt(z_c / kGravity) * (v - v_cmd).head<2>();
      EXPECT_NEAR(out.foothold[leg].x(), expected.x(), 1e-9) << robot << " gain " << gain;
      EXPECT_NEAR(out.foothold[leg].y(), expected.y(), 1e-9) << robot << " gain " << gain;
    }
  }
}

// Terrain-aware trotting on a heightmap course of low obstacles (an 8 cm bar, a 5 cm step
// up, an 8 cm gap, a 10 cm yawed beam) at 0.4 m/s: the robot reaches the end without
// falling, and the World swing paths land where the controller planned: every touchdown
// within 1 cm (horizontal) of the foothold held from the swing apex (4.3.4), and on the
// terrain surface there (within 5 mm: no foot stopped on a front face or an edge).
// Measured (HyQReal C1/C5, HyQ C5): max apex error 0.8-1.7 mm, surface 0.2-0.6 mm.
TEST(Terrain, CrossesLowObstaclesAndLandsOnThePlannedFootholds) {
  const auto terrain = buildScenario(YAML::Load(R"(
resolution: 0.02
extent: [-1.0, -1.0, 6.0, 1.0]
obstacles:
  - {type: bar, x: 1.0, y: 0.0, yaw: 0.0, length: 0.10, width: 2.0, height: 0.08}
  - {type: step, x: 2.0, y: 0.0, yaw: 0.0, height: 0.05}
  - {type: gap, x: 2.8, y: 0.0, yaw: 0.0, length: 0.08, width: 2.0, depth: 0.3}
  - {type: beam, x: 3.6, y: 0.0, yaw: 0.2, length: 0.2, width: 1.2, height: 0.1}
)"), "test");
  for (const auto& [robot, config] : std::vector<std::pair<std::string, std::string>>{
           {"hyqreal", "C1"}, {"hyqreal", "C5"}, {"hyq", "C5"}}) {
    const auto model = test::robot(robot);
    SimbodyPlant plant(model, terrain, PlantSettings{});
    LocomotionController ctrl(model, findConfiguration(config), ControllerSettings{},
                              findGaitSequence("trot"));
    setupTerrainAwareness(ctrl, model, terrain);
    RolloutSettings rs;
    rs.duration = 11.0;
    rs.command.v_H.x() = 0.4;
    const RolloutResult r = runRollout(plant, ctrl, rs);
    EXPECT_EQ(r.status, RolloutStatus::Ok) << robot << " " << config << ": " << r.reason;
    EXPECT_GT(r.samples.back().x.p_WB.x(), 4.0) << robot << " " << config;
    double max_err = 0.0, max_dz = 0.0;
    for (const TouchdownEvent& ev : r.touchdowns) {
      max_err = std::max(max_err, ev.error_apex);
      max_dz = std::max(max_dz,
                        std::abs(ev.actual.z() - terrain->findHeight(ev.actual.x(), ev.actual.y())));
    }
    std::printf("[ info ] %s %s on the low course: %zu touchdowns, max apex error %.4f m, max "
                "height off the surface %.4f m\n",
                robot.c_str(), config.c_str(), r.touchdowns.size(), max_err, max_dz);
    EXPECT_GT(r.touchdowns.size(), 40u);
    EXPECT_LT(max_err, 0.01) << robot << " " << config;
    EXPECT_LT(max_dz, 0.005) << robot << " " << config;
  }
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

// A run that ends before its metrics window begins (here: shorter than the command ramp) is
// measured over all it ran: an ordered window and the roll and pitch its samples show.
TEST(RolloutMetrics, ShortRunIsMeasuredOverWhatItRan) {
  const auto model = Model::load("hyq");
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  LocomotionController ctrl(model, findConfiguration("C1"), ControllerSettings{},
                            findGaitSequence("trot"));
  RolloutSettings rs;
  rs.command.v_H = Vec3(0.5, 0, 0);
  rs.duration = 0.3;  // settle 0.5 s + ramp 1 s: the default window would start at 1.5 s
  const RolloutResult r = runRollout(plant, ctrl, rs);
  ASSERT_LT(r.end_time, r.metrics_start);
  const RolloutMetrics m = calcRolloutMetrics(r, model->getNominalTrunkHeight(), r.metrics_start,
                                              r.end_time);
  EXPECT_LE(m.window_start, m.window_end);
  EXPECT_EQ(m.window_start, r.samples.front().t);
  double max_pitch = 0.0;
  for (const auto& s : r.samples) max_pitch = std::max(max_pitch, std::abs(s.rpy.y()));
  EXPECT_GT(max_pitch, 0.0);
  EXPECT_DOUBLE_EQ(m.max_pitch, max_pitch);
}

}  // namespace
}  // namespace trotlab
