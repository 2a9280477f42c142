// calcBiasForces: h = C(q, u) u + g(q) by the recursive Newton-Euler algorithm at udot = 0
// on the floating base and the four 3-link legs, from the body motions of setState.
#include "models/model.hpp"

namespace trotlab {

void calcBiasForces(const Model&, Data& data) {
  // Forward: the bodies' accelerations at udot = 0. The trunk: no angular acceleration, its
  // origin unaccelerated (v_WBo is a speed). A link L of joint k under its parent P, with
  // the axis a fixed in P (da/dt = w_P x a):
  //   alpha_L = alpha_P + w_P x a qd,
  //   a_oL = a_oP + alpha_P x (o_L - o_P) + w_P x (w_P x (o_L - o_P)),
  // and a body's CoM c: a_c = a_o + alpha x (c - o) + w x (w x (c - o)).
  // Each body then needs f = m (a_c - g) and, about its CoM, n = I_W alpha + w x I_W w.
  std::array<Vec3, kNumBodies> f, n;
  const Vec3 g(0.0, 0.0, -kGravity);
  auto setWrench = [&](int i, const Vec3& alpha, const Vec3& a_o) {
    const BodyState& b = data.bodies[i];
    const Vec3 r = b.p_WLcm - b.p_WL;
    const Vec3 a_c = a_o + alpha.cross(r) + b.w_WL.cross(b.w_WL.cross(r));
    f[i] = b.mass * (a_c - g);
    n[i] = b.I_Lcm_W * alpha + b.w_WL.cross(b.I_Lcm_W * b.w_WL);
  };
  setWrench(0, Vec3::Zero(), Vec3::Zero());
  const BodyState& trunk = data.bodies[0];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Vec3 alpha = Vec3::Zero(), a_o = Vec3::Zero();
    const BodyState* P = &trunk;
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const int i = linkIndex(leg, k);
      const BodyState& L = data.bodies[i];
      const double qd = data.x.u[kNumBaseDofs + kJointsPerLeg * leg + k];
      const Vec3 d = L.p_WL - P->p_WL;
      a_o += alpha.cross(d) + P->w_WL.cross(P->w_WL.cross(d));
      alpha += P->w_WL.cross(qd * L.axis_W);
      setWrench(i, alpha, a_o);
      P = &L;
    }
  }
  // Backward: h = sum J^T [f; n]. Base rows: the moment about the trunk origin and the
  // force; joint k: a . sum over its subtree of (n + (c - o) x f).
  Vec18& h = data.h;
  const Vec3& p_B = trunk.p_WL;
  h.setZero();
  for (int i = 0; i < kNumBodies; ++i) {
    const BodyState& b = data.bodies[i];
    h.head<3>() += n[i] + (b.p_WLcm - p_B).cross(f[i]);
    h.segment<3>(3) += f[i];
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const BodyState& J = data.bodies[linkIndex(leg, k)];
      Vec3 m_o = Vec3::Zero();
      for (int b = k; b < kJointsPerLeg; ++b) {
        const int i = linkIndex(leg, b);
        m_o += n[i] + (data.bodies[i].p_WLcm - J.p_WL).cross(f[i]);
      }
      h[kNumBaseDofs + kJointsPerLeg * leg + k] = J.axis_W.dot(m_o);
    }
  }
}

}  // namespace trotlab
