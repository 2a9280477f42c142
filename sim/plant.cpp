#include "sim/plant.hpp"

#include "sim/simbody_plant.hpp"
#include "sim/srb_plant.hpp"

namespace trotlab {

Plant::~Plant() = default;

std::unique_ptr<Plant> makePlant(std::shared_ptr<const Model> model,
                                 std::shared_ptr<const Terrain> terrain,
                                 const PlantSettings& settings) {
  PlantSettings checked = settings;
  checkSettings(checked, "plant.");
  if (settings.model == "srb") {
    return std::make_unique<SrbPlant>(std::move(model), std::move(terrain), settings);
  }
  return std::make_unique<SimbodyPlant>(std::move(model), std::move(terrain), settings);
}

}  // namespace trotlab
