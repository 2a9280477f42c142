// trotlab robot check: what trotlab understood of a URDF quadruped.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/common.hpp"
#include "control/scaled_defaults.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "models/composite_inertia.hpp"
#include "models/model.hpp"
#include "sim/plant.hpp"

namespace trotlab::cli {

namespace {

std::string vec(const Vec3& v, int digits = 4) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.*f, %.*f, %.*f]", digits, v.x(), digits, v.y(), digits,
                v.z());
  return buf;
}

/// A YAML double-quoted scalar: URDF names may hold any character.
std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", static_cast<unsigned char>(c));
      q += esc;
    } else {
      q += c;
    }
  }
  return q + "\"";
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + quoted(n);
  return s;
}

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// The report: YAML, every quantity with its unit.
std::string checkRobot(const std::string& robot) {
  const auto model = Model::load(robot);
  const RobotDescription& d = model->description();
  std::ostringstream o;
  char buf[512];
  const double total = model->getTotalMass(), legs = model->getLegsMass();
  o << "robot: " << quoted(d.name) << "\n";
  o << "urdf: " << quoted(d.urdf_path.string()) << "\n";
  std::snprintf(buf, sizeof buf, "mass: %.4f  # [kg] total\nlegs_mass: %.4f  # [kg] %.1f %% of the total\n",
                total, legs, 100.0 * legs / total);
  o << buf;
  o << "trunk:\n";
  o << "  link: " << quoted(d.trunk_link) << "\n";
  if (d.trunk_links.size() > 1) {
    o << "  fixed_links: [" << joined({d.trunk_links.begin() + 1, d.trunk_links.end()})
      << "]  # folded into the trunk body\n";
  }
  std::snprintf(buf, sizeof buf, "  mass: %.4f  # [kg] with its fixed links\n", d.trunk.mass);
  o << buf;
  o << "  com: " << vec(d.trunk.com) << "  # [m] trunk frame\n";
  const Eigen::SelfAdjointEigenSolver<Mat3> es(d.trunk.inertia_com);
  o << "  principal_inertia: " << vec(es.eigenvalues(), 5) << "  # [kg m^2] about its CoM\n";
  // The composite body at the nominal pose (the MPC's and the reduced plant's rigid body).
  Data data(*model);
  RobotState x;
  x.q = model->getNominalJointAngles();
  x.p_WB.z() = model->getNominalTrunkHeight();
  setState(*model, data, x);
  const CompositeInertia ci = calcCompositeInertia(*model, data);
  o << "composite_body:  # the whole robot as one rigid body at the nominal pose\n";
  o << "  com: " << vec(ci.p_WC - x.p_WB) << "  # [m] trunk frame\n";
  o << "  inertia_diagonal: " << vec(ci.I_C_W.diagonal(), 5) << "  # [kg m^2] trunk axes\n";
  std::snprintf(buf, sizeof buf,
                "nominal_height: %.4f  # [m] trunk origin above the ground, standing\n"
                "nominal_pose_from: %s\n",
                model->getNominalTrunkHeight(),
                d.nominal_from_sidecar ? "sidecar YAML" : "derived (inverse kinematics)");
  o << buf;
  {
    std::string where;
    const double h = calcStableContactStep(*model, PlantSettings{}.contact, &where);
    std::snprintf(buf, sizeof buf,
                  "stable_time_step: %.6g  # [s] the bound of the Simbody plant's contact springs "
                  "with the default contact (%s); plant.time_step may use 3/4 of it\n",
                  h, where.c_str());
    o << buf;
  }
  {
    // The defaults of the keys left `auto`, for this robot (control/scaled_defaults.hpp).
    const RobotScale scale = calcRobotScale(*model);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "scaled_defaults:  # HyQReal's values moved by dynamic similarity: leg length "
                  "L = %.4f m, mass m = %.3f kg (HyQReal: %.2f m, %.0f kg); any key set to a "
                  "number overrides its line\n",
                  scale.leg_length, scale.mass, kReferenceLegLength, kReferenceMass);
    o << buf;
    for (const ScaledDefault& d : calcScaledDefaults(scale)) {
      std::snprintf(buf, sizeof buf, "  %s: %.6g  # [%s] HyQReal %.6g, scaled as %s\n",
                    d.key.c_str(), d.value, d.unit.c_str(), d.reference, d.law.c_str());
      o << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "  plant.time_step: %.6g  # [s] 1 ms, or 3/4 of stable_time_step if smaller\n",
                  calcDefaultTimeStep(*model, ContactSettings{}));
    o << buf;
    std::snprintf(buf, sizeof buf,
                  "froude_speed: %.4g  # [m/s] forward speed of HyQReal's Froude number at %.2g m/s, "
                  "v^2 / (g L) = %.4f\n",
                  calcSimilarSpeed(scale), kReferenceSpeed,
                  kReferenceSpeed * kReferenceSpeed / (kGravity * kReferenceLegLength));
    o << buf;
  }
  o << "legs:  # trotlab's order LF, RF, LH, RH; joints HAA, HFE, KFE in chain order\n";
  const Vec12 q0 = model->getNominalJointAngles();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegDesc& L = d.legs[leg];
    o << "  " << kLegNames[leg] << ":\n";
    std::snprintf(buf, sizeof buf, "    mass: %.4f  # [kg] %.1f %% of the total\n",
                  d.legMass(leg), 100.0 * d.legMass(leg) / total);
    o << buf;
    o << "    hip: " << vec(L.joints[0].X_PJ.translation()) << "  # [m] trunk frame\n";
    o << "    joints:\n";
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const JointDesc& J = L.joints[j];
      o << "      " << kJointNames[j] << ": {urdf: " << quoted(J.name)
        << ", link: " << quoted(L.links[j]) << ", mass: " << num(L.bodies[j].mass, 4)
        << ", lower: " << num(J.lower, 4) << ", upper: " << num(J.upper, 4)
        << ", effort: " << num(J.effort, 1) << ", velocity: " << num(J.velocity, 2)
        << ", nominal: " << num(q0[3 * leg + j], 4)
        << "}  # [-, -, kg, rad, rad, N m, rad/s, rad]\n";
    }
    std::string fixed;  // links folded into each moving body, by the joint that moves it
    for (int j = 0; j < kJointsPerLeg; ++j) {
      if (L.folded[j].empty()) continue;
      fixed += std::string(fixed.empty() ? "" : ", ") + std::string(kJointNames[j]) + ": [" +
               joined(L.folded[j]) + "]";
    }
    if (!fixed.empty()) o << "    fixed_links: {" << fixed << "}  # folded into the body each joint moves\n";
    o << "    foot: {link: " << quoted(L.foot_link) << ", radius: " << num(L.foot_radius, 4)
      << ", centre: " << vec(L.p_LF) << ", found: " << quoted(L.foot_source)
      << "}  # [m, m in the lower-leg frame]\n";
    o << "    foot_nominal: " << vec(model->getNominalFootPositions()[leg]) << "  # [m] trunk frame\n";
  }
  return o.str();
}

}  // namespace

void addRobotCommand(CLI::App& app) {
  CLI::App* robot = app.add_subcommand("robot", "What trotlab understands of a robot model");
  robot->require_subcommand(1);
  CLI::App* check = robot->add_subcommand(
      "check",
      "Loads a robot (hyq, hyqreal or a URDF path) as a rollout would and prints what was "
      "understood, as YAML: total and leg masses, the trunk and the links folded into it, the "
      "composite rigid body, each leg's joints in trotlab's order with their URDF names, "
      "limits, efforts and nominal angles, the foot of each leg and how it was found, the "
      "standing height. Exits 2 with one message on anything it cannot use.");
  auto name = std::make_shared<std::string>();
  check->add_option("robot", *name, "hyq, hyqreal or a path to a URDF quadruped")->required();
  check->callback([name] { std::cout << checkRobot(*name); });
}

}  // namespace trotlab::cli
