// Whole-body control (control/distribution/wbc.hpp): the dynamics and contact equalities on
// random states, the torque mapper recovered on a robot whose legs have no mass, swing
// tracking, degradation when the tasks cannot all hold, and C7/C8 in closed loop. And the
// trunk-disturbance decomposition (analysis/disturbance.hpp) that compares them.
#include <gtest/gtest.h>

#include <random>

#include "control/distribution/mapper_distribution.hpp"
#include "control/distribution/wbc.hpp"
#include "analysis/disturbance.hpp"
#include "control/locomotion_controller.hpp"
#include "models/composite_inertia.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

using test::randomState;
using test::robot;
using test::settingsFor;
using test::uniform;

// A tick's inputs around state x: references near the measured joints, a desired wrench
// near the weight. (d points at in: not copyable.)
struct Tick {
  ControllerInput in;
  DistributionInput d;
  Tick() = default;
  Tick(const Tick&) = delete;
  Tick& operator=(const Tick&) = delete;
};

void makeTick(Tick& t, const Model& model, Data& data, const RobotState& x,
              const std::array<bool, kNumLegs>& stance, std::mt19937& rng) {
  t.in = ControllerInput{};
  t.d = DistributionInput{};
  t.in.x = x;
  t.in.walking = true;
  setState(model, data, x);
  calcDynamics(model, data);
  t.d.in = &t.in;
  t.d.data = &data;
  t.d.stance = stance;
  const double mg = model.getTotalMass() * kGravity;
  t.d.w_d.force = Vec3(uniform(rng, -0.1, 0.1) * mg, uniform(rng, -0.1, 0.1) * mg,
                       uniform(rng, 0.8, 1.2) * mg);
  t.d.w_d.moment = Vec3(uniform(rng, -20, 20), uniform(rng, -20, 20), uniform(rng, -5, 5));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    t.d.p_contact[leg] = data.p_WF[leg];
    t.d.normals[leg] = Vec3::UnitZ();
  }
  for (int i = 0; i < 12; ++i) {
    t.d.q_d[i] = x.q[i] + uniform(rng, -0.05, 0.05);
    t.d.qd_d[i] = x.u[6 + i] + uniform(rng, -0.5, 0.5);
    t.d.qdd_d[i] = uniform(rng, -20, 20);
  }
}

Mat3 inertiaOf(const Model& model) {
  Data data(model);
  RobotState x;
  x.p_WB.z() = model.getNominalTrunkHeight();
  x.q = model.getNominalJointAngles();
  setState(model, data, x);
  return calcCompositeInertia(model, data).I_C_W;
}

// On random states, stance sets and tasks the solution satisfies the full dynamics
// M udot + h = S^T tau + J_c^T F and the stance feet's zero acceleration to 1e-8 (relative
// to the size of the terms), lies inside the friction pyramids, and its QP's KKT residuals
// are below 1e-8.
TEST(Wbc, SatisfiesTheDynamicsAndContactEqualitiesOnRandomStates) {
  std::mt19937 rng(7);
  for (const auto& name : test::robotNames()) {
    const auto model = robot(name);
    const ControllerSettings cs = settingsFor(*model);
    WholeBodyController wbc(model, cs.mapper, cs.legs, cs.wbc, model->getTotalMass(),
                            inertiaOf(*model));
    Data data(*model);
    int hard = 0;
    for (int trial = 0; trial < 40; ++trial) {
      std::array<bool, kNumLegs> stance{};
      for (auto& s : stance) s = rng() % 3 != 0;
      Tick t;
      makeTick(t, *model, data, randomState(*model, rng), stance, rng);
      const WbcSolution s = wbc.solve(t.d);
      ASSERT_EQ(s.status, QpStatus::Solved) << name << " trial " << trial;
      hard += s.swing_hard && s.torque_limited;
      Vec18 gen_f = Vec18::Zero();
      gen_f.tail<12>() = s.tau;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        gen_f += data.J_c.middleRows<3>(3 * leg).transpose() * s.F[leg];
      }
      const Vec18 lhs = data.M * s.udot + data.h;
      const double scale = std::max({1.0, lhs.cwiseAbs().maxCoeff(), gen_f.cwiseAbs().maxCoeff()});
      EXPECT_LT((lhs - gen_f).cwiseAbs().maxCoeff(), 1e-8 * scale) << name << " trial " << trial;
      const double mu = cs.mapper.friction;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (!stance[leg]) {
          EXPECT_EQ(s.F[leg], Vec3::Zero());
          if (s.swing_hard) {
            const int c = 6 + 3 * leg;
            const double wn = cs.legs.swing_frequency, z = cs.legs.swing_damping_ratio;
            const Vec3 ref = t.d.qdd_d.segment<3>(3 * leg) +
                             wn * wn * (t.d.q_d.segment<3>(3 * leg) - t.in.x.q.segment<3>(3 * leg)) +
                             2 * z * wn * (t.d.qd_d.segment<3>(3 * leg) - t.in.x.u.segment<3>(c));
            EXPECT_LT((s.udot.segment<3>(c) - ref).cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, ref.norm()));
          }
          continue;
        }
        const Vec3 a = data.J_c.middleRows<3>(3 * leg) * s.udot + data.Jdot_u.segment<3>(3 * leg);
        const double a_scale = std::max(1.0, data.Jdot_u.segment<3>(3 * leg).norm());
        EXPECT_LT(a.norm(), 1e-8 * a_scale) << name << " trial " << trial << " leg " << leg;
        const Vec3& F = s.F[leg];
        EXPECT_GE(mu * F.z() - std::abs(F.x()), -1e-8 * F.z());
        EXPECT_GE(mu * F.z() - std::abs(F.y()), -1e-8 * F.z());
        EXPECT_GE(F.z(), cs.mapper.f_min - 1e-8);
        EXPECT_LE(F.z(), cs.mapper.f_max + 1e-8);
      }
      if (s.torque_limited) {
        const Vec12 tau_max = cs.mapper.torque_limit * model->getJointEffortLimits();
        EXPECT_TRUE(((s.tau.cwiseAbs() - tau_max).array() <= 1e-8 * tau_max.array()).all());
      }
      const QpProblem qp = wbc.buildQp(t.d, s.torque_limited, s.swing_hard);
      const QpSolution sol = solveDenseQp(qp);
      ASSERT_TRUE(sol.ok());
      EXPECT_LT(calcKktResiduals(qp, sol).max(), 1e-8 * std::max(1.0, qp.H.cwiseAbs().maxCoeff()))
          << name << " trial " << trial;
    }
    EXPECT_GT(hard, 20) << name << ": most random ticks should hold every constraint";
  }
}

// A HyQReal whose legs have (almost) no mass: the WBC's stance forces and torques are the
// torque mapper's (5.2)-(5.3): the trunk's single rigid body is then the whole robot, so the
// trunk task's residual is B F - w_d.
TEST(Wbc, ReproducesTheTorqueMapperOnMasslessLegs) {
  RobotDescription desc = robot("hyqreal")->description();
  for (auto& leg : desc.legs) {
    for (auto& b : leg.bodies) {
      b.mass *= 1e-6;
      b.inertia_com *= 1e-6;
    }
  }
  const auto model = std::make_shared<const Model>(desc);
  ControllerSettings cs = settingsFor(*model);
  cs.mapper.torque_limit = 0.0;
  cs.wbc.weight_torque = 0.0;
  cs.wbc.weight_acceleration = 1e-12;
  cs.wbc.weight_force = cs.mapper.weight_force;  // the mapper's objective
  cs.wbc.weight_moment = cs.mapper.weight_moment;
  const Mat3 I_B = inertiaOf(*model);
  WholeBodyController wbc(model, cs.mapper, cs.legs, cs.wbc, model->getTotalMass(), I_B);
  MapperDistribution mapper(model, cs.mapper, cs.legs);
  Data data(*model);
  std::mt19937 rng(3);
  const std::array<std::array<bool, kNumLegs>, 3> sets{{{true, false, false, true},
                                                          {true, true, true, true},
                                                          {true, true, false, true}}};
  for (const auto& stance : sets) {
    for (int trial = 0; trial < 5; ++trial) {
      RobotState x;
      x.p_WB.z() = model->getNominalTrunkHeight();
      x.q = model->getNominalJointAngles() + 0.05 * Vec12::Random();
      x.quat_WB = Quat(Eigen::AngleAxisd(0.05 * trial, Vec3(0.3, 1, 0.2).normalized()));
      for (int i = 3; i < 18; ++i) x.u[i] = uniform(rng, -0.5, 0.5);  // no trunk rotation
      Tick t;
      makeTick(t, *model, data, x, stance, rng);
      ControllerOutput by_mapper, by_wbc;
      mapper.calcTorques(t.d, by_mapper);
      wbc.calcTorques(t.d, by_wbc);
      ASSERT_EQ(by_mapper.mapper_status, QpStatus::Solved);
      ASSERT_EQ(by_wbc.mapper_status, QpStatus::Solved);
      const double f_scale = model->getTotalMass() * kGravity;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        EXPECT_LT((by_wbc.F_d[leg] - by_mapper.F_d[leg]).norm(), 1e-4 * f_scale)
            << "leg " << leg << " trial " << trial;
        if (!stance[leg]) continue;
        const Vec3 d_tau = (by_wbc.tau - by_mapper.tau).segment<3>(3 * leg);
        EXPECT_LT(d_tau.norm(), 1e-4 * std::max(1.0, by_mapper.tau.segment<3>(3 * leg).norm()))
            << "leg " << leg << " trial " << trial;
      }
    }
  }
}

// Tasks that cannot all hold degrade by weight: a desired wrench far outside the friction
// pyramids, swing references no torque can follow, no foot on the ground. Every answer is
// a solution with finite torques inside the limits where it could keep them.
TEST(Wbc, InfeasibleTasksDegradeByWeight) {
  const auto model = robot("hyq");
  const ControllerSettings cs = settingsFor(*model);
  WholeBodyController wbc(model, cs.mapper, cs.legs, cs.wbc, model->getTotalMass(),
                          inertiaOf(*model));
  Data data(*model);
  std::mt19937 rng(11);
  RobotState x;
  x.p_WB.z() = model->getNominalTrunkHeight();
  x.q = model->getNominalJointAngles();
  // Sideways pull 10x the weight: the trunk task gives, the pyramids hold.
  Tick t;
  makeTick(t, *model, data, x, {true, false, false, true}, rng);
  t.d.w_d.force = Vec3(0, 10 * model->getTotalMass() * kGravity, 0);
  WbcSolution s = wbc.solve(t.d);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_TRUE(s.swing_hard && s.torque_limited);
  for (int leg : {0, 3}) EXPECT_LE(std::abs(s.F[leg].y()), cs.mapper.friction * s.F[leg].z() + 1e-6);
  // Swing references 10 rad away: their accelerations cannot be constraints within the
  // torque limits, they become a weighted task.
  makeTick(t, *model, data, x, {true, false, false, true}, rng);
  t.d.q_d.segment<3>(3) += Vec3::Constant(10.0);
  s = wbc.solve(t.d);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_FALSE(s.swing_hard);
  EXPECT_TRUE(s.torque_limited);
  EXPECT_TRUE(s.tau.allFinite());
  const Vec12 tau_max = cs.mapper.torque_limit * model->getJointEffortLimits();
  EXPECT_TRUE(((s.tau.cwiseAbs() - tau_max).array() <= 1e-6).all());
  // In flight, the legs held at rest relative to the trunk: no contact forces, and the
  // robot falls as one rigid body, udot = [0; g; 0].
  makeTick(t, *model, data, x, {false, false, false, false}, rng);
  t.d.q_d = x.q;
  t.d.qd_d.setZero();
  t.d.qdd_d.setZero();
  s = wbc.solve(t.d);
  ASSERT_EQ(s.status, QpStatus::Solved);
  for (const Vec3& F : s.F) EXPECT_EQ(F, Vec3::Zero());
  Vec18 free_fall = Vec18::Zero();
  free_fall[5] = -kGravity;
  EXPECT_LT((s.udot - free_fall).cwiseAbs().maxCoeff(), 1e-8);
}

// Acceptance: C7 and C8 trot 10 s on both robots, and survive the push study's three 700 N
// pushes; the swing legs track their joint references.
TEST(Wbc, C7AndC8TrotAndSurvivePushesOnBothRobots) {
  for (const auto& name : test::robotNames()) {
    for (const char* config : {"C7", "C8"}) {
      const RolloutResult r = test::trotOnFlatGround(name, config);
      EXPECT_EQ(r.status, RolloutStatus::Ok) << name << " " << config << ": " << r.reason;
      double sum = 0.0;
      long n = 0;
      for (const RolloutSample& s : r.samples) {
        if (s.t < r.metrics_start) continue;
        for (int leg = 0; leg < kNumLegs; ++leg) {
          if (s.ctrl.stance[leg]) continue;
          sum += (s.ctrl.q_d - s.x.q).segment<3>(3 * leg).squaredNorm();
          n += 3;
        }
      }
      ASSERT_GT(n, 0);
      const double rms = std::sqrt(sum / n);
      EXPECT_LT(rms, 0.03) << name << " " << config << ": RMS swing joint error " << rms << " rad";
      const RolloutResult p = test::trotOnFlatGround(name, config, true);
      EXPECT_EQ(p.status, RolloutStatus::Ok) << name << " " << config << " pushed: " << p.reason;
    }
  }
}

// The disturbance decomposition's "wrench that moves the trunk", w_net, against an
// independent fact: standing still on the full plant it is the weight, [0, 0, m g, 0, 0, 0]
// (to 1 % of the weight in force and 5 N m in moment).
TEST(Disturbance, TheWrenchThatMovesAStandingTrunkIsTheWeight) {
  const auto model = robot("hyqreal");
  const double mg = model->getTotalMass() * kGravity;
  LocomotionController ctrl(model, findConfiguration("C1"), ControllerSettings{},
                            findGaitSequence("trot"));
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  RolloutSettings rs;
  rs.settle = 2.0;
  rs.duration = 0.004;
  const RolloutResult r = runRollout(plant, ctrl, rs);
  const TrunkDisturbance d = calcTrunkDisturbance(*model, r, 1.0, 2.0);
  const int net = 6;
  ASSERT_EQ(disturbanceQuantities()[net], "w_net");
  EXPECT_GT(d.ticks, 200);
  EXPECT_NEAR(d.rms[net][2], mg, 0.01 * mg);
  EXPECT_LT(d.rms[net].head<2>().norm(), 0.01 * mg);
  EXPECT_LT(d.rms[net].tail<3>().norm(), 5.0);
  // ... and the chain adds up: residual = e_map + w_li + e_ic + e_plant, component-wise RMS
  // bounded by the triangle inequality.
  const TrunkDisturbance t = calcTrunkDisturbance(*model, test::trotOnFlatGround("hyqreal", "C2"), 2.0, 8.0);
  for (int c = 0; c < 6; ++c) {
    EXPECT_LE(t.rms[10][c], t.rms[7][c] + t.rms[5][c] + t.rms[8][c] + t.rms[9][c] + 1e-9);
  }
  EXPECT_GT(t.rms[1].head<3>().norm(), 10.0);  // C2 compensates: w_ic is not zero
}

}  // namespace
}  // namespace trotlab
