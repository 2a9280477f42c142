#pragma once
// Simbody side of the model (include only from .cpp files of models/ and sim/).
// Builds the Simbody tree of a RobotDescription into any matter subsystem.
#include <Simbody.h>

#include <array>

#include "models/model.hpp"

namespace trotlab {

/// The mobilised bodies of one robot in a matter subsystem.
struct RobotBodies {
  SimTK::MobilizedBody trunk;  ///< Free mobilizer on Ground
  std::array<SimTK::MobilizedBody, kNumJoints> links;  ///< Pin mobilizers, trotlab order
  std::array<SimTK::MobilizedBodyIndex, kNumLegs> foot_bodies;
  std::array<SimTK::Vec3, kNumLegs> p_LF;  ///< foot centres in their body frames
};

/// Adds trunk (Free) then legs LF, RF, LH, RH (HAA, HFE, KFE Pins) so that u follows
/// trotlab's order: u[0:6] base, u[6 + 3 leg + j] joints.
RobotBodies addRobotBodies(const RobotDescription& desc, SimTK::SimbodyMatterSubsystem& matter);

/// Sets F to the gravity forces (magnitude g along -z of Ground) on every body of the robot.
void calcGravityBodyForces(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                           double g, SimTK::Vector_<SimTK::SpatialVec>& F);

/// Writes x into a Simbody state (q: quaternion, position, joints; u as given).
void setSimbodyState(const RobotState& x, SimTK::State& state);

/// A Simbody system holding one robot under gravity (the model's and the plant's). The
/// subsystem handles live as long as the system (the contact subsystems keep references to them).
struct RobotSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity{forces, matter, -SimTK::ZAxis, kGravity};
  RobotBodies bodies;
  explicit RobotSystem(const RobotDescription& desc) : bodies(addRobotBodies(desc, matter)) {
    system.realizeTopology();
  }
};

struct Model::Impl : RobotSystem {
  using RobotSystem::RobotSystem;
  // Foot bodies and stations, for Simbody station queries (tests compare with them).
  SimTK::Array_<SimTK::MobilizedBodyIndex> foot_index;
  SimTK::Array_<SimTK::Vec3> foot_station;
};

struct Data::Impl {
  SimTK::State state;
};

/// The Simbody state of the state set (setState), realised through Velocity: for the
/// Simbody-backed queries (kinetic energy, forward dynamics) and the tests' references.
const SimTK::State& realizeSimbodyState(const Model& model, const Data& data);

inline SimTK::Vec3 toSimTK(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 toEigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

}  // namespace trotlab
