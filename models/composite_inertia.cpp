#include "models/composite_inertia.hpp"

namespace trotlab {

CompositeInertia calcCompositeInertia(const Model& model, const Data& data) {
  CompositeInertia c;
  c.p_WC = data.p_WC;
  for (const BodyKinematics& b : calcBodyKinematics(model, data)) {
    const Vec3 r = b.p_WBcm - data.p_WC;
    Mat3 S;
    S << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
    c.I_C_W += b.I_Bcm_W + b.mass * S.transpose() * S;
    c.mass += b.mass;
  }
  return c;
}

}  // namespace trotlab
