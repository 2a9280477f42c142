#pragma once
// A heightmap terrain: a regular grid of heights in World (x, y), bilinear in between.
// Outside the grid the border value continues. Used by the plant (foot contact) and by the
// controller (foothold evaluation, 4.2).
#include <string>
#include <vector>

#include "terrain/terrain.hpp"

namespace trotlab {

class HeightMap final : public Terrain {
 public:
  /// rows x cols cells of size `resolution` [m]; cell (i, j) has its centre at
  /// (x0 + j * res, y0 + i * res); heights row-major, initialised to `z`.
  /// InputError unless resolution > 0, rows, cols >= 2 and x0, y0, resolution, z finite.
  HeightMap(double x0, double y0, double resolution, int rows, int cols, double z = 0.0);

  /// Bilinear interpolation of the cell-centre heights; outside the centres' rectangle the
  /// coordinate is clamped onto it (border value continues). NaN in -> NaN out.
  /// No allocation; O(1).
  double findHeight(double x, double y) const override;
  /// normalize(-dz/dx, -dz/dy, 1) of the same bilinear surface (unit, z > 0). Where a
  /// coordinate is clamped (outside the grid) its slope is 0. On a cell border the cell on
  /// the +x / +y side is used (the bilinear gradient jumps there; the height does not).
  Vec3 findNormal(double x, double y) const override;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double resolution() const { return res_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  /// Centre of column j / row i [m].
  double cellX(int j) const { return x0_ + j * res_; }
  double cellY(int i) const { return y0_ + i * res_; }
  /// Last cell centre in x / y [m].
  double xLast() const { return cellX(cols_ - 1); }
  double yLast() const { return cellY(rows_ - 1); }
  double& at(int i, int j) { return z_[static_cast<std::size_t>(i) * cols_ + j]; }
  double at(int i, int j) const { return z_[static_cast<std::size_t>(i) * cols_ + j]; }
  const std::vector<double>& data() const { return z_; }

 private:
  /// Cell of the bilinear patch holding (x, y) and the offsets inside it; `out_*` tells
  /// whether the coordinate was clamped from outside the grid.
  struct Patch {
    std::size_t k;  ///< index of the patch's lower-left centre
    double tx, ty;
    bool out_x, out_y;
  };
  Patch findPatch(double x, double y) const;

  double x0_, y0_, res_, inv_res_;
  int rows_, cols_;
  std::vector<double> z_;
};

}  // namespace trotlab
