#include "terrain/heightmap.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace trotlab {

namespace {
// Maximum cells the constructor accepts (memory guard only; scenarios limit themselves to
// kMaxScenarioCells, terrain/scenario.hpp).
constexpr double kMaxCells = 1e9;
// Rounding margin in cells for the border test.
constexpr double kBorderEps = 1e-9;

// Clamps the grid coordinate f onto [0, n - 1] and splits it into a patch index in
// [0, n - 2] and the offset t in [0, 1]. `out` (slope 0 across the border) only beyond a
// rounding margin, so the border centres themselves keep the slope of their patch.
inline void split(double f, int n, int& idx, double& t, bool& out) {
  const double hi = n - 1;
  out = false;
  if (!(f > 0.0)) {
    out = f < -kBorderEps;
    f = 0.0;
  } else if (f >= hi) {
    out = f > hi + kBorderEps;
    f = hi;
  }
  idx = static_cast<int>(f);
  if (idx > n - 2) idx = n - 2;
  t = f - idx;
}
}  // namespace

HeightMap::HeightMap(double x0, double y0, double resolution, int rows, int cols, double z)
    : x0_(x0), y0_(y0), res_(resolution), inv_res_(0.0), rows_(rows), cols_(cols) {
  require(std::isfinite(x0) && std::isfinite(y0),
          "HeightMap: origin (" + fmt(x0) + ", " + fmt(y0) + ") m must be finite");
  require(std::isfinite(resolution) && resolution > 0.0,
          "HeightMap: resolution = " + fmt(resolution) + " m must be finite and > 0");
  require(rows >= 2 && cols >= 2, "HeightMap: " + std::to_string(rows) + " x " +
                                      std::to_string(cols) +
                                      " cells; at least 2 x 2 are needed for interpolation");
  require(static_cast<double>(rows) * cols <= kMaxCells,
          "HeightMap: " + std::to_string(rows) + " x " + std::to_string(cols) +
              " cells is more than " + fmt(kMaxCells));
  require(std::isfinite(z), "HeightMap: initial height " + fmt(z) + " m must be finite");
  inv_res_ = 1.0 / res_;
  z_.assign(static_cast<std::size_t>(rows) * cols, z);
}

HeightMap::Patch HeightMap::findPatch(double x, double y) const {
  Patch p;
  int i, j;
  split((x - x0_) * inv_res_, cols_, j, p.tx, p.out_x);
  split((y - y0_) * inv_res_, rows_, i, p.ty, p.out_y);
  p.k = static_cast<std::size_t>(i) * cols_ + j;
  return p;
}

double HeightMap::findHeight(double x, double y) const {
  if (std::isnan(x) || std::isnan(y)) return std::numeric_limits<double>::quiet_NaN();
  const Patch p = findPatch(x, y);
  const double* z = z_.data() + p.k;
  const double z00 = z[0], z01 = z[1], z10 = z[cols_], z11 = z[cols_ + 1];
  const double a = z00 + p.tx * (z01 - z00);  // along x on row i
  const double b = z10 + p.tx * (z11 - z10);  // along x on row i + 1
  return a + p.ty * (b - a);
}

Vec3 HeightMap::findNormal(double x, double y) const {
  if (std::isnan(x) || std::isnan(y)) {
    return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const Patch p = findPatch(x, y);
  const double* z = z_.data() + p.k;
  const double z00 = z[0], z01 = z[1], z10 = z[cols_], z11 = z[cols_ + 1];
  const double dzdx =
      p.out_x ? 0.0 : ((1.0 - p.ty) * (z01 - z00) + p.ty * (z11 - z10)) * inv_res_;
  const double dzdy =
      p.out_y ? 0.0 : ((1.0 - p.tx) * (z10 - z00) + p.tx * (z11 - z01)) * inv_res_;
  return Vec3(-dzdx, -dzdy, 1.0).normalized();
}

}  // namespace trotlab
