#include "control/footholds/terrain_awareness.hpp"

#include "control/scaled_defaults.hpp"

#include <algorithm>

namespace trotlab {

namespace {

/// Whether the foot can follow the controller's swing from surface point a to surface
/// point b (World) while the hip moves from hip_0 by hip_travel: calcSwingPath() with the
/// apex of calcSwingApexHeight(), `samples` interior points, trunk level with heading yaw.
bool isSwingReachable(const FootholdEvaluator& ev, const Terrain& terrain,
                      const LegGainSettings& legs, double step_height, const Vec3& a,
                      const Vec3& b, const Vec3& hip_0, const Vec3& hip_travel, double yaw,
                      int samples) {
  const double r = ev.getFootRadius();
  const Vec3 up(0, 0, r);
  const double apex = calcSwingApexHeight(terrain, a + up, b + up, r, step_height,
                                          legs.swing_clearance,
                                          std::max(step_height, legs.max_step_height));
  const Mat3 R_HW = Eigen::AngleAxisd(-yaw, Vec3::UnitZ()).toRotationMatrix();
  for (int k = 1; k <= samples; ++k) {
    const double s = static_cast<double>(k) / (samples + 1);
    const Vec3 p_W = calcSwingPath(a + up, b + up, apex, s, 1.0).p;
    const Vec3 p_BF = R_HW * (p_W - (hip_0 + s * hip_travel)) + ev.getHipInTrunk();
    if (!ev.calcReach(p_BF)) return false;
  }
  return true;
}

}  // namespace

LocomotionController::FootholdAdjuster makeFootholdAdjuster(
    std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain,
    const ControllerSettings& cs_given, const FootholdEvaluationSettings& settings,
    const SwingReachSettings& reach, std::shared_ptr<FootholdAdjusterStats> stats) {
  ControllerSettings cs = cs_given;
  resolveScaledDefaults(calcRobotScale(*model), cs);
  SwingReachSettings rs = reach;
  checkSettings(rs, "swing_reach.");
  FootholdEvaluationSettings s = settings;
  s.step_height = cs.gait.step_height;
  struct Legs {
    std::vector<FootholdEvaluator> evaluators;
    std::array<FootholdEvaluation, kNumLegs> scratch;
  };
  auto legs = std::make_shared<Legs>();
  for (int leg = 0; leg < kNumLegs; ++leg) legs->evaluators.emplace_back(*model, leg, s);
  const Terrain* map = terrain.get();
  const double T = 1.0 / cs.gait.step_frequency;
  const double T_st = cs.gait.duty_factor * T, T_sw = T - T_st;
  const LegGainSettings leg_settings = cs.legs;
  const double h_s = cs.gait.step_height;
  const int samples = rs.reach_samples;
  auto adjuster = [legs, model, map, terrain, T, T_st, T_sw, leg_settings, h_s, samples, stats](
                      int leg, const Vec3& p_nominal_W, double yaw, const Vec3* p_liftoff_W,
                      const Vec3& v_W) {
    Vec3 nominal(p_nominal_W.x(), p_nominal_W.y(), map->findHeight(p_nominal_W.x(), p_nominal_W.y()));
    const FootholdEvaluator& evaluator = legs->evaluators[leg];
    FootholdEvaluation& ev = legs->scratch[leg];
    // The map in the hip frame of a hip standing over the nominal foothold as if the ground
    // were at height z_ground there (calcNominalHipPosition).
    auto evaluateAt = [&](double z_ground) {
      const Vec3 p_hip =
          calcNominalHipPosition(*model, leg, Vec3(nominal.x(), nominal.y(), z_ground), yaw);
      FootholdMap fm = extractFootholdMap(*map, p_hip, yaw, nominal.head<2>(),
                                          evaluator.settings().cells,
                                          evaluator.settings().resolution);
      FootholdQuery query;
      if (p_liftoff_W) {
        const Vec3 l = fm.fromWorld(*p_liftoff_W);
        query.liftoff = Vec2(l.x(), l.y());
        query.liftoff_height = l.z();
      }
      evaluator.evaluate(fm, query, ev);
      return fm;
    };
    FootholdMap fm = evaluateAt(nominal.z());
    if (!ev.found) {
      // The nominal foothold may be in a hole (a gap between beams): the hip placed over its
      // bottom then sees the ground around it out of reach. If the terrain around (the
      // median of the map) is higher, look again with the hip over that.
      std::vector<double> h = fm.heights;
      std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
      const double z_around = fm.p_W_hip.z() + h[h.size() / 2];
      if (z_around > nominal.z() + 0.02) fm = evaluateAt(z_around);
    }
    if (stats) {
      ++stats->evaluations;
      stats->feasible_cells += ev.feasibleCount();
      stats->none_feasible += !ev.found;
    }
    if (!ev.found) {
      // No cell passes every criterion: the nearest one that is smooth and reachable (its
      // swing may touch an edge, and the controller's swing rises over the terrain anyway)
      // rather than the nominal, which may be in a gap; the nominal if there is none.
      for (int k : evaluator.getCellOrder())
        if ((ev.reasons[k] & (kRoughness | kKinematics)) == 0)
          return fm.toWorld(fm.cellPoint(k / fm.cells, k % fm.cells));
      return nominal;
    }
    if (samples == 0) return ev.p_W_optimal;
    // Swings around a candidate c: the hip stands over the nominal foothold
    // (calcNominalHipPosition) at mid-stance, l_s / 2 = v T_st / 2 behind at touchdown and
    // as far ahead at lift-off.
    const Vec3 v(v_W.x(), v_W.y(), 0.0);
    const Vec3 half_step = 0.5 * T_st * v, swing_travel = T_sw * v;
    // The trunk goes where the nominal foothold says, wherever the foot lands; over a swing
    // it stands at the mean height of the swing's two ends (the other feet share the ground
    // reference).
    auto hipOver = [&](double z) {
      return calcNominalHipPosition(*model, leg, Vec3(nominal.x(), nominal.y(), z), yaw);
    };
    const Vec2 n_xy = nominal.head<2>() + T * v.head<2>();
    const Vec3 next(n_xy.x(), n_xy.y(), map->findHeight(n_xy.x(), n_xy.y()));
    for (int k : evaluator.getCellOrder()) {
      if (!ev.feasible[k]) continue;
      const Vec3 c = fm.toWorld(fm.cellPoint(k / fm.cells, k % fm.cells));
      if (p_liftoff_W &&
          !isSwingReachable(evaluator, *map, leg_settings, h_s, *p_liftoff_W, c,
                            hipOver(0.5 * (p_liftoff_W->z() + c.z())) - half_step - swing_travel,
                            swing_travel, yaw, samples)) {
        continue;
      }
      if (!isSwingReachable(evaluator, *map, leg_settings, h_s, c, next,
                            hipOver(0.5 * (c.z() + next.z())) + half_step, swing_travel, yaw,
                            samples)) {
        continue;
      }
      return c;
    }
    return ev.p_W_optimal;
  };
  return adjuster;
}

std::shared_ptr<const FootholdAdjusterStats> setupTerrainAwareness(
    LocomotionController& controller, std::shared_ptr<const Model> model,
    std::shared_ptr<const Terrain> terrain, const FootholdEvaluationSettings& settings,
    const SwingReachSettings& reach) {
  auto stats = std::make_shared<FootholdAdjusterStats>();
  auto adjuster = makeFootholdAdjuster(std::move(model), terrain, controller.settings(),
                                       settings, reach, stats);
  controller.setTerrain(std::move(terrain), std::move(adjuster));
  return stats;
}

}  // namespace trotlab
