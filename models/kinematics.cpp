#include "models/kinematics.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

namespace trotlab {

LegKinematics::LegKinematics(const LegDesc& leg) {
  for (int k = 0; k < 3; ++k) {
    X_PJ_[k] = leg.joints[k].X_PJ;
    R_PJ_[k] = X_PJ_[k].linear();
    mass_[k] = leg.bodies[k].mass;
    com_[k] = leg.bodies[k].com;
    p_PJ_[k] = X_PJ_[k].translation();
    axis_[k] = leg.joints[k].axis_J.normalized();
    Mat3 K;
    K << 0.0, -axis_[k].z(), axis_[k].y(), axis_[k].z(), 0.0, -axis_[k].x(), -axis_[k].y(),
        axis_[k].x(), 0.0;
    R_PJ_K_[k] = R_PJ_[k] * K;
    R_PJ_K2_[k] = R_PJ_[k] * K * K;
    a_P_[k] = R_PJ_[k] * axis_[k];
    lower_[k] = leg.joints[k].lower;
    upper_[k] = leg.joints[k].upper;
  }
  p_LF_ = leg.p_LF;
}

Mat3 LegKinematics::calcJointRotation(int k, double q) const {
  const double s = std::sin(q), c = std::cos(q);
  return R_PJ_[k] + s * R_PJ_K_[k] + (1.0 - c) * R_PJ_K2_[k];
}

LegFrames LegKinematics::calcLegFrames(const Vec3& q) const {
  // The chain X_B = X_PJ0 Rot(a0, q0) X_PJ1 Rot(a1, q1) X_PJ2 Rot(a2, q2), as rotation and
  // translation (one 3x3 product per joint, no 4x4 transforms).
  LegFrames f;
  f.o_B[0] = p_PJ_[0];
  f.a_B[0] = a_P_[0];
  f.R_BL[0] = calcJointRotation(0, q[0]);
  for (int k = 1; k < 3; ++k) {
    const Mat3& R = f.R_BL[k - 1];
    f.o_B[k] = f.o_B[k - 1] + R * p_PJ_[k];
    f.a_B[k] = R * a_P_[k];
    f.R_BL[k] = R * calcJointRotation(k, q[k]);
  }
  f.p_BF = f.R_BL[2] * p_LF_ + f.o_B[2];
  return f;
}

void LegKinematics::calcMassMoment(const Vec3& q, Vec3& moment, Mat3& jacobian) const {
  calcMassMoment(calcLegFrames(q), moment, jacobian);
}

void LegKinematics::calcMassMoment(const LegFrames& f, Vec3& moment, Mat3& jacobian) const {
  moment.setZero();
  jacobian.setZero();
  for (int k = 0; k < 3; ++k) {
    const Vec3 c = f.o_B[k] + f.R_BL[k] * com_[k];  // link k's CoM: moved by joints 0..k
    moment += mass_[k] * c;
    for (int j = 0; j <= k; ++j) jacobian.col(j) += mass_[k] * f.a_B[j].cross(c - f.o_B[j]);
  }
}

Vec3 LegKinematics::calcFootPosition(const Vec3& q) const { return calcLegFrames(q).p_BF; }

Mat3 LegKinematics::calcFootJacobian(const Vec3& q) const {
  return calcFootJacobian(calcLegFrames(q));
}

Mat3 LegKinematics::calcFootJacobian(const LegFrames& f) const {
  Mat3 J;
  for (int k = 0; k < 3; ++k) J.col(k) = f.a_B[k].cross(f.p_BF - f.o_B[k]);
  return J;
}

Vec3 LegKinematics::calcFootBiasAcceleration(const Vec3& q, const Vec3& qd) const {
  return calcFootBiasAcceleration(calcLegFrames(q), qd);
}

Vec3 LegKinematics::calcFootBiasAcceleration(const LegFrames& f, const Vec3& qd) const {
  const auto& o = f.o_B;
  const auto& a = f.a_B;
  const Vec3& p = f.p_BF;
  // Velocities of the joint origins, axes and foot, for a chain of revolute joints.
  Vec3 p_dot = Vec3::Zero();
  for (int m = 0; m < 3; ++m) p_dot += qd[m] * a[m].cross(p - o[m]);
  Vec3 result = Vec3::Zero();
  Vec3 w_parent = Vec3::Zero();  // angular velocity of the body before joint k
  for (int k = 0; k < 3; ++k) {
    Vec3 o_dot = Vec3::Zero();
    for (int m = 0; m < k; ++m) o_dot += qd[m] * a[m].cross(o[k] - o[m]);
    const Vec3 a_dot = w_parent.cross(a[k]);
    result += qd[k] * (a_dot.cross(p - o[k]) + a[k].cross(p_dot - o_dot));
    w_parent += qd[k] * a[k];
  }
  return result;
}

namespace {

class FootResidual final : public ceres::SizedCostFunction<3, 3> {
 public:
  FootResidual(const LegKinematics& kin, const Vec3& target) : kin_(kin), target_(target) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Vec3 q(parameters[0][0], parameters[0][1], parameters[0][2]);
    Eigen::Map<Vec3> r(residuals);
    const LegFrames f = kin_.calcLegFrames(q);
    r = f.p_BF - target_;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J_out(jacobians[0]);
      J_out = kin_.calcFootJacobian(f);
    }
    return true;
  }

 private:
  const LegKinematics& kin_;
  Vec3 target_;
};

IkResult solveFrom(const LegKinematics& kin, const Vec3& target, const Vec3& seed,
                   const IkSettings& s) {
  IkResult r;
  double q[3];
  for (int k = 0; k < 3; ++k) q[k] = std::clamp(seed[k], kin.lower()[k], kin.upper()[k]);
  FootResidual cost(kin, target);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(&cost, nullptr, q);
  for (int k = 0; k < 3; ++k) {
    problem.SetParameterLowerBound(q, k, kin.lower()[k]);
    problem.SetParameterUpperBound(q, k, kin.upper()[k]);
  }
  // Ceres reports a failed residual evaluation through glog warnings on stderr; the IK
  // reports the failure itself (its status), so only glog's errors stay on.
  static const bool glog_quiet = [] {
    FLAGS_minloglevel = google::GLOG_ERROR;
    return true;
  }();
  (void)glog_quiet;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = s.max_iterations;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  r.q = Vec3(q[0], q[1], q[2]);
  r.frames = kin.calcLegFrames(r.q);
  r.J = kin.calcFootJacobian(r.frames);
  r.error = (r.frames.p_BF - target).norm();
  r.success = r.error <= s.tolerance;
  return r;
}

}  // namespace

namespace {
// Fast path for warm starts (control ticks): damped Newton steps projected onto the joint
// box. It only accepts a solution strictly inside the tolerance; anything else goes to the
// bounded Levenberg-Marquardt solve in Ceres.
IkResult newtonFrom(const LegKinematics& kin, const Vec3& target, const Vec3& seed,
                    const IkSettings& s) {
  IkResult r;
  r.q = seed.cwiseMax(kin.lower()).cwiseMin(kin.upper());
  for (int it = 0; it < 8; ++it) {
    r.frames = kin.calcLegFrames(r.q);
    r.J = kin.calcFootJacobian(r.frames);
    const Vec3 e = target - r.frames.p_BF;
    r.error = e.norm();
    if (r.error <= s.tolerance) {
      r.success = true;
      return r;
    }
    const Mat3 A = r.J.transpose() * r.J + 1e-9 * Mat3::Identity();
    r.q = (r.q + A.ldlt().solve(r.J.transpose() * e)).cwiseMax(kin.lower()).cwiseMin(kin.upper());
  }
  r.frames = kin.calcLegFrames(r.q);
  r.J = kin.calcFootJacobian(r.frames);
  r.error = (target - r.frames.p_BF).norm();
  r.success = r.error <= s.tolerance;
  return r;
}
}  // namespace

IkResult solveLegIk(const LegKinematics& kin, const Vec3& p_BF, const Vec3& q_seed,
                    const Vec3& q_nominal, const IkSettings& settings) {
  const IkResult fast = newtonFrom(kin, p_BF, q_seed, settings);
  if (fast.success) return fast;
  IkResult best = solveFrom(kin, p_BF, q_seed, settings);
  if (best.success) return best;
  for (const Vec3& seed : {q_nominal, Vec3(0.5 * (kin.lower() + kin.upper()))}) {
    const IkResult r = solveFrom(kin, p_BF, seed, settings);
    if (r.error < best.error) best = r;
    if (best.success) break;
  }
  return best;
}

}  // namespace trotlab
