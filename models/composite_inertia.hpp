#pragma once
// The robot's composite (centroidal) rigid-body inertia at a given pose: the single rigid body
// of the MPC's prediction model (5.4.2) and of the reduced plant.
#include "models/model.hpp"

namespace trotlab {

struct CompositeInertia {
  double mass = 0.0;            ///< total mass [kg]
  Vec3 p_WC = Vec3::Zero();     ///< robot CoM in World [m]
  Mat3 I_C_W = Mat3::Zero();    ///< inertia about the robot CoM, World axes [kg m^2]
};

/// Sums every body's central inertia shifted to the robot CoM (parallel-axis theorem):
///   I_C = sum_b R_b I_b R_b^T + m_b [r_b]x^T [r_b]x,  r_b = p_WBcm - p_WC.
/// At the state already set (setState).
CompositeInertia calcCompositeInertia(const Model& model, const Data& data);

}  // namespace trotlab
