#pragma once
// The locomotion controller, structured like the thesis' Fig. 4.10 / 5.1:
//   motion generation (gait scheduler, swing/stance references in the horizontal frame, IK)
//   -> foothold prediction (4.3)
//   -> trunk controller (here the PD trunk controller + torque mapper; the MPC of the next
//      layer replaces only this block)
//   -> leg control (swing joint PD + feed-forward, stance leg impedance, tau = -S J_c^T F).
// One update() per control tick (250 Hz).
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "control/configuration.hpp"
#include "control/gait.hpp"
#include "control/mpc.hpp"
#include "control/swing.hpp"
#include "control/torque_mapper.hpp"
#include "models/model.hpp"
#include "terrain/terrain.hpp"

#include <functional>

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

/// Joint-space gains of the legs. Swing: tau = M_leg (qdd_d + w^2 e + 2 zeta w e_dot) [+ h_a],
/// with M_leg the leg's 3x3 block of M. Stance (LI): tau += kp e + kd e_dot.
struct LegGainSettings {
  // auto: scaled with the robot (control/scaled_defaults.hpp).
  double swing_frequency = kAuto;    ///< swing joint PD natural frequency [rad/s]
  double swing_damping_ratio = 0.8;  ///< [-]
  double stance_kp = kAuto;  ///< stance leg impedance (LI) [N m/rad]
  double stance_kd = kAuto;  ///< [N m s/rad]
  double touchdown_progress = 0.75;  ///< [-] swing share after which contact = touchdown
  double touchdown_height_tolerance = 0.03;  ///< [m] on terrain, an early contact counts as
                                             ///< touchdown only this close below the target
  double swing_clearance = 0.03;  ///< [m] on terrain: foot clearance over obstacles crossed
  double max_step_height = 0.30;  ///< [m] on terrain: cap of the raised swing apex
  double probe_speed = 0.5;   ///< [m/s] on terrain, a foot without contact at the end of its
                              ///< swing reaches down at this speed ...
  double probe_depth = 0.10;  ///< [m] ... this far below the target foothold
  double capture_gain = 1.0;  ///< [-] footstep velocity feedback: the (4.3) prediction is
                              ///< moved by capture_gain sqrt(dz/g) (v - v_cmd)
  template <class V>
  void visit(V& v) {
    v.field("swing_frequency", swing_frequency, "rad/s", Range::closed(0, 200).orAuto(),
            "swing PD natural frequency (gains = M_leg w^2, 2 zeta w M_leg); "
            "auto: scaled with the robot (robot check prints the value and its law)");
    v.field("swing_damping_ratio", swing_damping_ratio, "-", Range::closed(0, 5),
            "swing PD damping ratio");
    v.field("stance_kp", stance_kp, "N*m/rad", Range::closed(0, 1e5).orAuto(),
            "LI stiffness; auto: scaled with the robot (robot check prints the value and its law)");
    v.field("stance_kd", stance_kd, "N*m*s/rad", Range::closed(0, 1e4).orAuto(),
            "LI damping; auto: scaled with the robot (robot check prints the value and its law)");
    v.field("touchdown_progress", touchdown_progress, "-", Range::closed(0, 1),
            "early touchdown accepted after this swing share");
    v.field("touchdown_height_tolerance", touchdown_height_tolerance, "m", Range::closed(0, 1),
            "on terrain: early contact more than this below the target foothold (a front "
            "face, not the foothold) is not a touchdown");
    v.field("swing_clearance", swing_clearance, "m", Range::closed(0, 0.5),
            "on terrain: the swing apex is raised until the foot clears obstacles on its "
            "path by this much");
    v.field("max_step_height", max_step_height, "m", Range::closed(0, 1),
            "on terrain: the raised apex is capped here");
    v.field("probe_speed", probe_speed, "m/s", Range::closed(0, 10),
            "on terrain: a foot still without contact after its swing reaches down this fast");
    v.field("probe_depth", probe_depth, "m", Range::closed(0, 1),
            "on terrain: how far below the target foothold it reaches");
    v.field("capture_gain", capture_gain, "-", Range::closed(0, 5),
            "footstep velocity feedback: the predicted foothold moves by capture_gain "
            "sqrt(dz/g) (v - v_cmd), the capture-point offset of the linear inverted "
            "pendulum of height dz (0 = the plain (4.3) prediction)");
  }
};

struct ControllerSettings {
  GaitSettings gait;
  TrunkPdSettings trunk;
  TorqueMapperSettings mapper;
  LegGainSettings legs;
  IkSettings ik;
  MpcSettings mpc;
  /// [Hz] control ticks per second (the MPC rate divides it); auto: scaled with the robot
  double task_rate = kAuto;
};

/// One MPC solve, for logs (Fig. 5.4) and statistics.
struct MpcSolveRecord {
  double t = 0.0;
  QpStatus status = QpStatus::Solved;
  int variables = 0, iterations = 0;
  double solve_time = 0.0;  ///< [s] wall clock of build + solve
  double dt = 0.0;          ///< sampling time [s]
  std::vector<MpcState> x_ref, x_pred;
  bool fallback = false;    ///< the controller used a fallback after this solve
};

struct VelocityCommand {
  Vec3 v_H = Vec3::Zero();  ///< [m/s] trunk velocity in the horizontal frame (z ignored)
  double yaw_rate = 0.0;    ///< [rad/s]
  template <class V>
  void visit(V& v) {
    v.field("vf", v_H.x(), "m/s", Range::closed(-3.0, 3.0), "forward velocity V_f,x");
    v.field("vy", v_H.y(), "m/s", Range::closed(-2.0, 2.0), "lateral velocity V_f,y");
    v.field("yaw_rate", yaw_rate, "rad/s", Range::closed(-3.0, 3.0), "yaw rate");
  }
};

struct ControllerInput {
  double t = 0.0;         ///< [s] time
  bool walking = false;   ///< false: stand on all four feet (settling)
  double gait_time = 0.0; ///< [s] time since the gait started
  RobotState x;           ///< measured state (the plant's, perfect estimation)
  std::array<bool, kNumLegs> contact{};  ///< foot contact sensing
  VelocityCommand command;
};

/// A foot's touchdown and how well it was predicted (4.3).
struct TouchdownEvent {
  int leg = 0;
  double t_liftoff = 0.0, t_touchdown = 0.0;
  Vec3 predicted_at_liftoff = Vec3::Zero();
  Vec3 predicted_at_apex = Vec3::Zero();  ///< the foothold the VFA acts on (4.3.4)
  Vec3 actual = Vec3::Zero();
  double error_apex = 0.0;   ///< horizontal |predicted_at_apex - actual| [m]
  double error_mean = 0.0;   ///< mean over the swing of the horizontal error [m]
  double error_liftoff = 0.0;
};

struct ControllerOutput {
  Vec12 tau = Vec12::Zero();             ///< joint torques [N m]
  Wrench w_d;                            ///< total desired wrench (about CoM, World)
  Wrench w_l;                            ///< leg inertia wrench applied (zero without IC)
  std::array<Vec3, kNumLegs> F_d;        ///< desired GRFs [N]
  /// The GRFs that the stance legs' torques command through massless legs [N], World:
  /// -J^T F_c = tau - h_a, i.e. F_d plus the stance impedance's share -J^-T (kp e + kd e_dot)
  /// (what the reduced plant applies; zero for swing legs).
  std::array<Vec3, kNumLegs> F_c{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  std::array<bool, kNumLegs> stance{};   ///< legs given to the torque mapper
  std::array<Vec3, kNumLegs> foothold;   ///< predicted touchdown (swing) or contact point
  std::array<Vec3, kNumLegs> p_WF;       ///< measured foot (sphere) centres, World [m]
  Vec12 q_d = Vec12::Zero(), qd_d = Vec12::Zero(), qdd_d = Vec12::Zero();
  QpStatus mapper_status = QpStatus::Solved;
  std::vector<TouchdownEvent> touchdowns;  ///< touchdowns detected this tick
  Wrench w_mpc;                            ///< MPC wrench in use (5.23)
  bool mpc_solved = false;                 ///< an MPC solve ran this tick
  int trunk_source = 0;  ///< 0 PD, 1 MPC, 2 MPC last solution shifted, 3 PD fallback
};

/// Why settings `s` cannot run configuration `c` ("" if they can): a setting out of its
/// range, or, for an MPC configuration, an MPC rate that does not divide the task rate.
/// Cheap: what the controller's constructor checks, without building one.
std::string findControllerSettingsError(const ControllerSettings& s, const ControlConfiguration& c);

class LocomotionController {
 public:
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
  const std::vector<MpcSolveRecord>& getMpcLog() const { return mpc_log_; }
  void setLogMpc(bool on) { log_mpc_ = on; }
  /// The MPC (null if the configuration has none).
  MpcController* mpc() { return mpc_.get(); }

  /// Foothold adjustment (4.3.3-4.3.4, 5.3): given a leg, its predicted (nominal) foothold
  /// in World, the heading and (if known) the lift-off point of the swing that lands there,
  /// returns the foothold to use (World, on the terrain surface).
  /// The commanded horizontal velocity v_W (World) lets it look at the swings around the
  /// foothold.
  using FootholdAdjuster = std::function<Vec3(int leg, const Vec3& p_nominal_W, double yaw,
                                              const Vec3* p_liftoff_W, const Vec3& v_W)>;
  /// The terrain the controller knows (perfect map). Without an adjuster, footholds keep
  /// their nominal xy and take the terrain height; the trunk height follows the terrain.
  /// With a terrain the swing feet follow calcSwingPath() in World from the lift-off point
  /// to the adjusted foothold (the path the foothold evaluation checks), taken into the
  /// trunk frame through the measured trunk pose; stance feet hold their touchdown point.
  void setTerrain(std::shared_ptr<const Terrain> terrain, FootholdAdjuster adjuster = {});
  const Terrain& terrain() const { return *terrain_; }
  /// Centroidal inertia in the trunk frame at the nominal pose [kg m^2].
  const Mat3& getCentroidalInertia() const { return I_B_; }

 private:
  void predictFootholds(const ControllerInput& in, const std::array<LegPhase, kNumLegs>& phase);
  Wrench calcPdWrench(const ControllerInput& in, double dt, const Mat3& R_WB, const Mat3& R_WH,
                      bool gravity);
  void updateMpc(const ControllerInput& in, const std::array<Vec3, kNumLegs>& p_contact);

  std::shared_ptr<const Model> model_;
  ControlConfiguration config_;
  ControllerSettings settings_;
  GaitSchedule gait_;
  std::unique_ptr<Data> data_;
  Mat3 I_B_ = Mat3::Identity();
  double com_height_ = 0.0;  ///< nominal CoM height above ground [m]
  Vec3 r_ref_ = Vec3::Zero();
  double yaw_ref_ = 0.0;
  double last_t_ = 0.0;
  Vec12 q_ref_prev_ = Vec12::Zero();
  ControllerOutput out_;
  // Foothold prediction per leg over the current swing.
  struct SwingTrack {
    bool in_swing = false;
    double t_liftoff = 0.0;
    Vec3 at_liftoff = Vec3::Zero(), at_apex = Vec3::Zero();
    bool have_apex = false;
    std::vector<Vec3> history;
  };
  std::array<SwingTrack, kNumLegs> track_;
  // Terrain and foothold adaptation (offsets from the nominal references, in H).
  std::shared_ptr<const Terrain> terrain_;
  FootholdAdjuster adjuster_;
  struct Adaptation {
    Vec3 stance = Vec3::Zero();  ///< offset of the current/last stance foothold
    Vec3 from = Vec3::Zero();    ///< offset at lift-off
    Vec3 to = Vec3::Zero();      ///< offset of the adjusted touchdown
    Vec3 target_W = Vec3::Zero();  ///< adjusted touchdown in World
    bool swing = false;
    bool frozen = false;         ///< past the apex: the target no longer changes
    double apex = 0.0;           ///< apex above the chord of the world swing path [m]
  };
  std::array<Adaptation, kNumLegs> adapt_;
  double ground_ = 0.0;  ///< reference ground height under the robot [m]
  double z_ref_ = 0.0;   ///< CoM height reference, lagging ground_ + com_height_ [m]
  bool world_swing_ = false;  ///< terrain set: swing paths in World (calcSwingPath)
  std::array<Vec3, kNumLegs> stance_W_;  ///< foot centre held in stance (world swing) [m]
  std::array<bool, kNumLegs> was_stance_{};
  double yaw_now_ = 0.0;  ///< heading at this tick [rad]
  /// CoM height above each foot's contact point that keeps the foot reachable (trunk
  /// level, nominal fore-aft travel), and the resulting bounds on the CoM height now [m].
  std::array<Vec2, kNumLegs> com_above_foot_;
  double height_lo_ = -1e300, height_hi_ = 1e300;
  Vec3 v_cmd_W_ = Vec3::Zero();  ///< commanded horizontal velocity at this tick, World [m/s]
  std::array<Vec3, kNumLegs> liftoff_W_;  ///< where each foot last stood [m]
  void updateAdaptation(const ControllerInput& in, const std::array<LegPhase, kNumLegs>& phase,
                        const Mat3& R_WH);
  FootReference calcWorldFootReference(const ControllerInput& in, int leg, const LegPhase& phase,
                                       const Mat3& R_WB);
  Vec3 findFoothold(int leg, const Vec3& p_nominal_W, bool current_swing) const;
  // MPC state.
  std::unique_ptr<MpcController> mpc_;
  long tick_ = 0;
  std::string mpc_rate_error_;  ///< why the MPC cannot run at these rates ("" = it can)
  int ticks_per_solve_ = 10;
  bool have_solution_ = false;
  double t_solution_ = 0.0;     ///< [s] time of the state the plan in use was solved from
  double plan_latency_ = 0.0;   ///< [s] latency of the plan in use
  MpcResult last_;
  /// A solved plan waiting for its latency to pass (mpc.latency); no new solve starts
  /// while one is pending, as a solver busy on a robot.
  struct PendingPlan {
    MpcResult result;
    double t_state = 0.0, t_apply = 0.0, latency = 0.0;
  };
  std::optional<PendingPlan> pending_;
  bool measured_latency_ = false;
  double fixed_latency_ = 0.0;  ///< [s]
  bool log_mpc_ = false;
  std::vector<MpcSolveRecord> mpc_log_;
};

}  // namespace trotlab
