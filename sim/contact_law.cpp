#include "sim/contact_law.hpp"

#include <algorithm>
#include <cmath>

namespace trotlab {

ContactPoint findContactPoint(const Terrain& terrain, const Vec3& c, double r) {
  ContactPoint best;
  const double off = 0.7 * r;
  const Vec2 samples[5] = {{0, 0}, {off, 0}, {-off, 0}, {0, off}, {0, -off}};
  for (const Vec2& o : samples) {
    const double xs = c.x() + o.x(), ys = c.y() + o.y();
    const Vec3 P(xs, ys, terrain.findHeight(xs, ys));
    const Vec3 ns = terrain.findNormal(xs, ys);
    const double ds = ns.dot(c - P);
    const double ps = r - ds;
    if (!(ps > best.penetration)) continue;
    const Vec3 q = c - ds * ns;
    if (std::abs(q.z() - terrain.findHeight(q.x(), q.y())) > 0.25 * r) continue;
    best = {true, ps, ns, q};
  }
  return best;
}

ContactForce calcContactForce(const ContactSettings& cs, const ContactPoint& cp, const Vec3& v,
                              Vec3& anchor) {
  const double pen = cp.penetration;
  const Vec3& n = cp.normal;
  const Vec3& p_g = cp.p_ground;
  const double v_n = n.dot(v);
  const double f_n = std::max(0.0, cs.stiffness * pen - cs.damping * v_n);
  const Vec3 v_t = v - v_n * n;
  // Stiction spring from the anchor to the ground point under the sphere centre. While
  // sliding the anchor is pulled along so that the spring alone stays on the friction cone:
  // it never stores more than (mu f_n)^2 / (2 k_t), so sliding only dissipates.
  Vec3 e = p_g - anchor;
  e -= n.dot(e) * n;
  // Coulomb bound from the normal force, but never below the spring's share k_n pen: with
  // a light foot the explicit damping term alternates from step to step (the normal force
  // drops to zero every other step while the foot stays pressed in), and a bound that
  // drops with it would drag the anchor every other step, so a loaded foot would creep.
  const double f_t_max = cs.friction * std::max(f_n, cs.stiffness * pen);
  ContactForce out;
  if (cs.tangential_stiffness * e.norm() > f_t_max) {
    e *= f_t_max / (cs.tangential_stiffness * e.norm());
    anchor = p_g - e;
    out.sliding = true;
  }
  Vec3 f_t = -cs.tangential_stiffness * e - cs.tangential_damping * v_t;
  if (f_t.norm() > f_t_max) {
    f_t *= f_t_max / f_t.norm();
    out.sliding = true;
  }
  out.force_W = f_n * n + f_t;
  return out;
}

ContactForce calcCommandedContactForce(const ContactSettings& cs, const Vec3& n, const Vec3& F) {
  const double f_n = n.dot(F);
  if (!(f_n > 0.0)) return {};  // pulling (or not finite): the foot leaves, no force
  ContactPoint cp;
  cp.hit = true;
  cp.penetration = f_n / cs.stiffness;
  cp.normal = n;
  cp.p_ground = Vec3::Zero();
  Vec3 anchor = (F - f_n * n) / cs.tangential_stiffness;  // e = -F_t / k_t
  return calcContactForce(cs, cp, Vec3::Zero(), anchor);
}

}  // namespace trotlab
