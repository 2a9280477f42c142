#include "control/terrain_awareness.hpp"

namespace trotlab {

void setupTerrainAwareness(LocomotionController& controller, std::shared_ptr<const Model> model,
                           std::shared_ptr<const Terrain> terrain,
                           const FootholdEvaluationSettings& settings) {
  FootholdEvaluationSettings s = settings;
  s.step_height = controller.settings().gait.step_height;
  struct Legs {
    std::vector<FootholdEvaluator> evaluators;
    std::array<FootholdEvaluation, kNumLegs> scratch;
  };
  auto legs = std::make_shared<Legs>();
  for (int leg = 0; leg < kNumLegs; ++leg) legs->evaluators.emplace_back(*model, leg, s);
  const Terrain* map = terrain.get();
  auto adjuster = [legs, model, map, terrain](int leg, const Vec3& p_nominal_W, double yaw,
                                              const Vec3* p_liftoff_W) {
    Vec3 nominal(p_nominal_W.x(), p_nominal_W.y(), map->findHeight(p_nominal_W.x(), p_nominal_W.y()));
    const Vec3 p_hip = calcNominalHipPosition(*model, leg, nominal, yaw);
    const FootholdEvaluator& evaluator = legs->evaluators[leg];
    const FootholdMap fm = extractFootholdMap(*map, p_hip, yaw, nominal.head<2>(),
                                              evaluator.settings().cells,
                                              evaluator.settings().resolution);
    FootholdQuery query;
    if (p_liftoff_W) {
      const Vec3 l = fm.fromWorld(*p_liftoff_W);
      query.liftoff = Vec2(l.x(), l.y());
      query.liftoff_height = l.z();
    }
    FootholdEvaluation& ev = legs->scratch[leg];
    evaluator.evaluate(fm, query, ev);
    return ev.found ? ev.p_W_optimal : nominal;
  };
  controller.setTerrain(std::move(terrain), adjuster);
}

}  // namespace trotlab
