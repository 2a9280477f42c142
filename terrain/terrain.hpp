#pragma once
// Terrain as the simulation plant and the controller see it: height and normal at (x, y).
#include <memory>

#include "core/types.hpp"

namespace trotlab {

class Terrain {
 public:
  virtual ~Terrain() = default;
  /// Ground height at (x, y) in World [m].
  virtual double findHeight(double x, double y) const = 0;
  /// Unit surface normal at (x, y), pointing out of the ground.
  virtual Vec3 findNormal(double x, double y) const = 0;
};

/// Flat horizontal ground at height z0.
class FlatTerrain final : public Terrain {
 public:
  explicit FlatTerrain(double z0 = 0.0) : z0_(z0) {}
  double findHeight(double, double) const override { return z0_; }
  Vec3 findNormal(double, double) const override { return Vec3::UnitZ(); }

 private:
  double z0_;
};

}  // namespace trotlab
