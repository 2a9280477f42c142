#pragma once
// Basic types shared by every layer: Eigen aliases, leg and joint names, wrenches.
#include <array>
#include <cmath>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace trotlab {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Vec18 = Eigen::Matrix<double, 18, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat18 = Eigen::Matrix<double, 18, 18>;
using Mat12x18 = Eigen::Matrix<double, 12, 18>;
using Quat = Eigen::Quaterniond;

inline constexpr int kNumLegs = 4;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kNumJoints = kNumLegs * kJointsPerLeg;  // 12
inline constexpr int kNumBaseDofs = 6;
inline constexpr int kNumDofs = kNumBaseDofs + kNumJoints;  // 18
inline constexpr int kNumBodies = 1 + kNumJoints;  // trunk and links: 13

/// Legs in trotlab order (everywhere: arrays, CSV columns, joint vectors).
enum Leg : int { LF = 0, RF = 1, LH = 2, RH = 3 };
inline constexpr std::array<std::string_view, kNumLegs> kLegNames{"LF", "RF", "LH", "RH"};
inline constexpr std::array<std::string_view, kJointsPerLeg> kJointNames{"HAA", "HFE", "KFE"};

/// The cross-product matrix: skew(a) b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

/// Rotation about World z by `yaw` (the horizontal frame H's R_WH).
inline Mat3 calcYawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
}

/// The heading of a rotation R_WB: the yaw of its ZYX angles [rad].
inline double calcYaw(const Mat3& R_WB) { return std::atan2(R_WB(1, 0), R_WB(0, 0)); }

inline constexpr bool isFront(int leg) { return leg == LF || leg == RF; }
inline constexpr bool isLeft(int leg) { return leg == LF || leg == LH; }

/// Standard gravity [m/s^2] (magnitude); gravity points along -z of World.
inline constexpr double kGravity = 9.81;

/// A wrench [force; moment] with an explicit reference point and axes given by its producer.
/// trotlab's trunk wrenches (w_l, w_MPC, w_d) are all in World axes about the robot CoM,
/// so that (5.27) w_d = w_MPC + w_l adds like with like.
struct Wrench {
  Vec3 force = Vec3::Zero();   ///< [N]
  Vec3 moment = Vec3::Zero();  ///< [N m]
  Vec6 stacked() const {
    Vec6 w;
    w << force, moment;
    return w;
  }
};

}  // namespace trotlab
