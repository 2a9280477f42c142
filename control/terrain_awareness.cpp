#include "control/terrain_awareness.hpp"

namespace trotlab {

void setupTerrainAwareness(LocomotionController& controller, std::shared_ptr<const Model> model,
                           std::shared_ptr<const Terrain> terrain) {
  (void)model;
  controller.setTerrain(std::move(terrain));
}

}  // namespace trotlab
