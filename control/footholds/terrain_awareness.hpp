#pragma once
// Terrain awareness of the controller: the vision-based foothold adaptation (4.3) and the
// terrain-aware contact sequence (5.3) on a known map.
#include <memory>

#include "control/footholds/foothold_evaluation.hpp"
#include "control/locomotion_controller.hpp"

namespace trotlab {

/// The adjuster's look at the swings around a candidate foothold. g_k of (4.1) checks the
/// leg's reach at the foothold only; a foot that lands just in front of a tall face can then
/// be unable to lift over it on the next swing (HyQ's front HFE stops at +70 deg: a foot
/// behind its hip cannot rise much). With `reach_samples` > 0 a feasible cell is accepted
/// only if the swing that lands on it (from the known lift-off point) and the next swing
/// from it (one stride ahead, onto the terrain there) stay within the leg's reach at
/// `reach_samples` points each, with the hip moving as the nominal trot moves it and the
/// apex raised over obstacles as the controller raises it. Cells are tried in the
/// evaluation's order; if none passes, the evaluation's optimum is used.
struct SwingReachSettings {
  int reach_samples = 16; ///< [-] points checked per swing; 0 = off (plain evaluation)
  template <class V>
  void visit(V& v) {
    v.field("reach_samples", reach_samples, "-", Range::closed(0, 100),
            "swing points checked for reach around a candidate foothold (0 = off)");
  }
};

/// What the adjuster's evaluations found over a run (4.2.2).
struct FootholdAdjusterStats {
  long evaluations = 0;     ///< heightmap evaluations (one per adjusted foothold)
  long feasible_cells = 0;  ///< feasible cells summed over the evaluations
  long none_feasible = 0;   ///< evaluations without any feasible cell
};

/// The foothold adjuster of setupTerrainAwareness() for a controller with settings `cs`;
/// it counts into `stats` if given (the adjuster is called on one thread).
LocomotionController::FootholdAdjuster makeFootholdAdjuster(
    std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain,
    const ControllerSettings& cs, const FootholdEvaluationSettings& settings = {},
    const SwingReachSettings& reach = {},
    std::shared_ptr<FootholdAdjusterStats> stats = nullptr);

/// Gives the controller the map and a foothold adjuster that evaluates the 15 x 15
/// heightmap around each predicted foothold (4.2.2, exact evaluation instead of the thesis'
/// CNN) and returns the optimal feasible foothold (the nominal one if none is feasible).
/// The hip is placed where the nominal stance puts it over the foothold; the lift-off
/// point is the foot's last stance position when known.
/// Returns the counts of the adjuster's evaluations, updated as the controller runs.
std::shared_ptr<const FootholdAdjusterStats> setupTerrainAwareness(
    LocomotionController& controller, std::shared_ptr<const Model> model,
    std::shared_ptr<const Terrain> terrain, const FootholdEvaluationSettings& settings = {},
    const SwingReachSettings& reach = {});

}  // namespace trotlab
