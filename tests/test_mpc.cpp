// MPC (thesis 5.3-5.4): discretisation, formulations, reference construction, standing.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "control/locomotion_controller.hpp"
#include "control/trunk/mpc.hpp"
#include "qp/riccati_qp.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

std::shared_ptr<const Model> hyqreal() {
  static const auto m = Model::load("hyqreal");
  return m;
}

// A trotting situation at gait time t with some state noise.
MpcInput trotInput(const Model& model, double t, std::mt19937& rng, double noise) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const GaitSchedule gait(findGaitSequence("trot"), 1.4, 0.6);
  RobotState x = standingState(model);
  Data data(model);
  setState(model, data, x);
  calcFootKinematics(model, data);
  MpcInput in;
  in.gait_time = t;
  in.rpy = noise * Vec3(0.05 * U(rng), 0.05 * U(rng), 0.3 * U(rng));
  in.p_WC = data.p_WC + noise * Vec3(0.02 * U(rng), 0.02 * U(rng), 0.02 * U(rng));
  in.p_WB = x.p_WB;
  in.v_WC = Vec3(0.5, 0, 0) + noise * Vec3(0.1 * U(rng), 0.1 * U(rng), 0.05 * U(rng));
  in.v_WB = in.v_WC;
  in.w_WB = noise * Vec3(0.2 * U(rng), 0.2 * U(rng), 0.2 * U(rng));
  in.v_cmd_H = Vec3(0.5, 0.1 * noise * U(rng), 0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    in.stance[leg] = !gait.findLegPhase(leg, t).swing;
    in.p_contact[leg] = data.p_WF[leg] - Vec3(0, 0, model.description().legs[leg].foot_radius);
  }
  return in;
}

MpcController makeMpc(const Model& model, MpcFormulation f, MpcSettings s = {}) {
  s = test::mpcSettingsFor(model, s);
  ControllerSettings cs;
  LocomotionController lc(hyqreal(), findConfiguration("C5"), cs, findGaitSequence("trot"));
  const GaitSchedule gait(findGaitSequence("trot"), 1.4, 0.6);
  return MpcController(model.getTotalMass(), lc.getCentroidalInertia(), 0.45,
                       model.getNominalFootPositions(), gait, s, f);
}

// The ZOH discretisation (closed form) equals RK4 integration of x_dot = A x + B u over dt
// with u held: tolerance 1e-9 relative (RK4 with 2000 steps has error ~1e-14 here).
TEST(Mpc, DiscretisationMatchesIntegration) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Mat3 I_B = Vec3(3.0, 12.0, 13.0).asDiagonal();
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3 rpy(0.2 * U(rng), 0.2 * U(rng), 3.0 * U(rng));
    std::array<Vec3, kNumLegs> p;
    for (auto& v : p) v = Vec3(0.5 * U(rng), 0.3 * U(rng), -0.45);
    MpcA A, Ad;
    MpcB B, Bd;
    calcMpcContinuousModel(130.0, I_B, rpy, p, A, B);
    const double dt = 0.07;
    discretizeMpcModel(A, B, dt, Ad, Bd);
    MpcState x = MpcState::Random();
    x.tail<3>() = Vec3(0, 0, -kGravity);
    Eigen::Matrix<double, kMpcInputs, 1> u;
    for (int i = 0; i < kMpcInputs; ++i) u[i] = 300.0 * U(rng);
    MpcState xi = x;
    const int steps = 2000;
    const double h = dt / steps;
    auto f = [&](const MpcState& s) -> MpcState { return A * s + B * u; };
    for (int k = 0; k < steps; ++k) {
      const MpcState k1 = f(xi), k2 = f(xi + 0.5 * h * k1), k3 = f(xi + 0.5 * h * k2),
                     k4 = f(xi + h * k3);
      xi += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const MpcState xd = Ad * x + Bd * u;
    EXPECT_LE((xd - xi).norm(), 1e-9 * (1.0 + xi.norm())) << "trial " << trial;
  }
}

// The condensed (dense Goldfarb-Idnani) and sparse (interior point, CHOLMOD) formulations
// return the same optimal forces: 1e-6 relative to the largest force, on random states,
// references and gait phases. The condensed QP's KKT residuals are below 1e-8 (scaled).
TEST(Mpc, CondensedAndSparseAgree) {
  const Model& model = *hyqreal();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> T(0.0, 1.5);
  MpcController dense = makeMpc(model, MpcFormulation::Condensed);
  MpcController sparse = makeMpc(model, MpcFormulation::Sparse);
  for (int trial = 0; trial < 8; ++trial) {
    const MpcInput in = trotInput(model, T(rng), rng, 1.0);
    const MpcProblem pb = dense.buildProblem(in);
    const MpcResult a = dense.solve(pb);
    const MpcResult b = sparse.solve(pb);
    ASSERT_EQ(a.status, QpStatus::Solved);
    ASSERT_EQ(b.status, QpStatus::Solved);
    double fmax = 0.0, diff = 0.0;
    for (std::size_t j = 0; j < a.forces.size(); ++j)
      for (int leg = 0; leg < kNumLegs; ++leg) {
        fmax = std::max(fmax, a.forces[j][leg].cwiseAbs().maxCoeff());
        diff = std::max(diff, (a.forces[j][leg] - b.forces[j][leg]).cwiseAbs().maxCoeff());
      }
    EXPECT_LE(diff, 1e-6 * fmax) << "trial " << trial << " fmax " << fmax;
    const QpProblem qp = dense.buildCondensedQp(pb);
    const QpSolution sol = solveDenseQp(qp);
    const KktResiduals k = calcKktResiduals(qp, sol);
    const double scale = 1.0 + qp.g.lpNorm<Eigen::Infinity>() + sol.lambda_in.lpNorm<Eigen::Infinity>();
    EXPECT_LE(k.max(), 1e-8 * scale) << "trial " << trial;
  }
}

// A problem with active constraints (a low friction coefficient and a tight f_max) still
// agrees between the formulations.
TEST(Mpc, FormulationsAgreeWithActiveConstraints) {
  const Model& model = *hyqreal();
  MpcSettings s;
  s.friction = 0.2;
  s.f_max = 900.0;
  MpcController dense = makeMpc(model, MpcFormulation::Condensed, s);
  MpcController sparse = makeMpc(model, MpcFormulation::Sparse, s);
  std::mt19937 rng(5);
  const MpcInput in = trotInput(model, 0.2, rng, 3.0);
  const MpcProblem pb = dense.buildProblem(in);
  const QpSolution sol = solveDenseQp(dense.buildCondensedQp(pb));
  ASSERT_TRUE(sol.ok()) << toString(sol.status) << " after " << sol.iterations;
  EXPECT_GT((sol.lambda_in.array() > 1e-9).count(), 0) << "no active constraint: weak test";
  const MpcResult a = dense.solve(pb), b = sparse.solve(pb);
  ASSERT_TRUE(a.status == QpStatus::Solved && b.status == QpStatus::Solved);
  double diff = 0.0;
  for (std::size_t j = 0; j < a.forces.size(); ++j)
    for (int leg = 0; leg < kNumLegs; ++leg)
      diff = std::max(diff, (a.forces[j][leg] - b.forces[j][leg]).cwiseAbs().maxCoeff());
  // The predicted trajectory is what the cost sees: it agrees tightly (measured 2e-9). The
  // forces are looser (measured 4e-3 N of 900): internal forces between the feet, which
  // leave the trunk's motion unchanged, cost only K = 1e-9 / N^2, so the IPM's 1e-10
  // tolerance leaves them less determined.
  double dx = 0.0;
  for (std::size_t j = 0; j < a.x_pred.size(); ++j)
    dx = std::max(dx, (a.x_pred[j] - b.x_pred[j]).cwiseAbs().maxCoeff());
  EXPECT_LE(dx, 1e-7);
  EXPECT_LE(diff, 2e-5 * s.f_max);
}

// Contact sequence and reference against hand-computed values for Tables 5.1/5.2
// (f_s = 1.4 Hz, D_f = 0.65, 2 cycles, trot from t = 0).
TEST(Mpc, ContactSequenceAndReferenceMatchHandComputation) {
  const Model& model = *hyqreal();
  ControllerSettings cs;
  cs.gait.step_frequency = 1.4;
  cs.gait.duty_factor = 0.65;
  LocomotionController lc(hyqreal(), findConfiguration("C5"), cs, findGaitSequence("trot"));
  const GaitSchedule gait(findGaitSequence("trot"), 1.4, 0.65);
  MpcController mpc(model.getTotalMass(), lc.getCentroidalInertia(), 0.45,
                    model.getNominalFootPositions(), gait, test::mpcSettingsFor(model),
                    MpcFormulation::Condensed);
  std::mt19937 rng(1);
  MpcInput in = trotInput(model, 0.0, rng, 0.0);
  in.stance = {false, true, true, false};  // LF, RH lift off at t = 0
  const MpcProblem pb = mpc.buildProblem(in);
  // Table 5.2: 16 stance changes with these Delta t (0.01 s: the thesis rounds).
  const double dts[16] = {0, 0, 0.25, 0.25, 0.36, 0.36, 0.61, 0.61,
                          0.72, 0.72, 0.97, 0.97, 1.07, 1.07, 1.32, 1.32};
  const char* labels[16] = {"L_LF", "L_RH", "T_LF", "T_RH", "L_RF", "L_LH", "T_RF", "T_LH",
                            "L_LF", "L_RH", "T_LF", "T_RH", "L_RF", "L_LH", "T_RF", "T_LH"};
  ASSERT_EQ(pb.changes.size(), 16u);
  for (int k = 0; k < 16; ++k) {
    EXPECT_NEAR(pb.changes[k].dt, dts[k], 0.01) << k;
    EXPECT_EQ(pb.changes[k].label(), labels[k]) << k;
  }
  // Sampling: dt_s = 2 cycles / N; stance of interval j from the schedule at its middle.
  const double dt = 2.0 / 1.4 / 20;
  EXPECT_NEAR(pb.dt, dt, 1e-12);
  for (int j = 1; j < 20; ++j) {
    const double tau = (j + 0.5) * dt;
    const double ph_lf = std::fmod(1.4 * tau, 1.0);
    const bool lf_swing = ph_lf < 0.35;
    EXPECT_EQ(pb.stance[j][LF], !lf_swing) << j;
    EXPECT_EQ(pb.stance[j][RH], !lf_swing) << j;
  }
  // Predicted touchdown of LF at 0.25 s (5.4): ellipse centre + l_s/2 + 0.25 s * r_dot.
  const Vec3 v(0.5, 0, 0);
  const Vec3 expected = in.p_WB + model.getNominalFootPositions()[LF] +
                        0.5 * (0.65 / 1.4) * v + 0.25 * v;
  EXPECT_NEAR(pb.change_footholds[2][LF].x(), expected.x(), 1e-12);
  EXPECT_NEAR(pb.change_footholds[2][LF].y(), expected.y(), 1e-12);
  EXPECT_NEAR(pb.change_footholds[2][LF].z(), 0.0, 1e-12);
  // CoM reference (5.5)-(5.7): x advances at V_f, flat ground: height = Delta z, no tilt.
  for (int j = 1; j <= 20; ++j) {
    const MpcState& x = pb.x_ref[j - 1];
    EXPECT_NEAR(x[3], in.p_WC.x() + j * dt * 0.5, 1e-12);
    EXPECT_NEAR(x[5], 0.45, 1e-9);
    EXPECT_NEAR(x[0], 0.0, 1e-9);
    EXPECT_NEAR(x[1], 0.0, 1e-9);
    EXPECT_NEAR(x[9], 0.5, 1e-12);
    EXPECT_NEAR(x[14], -kGravity, 1e-12);
  }
}

// Attitude reference (5.5)-(5.8) on the plane z = 0.2 x + 0.1 y through four footholds:
// pitch -atan(0.2) and roll atan(0.1) (heading 0) scaled by mpc.attitude_gain (1 = the
// thesis' plane, 0 = level trunk); the height stays Delta z above the plane at the
// footholds' centre whatever the gain.
TEST(Mpc, AttitudeGainScalesThePlaneAttitude) {
  const Model& model = *hyqreal();
  for (double gain : {1.0, 0.5, 0.0}) {
    MpcSettings s;
    s.attitude_gain = gain;
    MpcController mpc = makeMpc(model, MpcFormulation::Condensed, s);
    MpcInput in;
    in.walking = false;
    in.stance = {true, true, true, true};
    auto plane = [](double x, double y) { return 0.2 * x + 0.1 * y; };
    const double hx = 0.45, hy = 0.25;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double x = (leg < 2 ? hx : -hx) + 0.1, y = (leg % 2 == 0 ? hy : -hy) - 0.2;
      in.p_contact[leg] = Vec3(x, y, plane(x, y));
    }
    in.p_WC = Vec3(0.1, -0.2, plane(0.1, -0.2) + 0.45);
    in.p_WB = in.p_WC;
    const MpcProblem pb = mpc.buildProblem(in);
    for (const MpcState& x : pb.x_ref) {
      EXPECT_NEAR(x[0], gain * std::atan(0.1), 1e-9) << gain;
      EXPECT_NEAR(x[1], -gain * std::atan(0.2), 1e-9) << gain;
      EXPECT_NEAR(x[5], plane(0.1, -0.2) + 0.45, 1e-9) << gain;
    }
  }
}

// Walking onto a 10 cm platform: every predicted foothold is on it, the feet now on the
// ground. The plane through the footholds steps up by 5 cm at each diagonal's touchdown
// (the least-squares plane passes through the footholds' centroid). With
// reference_smoothing the height reference is the centred moving average of the steps
// (checked against the unsmoothed references where the window stays inside the horizon),
// and its vertical velocity reference stays below step / window instead of step / dt.
TEST(Mpc, ReferenceSmoothingTurnsFootholdStepsIntoRamps) {
  const Model& model = *hyqreal();
  auto build = [&](double window) {
    MpcSettings s;
    s.reference_smoothing = window;
    MpcController mpc = makeMpc(model, MpcFormulation::Condensed, s);
    mpc.setFootholdFunction([](int, const Vec3& p) { return Vec3(p.x(), p.y(), 0.1); });
    MpcInput in;
    in.walking = true;
    in.gait_time = 0.0;
    in.has_next_foothold = false;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      in.stance[leg] = true;
      in.p_contact[leg] = model.getNominalFootPositions()[leg];
      in.p_contact[leg].z() = 0.0;
    }
    in.p_WC = Vec3(0.0, 0.0, 0.45);
    in.p_WB = in.p_WC;
    in.v_cmd_H = Vec3(0.4, 0.0, 0.0);
    return mpc.buildProblem(in);
  };
  const MpcProblem raw = build(0.0), smooth = build(0.25);
  const int N = static_cast<int>(raw.x_ref.size());
  const double dt = raw.dt;
  const int half = static_cast<int>(std::lround(0.5 * 0.25 / dt));
  ASSERT_GE(half, 2);
  double max_step = 0.0, max_vz_raw = 0.0, max_vz = 0.0;
  for (int j = 1; j < N; ++j) {
    max_step = std::max(max_step, std::abs(raw.x_ref[j][5] - raw.x_ref[j - 1][5]));
    max_vz_raw = std::max(max_vz_raw, std::abs(raw.x_ref[j][11]));
    max_vz = std::max(max_vz, std::abs(smooth.x_ref[j][11]));
  }
  EXPECT_NEAR(max_step, 0.05, 1e-9);  // one diagonal lands: 2 x 10 cm / 4
  EXPECT_NEAR(max_vz_raw, 0.05 / dt, 1e-6);
  EXPECT_LE(max_vz, 0.05 / ((2 * half + 1) * dt) + 1e-9);
  // x_ref[j - 1] is sample j; the window of sample j is j - half .. j + half (held at N).
  for (int j = half + 1; j <= N; ++j) {
    double mean = 0.0;
    for (int k = j - half; k <= j + half; ++k) mean += raw.x_ref[std::min(k, N) - 1][5];
    mean /= 2 * half + 1;
    EXPECT_NEAR(smooth.x_ref[j - 1][5], mean, 1e-12) << j;
  }
  // Both reach the platform's height at the horizon's end.
  EXPECT_NEAR(smooth.x_ref[N - 1][5], raw.x_ref[N - 1][5], 1e-12);
}

// With zero weights on everything but the height, the MPC holds a standing robot: at rest
// at the reference height over four feet placed symmetrically about the CoM, the optimum
// is the minimum-norm support: equal forces on the four feet (1e-8 relative), together m g
// and no tangential force, and the predicted height stays put. K = 1e-9 trades height for
// force norm where few samples are left to pay for a height error, i.e. at the horizon's
// end, so the first half (which holds the applied input u[0]) is checked tightly (support
// 1e-4 relative, height 1e-5 m) and the whole horizon loosely (height 1 cm: the last inputs
// barely move the sampled heights, so with K > 0 the optimum lets them drop). (Attitude has no weight then, so in
// closed loop the CoM offset of the real robot pitches it over: tested with default weights
// below.)
TEST(Mpc, HeightOnlyWeightsHoldAStandingRobot) {
  const Model& model = *hyqreal();
  MpcSettings s;
  s.weight_orientation = s.weight_position = s.weight_angular_velocity = s.weight_velocity = 0.0;
  s.weight_height = 1.0;
  for (MpcFormulation f : {MpcFormulation::Condensed, MpcFormulation::Sparse}) {
    MpcController mpc = makeMpc(model, f, s);
    MpcInput in;
    in.walking = false;
    in.p_WC = Vec3(0.1, -0.2, 0.45);  // = the height reference Delta z above the ground
    in.p_WB = in.p_WC;
    in.stance = {true, true, true, true};
    const double hx = 0.45, hy = 0.25;
    in.p_contact = {Vec3(0.1 + hx, -0.2 + hy, 0), Vec3(0.1 + hx, -0.2 - hy, 0),
                    Vec3(0.1 - hx, -0.2 + hy, 0), Vec3(0.1 - hx, -0.2 - hy, 0)};
    const MpcProblem pb = mpc.buildProblem(in);
    const MpcResult r = mpc.solve(pb);
    ASSERT_EQ(r.status, QpStatus::Solved);
    const double mg = model.getTotalMass() * kGravity;
    for (std::size_t j = 0; j < r.forces.size(); ++j) {
      double fz = 0.0;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        fz += r.forces[j][leg].z();
        EXPECT_NEAR(r.forces[j][leg].z(), r.forces[j][0].z(), 1e-8 * mg) << j << " " << leg;
        EXPECT_NEAR(r.forces[j][leg].head<2>().norm(), 0.0, 1e-6 * mg);
      }
      const bool early = 2 * j < r.forces.size();
      if (early) {
        EXPECT_NEAR(fz, mg, 1e-4 * mg) << j;
      }
      EXPECT_NEAR(r.x_pred[j][5], 0.45, early ? 1e-5 : 1e-2) << j;
    }
  }
}

// Closed loop with the default weights, the MPC (C6) holds the robot standing for 3 s:
// height within 2 cm of nominal, roll and pitch below 0.03 rad, no fallback.
TEST(Mpc, DefaultWeightsHoldTheRobotStanding) {
  const auto model = hyqreal();
  LocomotionController ctrl(model, findConfiguration("C6"), ControllerSettings{},
                            findGaitSequence("trot"));
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  RolloutSettings rs;
  rs.settle = 3.0;
  rs.duration = 0.004;  // stand only
  const RolloutResult r = runRollout(plant, ctrl, rs);
  ASSERT_EQ(r.status, RolloutStatus::Ok) << r.reason;
  const RolloutSample& last = r.samples.back();
  EXPECT_NEAR(last.x.p_WB.z(), model->getNominalTrunkHeight(), 0.02);
  EXPECT_LT(std::abs(last.rpy.x()), 0.03);
  EXPECT_LT(std::abs(last.rpy.y()), 0.03);
  long fallbacks = 0;
  for (const auto& rec : r.mpc_solves) fallbacks += rec.fallback;
  EXPECT_EQ(fallbacks, 0);
}

// Acceptance: both robots trot 10 s under C5 and C6 without falling.
TEST(Mpc, RobotsTrotUnderC5AndC6) {
  for (const char* robot : {"hyq", "hyqreal"}) {
    for (const char* config : {"C5", "C6"}) {
      const RolloutResult r = test::trotOnFlatGround(robot, config);
      EXPECT_EQ(r.status, RolloutStatus::Ok) << robot << " " << config << ": " << r.reason;
    }
  }
}

// Acceptance: HyQReal survives the push study under C5.
TEST(Mpc, HyQRealSurvivesPushesUnderC5) {
  const RolloutResult r = test::trotOnFlatGround("hyqreal", "C5", true);
  EXPECT_EQ(r.status, RolloutStatus::Ok) << r.reason;
}

// Failed solves (QP iteration cap of 1 with a low friction coefficient, so most solves need
// more) fall back to the shifted last solution / PD controller: the robot keeps trotting,
// and the torque change between ticks stays within twice that of a run without failures.
TEST(Mpc, FailedSolvesFallBackSmoothly) {
  auto run = [](int max_iterations, double mu) {
    ControllerSettings cs;
    cs.mpc.max_qp_iterations = max_iterations;
    cs.mapper.friction = mu;  // the one pyramid of the mapper and the MPC
    return test::trotOnFlatGround("hyqreal", "C5", cs, 4.0);
  };
  const RolloutResult good = run(2000, 0.3), bad = run(1, 0.3);
  long failures = 0;
  for (const auto& rec : bad.mpc_solves) failures += rec.fallback;
  ASSERT_GT(failures, 0) << "no failed solve: weak test";
  EXPECT_EQ(bad.status, RolloutStatus::Ok) << bad.reason;
  auto maxJump = [](const RolloutResult& r) {
    double m = 0.0;
    for (std::size_t k = 1; k + 1 < r.samples.size(); ++k)
      m = std::max(m, (r.samples[k].tau_applied - r.samples[k - 1].tau_applied)
                          .lpNorm<Eigen::Infinity>());
    return m;
  };
  EXPECT_LE(maxJump(bad), 2.0 * maxJump(good));
}

// Warm starts (the previous active set for the condensed QP, the shifted primal for the
// sparse one) do not change the optimum: a sequence of solves along a trot, warm against
// cold, agrees to 1e-9 (condensed: same active set, rounding only) / 1e-6 (sparse) of the
// largest force.
TEST(Mpc, WarmStartsDoNotChangeTheOptimum) {
  const Model& model = *hyqreal();
  MpcSettings s;
  s.friction = 0.3;  // some active constraints
  for (MpcFormulation f : {MpcFormulation::Condensed, MpcFormulation::Sparse}) {
    MpcSettings cold_s = s;
    cold_s.warm_start = 0;
    MpcController warm = makeMpc(model, f, s), cold = makeMpc(model, f, cold_s);
    std::mt19937 rng(9);
    for (int k = 0; k < 12; ++k) {
      const MpcInput in = trotInput(model, 0.04 * k, rng, 2.0);
      const MpcProblem pb = warm.buildProblem(in);
      const MpcResult a = warm.solve(pb), b = cold.solve(pb);
      ASSERT_TRUE(a.status == QpStatus::Solved && b.status == QpStatus::Solved);
      double fmax = 0.0, diff = 0.0;
      for (std::size_t j = 0; j < a.forces.size(); ++j)
        for (int leg = 0; leg < kNumLegs; ++leg) {
          fmax = std::max(fmax, a.forces[j][leg].cwiseAbs().maxCoeff());
          diff = std::max(diff, (a.forces[j][leg] - b.forces[j][leg]).cwiseAbs().maxCoeff());
        }
      EXPECT_LE(diff, (f == MpcFormulation::Condensed ? 1e-9 : 1e-6) * fmax) << k;
    }
  }
}

// The sparse formulation's stage QP along a trot (contact patterns changing from interval
// to interval, friction tight enough for active pyramids): the Riccati interior point
// reaches the optimum of the dense solver on the same problem in general form (relative
// objective difference below 1e-8) with KKT residuals below 1e-8.
TEST(Mpc, RiccatiReachesTheDenseOptimumOfTheStageQp) {
  const Model& model = *hyqreal();
  MpcSettings s;
  s.friction = 0.3;
  s.samples = 12;
  MpcController mpc = makeMpc(model, MpcFormulation::Sparse, s);
  RiccatiQpSolver solver;
  std::mt19937 rng(5);
  std::set<std::string> patterns;
  for (int k = 0; k < 10; ++k) {
    const MpcInput in = trotInput(model, 0.037 * k, rng, 2.0);
    const MpcProblem pb = mpc.buildProblem(in);
    const StageQp qp = mpc.buildStageQp(pb);
    std::string pattern;
    for (const QpStage& st : qp.stages) pattern += std::to_string(st.nu() / 3);
    patterns.insert(pattern);
    const StageQpSolution sol = solver.solve(qp);
    ASSERT_TRUE(sol.ok()) << k;
    const QpSolution ref = solveDenseQp(qp.toSparse().toDense());
    ASSERT_TRUE(ref.ok()) << k;
    EXPECT_LT(std::abs(sol.objective - ref.objective), 1e-8 * (1.0 + std::abs(ref.objective))) << k;
    const KktResiduals r = calcKktResiduals(qp, sol);
    EXPECT_LT(r.max(), 1e-8) << k << ": stationarity " << r.stationarity << " primal "
                             << r.primal << " complementarity " << r.complementarity;
  }
  EXPECT_GE(patterns.size(), 3u);  // several contact patterns over the horizon
}

TEST(Mpc, BadSettingsAreInputErrors) {
  const Model& model = *hyqreal();
  MpcSettings s;
  s.samples = 0;
  EXPECT_THROW(makeMpc(model, MpcFormulation::Condensed, s), InputError);
  s = MpcSettings{};
  s.weight_position = -1.0;
  EXPECT_THROW(makeMpc(model, MpcFormulation::Condensed, s), InputError);
  s = MpcSettings{};
  s.sample_time = 2.0;  // horizon of 2 cycles = 1.43 s
  EXPECT_THROW(makeMpc(model, MpcFormulation::Condensed, s), InputError);
  ControllerSettings cs;
  cs.mpc.rate = 300.0;
  EXPECT_THROW(LocomotionController(hyqreal(), findConfiguration("C5"), cs,
                                    findGaitSequence("trot")),
               InputError);
  cs.mpc.rate = 30.0;  // does not divide 250 Hz
  EXPECT_THROW(LocomotionController(hyqreal(), findConfiguration("C5"), cs,
                                    findGaitSequence("trot")),
               InputError);
  EXPECT_THROW(findMpcFormulation("dense"), InputError);
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

/// A C6 rollout standing for `settle` s with MPC latency `latency` ("0" = none).
RolloutResult standWithLatency(const std::string& robot, const std::string& latency,
                               double settle) {
  const auto model = Model::load(robot);
  ControllerSettings cs;
  cs.mpc.latency = latency;
  LocomotionController ctrl(model, findConfiguration("C6"), cs, findGaitSequence("trot"));
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  RolloutSettings rs;
  rs.settle = settle;
  rs.duration = 0.004;
  return runRollout(plant, ctrl, rs);
}

// mpc.latency: a solve's plan is applied `latency` after the state it was solved from and
// the previous plan (or, before the first, the PD fallback) holds until then. At 250 Hz and
// 25 Hz MPC with a 12 ms latency: the first plan acts from tick 3, each later solve's plan
// from 3 ticks after its solve, and in between the wrench is the older plan's.
TEST(Mpc, LatencyHoldsThePreviousPlanUntilTheSolveIsDone) {
  const RolloutResult r = standWithLatency("hyqreal", "0.012", 0.2);
  ASSERT_EQ(r.status, RolloutStatus::Ok) << r.reason;
  ASSERT_GE(r.samples.size(), 40u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.samples[k].ctrl.trunk_source, 3) << "tick " << k;
  EXPECT_EQ(r.samples[3].ctrl.trunk_source, 1);
  // Solves every 10 ticks, as without latency (12 ms < the 40 ms period).
  ASSERT_GE(r.mpc_solves.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.mpc_solves[i].t, 0.04 * i, 1e-12);
  for (int solve = 1; solve <= 2; ++solve) {
    const int k = 10 * solve;
    for (int d = 0; d < 3; ++d) {  // the older plan, held: the wrench does not change
      EXPECT_EQ(r.samples[k + d].ctrl.w_mpc.force, r.samples[k - 1].ctrl.w_mpc.force)
          << "tick " << k + d;
    }
    EXPECT_NE(r.samples[k + 3].ctrl.w_mpc.force, r.samples[k + 2].ctrl.w_mpc.force)
        << "the new plan acts from tick " << k + 3;
  }
  // Without latency the first plan acts at once.
  const RolloutResult r0 = standWithLatency("hyqreal", "0", 0.2);
  EXPECT_EQ(r0.samples[0].ctrl.trunk_source, 1);
  EXPECT_NE(r0.samples[10].ctrl.w_mpc.force, r0.samples[9].ctrl.w_mpc.force);
}

// A latency longer than the MPC period: no solve starts while a plan is pending, so solves
// come every other period.
TEST(Mpc, LatencyLongerThanThePeriodSkipsSolves) {
  const RolloutResult r = standWithLatency("hyq", "0.05", 0.4);  // 50 ms > the 40 ms period
  ASSERT_GE(r.mpc_solves.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(r.mpc_solves[i].t, 0.08 * i, 1e-12);
}

}  // namespace
}  // namespace trotlab

namespace trotlab {
namespace {

// Delay compensation: the input a delayed solve starts from is the MPC's model integrated
// over the latency with the held forces. From a level trunk (T = I, R = I) one piece has
// the closed form of a rigid body under constant forces: r = r0 + v0 h + a h^2 / 2,
// v = v0 + a h with a = sum F / m + g; omega = omega0 + I^-1 tau h, Theta = omega0 h +
// I^-1 tau h^2 / 2 with tau = sum (p_i - r0) x F_i (tolerance 1e-12 relative). The gait
// moves on by h, and legs whose phase ends within h switch (a touchdown at its foothold).
TEST(Mpc, DelayedInputIsTheModelIntegratedOverTheLatency) {
  const Model& model = *hyqreal();
  MpcController mpc = makeMpc(model, MpcFormulation::Sparse);
  ControllerSettings cs;
  LocomotionController lc(hyqreal(), findConfiguration("C5"), cs, findGaitSequence("trot"));
  const Mat3 I = lc.getCentroidalInertia();
  const double m = model.getTotalMass();
  const GaitSchedule gait(findGaitSequence("trot"), 1.4, 0.6);
  std::mt19937 rng(9);
  MpcInput in = trotInput(model, 0.2, rng, 1.0);
  in.rpy = Vec3::Zero();
  in.has_next_foothold = true;
  for (int leg = 0; leg < kNumLegs; ++leg) in.next_foothold[leg] = in.p_contact[leg] + Vec3(0.1, 0, 0);
  HeldForces held;
  held.duration = 0.02;
  Vec3 F_sum = Vec3::Zero(), tau = Vec3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!in.stance[leg]) continue;
    held.forces[leg] = Vec3(15.0 * (leg + 1), -8.0 * leg, 600.0 + 40.0 * leg);
    F_sum += held.forces[leg];
    tau += (in.p_contact[leg] - in.p_WC).cross(held.forces[leg]);
  }
  const double h = held.duration;
  const MpcInput out = mpc.calcDelayedInput(in, {held});
  const Vec3 a = F_sum / m + Vec3(0, 0, -kGravity);
  const Vec3 alpha = I.inverse() * tau;
  auto near = [](const Vec3& x, const Vec3& y) { return (x - y).norm() <= 1e-12 * (1.0 + y.norm()); };
  EXPECT_TRUE(near(out.p_WC, in.p_WC + h * in.v_WC + 0.5 * h * h * a)) << out.p_WC.transpose();
  EXPECT_TRUE(near(out.v_WC, in.v_WC + h * a)) << out.v_WC.transpose();
  EXPECT_TRUE(near(out.w_WB, in.w_WB + h * alpha)) << out.w_WB.transpose();
  EXPECT_TRUE(near(out.rpy, h * in.w_WB + 0.5 * h * h * alpha)) << out.rpy.transpose();
  EXPECT_TRUE(near(out.p_WB, in.p_WB + (out.p_WC - in.p_WC)));
  EXPECT_DOUBLE_EQ(out.gait_time, in.gait_time + h);
  // No leg changes phase in 20 ms here; over a latency that ends 4 ms after the next
  // change, exactly the legs changing switch, a landing one onto its foothold.
  double next = 1.0;
  for (int leg = 0; leg < kNumLegs; ++leg) next = std::min(next, gait.findLegPhase(leg, in.gait_time).remaining);
  ASSERT_GT(next, h);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_EQ(out.stance[leg], in.stance[leg]) << leg;
  held.duration = next + 0.004;
  const MpcInput late = mpc.calcDelayedInput(in, {held});
  int switched = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const bool changes = gait.findLegPhase(leg, in.gait_time).remaining <= held.duration;
    EXPECT_EQ(late.stance[leg], changes ? !in.stance[leg] : in.stance[leg]) << leg;
    if (changes && late.stance[leg]) {
      EXPECT_EQ(late.p_contact[leg], in.next_foothold[leg]) << leg;
    }
    switched += changes;
  }
  EXPECT_GE(switched, 2);  // a trot's diagonal pair changes together
  // No latency: the input itself.
  const MpcInput same = mpc.calcDelayedInput(in, {});
  EXPECT_EQ(same.p_WC, in.p_WC);
  EXPECT_EQ(same.gait_time, in.gait_time);
}

// A long horizon's fine sampling with the thesis' input weight makes the MPC a high-gain
// controller (it nears the continuous LQR of its weights): with a 20 ms latency, HyQReal C5
// at N = 80 falls within 4 s when each plan is solved from the measured state (the
// latency's samples skipped), and trots with a level trunk when it is solved from the state
// predicted for when it acts.
TEST(Mpc, DelayCompensationKeepsAFineSampledMpcStableUnderLatency) {
  auto run = [](int compensate) {
    ControllerSettings cs;
    cs.mpc.samples = 80;
    cs.mpc.formulation = "sparse";
    cs.mpc.latency = "0.02";
    cs.mpc.delay_compensation = compensate;
    cs.mpc.weight_input = 1e-9;  // the thesis' K, not raised for the finer sampling: high gain
    return test::trotOnFlatGround("hyqreal", "C5", cs, 4.0);
  };
  const RolloutResult without = run(0);
  EXPECT_EQ(without.status, RolloutStatus::Fell);
  const RolloutResult with = run(1);
  ASSERT_EQ(with.status, RolloutStatus::Ok) << with.reason;
  double max_tilt = 0.0;
  for (const RolloutSample& s : with.samples) {
    if (s.t > 1.0) max_tilt = std::max({max_tilt, std::abs(s.rpy.x()), std::abs(s.rpy.y())});
  }
  EXPECT_LT(max_tilt, 0.08);  // [rad]
}

// The longest horizon at the thesis' rate, as a robot would run it: HyQReal C5 with N = 160
// (sparse) at 25 Hz and a 30 ms latency (a fixed one, for a reproducible test; most of the
// 40 ms period) trots 10 s at 0.5 m/s with its trunk level within 0.05 rad, at the default
// (sampling-raised) input weight.
TEST(Mpc, TheLongestHorizonTrotsAt25HzWithALatency) {
  ControllerSettings cs;
  cs.mpc.samples = kMaxMpcSamples;
  cs.mpc.formulation = "sparse";
  cs.mpc.latency = "0.03";
  const RolloutResult r = test::trotOnFlatGround("hyqreal", "C5", cs, 10.0);
  ASSERT_EQ(r.status, RolloutStatus::Ok) << r.reason;
  double max_tilt = 0.0, vx = 0.0;
  int n = 0;
  for (const RolloutSample& s : r.samples) {
    if (s.t < 2.0) continue;
    max_tilt = std::max({max_tilt, std::abs(s.rpy.x()), std::abs(s.rpy.y())});
    vx += s.v_H.x();
    ++n;
  }
  EXPECT_LT(max_tilt, 0.05);  // [rad]
  EXPECT_NEAR(vx / n, 0.5, 0.05);  // [m/s] mean forward velocity after the ramp
  int failures = 0;
  for (const auto& rec : r.mpc_solves) failures += rec.fallback;
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace trotlab
