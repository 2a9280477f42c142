// The simulation plant (sim/plant.hpp): free-flight conservation laws, quasi-static standing
// under the controller, energy bookkeeping of the contact model at impact, and determinism
// of closed-loop rollouts. Initial states come from fixed-seed std::mt19937. Tolerances are
// stated, with their reason (and the measured values they were set from), next to each check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "control/configuration.hpp"
#include "core/error.hpp"
#include "control/gait/gait.hpp"
#include "control/locomotion_controller.hpp"
#include "sim/simbody_plant.hpp"
#include "sim/rollout.hpp"
#include "terrain/terrain.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

class PlantTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = test::robot(GetParam()); }
  const Model& model() const { return *model_; }
  std::unique_ptr<SimbodyPlant> makePlant(PlantSettings s = {}) const {
    return std::make_unique<SimbodyPlant>(model_, std::make_shared<FlatTerrain>(), s);
  }
  std::shared_ptr<const Model> model_;
};

INSTANTIATE_TEST_SUITE_P(Robots, PlantTest, ::testing::ValuesIn(test::robotNames()),
                         [](const auto& info) { return info.param; });

bool anyContact(const SimbodyPlant& p) {
  for (const auto& c : p.getContacts())
    if (c.active) return true;
  return false;
}

// 6. Free fall: no contact, zero joint torques. Only gravity acts (uniform, through the
// CoM), so in the exact dynamics the linear momentum changes by -m g t along z only, the
// angular momentum about the CoM is constant and the CoM is a parabola.
//
// The plant's semi-implicit Euler step (u += h udot, then q from the new u) conserves these
// exactly only when the momenta are linear in the configuration update, i.e. for a pure
// translation of the rigid robot. With trunk rotation or joint motion, P = m J_C(q) u and
// H_C = A_C(q) u change with q at fixed u, and the step leaves an O(h^2) error per step,
// O(h) after a fixed time (measured below: halving h halves the drift). So:
//   a) pure translation: exact to rounding (1e-9 relative, as conservation should be);
//   b) random speeds: drift within a bound proportional to h, and first order in h.

struct FreeFall {
  double dP_xy = 0, dP_z = 0, dH = 0, P_scale = 1, H_scale = 1;  // drift and scales
  double dz_cont = 0, dz_disc = 0, dxy = 0;  // CoM vs the parabola (continuous, discrete)
  double h = 0, t = 0;
};

FreeFall runFreeFall(const std::shared_ptr<const Model>& model, const RobotState& x0,
                     double h, double duration) {
  PlantSettings ps;
  if (h > 0) ps.time_step = h;
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), ps);
  FreeFall r;
  r.h = plant.settings().time_step;
  const double m = model->getTotalMass();
  plant.reset(x0);
  plant.setJointTorques(Vec12::Zero());
  const Vec6 mom0 = plant.calcMomentum();
  const Vec3 c0 = plant.calcCenterOfMass();
  const int n = static_cast<int>(std::lround(duration / r.h));
  for (int k = 0; k < n; ++k) {
    plant.advance(r.h);
    if (anyContact(plant)) {
      ADD_FAILURE() << "contact in free fall at step " << k;
      return r;
    }
    // Largest angular-momentum deviation over the flight.
    r.dH = std::max(r.dH, (plant.calcMomentum().tail<3>() - mom0.tail<3>()).norm());
  }
  r.t = plant.getTime();
  const double t = r.t, g = kGravity;
  const Vec6 mom = plant.calcMomentum();
  const Vec3 c = plant.calcCenterOfMass();
  r.P_scale = std::max(mom0.head<3>().norm(), m * 1.0);  // at least m * 1 m/s
  r.H_scale = std::max(mom0.tail<3>().norm(), 1.0);      // at least 1 N m s
  r.dP_xy = (mom.head<2>() - mom0.head<2>()).norm();
  r.dP_z = std::abs(mom[2] - (mom0[2] - m * g * t));
  const double vz0 = mom0[2] / m;
  // Continuous parabola; the semi-implicit Euler sequence z_n = z0 + n h v0 - g h^2
  // n (n + 1) / 2 lies exactly g h t / 2 below it.
  r.dz_cont = c.z() - (c0.z() + vz0 * t - 0.5 * g * t * t);
  r.dz_disc = c.z() - (c0.z() + vz0 * t - 0.5 * g * t * t - 0.5 * g * r.h * t);
  r.dxy = (c.head<2>() - (c0.head<2>() + t * mom0.head<2>() / m)).norm();
  return r;
}

TEST_P(PlantTest, FreeFallPureTranslationIsExact) {
  RobotState x0 = standingState(model());
  x0.p_WB.z() += 1.0;  // feet 1 m above the ground
  x0.u.segment<3>(3) = Vec3(0.4, -0.3, 0.8);  // translation only: the robot stays rigid
  const FreeFall r = runFreeFall(model_, x0, 0.0, 0.3);
  ASSERT_NEAR(r.t, 0.3, 1e-12);
  std::printf("[ info ] %s pure translation: dP_xy/P %.3g, dP_z/P %.3g, |dH| %.3g N m s, "
              "CoM z vs discrete parabola %.3g m, vs continuous %.3g m (h %g s)\n",
              GetParam().c_str(), r.dP_xy / r.P_scale, r.dP_z / r.P_scale, r.dH, r.dz_disc,
              r.dz_cont, r.h);
  // Every step adds exactly h * (-m g) to P (the speeds of a rigid translation enter
  // linearly): rounding over 300 steps ~1e-13 relative; 1e-9 as for a conservation law.
  EXPECT_LE(r.dP_xy, 1e-9 * r.P_scale);
  EXPECT_LE(r.dP_z, 1e-9 * r.P_scale);
  EXPECT_LE(r.dH, 1e-9);  // H0 = 0 and stays 0 (rounding ~1e-15 N m s)
  // The CoM moves exactly on the discrete (semi-implicit Euler) parabola: rounding on
  // O(1 m) positions, 1e-9 m; the continuous one is g h t / 2 (O(dt)) above it.
  EXPECT_LE(std::abs(r.dz_disc), 1e-9);
  EXPECT_LE(r.dxy, 1e-9);
  EXPECT_NEAR(r.dz_cont, -0.5 * kGravity * r.h * r.t, 1e-9);
}

TEST_P(PlantTest, FreeFallConservesMomentumToFirstOrder) {
  std::mt19937 rng(GetParam() == "hyq" ? 601 : 602);
  for (int trial = 0; trial < 3; ++trial) {
    RobotState x0 = standingState(model());
    x0.p_WB.z() += 1.0;  // feet 1 m above the ground
    for (int i = 0; i < 3; ++i) x0.u[i] = test::uniform(rng, -1.0, 1.0);  // rad/s
    for (int i = 3; i < 5; ++i) x0.u[i] = test::uniform(rng, -0.5, 0.5);  // m/s
    x0.u[5] = test::uniform(rng, 0.0, 1.0);  // upwards, so the feet stay well clear
    for (int j = 6; j < kNumDofs; ++j) x0.u[j] = test::uniform(rng, -2.0, 2.0);  // rad/s
    const FreeFall a = runFreeFall(model_, x0, 0.0, 0.3);        // default step h
    const FreeFall b = runFreeFall(model_, x0, 0.5 * a.h, 0.3);  // h / 2
    ASSERT_NEAR(a.t, 0.3, 1e-12);
    ASSERT_NEAR(b.t, 0.3, 1e-12);
    const double pa = std::hypot(a.dP_xy, a.dP_z) / a.P_scale;
    const double pb = std::hypot(b.dP_xy, b.dP_z) / b.P_scale;
    const double ha = a.dH / a.H_scale, hb = b.dH / b.H_scale;
    std::printf("[ info ] %s free fall %d (h %g s): dP/P %.3g (h/2: %.3g), max |dH|/|H0| "
                "%.3g (h/2: %.3g), |H0| %.3g N m s, CoM z vs continuous %.3g m, vs discrete "
                "%.3g m, xy %.3g m\n",
                GetParam().c_str(), trial, a.h, pa, pb, ha, hb, a.H_scale, a.dz_cont,
                a.dz_disc, a.dxy);
    // Drift bounds proportional to h (t = 0.3 s): measured dP/P <= 6.7e-5 and
    // |dH|/|H0| <= 7.6e-4 at h = 1e-3 s over both robots and all trials (speeds up to
    // 1 rad/s trunk, 2 rad/s joints). Bounds: 0.25 h/s and 2.0 h/s, i.e. ~3x the largest
    // measurement; a missing force, a wrong frame or a first-order-wrong update would give
    // O(1e-2..1) relative errors.
    EXPECT_LE(pa, 0.25 * a.h) << "trial " << trial;
    EXPECT_LE(ha, 2.0 * a.h) << "trial " << trial;
    // First order in h: halving the step halves the drift (ratio 2 within 25%: the O(h^2)
    // remainder and the chaotic joint motion shift it slightly).
    EXPECT_NEAR(pa / pb, 2.0, 0.5) << "trial " << trial;
    EXPECT_NEAR(ha / hb, 2.0, 0.5) << "trial " << trial;
    // CoM height: O(dt) off the continuous parabola, dominated by the integrator's exact
    // -g h t / 2 (1.5e-3 m at h = 1e-3 s); what the rotation and joint motion add
    // (measured < 2e-5 m at h = 5e-4) stays below 10% of it.
    EXPECT_LE(std::abs(a.dz_cont), kGravity * a.h * a.t) << "trial " << trial;
    EXPECT_LE(std::abs(a.dz_disc), 0.1 * 0.5 * kGravity * a.h * a.t) << "trial " << trial;
    EXPECT_LE(a.dxy, 0.1 * 0.5 * kGravity * a.h * a.t) << "trial " << trial;
  }
}

// 7. Standing under the controller (C1, walking = false): the feet carry the weight and
// the trunk holds its nominal height.
TEST_P(PlantTest, StandingCarriesTheWeight) {
  auto plant = makePlant();
  LocomotionController ctrl(model_, findConfiguration("C1"), ControllerSettings{},
                            findGaitSequence("trot"));
  const RobotState x0 = standingState(model());
  plant->reset(x0);
  ctrl.reset(x0);
  constexpr double kRate = 250.0, kDuration = 2.0, kWindow = 0.5;
  const int n = static_cast<int>(std::lround(kDuration * kRate));
  double sum_fz = 0.0, sum_z = 0.0, max_dz = 0.0;
  int samples = 0;
  for (int k = 0; k < n; ++k) {
    ControllerInput in;
    in.t = k / kRate;
    in.walking = false;
    in.x = plant->getState();
    for (int leg = 0; leg < kNumLegs; ++leg) in.contact[leg] = plant->getContacts()[leg].active;
    const ControllerOutput& out = ctrl.update(in);
    plant->setJointTorques(out.tau);
    plant->advance(1.0 / kRate);
    ASSERT_TRUE(plant->isFinite());
    if (plant->getTime() > kDuration - kWindow - 1e-9) {
      double fz = 0.0;
      for (const auto& c : plant->getContacts()) fz += c.force_W.z();
      sum_fz += fz;
      const double z = plant->getState().p_WB.z();
      sum_z += z;
      max_dz = std::max(max_dz, std::abs(z - model().getNominalTrunkHeight()));
      ++samples;
    }
  }
  ASSERT_GT(samples, 100);
  const double mg = model().getTotalMass() * kGravity;
  const double fz = sum_fz / samples, z = sum_z / samples;
  const double z_nom = model().getNominalTrunkHeight();
  std::printf("[ info ] %s standing: mean sum F_z / m g - 1 = %.3g, mean trunk height - "
              "nominal = %.3g m (max %.3g m)\n",
              GetParam().c_str(), fz / mg - 1.0, z - z_nom, max_dz);
  // After 1.5 s the robot is at rest (PD trunk control settles in ~0.3 s), so the mean
  // vertical ground force balances gravity: its error is the residual vertical
  // acceleration, zero in the mean. 1% as in the brief; measured ~1e-4.
  EXPECT_NEAR(fz, mg, 0.01 * mg);
  // The trunk holds the nominal height to the contact spring's sag (m g / (4 k_n) ~ 1 mm)
  // and the controller's steady-state error; 2 cm as in the brief.
  EXPECT_NEAR(z, z_nom, 0.02);
  EXPECT_LE(max_dz, 0.02);
  for (const auto& c : plant->getContacts()) EXPECT_TRUE(c.active);
}

// 8. Drop test: the level robot at rest with the feet 5 cm above the ground, zero joint
// torques. The contact model may store energy (springs) and dissipate it (dampers, sliding)
// but must not create it: E = mechanical + contact-spring energy never exceeds E(0) by more
// than the integrator's own error.
struct DropRun {
  std::vector<double> E;  // every step
  double E0 = 0.0, E_max = 0.0, E_end = 0.0;
  double impact_energy = 0.0;  // kinetic energy at the first contact [J]
  double t_first_contact = -1.0;
  double h = 0.0;
  double rise = 0.0;  // max over t of E(t) - min_{s <= t} E(s): energy created at any time
  double rise_impact = 0.0;  // the same within 0.1 s from the first contact
};

DropRun runDrop(const std::shared_ptr<const Model>& model, const ContactSettings& cs,
                double duration, double h = 0.0) {
  PlantSettings ps;
  ps.contact = cs;
  if (h > 0.0) ps.time_step = h;
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), ps);
  RobotState x0 = standingState(*model);
  x0.p_WB.z() += 0.05;  // level, at rest, feet 5 cm above the ground
  plant.reset(x0);
  plant.setJointTorques(Vec12::Zero());
  DropRun r;
  r.h = plant.settings().time_step;
  auto energy = [&] { return plant.calcMechanicalEnergy() + plant.calcContactEnergy(); };
  r.E0 = energy();
  r.E.push_back(r.E0);
  const double z0 = plant.calcCenterOfMass().z();
  const int n = static_cast<int>(std::lround(duration / r.h));
  double lowest = r.E0, lowest_impact = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    plant.advance(r.h);
    if (r.t_first_contact < 0.0 && anyContact(plant)) {
      r.t_first_contact = plant.getTime();
      // Free fall until now: the kinetic energy is the potential energy lost.
      r.impact_energy = model->getTotalMass() * kGravity * (z0 - plant.calcCenterOfMass().z());
    }
    const double e = energy();
    r.E.push_back(e);
    lowest = std::min(lowest, e);
    r.rise = std::max(r.rise, e - lowest);
    if (r.t_first_contact >= 0.0 && plant.getTime() <= r.t_first_contact + 0.1 + 1e-12) {
      lowest_impact = std::min(lowest_impact, e);
      r.rise_impact = std::max(r.rise_impact, e - lowest_impact);
    }
    if (!plant.isFinite()) {
      ADD_FAILURE() << "non-finite state at step " << k;
      break;
    }
  }
  r.E_max = *std::max_element(r.E.begin(), r.E.end());
  r.E_end = r.E.back();
  return r;
}

ContactSettings undampedContact() {
  ContactSettings c;
  c.damping = 0.0;
  c.tangential_damping = 0.0;
  return c;
}

void printDrop(const std::string& robot, const char* what, const DropRun& r) {
  std::printf("[ info ] %s drop, %s contact, h %g s: impact energy %.4g J at t %.3f s; max "
              "E - E0 %+.3g J; largest rise within 0.1 s of impact %.3g J (%.3g of impact), "
              "over the whole drop %.3g J (%.3g); E_end - E0 %+.4g J\n",
              robot.c_str(), what, r.h, r.impact_energy, r.t_first_contact, r.E_max - r.E0,
              r.rise_impact, r.rise_impact / r.impact_energy, r.rise,
              r.rise / r.impact_energy, r.E_end - r.E0);
}

TEST_P(PlantTest, DropDoesNotCreateEnergy) {
  constexpr double kDuration = 0.4;
  const DropRun d = runDrop(model_, ContactSettings{}, kDuration);   // dampers on
  const DropRun u = runDrop(model_, undampedContact(), kDuration);   // dampers off
  const DropRun d2 = runDrop(model_, ContactSettings{}, kDuration, 0.5 * d.h);  // h / 2
  printDrop(GetParam(), "default", d);
  printDrop(GetParam(), "undamped", u);
  printDrop(GetParam(), "default", d2);
  for (const DropRun* r : {&d, &u, &d2}) {
    ASSERT_GT(r->t_first_contact, 0.0);
    ASSERT_GT(r->impact_energy, 0.0);
  }
  // In the flight before the contact the semi-implicit Euler step loses m g^2 h^2 / 2 per
  // step (exactly, for the rigid translation), so E(0) is an upper bound unless the
  // contact creates energy.
  //
  // E never exceeds E(0) by more than 1% of the impact energy (default and undamped).
  // Measured: it never exceeds E(0) at all.
  // (Undamped at h = 1 ms the stiff spring's integration error shows: measured +0.86 J =
  // 2% of the impact energy for HyQ, 0 at h / 4; so 3% there.)
  EXPECT_LE(d.E_max, d.E0 + 0.01 * d.impact_energy);
  EXPECT_LE(u.E_max, u.E0 + 0.03 * u.impact_energy);
  EXPECT_LE(d2.E_max, d2.E0 + 0.01 * d2.impact_energy);
  // The impact itself (0.1 s from the first contact): E may rise only by the integrator's
  // error on the stiff contact (k_n = 2e5 N/m against a ~1 kg lower leg: h omega ~ 0.5 at
  // h = 1 ms). Measured largest rise / impact energy at h = 1 ms: default 1.6e-2 (HyQ) and
  // 1.7e-3 (HyQReal), undamped 4.6e-3 and 3.3e-3; at h = 0.5 ms default 1.3e-3 and 1.6e-3.
  // That it shrinks with h is what makes it the integrator's error and not the model's.
  // Bounds: 2.5% at h = 1 ms with dampers (the explicit damper at h d_n / m ~ 0.4 adds to
  // the spring's error), 1% undamped, 0.5% at h = 0.5 ms.
  EXPECT_LE(d.rise_impact, 0.025 * d.impact_energy);
  EXPECT_LE(u.rise_impact, 0.01 * u.impact_energy);
  EXPECT_LE(d2.rise_impact, 0.005 * d2.impact_energy);
  // The drop dissipates a clear share of the energy (measured: 0.6-4.6 times the impact
  // energy; the legs fold under zero torque and the feet slide). Damped against undamped is
  // not compared here: the friction lost by sliding feet dominates E_end and differs
  // between the two.
  EXPECT_LT(d.E_end, d.E0 - 0.2 * d.impact_energy);
  EXPECT_LT(u.E_end, u.E0 - 0.2 * u.impact_energy);
}

// The strong form of the check above: over the whole drop (impact, legs folding, feet
// sliding and rolling), the largest rise of E(t) above its running minimum is the
// integrator's error: it shrinks at least 2x from h to h / 4 and is below 3% of the impact
// energy at h / 4, with or without dampers. Measured rise / impact energy, h -> h / 4:
// HyQ default 0.056 -> 0.0046, undamped 0.10 -> 0.023; HyQReal default 0.0044 -> 0.0003,
// undamped 0.067 -> 0.0094. (Before the contact force was applied at the sphere centre and
// the sliding anchor was kept on the cone, these did not shrink with h.)
TEST_P(PlantTest, DropEnergyRiseIsIntegratorError) {
  constexpr double kDuration = 0.4;
  const double h = calcDefaultTimeStep(*model_, ContactSettings{});
  for (bool damped : {true, false}) {
    const ContactSettings c = damped ? ContactSettings{} : undampedContact();
    const DropRun coarse = runDrop(model_, c, kDuration, h);
    const DropRun fine = runDrop(model_, c, kDuration, 0.25 * h);
    printDrop(GetParam(), damped ? "default" : "undamped", fine);
    EXPECT_LE(fine.rise, 0.5 * coarse.rise + 1e-9) << (damped ? "default" : "undamped");
    EXPECT_LE(fine.rise, 0.03 * fine.impact_energy) << (damped ? "default" : "undamped");
    EXPECT_LE(fine.E_max, fine.E0 + 1e-9 * fine.E0) << (damped ? "default" : "undamped");
  }
}

// 9. Determinism: the same rollout twice gives bit-identical samples.
bool sameBits(const double* a, const double* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

TEST(PlantDeterminism, RolloutIsBitIdentical) {
  const auto model = test::robot("hyqreal");
  RolloutSettings rs;
  rs.duration = 2.0;
  rs.command.v_H.x() = 0.5;
  auto run = [&] {
    SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
    LocomotionController ctrl(model, findConfiguration("C1"), ControllerSettings{},
                              findGaitSequence("trot"));
    return runRollout(plant, ctrl, rs);
  };
  const RolloutResult a = run(), b = run();
  ASSERT_EQ(a.status, RolloutStatus::Ok) << a.reason;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  ASSERT_GT(a.samples.size(), 600u);  // 2.5 s at 250 Hz
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const RolloutSample &p = a.samples[k], &q = b.samples[k];
    ASSERT_EQ(p.t, q.t);
    ASSERT_TRUE(sameBits(p.x.p_WB.data(), q.x.p_WB.data(), 3)) << "sample " << k;
    ASSERT_TRUE(sameBits(p.x.quat_WB.coeffs().data(), q.x.quat_WB.coeffs().data(), 4))
        << "sample " << k;
    ASSERT_TRUE(sameBits(p.x.q.data(), q.x.q.data(), kNumJoints)) << "sample " << k;
    ASSERT_TRUE(sameBits(p.x.u.data(), q.x.u.data(), kNumDofs)) << "sample " << k;
    ASSERT_TRUE(sameBits(p.tau_applied.data(), q.tau_applied.data(), kNumJoints))
        << "sample " << k;
    ASSERT_TRUE(sameBits(p.ctrl.tau.data(), q.ctrl.tau.data(), kNumJoints)) << "sample " << k;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      ASSERT_EQ(p.contact[leg].active, q.contact[leg].active);
      ASSERT_TRUE(sameBits(p.contact[leg].force_W.data(), q.contact[leg].force_W.data(), 3));
    }
  }
  ASSERT_EQ(a.touchdowns.size(), b.touchdowns.size());
  EXPECT_GT(a.touchdowns.size(), 4u);  // it did walk
  // The robot actually moved: the check compares trajectories, not a robot at rest.
  EXPECT_GT(a.samples.back().x.p_WB.x() - a.samples.front().x.p_WB.x(), 0.3);
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

// The step bound of calcStableContactStep, h < 2 (sqrt(1 + zeta^2) - zeta) / omega, is the
// stability limit of the plant's semi-implicit Euler (v += h a(x, v) at the step start, then
// x += h v) on a spring-damper x'' = -omega^2 x - 2 zeta omega x': checked by integrating it,
// independent of the derivation, for damping ratios 0 to 2. 2 % inside the bound the amplitude
// after 20000 steps stays within 10x the start (undamped, the discrete orbit is an ellipse
// stretched by 1 / sqrt(1 - (h omega / 2)^2) ~ 5x there); 2 % outside it has grown by orders
// of magnitude.
TEST(ContactStep, BoundIsTheSemiImplicitEulerStabilityLimit) {
  for (const double zeta : {0.0, 0.3, 0.71, 1.0, 2.0}) {
    const double omega = 700.0;
    const double h_max = 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / omega;
    auto amplitude = [&](double h) {
      double x = 1e-3, v = 0.0, peak = 0.0;
      for (int i = 0; i < 20000; ++i) {
        v += h * (-omega * omega * x - 2.0 * zeta * omega * v);
        x += h * v;
        if (!std::isfinite(x)) return std::numeric_limits<double>::infinity();
        if (i > 19000) peak = std::max(peak, std::abs(x));
      }
      return peak;
    };
    EXPECT_LE(amplitude(0.98 * h_max), 1e-2) << "zeta " << zeta;
    EXPECT_GE(amplitude(1.02 * h_max), 1.0) << "zeta " << zeta;
  }
}

// A time step the feet's contact springs cannot take is refused where it enters, naming the
// bound; the shipped robots' default step is well inside it (so `auto` gives them 1 ms).
TEST(ContactStep, TooLargeAStepIsRefused) {
  for (const std::string robot : {"hyq", "hyqreal"}) {
    const auto model = test::robot(robot);
    const double h_max = calcStableContactStep(*model, ContactSettings{});
    // The default 1 ms within the allowed 3/4 of the bound, and the bound below the
    // largest settable step (2 ms) so that a refusal can be tested.
    EXPECT_GE(0.75 * h_max, kDefaultTimeStep) << robot;
    EXPECT_EQ(calcDefaultTimeStep(*model, ContactSettings{}), kDefaultTimeStep) << robot;
    ASSERT_LT(0.8 * h_max, 2e-3) << robot;
    PlantSettings ok, bad;
    ok.time_step = 0.7 * h_max;
    bad.time_step = 0.8 * h_max;
    EXPECT_NO_THROW(SimbodyPlant(model, std::make_shared<FlatTerrain>(), ok)) << robot;
    {
      try {
        SimbodyPlant(model, std::make_shared<FlatTerrain>(), bad);
        ADD_FAILURE() << robot << ": a step of " << bad.time_step << " s was accepted";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("plant.time_step"), std::string::npos);
      }
    }
  }
}

}  // namespace
}  // namespace trotlab
