// The reduced plant (sim/srb_plant.hpp): torque-free rotation of an asymmetric rigid body
// against its analytic solution (Jacobi elliptic functions), momentum conservation in free
// flight, standing under the controller, the contact law against the full plant's,
// determinism, and CVODE failures reported as `diverged`. Tolerances are stated with their
// reason next to each check.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "control/configuration.hpp"
#include "control/gait/gait.hpp"
#include "control/locomotion_controller.hpp"
#include "core/error.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"
#include "sim/srb_plant.hpp"
#include "terrain/terrain.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

// Jacobi elliptic functions sn, cn, dn of u with parameter m = k^2 (0 <= m < 1), by the
// arithmetic-geometric mean and descending Landen transformation (Abramowitz & Stegun
// 16.4): accurate to rounding.
void jacobiElliptic(double u, double m, double& sn, double& cn, double& dn) {
  double a[16], c[16];
  a[0] = 1.0;
  double b = std::sqrt(1.0 - m);
  c[0] = std::sqrt(m);
  int n = 0;
  while (std::abs(c[n]) > 1e-16 && n < 15) {
    a[n + 1] = 0.5 * (a[n] + b);
    c[n + 1] = 0.5 * (a[n] - b);
    b = std::sqrt(a[n] * b);
    ++n;
  }
  double phi = std::ldexp(a[n] * u, n);
  for (int i = n; i > 0; --i) phi = 0.5 * (phi + std::asin(c[i] / a[i] * std::sin(phi)));
  sn = std::sin(phi);
  cn = std::cos(phi);
  dn = std::sqrt(1.0 - m * sn * sn);
}

class SrbPlantTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = test::robot(GetParam()); }
  std::shared_ptr<const Model> model_;
};

INSTANTIATE_TEST_SUITE_P(Robots, SrbPlantTest, ::testing::ValuesIn(test::robotNames()),
                         [](const auto& info) { return info.param; });

PlantSettings tight() {
  PlantSettings ps;
  ps.model = "srb";
  ps.cvode_rel_tol = 1e-11;
  ps.cvode_abs_tol = 1e-13;
  ps.cvode_max_steps = 100000;
  return ps;
}

// Torque-free motion (no gravity, feet far above the ground) of the body with the robot's
// composite inertia. In principal axes (I1 < I2 < I3) with w(0) = (a, 0, c), a, c > 0 and
// L^2 > 2 E I2, Euler's equations have the solution (Landau & Lifshitz, Mechanics, 37)
//   w1 = A1 cn(s t, k), w2 = A2 sn(s t, k), w3 = A3 dn(s t, k),
//   A1^2 = (2 E I3 - L^2) / (I1 (I3 - I1)), A2^2 = (2 E I3 - L^2) / (I2 (I3 - I2)),
//   A3^2 = (L^2 - 2 E I1) / (I3 (I3 - I1)), s^2 = (I3 - I2)(L^2 - 2 E I1) / (I1 I2 I3),
//   k^2 = (I2 - I1)(2 E I3 - L^2) / ((I3 - I2)(L^2 - 2 E I1)).
// The plant integrates its attitude relative to a closed-form prediction from each hold's
// start, so the check covers that prediction, the attitude kinematics and frame handling.
// Over 3 s (750 holds, about a period of the nutation) at tolerances 1e-11 / 1e-13 the
// global error stays far below 1e-7 rad/s (5e-8 relative to |w| ~ 2 rad/s), which in turn
// is far below any modelling error (a wrong sign or axis gives O(1)).
TEST_P(SrbPlantTest, TorqueFreeRotationFollowsTheAnalyticSolution) {
  SrbPlant plant(model_, std::make_shared<FlatTerrain>(), tight());
  plant.setGravity(false);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(plant.getInertia());
  const Vec3 I = eig.eigenvalues();  // ascending
  Mat3 V = eig.eigenvectors();
  if (V.determinant() < 0.0) V.col(0) *= -1.0;
  ASSERT_LT(I[0], I[1]);
  ASSERT_LT(I[1], I[2]);
  const Vec3 w0_p(0.5, 0.0, 2.0);  // principal axes
  const double L2 = (I.asDiagonal() * w0_p).squaredNorm(), E2 = w0_p.dot(I.asDiagonal() * w0_p);
  ASSERT_GT(L2, E2 * I[1]);  // rotation about the axis of largest inertia (the case above)
  const double A1 = std::sqrt((E2 * I[2] - L2) / (I[0] * (I[2] - I[0])));
  const double A2 = std::sqrt((E2 * I[2] - L2) / (I[1] * (I[2] - I[1])));
  const double A3 = std::sqrt((L2 - E2 * I[0]) / (I[2] * (I[2] - I[0])));
  const double s = std::sqrt((I[2] - I[1]) * (L2 - E2 * I[0]) / (I[0] * I[1] * I[2]));
  const double m = (I[1] - I[0]) * (E2 * I[2] - L2) / ((I[2] - I[1]) * (L2 - E2 * I[0]));
  RobotState x0 = standingState(*model_);
  x0.p_WB.z() += 10.0;
  x0.quat_WB = Quat(Eigen::AngleAxisd(0.3, Vec3(0.2, 1.0, -0.4).normalized()));
  const Mat3 R0 = x0.quat_WB.toRotationMatrix();
  x0.u.head<3>() = R0 * V * w0_p;  // World axes
  x0.u.segment<3>(3) = Vec3(0.3, -0.2, 0.1);
  plant.reset(x0);
  const Vec6 h0 = plant.calcMomentum();
  const Vec3 c0 = plant.calcCenterOfMass();
  double max_err = 0.0, max_dL = 0.0;
  for (int k = 1; k <= 750; ++k) {
    plant.advance(0.004);
    const double t = plant.getTime();
    double sn, cn, dn;
    jacobiElliptic(s * t, m, sn, cn, dn);
    const Vec3 w_p = V.transpose() * plant.getBodyAngularVelocity();
    max_err = std::max(max_err, (w_p - Vec3(A1 * cn, A2 * sn, A3 * dn)).norm());
    const Vec6 h = plant.calcMomentum();
    max_dL = std::max(max_dL, (h.tail<3>() - h0.tail<3>()).norm());
    // No force: the linear momentum is constant and the CoM moves uniformly (rounding).
    ASSERT_LE((h.head<3>() - h0.head<3>()).norm(), 1e-12 * h0.head<3>().norm());
    const Vec3 v_C0 = h0.head<3>() / plant.getMass();
    ASSERT_LE((plant.calcCenterOfMass() - (c0 + t * v_C0)).norm(), 1e-9);
    for (const FootContact& c : plant.getContacts()) ASSERT_FALSE(c.active);
  }
  EXPECT_LE(max_err, 1e-7) << "largest |w - w_analytic| [rad/s]";
  // World angular momentum about the CoM is constant. Without contact or push the plant's
  // momentum state does not change, so L = R I_B w_B comes back through the quaternion and
  // the rate conversions to rounding (~1e-15 relative); 1e-12 catches a wrong frame there.
  EXPECT_LE(max_dL, 1e-12 * h0.tail<3>().norm()) << "largest |L - L0| [kg m^2/s]";
}

// The body state's largest errors against the Newton-Euler equations over `holds` holds of
// 4 ms of held contact forces (the feet at their anchors, forces that change every hold, by
// `rate` times a reference rate, and turn the body): a classical RK4 integration of c, v,
// q_WB and w_B written here (m dv/dt = sum F + m g, I_B dw_B/dt = R^T sum (a_i - c) x F_i -
// w_B x I_B w_B, dq/dt = q (0, w_B) / 2) with 1e-5 s steps, whose error (~1e-14) is far
// below the checks below.
struct NewtonEulerErrors {
  double c = 0.0, v = 0.0, q = 0.0, w = 0.0;  // [m, m/s, rad, rad/s]
  double turned = 0.0;                         // largest |w_B| [rad/s]
  long steps = 0;                              // CVODE's steps
};

NewtonEulerErrors calcNewtonEulerErrors(const std::shared_ptr<const Model>& model,
                                         const PlantSettings& ps, int holds, double rate) {
  SrbPlant plant(model, std::make_shared<FlatTerrain>(), ps);
  plant.reset(standingState(*model));
  const double m = plant.getMass();
  const Mat3 I = plant.getInertia(), I_inv = I.inverse();
  const double w = m * kGravity;
  ControllerOutput out;
  out.q_d = model->getNominalJointAngles();
  out.stance.fill(true);
  // The reference: body state (c, v, q, w_B) after reset.
  Vec3 c = plant.calcCenterOfMass(), v = plant.calcMomentum().head<3>() / m;
  Quat q = plant.getState().quat_WB;
  Vec3 w_B = plant.getBodyAngularVelocity();
  struct Deriv {
    Vec3 dc, dv;
    Eigen::Vector4d dq;
    Vec3 dw;
  };
  std::array<Vec3, kNumLegs> a, F;
  auto deriv = [&](const Vec3& c_, const Vec3& v_, const Eigen::Vector4d& q_, const Vec3& w_) {
    const Mat3 R = Quat(q_[0], q_[1], q_[2], q_[3]).normalized().toRotationMatrix();
    Vec3 f = -m * kGravity * Vec3::UnitZ(), n = Vec3::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      f += F[leg];
      n += (a[leg] - c_).cross(F[leg]);
    }
    Deriv d;
    d.dc = v_;
    d.dv = f / m;
    d.dw = I_inv * (R.transpose() * n - w_.cross(I * w_));
    d.dq << 0.5 * (-q_[1] * w_.x() - q_[2] * w_.y() - q_[3] * w_.z()),
        0.5 * (q_[0] * w_.x() + q_[2] * w_.z() - q_[3] * w_.y()),
        0.5 * (q_[0] * w_.y() + q_[3] * w_.x() - q_[1] * w_.z()),
        0.5 * (q_[0] * w_.z() + q_[1] * w_.y() - q_[2] * w_.x());
    return d;
  };
  NewtonEulerErrors err;
  for (int k = 0; k < holds; ++k) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      // About a quarter of the weight each, unequal, with tangential parts inside the cone.
      const double s = std::sin(1.3 * rate * k + leg);
      out.F_c[leg] = Vec3(0.05 * w * s, -0.04 * w * std::cos(0.7 * rate * k + 2 * leg),
                          w * (0.25 + 0.08 * s * (isFront(leg) ? 1.0 : -1.0)));
    }
    plant.applyControl(out);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const FootContact& fc = plant.getContacts()[leg];
      EXPECT_TRUE(fc.active);
      F[leg] = fc.force_W;
      EXPECT_LE((F[leg] - out.F_c[leg]).norm(), 1e-9 * w) << "passed by the contact law";
      a[leg] = fc.point_W + model->description().legs[leg].foot_radius * Vec3::UnitZ();
    }
    plant.advance(0.004);
    Eigen::Vector4d qv(q.w(), q.x(), q.y(), q.z());
    const double h = 1e-5;
    for (int i = 0; i < 400; ++i) {
      const Deriv k1 = deriv(c, v, qv, w_B);
      const Deriv k2 = deriv(c + 0.5 * h * k1.dc, v + 0.5 * h * k1.dv, qv + 0.5 * h * k1.dq,
                             w_B + 0.5 * h * k1.dw);
      const Deriv k3 = deriv(c + 0.5 * h * k2.dc, v + 0.5 * h * k2.dv, qv + 0.5 * h * k2.dq,
                             w_B + 0.5 * h * k2.dw);
      const Deriv k4 = deriv(c + h * k3.dc, v + h * k3.dv, qv + h * k3.dq, w_B + h * k3.dw);
      c += h / 6.0 * (k1.dc + 2.0 * k2.dc + 2.0 * k3.dc + k4.dc);
      v += h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
      qv += h / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
      w_B += h / 6.0 * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
    }
    q = Quat(qv[0], qv[1], qv[2], qv[3]).normalized();
    err.c = std::max(err.c, (plant.calcCenterOfMass() - c).norm());
    err.v = std::max(err.v, (plant.calcMomentum().head<3>() / m - v).norm());
    err.q = std::max(err.q, plant.getState().quat_WB.angularDistance(q));
    err.w = std::max(err.w, (plant.getBodyAngularVelocity() - w_B).norm());
    err.turned = std::max(err.turned, w_B.norm());
  }
  err.steps = plant.getStepCount();
  return err;
}

// At tolerances 1e-11 / 1e-13, over 10 holds the state agrees to 1e-9 (m, m/s, rad, rad/s), where a
// wrong moment arm, sign or frame gives errors of 1e-4 and more.
TEST_P(SrbPlantTest, HeldContactForcesMoveTheBodyAsNewtonEulerSays) {
  SCOPED_TRACE("tolerance 1e-11, 10 holds");
  const NewtonEulerErrors err = calcNewtonEulerErrors(model_, tight(), 10, 1.0);
  EXPECT_GT(err.turned, 0.05) << "the forces turn the body [rad/s]";
  EXPECT_LE(err.c, 1e-9) << "CoM [m]";
  EXPECT_LE(err.v, 1e-9) << "CoM velocity [m/s]";
  EXPECT_LE(err.q, 1e-9) << "attitude [rad]";
  EXPECT_LE(err.w, 1e-9) << "body rate [rad/s]";
}

// At the default tolerances, over 150 holds whose forces spin the body up to 0.5-1.6 rad/s:
// the CoM's motion is closed form (rounding); the attitude, integrated relative to its
// third-order prediction, stays within 2 microradians and the body rate within 1e-5 rad/s,
// in about one CVODE step per hold (at most 1.5 allowed). These bounds are empirical, a few
// times what the prediction achieves on both robots (the tolerances alone would allow ~5e-5
// rad over 150 holds), so they catch a regression in the prediction's coefficients;
// integrating the quaternion itself from each hold's start (the plant's formulation before
// the prediction) misses the attitude bound and takes five steps per hold.
TEST_P(SrbPlantTest, AtTheDefaultTolerancesTheAttitudeStaysWithinMicroradians) {
  PlantSettings ps;
  ps.model = "srb";
  SCOPED_TRACE("default tolerances, 150 holds");
  const NewtonEulerErrors err = calcNewtonEulerErrors(model_, ps, 150, 0.17);
  EXPECT_GT(err.turned, 0.5) << "the forces turn the body [rad/s]";
  EXPECT_LE(err.c, 1e-12) << "CoM [m]";
  EXPECT_LE(err.v, 1e-12) << "CoM velocity [m/s]";
  EXPECT_LE(err.q, 2e-6) << "attitude [rad]";
  EXPECT_LE(err.w, 1e-5) << "body rate [rad/s]";
  EXPECT_LE(err.steps, 225) << "CVODE steps in 150 holds";
}

// Standing under the controller (C1 and C5, walking = false) on the reduced plant, then
// the same on the full plant: at rest the feet carry the weight. On the reduced plant the
// sum of the contact forces is the body's momentum rate plus m g exactly, so at rest it is m
// g to the residual acceleration (measured ~1e-6 relative after 1.5 s; 1e-4 allowed); and the
// full plant's static contact forces, commanded on the reduced plant at the full plant's
// state, come back unchanged (inside the friction cone: the contact law passes them) and
// give the same net wrench.
TEST_P(SrbPlantTest, StandingCarriesTheWeightAndAgreesWithTheFullPlant) {
  PlantSettings ps;
  ps.model = "srb";
  const double mg = model_->getTotalMass() * kGravity;
  for (const char* config : {"C1", "C5"}) {
    SCOPED_TRACE(config);
    SrbPlant plant(model_, std::make_shared<FlatTerrain>(), ps);
    LocomotionController ctrl(model_, findConfiguration(config), ControllerSettings{},
                              findGaitSequence("trot"));
    RolloutSettings rs;
    rs.settle = 2.0;
    rs.duration = 0.004;
    const RolloutResult r = runRollout(plant, ctrl, rs, {}, false);
    ASSERT_EQ(r.status, RolloutStatus::Ok) << r.reason;
    const RolloutSample& rest = r.samples[r.samples.size() - 3];  // the last one standing
    ASSERT_LT(rest.t, rs.settle);
    Vec3 f = Vec3::Zero();
    for (const FootContact& c : rest.contact) {
      EXPECT_TRUE(c.active);
      f += c.force_W;
    }
    EXPECT_NEAR(f.z(), mg, 1e-4 * mg);
    EXPECT_LE(f.head<2>().norm(), 1e-4 * mg);
    EXPECT_LE(rest.x.u.segment<3>(3).norm(), 1e-3) << "trunk speed [m/s]";
    EXPECT_NEAR(rest.x.p_WB.z(), model_->getNominalTrunkHeight(), 0.02);
  }
  // The full plant at rest under C1.
  SimbodyPlant full(model_, std::make_shared<FlatTerrain>(), PlantSettings{});
  LocomotionController ctrl(model_, findConfiguration("C1"), ControllerSettings{},
                            findGaitSequence("trot"));
  RolloutSettings rs;
  rs.settle = 2.0;
  rs.duration = 0.004;
  const RolloutResult r = runRollout(full, ctrl, rs, {}, false);
  ASSERT_EQ(r.status, RolloutStatus::Ok) << r.reason;
  const RolloutSample& last = r.samples[r.samples.size() - 3];
  ASSERT_LT(last.t, rs.settle);
  SrbPlant reduced(model_, std::make_shared<FlatTerrain>(), ps);
  reduced.reset(last.x);
  ControllerOutput out;
  out.q_d = last.x.q;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    ASSERT_TRUE(last.contact[leg].active);
    ASSERT_TRUE(reduced.getContacts()[leg].active) << "leg " << leg;
    out.stance[leg] = true;
    out.F_c[leg] = last.contact[leg].force_W;
  }
  reduced.applyControl(out);
  Vec3 f_full = Vec3::Zero(), f_red = Vec3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    // Passed unchanged up to the rounding of f_n = k_n (n.F / k_n).
    EXPECT_LE((reduced.getContacts()[leg].force_W - last.contact[leg].force_W).norm(),
              1e-9 * mg)
        << "leg " << leg;
    f_full += last.contact[leg].force_W;
    f_red += reduced.getContacts()[leg].force_W;
  }
  // The full plant is at rest: its contact forces carry the weight (its legs' small
  // residual motion: 1e-3).
  EXPECT_NEAR(f_full.z(), mg, 1e-3 * mg);
  EXPECT_LE((f_red - f_full).norm(), 1e-8 * mg);
}

// The contact law of a massless foot (what the reduced plant applies) is the full plant's
// spring-damper law at the static deflection: for random deflections of a point foot at
// rest (penetration, stiction-spring stretch; sticking and sliding), on random ground
// normals, the full law's force commanded on the reduced law comes back unchanged, pulling
// gives nothing, and a force outside the friction cone keeps its normal part and direction
// with its tangential part cut to mu f_n (rounding: 1e-12 relative).
TEST(SrbContactLaw, AgreesWithTheFullPlantsLawOnAPointFoot) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ContactSettings cs;
  int sliding = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 n = Vec3(0.3 * u(rng), 0.3 * u(rng), 1.0).normalized();
    ContactPoint cp;
    cp.hit = true;
    cp.penetration = 0.004 * (0.5 + 0.5 * u(rng));
    cp.normal = n;
    cp.p_ground = Vec3(u(rng), u(rng), 0.0);
    Vec3 e(0.01 * u(rng), 0.01 * u(rng), 0.0);
    e -= n.dot(e) * n;
    Vec3 anchor = cp.p_ground - e;
    const ContactForce full = calcContactForce(cs, cp, Vec3::Zero(), anchor);
    sliding += full.sliding;
    const ContactForce red = calcCommandedContactForce(cs, n, full.force_W);
    const double scale = full.force_W.norm();
    EXPECT_LE((red.force_W - full.force_W).norm(), 1e-12 * scale) << "trial " << k;
    // Pulling: nothing.
    EXPECT_EQ(calcCommandedContactForce(cs, n, -full.force_W).force_W, Vec3::Zero());
    // Outside the cone: tangential part scaled onto the cone, normal part kept.
    const double f_n = n.dot(full.force_W);
    const Vec3 t = (full.force_W - f_n * n).normalized();
    const Vec3 outside = f_n * n + 3.0 * cs.friction * f_n * t;
    const ContactForce capped = calcCommandedContactForce(cs, n, outside);
    EXPECT_TRUE(capped.sliding);
    EXPECT_LE((capped.force_W - (f_n * n + cs.friction * f_n * t)).norm(), 1e-12 * scale);
  }
  // Both regimes were exercised.
  EXPECT_GT(sliding, 10);
  EXPECT_LT(sliding, 190);
}

// A remainder of a tick a few rounding units of t long (a touchdown found a hair before the
// tick's end leaves one) is advanced: CVODE's own first-step estimate refuses such an
// interval (CV_TOO_CLOSE), so the plant gives it the whole segment as the first step. No
// failure, and the free flight over it moves nothing beyond rounding.
TEST_P(SrbPlantTest, ARemainderTooShortForCvodeIsAdvanced) {
  SrbPlant plant(model_, std::make_shared<FlatTerrain>(), PlantSettings{});
  plant.setGravity(false);
  RobotState x0 = standingState(*model_);
  x0.p_WB.z() += 10.0;
  x0.u.head<3>() = Vec3(0.3, -0.2, 0.5);
  x0.u.segment<3>(3) = Vec3(0.4, 0.0, 0.1);
  plant.reset(x0);
  for (int k = 0; k < 250; ++k) plant.advance(0.004);
  const double t = plant.getTime();
  const Vec3 c = plant.calcCenterOfMass();
  const Vec6 h = plant.calcMomentum();
  ASSERT_NEAR(t, 1.0, 1e-12);
  ASSERT_NO_THROW(plant.advance(1.5 * std::numeric_limits<double>::epsilon() * t));
  EXPECT_GT(plant.getTime(), t);
  EXPECT_TRUE(plant.isFinite());
  EXPECT_LE((plant.calcCenterOfMass() - c).norm(), 1e-12) << "[m]";
  EXPECT_LE((plant.calcMomentum() - h).norm(), 1e-12 * h.norm()) << "momentum";
}

// A free foot touches the ground where its reference meets it (CVODE's root finding, not at
// the next hold): dropped level from 5 cm while moving forward at 1 m/s with the joints held,
// every foot touches in the hold that contains the analytic time t* = sqrt(2 h / g), at the
// point it had reached then, x(0) + 1 m/s t*. A touchdown found only at a hold's start would
// sit up to 4 mm further on; 1e-6 m allowed (tolerance 1e-11 gives ~1e-9 m).
TEST_P(SrbPlantTest, TouchdownIsFoundWhereTheFootMeetsTheGround) {
  SrbPlant plant(model_, std::make_shared<FlatTerrain>(), tight());
  RobotState x0 = standingState(*model_);
  const double h = 0.05, vx = 1.0;
  x0.p_WB.z() += h;
  x0.u.segment<3>(3) = Vec3(vx, 0.0, 0.0);
  plant.reset(x0);
  const double t_hit = std::sqrt(2.0 * h / kGravity);
  std::array<double, kNumLegs> x_start;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    x_start[leg] = (x0.p_WB + model_->getNominalFootPositions()[leg]).x();
    ASSERT_FALSE(plant.getContacts()[leg].active);
  }
  for (int k = 0; k < 60; ++k) {
    const double t = plant.getTime();
    plant.advance(0.004);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const FootContact& c = plant.getContacts()[leg];
      if (plant.getTime() < t_hit - 1e-9) {
        EXPECT_FALSE(c.active) << "t = " << plant.getTime();
      } else if (t > t_hit - 0.004) {
        ASSERT_TRUE(c.active) << "t = " << plant.getTime();
        EXPECT_NEAR(c.point_W.x(), x_start[leg] + vx * t_hit, 1e-6) << "leg " << leg;
      }
    }
  }
}

// The CoM and its velocity that the controller computes from the reported state with the
// full model (setState: trunk pose, joint angles and speeds) are the body's, while the
// robot trots (legs swinging, feet touching down): the reported trunk origin is placed for
// it. The two-pass placement leaves a second-order error (measured ~1e-10 m); 1e-7 m and
// 1e-5 m/s are far below the legs' CoM shift (~1 cm) that an inconsistent placement gives.
TEST_P(SrbPlantTest, TheControllersCenterOfMassIsTheBodys) {
  PlantSettings ps;
  ps.model = "srb";
  SrbPlant plant(model_, std::make_shared<FlatTerrain>(), ps);
  LocomotionController ctrl(model_, findConfiguration("C5"), ControllerSettings{},
                            findGaitSequence("trot"));
  const RobotState x0 = standingState(*model_);
  plant.reset(x0);
  ctrl.reset(x0);
  Data data(*model_);
  double max_dp = 0.0, max_dv = 0.0;
  for (int k = 0; k < 500; ++k) {
    ControllerInput in;
    in.t = k * 0.004;
    in.walking = in.t >= 0.5;
    in.gait_time = std::max(0.0, in.t - 0.5);
    in.command.v_H.x() = 0.4;
    in.x = plant.getState();
    for (int leg = 0; leg < kNumLegs; ++leg) in.contact[leg] = plant.getContacts()[leg].active;
    plant.applyControl(ctrl.update(in));
    plant.advance(0.004);
    setState(*model_, data, plant.getState());
    max_dp = std::max(max_dp, (data.p_WC - plant.calcCenterOfMass()).norm());
    max_dv = std::max(max_dv, (data.v_WC - plant.calcMomentum().head<3>() / plant.getMass()).norm());
  }
  EXPECT_LE(max_dp, 1e-7) << "[m]";
  EXPECT_LE(max_dv, 1e-5) << "[m/s]";
}

// The same command twice gives bit-identical rollouts (a trot with a push and a switch).
TEST_P(SrbPlantTest, RolloutsAreDeterministic) {
  PlantSettings ps;
  ps.model = "srb";
  auto run = [&] {
    SrbPlant plant(model_, std::make_shared<FlatTerrain>(), ps);
    LocomotionController ctrl(model_, findConfiguration("C5"), ControllerSettings{},
                              findGaitSequence("trot"));
    RolloutSettings rs;
    rs.duration = 2.0;
    rs.command.v_H.x() = 0.4;
    rs.pushes.push_back(Push{300.0, 1.0, 0.1, Vec3::UnitY(), true});
    return runRollout(plant, ctrl, rs, {{1.5, findConfiguration("C6")}}, false);
  };
  const RolloutResult a = run(), b = run();
  ASSERT_EQ(a.status, RolloutStatus::Ok) << a.reason;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].x.p_WB, b.samples[i].x.p_WB) << "sample " << i;
    ASSERT_EQ(a.samples[i].x.quat_WB.coeffs(), b.samples[i].x.quat_WB.coeffs());
    ASSERT_EQ(a.samples[i].x.q, b.samples[i].x.q);
    ASSERT_EQ(a.samples[i].x.u, b.samples[i].x.u);
    ASSERT_EQ(a.samples[i].ctrl.tau, b.samples[i].ctrl.tau);
  }
  ASSERT_EQ(a.touchdowns.size(), b.touchdowns.size());
  EXPECT_GE(a.touchdowns.size(), 8u);
}

// CVODE refusing (here: the tightest tolerances allowed need more internal steps than
// plant.cvode_max_steps allows in a segment, since the attitude's prediction leaves a
// residual that 1e-12 resolves only in several steps once the robot walks) ends the rollout
// as `diverged` with CVODE's return flag named, and no sample holds a NaN.
TEST_P(SrbPlantTest, CvodeFailureIsDivergedWithTheFlagNamed) {
  PlantSettings ps;
  ps.model = "srb";
  ps.cvode_rel_tol = 1e-12;
  ps.cvode_abs_tol = 1e-14;
  ps.cvode_max_steps = 2;
  SrbPlant plant(model_, std::make_shared<FlatTerrain>(), ps);
  LocomotionController ctrl(model_, findConfiguration("C1"), ControllerSettings{},
                            findGaitSequence("trot"));
  RolloutSettings rs;
  rs.duration = 1.0;
  const RolloutResult r = runRollout(plant, ctrl, rs, {}, false);
  EXPECT_EQ(r.status, RolloutStatus::Diverged);
  EXPECT_NE(r.reason.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.reason;
  for (const RolloutSample& smp : r.samples) {
    ASSERT_TRUE(smp.x.p_WB.allFinite() && smp.x.q.allFinite() && smp.x.u.allFinite());
  }
  // Tolerances CVODE could not meet in double precision are refused where they enter.
  PlantSettings bad;
  bad.model = "srb";
  bad.cvode_rel_tol = 1e-15;
  EXPECT_THROW(makePlant(model_, std::make_shared<FlatTerrain>(), bad), InputError);
}

}  // namespace
}  // namespace trotlab
