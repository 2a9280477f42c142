#include "sim/srb_plant.hpp"

#include <cmath>
#include <cstdlib>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "models/composite_inertia.hpp"
#include "models/kinematics.hpp"

namespace trotlab {

namespace {
constexpr int kN = 13;     // the body state: c (3), q_WB (w, x, y, z), v (3), w_B (3)
// What CVODE integrates: dq (4: q_WB = q_pred dq), L_W without the contact impulse (3).
constexpr int kNRot = 7;
constexpr int kMaxEventsPerTick = 64;  // touchdowns and lift-offs within one hold
constexpr int kMaxCenterOfMassPasses = 30;  // placing the trunk origin (updateOutputs)
constexpr double kLinearPlacementStep = 1e-5;  // [m] placement steps below: linear in r
constexpr double kReleaseGap = 1e-6;  // [m] a resting foot leaves when its reference is this high
// [s] segments up to this long start with one step over the whole segment (the attitude's
// prediction leaves CVODE a small residual); longer ones (only a direct advance() that long:
// control holds are at most 0.1 s) start from CVODE's own first-step estimate, since each
// error-test failure shrinks a step by at most 10x and CVODE allows 7 per step.
constexpr double kMaxWholeFirstStep = 0.5;

/// The body state's quaternion (y[3..6], w first), normalised.
Quat quatOf(const double* y) { return Quat(y[3], y[4], y[5], y[6]).normalized(); }

std::string flagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : std::to_string(flag);
  std::free(name);
  return s;
}
}  // namespace

struct SrbPlant::Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNNonlinearSolver nls = nullptr;
  void* mem = nullptr;
  std::string last_error;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

struct SrbRhs {
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* self) {
    static_cast<const SrbPlant*>(self)->calcAttitudeRhs(t, N_VGetArrayPointer(y),
                                                        N_VGetArrayPointer(ydot));
    return 0;
  }
  static int roots(realtype t, N_Vector y, realtype* g, void* self) {
    static_cast<const SrbPlant*>(self)->calcRoots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  static int weights(N_Vector y, N_Vector w, void* self) {
    const PlantSettings& ps = static_cast<const SrbPlant*>(self)->settings_;
    const double* yv = N_VGetArrayPointer(y);
    double* wv = N_VGetArrayPointer(w);
    for (int i = 0; i < kNRot; ++i) {
      wv[i] = 1.0 / (ps.cvode_rel_tol * std::abs(yv[i]) + ps.cvode_abs_tol);
    }
    return 0;
  }
  static void error(int, const char*, const char* function, char* msg, void* self) {
    static_cast<SrbPlant::Cvode*>(self)->last_error = std::string(function) + ": " + msg;
  }
};

SrbPlant::SrbPlant(std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain,
                   PlantSettings settings)
    : Plant(std::move(model), std::move(terrain)),
      settings_(std::move(settings)),
      cvode_(std::make_unique<Cvode>()) {
  checkSettings(settings_, "plant.");
  // The rigid body: composite inertia at the nominal standing pose, level trunk at the origin
  // (World axes = trunk axes there).
  Data data(*model_);
  RobotState nominal;
  nominal.q = model_->getNominalJointAngles();
  setState(*model_, data, nominal);
  const CompositeInertia ci = calcCompositeInertia(*model_, data);
  mass_ = ci.mass;
  I_B_ = ci.I_C_W;
  I_B_inv_ = I_B_.inverse();
  p_BC_ = ci.p_WC;
  r_BC_ = p_BC_;
  p_BT_ = calcBodyKinematics(*model_, data).front().p_WBcm;  // the trunk comes first

  Cvode& cv = *cvode_;
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::runtime_error(std::string("CVODE set-up failed: ") + what);
  };
  check(SUNContext_Create(nullptr, &cv.ctx) == 0, "SUNContext_Create");
  cv.y = N_VNew_Serial(kNRot, cv.ctx);
  check(cv.y != nullptr, "N_VNew_Serial");
  // Fused vector operations: CVODE's Nordsieck updates as one pass each.
  check(N_VEnableFusedOps_Serial(cv.y, SUNTRUE) == 0, "N_VEnableFusedOps_Serial");
  N_VConst(0.0, cv.y);
  N_VGetArrayPointer(cv.y)[0] = 1.0;
  const bool bdf = settings_.cvode_method == "bdf";
  cv.mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, cv.ctx);
  check(cv.mem != nullptr, "CVodeCreate");
  check(CVodeSetErrHandlerFn(cv.mem, &SrbRhs::error, &cv) == CV_SUCCESS, "error handler");
  check(CVodeInit(cv.mem, &SrbRhs::rhs, 0.0, cv.y) == CV_SUCCESS, "CVodeInit");
  check(CVodeSetUserData(cv.mem, this) == CV_SUCCESS, "CVodeSetUserData");
  // The scalar tolerances' error weights w_i = 1 / (rtol |y_i| + atol), in one pass.
  check(CVodeWFtolerances(cv.mem, &SrbRhs::weights) == CV_SUCCESS, "CVodeWFtolerances");
  check(CVodeSetMaxNumSteps(cv.mem, settings_.cvode_max_steps) == CV_SUCCESS, "max steps");
  if (bdf) {
    cv.A = SUNDenseMatrix(kNRot, kNRot, cv.ctx);
    cv.ls = SUNLinSol_Dense(cv.y, cv.A, cv.ctx);
    check(cv.A && cv.ls && CVodeSetLinearSolver(cv.mem, cv.ls, cv.A) == CV_SUCCESS,
          "dense linear solver");
  } else {
    cv.nls = SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx);
    check(cv.nls && CVodeSetNonlinearSolver(cv.mem, cv.nls) == CV_SUCCESS, "fixed point");
  }
  check(CVodeRootInit(cv.mem, kNumLegs, &SrbRhs::roots) == CV_SUCCESS, "CVodeRootInit");
  check(CVodeSetNoInactiveRootWarn(cv.mem) == CV_SUCCESS, "root warning");
  RobotState x0;
  x0.q = model_->getNominalJointAngles();
  x0.p_WB.z() = model_->getNominalTrunkHeight();
  reset(x0);
}

SrbPlant::~SrbPlant() = default;

void SrbPlant::reset(const RobotState& x0) {
  require(x0.p_WB.allFinite() && x0.q.allFinite() && x0.u.allFinite() &&
              x0.quat_WB.coeffs().allFinite(),
          "initial state is not finite");
  const Quat Q = x0.quat_WB.normalized();
  const Mat3 R = Q.toRotationMatrix();
  const Vec3 w_W = x0.u.head<3>();
  double* y = y_.data();
  calcCenterOfMassInTrunk(x0.q, x0.u.tail<12>());
  const Vec3 c = x0.p_WB + R * r_BC_;
  const Vec3 v = x0.u.segment<3>(3) + w_W.cross(R * r_BC_) + R * v_BC_;
  const Vec3 w_B = R.transpose() * w_W;
  y[0] = c.x(), y[1] = c.y(), y[2] = c.z();
  y[3] = Q.w(), y[4] = Q.x(), y[5] = Q.y(), y[6] = Q.z();
  y[7] = v.x(), y[8] = v.y(), y[9] = v.z();
  y[10] = w_B.x(), y[11] = w_B.y(), y[12] = w_B.z();
  time_ = 0.0;
  a_seg_.setZero();
  t_hold_ = 0.0;
  f_ext_.setZero();
  q_ref_ = x0.q;
  qd_ref_ = x0.u.tail<12>();
  qdd_ref_.setZero();
  stance_.fill(false);
  F_cmd_W_.fill(Vec3::Zero());
  F_W_.fill(ContactForce{});
  foot_.fill(Foot::Free);
  x_ = x0;
  x_.quat_WB = Q;
  has_J_.fill(false);
  steps_ = 0;
  passes_ = 0;
  t_outputs_ = 0.0;
  // Feet at (or within 1 um of) the ground start in contact.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 p = calcReferenceFootCentre(leg, 0.0, y);
    const double gap = calcClearance(p, leg);
    if (gap <= kReleaseGap) {
      foot_[leg] = Foot::Touching;
      normal_W_[leg] = terrain_->findNormal(p.x(), p.y());
      anchor_W_[leg] = p - gap * normal_W_[leg];
    }
  }
  updateOutputs(true);
}

int SrbPlant::applyControl(const ControllerOutput& out) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    stance_[leg] = out.stance[leg];
    F_cmd_W_[leg] = out.stance[leg] && out.F_c[leg].allFinite() ? out.F_c[leg] : Vec3::Zero();
  }
  q_ref_ = out.q_d;
  qd_ref_ = out.qd_d;
  qdd_ref_ = out.qdd_d;
  for (Vec12* v : {&q_ref_, &qd_ref_, &qdd_ref_}) {
    if (!v->allFinite()) *v = v == &q_ref_ ? x_.q : Vec12::Zero();
  }
  t_hold_ = time_;
  updateFeet(time_, y_.data(), false, nullptr);
  int clipped = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) clipped += clipToEffortLimits(leg);
  updateOutputs(false);
  return clipped;
}

int SrbPlant::clipToEffortLimits(int leg) {
  if (foot_[leg] != Foot::Touching || !stance_[leg]) return 0;
  // The torques that carry the force through the massless leg, tau = -J^T R^T F, at the
  // joint state of the hold's start, within the URDF effort limits as on the full plant:
  // the force is scaled down until the most loaded joint is at its limit.
  const Mat3 R = quatOf(y_.data()).toRotationMatrix();
  const Vec3 tau =
      -calcFootJacobianAtJointState(leg).transpose() * (R.transpose() * F_W_[leg].force_W);
  const Vec12 effort = model_->getJointEffortLimits();
  double ratio = 0.0;
  int over = 0;
  for (int j = 0; j < 3; ++j) {
    const double r = std::abs(tau[j]) / effort[3 * leg + j];
    ratio = std::max(ratio, r);
    over += r > 1.0;
  }
  if (ratio > 1.0 && std::isfinite(ratio)) F_W_[leg].force_W /= ratio;
  return over;
}

Vec3 SrbPlant::calcReferenceFootCentre(int leg, double t, const double* y) const {
  return calcReferenceFootCentre(leg, t, Vec3(y[0], y[1], y[2]), quatOf(y).toRotationMatrix());
}

Vec3 SrbPlant::calcReferenceFootCentre(int leg, double t, const Vec3& c, const Mat3& R) const {
  const double s = t - t_hold_;
  const Vec3 q = q_ref_.segment<3>(3 * leg) + s * qd_ref_.segment<3>(3 * leg) +
                 0.5 * s * s * qdd_ref_.segment<3>(3 * leg);
  return c + R * (model_->legKinematics(leg).calcFootPosition(q) - r_BC_);
}

double SrbPlant::calcClearance(const Vec3& p, int leg) const {
  const double r = model_->description().legs[leg].foot_radius;
  const Vec3 g(p.x(), p.y(), terrain_->findHeight(p.x(), p.y()));
  return terrain_->findNormal(p.x(), p.y()).dot(p - g) - r;
}

void SrbPlant::calcBodyState(double t, const double* y_rot, double* y) const {
  // Everything first: it reads the segment's initial state y_, which y may be.
  const Quat q = calcAttitude(t, y_rot);
  const Vec3 w_B = calcBodyRate(t, y_rot, q.toRotationMatrix());
  const Vec3 c = calcCenterOfMassAt(t);
  const Vec3 v = Vec3(y_[7], y_[8], y_[9]) + (t - time_) * a_seg_;
  for (int i = 0; i < 3; ++i) {
    y[i] = c[i];
    y[7 + i] = v[i];
    y[10 + i] = w_B[i];
  }
  y[3] = q.w(), y[4] = q.x(), y[5] = q.y(), y[6] = q.z();
}

Vec3 SrbPlant::calcNetForce() const {
  Vec3 f = f_ext_ - mass_ * gravity_ * Vec3::UnitZ();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (foot_[leg] == Foot::Touching) f += F_W_[leg].force_W;
  }
  return f;
}

void SrbPlant::calcRoots(double t, const double* y_rot, double* g) const {
  // The feet need the CoM and the attitude only (not the body rate).
  const Vec3 c = calcCenterOfMassAt(t);
  const Mat3 R = calcAttitude(t, y_rot).toRotationMatrix();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (foot_[leg] == Foot::Touching && stance_[leg]) {
      g[leg] = 1.0;  // held by the mapper's force: leaves only when the controller lets go
      continue;
    }
    const double gap = calcClearance(calcReferenceFootCentre(leg, t, c, R), leg);
    // Positive until the foot switches: a free foot touches at gap 0, a resting one (no
    // force) leaves once its reference is kReleaseGap above the ground.
    g[leg] = foot_[leg] == Foot::Free ? gap : kReleaseGap - gap;
  }
}

Vec3 SrbPlant::calcCenterOfMassAt(double t) const {
  // Within a segment the net force is constant (held contact forces, push, gravity): the
  // CoM moves with constant acceleration, c = c_0 + v_0 s + a s^2 / 2, exactly.
  const double s = t - time_;
  return Vec3(y_[0], y_[1], y_[2]) + s * Vec3(y_[7], y_[8], y_[9]) + (0.5 * s * s) * a_seg_;
}

void SrbPlant::updateAttitudePrediction() {
  // The body rate's Taylor series at the segment's start from Euler's equation in the form
  // b = I_B w_B = R^T L_W: db/dt = -w_B x b + R^T n_W, so
  //   dw_B/dt = I_B^-1 (R^T n_W - w_B x I_B w_B),
  //   d2w_B/dt2 = I_B^-1 (-dw_B/dt x b - w_B x db/dt - w_B x R^T n_W + R^T dn_W/dt),
  // with the moment about the CoM n_W = sum_i (a_i - c) x F_i + (R arm_B) x f_ext and its
  // rate dn_W/dt = -v x sum_i F_i + (R (w_B x arm_B)) x f_ext (feet fixed, forces held).
  q_seg_ = quatOf(y_.data());
  w_seg_ = Vec3(y_[10], y_[11], y_[12]);
  const Mat3 R = q_seg_.toRotationMatrix();
  const Vec3 c(y_[0], y_[1], y_[2]), v(y_[7], y_[8], y_[9]);
  const Vec3 arm_B = p_BT_ - r_BC_;  // the push acts at the trunk link's CoM
  const Vec3 n_B = R.transpose() * (n_seg_ - c.cross(f_seg_) + (R * arm_B).cross(f_ext_));
  // R^T dn_W/dt:
  const Vec3 dn_B = R.transpose() * (f_seg_.cross(v) + (R * w_seg_.cross(arm_B)).cross(f_ext_));
  const Vec3 b = I_B_ * w_seg_;
  const Vec3 db = n_B - w_seg_.cross(b);
  const Vec3 dw = I_B_inv_ * db;
  const Vec3 ddw = I_B_inv_ * (-dw.cross(b) - w_seg_.cross(db) - w_seg_.cross(n_B) + dn_B);
  // phi(s) = w_0 s + alpha s^2 / 2 + j s^3 / 6 in calcPredictedAttitude has the body rate
  // w_0 + alpha s + (j / 2 - w_0 x alpha / 4 - |w_0|^2 w_0 / 4) s^2 + O(s^3): matched to
  // the series above to second order.
  alpha_seg_ = dw;
  phi3_seg_ = ddw + 0.5 * w_seg_.cross(dw) + 0.5 * w_seg_.squaredNorm() * w_seg_;
}

Quat SrbPlant::calcPredictedAttitude(double t, Vec3& w_pred) const {
  // q_pred(s) = q_0 p / |p| with p = (1, phi(s) / 2) (trunk axes at the segment's start).
  // Its body rate is 2 Im(conj(p) dp/ds) / |p|^2 exactly:
  //   w_pred = (phi' - phi x phi' / 2) / (1 + |phi|^2 / 4).
  const double s = t - time_;
  const Vec3 phi = s * w_seg_ + (0.5 * s * s) * alpha_seg_ + (s * s * s / 6.0) * phi3_seg_;
  const Vec3 phi_dot = w_seg_ + s * alpha_seg_ + (0.5 * s * s) * phi3_seg_;
  const double p2 = 1.0 + 0.25 * phi.squaredNorm();
  w_pred = (phi_dot - 0.5 * phi.cross(phi_dot)) / p2;
  Quat q = q_seg_ * Quat(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
  q.coeffs() /= std::sqrt(p2);
  return q;
}

Quat SrbPlant::calcAttitude(double t, const double* y_rot) const {
  Vec3 w_pred;
  const Quat dq(y_rot[0], y_rot[1], y_rot[2], y_rot[3]);  // not renormalised by CVODE
  return (calcPredictedAttitude(t, w_pred) * dq).normalized();
}

Vec3 SrbPlant::calcContactAngularImpulse(double s) const {
  // The feet in contact stay at a_i and their forces are held, the CoM moves as c(tau) =
  // c_0 + v_0 tau + a tau^2 / 2: int_0^s sum_i (a_i - c) x F_i dtau
  //   = s sum_i a_i x F_i - (c_0 s + v_0 s^2 / 2 + a s^3 / 6) x sum_i F_i.
  const Vec3 c0(y_[0], y_[1], y_[2]), v0(y_[7], y_[8], y_[9]);
  const Vec3 c_integral = s * c0 + (0.5 * s * s) * v0 + (s * s * s / 6.0) * a_seg_;
  return s * n_seg_ - c_integral.cross(f_seg_);
}

Vec3 SrbPlant::calcBodyRate(double t, const double* y_rot, const Mat3& R) const {
  // L_W = R I_B w_B: the CVODE part (the push's impulse added to the segment's initial
  // momentum) plus the contact forces' impulse in closed form.
  const Vec3 L_W = Vec3(y_rot[4], y_rot[5], y_rot[6]) + calcContactAngularImpulse(t - time_);
  return I_B_inv_ * (R.transpose() * L_W);
}

void SrbPlant::calcAttitudeRhs(double t, const double* y_rot, double* ydot) const {
  Vec3 w_p;
  const Quat q_p = calcPredictedAttitude(t, w_p);
  const Quat dq(y_rot[0], y_rot[1], y_rot[2], y_rot[3]);  // not renormalised
  const Mat3 R = (q_p * dq).normalized().toRotationMatrix();
  const Vec3 w_B = calcBodyRate(t, y_rot, R);
  // q_WB = q_p dq with dq_WB/dt = q_WB (0, w_B) / 2 and dq_p/dt = q_p (0, w_p) / 2:
  //   d(dq)/dt = (dq (0, w_B) - (0, w_p) dq) / 2
  //            = (dq_v . (w_p - w_B), dq_w (w_B - w_p) + dq_v x (w_B + w_p)) / 2,
  // small while the prediction holds (it keeps |dq|).
  const Vec3 d = dq.vec(), e = w_B - w_p;
  const Vec3 dv = dq.w() * e + d.cross(w_B + w_p);
  ydot[0] = -0.5 * d.dot(e);
  ydot[1] = 0.5 * dv.x(), ydot[2] = 0.5 * dv.y(), ydot[3] = 0.5 * dv.z();
  // dL/dt of the push, which acts at the trunk link's CoM, R (p_BT - r_BC) from the body's.
  const Vec3 n_push = (R * (p_BT_ - r_BC_)).cross(f_ext_);
  ydot[4] = n_push.x(), ydot[5] = n_push.y(), ydot[6] = n_push.z();
}

void SrbPlant::updateFeet(double t, const double* y, bool only_roots, const int* roots) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (only_roots && roots[leg] == 0) continue;
    if (foot_[leg] == Foot::Touching && stance_[leg]) {
      // The contact law's answer to the commanded force on this ground (constant over the hold).
      F_W_[leg] = calcCommandedContactForce(settings_.contact, normal_W_[leg], F_cmd_W_[leg]);
      continue;
    }
    const Vec3 p = calcReferenceFootCentre(leg, t, y);
    const double gap = calcClearance(p, leg);
    F_W_[leg] = ContactForce{};
    if (foot_[leg] == Foot::Free && (gap <= 0.0 || only_roots)) {
      foot_[leg] = Foot::Touching;  // touchdown: the foot stays where it met the ground
      normal_W_[leg] = terrain_->findNormal(p.x(), p.y());
      anchor_W_[leg] = p - std::min(gap, 0.0) * normal_W_[leg];
      // Already given to the mapper (a late touchdown): pushed from this instant on.
      if (stance_[leg]) {
        F_W_[leg] = calcCommandedContactForce(settings_.contact, normal_W_[leg], F_cmd_W_[leg]);
      }
    } else if (foot_[leg] == Foot::Touching && (gap > kReleaseGap || only_roots)) {
      foot_[leg] = Foot::Free;  // its reference has left the ground
    }
  }
}

void SrbPlant::advance(double duration) {
  Cvode& cv = *cvode_;
  const double t_end = time_ + duration;
  int events = 0;
  while (time_ < t_end) {
    cv.last_error.clear();
    const auto fail = [&](int flag) {
      throw PlantError("CVODE " + flagName(flag) + " at t = " + fmt(time_) + " s" +
                       (cv.last_error.empty() ? "" : " (" + cv.last_error + ")"));
    };
    // The segment's constant net force and the contact forces' moment data; CVODE
    // integrates the attitude (relative to its prediction) and the push's angular impulse.
    a_seg_ = calcNetForce() / mass_;
    n_seg_.setZero();
    f_seg_.setZero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (foot_[leg] != Foot::Touching) continue;
      n_seg_ += anchor_W_[leg].cross(F_W_[leg].force_W);
      f_seg_ += F_W_[leg].force_W;
    }
    updateAttitudePrediction();
    double* y_rot = N_VGetArrayPointer(cv.y);
    y_rot[0] = 1.0, y_rot[1] = y_rot[2] = y_rot[3] = 0.0;  // dq = 1: the prediction's start
    const Vec3 L_W = q_seg_ * (I_B_ * w_seg_);
    for (int i = 0; i < 3; ++i) y_rot[4 + i] = L_W[i];
    int flag = CVodeReInit(cv.mem, time_, cv.y);
    if (flag == CV_SUCCESS) flag = CVodeSetStopTime(cv.mem, t_end);
    // The attitude's residual is of fourth order in time: a hold usually takes one step
    // (the push's angular impulse, whose arm turns, is of first order: a pushed hold may take
    // more). CVODE's error test shortens the step where needed. (CVODE's own first-step estimate
    // would also refuse a remainder a few rounding units long, CV_TOO_CLOSE.)
    if (flag == CV_SUCCESS) {
      flag = CVodeSetInitStep(cv.mem, t_end - time_ <= kMaxWholeFirstStep ? t_end - time_ : 0.0);
    }
    if (flag != CV_SUCCESS) fail(flag);
    realtype t = time_;
    flag = CVode(cv.mem, t_end, cv.y, &t, CV_NORMAL);
    long n = 0;
    CVodeGetNumSteps(cv.mem, &n);
    steps_ += n;
    if (flag < 0) fail(flag);
    const double t_seg = flag == CV_ROOT_RETURN ? t : t_end;
    double* y = y_.data();
    calcBodyState(t_seg, y_rot, y);  // reads the segment's start: before time_ moves
    time_ = t_seg;
    bool finite = true;
    for (int i = 0; i < kN; ++i) finite = finite && std::isfinite(y[i]);
    if (!finite) {
      throw PlantError("the reduced plant's state is not finite at t = " + fmt(time_) + " s");
    }
    if (flag == CV_ROOT_RETURN) {
      int roots[kNumLegs] = {0, 0, 0, 0};
      CVodeGetRootInfo(cv.mem, roots);
      if (++events > kMaxEventsPerTick) {
        throw PlantError("more than " + std::to_string(kMaxEventsPerTick) +
                         " touchdowns and lift-offs within one control tick at t = " +
                         fmt(time_) + " s (a foot chatters on the terrain)");
      }
      updateFeet(time_, y, true, roots);
    }
  }
  updateOutputs(true);
}

void SrbPlant::calcCenterOfMassInTrunk(const Vec12& q, const Vec12& qd) {
  // r_BC = (m_trunk c_trunk + sum_legs sum_k m_k p_Bk(q)) / m, v_BC = its rate.
  const MassProps& trunk = model_->description().trunk;
  Vec3 moment = trunk.mass * trunk.com, rate = Vec3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Vec3 s;
    Mat3 J;
    model_->legKinematics(leg).calcMassMoment(q.segment<3>(3 * leg), s, J);
    moment += s;
    rate += J * qd.segment<3>(3 * leg);
  }
  r_BC_ = moment / mass_;
  v_BC_ = rate / mass_;
}

void SrbPlant::updateOutputs(bool joints) {
  const double* y = y_.data();
  const Quat Q = quatOf(y);
  const Mat3 R = Q.toRotationMatrix();
  const Vec3 c(y[0], y[1], y[2]);
  const Vec3 v(y[7], y[8], y[9]);
  const Vec3 w_W = R * Vec3(y[10], y[11], y[12]);
  auto setContact = [&](int leg) {
    FootContact& fc = contacts_[leg];
    fc.active = true;
    fc.force_W = F_W_[leg].force_W;
    fc.sliding = F_W_[leg].sliding;
    fc.point_W = anchor_W_[leg] - model_->description().legs[leg].foot_radius * normal_W_[leg];
  };
  // Massless legs: the torques that carry the contact forces, tau = -J^T R^T F (none in the
  // air), with J at the joint state x_.q.
  auto setTorques = [&](int leg) {
    tau_.segment<3>(3 * leg) =
        contacts_[leg].active ? Vec3(-calcFootJacobianAtJointState(leg).transpose() *
                                     (R.transpose() * contacts_[leg].force_W))
                              : Vec3::Zero();
  };
  for (int leg = 0; leg < kNumLegs; ++leg) {
    contacts_[leg] = {};
    if (foot_[leg] == Foot::Touching) setContact(leg);
  }
  if (!joints) {  // the same instant: the joint state stays, the commanded forces changed
    for (int leg = 0; leg < kNumLegs; ++leg) setTorques(leg);
    return;
  }
  const double s = time_ - t_hold_;
  const double since = time_ - t_outputs_;  // since the joint state was last computed
  const IkSettings ik;
  const MassProps& trunk = model_->description().trunk;
  const Vec12 q_nominal = model_->getNominalJointAngles();
  RobotState x;
  x.quat_WB = Q;
  x.u.head<3>() = w_W;
  x.q = x_.q + since * x_.u.tail<12>();  // the seed of the inverse kinematics
  // Free feet follow their references.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (foot_[leg] == Foot::Touching) continue;
    x.q.segment<3>(3 * leg) = q_ref_.segment<3>(3 * leg) + s * qd_ref_.segment<3>(3 * leg) +
                              0.5 * s * s * qdd_ref_.segment<3>(3 * leg);
    x.u.segment<3>(6 + 3 * leg) = qd_ref_.segment<3>(3 * leg) + s * qdd_ref_.segment<3>(3 * leg);
  }
  // The controller computes the CoM from the joint angles with the full model; the trunk
  // origin p_WB = c - R r_BC is placed so that this CoM is the body's. r_BC depends on the
  // angles of the feet in contact, which depend on p_WB: solved by Newton's method on
  // r = r_BC(q(c - R r)), with d r_BC / d r = G = sum_contact (dS_j/dq) J_j^-1 / m
  // (S_j: leg j's mass moment, J_j: its foot Jacobian; a foot fixed in World moves by +dr in
  // the trunk when r grows by dr, since p_Bf = R^T (a - c) + r).
  std::array<Mat3, kNumLegs> J_inv, dS;
  // The trunk's and the free legs' mass moments do not depend on the placement.
  Vec3 moment_fixed = trunk.mass * trunk.com;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (foot_[leg] == Foot::Touching) continue;
    Vec3 S;
    model_->legKinematics(leg).calcMassMoment(x.q.segment<3>(3 * leg), S, dS[leg]);
    moment_fixed += S;
  }
  Vec3 r = r_BC_ + since * v_BC_;  // predicted from the last placement
  Mat3 G = Mat3::Zero();
  for (int pass = 0; pass < kMaxCenterOfMassPasses; ++pass) {
    x.p_WB = c - R * r;
    Vec3 moment = moment_fixed;
    G.setZero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (foot_[leg] != Foot::Touching) continue;
      const LegKinematics& kin = model_->legKinematics(leg);
      const IkResult sol = solveLegIk(kin, R.transpose() * (anchor_W_[leg] - x.p_WB),
                                      x.q.segment<3>(3 * leg), q_nominal.segment<3>(3 * leg), ik);
      x.q.segment<3>(3 * leg) = sol.q;
      Vec3 S;
      kin.calcMassMoment(sol.frames, S, dS[leg]);
      moment += S;
      J_inv[leg] = sol.J.inverse();
      if (!J_inv[leg].allFinite()) J_inv[leg].setZero();  // singular: no coupling
      G += dS[leg] * J_inv[leg] / mass_;
    }
    // I - G is near the identity (G: the legs' share of the mass): its closed-form inverse.
    const Vec3 step = (Mat3::Identity() - G).inverse() * (moment / mass_ - r);
    r += step.allFinite() ? step : Vec3(moment / mass_ - r);
    passes_ += 1;
    if (step.allFinite() && step.norm() < kLinearPlacementStep) {
      // A small step: the angles of the feet in contact follow it to first order, dq_j =
      // J_j^-1 dr (the foot moves by +dr in the trunk), leaving an O(|step|^2) error far
      // below the IK tolerance instead of another pass.
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (foot_[leg] == Foot::Touching) x.q.segment<3>(3 * leg) += J_inv[leg] * step;
      }
      break;
    }
  }
  x.p_WB = c - R * r;
  r_BC_ = r;
  // Speeds: a foot in contact stays, qd_j = J_j^-1 (v_BC - b_j) with b_j = R^T (v - w x R r +
  // w x (a_j - p_WB)); v_BC = (sum_free dS_j qd_j + sum_contact dS_j qd_j) / m, linear in
  // v_BC: (I - G) v_BC = (sum_free dS_j qd_j - sum_contact dS_j J_j^-1 b_j) / m.
  std::array<Vec3, kNumLegs> b;
  Vec3 rhs = Vec3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (foot_[leg] == Foot::Touching) {
      b[leg] = R.transpose() * (v - w_W.cross(R * r) + w_W.cross(anchor_W_[leg] - x.p_WB));
      rhs -= dS[leg] * (J_inv[leg] * b[leg]);
    } else {
      rhs += dS[leg] * x.u.segment<3>(6 + 3 * leg);
    }
  }
  const Vec3 v_BC = (Mat3::Identity() - G).inverse() * (rhs / mass_);
  v_BC_ = v_BC.allFinite() ? v_BC : Vec3::Zero();
  x.u.segment<3>(3) = v - w_W.cross(R * r) - R * v_BC_;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (foot_[leg] == Foot::Touching) {
      x.u.segment<3>(6 + 3 * leg) = J_inv[leg] * (v_BC_ - b[leg]);
    }
  }
  x_ = x;
  t_outputs_ = time_;
  // The feet in contact keep this joint state until the next update: their Jacobians once.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    has_J_[leg] = foot_[leg] == Foot::Touching;
    if (has_J_[leg]) {
      J_[leg] = model_->legKinematics(leg).calcFootJacobian(x_.q.segment<3>(3 * leg));
    }
    setTorques(leg);
  }
}

Mat3 SrbPlant::calcFootJacobianAtJointState(int leg) const {
  return has_J_[leg] ? J_[leg]
                     : model_->legKinematics(leg).calcFootJacobian(x_.q.segment<3>(3 * leg));
}

Vec3 SrbPlant::getBodyAngularVelocity() const {
  const double* y = y_.data();
  return Vec3(y[10], y[11], y[12]);
}

Vec6 SrbPlant::calcMomentum() const {
  const double* y = y_.data();
  const Mat3 R = quatOf(y).toRotationMatrix();
  Vec6 h;
  h << mass_ * Vec3(y[7], y[8], y[9]), R * (I_B_ * getBodyAngularVelocity());
  return h;
}

Vec3 SrbPlant::calcCenterOfMass() const {
  const double* y = y_.data();
  return Vec3(y[0], y[1], y[2]);
}

bool SrbPlant::isFinite() const {
  const double* y = y_.data();
  for (int i = 0; i < kN; ++i)
    if (!std::isfinite(y[i])) return false;
  return x_.q.allFinite() && x_.u.allFinite();
}

}  // namespace trotlab
