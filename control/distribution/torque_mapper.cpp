#include "control/distribution/torque_mapper.hpp"

#include "core/error.hpp"

namespace trotlab {

namespace {
// A tangent basis (t1, t2) of the plane normal to n.
void tangents(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = (a - n.dot(a) * n).normalized();
  t2 = n.cross(t1);
}
}  // namespace

int addContactForceRows(const TorqueMapperSettings& s, const Vec3& normal, int col, int row,
                        Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  const Vec3 nn = normal.normalized();
  Vec3 t1, t2;
  tangents(nn, t1, t2);
  // Friction pyramid: mu F.n -+ F.t >= 0 for both tangents.
  for (const Vec3& t : {t1, t2}) {
    A.block<1, 3>(row, col) = (s.friction * nn - t).transpose();
    b[row++] = 0.0;
    A.block<1, 3>(row, col) = (s.friction * nn + t).transpose();
    b[row++] = 0.0;
  }
  A.block<1, 3>(row, col) = nn.transpose();  // F.n >= F_min
  b[row++] = s.f_min;
  A.block<1, 3>(row, col) = -nn.transpose();  // -F.n >= -F_max
  b[row++] = -s.f_max;
  return row;
}

QpProblem buildTorqueMapperQp(const TorqueMapperSettings& s, const Wrench& w_d,
                              const std::array<Vec3, kNumLegs>& p_WF, const Vec3& p_WC,
                              const std::array<bool, kNumLegs>& stance,
                              const std::array<Vec3, kNumLegs>& normals,
                              const ActuatorLimits* limits) {
  require(!isAuto(s.f_min) && !isAuto(s.f_max),
          "mapper: f_min and f_max must be numbers (auto is resolved for a robot by "
          "resolveScaledDefaults)");
  int n_st = 0;
  for (bool b : stance) n_st += b;
  const int n = 3 * n_st;
  // (5.1) B F = w_d with rows [force; moment about the CoM].
  Eigen::MatrixXd B(6, n);
  int col = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    B.block<3, 3>(0, col) = Mat3::Identity();
    B.block<3, 3>(3, col) = skew(p_WF[leg] - p_WC);
    col += 3;
  }
  Vec6 L;
  L << Vec3::Constant(s.weight_force), Vec3::Constant(s.weight_moment);
  QpProblem qp;
  qp.H = 2.0 * (B.transpose() * L.asDiagonal() * B +
                s.regularization * Eigen::MatrixXd::Identity(n, n));
  qp.g = -2.0 * B.transpose() * L.asDiagonal() * w_d.stacked();
  qp.A_eq.resize(0, n);
  qp.b_eq.resize(0);
  const int rows_leg = limits ? 12 : 6;
  qp.A_in = Eigen::MatrixXd::Zero(rows_leg * n_st, n);
  qp.b_in = Eigen::VectorXd::Zero(rows_leg * n_st);
  int row = 0;
  col = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    row = addContactForceRows(s, normals[leg], col, row, qp.A_in, qp.b_in);
    if (limits) {
      // -tau_max <= -J^T F + bias <= tau_max, per joint.
      const Mat3 JT = limits->J[leg].transpose();
      const Vec3& b = limits->bias[leg];
      const Vec3& t = limits->tau_max[leg];
      qp.A_in.block<3, 3>(row, col) = JT;  // J^T F >= bias - tau_max
      qp.b_in.segment<3>(row) = b - t;
      row += 3;
      qp.A_in.block<3, 3>(row, col) = -JT;  // -J^T F >= -(bias + tau_max)
      qp.b_in.segment<3>(row) = -(b + t);
      row += 3;
    }
    col += 3;
  }
  return qp;
}

TorqueMapperResult solveTorqueMapper(const TorqueMapperSettings& s, const Wrench& w_d,
                                     const std::array<Vec3, kNumLegs>& p_WF, const Vec3& p_WC,
                                     const std::array<bool, kNumLegs>& stance,
                                     const std::array<Vec3, kNumLegs>& normals,
                                     const ActuatorLimits* limits) {
  TorqueMapperResult r;
  r.F.fill(Vec3::Zero());
  int n_st = 0;
  for (bool b : stance) n_st += b;
  if (n_st == 0) return r;
  const QpProblem qp = buildTorqueMapperQp(s, w_d, p_WF, p_WC, stance, normals, limits);
  const QpSolution sol = solveDenseQp(qp);
  r.status = sol.status;
  if (!sol.ok()) return r;  // caller decides the fallback
  int col = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    r.F[leg] = sol.x.segment<3>(col);
    r.achieved.force += r.F[leg];
    r.achieved.moment += (p_WF[leg] - p_WC).cross(r.F[leg]);
    col += 3;
  }
  return r;
}

}  // namespace trotlab
