#include "models/robot_scale.hpp"

namespace trotlab {

RobotScale calcRobotScale(const Model& model) {
  RobotScale s;
  s.mass = model.getTotalMass();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegFrames f = model.legKinematics(leg).calcLegFrames(Vec3::Zero());
    s.leg_length += 0.25 * ((f.o_B[2] - f.o_B[1]).norm() + (f.p_BF - f.o_B[2]).norm());
  }
  return s;
}

}  // namespace trotlab
