#pragma once
// The locomotion controller's settings: one section per component.
#include "control/distribution/torque_mapper.hpp"
#include "control/distribution/wbc.hpp"
#include "control/gait/gait.hpp"
#include "control/leg_settings.hpp"
#include "control/trunk/mpc.hpp"
#include "control/trunk/pd_trunk_controller.hpp"
#include "models/kinematics.hpp"

namespace trotlab {

struct ControllerSettings {
  GaitSettings gait;
  TrunkPdSettings trunk;
  TorqueMapperSettings mapper;
  LegGainSettings legs;
  IkSettings ik;
  MpcSettings mpc;
  WbcSettings wbc;
  /// [Hz] control ticks per second (the MPC rate divides it); auto: scaled with the robot
  double task_rate = kAuto;
};

}  // namespace trotlab
