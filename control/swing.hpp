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

#include "control/gait.hpp"
#include "models/kinematics.hpp"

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

}  // namespace trotlab
