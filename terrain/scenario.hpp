#pragma once
// Terrain scenarios: obstacle generators that rasterise bars, beams, gaps, steps and pallets
// onto a HeightMap (thesis 4.2.1: "bars, gaps, steps and pallets of different sizes and at
// various orientations"), scenario files in YAML composed from them, and heightmap CSV I/O.
//
// Rasterisation rule (all generators): an obstacle acts on the cells whose CENTRE it covers;
// the heights in between are bilinear (HeightMap), so every edge becomes a ramp one cell
// wide. Obstacles are applied in order:
//   - raised boxes (bar, beam, pallet slats) set z = max(z, top)   (never lower a cell);
//   - gaps set z = floor                                             (overwrite);
//   - steps add their height to every cell of the half-plane         (cumulative).
// "Covers" uses half-open intervals in the obstacle frame, u in [-L/2, L/2) and
// v in [-W/2, W/2) (centres within 1e-9 of a cell of an edge count as on it), so an
// axis-aligned box whose length is n cells covers exactly n cells. An obstacle narrower
// than a cell may cover no centre at all.
//
// Scenario YAML (units m, rad; see examples/scenario_*.yaml):
//   resolution: 0.02                  # cell size, default 0.02, range [0.001, 1]
//   extent: [x_min, y_min, x_max, y_max]   # required; cells tile it, the first centre is
//                                     # (x_min + res/2, y_min + res/2)
//   ground: 0.0                       # base height, default 0
//   obstacles:                        # optional list, applied in order
//     - {type: bar,    x, y, yaw, length, width, height}          # top at ground + height
//     - {type: beam,   x, y, yaw, length, width, height}          # same as bar
//     - {type: gap,    x, y, yaw, length, width, depth}           # floor at ground - depth
//     - {type: step,   x, y, yaw, height}                         # += height beyond the line
//     - {type: pallet, x, y, yaw, length, width, height, slats, slat_width}
// x is required; y and yaw default to 0. length, width, depth, slat_width, bar/beam/pallet
// height > 0; step height != 0 (negative: a step down); slats an integer >= 1 with
// slats * slat_width <= length. Unknown keys are errors. At most kMaxScenarioCells cells.
#include <filesystem>
#include <memory>
#include <string>

#include "terrain/heightmap.hpp"

namespace YAML {
class Node;
}

namespace trotlab {

/// Largest map a scenario file or heightmap CSV may produce (4e6 cells = 32 MB).
inline constexpr double kMaxScenarioCells = 4e6;

// ---- generators (usable from code, e.g. to make random obstacle maps for a dataset) ------
// Common arguments: (x, y) [m] the obstacle's centre (step: a point on its edge line) in
// World; yaw [rad] the rotation of the obstacle frame about +z, its u axis being
// (cos yaw, sin yaw); length [m] the extent along u, width [m] along v = (-sin yaw, cos yaw).
// All throw InputError on non-finite arguments or non-positive sizes. Cost: O(cells in the
// obstacle's bounding box) (step: O(cells)).

/// Raised box (bar, beam): covered cells get z = max(z, top); `top` [m] is absolute.
void addBox(HeightMap& map, double x, double y, double yaw, double length, double width,
            double top);

/// Rectangular hole: covered cells get z = floor; `floor` [m] is absolute (ground - depth).
void addGap(HeightMap& map, double x, double y, double yaw, double length, double width,
            double floor);

/// Step: every cell whose centre has u >= 0 (on or beyond the line through (x, y) normal to
/// the u axis) gets z += height [m] (negative: step down; must be != 0).
void addStep(HeightMap& map, double x, double y, double yaw, double height);

/// Pallet seen from above: `slats` boards, each `slat_width` [m] along u and the full
/// `width` along v, evenly spread over `length` (first and last flush with the ends; one
/// slat is centred), covered cells get z = max(z, top). Between the boards the map is
/// left unchanged (the ground shows through the open deck). Requires slats >= 1 and
/// slats * slat_width <= length.
void addPallet(HeightMap& map, double x, double y, double yaw, double length, double width,
               double top, int slats, double slat_width);

// ---- scenarios -----------------------------------------------------------------------------

/// Builds the map described by a parsed scenario (format above). `where` prefixes every
/// message (usually the file name). InputError on any bad input, naming the obstacle
/// index ("obstacles[2]"), the key and what is allowed.
std::shared_ptr<HeightMap> buildScenario(const YAML::Node& root, const std::string& where);

/// Reads and builds a scenario file. InputError if missing, not YAML or invalid.
std::shared_ptr<HeightMap> loadScenario(const std::filesystem::path& path);

// ---- CSV -----------------------------------------------------------------------------------

/// Heights as CSV: one line per row i (y), one value per column j (x), no header; cell
/// (i, j) centred at (j * resolution, i * resolution). Values finite, all rows as long,
/// at least 2 x 2, at most kMaxScenarioCells. Blank lines at the end are ignored.
std::shared_ptr<HeightMap> loadHeightmapCsv(const std::filesystem::path& path,
                                            double resolution);

/// Writes the heights in the same layout (shortest round-trip decimal form), atomically.
/// The origin and resolution are not stored.
void writeHeightmapCsv(const HeightMap& map, const std::filesystem::path& path);

}  // namespace trotlab
