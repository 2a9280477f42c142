#pragma once
// The full plant: the robot's floating-base multibody dynamics (Simbody) with the foot-terrain
// contact law of sim/contact_law.hpp, integrated with fixed semi-implicit Euler steps of
// plant.time_step (see ARCHITECTURE.md for the choice).
#include "sim/plant.hpp"

namespace trotlab {

class SimbodyPlant final : public Plant {
 public:
  SimbodyPlant(std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain,
               PlantSettings settings);
  ~SimbodyPlant() override;

  void reset(const RobotState& x0) override;
  int applyControl(const ControllerOutput& out) override { return setJointTorques(out.tau); }
  /// Joint torques held (zero-order hold) until the next call [N m]; clipped to the URDF
  /// effort limits. Returns how many were clipped.
  int setJointTorques(const Vec12& tau);
  void setExternalForce(const Vec3& f_W) override { f_ext_ = f_W; }
  /// Integrates over `duration` with fixed steps (duration / time_step rounded up).
  void advance(double duration) override;
  void setGravity(bool on) override;

  double getTime() const override { return time_; }
  RobotState getState() const override;
  const std::array<FootContact, kNumLegs>& getContacts() const override { return contacts_; }
  const Vec12& getAppliedTorques() const override { return tau_; }
  Vec6 calcMomentum() const override;
  Vec3 calcCenterOfMass() const override;
  bool isFinite() const override;
  const PlantSettings& settings() const { return settings_; }
  /// Kinetic + gravitational potential energy [J] (contact springs excluded).
  double calcMechanicalEnergy() const;
  /// Energy stored in the contact springs [J].
  double calcContactEnergy() const;

  struct Impl;

 private:
  void step(double h);
  PlantSettings settings_;
  std::unique_ptr<Impl> impl_;
  double time_ = 0.0;
  Vec12 tau_ = Vec12::Zero();
  Vec3 f_ext_ = Vec3::Zero();
  double gravity_ = kGravity;
  std::array<FootContact, kNumLegs> contacts_;
  std::array<Vec3, kNumLegs> anchor_;
};

}  // namespace trotlab
