#pragma once
// Foothold planning (4.3): each swing's touchdown predicted by (4.3) with the footstep
// velocity feedback, adjusted on the terrain (4.3.3) and frozen after the apex (4.3.4); the
// swing apex raised over what the path crosses; the ground height under the robot and the
// CoM heights that keep every foot in reach. One owner of these rules: the foot motion and
// the MPC's later footholds read them from here.
#include <array>
#include <functional>
#include <memory>

#include "control/controller_io.hpp"
#include "control/gait/foot_motion.hpp"
#include "control/leg_settings.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

/// Foothold adjustment (4.3.3-4.3.4, 5.3): given a leg, its predicted (nominal) foothold
/// in World, the heading and (if known) the lift-off point of the swing that lands there,
/// returns the foothold to use (World, on the terrain surface).
/// The commanded horizontal velocity v_W (World) lets it look at the swings around the
/// foothold.
using FootholdAdjuster = std::function<Vec3(int leg, const Vec3& p_nominal_W, double yaw,
                                            const Vec3* p_liftoff_W, const Vec3& v_W)>;

class FootholdPlanner {
 public:
  /// step_height [m]: the swing apex h_s; com_height [m]: nominal CoM height above the
  /// ground; com_above_foot: per leg the CoM heights above its contact point that keep the
  /// foot reachable (control/trunk/workspace.hpp).
  FootholdPlanner(std::shared_ptr<const Model> model, const LegGainSettings& legs,
                  double step_height, double com_height,
                  const std::array<Vec2, kNumLegs>& com_above_foot);
  /// Every foot planned where it stands (data: the state set, foot kinematics computed).
  void reset(const Data& data);
  /// The terrain the controller knows (perfect map) and its adjuster. Without an adjuster,
  /// footholds keep their nominal xy and take the terrain height. Swing paths are then in
  /// World (isWorldSwing()).
  void setTerrain(std::shared_ptr<const Terrain> terrain, FootholdAdjuster adjuster);
  /// One tick: lift-offs and touchdowns of the schedule, the swinging feet's targets and
  /// apexes, the ground reference and height bounds. stance: the feet that carried the trunk
  /// on the previous tick.
  void update(const ControllerInput& in, const GaitSchedule& gait,
              const std::array<LegPhase, kNumLegs>& phase, const Mat3& R_WH,
              const std::array<bool, kNumLegs>& stance, const Data& data);
  /// The foothold for a nominal touchdown p_nominal_W; current_swing: it ends the leg's
  /// current swing (its lift-off point is known).
  Vec3 findFoothold(int leg, const Vec3& p_nominal_W, bool current_swing) const;
  const std::array<FootPlan, kNumLegs>& getPlans() const { return plans_; }
  double getGround() const { return ground_; }  ///< reference ground height [m]
  double getHeightLow() const { return height_lo_; }   ///< [m]
  double getHeightHigh() const { return height_hi_; }  ///< [m]
  bool isWorldSwing() const { return world_swing_; }
  const Terrain& terrain() const { return *terrain_; }

 private:
  std::shared_ptr<const Model> model_;
  LegGainSettings legs_;
  double step_height_, com_height_;
  std::array<Vec2, kNumLegs> com_above_foot_;
  std::array<FootPlan, kNumLegs> plans_;
  std::shared_ptr<const Terrain> terrain_;
  FootholdAdjuster adjuster_;
  bool world_swing_ = false;
  double ground_ = 0.0;  ///< reference ground height under the robot [m]
  double height_lo_ = -1e300, height_hi_ = 1e300;
  double yaw_now_ = 0.0;  ///< heading at this tick [rad]
  Vec3 v_cmd_W_ = Vec3::Zero();  ///< commanded horizontal velocity at this tick, World [m/s]
};

}  // namespace trotlab
