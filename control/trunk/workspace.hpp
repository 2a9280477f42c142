#pragma once
// Leg workspace queries for the height reference: on uneven footholds (a foot on a beam, the
// others on the ground) the trunk must stand where every foot stays reachable.
#include <array>

#include "core/types.hpp"
#include "models/kinematics.hpp"
#include "models/model.hpp"

namespace trotlab {

/// A vertical load a stance foot must carry: the ground pushes it up by f_z, and the joint
/// torques J^T (0, 0, f_z) must stay within tau_max (per joint, absolute).
struct FootLoad {
  double f_z = 0.0;              ///< [N]
  Vec3 tau_max = Vec3::Zero();   ///< [N m]
};

/// How far a leg's foot can move up (x) and down (y) from p_BF_nominal (trunk frame) and stay
/// reachable within the joint limits at every fore-aft offset -stride/2, 0, +stride/2, and,
/// with `load`, carry it there within the torques (a flexed knee needs more torque for
/// the same force). Zero if the nominal travel itself fails. Bisection to 0.1 mm, at most
/// 1 m (the load is checked on the same grid; the feasible set is taken as an interval).
Vec2 calcVerticalReach(const LegKinematics& kin, const Vec3& p_BF_nominal, const Vec3& q_nominal,
                       double stride, const IkSettings& ik = {}, const FootLoad* load = nullptr);

/// calcVerticalReach of leg `leg` of `model` from its nominal pose, memoised per model
/// instance and arguments (a pure function of them, so every controller set up on the same
/// model in a process, on any thread, gets the same value and pays the IK once). The key
/// is every argument (IkSettings' and FootLoad's fields: a new field must join it); entries
/// are a few bytes per model and argument set and are kept for the process.
Vec2 findVerticalReach(const Model& model, int leg, double stride, const IkSettings& ik = {},
                       const FootLoad* load = nullptr);

/// The CoM heights [lo, hi] that keep every foot reachable: foot contact heights z_feet and
/// per leg the CoM height above the foot allowed (x = least, y = most).
void findHeightBounds(const std::array<double, kNumLegs>& z_feet,
                      const std::array<Vec2, kNumLegs>& com_above_foot, double& lo, double& hi);

/// z clamped into [lo, hi]; the middle if the bounds cross (no height reaches every foot).
double clampToBounds(double z, double lo, double hi);

}  // namespace trotlab
