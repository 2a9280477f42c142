#pragma once
// The reduced plant: the MPC's own prediction model (5.4.2) as a plant. One rigid body with
// the robot's total mass and its composite inertia at the nominal standing pose
// (calcCompositeInertia), rigidly attached to the trunk frame; legs without mass:
//   - a foot not in contact follows the controller's joint references exactly,
//     q(t) = q_d + qd_d s + qdd_d s^2 / 2 (s = time since the tick), placed by the trunk's
//     current pose; when it reaches the terrain it touches there (CVODE root finding);
//   - a foot in contact stays where it touched; if the controller has given it to the
//     torque mapper (stance), the ground pushes it with the force its stance torques command
//     through a massless leg (ControllerOutput::F_c: the mapper's F_d and the stance
//     impedance's share) through the contact law of sim/contact_law.hpp (no pulling,
//     friction cone), scaled down where the joint torques that carry it through the leg
//     would exceed the URDF effort limits (as the full plant clips them); if not, with nothing,
//     and it leaves the ground when its reference rises above the terrain (root finding).
// So contact is decided by the terrain, not by the gait schedule. Joint angles for the
// controller come from the references (free feet) or the inverse kinematics of the contact
// point (feet in contact). The controller's zero-order hold is honoured exactly: CVODE
// integrates each tick from its start and is reinitialised at every change of the held
// input and at every touchdown or lift-off.
//
// The body is the robot's CoM with the trunk's orientation: the trunk origin the controller
// sees is placed so that the CoM its full model computes from the joint angles is the body's.
// Equations (state: CoM c, orientation quaternion q_WB, CoM velocity v, body rate w_B):
//   m dv/dt = sum_i F_i + f_ext + m g
//   I_B dw_B/dt = R^T (sum_i (p_i - c) x F_i + (p_push - c) x f_ext) - w_B x I_B w_B
//   dq/dt = q (0, w_B) / 2,  dc/dt = v
// with p_i the foot sphere centres (where the full plant applies its contact forces too).
// Between two events (a tick's start, a touchdown, a lift-off) the forces are constant and
// the feet in contact stay, so two parts are closed form: the CoM, with constant
// acceleration, and the contact forces' angular impulse about it, whose moment is
// polynomial in time. CVODE integrates the rest: the attitude q_WB, driven by
// w_B = I_B^-1 R^T L_W with L_W = R I_B w_B the angular momentum about the CoM (Euler's
// equation above is dL_W/dt = the moment), and the push's angular impulse, whose arm turns
// with the trunk. The attitude is integrated relative to a closed-form prediction,
// q_WB = q_pred dq: q_pred turns with the body rate's Taylor series at the segment's start
// to second order (from Euler's equation and its time derivative), so CVODE integrates
// only what the series misses, which grows with the fourth power of the time since the
// segment's start; a restart at each hold then usually takes one step.
#include "sim/plant.hpp"

namespace trotlab {

class SrbPlant final : public Plant {
 public:
  SrbPlant(std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain,
           PlantSettings settings);
  ~SrbPlant() override;

  void reset(const RobotState& x0) override;
  /// Returns how many joint torques of the stance legs were over their limits.
  int applyControl(const ControllerOutput& out) override;
  void setExternalForce(const Vec3& f_W) override { f_ext_ = f_W; }
  void advance(double duration) override;
  void setGravity(bool on) override { gravity_ = on ? kGravity : 0.0; }

  double getTime() const override { return time_; }
  RobotState getState() const override { return x_; }
  const std::array<FootContact, kNumLegs>& getContacts() const override { return contacts_; }
  const Vec12& getAppliedTorques() const override { return tau_; }
  Vec6 calcMomentum() const override;
  Vec3 calcCenterOfMass() const override;
  bool isFinite() const override;

  /// The rigid body's inertia about its CoM in trunk axes [kg m^2] and the CoM in trunk
  /// coordinates at the nominal pose [m].
  const Mat3& getInertia() const { return I_B_; }
  double getMass() const { return mass_; }
  const Vec3& getCenterOfMassInTrunk() const { return p_BC_; }
  /// Body angular velocity [rad/s] (trunk axes).
  Vec3 getBodyAngularVelocity() const;
  /// Statistics since reset: CVODE's internal steps and the trunk placement's passes.
  long getStepCount() const { return steps_; }
  long getPlacementPasses() const { return passes_; }

  struct Cvode;  ///< the CVODE memory, vectors and solvers

 private:
  friend struct SrbRhs;
  enum class Foot { Free, Touching };
  /// The reference foot centre of `leg` at time t for the body state y (13 values).
  Vec3 calcReferenceFootCentre(int leg, double t, const double* y) const;
  /// The same for the CoM c and the attitude R.
  Vec3 calcReferenceFootCentre(int leg, double t, const Vec3& c, const Mat3& R) const;
  /// Signed distance of a sphere bottom at centre c above the terrain under it [m].
  double calcClearance(const Vec3& c, int leg) const;
  /// The body state (13 values) at time t of the current segment from CVODE's attitude
  /// state y_rot and the segment's closed-form parts.
  void calcBodyState(double t, const double* y_rot, double* y) const;
  /// Net force on the body: held contact forces, push and gravity [N].
  Vec3 calcNetForce() const;
  /// The CoM at time t of the current segment (closed form) [m].
  Vec3 calcCenterOfMassAt(double t) const;
  /// The contact forces' angular impulse about the CoM over the first s seconds of the
  /// current segment, in closed form [N m s].
  Vec3 calcContactAngularImpulse(double s) const;
  /// The segment's attitude prediction from its initial state y_ and its held forces (n_seg_,
  /// f_seg_, f_ext_, r_BC_: set those first): the body rate's Taylor series to second order
  /// (Euler's equation and its time derivative).
  void updateAttitudePrediction();
  /// The predicted attitude at time t of the current segment, q_0 (1, phi/2) / |(1, phi/2)|
  /// with phi cubic in time, and its exact body rate w_pred [rad/s].
  Quat calcPredictedAttitude(double t, Vec3& w_pred) const;
  /// q_WB at time t of the current segment from CVODE's state (q_WB = q_pred dq).
  Quat calcAttitude(double t, const double* y_rot) const;
  /// w_B at time t of the current segment from CVODE's state y_rot (dq, the angular
  /// momentum without the contact impulse) and R = R(q_WB).
  Vec3 calcBodyRate(double t, const double* y_rot, const Mat3& R) const;
  void calcAttitudeRhs(double t, const double* y_rot, double* ydot) const;
  void calcRoots(double t, const double* y_rot, double* g) const;
  /// Switches feet whose reference crossed the terrain at the state y (tick start or root).
  void updateFeet(double t, const double* y, bool only_roots, const int* roots);
  /// Scales a stance foot's force so that the joint torques carrying it stay within the
  /// effort limits; returns how many joints were over.
  int clipToEffortLimits(int leg);
  /// J = d p_BF / dq of `leg` at the joint state x_.q (stored for the feet that were in
  /// contact at the last joint update).
  Mat3 calcFootJacobianAtJointState(int leg) const;
  /// r_BC_, v_BC_ at joint angles q and speeds qd.
  void calcCenterOfMassInTrunk(const Vec12& q, const Vec12& qd);
  /// x_, contacts_, tau_ from the body state and the feet; `joints` false: the joint state
  /// of the feet in contact is kept (same time, only the commanded forces changed).
  void updateOutputs(bool joints);

  PlantSettings settings_;
  std::unique_ptr<Cvode> cvode_;
  double mass_ = 0.0;
  Mat3 I_B_ = Mat3::Identity(), I_B_inv_ = Mat3::Identity();
  Vec3 p_BC_ = Vec3::Zero();  ///< composite CoM in trunk coordinates at the nominal pose
  /// The CoM relative to the trunk origin (trunk axes) at the current joint state as the
  /// full model places it, and its rate: the reported trunk origin is c - R r_BC.
  Vec3 r_BC_ = Vec3::Zero(), v_BC_ = Vec3::Zero();
  Vec3 p_BT_ = Vec3::Zero();  ///< trunk link's own CoM (where pushes act), trunk coordinates
  double gravity_ = kGravity;
  double time_ = 0.0;  ///< start of the current segment (between advances: now)
  std::array<double, 13> y_{};  ///< body state at time_ (layout of calcBodyState)
  Vec3 a_seg_ = Vec3::Zero();   ///< CoM acceleration over the current segment [m/s^2]
  /// Over the current segment: sum_i a_i x F_i [N m] and sum_i F_i [N] of the feet in contact.
  Vec3 n_seg_ = Vec3::Zero(), f_seg_ = Vec3::Zero();
  /// The attitude prediction: the segment's initial q_WB, body rate and the cubic's
  /// coefficients (calcPredictedAttitude).
  /// phi(s) = w_seg s + alpha_seg s^2 / 2 + phi3_seg s^3 / 6 [rad/s, rad/s^2, rad/s^3].
  Quat q_seg_ = Quat::Identity();
  Vec3 w_seg_ = Vec3::Zero(), alpha_seg_ = Vec3::Zero(), phi3_seg_ = Vec3::Zero();
  Vec3 f_ext_ = Vec3::Zero();
  // Per foot: contact state, contact point (sphere centre) and its ground normal; the held
  // command of the tick.
  std::array<Foot, kNumLegs> foot_{};
  std::array<Vec3, kNumLegs> anchor_W_{}, normal_W_{};
  std::array<bool, kNumLegs> stance_{};
  std::array<Vec3, kNumLegs> F_cmd_W_{};    ///< commanded ground force on the foot
  std::array<ContactForce, kNumLegs> F_W_{};  ///< the contact law's answer to it
  Vec12 q_ref_ = Vec12::Zero(), qd_ref_ = Vec12::Zero(), qdd_ref_ = Vec12::Zero();
  double t_hold_ = 0.0;  ///< start of the held command
  RobotState x_;
  std::array<Mat3, kNumLegs> J_{};     ///< foot Jacobians at x_.q where has_J_
  std::array<bool, kNumLegs> has_J_{};
  std::array<FootContact, kNumLegs> contacts_;
  Vec12 tau_ = Vec12::Zero();
  long steps_ = 0;
  long passes_ = 0;
  double t_outputs_ = 0.0;  ///< time of x_
};

}  // namespace trotlab
