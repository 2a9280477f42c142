// Physics checks of the floating-base model (models/model.hpp) and the leg kinematics
// (models/kinematics.hpp). Every quantity is compared against an independent derivation:
// energy and momentum summed body by body, finite differences of positions, the potential
// energy, Simbody's own forward dynamics. States come from fixed-seed std::mt19937, so every
// run sees the same numbers. Tolerances are stated, with their reason, next to each check.
#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "models/composite_inertia.hpp"
#include "models/kinematics.hpp"
#include "models/model.hpp"
#include "models/multibody.hpp"  // Simbody, for the reference forward dynamics
#include "test_util.hpp"

namespace trotlab {
namespace {

using test::moveAlong;
using test::unitSpeed;

class Dynamics : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = test::robot(GetParam());
    data_ = std::make_unique<Data>(*model_);
  }
  const Model& model() const { return *model_; }
  Data& data() { return *data_; }

  std::shared_ptr<const Model> model_;
  std::unique_ptr<Data> data_;
};

INSTANTIATE_TEST_SUITE_P(Robots, Dynamics, ::testing::ValuesIn(test::robotNames()),
                         [](const auto& info) { return info.param; });

constexpr int kStates = 10;  // random states per robot and test

double potentialEnergy(const Model& m, Data& d, const RobotState& x) {
  setState(m, d, x);
  double V = 0.0;
  for (const auto& b : calcBodyKinematics(m, d)) V += b.mass * kGravity * b.p_WBcm.z();
  return V;
}

/// Foot centres, station Jacobian and its bias straight from Simbody's tree (station
/// queries on the foot bodies), independent of trotlab's analytic calcFootKinematics.
struct SimbodyFeet {
  std::array<Vec3, kNumLegs> p_WF;
  Mat12x18 J = Mat12x18::Zero();
  Vec12 Jdot_u = Vec12::Zero();
};

SimbodyFeet simbodyFeet(const Model& m, const Data& d) {
  const Model::Impl& mi = m.impl();
  const SimTK::State& s = realizeSimbodyState(m, d);
  SimbodyFeet f;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    f.p_WF[leg] = toEigen(mi.matter.getMobilizedBody(mi.foot_index[leg])
                              .findStationLocationInGround(s, mi.foot_station[leg]));
  }
  SimTK::Matrix J;
  SimTK::Vector b;
  mi.matter.calcStationJacobian(s, mi.foot_index, mi.foot_station, J);
  mi.matter.calcBiasForStationJacobian(s, mi.foot_index, mi.foot_station, b);
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < kNumDofs; ++c) f.J(r, c) = J(r, c);
    f.Jdot_u[r] = b[r];
  }
  return f;
}

/// Foot centres in World from Simbody's body poses.
std::array<Vec3, kNumLegs> footPositions(const Model& m, Data& d, const RobotState& x) {
  setState(m, d, x);
  return simbodyFeet(m, d).p_WF;
}

Mat12x18 footJacobian(const Model& m, Data& d, const RobotState& x) {
  setState(m, d, x);
  calcFootKinematics(m, d);
  return d.J_c;
}

// Simbody's own M (calcM: M e_i column by column through its articulated tree) and h
// (inverse dynamics at udot = 0 under gravity), references for trotlab's CRBA and RNEA.
Mat18 simbodyMassMatrix(const Model& model, const Data& data) {
  SimTK::Matrix M;
  model.impl().matter.calcM(realizeSimbodyState(model, data), M);
  Mat18 out;
  for (int r = 0; r < kNumDofs; ++r)
    for (int c = 0; c < kNumDofs; ++c) out(r, c) = M(r, c);
  return out;
}

Vec18 simbodyBiasForces(const Model& model, const Data& data) {
  const Model::Impl& mi = model.impl();
  const SimTK::State& s = realizeSimbodyState(model, data);
  SimTK::Vector_<SimTK::SpatialVec> gravity;
  calcGravityBodyForces(mi.matter, s, kGravity, gravity);
  SimTK::Vector residual;
  mi.matter.calcResidualForceIgnoringConstraints(s, SimTK::Vector(kNumDofs, 0.0), gravity,
                                                 SimTK::Vector(kNumDofs, 0.0), residual);
  Vec18 out;
  for (int i = 0; i < kNumDofs; ++i) out[i] = residual[i];
  return out;
}

// 1. M (composite-rigid-body algorithm) equals Simbody's calcM and is positive definite.
TEST_P(Dynamics, MassMatrixMatchesSimbodyAndIsPositiveDefinite) {
  std::mt19937 rng(101);
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng);
    setState(model(), data(), x);
    calcMassMatrix(model(), data());
    const Mat18& M = data().M;
    // Two algorithms summing the same ~13 bodies' inertias shifted by O(1 m): rounding
    // ~1e-15 of max|M|. 1e-11 leaves margin; a wrong axis, point, sign or block is O(1).
    const Mat18 M_ref = simbodyMassMatrix(model(), data());
    const double scale = M_ref.cwiseAbs().maxCoeff();
    EXPECT_LE((M - M_ref).cwiseAbs().maxCoeff(), 1e-11 * scale) << "state " << k;
    EXPECT_EQ(M, M.transpose()) << "state " << k;  // filled symmetric
    // Positive definite: Cholesky must succeed and the smallest eigenvalue must be > 0.
    const Eigen::LLT<Mat18> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success) << "state " << k;
    const Eigen::SelfAdjointEigenSolver<Mat18> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "state " << k;
    // Trace of the linear block = 3 x total mass (exact: the base linear speeds move every
    // body rigidly, so M_vv = m_total I). Rounding ~1e-14 relative.
    EXPECT_NEAR((M.block<3, 3>(3, 3).trace()), 3.0 * model().getTotalMass(),
                1e-10 * model().getTotalMass());
  }
}

// 1b. h (recursive Newton-Euler) equals Simbody's inverse dynamics at udot = 0, with speeds
// (Coriolis and centrifugal terms) and under gravity.
TEST_P(Dynamics, BiasForcesMatchSimbody) {
  std::mt19937 rng(111);
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng);
    setState(model(), data(), x);
    calcBiasForces(model(), data());
    const Vec18 h_ref = simbodyBiasForces(model(), data());
    // Sums of O(m g) and O(m |u|^2) terms: rounding ~1e-14 of max|h|; 1e-11 catches any
    // wrong velocity product (O(1) of the speed terms, which are O(10%) of h here).
    EXPECT_LE((data().h - h_ref).cwiseAbs().maxCoeff(), 1e-11 * h_ref.cwiseAbs().maxCoeff())
        << "state " << k << "\n" << data().h.transpose() << "\n" << h_ref.transpose();
  }
}

// 2. 0.5 u^T M u equals the kinetic energy summed body by body.
TEST_P(Dynamics, KineticEnergyMatchesBodySum) {
  std::mt19937 rng(202);
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng);
    setState(model(), data(), x);
    calcMassMatrix(model(), data());
    double T_bodies = 0.0;
    for (const auto& b : calcBodyKinematics(model(), data())) {
      T_bodies += 0.5 * b.mass * b.v_WBcm.squaredNorm() + 0.5 * b.w_WB.dot(b.I_Bcm_W * b.w_WB);
    }
    const double T_M = 0.5 * x.u.dot(data().M * x.u);
    // Both are sums of ~20 O(T) terms in double precision: rounding ~1e-15 relative.
    // 1e-10 relative catches any wrong inertia, frame or speed convention (O(1) errors).
    EXPECT_NEAR(T_M, T_bodies, 1e-10 * T_bodies) << "state " << k;
    EXPECT_NEAR(calcKineticEnergy(model(), data()), T_bodies, 1e-10 * T_bodies) << "state " << k;
    // The robot CoM of setState is the mass-weighted mean of the body CoMs (rounding on
    // O(1 m) positions: 1e-12 m).
    const test::Momentum mom = test::sumMomentum(calcBodyKinematics(model(), data()));
    EXPECT_LE((data().p_WC - mom.c).norm(), 1e-12) << "state " << k;
    EXPECT_NEAR(mom.mass, model().getTotalMass(), 1e-9);
  }
}

// The composite (centroidal) inertia of models/composite_inertia.hpp against Simbody's own
// system central inertia and mass centre, on random poses (the reduced plant's rigid body and
// the MPC's model at the nominal pose). Both sum ~13 bodies' inertias shifted by O(1 m):
// rounding ~1e-15 relative; 1e-10 relative catches any wrong axis, point or sign.
TEST_P(Dynamics, CompositeInertiaMatchesSimbodysSystemInertia) {
  std::mt19937 rng(909);
  const Model::Impl& mi = model().impl();
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng, false);
    setState(model(), data(), x);
    const CompositeInertia ci = calcCompositeInertia(model(), data());
    const SimTK::Inertia I =
        mi.matter.calcSystemCentralInertiaInGround(realizeSimbodyState(model(), data()));
    const SimTK::Mat33 I33 = I.toMat33();
    Mat3 I_ref;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I_ref(r, c) = I33(r, c);
    const SimTK::Vec3 c_ref =
        mi.matter.calcSystemMassCenterLocationInGround(realizeSimbodyState(model(), data()));
    EXPECT_LE((ci.I_C_W - I_ref).norm(), 1e-10 * I_ref.norm()) << "state " << k;
    EXPECT_LE((ci.p_WC - Vec3(c_ref[0], c_ref[1], c_ref[2])).norm(), 1e-12) << "state " << k;
    EXPECT_NEAR(ci.mass, model().getTotalMass(), 1e-9 * model().getTotalMass());
    // A rigid rotation of the whole robot rotates the inertia: I(R x) = R I(x) R^T.
    RobotState y = x;
    const Quat dq(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
    y.quat_WB = dq * x.quat_WB;
    setState(model(), data(), y);
    const Mat3 R = dq.toRotationMatrix();
    const Mat3 I_rot = calcCompositeInertia(model(), data()).I_C_W;
    EXPECT_LE((I_rot - R * ci.I_C_W * R.transpose()).norm(), 1e-10 * I_ref.norm());
  }
}

// The legs' first mass moments (LegKinematics::calcMassMoment) with the trunk's give the
// robot CoM that Simbody computes, on random joint states with the trunk at the origin; their
// Jacobians give its velocity and match central finite differences (step 1e-6 rad: truncation
// ~1e-12, rounding eps |S| / h ~ 1e-9 kg m/rad for moments |S| of a few kg m; 1e-8 allowed).
TEST_P(Dynamics, LegMassMomentsGiveTheCenterOfMass) {
  std::mt19937 rng(911);
  const double m = model().getTotalMass();
  for (int k = 0; k < kStates; ++k) {
    RobotState x = test::randomState(model(), rng);
    x.p_WB.setZero();
    x.quat_WB.setIdentity();
    x.u.head<6>().setZero();
    setState(model(), data(), x);
    const MassProps& trunk = model().description().trunk;
    Vec3 moment = trunk.mass * trunk.com, rate = Vec3::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegKinematics& kin = model().legKinematics(leg);
      const Vec3 q = x.q.segment<3>(3 * leg);
      Vec3 s;
      Mat3 J;
      kin.calcMassMoment(q, s, J);
      moment += s;
      rate += J * x.u.segment<3>(6 + 3 * leg);
      for (int j = 0; j < 3; ++j) {
        Vec3 sp, sm;
        Mat3 unused;
        kin.calcMassMoment(q + 1e-6 * Vec3::Unit(j), sp, unused);
        kin.calcMassMoment(q - 1e-6 * Vec3::Unit(j), sm, unused);
        EXPECT_LE(((sp - sm) / 2e-6 - J.col(j)).norm(), 1e-8) << "state " << k << " leg " << leg;
      }
    }
    EXPECT_LE((moment / m - data().p_WC).norm(), 1e-12) << "state " << k;
    EXPECT_LE((rate / m - data().v_WC).norm(), 1e-12 * (1.0 + data().v_WC.norm())) << "state " << k;
  }
}

// 3. h at zero speed is the gravity generalised force g(q) = dV/dq.
TEST_P(Dynamics, BiasForcesAtRestAreGravity) {
  std::mt19937 rng(303);
  const double mg = model().getTotalMass() * kGravity;
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng, /*with_speeds=*/false);
    setState(model(), data(), x);
    calcBiasForces(model(), data());
    const Vec18 h = data().h;
    const Vec3 p_WC = data().p_WC;
    // Closed form for the base rows (uniform gravity acts as m g at the CoM): force part
    // (0, 0, m g) (residual convention: the force that would hold the robot still), moment
    // about the trunk origin (p_WC - p_WB) x (0, 0, m g). Rounding only: 1e-10 of m g.
    const Vec3 n_B = (p_WC - x.p_WB).cross(Vec3(0, 0, mg));
    EXPECT_NEAR(h[3], 0.0, 1e-10 * mg);
    EXPECT_NEAR(h[4], 0.0, 1e-10 * mg);
    EXPECT_NEAR(h[5], mg, 1e-10 * mg);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(h[i], n_B[i], 1e-10 * mg) << "moment " << i;
    // Every entry h_i = dV/ds along generalised-speed direction i, with V = sum m_b g z_b
    // (for the base rotation the configuration is rotated about the trunk origin).
    // Central differences, step 1e-6: truncation ~ eps^2 V''' ~ 1e-12 * m g, rounding
    // ~ 1e-16 |V| / eps ~ 1e-10 * m g for |V| ~ m g * 1 m. Tolerance 1e-6 * m g * (1 m).
    const double eps = 1e-6;
    for (int i = 0; i < kNumDofs; ++i) {
      const double dV = (potentialEnergy(model(), data(), moveAlong(x, unitSpeed(i), eps)) -
                         potentialEnergy(model(), data(), moveAlong(x, unitSpeed(i), -eps))) /
                        (2 * eps);
      EXPECT_NEAR(h[i], dV, 1e-6 * mg) << "state " << k << " entry " << i;
    }
  }
}

// 4. M udot + h reproduces the applied joint torques for Simbody's forward dynamics.
//
// Forward dynamics with no contact, gravity on or off, computed straight from Simbody's
// articulated-body solver (calcAccelerationIgnoringConstraints), which requires the state
// realised through Stage::Dynamics. Used as the reference for calcForwardDynamics below
// and as a second source of udot in test 7.
Vec18 simbodyForwardDynamics(const Model& model, const Data& data, const Vec12& tau,
                             bool gravity) {
  const Model::Impl& mi = model.impl();
  SimTK::State s = realizeSimbodyState(model, data);  // a copy: the Data stays as it was
  mi.system.realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector f(kNumDofs, 0.0);
  for (int j = 0; j < kNumJoints; ++j) f[6 + j] = tau[j];
  SimTK::Vector_<SimTK::SpatialVec> body_forces(mi.matter.getNumBodies(),
                                                SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  if (gravity) body_forces = mi.gravity.getBodyForces(s);
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  mi.matter.calcAccelerationIgnoringConstraints(s, f, body_forces, udot, A_GB);
  Vec18 out;
  for (int i = 0; i < kNumDofs; ++i) out[i] = udot[i];
  return out;
}

/// calcForwardDynamics, with a SimTK exception turned into a test failure (so one broken
/// call reports clearly instead of aborting the whole test body).
bool tryForwardDynamics(const Model& m, Data& d, const Vec12& tau, bool gravity, Vec18& udot) {
  try {
    udot = calcForwardDynamics(m, d, tau, gravity);
    return true;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "calcForwardDynamics(gravity=" << gravity << ") threw: " << e.what();
    return false;
  }
}

/// Checks M udot + h_grav = [0; tau] at state x, for udot from `fd` (gravity on and off).
/// Forward dynamics (articulated-body solve) vs the mass matrix and the inverse-dynamics
/// residual are different algorithms; they agree to rounding amplified by cond(M) (~1e4
/// here), so the tolerance is 1e-8 of the force scale |tau| + |h|. Off: h loses its gravity
/// part g(q) = h(q, u = 0).
template <class ForwardDynamics>
void checkEquationOfMotion(const Model& model, Data& data, const RobotState& x, const Vec12& tau,
                           ForwardDynamics fd, int k) {
  setState(model, data, x);
  calcMassMatrix(model, data);
  calcBiasForces(model, data);
  const Mat18 M = data.M;
  const Vec18 h = data.h;
  RobotState x_rest = x;
  x_rest.u.setZero();
  setState(model, data, x_rest);
  calcBiasForces(model, data);
  const Vec18 g = data.h;
  Vec18 rhs = Vec18::Zero();
  rhs.tail<12>() = tau;
  const double scale = tau.norm() + h.norm();
  for (const bool gravity : {true, false}) {
    setState(model, data, x);
    Vec18 udot;
    if (!fd(data, gravity, udot)) return;
    const Vec18 h_used = gravity ? h : Vec18(h - g);
    EXPECT_LE((M * udot + h_used - rhs).norm(), 1e-8 * scale)
        << "state " << k << " gravity " << gravity;
    // The data still hold state x with gravity on: h computed again is unchanged.
    calcBiasForces(model, data);
    EXPECT_LE((data.h - h).norm(), 1e-12 * h.norm()) << "state " << k;
  }
}

TEST_P(Dynamics, SimbodyForwardDynamicsSatisfiesEquationOfMotion) {
  // Validates M and h (with velocity terms) against Simbody's own forward dynamics.
  std::mt19937 rng(404);
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng);
    Vec12 tau;
    for (int j = 0; j < kNumJoints; ++j) tau[j] = test::uniform(rng, -100.0, 100.0);
    checkEquationOfMotion(model(), data(), x, tau,
                          [&](Data& d, bool gravity, Vec18& udot) {
                            udot = simbodyForwardDynamics(model(), d, tau, gravity);
                            return true;
                          },
                          k);
  }
}

TEST_P(Dynamics, ForwardDynamicsSatisfiesEquationOfMotion) {
  // The same check for trotlab's calcForwardDynamics.
  std::mt19937 rng(404);
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng);
    Vec12 tau;
    for (int j = 0; j < kNumJoints; ++j) tau[j] = test::uniform(rng, -100.0, 100.0);
    checkEquationOfMotion(model(), data(), x, tau,
                          [&](Data& d, bool gravity, Vec18& udot) {
                            return tryForwardDynamics(model(), d, tau, gravity, udot);
                          },
                          k);
    if (HasFailure()) return;  // one state is enough to report a systematic failure
  }
}

// 5. J_c and Jdot_u against Simbody's station Jacobian/bias and finite differences of the
//    foot positions.
TEST_P(Dynamics, FootJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(505);
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model(), rng);
    setState(model(), data(), x);
    calcFootKinematics(model(), data());
    const Mat12x18 J = data().J_c;
    const Vec12 Jdot_u = data().Jdot_u;
    // Against Simbody's station queries at the same state (moving trunk, all speeds
    // nonzero): two implementations, agreement to rounding. 1e-10 on O(1 m), O(1 m) and
    // O(10-100 m/s^2) quantities.
    const SimbodyFeet sb = simbodyFeet(model(), data());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_LE((data().p_WF[leg] - sb.p_WF[leg]).norm(), 1e-10) << "state " << k << " leg " << leg;
    }
    EXPECT_LE((J - sb.J).cwiseAbs().maxCoeff(), 1e-10) << "state " << k;
    EXPECT_LE((Jdot_u - sb.Jdot_u).norm(), 1e-10 * (1 + sb.Jdot_u.norm())) << "state " << k;
    // Columns: d p_WF / ds along each speed direction (positions from Simbody's poses). Step 1e-6; positions are O(1 m),
    // so rounding ~1e-16/1e-6 = 1e-10 m/(unit speed), truncation ~eps^2 = 1e-12. Entries of
    // J are lever arms O(0.1-1 m); 1e-6 is loose yet far below any convention error
    // (a wrong frame or ordering changes entries by O(0.1 m)).
    const double eps = 1e-6;
    for (int i = 0; i < kNumDofs; ++i) {
      const auto pp = footPositions(model(), data(), moveAlong(x, unitSpeed(i), eps));
      const auto pm = footPositions(model(), data(), moveAlong(x, unitSpeed(i), -eps));
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const Vec3 fd = (pp[leg] - pm[leg]) / (2 * eps);
        EXPECT_LE((J.block<3, 1>(3 * leg, i) - fd).norm(), 1e-6)
            << "state " << k << " leg " << leg << " speed " << i;
      }
    }
    // Jdot_u = d/dt(J_c) u with the configuration moving at speeds u: central difference of
    // J_c(x(s)) u. Step 1e-5: rounding ~1e-16 |J u| / eps ~ 1e-10, truncation ~eps^2 |u|^3 L
    // ~ 1e-8; |Jdot_u| is O(1-100 m/s^2), so 1e-5 relative (plus 1e-8 absolute) is ample.
    const double e2 = 1e-5;
    const Vec12 fd = (footJacobian(model(), data(), moveAlong(x, x.u, e2)) * x.u -
                      footJacobian(model(), data(), moveAlong(x, x.u, -e2)) * x.u) /
                     (2 * e2);
    EXPECT_LE((Jdot_u - fd).norm(), 1e-5 * Jdot_u.norm() + 1e-8) << "state " << k;
  }
}

// 6. w_l = M_ua qdd is the rate of change of the robot's momentum when the trunk is held.
TEST_P(Dynamics, LegInertiaWrenchIsMomentumRate) {
  std::mt19937 rng(606);
  for (int k = 0; k < kStates; ++k) {
    RobotState x0 = test::randomState(model(), rng, /*with_speeds=*/false);
    Vec12 qdd;
    for (int j = 0; j < kNumJoints; ++j) qdd[j] = test::uniform(rng, -50.0, 50.0);
    setState(model(), data(), x0);
    calcMassMatrix(model(), data());
    const Wrench w = calcLegInertiaWrench(model(), data(), qdd);

    // Trunk fixed, joints starting from rest with acceleration qdd:
    // q(t) = q0 + qdd t^2 / 2, qd(t) = qdd t. Momentum is linear in the speeds, so
    // [P(eps) - P(-eps)] / (2 eps) = A(q0 + qdd eps^2/2) qdd = dP/dt(0) + O(eps^2), and
    // likewise H about the (moving) CoM: at t = 0 every velocity is zero, so the CoM's
    // motion adds nothing to dH_C/dt. eps = 1e-4 -> relative error ~|qdd| eps^2 ~ 1e-6
    // at the worst (|qdd| ~ 50 rad/s^2, unit lever arms), so 1e-5 relative to |w_l|.
    // The comparison is independent of Simbody's row order ([moment; force]) and of the
    // point the moment is taken about, which calcLegInertiaWrench must get right.
    const double eps = 1e-4;
    auto at = [&](double t) {
      RobotState x = x0;
      x.q = x0.q + 0.5 * qdd * eps * eps;
      x.u.tail<12>() = qdd * t;
      return test::momentumAt(model(), data(), x);
    };
    const test::Momentum mp = at(eps), mm = at(-eps);
    const Vec3 dP = (mp.P - mm.P) / (2 * eps);
    const Vec3 dH = (mp.H - mm.H) / (2 * eps);
    const double scale = w.stacked().norm();
    EXPECT_LE((w.force - dP).norm(), 1e-5 * scale) << "state " << k << "\n  w_l.force "
                                                   << w.force.transpose() << "\n  dP/dt     "
                                                   << dP.transpose();
    EXPECT_LE((w.moment - dH).norm(), 1e-5 * scale) << "state " << k << "\n  w_l.moment "
                                                    << w.moment.transpose() << "\n  dH_C/dt    "
                                                    << dH.transpose();
  }
}

// 7. With no external force, total momentum is conserved; with gravity only, dP/dt = m g.
//
// Method: momentum is a function of the state (configuration x, speeds u). Along the
// curve s -> (x moved by s along u, u + s udot) its s-derivative at s = 0 is
// dP/dt = dP/dx . xdot + dP/du . udot, the true time derivative, whatever the curvature
// of the curve. So a central difference over s = +-eps, with udot from forward dynamics,
// gives the instantaneous momentum rates without any integrator (and without having to
// integrate quaternions). eps = 1e-5: truncation O(eps^2 |u|^3) ~ 1e-8, rounding
// ~1e-16 |P| / eps ~ 1e-9 N. The sums cancel bodies whose momentum changes at O(10-1000 N);
// the test passes when the total is below 1e-6 of the sum of the per-body magnitudes
// (rounding is ~1e-9 of it, while one wrong inertia term or frame in the dynamics leaves
// O(1e-2 - 1) of it).
template <class ForwardDynamics>
void checkMomentumRates(const Model& model, Data& data, std::uint32_t seed, ForwardDynamics fd) {
  std::mt19937 rng(seed);
  const double eps = 1e-5;
  for (int k = 0; k < kStates; ++k) {
    const RobotState x = test::randomState(model, rng);
    Vec12 tau;
    for (int j = 0; j < kNumJoints; ++j) tau[j] = test::uniform(rng, -100.0, 100.0);
    for (const bool gravity : {false, true}) {
      setState(model, data, x);
      Vec18 udot;
      if (!fd(data, x, tau, gravity, udot)) return;
      auto at = [&](double s) {
        RobotState y = moveAlong(x, x.u, s);
        y.u = x.u + s * udot;
        return test::momentumAt(model, data, y);
      };
      const test::Momentum mp = at(eps), mm = at(-eps);
      const Vec3 dP = (mp.P - mm.P) / (2 * eps);
      const Vec3 dH = (mp.H - mm.H) / (2 * eps);
      double scale_P = 0.0, scale_H = 0.0;
      for (std::size_t b = 0; b < mp.P_b.size(); ++b) {
        scale_P += (mp.P_b[b] - mm.P_b[b]).norm() / (2 * eps);
        scale_H += (mp.H_b[b] - mm.H_b[b]).norm() / (2 * eps);
      }
      // Gravity is uniform: it changes P by m g and exerts no moment about the CoM.
      const Vec3 f_ext = gravity ? Vec3(0, 0, -model.getTotalMass() * kGravity) : Vec3::Zero();
      EXPECT_LE((dP - f_ext).norm(), 1e-6 * scale_P)
          << "state " << k << " gravity " << gravity << " dP/dt " << dP.transpose();
      EXPECT_LE(dH.norm(), 1e-6 * scale_H)
          << "state " << k << " gravity " << gravity << " dH_C/dt " << dH.transpose();
      // Guard against a vacuous pass: the bodies' momenta really do change.
      EXPECT_GT(scale_P, 1.0);
      EXPECT_GT(scale_H, 0.1);
    }
  }
}

TEST_P(Dynamics, MomentumRateFromMassMatrixAndBias) {
  // udot = M^-1 ([0; tau] - h) from calcMassMatrix / calcBiasForces (gravity off: h - g(q)).
  checkMomentumRates(model(), data(), 707,
                     [&](Data& d, const RobotState& x, const Vec12& tau, bool gravity,
                         Vec18& udot) {
                       setState(model(), d, x);
                       calcMassMatrix(model(), d);
                       calcBiasForces(model(), d);
                       const Mat18 M = d.M;
                       Vec18 h = d.h;
                       if (!gravity) {
                         RobotState x_rest = x;
                         x_rest.u.setZero();
                         setState(model(), d, x_rest);
                         calcBiasForces(model(), d);
                         h -= d.h;
                       }
                       Vec18 rhs = Vec18::Zero();
                       rhs.tail<12>() = tau;
                       udot = M.llt().solve(rhs - h);
                       return true;
                     });
}

TEST_P(Dynamics, MomentumRateFromSimbodyForwardDynamics) {
  checkMomentumRates(model(), data(), 708,
                     [&](Data& d, const RobotState& x, const Vec12& tau, bool gravity,
                         Vec18& udot) {
                       setState(model(), d, x);
                       udot = simbodyForwardDynamics(model(), d, tau, gravity);
                       return true;
                     });
}

TEST_P(Dynamics, MomentumRateFromCalcForwardDynamics) {
  checkMomentumRates(model(), data(), 709,
                     [&](Data& d, const RobotState& x, const Vec12& tau, bool gravity,
                         Vec18& udot) {
                       setState(model(), d, x);
                       return tryForwardDynamics(model(), d, tau, gravity, udot);
                     });
}

// 8. Leg kinematics (no Simbody) against Simbody's station queries and finite differences.
TEST_P(Dynamics, LegKinematicsMatchesSimbodyAndFiniteDifferences) {
  std::mt19937 rng(808);
  for (int k = 0; k < kStates; ++k) {
    RobotState x = test::randomState(model(), rng);
    x.u.head<6>().setZero();  // trunk at rest, so World foot motion = R * trunk-frame motion
    setState(model(), data(), x);
    const SimbodyFeet sb = simbodyFeet(model(), data());
    const Mat3 R = x.quat_WB.toRotationMatrix();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegKinematics& kin = model().legKinematics(leg);
      const Vec3 q = x.q.segment<3>(3 * leg), qd = x.u.segment<3>(6 + 3 * leg);
      // Two separate implementations of the same chain (Eigen transforms vs Simbody's
      // Pin mobilizers): agreement to rounding, 1e-12 m on O(1 m) positions.
      const Vec3 p_WF = x.p_WB + R * kin.calcFootPosition(q);
      EXPECT_LE((p_WF - sb.p_WF[leg]).norm(), 1e-12) << "state " << k << " leg " << leg;
      const Mat3 J = kin.calcFootJacobian(q);
      EXPECT_LE((R * J - sb.J.block<3, 3>(3 * leg, 6 + 3 * leg)).norm(), 1e-12)
          << "state " << k << " leg " << leg;
      // The other legs' joints do not move this foot.
      for (int other = 0; other < kNumLegs; ++other) {
        if (other == leg) continue;
        EXPECT_EQ((sb.J.block<3, 3>(3 * leg, 6 + 3 * other).norm()), 0.0);
      }
      const Vec3 bias = kin.calcFootBiasAcceleration(q, qd);
      // Trunk at rest: Simbody's Jdot_u for this foot is R * (Jdot qd). Rounding, 1e-10
      // on O(10 m/s^2).
      EXPECT_LE((R * bias - sb.Jdot_u.segment<3>(3 * leg)).norm(), 1e-10 * (1 + bias.norm()))
          << "state " << k << " leg " << leg;

      // Jacobian by central differences, step 1e-6: error ~1e-10 m/rad; tolerance 1e-8.
      const double eps = 1e-6;
      for (int j = 0; j < 3; ++j) {
        Vec3 dq = Vec3::Zero();
        dq[j] = eps;
        const Vec3 fd = (kin.calcFootPosition(q + dq) - kin.calcFootPosition(q - dq)) / (2 * eps);
        EXPECT_LE((J.col(j) - fd).norm(), 1e-8) << "state " << k << " leg " << leg << " j " << j;
      }
      // Bias = d/dt (J(q(t)) qd) with q moving at qd (qd constant). Step 1e-5: rounding
      // 1e-16 |J qd| / eps ~ 1e-10, truncation eps^2 |qd|^3 L ~ 1e-8; tolerance 1e-5
      // relative to |bias| (+1e-8).
      const double e2 = 1e-5;
      const Vec3 fd = (kin.calcFootJacobian(q + e2 * qd) * qd -
                       kin.calcFootJacobian(q - e2 * qd) * qd) / (2 * e2);
      EXPECT_LE((bias - fd).norm(), 1e-5 * bias.norm() + 1e-8) << "state " << k << " leg " << leg;
    }
  }
}

// 9. FK(IK(p)) = p inside the limits; unreachable targets are reported.
TEST_P(Dynamics, InverseKinematicsRoundTrip) {
  std::mt19937 rng(909);
  const Vec12 q_nom = model().getNominalJointAngles();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegKinematics& kin = model().legKinematics(leg);
    const Vec3 qn = q_nom.segment<3>(3 * leg);
    for (int k = 0; k < 20; ++k) {
      Vec3 q;
      for (int j = 0; j < 3; ++j) q[j] = test::uniform(rng, kin.lower()[j] + 0.05, kin.upper()[j] - 0.05);
      const Vec3 p = kin.calcFootPosition(q);
      const IkResult r = solveLegIk(kin, p, qn, qn);
      // Default IK tolerance is 1e-7 m; success promises at least that.
      EXPECT_TRUE(r.success) << "leg " << leg << " sample " << k << " error " << r.error;
      EXPECT_LT((kin.calcFootPosition(r.q) - p).norm(), 1e-7) << "leg " << leg << " sample " << k;
      EXPECT_NEAR(r.error, (kin.calcFootPosition(r.q) - p).norm(), 1e-15);
      for (int j = 0; j < 3; ++j) {
        EXPECT_GE(r.q[j], kin.lower()[j]) << "leg " << leg << " joint " << j;
        EXPECT_LE(r.q[j], kin.upper()[j]) << "leg " << leg << " joint " << j;
      }
    }
    // 2 m below the hip is far beyond any leg (~0.7-0.8 m long): must fail, and say how far.
    const Vec3 target = kin.getHipPosition() - Vec3(0, 0, 2.0);
    const IkResult bad = solveLegIk(kin, target, qn, qn);
    EXPECT_FALSE(bad.success) << "leg " << leg;
    EXPECT_GT(bad.error, 1.0) << "leg " << leg;
  }
}

}  // namespace
}  // namespace trotlab
