#pragma once
// Terrain awareness of the controller: the vision-based foothold adaptation (4.3) and the
// terrain-aware contact sequence (5.3) on a known map.
#include <memory>

#include "control/foothold_evaluation.hpp"
#include "control/locomotion_controller.hpp"

namespace trotlab {

/// Gives the controller the map and a foothold adjuster that evaluates the 15 x 15
/// heightmap around each predicted foothold (4.2.2, exact evaluation instead of the thesis'
/// CNN) and returns the optimal feasible foothold (the nominal one if none is feasible).
/// The hip is placed where the nominal stance puts it over the foothold; the lift-off
/// point is the foot's last stance position when known.
void setupTerrainAwareness(LocomotionController& controller, std::shared_ptr<const Model> model,
                           std::shared_ptr<const Terrain> terrain,
                           const FootholdEvaluationSettings& settings = {});

}  // namespace trotlab
