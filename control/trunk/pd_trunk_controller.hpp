#pragma once
// The PD workspace trunk controller (2.15)-(2.16): CoM position and trunk attitude errors to
// a desired wrench, gains per axis as accelerations.
#include "control/trunk/trunk_controller.hpp"
#include "control/trunk/trunk_reference.hpp"

namespace trotlab {

/// PD workspace control (2.15)-(2.16), gains per axis as accelerations.
struct TrunkPdSettings {
  double kp_xy = 10.0;     ///< [1/s^2]
  double kd_xy = 15.0;     ///< [1/s]
  double kp_z = 400.0;     ///< [1/s^2]
  double kd_z = 40.0;      ///< [1/s]
  double kp_rp = 800.0;    ///< roll/pitch [1/s^2]
  double kd_rp = 80.0;     ///< [1/s]
  double kp_yaw = 100.0;   ///< [1/s^2]
  double kd_yaw = 20.0;    ///< [1/s]
  double max_position_error = 0.1;  ///< [m] the xy reference is kept this close to the CoM
  double height_time_constant = 0.15;  ///< [s] the height reference follows the terrain
                                       ///< under the feet through this first-order lag
  double workspace_stride = 0.20;  ///< [m] the height reference keeps every foot reachable
                                   ///< over this travel under its hip ...
  double workspace_margin = 0.03;  ///< [m] ... and this far inside the reachable heights
  double workspace_load = 0.5;  ///< [-] ... where each foot can push this share of the
                                ///< robot's weight within mapper.torque_limit (0 = off)
  template <class V>
  void visit(V& v) {
    v.field("kp_xy", kp_xy, "1/s^2", Range::closed(0, 1e4), "CoM xy stiffness");
    v.field("kd_xy", kd_xy, "1/s", Range::closed(0, 1e3), "CoM xy damping");
    v.field("kp_z", kp_z, "1/s^2", Range::closed(0, 1e4), "CoM height stiffness");
    v.field("kd_z", kd_z, "1/s", Range::closed(0, 1e3), "CoM height damping");
    v.field("kp_rp", kp_rp, "1/s^2", Range::closed(0, 1e4), "roll/pitch stiffness");
    v.field("kd_rp", kd_rp, "1/s", Range::closed(0, 1e3), "roll/pitch damping");
    v.field("kp_yaw", kp_yaw, "1/s^2", Range::closed(0, 1e4), "yaw stiffness");
    v.field("kd_yaw", kd_yaw, "1/s", Range::closed(0, 1e3), "yaw damping");
    v.field("max_position_error", max_position_error, "m", Range::openLow(0, 10),
            "xy reference leash");
    v.field("height_time_constant", height_time_constant, "s", Range::closed(0, 10),
            "first-order lag of the height reference behind the terrain under the feet");
    v.field("workspace_stride", workspace_stride, "m", Range::closed(0, 1),
            "on uneven footholds the height reference is kept where every foot stays "
            "reachable over this fore-aft travel about its nominal position");
    v.field("workspace_margin", workspace_margin, "m", Range::closed(0, 0.5),
            "distance kept inside those reachable heights");
    v.field("workspace_load", workspace_load, "-", Range::closed(0, 2),
            "reachable also means able to push this share of the robot's weight up within "
            "mapper.torque_limit of the joints' effort limits (a deeply flexed knee on a beam "
            "cannot); 0 = joint limits only");
  }
};

class PdTrunkController final : public TrunkController {
 public:
  /// mass [kg], I_B: centroidal inertia in the trunk frame [kg m^2], com_height [m].
  PdTrunkController(const TrunkPdSettings& settings, double mass, const Mat3& I_B,
                    double com_height);
  void reset(const Vec3& p_WC, double yaw, double ground) { ref_.reset(p_WC, yaw, ground); }
  TrunkCommand calcCommand(const TrunkContext& c) override;
  /// The wrench of (2.15)-(2.16) after advancing the reference by dt; `gravity`: GC.
  Wrench calcWrench(const TrunkContext& c, double dt, bool gravity);

 private:
  TrunkPdSettings s_;
  double mass_;
  Mat3 I_B_;
  TrunkReference ref_;
};

}  // namespace trotlab
