#pragma once
// A closed-loop rollout: the controller at its task rate (zero-order hold on the torques)
// driving the plant, with pushes, configuration switches and failure detection.
#include <iosfwd>
#include <string>
#include <vector>

#include "control/locomotion_controller.hpp"
#include "sim/plant.hpp"

namespace trotlab {

/// An external force on the trunk CoM: magnitude [N] along `direction` (trunk axes if
/// body_frame, else World), from `start` for `duration` [s] (times from the rollout start).
struct Push {
  double magnitude = 0.0;
  double start = 0.0;
  double duration = 0.0;
  Vec3 direction = Vec3::UnitX();
  bool body_frame = true;
};

/// Parses "700@2.0+0.1" (body x) or "700@2.0+0.1@world:0,1,0" / "...@body:0,1,0".
Push parsePush(const std::string& text);

struct RolloutSettings {
  double duration = 10.0;      ///< [s] walking time (after settling)
  double settle = 0.5;         ///< [s] standing on four feet before the gait starts
  double ramp = 1.0;           ///< [s] the velocity command ramps up over this time
  double fall_height_ratio = 0.5;  ///< trunk height below this share of nominal: fell
  double max_tilt = 1.0;       ///< [rad] |roll| or |pitch| above this: fell
  VelocityCommand command;
  std::vector<Push> pushes;
  double export_qp_at = -1.0;  ///< [s] export the first MPC QP solved at or after this time
  Vec3 start = Vec3::Zero();   ///< start pose on the terrain: x [m], y [m], yaw [rad]
  bool log_mpc = false;        ///< keep each MPC solve's reference and prediction
  /// Operator steering (terrain crossings): the command gets a sideways velocity
  /// -line_gain e_y and a yaw rate -heading_gain e_yaw that bring the trunk back onto the
  /// line y = start y along World +x (the scenarios' walking direction), each bounded.
  double line_gain = 0.0;      ///< [1/s] 0 = off
  double heading_gain = 0.0;   ///< [1/s] 0 = off
  double max_steer_velocity = 0.2;   ///< [m/s] bound of the added sideways command
  double max_steer_yaw_rate = 0.5;   ///< [rad/s] bound of the added yaw rate
  double finish_x = 0.0;  ///< [m] a run has crossed if its trunk reaches this x (0: none)
  template <class V>
  void visit(V& v) {
    v.field("duration", duration, "s", Range::openLow(0.0, 3600.0), "walking time");
    v.field("settle", settle, "s", Range::closed(0.0, 60.0), "standing time first");
    v.field("ramp", ramp, "s", Range::closed(0.0, 60.0), "velocity command ramp");
    v.field("fall_height_ratio", fall_height_ratio, "-", Range::open(0.0, 1.0),
            "fall threshold on trunk height");
    v.field("max_tilt", max_tilt, "rad", Range::openLow(0.0, 3.2), "fall threshold on tilt");
    v.field("line_gain", line_gain, "1/s", Range::closed(0.0, 20.0),
            "operator steering: sideways command -line_gain * offset from the line y = start "
            "y along +x (0 = off)");
    v.field("heading_gain", heading_gain, "1/s", Range::closed(0.0, 20.0),
            "operator steering: yaw rate command -heading_gain * yaw (0 = off)");
    v.field("max_steer_velocity", max_steer_velocity, "m/s", Range::closed(0.0, 2.0),
            "bound of the steering sideways command");
    v.field("max_steer_yaw_rate", max_steer_yaw_rate, "rad/s", Range::closed(0.0, 3.0),
            "bound of the steering yaw rate");
    v.field("finish_x", finish_x, "m", Range::closed(0, 1e4),
            "finish line: a run has crossed (crossed = 1) if its trunk reaches this World x "
            "without falling; 0: no finish line (crossed = not fallen)");
    v.field("start_x", start.x(), "m", Range::closed(-1e4, 1e4), "start position x on the terrain");
    v.field("start_y", start.y(), "m", Range::closed(-1e4, 1e4), "start position y");
    v.field("start_yaw", start.z(), "rad", Range::closed(-3.2, 3.2), "start heading");
    v.field("export_qp_at", export_qp_at, "s", Range::closed(-1.0, 3600.0),
            "write mpc_qp.json: the MPC QP solved first at or after this time (-1 = none)");
    v.flag("log_mpc", log_mpc, "write mpc.csv: each solve's reference and prediction");
  }
};

/// One control tick.
struct RolloutSample {
  double t = 0.0, gait_time = 0.0;
  RobotState x;
  Vec3 rpy = Vec3::Zero();    ///< roll, pitch, yaw (ZYX) [rad]
  Vec3 v_cmd_H = Vec3::Zero();
  double yaw_rate_cmd = 0.0;  ///< [rad/s] commanded yaw rate (with steering)
  Vec3 v_H = Vec3::Zero();    ///< trunk origin velocity in the horizontal frame
  ControllerOutput ctrl;      ///< touchdowns not kept here
  std::array<FootContact, kNumLegs> contact;
  Vec12 tau_applied = Vec12::Zero();
  Vec3 push_W = Vec3::Zero();
  std::string configuration;
};

/// How a rollout ended: it ran to its end, the trunk fell (height or tilt), or the
/// simulation diverged (non-finite or impossible state, the integrator refused).
enum class RolloutStatus { Ok, Fell, Diverged };
const char* toString(RolloutStatus s);  ///< "ok" | "fell" | "diverged"
std::ostream& operator<<(std::ostream& os, RolloutStatus s);

struct RolloutResult {
  RolloutStatus status = RolloutStatus::Ok;
  std::string reason;
  double end_time = 0.0;      ///< [s] simulated
  double wall_time = 0.0;     ///< [s]
  double plant_time = 0.0;    ///< [s] wall clock spent in the plant (applyControl, advance)
  long torque_clips = 0;      ///< joint torques clipped to effort limits (count)
  long mapper_failures = 0;
  std::vector<RolloutSample> samples;
  std::vector<TouchdownEvent> touchdowns;
  double metrics_start = 0.0;  ///< [s] samples from here on enter the metrics
  std::vector<MpcSolveRecord> mpc_solves;
  std::string qp_export;       ///< JSON of the exported QP (if asked for)
};

/// A configuration switch at time t (the thesis' C1 -> C2 -> ... protocol).
struct ConfigurationSwitch {
  double t = 0.0;
  ControlConfiguration configuration;
};

/// Runs a rollout from the nominal standing pose on the plant's terrain at (0, 0). Pushes
/// outside [0, settle + duration] are InputErrors. `show_progress`: the rollout's own
/// progress on stderr (a batch shows its own instead).
RolloutResult runRollout(Plant& plant, LocomotionController& controller,
                         const RolloutSettings& settings,
                         const std::vector<ConfigurationSwitch>& switches = {},
                         bool show_progress = true);

/// The initial state: nominal pose, feet just touching flat ground at z = 0.
RobotState standingState(const Model& model);

/// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
Vec3 rollPitchYaw(const Mat3& R);

}  // namespace trotlab
