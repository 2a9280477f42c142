#include "sim/plant.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/error.hpp"
#include "core/parse.hpp"

#include "sim/simbody_plant.hpp"
#include "sim/srb_plant.hpp"

namespace trotlab {

Plant::~Plant() = default;

double calcStableContactStep(const Model& model, const ContactSettings& cs, std::string* where) {
  Data data(model);
  RobotState x;
  x.q = model.getNominalJointAngles();
  x.p_WB.z() = model.getNominalTrunkHeight();
  setState(model, data, x);
  calcMassMatrix(model, data);
  calcFootKinematics(model, data);
  const Mat18 M_inv = data.M.inverse();
  // All four feet on the ground: the fastest contact mode in each direction is the largest
  // eigenvalue of J M^-1 J^T over the four feet's rows in that direction (a foot's own
  // effective mass is the inverse of a diagonal element; the coupling only makes it faster).
  const Eigen::Matrix<double, 12, 12> Lambda_inv = data.J_c * M_inv * data.J_c.transpose();
  double h_min = std::numeric_limits<double>::infinity();
  for (int dir = 0; dir < 2; ++dir) {  // 0: tangential (x, y), 1: normal (z)
    const bool normal = dir == 1;
    std::vector<int> rows;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (normal) rows.push_back(3 * leg + 2);
      else rows.insert(rows.end(), {3 * leg, 3 * leg + 1});
    }
    Eigen::MatrixXd L(rows.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = 0; j < rows.size(); ++j) L(i, j) = Lambda_inv(rows[i], rows[j]);
    const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L).eigenvalues().maxCoeff();
    const double k = normal ? cs.stiffness : cs.tangential_stiffness;
    const double d = normal ? cs.damping : cs.tangential_damping;
    const double m = 1.0 / lambda_max;  // the fastest mode's effective mass
    const double omega = std::sqrt(k / m), zeta = d / (2.0 * std::sqrt(k * m));
    const double h = 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / omega;
    if (h < h_min) {
      h_min = h;
      if (where) {
        *where = std::string(normal ? "normal" : "tangential") +
                 " contact mode of the four feet: effective mass " + fmt(m) + " kg, " +
                 (normal ? "plant.stiffness " : "plant.tangential_stiffness ") + fmt(k) +
                 " N/m, " + (normal ? "plant.damping " : "plant.tangential_damping ") + fmt(d) +
                 " N*s/m";
      }
    }
  }
  return h_min;
}

namespace {
constexpr double kStableStepShare = 0.75;  // of calcStableContactStep that a step may use
}  // namespace

double calcDefaultTimeStep(const Model& model, const ContactSettings& contact) {
  return std::min(kDefaultTimeStep, kStableStepShare * calcStableContactStep(model, contact));
}

void resolvePlantDefaults(const Model& model, PlantSettings& s) {
  if (isAuto(s.time_step)) s.time_step = calcDefaultTimeStep(model, s.contact);
}

std::string findPlantSettingsError(const Model& model, const PlantSettings& settings) {
  if (settings.model != "simbody") return "";
  PlantSettings s = settings;
  resolvePlantDefaults(model, s);
  std::string where;
  const double h_max = calcStableContactStep(model, s.contact, &where);
  // Close to the bound one step's spectral radius nears 1 and the contact rings, and the
  // bound neglects the coupling of the normal and tangential modes: a quarter kept in reserve.
  const double allowed = kStableStepShare * h_max;
  if (s.time_step <= allowed) return "";
  return "plant.time_step = " + fmt(s.time_step) + " s is too large for " + model.name() +
         "'s foot contact springs: they are stable below " + fmt(h_max) + " s (" + where +
         "; h < 2 (sqrt(1 + zeta^2) - zeta) / omega) and ring near it; allowed: "
         "plant.time_step <= " + fmt(allowed) + " s (" + fmt(kStableStepShare) +
         " of that), or a softer contact";
}

std::unique_ptr<Plant> makePlant(std::shared_ptr<const Model> model,
                                 std::shared_ptr<const Terrain> terrain,
                                 const PlantSettings& settings) {
  PlantSettings checked = settings;
  checkSettings(checked, "plant.");
  if (settings.model == "srb") {
    return std::make_unique<SrbPlant>(std::move(model), std::move(terrain), settings);
  }
  return std::make_unique<SimbodyPlant>(std::move(model), std::move(terrain), settings);
}

}  // namespace trotlab
