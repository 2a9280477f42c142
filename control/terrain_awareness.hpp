#pragma once
// Terrain awareness of the controller: the vision-based foothold adaptation (4.3) and the
// terrain-aware contact sequence (5.3) on a known map.
#include <memory>

#include "control/locomotion_controller.hpp"

namespace trotlab {

/// Gives the controller the map and a foothold adjuster that evaluates the heightmap around
/// each predicted foothold (4.2.2) and returns the optimal feasible one.
void setupTerrainAwareness(LocomotionController& controller, std::shared_ptr<const Model> model,
                           std::shared_ptr<const Terrain> terrain);

}  // namespace trotlab
