#pragma once
// The size of a robot in the two numbers dynamic similarity needs: its mass and its leg length.
#include "models/model.hpp"

namespace trotlab {

struct RobotScale {
  double mass = 0.0;        ///< total mass m [kg]
  double leg_length = 0.0;  ///< L: HFE to KFE plus KFE to foot centre, mean over the legs [m]
  double weight() const { return mass * kGravity; }  ///< m g [N]
};

/// The robot's mass and leg length, from the model alone.
RobotScale calcRobotScale(const Model& model);

}  // namespace trotlab
