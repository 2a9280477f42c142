#include "analysis/disturbance.hpp"

#include <cmath>

#include "control/configuration.hpp"
#include "core/json_writer.hpp"
#include "models/composite_inertia.hpp"

namespace trotlab {

namespace {

enum Quantity { kTrunk, kIc, kLd, kLa, kF, kLi, kNet, kEMap, kEIc, kEPlant, kResidual, kCount };

Vec6 stack(const Wrench& w) { return w.stacked(); }

// The wrench of forces F_i at the points p_i about c.
Vec6 wrenchOf(const std::array<Vec3, kNumLegs>& F, const std::array<Vec3, kNumLegs>& p,
              const Vec3& c) {
  Vec6 w = Vec6::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    w.head<3>() += F[leg];
    w.tail<3>() += (p[leg] - c).cross(F[leg]);
  }
  return w;
}

}  // namespace

const std::vector<std::string>& disturbanceQuantities() {
  static const std::vector<std::string> q{"w_trunk", "w_ic", "w_l_d", "w_l_a", "w_F", "w_li",
                                          "w_net", "e_map", "e_ic", "e_plant", "residual"};
  return q;
}

double TrunkDisturbance::rmsForce(int i) const { return rms[i].head<3>().norm(); }
double TrunkDisturbance::rmsMoment(int i) const { return rms[i].tail<3>().norm(); }

std::vector<Vec6> calcTrunkDisturbanceAt(const Model& model, Data& data, const Mat3& I_B,
                                         const RolloutSample& s, const RolloutSample& next) {
  const double m = model.getTotalMass();
  const double dt = next.t - s.t;
  setState(model, data, s.x);
  calcMassMatrix(model, data);
  const Vec18 udot = (next.x.u - s.x.u) / dt;  // mean acceleration over the hold
  std::vector<Vec6> w(kCount, Vec6::Zero());
  w[kIc] = stack(s.ctrl.w_l);
  w[kTrunk] = stack(s.ctrl.w_d) - w[kIc];
  w[kLd] = stack(calcLegInertiaWrench(model, data, s.ctrl.qdd_d));  // (5.26)
  w[kLa] = stack(calcLegInertiaWrench(model, data, udot.tail<12>()));
  // Where the distribution's forces act: the contact points for the torque mapper (5.2),
  // the foot centres for the WBC (its forces enter through the foot-centre Jacobian J_c).
  const bool at_centres = !s.configuration.empty() && findConfiguration(s.configuration).wbc;
  std::array<Vec3, kNumLegs> p_c, F_li;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p_c[leg] = s.ctrl.p_WF[leg] -
               (at_centres ? 0.0 : model.description().legs[leg].foot_radius) * Vec3::UnitZ();
    F_li[leg] = s.ctrl.F_c[leg] - s.ctrl.F_d[leg];
  }
  w[kF] = wrenchOf(s.ctrl.F_d, p_c, data.p_WC);
  w[kLi] = wrenchOf(F_li, p_c, data.p_WC);
  const Mat3 R_WB = s.x.quat_WB.normalized().toRotationMatrix();
  const Mat3 I_W = R_WB * I_B * R_WB.transpose();
  const Vec3 om = s.x.u.head<3>(), om_dot = udot.head<3>();
  const Vec3 rr = data.p_WC - s.x.p_WB;
  const Vec3 a_P = udot.segment<3>(3) + om_dot.cross(rr) + om.cross(om.cross(rr));
  // A push acts at the trunk link's CoM.
  const Vec3 p_push = s.x.p_WB + R_WB * model.description().trunk.com;
  w[kNet].head<3>() = m * (a_P + kGravity * Vec3::UnitZ()) - s.push_W;
  w[kNet].tail<3>() = I_W * om_dot + om.cross(I_W * om) - (p_push - data.p_WC).cross(s.push_W);
  w[kEMap] = w[kF] - w[kTrunk] - w[kIc];
  w[kEIc] = w[kIc] - w[kLa];
  w[kEPlant] = w[kNet] - (w[kF] + w[kLi] - w[kLa]);
  w[kResidual] = w[kNet] - w[kTrunk];
  return w;
}

double calcSupportLineMoment(const Vec6& w, const Vec3& p_WC, const Vec3& p_1, const Vec3& p_2) {
  const Vec3 n = (p_2 - p_1).normalized();
  // Moment about p_1: m_1 = m_C + (p_WC - p_1) x f; its component along the line.
  return n.dot(w.tail<3>() + (p_WC - p_1).cross(w.head<3>()));
}

TrunkDisturbance calcTrunkDisturbance(const Model& model, const RolloutResult& r, double from,
                                      double to) {
  TrunkDisturbance d;
  std::vector<Vec6> sum2(kCount, Vec6::Zero());
  std::array<double, 3> line2{0.0, 0.0, 0.0};
  Data data(model);
  // The MPC's single rigid body: total mass, composite inertia at the nominal pose.
  RobotState x0;
  x0.p_WB.z() = model.getNominalTrunkHeight();
  x0.q = model.getNominalJointAngles();
  setState(model, data, x0);
  const Mat3 I_B = calcCompositeInertia(model, data).I_C_W;
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k) {
    const RolloutSample& s = r.samples[k];
    const RolloutSample& next = r.samples[k + 1];
    if (s.t < from - 1e-12 || s.t > to + 1e-12 || !(next.t > s.t)) continue;
    const std::vector<Vec6> w = calcTrunkDisturbanceAt(model, data, I_B, s, next);
    for (int i = 0; i < kCount; ++i) sum2[i] += w[i].cwiseAbs2();
    ++d.ticks;
    std::vector<Vec3> feet;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (s.ctrl.stance[leg]) {
        feet.push_back(s.ctrl.p_WF[leg] - model.description().legs[leg].foot_radius * Vec3::UnitZ());
      }
    }
    if (feet.size() == 2) {
      const double a = calcSupportLineMoment(w[kTrunk], data.p_WC, feet[0], feet[1]);
      const double b = calcSupportLineMoment(w[kIc], data.p_WC, feet[0], feet[1]);
      line2[0] += a * a;
      line2[1] += b * b;
      line2[2] += (a + b) * (a + b);
      ++d.line_ticks;
    }
  }
  if (d.line_ticks > 0) {
    d.rms_line_trunk = std::sqrt(line2[0] / d.line_ticks);
    d.rms_line_ic = std::sqrt(line2[1] / d.line_ticks);
    d.rms_line_total = std::sqrt(line2[2] / d.line_ticks);
  }
  d.rms.assign(kCount, Vec6::Zero());
  if (d.ticks > 0) {
    for (int i = 0; i < kCount; ++i) d.rms[i] = (sum2[i] / static_cast<double>(d.ticks)).cwiseSqrt();
  }
  return d;
}

std::vector<std::string> disturbanceHeaders() {
  static const char* comps[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  std::vector<std::string> h;
  for (const auto& q : disturbanceQuantities()) {
    for (int c = 0; c < 6; ++c) {
      h.push_back("rms_" + q + "_" + comps[c] + (c < 3 ? "[N]" : "[N*m]"));
    }
  }
  for (const char* q : {"w_trunk", "w_ic", "w_trunk_plus_ic"}) {
    h.push_back(std::string("rms_support_line_moment_") + q + "[N*m]");
  }
  return h;
}

std::vector<std::string> disturbanceCells(const TrunkDisturbance& d) {
  std::vector<std::string> cells;
  for (const Vec6& v : d.rms) {
    for (int c = 0; c < 6; ++c) cells.push_back(formatNumber(v[c], 6));
  }
  for (double x : {d.rms_line_trunk, d.rms_line_ic, d.rms_line_total}) {
    cells.push_back(formatNumber(x, 6));
  }
  return cells;
}

}  // namespace trotlab
