#pragma once
// Exact foothold evaluation of a heightmap (thesis 4.2.2): g(H) = g_k ^ g_t ^ g_f ^ g_l (4.1)
// and the optimal foothold h(H), for one leg.
//
// Heightmap (4.2.1, 4.3.2): `cells` x `cells` cells of `resolution` (15 x 15 of 2 cm), centred
// on the nominal foothold, axes along the robot's heading (horizontal frame: x forward,
// y left, z up), expressed in the leg's hip frame: origin at the hip (HAA joint), axes of
// the horizontal frame H. Row i runs along y, column j along x (as HeightMap): cell (i, j)
// has its centre at centre + ((j - c) res, (i - c) res), c = (cells - 1) / 2, and its height
// is the terrain height there relative to the hip. A cell is a column of terrain: a
// res x res square at its height, solid below (the collision model of every criterion).
//
// Criteria per candidate cell (the foothold is the cell's surface point; the foot centre
// is r_foot above it):
//  - g_t roughness with the uncertainty margin m (bit 1). The slope of an edge between two
//    4-neighbour cells is |dh| / res. Roughness of a cell = mean + standard deviation
//    (population) of the slopes of all edges between cells inside the (2m+1) x (2m+1) window
//    around it (clipped to the map; m = 0: no edge, roughness 0). A step edge is thus seen
//    by exactly the cells within m cells of a cell on its other side; on a plane of slope
//    s the value is about s. Discarded if roughness > threshold. Threshold (default,
//    `roughness_threshold` = 0): tan(theta_max) with sin(theta_max) = res / (2 r_foot): on
//    a slope theta the foot sphere touches the ground r_foot sin(theta) horizontally away
//    from below its centre; theta_max keeps that contact point inside the foothold cell
//    (HyQ, r = 2.175 cm: 0.52, i.e. 27 deg; HyQReal, r = 3.2 cm: 0.33). If
//    res >= 2 r_foot, theta_max is capped at 60 deg.
//  - g_k kinematic limits (bit 2): the foot centre, taken into the trunk frame B through the
//    trunk orientation R_HB (roll, pitch), has an exact IK solution within the URDF joint
//    limits. Closed form (HFE and KFE axes parallel, checked at construction; otherwise the
//    bounded numeric solveLegIk is used): same answer as solveLegIk (tests, every cell).
//  - g_f foot frontal collision (bit 4): the swing path from the lift-off point to the
//    candidate, a half ellipse in H (control/gait/swing.hpp) with the step height h_s above the
//    chord between the two foot centres: p(theta) = p_L + (p_T - p_L)(1 - cos theta)/2 +
//    h_s sin(theta) z, sampled at theta_k = pi k / N, k = 1..N-1 (N = swing_samples; lift-off
//    and touchdown excluded: resting contact is g_t's business). Collision if the foot
//    sphere penetrates a column by more than `collision_tolerance` at any sample.
//  - g_l leg (shin) collision (bit 8): the lower leg as a cylinder of diameter
//    shin_diameter along the segment from the knee (KFE axis origin) to the foot centre,
//    minus the part inside the foot sphere, sampled every `shin_spacing` by spheres of the
//    tube's radius; collision if a column penetrates it by more than the tolerance, at the
//    stance pose (touchdown on the candidate, knee from the IK) and along the swing (at
//    `shin_swing_samples` of the swing samples, evenly spread, where reachable; knee from
//    the IK). The checks skip only what cannot collide (a tube that cannot come below the
//    highest column: the knee is bounded by the link lengths; pieces of the tube above
//    every column nearby): the same answer as sphere against every column (tested).
// Columns outside the map are unknown and never collide. Optimal foothold: among the
// feasible cells the one nearest (Euclidean, cells) to the centre cell, ties by the smaller
// sideways offset |i - c| (no bias to one side), then by lower index
// (row-major); if none is feasible, the nominal (centre) cell with found = false.
//
// Cost (HyQ, one core, generated obstacle maps): see bench/bench_footholds.cpp; the
// evaluation allocates nothing once `out` has been used with the same size.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/settings.hpp"
#include "models/model.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

struct FootholdEvaluationSettings {
  int cells = 15;               ///< [-] odd, map side in cells
  double resolution = 0.02;     ///< [m] cell side
  int margin = 3;               ///< [cells] uncertainty margin (roughness neighbourhood)
  double roughness_threshold = 0.0;  ///< [-] slope; 0 = derived from the foot radius
  double shin_diameter = 0.045;      ///< [m] lower-leg tube
  double step_height = 0.10;         ///< [m] h_s, apex above the chord (= gait.step_height)
  double liftoff_distance = 0.14;    ///< [m] lift-off point behind the nominal along x
  int swing_samples = 20;            ///< [-] N, swing path samples theta_k = pi k / N
  double shin_spacing = 0.02;        ///< [m] between the shin tube's sample spheres
  int shin_swing_samples = 4;        ///< [-] swing samples at which the shin is checked
  double collision_tolerance = 0.002;  ///< [m] penetration depth tolerated
  int all_reasons = 0;  ///< [-] 1: every criterion on every cell; 0: collision checks
                        ///< only on cells not yet discarded (same feasible mask, faster)
  template <class V>
  void visit(V& v) {
    v.field("cells", cells, "-", Range::closed(3, 31), "map side in cells (odd)");
    v.field("resolution", resolution, "m", Range::openLow(0.0, 0.2), "cell side");
    v.field("margin", margin, "cells", Range::closed(0, 15),
            "uncertainty margin: roughness neighbourhood half-width, <= (cells - 1) / 2");
    v.field("roughness_threshold", roughness_threshold, "-", Range::closed(0.0, 100.0),
            "max mean + std of the edge slopes; 0 = tan(asin(res / (2 r_foot)))");
    v.field("shin_diameter", shin_diameter, "m", Range::closed(0.0, 0.5),
            "lower-leg tube diameter");
    // step_height: the gait's (gait.step_height), set by whoever builds the evaluator.
    v.field("liftoff_distance", liftoff_distance, "m", Range::closed(0.0, 1.0),
            "lift-off point behind the nominal foothold along the heading");
    v.field("swing_samples", swing_samples, "-", Range::closed(2, 200),
            "swing path samples N (theta = pi k / N)");
    v.field("shin_spacing", shin_spacing, "m", Range::closed(0.001, 0.1),
            "spacing of the shin tube's sample spheres");
    v.field("shin_swing_samples", shin_swing_samples, "-", Range::closed(0, 200),
            "swing samples (evenly spread) at which the shin is checked");
    v.field("collision_tolerance", collision_tolerance, "m", Range::closed(0.0, 0.05),
            "penetration depth tolerated (column staircase on slopes)");
    v.field("all_reasons", all_reasons, "-", Range::closed(0, 1),
            "1: all criteria on every cell (full reason bits); 0: early outs");
  }
};

/// Reasons a cell is discarded (bits of FootholdEvaluation::reasons).
enum FootholdReason : std::uint8_t {
  kRoughness = 1,      ///< g_t: roughness within the margin
  kKinematics = 2,     ///< g_k: outside the leg's workspace / joint limits
  kFootCollision = 4,  ///< g_f: foot sphere hits the terrain along the swing
  kLegCollision = 8,   ///< g_l: shin hits the terrain (stance or swing)
};

/// A foothold heightmap in the hip frame of one leg (see the file comment).
struct FootholdMap {
  int cells = 15;
  double resolution = 0.02;         ///< [m]
  Vec3 p_W_hip = Vec3::Zero();      ///< hip (HAA joint) in World [m]
  double yaw = 0.0;                 ///< heading of the map axes in World [rad]
  Vec2 centre = Vec2::Zero();       ///< centre cell's centre (nominal foothold) xy, hip frame [m]
  std::vector<double> heights;      ///< row-major cells^2, terrain z - hip z [m]

  double height(int i, int j) const { return heights[static_cast<std::size_t>(i) * cells + j]; }
  /// Surface point of cell (i, j) in the hip frame [m].
  Vec3 cellPoint(int i, int j) const;
  /// Hip-frame point to World.
  Vec3 toWorld(const Vec3& p_hip) const;
  /// World point to the hip frame.
  Vec3 fromWorld(const Vec3& p_W) const;
};

/// Samples `terrain` at the cell centres of a map centred on the World point p_W_nominal
/// (xy used), axes rotated by `yaw`, heights relative to p_W_hip.z().
FootholdMap extractFootholdMap(const Terrain& terrain, const Vec3& p_W_hip, double yaw,
                               const Vec2& p_W_nominal, int cells = 15,
                               double resolution = 0.02);

/// The hip (HAA joint) in World when the leg's foot stands in its nominal stance position
/// (Model::getNominalFootPositions) on the surface point p_W_foothold, trunk level with
/// heading `yaw`: p_W_foothold + r_foot z + R_z(yaw) (p_B_hip - p_B_foot_nominal).
Vec3 calcNominalHipPosition(const Model& model, int leg, const Vec3& p_W_foothold, double yaw);

/// Per-evaluation inputs besides the map.
struct FootholdQuery {
  Mat3 R_HB = Mat3::Identity();  ///< trunk orientation in the horizontal frame (roll, pitch)
  /// Lift-off foothold xy in the hip frame [m]; default: centre - liftoff_distance x.
  std::optional<Vec2> liftoff;
  /// Height of the lift-off foothold surface in the hip frame [m] (a controller knows where
  /// the foot stands); default: the height of the map cell under it (nearest, clamped onto
  /// the map).
  std::optional<double> liftoff_height;
};

struct FootholdEvaluation {
  int cells = 0;
  std::vector<std::uint8_t> feasible;  ///< row-major, 1 = g(H) true
  std::vector<std::uint8_t> reasons;   ///< row-major FootholdReason bits (0 if feasible)
  std::vector<double> roughness;       ///< row-major mean + std of the edge slopes [-]
  int optimal_row = 0, optimal_col = 0;  ///< optimal cell (centre if none feasible)
  bool found = false;                  ///< a feasible cell exists
  Vec3 p_W_optimal = Vec3::Zero();     ///< optimal foothold (surface point) in World [m]
  Vec3 p_hip_optimal = Vec3::Zero();   ///< the same in the hip frame [m]
  int feasibleCount() const;
  std::uint8_t reason(int i, int j) const { return reasons[static_cast<std::size_t>(i) * cells + j]; }
  bool isFeasible(int i, int j) const { return feasible[static_cast<std::size_t>(i) * cells + j]; }

  // Scratch reused across evaluations (no allocation once sized).
  std::vector<double> scratch;
};

class FootholdEvaluator {
 public:
  /// InputError if the settings are out of range, cells even, or the margin larger than
  /// the map (margin > (cells - 1) / 2).
  FootholdEvaluator(const Model& model, int leg, const FootholdEvaluationSettings& settings = {});

  /// g(H) and h(H) of `map`. InputError if the map's size or resolution differ from the
  /// settings or a height is not finite.
  void evaluate(const FootholdMap& map, const FootholdQuery& query,
                FootholdEvaluation& out) const;
  FootholdEvaluation evaluate(const FootholdMap& map, const FootholdQuery& query = {}) const;

  /// Reachability of a foot centre p_BF (trunk frame) within the joint limits, by the
  /// closed form (or solveLegIk if the leg does not allow it); the knee (KFE origin) in B
  /// of the solution nearest the nominal pose if p_B_knee is given.
  bool calcReach(const Vec3& p_BF, Vec3* p_B_knee = nullptr) const;

  const FootholdEvaluationSettings& settings() const { return s_; }
  double getRoughnessThreshold() const { return threshold_; }
  double getFootRadius() const { return r_foot_; }
  int leg() const { return leg_; }
  /// Hip (HAA joint origin) in the trunk frame B.
  const Vec3& getHipInTrunk() const { return p_B_hip_; }
  bool usesClosedFormIk() const { return closed_form_; }
  /// Cell indices (row-major) in the order the optimal cell is searched: by distance to the
  /// centre, ties by the smaller sideways offset, then by index.
  const std::vector<int>& getCellOrder() const { return order_; }

 private:
  FootholdEvaluationSettings s_;
  int leg_;
  LegKinematics kin_;
  Vec3 q_nominal_;
  double r_foot_, threshold_;
  double knee_reach_ = 0, shin_length_ = 0;  // max |knee - hip|, |foot centre - knee| [m]
  Vec3 p_B_hip_;
  // Closed-form IK data (frames at q = 0, in B).
  bool closed_form_ = false;
  Vec3 o0_, a0_, o1_, a1_, e1_, e2_;
  double s2_ = 1.0;      // KFE axis = s2 * HFE axis
  double c_prime_ = 0;   // a1 . (p - o0) required
  double L1_ = 0, L2_ = 0, a1o2_ = 0;  // link lengths in the plane, a1 component of o2 - o1
  Vec2 U1_, U2_;         // planar link vectors at q = 0
  double cos_b0_ = 1, sin_b0_ = 0;  // angle from U1 to U2
  double a01_ = 0, e1a0_ = 0, e2a0_ = 0, e1d01_ = 0, e2d01_ = 0, inv_2L1L2_ = 0;
  Vec3 a0xa1_, f1_, f2_;  // a0 x a1, e1 x a0, e2 x a0
  std::array<double, 3> cmid_, smid_, chalf_;  // joint range sector tests
  std::array<double, 3> cnom_, snom_;
  std::vector<int> order_;  // cells by distance to the centre, then index
  std::vector<double> swing_c_, swing_s_;  // (1 - cos theta_k) / 2, sin theta_k
  std::vector<std::uint8_t> shin_sample_;  // shin checked at swing sample k
};

/// Convenience: one evaluation with a fresh evaluator.
FootholdEvaluation evaluateFootholds(const Model& model, int leg, const FootholdMap& map,
                                     const FootholdEvaluationSettings& settings = {},
                                     const FootholdQuery& query = {});

}  // namespace trotlab
