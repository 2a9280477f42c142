#include "models/robot_scale.hpp"

namespace trotlab {

RobotScale calcRobotScale(const Model& model) {
  RobotScale s;
  s.mass = model.getTotalMass();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::array<Vec3, 3> o, a;
    Vec3 p_BF;
    model.legKinematics(leg).calcJointFrames(Vec3::Zero(), o, a, p_BF);
    s.leg_length += 0.25 * ((o[2] - o[1]).norm() + (p_BF - o[2]).norm());
  }
  return s;
}

}  // namespace trotlab
