// Heightmap terrain (terrain/heightmap.hpp) and scenarios (terrain/scenario.hpp): bilinear
// interpolation checked on planes, where it is exact, and on random maps for continuity and
// border behaviour; the obstacle generators cell by cell against the documented
// rasterisation rule; scenario files and heightmap CSVs, good and bad.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "core/error.hpp"
#include "terrain/heightmap.hpp"
#include "terrain/scenario.hpp"

namespace trotlab {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

fs::path examplesDir() { return fs::path(__FILE__).parent_path().parent_path() / "examples"; }

// A fresh scratch directory per test.
fs::path scratchDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("trotlab_test_terrain_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Expects InputError whose message contains every fragment.
template <class F>
void expectInputError(F f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one mentioning '" << fragments.front() << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& frag : fragments) {
      EXPECT_NE(msg.find(frag), std::string::npos) << "'" << frag << "' not in: " << msg;
    }
  }
}

// Map with a = 0.3, b = -0.7, c = 0.45: z = a + b x + c y at every centre.
HeightMap planeMap(double a, double b, double c) {
  HeightMap m(-0.37, 0.21, 0.05, 13, 17);
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) m.at(i, j) = a + b * m.cellX(j) + c * m.cellY(i);
  }
  return m;
}

TEST(HeightMap, PlaneIsExact) {
  const double a = 0.3, b = -0.7, c = 0.45;
  const HeightMap m = planeMap(a, b, c);
  const Vec3 n_exact = Vec3(-b, -c, 1.0).normalized();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(m.x0(), m.xLast()), uy(m.y0(), m.yLast());
  for (int k = 0; k < 2000; ++k) {
    const double x = ux(rng), y = uy(rng);
    EXPECT_NEAR(m.findHeight(x, y), a + b * x + c * y, 1e-12);
    const Vec3 n = m.findNormal(x, y);
    EXPECT_NEAR((n - n_exact).norm(), 0.0, 1e-12);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  }
  // Exactly on centres and cell borders, including the last centre.
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) {
      EXPECT_NEAR(m.findHeight(m.cellX(j), m.cellY(i)), m.at(i, j), 1e-12);
      EXPECT_NEAR((m.findNormal(m.cellX(j), m.cellY(i)) - n_exact).norm(), 0.0, 1e-12);
    }
  }
}

TEST(HeightMap, NormalMatchesHeightGradient) {
  HeightMap m(0.0, 0.0, 0.1, 6, 7);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uz(-0.2, 0.2);
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) m.at(i, j) = uz(rng);
  }
  std::uniform_real_distribution<double> ux(0.0, 0.6), uy(0.0, 0.5);
  const double h = 1e-6;
  for (int k = 0; k < 500; ++k) {
    // Stay away from cell borders, where the bilinear gradient jumps.
    double x = ux(rng), y = uy(rng);
    x = std::floor(x / 0.1) * 0.1 + 0.01 + 0.08 * (x - std::floor(x / 0.1) * 0.1) / 0.1;
    y = std::floor(y / 0.1) * 0.1 + 0.01 + 0.08 * (y - std::floor(y / 0.1) * 0.1) / 0.1;
    const double gx = (m.findHeight(x + h, y) - m.findHeight(x - h, y)) / (2 * h);
    const double gy = (m.findHeight(x, y + h) - m.findHeight(x, y - h)) / (2 * h);
    const Vec3 n = m.findNormal(x, y);
    EXPECT_NEAR((n - Vec3(-gx, -gy, 1.0).normalized()).norm(), 0.0, 1e-7);
    EXPECT_GT(n.z(), 0.0);
  }
}

TEST(HeightMap, ContinuousAcrossCellBorders) {
  HeightMap m(0.0, 0.0, 0.1, 5, 5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uz(-1.0, 1.0);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) m.at(i, j) = uz(rng);
  }
  // Slopes are at most 2 / 0.1 = 20 per m, so a jump of e either side moves z < 40 e * 2.
  const double e = 1e-9;
  for (int k = 1; k < 4; ++k) {
    for (double t = 0.0; t <= 0.4; t += 0.0137) {
      const double xb = 0.1 * k;
      EXPECT_NEAR(m.findHeight(xb - e, t), m.findHeight(xb + e, t), 1e-7);
      EXPECT_NEAR(m.findHeight(t, xb - e), m.findHeight(t, xb + e), 1e-7);
    }
  }
}

TEST(HeightMap, BorderValueContinuesOutside) {
  HeightMap m(1.0, 2.0, 0.5, 3, 4);  // centres x in [1, 2.5], y in [2, 3]
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) m.at(i, j) = 0.1 * i + 0.01 * j * j;
  }
  // Left / right / below / above: the value on the border line.
  for (double y : {2.0, 2.3, 2.75, 3.0}) {
    EXPECT_NEAR(m.findHeight(-5.0, y), m.findHeight(1.0, y), 1e-15);
    EXPECT_NEAR(m.findHeight(100.0, y), m.findHeight(2.5, y), 1e-15);
    // Slope across the border is 0 outside; along it the bilinear slope remains.
    const Vec3 n = m.findNormal(-5.0, y);
    EXPECT_EQ(n.x(), 0.0);
    EXPECT_NEAR(n.y(), m.findNormal(1.0, y).y() / m.findNormal(1.0, y).z() * n.z(), 1e-12);
  }
  for (double x : {1.0, 1.2, 2.5}) {
    EXPECT_NEAR(m.findHeight(x, -1e9), m.findHeight(x, 2.0), 1e-15);
    EXPECT_NEAR(m.findHeight(x, 1e9), m.findHeight(x, 3.0), 1e-15);
    EXPECT_EQ(m.findNormal(x, 1e9).y(), 0.0);
  }
  // Corners.
  EXPECT_DOUBLE_EQ(m.findHeight(-1e300, -1e300), m.at(0, 0));
  EXPECT_DOUBLE_EQ(m.findHeight(1e300, 1e300), m.at(2, 3));
  EXPECT_EQ(m.findNormal(1e300, -1e300), Vec3::UnitZ());
  EXPECT_TRUE(std::isnan(m.findHeight(std::nan(""), 2.0)));
}

TEST(HeightMap, ConstructorValidates) {
  expectInputError([] { HeightMap(0, 0, 0.0, 3, 3); }, {"resolution"});
  expectInputError([] { HeightMap(0, 0, -0.1, 3, 3); }, {"resolution"});
  expectInputError([] { HeightMap(0, 0, std::nan(""), 3, 3); }, {"resolution"});
  expectInputError([] { HeightMap(0, 0, 0.1, 1, 3); }, {"2 x 2"});
  expectInputError([] { HeightMap(0, 0, 0.1, 3, 0); }, {"2 x 2"});
  expectInputError([] { HeightMap(INFINITY, 0, 0.1, 3, 3); }, {"origin"});
  expectInputError([] { HeightMap(0, 0, 0.1, 3, 3, std::nan("")); }, {"height"});
}

// Counts cells at height z (to 1e-12).
int countAt(const HeightMap& m, double z) {
  int n = 0;
  for (double v : m.data()) n += std::abs(v - z) < 1e-12;
  return n;
}

TEST(TerrainGenerators, BoxAxisAligned) {
  HeightMap m(0.01, 0.01, 0.02, 50, 50);  // cells tile [0, 1]^2
  addBox(m, 0.5, 0.41, 0.0, 0.2, 0.1, 0.15);
  // x in [0.4, 0.6): 10 columns, y in [0.36, 0.46): 5 rows.
  EXPECT_EQ(countAt(m, 0.15), 50);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      const bool in = std::abs(m.cellX(j) - 0.5) < 0.1 && std::abs(m.cellY(i) - 0.41) < 0.05;
      EXPECT_EQ(m.at(i, j), in ? 0.15 : 0.0) << i << ", " << j;
    }
  }
  // max(current, top): a lower box inside changes nothing, a higher one raises.
  addBox(m, 0.5, 0.4, 0.0, 0.1, 0.1, 0.05);
  EXPECT_EQ(countAt(m, 0.15), 50);
  addBox(m, 0.5, 0.4, 0.0, 0.04, 0.04, 0.3);
  EXPECT_EQ(countAt(m, 0.3), 4);
  EXPECT_EQ(countAt(m, 0.15), 46);
}

TEST(TerrainGenerators, BoxHalfOpenEdgesOnCentres) {
  HeightMap m(0.0, 0.0, 0.02, 20, 20);  // centres at even cm: edges fall on centres
  addBox(m, 0.19, 0.2, 0.0, 0.1, 0.06, 1.0);  // x in [0.14, 0.24)
  EXPECT_EQ(countAt(m, 1.0), 5 * 3);
  EXPECT_EQ(m.at(10, 7), 1.0);  // x = 0.14 is u = -L/2 (closed)
  EXPECT_EQ(m.at(10, 12), 0.0);  // x = 0.24 is u = +L/2 (open)
}

TEST(TerrainGenerators, BoxRotated) {
  HeightMap m(0.005, 0.005, 0.01, 100, 100);  // [0, 1]^2, 1 cm
  const double yaw = 0.6, c = std::cos(yaw), s = std::sin(yaw);
  addBox(m, 0.5, 0.5, yaw, 0.4, 0.1, 0.2);
  int inside = 0;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      const double dx = m.cellX(j) - 0.5, dy = m.cellY(i) - 0.5;
      const double u = c * dx + s * dy, v = -s * dx + c * dy;
      if (std::abs(std::abs(u) - 0.2) < 1e-6 || std::abs(std::abs(v) - 0.05) < 1e-6) continue;
      const bool in = std::abs(u) < 0.2 && std::abs(v) < 0.05;
      inside += in;
      EXPECT_EQ(m.at(i, j), in ? 0.2 : 0.0) << i << ", " << j;
    }
  }
  EXPECT_NEAR(countAt(m, 0.2), 0.4 * 0.1 / 1e-4, 20);  // area / cell area
  EXPECT_EQ(countAt(m, 0.2), inside);
  // The long axis is along (c, s): a point 0.15 m along it is on top, 0.15 m across is not.
  EXPECT_NEAR(m.findHeight(0.5 + 0.15 * c, 0.5 + 0.15 * s), 0.2, 1e-12);
  EXPECT_NEAR(m.findHeight(0.5 - 0.15 * s, 0.5 + 0.15 * c), 0.0, 1e-12);
}

TEST(TerrainGenerators, BoxOutsideMapIsClipped) {
  HeightMap m(0.01, 0.01, 0.02, 10, 10);
  addBox(m, -5.0, 0.1, 0.0, 1.0, 1.0, 1.0);  // entirely outside
  EXPECT_EQ(countAt(m, 1.0), 0);
  addBox(m, 0.0, 0.1, 0.0, 0.1, 0.04, 1.0);  // half outside: x in [-0.05, 0.05)
  EXPECT_EQ(countAt(m, 1.0), 2 * 2);
  expectInputError([&] { addBox(m, 0, 0, 0, -0.1, 0.1, 1.0); }, {"addBox", "length"});
  expectInputError([&] { addBox(m, 0, 0, 0, 0.1, 0.0, 1.0); }, {"addBox", "width"});
  expectInputError([&] { addBox(m, 0, NAN, 0, 0.1, 0.1, 1.0); }, {"addBox", "y"});
}

TEST(TerrainGenerators, GapSetsFloor) {
  HeightMap m(0.01, 0.01, 0.02, 50, 50, 0.1);
  addBox(m, 0.5, 0.5, 0.0, 0.4, 0.4, 0.3);
  addGap(m, 0.5, 0.5, 0.0, 0.1, 1.0, -0.4);  // x in [0.45, 0.55), full height of the map
  EXPECT_EQ(countAt(m, -0.4), 5 * 50);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(m.at(i, 22), -0.4);   // x = 0.45
    EXPECT_EQ(m.at(i, 26), -0.4);   // x = 0.53
    EXPECT_NE(m.at(i, 27), -0.4);   // x = 0.55
  }
  EXPECT_NEAR(m.findHeight(0.5, 0.5), -0.4, 1e-12);
  EXPECT_NEAR(m.findHeight(0.5, 0.9), -0.4, 1e-12);
  expectInputError([&] { addGap(m, 0, 0, 0, 0.1, 0.1, NAN); }, {"addGap", "floor"});
}

TEST(TerrainGenerators, StepHalfPlaneCumulative) {
  HeightMap m(0.01, 0.01, 0.02, 50, 50);
  addStep(m, 0.4, 0.0, 0.0, 0.1);
  for (int j = 0; j < 50; ++j) EXPECT_EQ(m.at(7, j), m.cellX(j) > 0.4 ? 0.1 : 0.0) << j;
  addStep(m, 0.6, 0.0, 0.0, 0.05);
  EXPECT_NEAR(m.findHeight(0.8, 0.5), 0.15, 1e-12);
  EXPECT_NEAR(m.findHeight(0.5, 0.5), 0.1, 1e-12);
  EXPECT_NEAR(m.findHeight(0.2, 0.5), 0.0, 1e-12);
  // Rotated: yaw = pi/2 raises y >= 0.5 (the line through (0.3, 0.5) along x).
  HeightMap r(0.01, 0.01, 0.02, 50, 50);
  addStep(r, 0.3, 0.5, kPi / 2, -0.2);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) EXPECT_EQ(r.at(i, j), r.cellY(i) > 0.5 ? -0.2 : 0.0);
  }
  // Diagonal: yaw = pi/4 through the centre: u = (dx + dy) / sqrt 2 >= 0.
  HeightMap d(0.01, 0.01, 0.02, 50, 50);
  addStep(d, 0.5, 0.5, kPi / 4, 0.1);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      EXPECT_EQ(d.at(i, j), d.cellX(j) + d.cellY(i) > 1.0 - 1e-9 ? 0.1 : 0.0);
    }
  }
  expectInputError([&] { addStep(m, 0, 0, 0, 0.0); }, {"addStep", "height"});
}

// Runs of raised cells along row i.
int countRuns(const HeightMap& m, int i, double z) {
  int runs = 0;
  bool prev = false;
  for (int j = 0; j < m.cols(); ++j) {
    const bool on = std::abs(m.at(i, j) - z) < 1e-12;
    runs += on && !prev;
    prev = on;
  }
  return runs;
}

TEST(TerrainGenerators, PalletSlats) {
  HeightMap m(0.005, 0.005, 0.01, 100, 200);  // [0, 2] x [0, 1], 1 cm
  addPallet(m, 1.0, 0.5, 0.0, 1.2, 0.8, 0.14, 5, 0.1);
  // Slats 10 cm along x, across the full 0.8 m width, evenly from 0.4 to 1.6 m.
  EXPECT_EQ(countRuns(m, 50, 0.14), 5);
  EXPECT_EQ(countAt(m, 0.14), 5 * 10 * 80);
  EXPECT_NEAR(m.findHeight(0.45, 0.5), 0.14, 1e-12);   // first slat [0.4, 0.5)
  EXPECT_NEAR(m.findHeight(1.55, 0.5), 0.14, 1e-12);   // last slat [1.5, 1.6)
  EXPECT_NEAR(m.findHeight(1.0, 0.5), 0.14, 1e-12);    // middle slat [0.95, 1.05)
  EXPECT_NEAR(m.findHeight(0.6125, 0.5), 0.0, 1e-12);  // between slats 1 and 2
  EXPECT_NEAR(m.findHeight(1.0, 0.05), 0.0, 1e-12);    // beyond the width
  // Rotated by pi/2: the slats run along x, so a column crosses them.
  HeightMap r(0.005, 0.005, 0.01, 200, 100);
  addPallet(r, 0.5, 1.0, kPi / 2, 1.2, 0.8, 0.14, 4, 0.1);
  int runs = 0;
  bool prev = false;
  for (int i = 0; i < r.rows(); ++i) {
    const bool on = r.at(i, 50) == 0.14;
    runs += on && !prev;
    prev = on;
  }
  EXPECT_EQ(runs, 4);
  expectInputError([&] { addPallet(m, 1, 1, 0, 0.3, 0.8, 0.1, 4, 0.1); },
                   {"addPallet", "slat_width"});
  expectInputError([&] { addPallet(m, 1, 1, 0, 1.2, 0.8, 0.1, 0, 0.1); }, {"slats"});
}

// ---- scenarios ---------------------------------------------------------------------------

std::shared_ptr<HeightMap> build(const std::string& yaml) {
  return buildScenario(YAML::Load(yaml), "test.yaml");
}

TEST(Scenario, BuildsGridAndObstacles) {
  const auto m = build(R"(
resolution: 0.02
extent: [-1.0, -0.5, 3.0, 0.5]
ground: 0.05
obstacles:
  - {type: bar, x: 1.0, length: 0.2, width: 1.0, height: 0.1}
  - {type: gap, x: 1.5, y: 0.0, yaw: 0.0, length: 0.1, width: 2.0, depth: 0.3}
  - {type: step, x: 2.0, height: 0.1}
  - {type: pallet, x: 2.5, y: 0, yaw: 0, length: 0.6, width: 0.6, height: 0.14, slats: 3, slat_width: 0.1}
)");
  EXPECT_EQ(m->cols(), 200);
  EXPECT_EQ(m->rows(), 50);
  EXPECT_DOUBLE_EQ(m->x0(), -0.99);
  EXPECT_DOUBLE_EQ(m->y0(), -0.49);
  EXPECT_NEAR(m->findHeight(0.0, 0.0), 0.05, 1e-12);
  EXPECT_NEAR(m->findHeight(1.0, 0.0), 0.15, 1e-12);
  EXPECT_NEAR(m->findHeight(1.5, 0.3), -0.25, 1e-12);
  EXPECT_NEAR(m->findHeight(2.1, 0.4), 0.15, 1e-12);    // stepped ground beside the pallet
  EXPECT_NEAR(m->findHeight(2.25, 0.0), 0.19, 1e-12);   // slat: max(0.15, 0.05 + 0.14)
  EXPECT_NEAR(m->findHeight(2.4, 0.0), 0.15, 1e-12);    // between slats
  EXPECT_EQ(countRuns(*m, 25, 0.19), 3);
  // Minimal file: extent only.
  const auto flat = build("extent: [0, 0, 1, 1]");
  EXPECT_EQ(flat->rows(), 50);
  EXPECT_EQ(countAt(*flat, 0.0), 2500);
}

struct BadCase {
  const char* yaml;
  std::vector<std::string> fragments;
};

TEST(Scenario, BadInputsNameIndexKeyAndAllowed) {
  const std::string head = "extent: [0, 0, 2, 1]\nobstacles:\n  - {type: bar, x: 0.5, "
                           "length: 0.1, width: 0.5, height: 0.1}\n";
  const std::vector<BadCase> cases{
      {"  - {type: wall, x: 1}", {"test.yaml", "obstacles[1]", "unknown type 'wall'", "bar, beam, gap, step, pallet"}},
      {"  - {type: bar, x: 1, length: 0.1, width: 0.5, hieght: 0.1}", {"obstacles[1]", "unknown key 'hieght'", "height"}},
      {"  - {type: bar, x: 1, length: -0.1, width: 0.5, height: 0.1}", {"obstacles[1]", "length", "> 0"}},
      {"  - {type: gap, x: 1, length: 0.1, width: 0.0, depth: 0.1}", {"obstacles[1]", "width", "> 0"}},
      {"  - {type: gap, x: 1, length: 0.1, width: 0.5}", {"obstacles[1]", "missing key 'depth'", "length, width, depth"}},
      {"  - {type: beam, x: 1, length: 0.1, width: 0.5, height: tall}", {"obstacles[1]", "height", "'tall' is not a number"}},
      {"  - {type: beam, x: [1], length: 0.1, width: 0.5, height: 0.1}", {"obstacles[1]", ".x", "expected a number"}},
      {"  - {type: step, x: 1, height: 0}", {"obstacles[1]", "height", "!= 0"}},
      {"  - {x: 1}", {"obstacles[1]", "missing key 'type'", "pallet"}},
      {"  - 3", {"obstacles[1]", "expected a map"}},
      {"  - {type: pallet, x: 1, length: 1.2, width: 0.8, height: 0.1, slats: 2.5, slat_width: 0.1}", {"obstacles[1]", "slats", "integer"}},
      {"  - {type: pallet, x: 1, length: 0.2, width: 0.8, height: 0.1, slats: 3, slat_width: 0.1}", {"obstacles[1]", "slat_width", "<= length"}},
      {"  - {type: step, x: 1, height: 0.1, width: 2}", {"obstacles[1]", "unknown key 'width'", "x, y, yaw, height"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.yaml);
    expectInputError([&] { build(head + c.yaml + "\n"); }, c.fragments);
  }
  // The first obstacle's index too.
  expectInputError([] { build("extent: [0, 0, 1, 1]\nobstacles: [{type: bar, x: 0}]"); },
                   {"obstacles[0]", "missing key 'length'"});
}

TEST(Scenario, BadTopLevel) {
  expectInputError([] { build("extent: [0, 0, 1, 1]\nrez: 0.1"); },
                   {"test.yaml", "unknown key 'rez'", "resolution, extent, ground, obstacles"});
  expectInputError([] { build("resolution: 0.02"); }, {"missing key 'extent'"});
  expectInputError([] { build("extent: [0, 0, 1]"); }, {"extent", "4 numbers"});
  expectInputError([] { build("extent: [1, 0, 0, 1]"); }, {"x_max > x_min"});
  expectInputError([] { build("extent: [0, 0, 1, 1]\nresolution: 0"); }, {"resolution"});
  expectInputError([] { build("extent: [0, 0, 1, 1]\nresolution: abc"); }, {"resolution"});
  expectInputError([] { build("extent: [0, 0, 1, 1]\nobstacles: {type: bar}"); },
                   {"obstacles must be a list"});
  expectInputError([] { build("[1, 2]"); }, {"expected a YAML map"});
  // 100 m x 100 m at 2 cm = 25e6 cells.
  expectInputError([] { build("extent: [0, 0, 100, 100]"); },
                   {"5000 x 5000", "limit 4e+06", "coarser resolution"});
  // Just inside the limit: 2000 x 2000.
  EXPECT_EQ(build("extent: [0, 0, 40, 40]")->data().size(), 4000000u);
}

TEST(Scenario, FileErrors) {
  const fs::path d = scratchDir("scenario_files");
  expectInputError([&] { loadScenario(d / "nope.yaml"); }, {"nope.yaml", "No such file"});
  writeText(d / "bad.yaml", "extent: [0, 0, 1, 1\nobstacles: {\n");
  expectInputError([&] { loadScenario(d / "bad.yaml"); }, {"bad.yaml", "not valid YAML"});
  writeText(d / "idx.yaml", "extent: [0, 0, 1, 1]\nobstacles:\n  - {type: bar, x: 0}\n");
  expectInputError([&] { loadScenario(d / "idx.yaml"); }, {"idx.yaml", "obstacles[0]", "length"});
  writeText(d / "ok.yaml", "extent: [0, 0, 1, 1]\n");
  EXPECT_EQ(loadScenario(d / "ok.yaml")->cols(), 50);
  fs::remove_all(d);
}

TEST(Scenario, GapExampleLoads) {
  const auto m = loadScenario(examplesDir() / "scenario_gaps.yaml");
  EXPECT_NEAR(m->findHeight(0.0, 0.0), 0.0, 1e-12);  // robot start
  EXPECT_NEAR(m->findHeight(0.9, 0.0), 0.0, 1e-12);
  for (int k = 0; k < 10; ++k) {
    SCOPED_TRACE(k);
    const double x0 = 1.0 + 0.3 * k;
    EXPECT_NEAR(m->findHeight(x0 + 0.1, 0.9), 0.15, 1e-12);   // beam centre, near the wall
    EXPECT_NEAR(m->findHeight(x0 + 0.02, -0.5), 0.15, 1e-12);
    EXPECT_NEAR(m->findHeight(x0 + 0.18, 0.0), 0.15, 1e-12);
    if (k < 9) {
      EXPECT_NEAR(m->findHeight(x0 + 0.25, 0.3), 0.0, 1e-12);  // gap middle
    }
  }
  EXPECT_EQ(countRuns(*m, m->rows() / 2, 0.15), 10);
  EXPECT_EQ(countAt(*m, 0.15), 10 * 10 * m->rows());  // each beam 10 cells along x
  EXPECT_NEAR(m->findHeight(4.5, 0.0), 0.0, 1e-12);
}

TEST(Scenario, BeamExampleLoads) {
  const auto m = loadScenario(examplesDir() / "scenario_beams.yaml");
  EXPECT_NEAR(m->findHeight(0.0, 0.0), 0.0, 1e-12);
  double top_min = 1, top_max = 0;
  int beams = 0;
  // Along y = 0 the beams appear as separate raised runs.
  const int i0 = static_cast<int>(std::lround((0.0 - m->y0()) / m->resolution()));
  bool prev = false;
  for (int j = 0; j < m->cols(); ++j) {
    const double z = m->at(i0, j);
    const bool on = z > 0.0;
    if (on) top_min = std::min(top_min, z), top_max = std::max(top_max, z);
    beams += on && !prev;
    prev = on;
  }
  EXPECT_EQ(beams, 7);
  // 20 x 120 x 15 cm beams lying flat (15 cm high) or on edge (20 cm high).
  EXPECT_NEAR(top_min, 0.15, 1e-12);
  EXPECT_NEAR(top_max, 0.20, 1e-12);
  // Beams lie between 1.0 and 5.5 m: about 10 s at 0.4 m/s.
  for (int j = 0; j < m->cols(); ++j) {
    for (int i = 0; i < m->rows(); ++i) {
      if (m->at(i, j) > 0.0) {
        EXPECT_GT(m->cellX(j), 0.9);
        EXPECT_LT(m->cellX(j), 5.5);
      }
    }
  }
}

// ---- CSV -----------------------------------------------------------------------------------

TEST(HeightmapCsv, RoundTrip) {
  const fs::path d = scratchDir("csv_round_trip");
  HeightMap m(0.0, 0.0, 0.04, 4, 7);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uz(-1.0, 1.0);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 7; ++j) m.at(i, j) = uz(rng) / 3.0;
  }
  m.at(0, 0) = 0.0;
  m.at(1, 1) = -1e-300;
  m.at(2, 2) = 98.76543210987654;  // heights are bounded to [-100, 100] m
  writeHeightmapCsv(m, d / "m.csv");
  const auto r = loadHeightmapCsv(d / "m.csv", 0.04);
  ASSERT_EQ(r->rows(), 4);
  ASSERT_EQ(r->cols(), 7);
  EXPECT_EQ(r->data(), m.data());  // bit-exact
  EXPECT_EQ(r->x0(), 0.0);
  EXPECT_EQ(r->y0(), 0.0);
  EXPECT_EQ(r->resolution(), 0.04);
  // Rows are y: value at row 1, column 3 sits at (3 res, 1 res).
  EXPECT_DOUBLE_EQ(r->findHeight(0.12, 0.04), m.at(1, 3));
  // Hand-written file with spaces, CRLF and a trailing blank line.
  writeText(d / "h.csv", "0, 1 ,2\r\n3,4,5\r\n\r\n");
  const auto h = loadHeightmapCsv(d / "h.csv", 0.1);
  EXPECT_EQ(h->rows(), 2);
  EXPECT_EQ(h->cols(), 3);
  EXPECT_EQ(h->at(1, 2), 5.0);
  EXPECT_NEAR(h->findHeight(0.1, 0.05), 2.5, 1e-12);
  fs::remove_all(d);
}

TEST(HeightmapCsv, BadInputs) {
  const fs::path d = scratchDir("csv_bad");
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"1,2,3\n4,5\n", {"line 2", "2 values", "3"}},
      {"1,2\nnan,4\n", {"line 2", "column 1", "nan"}},
      {"1,2\n3,inf\n", {"line 2", "column 2"}},
      {"1,,2\n3,4,5\n", {"line 1", "column 2"}},
      {"", {"empty"}},
      {"\n\n", {"empty"}},
      {"1,2\n\n3,4\n", {"line 2", "empty"}},
      {"1,2,3\n", {"1 x 3", "2 x 2"}},
      {"x,y\n1,2\n", {"line 1", "'x' is not a number"}},
  };
  int k = 0;
  for (const auto& [text, frags] : cases) {
    SCOPED_TRACE(text);
    const fs::path p = d / ("c" + std::to_string(k++) + ".csv");
    writeText(p, text);
    auto f = frags;
    f.push_back(p.filename().string());
    expectInputError([&] { loadHeightmapCsv(p, 0.02); }, f);
  }
  expectInputError([&] { loadHeightmapCsv(d / "missing.csv", 0.02); },
                   {"missing.csv", "No such file"});
  writeText(d / "ok.csv", "1,2\n3,4\n");
  expectInputError([&] { loadHeightmapCsv(d / "ok.csv", 0.0); }, {"resolution"});
  fs::remove_all(d);
}

}  // namespace
}  // namespace trotlab
