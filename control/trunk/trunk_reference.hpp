#pragma once
// The trunk's height and attitude reference for the PD trunk controller: the CoM reference
// moves with the commanded velocity (kept close to the CoM), the yaw with the commanded yaw
// rate, and the height follows the ground under the feet through a first-order lag, within
// the heights that keep every foot in reach (control/trunk/workspace.hpp).
#include "core/types.hpp"

namespace trotlab {

class TrunkReference {
 public:
  /// max_position_error [m]: the xy leash; height_time_constant [s]: the lag (0 = none);
  /// com_height [m]: the nominal CoM height above the ground.
  TrunkReference(double max_position_error, double height_time_constant, double com_height)
      : leash_(max_position_error), lag_(height_time_constant), com_height_(com_height) {}
  /// At the CoM p_WC (height: the nominal one above `ground`), heading `yaw`.
  void reset(const Vec3& p_WC, double yaw, double ground);
  /// Advances by dt along the World velocity v_d_W and yaw rate, the height towards
  /// ground + com_height clamped to [lo, hi]; the xy stays within the leash of p_WC.
  void advance(double dt, const Vec3& v_d_W, double yaw_rate, double ground, double lo,
               double hi, const Vec3& p_WC);
  const Vec3& getPosition() const { return r_ref_; }  ///< CoM reference, World [m]
  double getYaw() const { return yaw_ref_; }          ///< [rad]

 private:
  double leash_, lag_, com_height_;
  Vec3 r_ref_ = Vec3::Zero();
  double yaw_ref_ = 0.0;
  double z_ref_ = 0.0;
};

}  // namespace trotlab
