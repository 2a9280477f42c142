#pragma once
// The simulation plant: the robot's full floating-base dynamics (Simbody) with foot-ground
// contact on a Terrain, integrated with fixed time steps (see ARCHITECTURE.md for the choice).
//
// Contact model, per foot sphere (centre c, radius r) against the terrain below it:
//   penetration d = r - n.(c - p_g) (p_g ground point under c, n its normal),
//   normal force  f_n = max(0, k_n d - d_n v_n)   (v_n = n.v, spring-damper, never pulling),
//   tangential    f_t = -k_t (p_t - a) - d_t v_t  with a stiction anchor a set at touchdown
//                 (p_t, v_t: ground point under the centre and the centre's tangential speed);
//   sliding: the anchor follows so that k_t |p_t - a| <= mu f_n, and f_t is capped at mu f_n.
// The force acts at the sphere centre (a freely rolling ball foot), so the contact stores or
// dissipates all the work it does: it creates no energy (drop-test in tests/test_plant.cpp).
// The anchor spring gives true sticking without a small friction regularisation velocity,
// which is what makes fixed steps of 0.5 ms accurate (stack-notes: regularised Coulomb
// friction forces tiny steps).
#include <array>
#include <memory>

#include "core/settings.hpp"
#include "models/model.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

struct ContactSettings {
  double friction = 0.8;             ///< mu [-]
  double stiffness = 2.0e5;          ///< k_n [N/m]
  double damping = 4.0e2;            ///< d_n [N s/m]
  double tangential_stiffness = 5.0e4;  ///< k_t [N/m]
  double tangential_damping = 2.0e2;    ///< d_t [N s/m]
  template <class V>
  void visit(V& v) {
    v.field("friction", friction, "-", Range::closed(0.0, 3.0), "Coulomb friction mu");
    v.field("stiffness", stiffness, "N/m", Range::closed(1e3, 1e8), "normal stiffness k_n");
    v.field("damping", damping, "N*s/m", Range::closed(0.0, 1e6), "normal damping d_n");
    v.field("tangential_stiffness", tangential_stiffness, "N/m", Range::closed(1e2, 1e8),
            "stiction spring k_t");
    v.field("tangential_damping", tangential_damping, "N*s/m", Range::closed(0.0, 1e6),
            "stiction damping d_t");
  }
};

struct PlantSettings {
  double time_step = 1.0e-3;  ///< [s] fixed integration step (see ARCHITECTURE.md)
  ContactSettings contact;
  template <class V>
  void visit(V& v) {
    v.field("time_step", time_step, "s", Range::closed(1e-5, 2e-3), "integration step");
    contact.visit(v);
  }
};

/// What a foot's contact does now.
struct FootContact {
  bool active = false;
  Vec3 force_W = Vec3::Zero();  ///< ground reaction force on the foot [N]
  Vec3 point_W = Vec3::Zero();  ///< contact point (lowest point of the sphere) [m]
  bool sliding = false;
};

class Plant {
 public:
  Plant(std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain,
        PlantSettings settings);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Sets time 0 and the state; contacts and anchors are reset.
  void reset(const RobotState& x0);
  /// Joint torques held (zero-order hold) until the next call [N m]; clipped to the URDF
  /// effort limits. Returns how many were clipped.
  int setJointTorques(const Vec12& tau);
  /// External force on the trunk CoM in World axes [N], held until changed.
  void setExternalForce(const Vec3& f_W);
  /// Integrates over `duration` with fixed steps (duration / time_step rounded up).
  void advance(double duration);

  double getTime() const { return time_; }
  RobotState getState() const;
  const std::array<FootContact, kNumLegs>& getContacts() const { return contacts_; }
  const Vec12& getAppliedTorques() const { return tau_; }
  const Model& model() const { return *model_; }
  const Terrain& terrain() const { return *terrain_; }
  std::shared_ptr<const Terrain> terrainPtr() const { return terrain_; }
  const PlantSettings& settings() const { return settings_; }
  /// Kinetic + gravitational potential energy [J] (contact springs excluded).
  double calcMechanicalEnergy() const;
  /// Energy stored in the contact springs [J].
  double calcContactEnergy() const;
  /// Total linear momentum and angular momentum about the CoM, World axes.
  Vec6 calcMomentum() const;
  Vec3 calcCenterOfMass() const;
  /// Whether gravity acts (on by default; tests switch it off).
  void setGravity(bool on);
  bool isFinite() const;

  struct Impl;

 private:
  void step(double h);
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Terrain> terrain_;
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
