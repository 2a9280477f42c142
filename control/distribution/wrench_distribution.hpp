#pragma once
// The wrench-distribution interface (Fig. 5.1's last blocks): a desired trunk wrench and the
// legs' joint references in, joint torques out. Implemented by the torque mapper with leg
// control (5.2)-(5.3) and by the whole-body controller.
#include <array>

#include "control/controller_io.hpp"

namespace trotlab {

/// What a wrench distribution sees at one control tick.
struct DistributionInput {
  const ControllerInput* in = nullptr;
  const Data* data = nullptr;  ///< the measured state set, dynamics (M, h, J_c) computed
  Wrench w_d;                  ///< desired wrench on the trunk about the CoM, World [N, N m]
  std::array<bool, kNumLegs> stance{};     ///< feet that carry the trunk
  std::array<Vec3, kNumLegs> p_contact;    ///< their contact points, World [m]
  std::array<Vec3, kNumLegs> normals;      ///< terrain normals there
  Vec12 q_d = Vec12::Zero(), qd_d = Vec12::Zero(), qdd_d = Vec12::Zero();  ///< leg references
  bool leg_impedance = false;  ///< LI: stance joints also track q_d through legs.stance_kp/kd
};

/// Fills out.tau, out.F_d, out.F_c and out.mapper_status.
class WrenchDistribution {
 public:
  virtual ~WrenchDistribution() = default;
  virtual void calcTorques(const DistributionInput& d, ControllerOutput& out) = 0;
};

}  // namespace trotlab
