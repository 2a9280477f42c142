// setState: forward kinematics of the floating base and the four 3-link legs, every
// body's frame, CoM and velocities in World, from the description alone. The Simbody state
// is written as well, for the Simbody-backed queries, which realise it when they need it.
#include <cmath>

#include "core/error.hpp"
#include "models/model.hpp"
#include "models/multibody.hpp"

namespace trotlab {

namespace {

/// CoM, its velocity and the inertia in World of a body whose frame and motion are set.
void setMassProperties(const MassProps& mp, BodyState& b) {
  b.mass = mp.mass;
  const Vec3 r = b.R_WL * mp.com;
  b.p_WLcm = b.p_WL + r;
  b.v_WLcm = b.v_WL + b.w_WL.cross(r);
  b.I_Lcm_W = b.R_WL * mp.inertia_com * b.R_WL.transpose();
}

}  // namespace

void setState(const Model& model, Data& data, const RobotState& x) {
  require(x.p_WB.allFinite() && x.q.allFinite() && x.u.allFinite() &&
              x.quat_WB.coeffs().allFinite(),
          "state has a non-finite value");
  const double n = x.quat_WB.norm();
  if (!(std::abs(n - 1.0) <= 1e-6)) {
    throw InputError("base quaternion has norm " + fmt(n) + " (must be unit within 1e-6)");
  }
  setSimbodyState(x, data.impl->state);
  data.x = x;
  const RobotDescription& desc = model.description();
  // The trunk: u = [w_WB; v_WBo] in World axes (the Free mobilizer's speeds).
  BodyState& trunk = data.bodies[0];
  trunk.R_WL = x.quat_WB.normalized().toRotationMatrix();
  trunk.p_WL = x.p_WB;
  trunk.w_WL = x.u.head<3>();
  trunk.v_WL = x.u.segment<3>(3);
  trunk.axis_W.setZero();
  setMassProperties(desc.trunk, trunk);
  // Each link L of joint k with parent P (origin o_L fixed in P, axis a fixed in P and L):
  //   R_WL = R_WP R_PJ Rot(a, q),  o_L = o_P + R_WP p_PJ,
  //   w_L = w_P + a_W qd,  v_oL = v_oP + w_P x (o_L - o_P).
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegKinematics& kin = model.legKinematics(leg);
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const BodyState& P = k == 0 ? trunk : data.bodies[linkIndex(leg, k - 1)];
      BodyState& L = data.bodies[linkIndex(leg, k)];
      const int j = kJointsPerLeg * leg + k;
      L.p_WL = P.p_WL + P.R_WL * kin.getJointOrigin(k);
      L.axis_W = P.R_WL * kin.getJointAxisInParent(k);
      L.R_WL = P.R_WL * kin.calcJointRotation(k, x.q[j]);
      L.w_WL = P.w_WL + x.u[kNumBaseDofs + j] * L.axis_W;
      L.v_WL = P.v_WL + P.w_WL.cross(L.p_WL - P.p_WL);
      setMassProperties(desc.legs[leg].bodies[k], L);
    }
  }
  double m = 0.0;
  Vec3 mc = Vec3::Zero(), mv = Vec3::Zero();
  for (const BodyState& b : data.bodies) {
    m += b.mass;
    mc += b.mass * b.p_WLcm;
    mv += b.mass * b.v_WLcm;
  }
  data.p_WC = mc / m;
  data.v_WC = mv / m;
  data.p_WB = x.p_WB;
}

}  // namespace trotlab
