#pragma once
// The uncertainty-margin trade-off of thesis 4.2.2 (Remark 2, Fig. 4.8): how many feasible
// footholds remain for margins 0..M cells over a family of heightmaps, and which margin the
// measured foothold prediction errors call for. Also the random obstacle maps behind it and
// behind `trotlab heightmaps generate` (4.2.1: bars, gaps, steps and pallets of different
// sizes and orientations).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "control/footholds/foothold_evaluation.hpp"
#include "terrain/heightmap.hpp"

namespace trotlab {

/// Deterministic (per seed, any platform) random source: splitmix64-seeded xorshift.
class MapRng {
 public:
  explicit MapRng(std::uint64_t seed);
  std::uint64_t next();
  double uniform(double lo, double hi);  ///< [lo, hi)
  int integer(int lo, int hi);           ///< [lo, hi]
  double normal();                       ///< standard normal (Box-Muller)

 private:
  std::uint64_t s_[2];
};

/// A World terrain of 0.6 x 0.6 m (cells of `resolution`, centres on the foothold map's for
/// yaw 0) around the origin with ground 0 and 0-2 random obstacles (bar, gap, step, pallet;
/// centre within 15 cm of the origin, any yaw; about 10% of the maps stay flat).
/// Returns also a short label of what was placed ("bar+step").
std::shared_ptr<HeightMap> generateObstacleTerrain(MapRng& rng, double resolution,
                                                   std::string* label = nullptr);

/// The foothold map of `leg` with the nominal foothold at p_W_nominal (xy) and the hip at
/// the robot's nominal geometry above the point (x, y, ground_z) (calcNominalHipPosition).
FootholdMap footholdMapAt(const Model& model, int leg, const Terrain& terrain,
                          const Vec2& p_W_nominal, double yaw, double ground_z,
                          const FootholdEvaluationSettings& s);

/// Parses a leg name (LF, RF, LH, RH); InputError otherwise.
int findLegIndex(const std::string& name);

struct MarginStudySettings {
  int maps = 400;            ///< generated obstacle maps (0: none)
  int seed = 1;              ///< RNG seed of the generated maps
  int max_margin = 7;        ///< margins 0..max_margin cells
  double quantile = 0.95;    ///< quantile of the measured prediction errors to cover
  double map_drift = 0.025;  ///< [m] added: short-term map drift over a swing (4.2.2)
  double tracking = 0.01;    ///< [m] added: swing trajectory tracking error
  double path_step = 0.1;    ///< [m] spacing of the maps cut along a scenario path
  template <class V>
  void visit(V& v) {
    v.field("maps", maps, "-", Range::closed(0, 1000000), "generated obstacle maps");
    v.field("seed", seed, "-", Range::closed(0, 2147483647), "seed of the generated maps");
    v.field("max_margin", max_margin, "cells", Range::closed(0, 15),
            "largest margin, <= (cells - 1) / 2");
    v.field("quantile", quantile, "-", Range::closed(0.0, 1.0),
            "quantile of the prediction errors to cover");
    v.field("map_drift", map_drift, "m", Range::closed(0.0, 1.0), "map-drift term added");
    v.field("tracking", tracking, "m", Range::closed(0.0, 1.0), "tracking term added");
    v.field("path_step", path_step, "m", Range::openLow(0.0, 10.0),
            "spacing of maps along a scenario path");
  }
};

/// A straight path through a scenario: maps centred every path_step from `from` to `to`,
/// yaw along the path, hip above the terrain height at each point.
struct ScenarioPath {
  std::shared_ptr<const Terrain> terrain;
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();
};

struct MarginStudyInput {
  std::string robot = "hyq";
  int leg = LF;
  FootholdEvaluationSettings footholds;  ///< margin overridden per run
  std::vector<ScenarioPath> paths;
  std::filesystem::path touchdowns;  ///< touchdowns.csv of rollouts (optional)
};

/// Reads error_apex[m] of the rows whose leg matches (all legs if leg < 0).
std::vector<double> readTouchdownErrors(const std::filesystem::path& path, int leg);

/// Runs the study, writes margin.csv, margin_maps.csv, margin.png (plots/margin.gp) and,
/// with touchdowns, margin_errors.csv into dir; returns the printed table.
std::string runMarginStudy(const MarginStudyInput& in, const MarginStudySettings& s,
                           const std::filesystem::path& dir);

}  // namespace trotlab
