#pragma once
// Foot trajectories to joint references: each leg's foot reference (the nominal gait's in H
// moved onto its planned foothold, or on terrain the World swing path from the lift-off point
// to it), taken into the trunk frame and through the leg's IK.
#include <array>

#include "control/controller_io.hpp"
#include "control/gait/gait.hpp"
#include "control/gait/swing.hpp"
#include "models/model.hpp"

namespace trotlab {

/// Where one foot goes, as the foothold planner decided.
struct FootPlan {
  Vec3 stance = Vec3::Zero();    ///< offset of the current/last stance foothold (in H) [m]
  Vec3 from = Vec3::Zero();      ///< offset at lift-off [m]
  Vec3 to = Vec3::Zero();        ///< offset of the adjusted touchdown [m]
  Vec3 target_W = Vec3::Zero();  ///< adjusted touchdown (contact point) in World [m]
  Vec3 liftoff_W = Vec3::Zero(); ///< where the foot last stood (contact point), World [m]
  bool swing = false;
  bool frozen = false;  ///< past the apex: the target no longer changes
  double apex = 0.0;    ///< apex above the chord of the World swing path [m]
};

/// The nominal references of every leg at gait time t (standing: the nominal feet).
std::array<FootReference, kNumLegs> calcNominalFootReferences(const Model& model,
                                                              const GaitSchedule& gait,
                                                              double step_height, bool walking,
                                                              double t, const Vec3& v_cmd_H);

class FootMotion {
 public:
  FootMotion(std::shared_ptr<const Model> model, const IkSettings& ik, double probe_speed,
             double probe_depth);
  /// Stance feet held where they are now (data: the state set, foot kinematics computed).
  void reset(const Data& data);
  /// q_d, qd_d, qdd_d of every leg. world_swing: on terrain, swing along calcSwingPath()
  /// in World and hold stance feet where they touched down; otherwise the nominal
  /// references offset onto the plans.
  void calcJointReferences(const ControllerInput& in, const GaitSchedule& gait,
                           const std::array<FootReference, kNumLegs>& nominal,
                           const std::array<FootPlan, kNumLegs>& plans,
                           const std::array<bool, kNumLegs>& stance, bool world_swing,
                           const Mat3& R_WB, const Mat3& R_HB, const Data& data,
                           ControllerOutput& out);

 private:
  FootReference calcWorldFootReference(const ControllerInput& in, int leg, const LegPhase& phase,
                                       const FootPlan& plan, double swing_duration, bool stance,
                                       const Mat3& R_WB, const Vec3& p_WF);
  std::shared_ptr<const Model> model_;
  IkSettings ik_;
  double probe_speed_, probe_depth_;
  Vec12 q_ref_prev_ = Vec12::Zero();
  std::array<Vec3, kNumLegs> stance_W_;  ///< foot centre held in stance (world swing) [m]
  std::array<bool, kNumLegs> was_stance_{};
};

}  // namespace trotlab
