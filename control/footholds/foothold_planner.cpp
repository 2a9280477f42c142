#include "control/footholds/foothold_planner.hpp"

#include <algorithm>
#include <cmath>

#include "control/trunk/workspace.hpp"

namespace trotlab {

FootholdPlanner::FootholdPlanner(std::shared_ptr<const Model> model, const LegGainSettings& legs,
                                 double step_height, double com_height,
                                 const std::array<Vec2, kNumLegs>& com_above_foot)
    : model_(std::move(model)),
      legs_(legs),
      step_height_(step_height),
      com_height_(com_height),
      com_above_foot_(com_above_foot),
      terrain_(std::make_shared<FlatTerrain>(0.0)) {}

void FootholdPlanner::reset(const Data& data) {
  // Footholds: where the feet stand now; the ground reference is their mean height.
  ground_ = 0.0;
  height_lo_ = -1e300;
  height_hi_ = 1e300;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3& p = data.p_WF[leg];
    plans_[leg] = FootPlan{};
    plans_[leg].target_W = Vec3(p.x(), p.y(), terrain_->findHeight(p.x(), p.y()));
    plans_[leg].liftoff_W = plans_[leg].target_W;
    ground_ += 0.25 * plans_[leg].target_W.z();
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    plans_[leg].stance.z() = plans_[leg].target_W.z() - ground_;
    plans_[leg].to = plans_[leg].stance;
  }
}

void FootholdPlanner::setTerrain(std::shared_ptr<const Terrain> terrain,
                                 FootholdAdjuster adjuster) {
  terrain_ = terrain ? std::move(terrain) : std::make_shared<FlatTerrain>(0.0);
  adjuster_ = std::move(adjuster);
  world_swing_ = true;
}

Vec3 FootholdPlanner::findFoothold(int leg, const Vec3& p_nominal_W, bool current_swing) const {
  if (adjuster_) {
    // A later touchdown lifts off from the current one: no known lift-off point then.
    return adjuster_(leg, p_nominal_W, yaw_now_,
                     current_swing ? &plans_[leg].liftoff_W : nullptr, v_cmd_W_);
  }
  return Vec3(p_nominal_W.x(), p_nominal_W.y(),
              terrain_->findHeight(p_nominal_W.x(), p_nominal_W.y()));
}

void FootholdPlanner::update(const ControllerInput& in, const GaitSchedule& gait,
                             const std::array<LegPhase, kNumLegs>& phase, const Mat3& R_WH,
                             const std::array<bool, kNumLegs>& stance, const Data& data) {
  yaw_now_ = calcYaw(R_WH);
  if (!in.walking) return;
  const Model& model = *model_;
  const Vec3 v_cmd_W = R_WH * Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0);
  v_cmd_W_ = v_cmd_W;
  const Vec3 half_step = 0.5 * gait.getStanceDuration() * v_cmd_W;  // l_s / 2
  const Vec3 v_xy(in.x.u[3], in.x.u[4], 0.0);
  // Footstep velocity feedback: the capture-point offset sqrt(dz/g) (v - v_cmd) of the
  // linear inverted pendulum. Plain (4.3) puts the foot under the hip at touchdown whatever
  // the velocity error, and a trot's diagonal support line cannot stop a sideways drift.
  const Vec3 capture = legs_.capture_gain * std::sqrt(com_height_ / kGravity) *
                       (v_xy - v_cmd_W);
  auto contactHeight = [&](int leg) {
    return data.p_WF[leg].z() - model.description().legs[leg].foot_radius;
  };
  double ground = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    FootPlan& a = plans_[leg];
    if (phase[leg].swing && !a.swing) {  // lift-off
      const Vec3& f = data.p_WF[leg];
      a.liftoff_W = Vec3(f.x(), f.y(), contactHeight(leg));
      a.from = a.stance;
      a.frozen = false;
      a.swing = true;
    } else if (!phase[leg].swing && a.swing) {  // touchdown (schedule)
      a.stance = a.to;
      a.swing = false;
    }
    if (a.swing && !a.frozen) {
      // (4.3) nominal touchdown, then the adjusted foothold (4.3.3); offsets in H.
      Vec3 p_hat = in.x.p_WB + R_WH * model.getNominalFootPositions()[leg] + half_step +
                   phase[leg].remaining * v_xy;
      p_hat.z() = 0.0;
      a.target_W = findFoothold(leg, p_hat + capture, true);
      const Vec3 d = R_WH.transpose() * (a.target_W - p_hat);
      a.to = Vec3(d.x(), d.y(), a.to.z());
      if (world_swing_) {
        const Vec3 up = model.description().legs[leg].foot_radius * Vec3::UnitZ();
        a.apex = calcSwingApexHeight(*terrain_, a.liftoff_W + up, a.target_W + up, up.z(),
                                     step_height_, legs_.swing_clearance,
                                     std::max(step_height_, legs_.max_step_height));
      }
      // The correction is collected from lift-off to the apex only (4.3.4).
      if (phase[leg].progress >= 0.5) a.frozen = true;
    }
    ground += 0.25 * (a.swing ? a.target_W.z() : (stance[leg] ? contactHeight(leg) : a.target_W.z()));
  }
  // CoM heights that keep every foot within reach (a foot on a beam needs the trunk higher
  // than the mean ground height says).
  std::array<double, kNumLegs> z_feet;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const FootPlan& a = plans_[leg];
    z_feet[leg] = a.swing || !stance[leg] ? a.target_W.z() : contactHeight(leg);
  }
  findHeightBounds(z_feet, com_above_foot_, height_lo_, height_hi_);
  // Heights relative to the ground reference under the robot.
  const double dg = ground - ground_;
  ground_ = ground;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    FootPlan& a = plans_[leg];
    a.stance.z() -= dg;
    a.from.z() -= dg;
    a.to.z() = a.target_W.z() - ground_;
  }
}

}  // namespace trotlab
