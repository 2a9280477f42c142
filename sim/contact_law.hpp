#pragma once
// Foot-terrain contact, shared by both plants.
//
// Contact model, per foot sphere (centre c, radius r) against the terrain below it:
//   penetration d = r - n.(c - p_g) (p_g ground point under c, n its normal),
//   normal force  f_n = max(0, k_n d - d_n v_n)   (v_n = n.v, spring-damper, never pulling),
//   tangential    f_t = -k_t (p_t - a) - d_t v_t  with a stiction anchor a set at touchdown
//                 (p_t, v_t: ground point under the centre and the centre's tangential speed);
//   sliding: the anchor follows so that k_t |p_t - a| <= mu f_n, and f_t is capped at mu f_n.
// The force acts at the sphere centre (a freely rolling ball foot), so the contact stores or
// dissipates all the work it does: it creates no energy (drop-test in tests/test_plant.cpp).
// The anchor spring gives true sticking without a small friction regularisation velocity,
// which is what makes fixed steps of 1 ms accurate (regularised Coulomb friction forces
// tiny steps).
//
// A massless foot (the reduced plant) pressing on the ground with a commanded force F gets
// what the same law gives at the static deflection that would carry F (penetration
// n.F / k_n, stiction spring stretched by F_t / k_t, at rest): F itself inside the friction
// cone, nothing if F pulls (n.F <= 0), its tangential part capped at mu n.F outside.
#include "core/settings.hpp"
#include "core/types.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

struct ContactSettings {
  double friction = 0.8;             ///< mu [-]
  double stiffness = 2.0e5;          ///< k_n [N/m]
  double damping = 4.0e2;            ///< d_n [N s/m]
  double tangential_stiffness = 5.0e4;  ///< k_t [N/m]
  double tangential_damping = 2.0e2;    ///< d_t [N s/m]
  template <class V>
  void visit(V& v) {
    v.field("friction", friction, "-", Range::closed(0.0, 3.0), "Coulomb friction mu");
    v.field("stiffness", stiffness, "N/m", Range::closed(1e3, 1e8), "normal stiffness k_n");
    v.field("damping", damping, "N*s/m", Range::closed(0.0, 1e6), "normal damping d_n");
    v.field("tangential_stiffness", tangential_stiffness, "N/m", Range::closed(1e2, 1e8),
            "stiction spring k_t");
    v.field("tangential_damping", tangential_damping, "N*s/m", Range::closed(0.0, 1e6),
            "stiction damping d_t");
  }
};

/// Where a foot sphere touches the terrain.
struct ContactPoint {
  bool hit = false;
  double penetration = 0.0;       ///< [m] along the normal
  Vec3 normal = Vec3::UnitZ();
  Vec3 p_ground = Vec3::Zero();   ///< closest point of the tangent plane to the centre
};

/// Contact of a sphere (centre c, radius r) with the local tangent plane of the terrain,
/// sampled under the centre and at 0.7 r around it (so that edges and steps are found); a
/// sample counts only if its plane's closest point to the centre lies on the actual terrain
/// (within r / 4), which rejects the far extensions of steep cell ramps. The deepest valid
/// sample wins.
ContactPoint findContactPoint(const Terrain& terrain, const Vec3& c, double r);

struct ContactForce {
  Vec3 force_W = Vec3::Zero();  ///< the ground's force on the foot, World [N]
  bool sliding = false;         ///< on the friction cone's boundary
};

/// The spring-damper law above for a sphere in contact (cp.hit) whose centre moves at
/// v_W; `anchor` is the stiction anchor (set by the caller at touchdown, pulled along here
/// while sliding).
ContactForce calcContactForce(const ContactSettings& cs, const ContactPoint& cp, const Vec3& v_W,
                              Vec3& anchor);

/// The same law for a massless foot pressing with the commanded force F_W on ground of
/// normal n (unit): evaluated at the static deflection that would carry F_W.
ContactForce calcCommandedContactForce(const ContactSettings& cs, const Vec3& n, const Vec3& F_W);

}  // namespace trotlab
