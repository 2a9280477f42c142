#include "control/locomotion_controller.hpp"

#include <cmath>

#include "control/distribution/mapper_distribution.hpp"
#include "control/distribution/wbc.hpp"
#include "control/scaled_defaults.hpp"
#include "control/trunk/workspace.hpp"
#include "core/error.hpp"
#include "models/composite_inertia.hpp"

namespace trotlab {

namespace {
ControllerSettings withScaledDefaults(const Model& model, ControllerSettings s) {
  resolveScaledDefaults(calcRobotScale(model), s);
  return s;
}
}  // namespace

std::string findControllerSettingsError(const ControllerSettings& s, const ControlConfiguration& c) {
  try {
    ControllerSettings t = s;
    checkSettings(t.gait, "gait.");
    checkSettings(t.trunk, "trunk.");
    checkSettings(t.mapper, "mapper.");
    checkSettings(t.legs, "legs.");
    checkSettings(t.ik, "ik.");
    checkSettings(t.mpc, "mpc.");
    checkSettings(t.wbc, "wbc.");
    checkRange("task rate", t.task_rate, "Hz", Range::closed(1.0, 1e4).orAuto());
  } catch (const InputError& e) {
    return e.what();
  }
  if (!isAuto(s.mapper.f_min) && !isAuto(s.mapper.f_max) && !(s.mapper.f_min < s.mapper.f_max)) {
    return "mapper.f_min must be below mapper.f_max";
  }
  try {
    const double df_min = calcSmallestSupportingDutyFactor(findGaitSequence(s.gait.sequence));
    if (s.gait.duty_factor < df_min - 1e-9) {
      return "gait.duty_factor = " + fmt(s.gait.duty_factor) + " cannot support the " +
             s.gait.sequence + ": two of its swing groups would be in the air at once (too few "
             "feet on the ground); allowed: gait.duty_factor >= " + fmt(df_min) +
             " for the " + s.gait.sequence;
    }
  } catch (const InputError& e) {
    return e.what();
  }
  if (!c.mpc) return "";
  const double ratio = s.task_rate / s.mpc.rate;
  if (s.mpc.rate > s.task_rate + 1e-9) {
    return "mpc.rate = " + fmt(s.mpc.rate) + " Hz is above the task rate " + fmt(s.task_rate) +
           " Hz";
  }
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    return "mpc.rate = " + fmt(s.mpc.rate) + " Hz does not divide the task rate " +
           fmt(s.task_rate) + " Hz";
  }
  return "";
}

LocomotionController::LocomotionController(std::shared_ptr<const Model> model,
                                           ControlConfiguration config,
                                           ControllerSettings settings, GaitSequence sequence)
    : model_(std::move(model)),
      config_(std::move(config)),
      settings_(withScaledDefaults(*model_, std::move(settings))),
      gait_(std::move(sequence), settings_.gait.step_frequency, settings_.gait.duty_factor),
      data_(std::make_unique<Data>(*model_)) {
  const std::string error = findControllerSettingsError(settings_, ControlConfiguration{});
  if (!error.empty()) throw InputError(error);
  // The MPC rate matters only to configurations that run the MPC (checkConfiguration).
  ControlConfiguration with_mpc;
  with_mpc.mpc = true;
  mpc_rate_error_ = findControllerSettingsError(settings_, with_mpc);
  checkConfiguration(config_);
  // Centroidal inertia and CoM height at the nominal standing pose (level trunk).
  RobotState x;
  x.p_WB.z() = model_->getNominalTrunkHeight();
  x.q = model_->getNominalJointAngles();
  setState(*model_, *data_, x);
  com_height_ = data_->p_WC.z();
  I_B_ = calcCompositeInertia(*model_, *data_).I_C_W;
  const Vec12 effort = model_->getJointEffortLimits();
  std::array<Vec2, kNumLegs> com_above_foot;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    auto reachOf = [&](const FootLoad* load) {
      return findVerticalReach(*model_, leg, settings_.trunk.workspace_stride, settings_.ik, load);
    };
    const Vec2 reach = reachOf(nullptr);
    // A foot on a beam flexes its knee: no higher than where it can still push its share of
    // the weight within the torque limits (if not even at the nominal pose: no higher).
    double up = reach.x();
    FootLoad load;
    load.f_z = settings_.trunk.workspace_load * model_->getTotalMass() * kGravity;
    load.tau_max = settings_.mapper.torque_limit * effort.segment<3>(3 * leg);
    if (load.f_z > 0.0 && (load.tau_max.array() > 0.0).all()) up = std::min(up, reachOf(&load).x());
    // Foot up by `up` = CoM that much lower above it; margins inside both ends.
    const double m = std::min(settings_.trunk.workspace_margin, 0.5 * (up + reach.y()));
    com_above_foot[leg] = Vec2(com_height_ - up + m, com_height_ + reach.y() - m);
  }
  const ControllerSettings& s = settings_;
  planner_ = std::make_unique<FootholdPlanner>(model_, s.legs, s.gait.step_height, com_height_,
                                               com_above_foot);
  foot_motion_ = std::make_unique<FootMotion>(model_, s.ik, s.legs.probe_speed, s.legs.probe_depth);
  pd_ = std::make_unique<PdTrunkController>(s.trunk, model_->getTotalMass(), I_B_, com_height_);
  // One friction pyramid and one pair of normal-force bounds for the mapper and the MPC.
  MpcSettings mpc = s.mpc;
  mpc.friction = s.mapper.friction;
  mpc.f_min = s.mapper.f_min;
  mpc.f_max = s.mapper.f_max;
  auto mpc_controller = std::make_unique<MpcController>(
      model_->getTotalMass(), I_B_, com_height_, model_->getNominalFootPositions(), gait_, mpc,
      findMpcFormulation(mpc.formulation));
  mpc_controller->setHeightBounds(com_above_foot);
  mpc_trunk_ = std::make_unique<MpcTrunkController>(std::move(mpc_controller), mpc, s.task_rate, *pd_);
  mapper_ = std::make_unique<MapperDistribution>(model_, s.mapper, s.legs);
  wbc_ = std::make_unique<WholeBodyController>(model_, s.mapper, s.legs, s.wbc,
                                               model_->getTotalMass(), I_B_);
  reset(x);
}

LocomotionController::~LocomotionController() = default;

void LocomotionController::reset(const RobotState& x0) {
  setState(*model_, *data_, x0);
  calcFootKinematics(*model_, *data_);
  last_t_ = -1.0;
  tick_ = 0;
  planner_->reset(*data_);
  pd_->reset(data_->p_WC, calcYaw(x0.quat_WB.toRotationMatrix()), planner_->getGround());
  mpc_trunk_->reset();
  foot_motion_->reset(*data_);
  touchdowns_.reset();
}

void LocomotionController::setTerrain(std::shared_ptr<const Terrain> terrain,
                                      FootholdAdjuster adjuster) {
  planner_->setTerrain(std::move(terrain), std::move(adjuster));
  const FootholdPlanner* planner = planner_.get();
  mpc_trunk_->mpc().setFootholdFunction(
      [planner](int leg, const Vec3& p) { return planner->findFoothold(leg, p, false); });
}

std::array<bool, kNumLegs> LocomotionController::findStanceSet(
    const ControllerInput& in, const std::array<LegPhase, kNumLegs>& phase) const {
  std::array<bool, kNumLegs> stance{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double r_foot = model_->description().legs[leg].foot_radius;
    bool early = phase[leg].swing && phase[leg].progress >= settings_.legs.touchdown_progress;
    if (early && planner_->isWorldSwing()) {
      early = data_->p_WF[leg].z() - r_foot >=
              planner_->getPlans()[leg].target_W.z() - settings_.legs.touchdown_height_tolerance;
    }
    stance[leg] = in.contact[leg] && (!phase[leg].swing || early);
  }
  return stance;
}

const ControllerOutput& LocomotionController::update(const ControllerInput& in) {
  const Model& model = *model_;
  Data& data = *data_;
  out_.touchdowns.clear();
  const double dt = last_t_ < 0.0 ? 0.004 : std::max(0.0, in.t - last_t_);
  last_t_ = in.t;
  setState(model, data, in.x);
  calcDynamics(model, data);
  const Mat3 R_WB = in.x.quat_WB.normalized().toRotationMatrix();
  const Mat3 R_WH = calcYawRotation(calcYaw(R_WB));
  const Mat3 R_HB = R_WH.transpose() * R_WB;
  const Vec3 v_cmd_H = in.walking ? Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0)
                                  : Vec3::Zero();

  // --- Gait, footholds, stance set, joint references.
  const std::array<FootReference, kNumLegs> nominal = calcNominalFootReferences(
      model, gait_, settings_.gait.step_height, in.walking, in.gait_time, v_cmd_H);
  std::array<LegPhase, kNumLegs> phase;
  for (int leg = 0; leg < kNumLegs; ++leg) phase[leg] = nominal[leg].phase;
  planner_->update(in, gait_, phase, R_WH, out_.stance, data);
  out_.stance = findStanceSet(in, phase);
  const std::array<FootPlan, kNumLegs>& plans = planner_->getPlans();
  foot_motion_->calcJointReferences(in, gait_, nominal, plans, out_.stance,
                                    planner_->isWorldSwing(), R_WB, R_HB, data, out_);
  out_.p_WF = data.p_WF;
  std::array<Vec3, kNumLegs> p_contact, normals, targets;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p_contact[leg] = data.p_WF[leg] - model.description().legs[leg].foot_radius * Vec3::UnitZ();
    normals[leg] = Vec3::UnitZ();
    targets[leg] = plans[leg].target_W;
  }
  touchdowns_.record(in, phase, out_.stance, targets, p_contact, out_);

  // --- Trunk controller: the PD controller (2.15)-(2.16) or the MPC (5.22)-(5.23).
  TrunkContext tc;
  tc.in = &in;
  tc.data = &data;
  tc.R_WB = R_WB;
  tc.R_WH = R_WH;
  tc.dt = dt;
  tc.tick = tick_;
  tc.stance = out_.stance;
  tc.p_contact = p_contact;
  tc.next_foothold = targets;
  tc.ground = planner_->getGround();
  tc.height_lo = planner_->getHeightLow();
  tc.height_hi = planner_->getHeightHigh();
  tc.gravity_compensation = config_.gc;
  TrunkCommand cmd;
  if (config_.mpc) cmd = mpc_trunk_->calcCommand(tc);
  else if (config_.qp) cmd = pd_->calcCommand(tc);
  ++tick_;
  out_.w_d = cmd.w_d;
  out_.trunk_source = cmd.source;
  out_.mpc_solved = cmd.mpc_solved;
  out_.w_mpc = mpc_trunk_->getHeldWrench();
  // Leg inertia compensation (5.26)-(5.27): (5.26) w_l = M_ua qdd_d added to the wrench.
  out_.w_l = Wrench{};
  if (config_.ic) {
    out_.w_l = calcLegInertiaWrench(model, data, out_.qdd_d);
    out_.w_d.force += out_.w_l.force;
    out_.w_d.moment += out_.w_l.moment;
  }

  // --- Wrench distribution: joint torques.
  DistributionInput di;
  di.in = &in;
  di.data = &data;
  di.w_d = out_.w_d;
  di.stance = out_.stance;
  di.p_contact = p_contact;
  di.normals = normals;
  di.q_d = out_.q_d;
  di.qd_d = out_.qd_d;
  di.qdd_d = out_.qdd_d;
  di.leg_impedance = config_.li;
  (config_.wbc ? wbc_ : mapper_)->calcTorques(di, out_);
  return out_;
}

}  // namespace trotlab
