#pragma once
// The simulation plant interface: what the rollout loop needs of a plant (state, foot contacts,
// the controller's output applied, advance by dt, the terrain), implemented by
//   SimbodyPlant (sim/simbody_plant.hpp): the robot's full floating-base dynamics (Simbody),
//     joint torques in, foot-terrain contact forces from the spring-damper law of
//     sim/contact_law.hpp, fixed time steps (see ARCHITECTURE.md for the choice);
//   SrbPlant (sim/srb_plant.hpp): the MPC's own model (5.4.2), one rigid body with the
//     composite inertia at the nominal pose and massless legs, integrated with CVODE.
// `plant.model` picks one (makePlant); the controller does not know which it runs on.
#include <array>
#include <memory>
#include <string>

#include "control/locomotion_controller.hpp"
#include "core/settings.hpp"
#include "models/model.hpp"
#include "sim/contact_law.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

struct PlantSettings {
  std::string model = "simbody";  ///< simbody (full multibody) | srb (single rigid body)
  double time_step = kAuto;  ///< [s] fixed integration step of the Simbody plant (auto:
                             ///< resolvePlantDefaults)
  ContactSettings contact;
  std::string cvode_method = "adams";  ///< srb plant: CVODE's Adams (the body is not stiff) or BDF
  double cvode_rel_tol = 1e-5;       ///< [-]
  double cvode_abs_tol = 1e-7;       ///< [-, N m s]: attitude residual dq, angular momentum
  int cvode_max_steps = 20000;       ///< [-] internal steps per segment
  template <class V>
  void visit(V& v) {
    v.choice("model", model, {"simbody", "srb"},
             "plant: simbody = full floating-base multibody (fixed steps of time_step); srb = "
             "the MPC's single rigid body (composite inertia at the nominal pose, massless "
             "legs: swing feet follow their references, stance feet apply the commanded "
             "forces within the contact law), integrated by CVODE");
    v.field("time_step", time_step, "s", Range::closed(1e-5, 2e-3).orAuto(),
            "integration step of the simbody plant; auto: 1 ms, or 3/4 of the foot contact "
            "springs' stability bound where that is smaller (a light foot)");
    contact.visit(v);
    v.choice("cvode_method", cvode_method, {"adams", "bdf"},
             "srb plant: CVODE's linear multistep method (adams: Adams-Moulton with "
             "fixed-point iteration, for the non-stiff rigid body; bdf: BDF with Newton "
             "iteration and a dense direct solver)");
    v.field("cvode_rel_tol", cvode_rel_tol, "-", Range::closed(1e-12, 1e-2),
            "srb plant: CVODE relative tolerance");
    v.field("cvode_abs_tol", cvode_abs_tol, "SI", Range::closed(1e-14, 1e-2),
            "srb plant: CVODE absolute tolerance (what it integrates: the attitude "
            "relative to its closed-form prediction, a quaternion near (1, 0, 0, 0) whose "
            "vector part, half the angle between the two in rad, it controls to this "
            "tolerance, which so sets the attitude's accuracy; and the angular momentum "
            "without the contact impulse in N m s; the CoM's motion and the contact forces' "
            "angular impulse are exact)");
    v.field("cvode_max_steps", cvode_max_steps, "-", Range::closed(1, 10000000),
            "srb plant: CVODE internal steps allowed per segment (a control tick, or its "
            "part between two touchdowns or lift-offs; more: diverged, CV_TOO_MUCH_WORK)");
  }
};

/// What a foot's contact does now.
struct FootContact {
  bool active = false;
  Vec3 force_W = Vec3::Zero();  ///< ground reaction force on the foot [N]
  Vec3 point_W = Vec3::Zero();  ///< contact point (lowest point of the sphere) [m]
  bool sliding = false;
};

/// A plant failure inside advance() (the integrator refused): the rollout's `diverged`.
struct PlantError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Plant {
 public:
  Plant(std::shared_ptr<const Model> model, std::shared_ptr<const Terrain> terrain)
      : model_(std::move(model)), terrain_(std::move(terrain)) {}
  virtual ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Sets time 0 and the state; contacts are reset (feet touching the ground are in contact).
  virtual void reset(const RobotState& x0) = 0;
  /// The controller's output, held (zero-order hold) until the next call: the Simbody plant
  /// applies its joint torques (clipped to the URDF effort limits), the reduced plant its
  /// stance forces and swing-foot references. Returns how many torques were clipped.
  virtual int applyControl(const ControllerOutput& out) = 0;
  /// External force on the trunk CoM in World axes [N], held until changed.
  virtual void setExternalForce(const Vec3& f_W) = 0;
  /// Advances the plant by `duration` [s]; PlantError if the integrator fails.
  virtual void advance(double duration) = 0;
  /// Whether gravity acts (on by default; tests switch it off).
  virtual void setGravity(bool on) = 0;

  virtual double getTime() const = 0;
  virtual RobotState getState() const = 0;
  virtual const std::array<FootContact, kNumLegs>& getContacts() const = 0;
  /// The joint torques in effect [N m] (the reduced plant: those that would realise its
  /// contact forces through massless legs, tau = -J^T F).
  virtual const Vec12& getAppliedTorques() const = 0;
  /// Total linear momentum and angular momentum about the CoM, World axes.
  virtual Vec6 calcMomentum() const = 0;
  virtual Vec3 calcCenterOfMass() const = 0;
  virtual bool isFinite() const = 0;

  const Model& model() const { return *model_; }
  const Terrain& terrain() const { return *terrain_; }
  std::shared_ptr<const Terrain> terrainPtr() const { return terrain_; }

 protected:
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Terrain> terrain_;
};

/// The largest fixed step [s] at which the Simbody plant's semi-implicit Euler keeps the foot
/// contact springs stable on this robot: for each foot and direction (normal: k_n, d_n;
/// tangential: k_t, d_t) with the foot's effective mass m (1 / e^T J M^-1 J^T e at the nominal
/// pose, the whole robot floating), omega = sqrt(k / m), zeta = d / (2 sqrt(k m)) and
///   h < 2 (sqrt(1 + zeta^2) - zeta) / omega
/// (the spectral radius of one step of v += h (-omega^2 x - 2 zeta omega v), x += h v).
/// `where` receives the foot and direction that bind.
double calcStableContactStep(const Model& model, const ContactSettings& contact,
                             std::string* where = nullptr);

/// Why these settings cannot run this robot ("" if they can): the Simbody plant's time step
/// above 3/4 of calcStableContactStep (a light foot's contact spring would ring or blow up).
std::string findPlantSettingsError(const Model& model, const PlantSettings& settings);

/// The Simbody plant's default step: kDefaultTimeStep, or 3/4 of calcStableContactStep where
/// that is smaller.
inline constexpr double kDefaultTimeStep = 1e-3;  ///< [s]
double calcDefaultTimeStep(const Model& model, const ContactSettings& contact);
/// Sets `auto` keys of `s` (plant.time_step) to their values for this robot.
void resolvePlantDefaults(const Model& model, PlantSettings& s);

/// The plant that `settings.model` names (settings checked: InputError).
std::unique_ptr<Plant> makePlant(std::shared_ptr<const Model> model,
                                 std::shared_ptr<const Terrain> terrain,
                                 const PlantSettings& settings);

}  // namespace trotlab
