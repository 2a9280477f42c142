#pragma once
// Foot references in the horizontal frame H (origin at the trunk origin, yaw of the trunk,
// xy plane level; thesis 3.4.1) and their joint-space counterparts through IK.
//
// Stance: the foot stays put in World, so in H it moves at -v from +l_s/2 to -l_s/2 about
// its nominal position, with l_s = v T_st the step length (2.1).
// Swing (thesis 3.4.1, 4.3.1): a half ellipse in H with major axis l_s and height h_s,
//   p_xy = p_nom - cos(pi sigma) l_s/2 - v T_sw (s - sigma),   z = z_nom + h_s sin(pi sigma),
// where s = t_sw / T_sw and sigma(s) = 10s^3 - 15s^4 + 6s^5 is a quintic time law
// (sigma' = sigma'' = 0 at both ends). The term -v T_sw (s - sigma) vanishes at both ends;
// it makes the foot's World velocity zero at lift-off and touchdown. At constant v the
// reference is then C2 across phase changes in H: position, velocity and acceleration are
// continuous, so q_d, qd_d and qdd_d have no steps; only the jerk steps (by 60 pi h_s / T_sw^3
// vertically at lift-off/touchdown).
#include <array>
#include <string>

#include "control/gait/gait.hpp"
#include "models/kinematics.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

struct FootReference {
  Vec3 p = Vec3::Zero();  ///< [m] foot centre in H
  Vec3 v = Vec3::Zero();  ///< [m/s] its velocity relative to H
  Vec3 a = Vec3::Zero();  ///< [m/s^2]
  LegPhase phase;
};

/// The reference of one leg at time t. p_nom_H: nominal foothold (foot centre) in H;
/// v_H: commanded trunk velocity in H (z ignored).
FootReference calcFootReference(const GaitSchedule& gait, double step_height, int leg, double t,
                                const Vec3& p_nom_H, const Vec3& v_H);

/// Moves a nominal foot reference onto an adjusted foothold (4.3.4): in stance by `to`; in
/// swing horizontally by (1 - sigma(s)) from + sigma(s) to (sigma the quintic time law), and
/// vertically by the same blend compressed into the first half of the swing when stepping
/// up (the apex then clears the new height by h_s) or into the second half when stepping
/// down. The swing leaves the lift-off point (offset `from`) and lands on the new foothold
/// (offset `to`) with the C2 continuity of the nominal reference. Offsets in H [m].
FootReference offsetFootReference(const FootReference& ref, double swing_duration,
                                  const Vec3& from, const Vec3& to);

/// The swing path in World between two foot-centre points (4.2.2 frontal collision,
/// Appendix A; 4.3.4): the half ellipse with its apex h above the chord from lift-off p_L
/// to touchdown p_T,
///   p(theta) = p_L + (p_T - p_L) (1 - cos theta) / 2 + h sin(theta) z,  theta = pi sigma(s),
/// with s = t_sw / T_sw and sigma the quintic time law. sigma' = sigma'' = 0 at both ends, so
/// the foot leaves and lands at rest in World: C2 joins with the stance phases. The
/// foothold evaluation checks this path (with h = h_s) for frontal and shin collisions, so
/// a foot that tracks it clears what the evaluation said it clears. Returns p, v, a in
/// World (phase left default).
FootReference calcSwingPath(const Vec3& p_L, const Vec3& p_T, double step_height, double s,
                            double swing_duration);

/// The smallest apex height h >= step_height for which calcSwingPath() from p_L to p_T
/// (foot centres, World) keeps the foot sphere (radius r_foot) `clearance` clear of
/// `terrain` along the way (obstacles the swing crosses, also outside the evaluation's
/// 30 cm map). The terrain is sampled every 1 cm along the chord, at the chord point and
/// r_foot + clearance ahead, behind and to both sides; wherever it rises above the chord
/// the foot centre must pass r_foot + clearance above it. Near a foothold (within
/// r_foot + clearance) its own surface does not count: the foot leaves and lands there. At
/// chord fraction f the path lies h 2 sqrt(f (1 - f)) above the chord, which gives h
/// directly. Capped at max_height.
double calcSwingApexHeight(const Terrain& terrain, const Vec3& p_L, const Vec3& p_T,
                           double r_foot, double step_height, double clearance,
                           double max_height);

struct JointReference {
  Vec3 q = Vec3::Zero();    ///< [rad]
  Vec3 qd = Vec3::Zero();   ///< [rad/s]
  Vec3 qdd = Vec3::Zero();  ///< [rad/s^2]
};

/// Desired joint motion for a foot reference given in the trunk frame (level trunk: B = H):
/// q = IK(p), qd = J^-1 v, qdd = J^-1 (a - Jdot qd). Throws InputError naming the leg and
/// target if the target is out of reach or the leg is singular there.
JointReference calcJointReference(const LegKinematics& kin, int leg, const FootReference& ref,
                                  const Vec3& q_seed, const Vec3& q_nominal,
                                  const IkSettings& ik = {});

/// The same without throwing: false if the target is out of reach or the leg singular
/// there; `out` then holds the closest reachable pose (the bounded IK's answer) at rest
/// (qd = qdd = 0) and `why`, if given, the message calcJointReference would throw.
bool tryCalcJointReference(const LegKinematics& kin, int leg, const FootReference& ref,
                           const Vec3& q_seed, const Vec3& q_nominal, const IkSettings& ik,
                           JointReference& out, std::string* why = nullptr);

}  // namespace trotlab
