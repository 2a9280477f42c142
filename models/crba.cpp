// calcMassMatrix: the joint-space inertia matrix (2.3) of the floating base and the four
// 3-link legs by the composite-rigid-body algorithm, from the body motions of setState.
// Speeds u = [w_WB; v_WBo; qd] (World axes, the trunk origin B): the base rows of a column are
// the angular momentum about B and the linear momentum that a unit speed gives the bodies it
// moves.
#include "models/model.hpp"

namespace trotlab {

namespace {

/// [r]x^T [r]x = |r|^2 I - r r^T: the parallel-axis term of a unit mass at r.
Mat3 calcParallelAxis(const Vec3& r) {
  return r.squaredNorm() * Mat3::Identity() - r * r.transpose();
}

}  // namespace

void calcMassMatrix(const Model&, Data& data) {
  Mat18& M = data.M;
  M.setZero();
  const Vec3& p_B = data.bodies[0].p_WL;
  // Base block: the whole robot's spatial inertia about B, KE = sum m |v - [r]x w|^2 / 2 +
  // w^T I_W w / 2 with r = c - p_B: M_ww = sum I_W + m [r]x^T [r]x, M_wv = [sum m r]x,
  // M_vv = m I.
  double m = 0.0;
  Vec3 mr = Vec3::Zero();
  Mat3 I_B = Mat3::Zero();
  for (const BodyState& b : data.bodies) {
    const Vec3 r = b.p_WLcm - p_B;
    m += b.mass;
    mr += b.mass * r;
    I_B += b.I_Lcm_W + b.mass * calcParallelAxis(r);
  }
  M.block<3, 3>(0, 0) = I_B;
  const Mat3 S = skew(mr);
  M.block<3, 3>(0, 3) = S;
  M.block<3, 3>(3, 0) = S.transpose();
  M.block<3, 3>(3, 3) = m * Mat3::Identity();
  // Joint k of a leg moves the links k..2 (its subtree S): a unit qd_k gives them the linear
  // momentum p = a x (sum m c - m_S o) and the angular momentum about the joint origin o,
  // h_o = I_S^o a (I_S^o: the subtree's inertia about o). Column k: base rows
  // [h_o + (o - p_B) x p; p], joint rows i <= k of the leg a_i . (h_o + (o - o_i) x p).
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const BodyState& J = data.bodies[linkIndex(leg, k)];
      const Vec3& o = J.p_WL;
      const Vec3& a = J.axis_W;
      double m_S = 0.0;
      Vec3 mc_S = Vec3::Zero();
      Mat3 I_S = Mat3::Zero();
      for (int b = k; b < kJointsPerLeg; ++b) {
        const BodyState& L = data.bodies[linkIndex(leg, b)];
        m_S += L.mass;
        mc_S += L.mass * L.p_WLcm;
        I_S += L.I_Lcm_W + L.mass * calcParallelAxis(L.p_WLcm - o);
      }
      const Vec3 p = a.cross(mc_S - m_S * o);
      const Vec3 h_o = I_S * a;
      const int col = kNumBaseDofs + kJointsPerLeg * leg + k;
      M.block<3, 1>(0, col) = h_o + (o - p_B).cross(p);
      M.block<3, 1>(3, col) = p;
      for (int i = 0; i <= k; ++i) {
        const BodyState& Ji = data.bodies[linkIndex(leg, i)];
        M(col - k + i, col) = Ji.axis_W.dot(h_o + (o - Ji.p_WL).cross(p));
      }
    }
  }
  // The lower triangle from the upper one.
  M.triangularView<Eigen::StrictlyLower>() = M.transpose();
}

}  // namespace trotlab
