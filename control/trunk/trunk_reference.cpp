#include "control/trunk/trunk_reference.hpp"

#include <cmath>

#include "control/trunk/workspace.hpp"

namespace trotlab {

void TrunkReference::reset(const Vec3& p_WC, double yaw, double ground) {
  r_ref_ = p_WC;
  r_ref_.z() = ground + com_height_;
  z_ref_ = r_ref_.z();
  yaw_ref_ = yaw;
}

void TrunkReference::advance(double dt, const Vec3& v_d_W, double yaw_rate, double ground,
                             double lo, double hi, const Vec3& p_WC) {
  r_ref_.head<2>() += dt * v_d_W.head<2>();
  // The trunk follows the ground under the feet through a first-order lag (the ground
  // reference steps when a foothold target moves onto or off an obstacle).
  const double z_target = clampToBounds(ground + com_height_, lo, hi);
  z_ref_ += (lag_ > 0.0 ? 1.0 - std::exp(-dt / lag_) : 1.0) * (z_target - z_ref_);
  r_ref_.z() = z_ref_;
  const Vec2 lag = r_ref_.head<2>() - p_WC.head<2>();
  if (lag.norm() > leash_) r_ref_.head<2>() = p_WC.head<2>() + lag.normalized() * leash_;
  yaw_ref_ += dt * yaw_rate;
}

}  // namespace trotlab
