#include "control/distribution/wbc.hpp"

#include <utility>
#include <vector>

#include "core/error.hpp"

namespace trotlab {

namespace {

// Adds w |A x - b|^2 to 1/2 x^T H x + g^T x (constant dropped).
template <class DA, class Db>
void addTask(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<Db>& b, double w,
             Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  if (w == 0.0) return;
  H.noalias() += 2.0 * w * A.transpose() * A;
  g.noalias() -= 2.0 * w * A.transpose() * b;
}

}  // namespace

WholeBodyController::WholeBodyController(std::shared_ptr<const Model> model,
                                         const TorqueMapperSettings& mapper,
                                         const LegGainSettings& legs, const WbcSettings& wbc,
                                         double mass, const Mat3& I_B)
    : model_(std::move(model)),
      mapper_(mapper),
      legs_(legs),
      wbc_(wbc),
      mass_(mass),
      I_B_(I_B),
      tau_max_(mapper.torque_limit * model_->getJointEffortLimits()),
      fallback_(model_, mapper, legs) {
  require(!isAuto(legs.swing_frequency) && !isAuto(mapper.f_min) && !isAuto(mapper.f_max),
          "wbc: legs.swing_frequency, mapper.f_min and mapper.f_max must be numbers (auto is "
          "resolved for a robot by resolveScaledDefaults)");
}

QpProblem WholeBodyController::buildQp(const DistributionInput& d, bool torque_limits,
                                       bool swing_hard) const {
  const Data& data = *d.data;
  const ControllerInput& in = *d.in;
  std::array<int, kNumLegs> col{};  // each stance foot's force columns (-1: swing)
  int n_st = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) col[leg] = d.stance[leg] ? 18 + 3 * n_st++ : -1;
  const int n = 18 + 3 * n_st;
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Zero(n, n);
  qp.g = Eigen::VectorXd::Zero(n);

  // Trunk task: the single rigid body's acceleration under w_d, a_d = f_d / m + g and
  // wdot_d = I_W^-1 (n_d - w x I_W w), for the trunk point P at the CoM:
  // a_P = vdot_B + wdot x r + w x (w x r), r = p_WC - p_WB.
  const Mat3 R_WB = in.x.quat_WB.normalized().toRotationMatrix();
  const Mat3 I_W = R_WB * I_B_ * R_WB.transpose();
  const Vec3 w = in.x.u.head<3>();
  const Vec3 r = data.p_WC - data.p_WB;
  Eigen::Matrix<double, 3, Eigen::Dynamic> A_f = Eigen::MatrixXd::Zero(3, n);
  A_f.leftCols<3>() = -mass_ * skew(r);
  A_f.middleCols<3>(3) = mass_ * Mat3::Identity();
  const Vec3 b_f = d.w_d.force - mass_ * kGravity * Vec3::UnitZ() - mass_ * w.cross(w.cross(r));
  addTask(A_f, b_f, wbc_.weight_force, qp.H, qp.g);
  Eigen::Matrix<double, 3, Eigen::Dynamic> A_m = Eigen::MatrixXd::Zero(3, n);
  A_m.leftCols<3>() = I_W;
  const Vec3 b_m = d.w_d.moment - w.cross(I_W * w);
  addTask(A_m, b_m, wbc_.weight_moment, qp.H, qp.g);

  // Swing legs: the IK's qdd_d plus the swing PD; equalities (swing_hard) or weighted
  // through the leg's inertia.
  const double wn = legs_.swing_frequency, zeta = legs_.swing_damping_ratio;
  std::vector<std::pair<int, Vec3>> swing_rows;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (d.stance[leg]) continue;
    const int c = 6 + 3 * leg;
    const Vec3 e = d.q_d.segment<3>(3 * leg) - in.x.q.segment<3>(3 * leg);
    const Vec3 ed = d.qd_d.segment<3>(3 * leg) - in.x.u.segment<3>(c);
    const Vec3 qdd_ref = d.qdd_d.segment<3>(3 * leg) + wn * wn * e + 2.0 * zeta * wn * ed;
    const Mat3 M_leg = data.M.block<3, 3>(c, c);
    Eigen::Matrix<double, 3, Eigen::Dynamic> A = Eigen::MatrixXd::Zero(3, n);
    A.middleCols<3>(c) = M_leg;
    if (swing_hard) {
      swing_rows.push_back({c, qdd_ref});
      continue;
    }
    addTask(A, M_leg * qdd_ref, wbc_.weight_swing, qp.H, qp.g);
  }

  // tau = A_tau x + h_a with A_tau = [M_a-rows of M, -J_c,a^T].
  Eigen::Matrix<double, 12, Eigen::Dynamic> A_tau = Eigen::MatrixXd::Zero(12, n);
  A_tau.leftCols<18>() = data.M.bottomRows<12>();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (col[leg] < 0) continue;
    A_tau.middleCols<3>(col[leg]) = -data.J_c.block<3, 12>(3 * leg, 6).transpose();
  }
  const Vec12 h_a = data.h.tail<12>();
  addTask(A_tau, -h_a, wbc_.weight_torque, qp.H, qp.g);
  // Regularisation.
  qp.H.diagonal().head<18>().array() += 2.0 * wbc_.weight_acceleration;
  qp.H.diagonal().tail(3 * n_st).array() += 2.0 * mapper_.regularization;

  // Equalities: the floating-base rows of the dynamics, M_b udot + h_b = J_c,b^T F, no
  // acceleration of the stance feet, J_c,i udot = -Jdot_c,i u, and (swing_hard) the swing
  // legs' joint accelerations.
  const int n_sw = static_cast<int>(swing_rows.size());
  qp.A_eq = Eigen::MatrixXd::Zero(6 + 3 * n_st + 3 * n_sw, n);
  qp.b_eq = Eigen::VectorXd::Zero(6 + 3 * n_st + 3 * n_sw);
  qp.A_eq.topLeftCorner<6, 18>() = data.M.topRows<6>();
  qp.b_eq.head<6>() = -data.h.head<6>();
  int row = 6;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (col[leg] < 0) continue;
    qp.A_eq.block<6, 3>(0, col[leg]) = -data.J_c.block<3, 6>(3 * leg, 0).transpose();
    qp.A_eq.block<3, 18>(row, 0) = data.J_c.block<3, 18>(3 * leg, 0);
    qp.b_eq.segment<3>(row) = -data.Jdot_u.segment<3>(3 * leg);
    row += 3;
  }
  for (const auto& [c, qdd_ref] : swing_rows) {
    qp.A_eq.block<3, 3>(row, c) = Mat3::Identity();
    qp.b_eq.segment<3>(row) = qdd_ref;
    row += 3;
  }

  // Inequalities: friction pyramids and normal-force bounds, then |tau| <= tau_max.
  const bool limited = torque_limits && mapper_.torque_limit > 0.0;
  const int rows = 6 * n_st + (limited ? 24 : 0);
  qp.A_in = Eigen::MatrixXd::Zero(rows, n);
  qp.b_in = Eigen::VectorXd::Zero(rows);
  row = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (col[leg] >= 0) row = addContactForceRows(mapper_, d.normals[leg], col[leg], row, qp.A_in, qp.b_in);
  }
  if (limited) {
    qp.A_in.middleRows<12>(row) = A_tau;  // tau = A_tau x + h_a >= -tau_max
    qp.b_in.segment<12>(row) = -h_a - tau_max_;
    qp.A_in.middleRows<12>(row + 12) = -A_tau;  // -tau >= -tau_max
    qp.b_in.segment<12>(row + 12) = h_a - tau_max_;
  }
  return qp;
}

WbcSolution WholeBodyController::solve(const DistributionInput& d) const {
  WbcSolution s;
  s.F.fill(Vec3::Zero());
  s.torque_limited = mapper_.torque_limit > 0.0;
  // Swing accelerations and torque limits hard; where they cannot hold together with the
  // contacts and friction, the swing task weighted; then no torque limits for the tick.
  QpSolution sol = solveDenseQp(buildQp(d, true, true));
  if (!sol.ok()) {
    s.swing_hard = false;
    sol = solveDenseQp(buildQp(d, true, false));
  }
  if (!sol.ok() && mapper_.torque_limit > 0.0) {
    s.torque_limited = false;
    sol = solveDenseQp(buildQp(d, false, false));
  }
  s.status = sol.status;
  s.iterations = sol.iterations;
  if (!sol.ok()) return s;
  const Data& data = *d.data;
  s.udot = sol.x.head<18>();
  s.tau = data.M.bottomRows<12>() * s.udot + data.h.tail<12>();
  int c = 18;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!d.stance[leg]) continue;
    s.F[leg] = sol.x.segment<3>(c);
    s.tau -= data.J_c.block<3, 12>(3 * leg, 6).transpose() * s.F[leg];
    c += 3;
  }
  return s;
}

void WholeBodyController::calcTorques(const DistributionInput& d, ControllerOutput& out) {
  const WbcSolution s = solve(d);
  if (s.status != QpStatus::Solved) {
    // Degrade, never stop: the torque mapper's distribution for this tick.
    fallback_.calcTorques(d, out);
    out.mapper_status = s.status;
    return;
  }
  out.tau = s.tau;
  out.F_d = s.F;
  out.F_c = s.F;
  out.mapper_status = QpStatus::Solved;
}

}  // namespace trotlab
