#pragma once
// A quadruped as plain data, parsed from URDF: trunk, 4 legs x 3 revolute joints, feet.
// Links joined by fixed joints are merged into their mobile parent (mass, CoM and inertia
// combined; collision spheres moved into the parent frame).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace trotlab {

/// Mass, CoM and inertia about the CoM, all in the body frame [kg, m, kg m^2].
struct MassProps {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia_com = Mat3::Zero();
  /// Inertia about the body-frame origin (parallel-axis shift).
  Mat3 inertiaAboutOrigin() const;
  /// Combination of this and `other`, where `other` is given in a frame at pose X_AB.
  MassProps combinedWith(const MassProps& other, const Eigen::Isometry3d& X_AB) const;
};

struct JointDesc {
  std::string name;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint (child) frame in parent body
  Vec3 axis_J = Vec3::UnitZ();  ///< rotation axis, in the joint frame (unit)
  double lower = 0.0, upper = 0.0;  ///< [rad]
  double effort = 0.0;              ///< [N m]
  double velocity = 0.0;            ///< [rad/s]
};

struct LegDesc {
  std::array<JointDesc, kJointsPerLeg> joints;      ///< HAA, HFE, KFE in chain order
  std::array<std::string, kJointsPerLeg> links;     ///< child body of each joint
  std::array<MassProps, kJointsPerLeg> bodies;      ///< merged mass properties per body
  Vec3 p_LF = Vec3::Zero();  ///< foot centre F in the lower-leg (KFE child) body frame L
  double foot_radius = 0.0;  ///< [m]
  std::string foot_link;     ///< the link that carries the foot
  std::string foot_source;   ///< how the foot was found (sphere collision, sidecar, far end)
  std::array<std::vector<std::string>, kJointsPerLeg> folded;  ///< links fixed to each body
  Vec3 q_nominal = Vec3::Zero();  ///< nominal standing pose (sidecar YAML or derived)
};

/// A box primitive of a link (visual or collision geometry), for drawing.
struct BoxShape {
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();  ///< box centre frame in the body
  Vec3 size = Vec3::Zero();                                 ///< full side lengths [m]
};

struct RobotDescription {
  std::string name;
  std::filesystem::path urdf_path;
  std::string trunk_link;
  std::vector<std::string> trunk_links;  ///< the trunk link and the links fixed to it
  MassProps trunk;
  /// The trunk's box primitives (visual ones, else collision ones; links fixed to it
  /// included); empty when the URDF has none (the replay then draws the inertia's box).
  std::vector<BoxShape> trunk_boxes;
  std::array<LegDesc, kNumLegs> legs;  ///< LF, RF, LH, RH
  bool nominal_from_sidecar = false;

  double totalMass() const;
  double legMass(int leg) const;
  /// Joint name "LF_HAA" style, in trotlab's order (leg-major).
  std::string jointLabel(int joint) const;
};

/// Resolves --robot: a shipped model name ("hyq", "hyqreal") or a path to a URDF file.
std::filesystem::path findRobotUrdf(const std::string& name_or_path);

/// Names of the shipped models.
std::vector<std::string> shippedRobotNames();

/// Parses and checks a URDF quadruped (InputError on anything it cannot use).
RobotDescription loadRobotDescription(const std::filesystem::path& urdf_path);

}  // namespace trotlab
