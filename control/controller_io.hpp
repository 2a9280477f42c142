#pragma once
// What the locomotion controller reads each control tick and what it produces; shared by its
// components (control/gait, footholds, trunk, distribution).
#include <array>
#include <vector>

#include "core/settings.hpp"
#include "core/types.hpp"
#include "models/model.hpp"
#include "qp/qp.hpp"

namespace trotlab {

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

}  // namespace trotlab
