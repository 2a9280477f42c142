#include "control/trunk/pd_trunk_controller.hpp"

#include <cmath>

namespace trotlab {

namespace {

// [R_d R^T]x^-1 of (2.16), taken as the exact rotation vector of R_d R^T.
Vec3 orientationError(const Mat3& R_d, const Mat3& R) {
  const Eigen::AngleAxisd aa(R_d * R.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

PdTrunkController::PdTrunkController(const TrunkPdSettings& settings, double mass,
                                     const Mat3& I_B, double com_height)
    : s_(settings),
      mass_(mass),
      I_B_(I_B),
      ref_(settings.max_position_error, settings.height_time_constant, com_height) {}

TrunkCommand PdTrunkController::calcCommand(const TrunkContext& c) {
  TrunkCommand cmd;
  cmd.w_d = calcWrench(c, c.dt, c.gravity_compensation);
  cmd.source = 0;
  return cmd;
}

Wrench PdTrunkController::calcWrench(const TrunkContext& c, double dt, bool gravity) {
  const ControllerInput& in = *c.in;
  const Data& data = *c.data;
  const Mat3& R_WB = c.R_WB;
  const Mat3& R_WH = c.R_WH;
  const Vec3 v_d_W = R_WH * (in.walking ? Vec3(in.command.v_H.x(), in.command.v_H.y(), 0.0)
                                        : Vec3::Zero());
  const double yaw_rate = in.walking ? in.command.yaw_rate : 0.0;
  ref_.advance(dt, v_d_W, yaw_rate, c.ground, c.height_lo, c.height_hi, data.p_WC);
  const Vec3 e_p = R_WH.transpose() * (ref_.getPosition() - data.p_WC);
  const Vec3 e_v = R_WH.transpose() * (v_d_W - data.v_WC);
  const Vec3 rdd_H(s_.kp_xy * e_p.x() + s_.kd_xy * e_v.x(),
                   s_.kp_xy * e_p.y() + s_.kd_xy * e_v.y(),
                   s_.kp_z * e_p.z() + s_.kd_z * e_v.z());  // (2.15)
  const Vec3 e_R = R_WH.transpose() * orientationError(calcYawRotation(ref_.getYaw()), R_WB);
  const Vec3 e_w = R_WH.transpose() * (Vec3(0, 0, yaw_rate) - in.x.u.head<3>());
  const Vec3 wd_H(s_.kp_rp * e_R.x() + s_.kd_rp * e_w.x(),
                  s_.kp_rp * e_R.y() + s_.kd_rp * e_w.y(),
                  s_.kp_yaw * e_R.z() + s_.kd_yaw * e_w.z());  // (2.16)
  Wrench w;
  w.force = mass_ * (R_WH * rdd_H);
  if (gravity) w.force.z() += mass_ * kGravity;  // GC
  w.moment = R_WB * I_B_ * R_WB.transpose() * (R_WH * wd_H);
  return w;
}

}  // namespace trotlab
