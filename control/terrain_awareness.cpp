#include "control/terrain_awareness.hpp"

#include <algorithm>
#include <cstdlib>

namespace trotlab {

void setupTerrainAwareness(LocomotionController& controller, std::shared_ptr<const Model> model,
                           std::shared_ptr<const Terrain> terrain,
                           const FootholdEvaluationSettings& settings) {
  FootholdEvaluationSettings s = settings;
  s.step_height = controller.settings().gait.step_height;
  const LegGainSettings legs_settings = controller.settings().legs;
  const double h_s = s.step_height;
  struct Legs {
    std::vector<FootholdEvaluator> evaluators;
    std::array<FootholdEvaluation, kNumLegs> scratch;
    std::vector<int> order;  // cells by distance to the centre, then index
  };
  auto legs = std::make_shared<Legs>();
  for (int leg = 0; leg < kNumLegs; ++leg) legs->evaluators.emplace_back(*model, leg, s);
  {
    const int n = s.cells, c = (n - 1) / 2;
    for (int k = 0; k < n * n; ++k) legs->order.push_back(k);
    auto d2 = [&](int k) { return (k / n - c) * (k / n - c) + (k % n - c) * (k % n - c); };
    std::stable_sort(legs->order.begin(), legs->order.end(),
                     [&](int x, int y) { return d2(x) < d2(y); });
  }
  const Terrain* map = terrain.get();
  auto adjuster = [legs, model, map, terrain, legs_settings, h_s](
                      int leg, const Vec3& p_nominal_W, double yaw, const Vec3* p_liftoff_W) {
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
