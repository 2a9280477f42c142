#pragma once
// The locomotion controller, structured like the thesis' Fig. 5.1. One update() per control
// tick runs its components in order:
//   gait and foot trajectories (control/gait): the schedule's phases and nominal references;
//   foothold planning (control/footholds): predicted and adjusted touchdowns, swing apexes,
//     the ground under the robot; the stance set; the joint references through IK;
//   touchdown bookkeeping (control/footholds/touchdown_recorder), which only observes;
//   the trunk controller (control/trunk): PD (2.15)-(2.16) or MPC (5.22)-(5.23), a desired
//     wrench; leg inertia compensation (5.26)-(5.27) where the configuration has IC;
//   the wrench distribution (control/distribution): torque mapper and leg control
//     (5.2)-(5.3), or whole-body control (C7, C8); joint torques.
#include <array>
#include <memory>
#include <vector>

#include "control/configuration.hpp"
#include "control/controller_io.hpp"
#include "control/controller_settings.hpp"
#include "control/distribution/wrench_distribution.hpp"
#include "control/footholds/foothold_planner.hpp"
#include "control/footholds/touchdown_recorder.hpp"
#include "control/gait/foot_motion.hpp"
#include "control/gait/gait.hpp"
#include "control/trunk/mpc_trunk_controller.hpp"
#include "control/trunk/pd_trunk_controller.hpp"
#include "models/model.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

/// Why settings `s` cannot run configuration `c` ("" if they can): a setting out of its
/// range, or, for an MPC configuration, an MPC rate that does not divide the task rate.
/// Cheap: what the controller's constructor checks, without building one.
std::string findControllerSettingsError(const ControllerSettings& s, const ControlConfiguration& c);

class LocomotionController {
 public:
  using FootholdAdjuster = trotlab::FootholdAdjuster;

  LocomotionController(std::shared_ptr<const Model> model, ControlConfiguration config,
                       ControllerSettings settings, GaitSequence sequence);
  ~LocomotionController();

  /// Sets the references from the initial state (position, yaw).
  void reset(const RobotState& x0);
  const ControllerOutput& update(const ControllerInput& in);
  /// InputError if `c` cannot run with these settings (an MPC configuration needs an MPC
  /// rate that divides the task rate).
  void checkConfiguration(const ControlConfiguration& c) const {
    if (c.mpc && !mpc_rate_error_.empty()) throw InputError(mpc_rate_error_);
  }
  void setConfiguration(const ControlConfiguration& c) {
    checkConfiguration(c);
    config_ = c;
  }
  const ControlConfiguration& configuration() const { return config_; }
  double getTaskRate() const { return settings_.task_rate; }  ///< [Hz] ticks per second
  const GaitSchedule& gait() const { return gait_; }
  const ControllerSettings& settings() const { return settings_; }
  /// Every MPC solve so far (if log_mpc).
  const std::vector<MpcSolveRecord>& getMpcLog() const { return mpc_trunk_->getLog(); }
  void setLogMpc(bool on) { mpc_trunk_->setLogging(on); }
  /// The MPC (also when the configuration does not run it).
  MpcController* mpc() { return &mpc_trunk_->mpc(); }

  /// The terrain the controller knows (perfect map) and its foothold adjuster
  /// (FootholdPlanner::setTerrain). With a terrain the swing feet follow calcSwingPath() in
  /// World from the lift-off point to the adjusted foothold (the path the foothold
  /// evaluation checks), taken into the trunk frame through the measured trunk pose; stance
  /// feet hold their touchdown point.
  void setTerrain(std::shared_ptr<const Terrain> terrain, FootholdAdjuster adjuster = {});
  const Terrain& terrain() const { return planner_->terrain(); }
  /// Centroidal inertia in the trunk frame at the nominal pose [kg m^2].
  const Mat3& getCentroidalInertia() const { return I_B_; }

 private:
  /// Scheduled stance in contact, or an early touchdown late in the swing. On terrain an
  /// early contact must also be near the target's height: a foot that brushes a front face
  /// below the foothold is still swinging.
  std::array<bool, kNumLegs> findStanceSet(const ControllerInput& in,
                                           const std::array<LegPhase, kNumLegs>& phase) const;

  std::shared_ptr<const Model> model_;
  ControlConfiguration config_;
  ControllerSettings settings_;
  GaitSchedule gait_;
  std::unique_ptr<Data> data_;
  Mat3 I_B_ = Mat3::Identity();
  double com_height_ = 0.0;  ///< nominal CoM height above ground [m]
  std::string mpc_rate_error_;  ///< why the MPC cannot run at these rates ("" = it can)
  std::unique_ptr<FootholdPlanner> planner_;
  std::unique_ptr<FootMotion> foot_motion_;
  TouchdownRecorder touchdowns_;
  std::unique_ptr<PdTrunkController> pd_;
  std::unique_ptr<MpcTrunkController> mpc_trunk_;
  std::unique_ptr<WrenchDistribution> mapper_;  ///< torque mapper + leg control
  std::unique_ptr<WrenchDistribution> wbc_;     ///< whole-body control (C7, C8)
  double last_t_ = 0.0;
  long tick_ = 0;
  ControllerOutput out_;
};

}  // namespace trotlab
