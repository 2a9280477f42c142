#pragma once
// The torque mapper with leg control: GRFs of the stance feet from (5.2) (within the
// actuators' limits where it can be), tau = -J_c^T F (5.3) plus the stance leg impedance (LI)
// in stance, a joint PD shaped by the leg's inertia plus the feed-forward in swing, and the
// legs' own h_a in every leg.
#include <memory>

#include "control/distribution/torque_mapper.hpp"
#include "control/distribution/wrench_distribution.hpp"
#include "control/leg_settings.hpp"

namespace trotlab {

class MapperDistribution final : public WrenchDistribution {
 public:
  MapperDistribution(std::shared_ptr<const Model> model, const TorqueMapperSettings& mapper,
                     const LegGainSettings& legs);
  void calcTorques(const DistributionInput& d, ControllerOutput& out) override;

 private:
  std::shared_ptr<const Model> model_;
  TorqueMapperSettings mapper_;
  LegGainSettings legs_;
};

}  // namespace trotlab
