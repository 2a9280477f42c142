// trotlab dynamics: M, h, J_c, foot positions and w_l of one state, as JSON.
#include <iostream>

#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "core/parse.hpp"
#include "models/model.hpp"

namespace trotlab::cli {

namespace {

// Bounds of the state given on the command line, far beyond any robot's motion, so that
// every result is finite.
constexpr double kMaxPosition = 1e4;      // [m]
constexpr double kMaxAngle = 100.0;       // [rad] joint angles
constexpr double kMaxSpeed = 1e3;         // [rad/s], [m/s]
constexpr double kMaxAcceleration = 1e5;  // [rad/s^2]

struct DynamicsArgs {
  std::string robot;
  std::string base_pos = "0,0,0";
  std::string base_quat = "1,0,0,0";
  std::string q, u, qdd, out;
};

void runDynamics(const DynamicsArgs& a) {
  const auto model = Model::load(a.robot);
  RobotState x;
  const auto p = parseDoubleList("--base-pos", a.base_pos, 3, kMaxPosition);
  x.p_WB = Vec3(p[0], p[1], p[2]);
  const auto qt = parseDoubleList("--base-quat", a.base_quat, 4, 2.0);
  x.quat_WB = Quat(qt[0], qt[1], qt[2], qt[3]);
  const double n = x.quat_WB.norm();
  if (std::abs(n - 1.0) > 1e-3) {
    throw InputError("--base-quat: (" + a.base_quat + ") has norm " + fmt(n) +
                     "; give a unit quaternion w,x,y,z (norm 1 within 1e-3)");
  }
  x.quat_WB.normalize();
  x.q = a.q.empty() ? model->getNominalJointAngles()
                    : Vec12(Eigen::Map<const Vec12>(parseDoubleList("--q", a.q, 12, kMaxAngle).data()));
  if (!a.u.empty()) x.u = Eigen::Map<const Vec18>(parseDoubleList("--u", a.u, 18, kMaxSpeed).data());
  Vec12 qdd = Vec12::Zero();
  if (!a.qdd.empty()) qdd = Eigen::Map<const Vec12>(parseDoubleList("--qdd", a.qdd, 12, kMaxAcceleration).data());

  Data data(*model);
  setState(*model, data, x);
  calcDynamics(*model, data);

  JsonWriter j;
  j.beginObject();
  j.key("robot").value(model->name());
  j.key("total_mass").value(model->getTotalMass());
  std::vector<std::string> dofs{"base_wx", "base_wy", "base_wz", "base_vx", "base_vy", "base_vz"};
  for (const auto& l : model->jointLabels()) dofs.push_back(l);
  j.key("joint_names").strings(model->jointLabels());
  j.key("urdf_joint_names").strings(model->urdfJointNames());
  j.key("speed_order").strings(dofs);
  j.key("conventions")
      .value("u = [angular velocity of the trunk (World axes); linear velocity of the trunk "
             "origin (World axes); 12 joint speeds LF,RF,LH,RH x HAA,HFE,KFE]. tau = M udot + h. "
             "J_feet: v_WF = J_feet u for the foot-sphere centres (rows LF xyz, RF, LH, RH). "
             "w_l = M_ua qdd as [force; moment] in World axes, moment about the robot CoM.");
  j.key("M").matrix(data.M);
  j.key("h").value(Eigen::VectorXd(data.h));
  j.key("J_feet").matrix(data.J_c);
  j.key("Jdot_u_feet").value(Eigen::VectorXd(data.Jdot_u));
  Eigen::MatrixXd feet(4, 3);
  for (int leg = 0; leg < kNumLegs; ++leg) feet.row(leg) = data.p_WF[leg].transpose();
  j.key("foot_positions").matrix(feet);
  j.key("com").value(Eigen::VectorXd(data.p_WC));
  if (!a.qdd.empty()) {
    const Wrench w = calcLegInertiaWrench(*model, data, qdd);
    j.key("w_l").value(Eigen::VectorXd(w.stacked()));
  }
  j.endObject();
  if (a.out.empty()) {
    std::cout << j.str();
  } else {
    writeFileAtomically(a.out, j.str());
  }
}

}  // namespace

void addDynamicsCommand(CLI::App& app) {
  auto args = std::make_shared<DynamicsArgs>();
  CLI::App* sub = app.add_subcommand(
      "dynamics",
      "Full floating-base dynamics of one state: M (18x18), h, foot Jacobian J_feet (12x18), "
      "foot positions and, with --qdd, the leg-inertia wrench w_l = M_ua qdd (5.26), as JSON.");
  auto o = std::make_shared<SettingsOptions>(*sub, Settings{},
                                             std::vector<std::string>{"robot", "state"});
  o->shorthand("--robot", "robot", "hyq, hyqreal or a path to a URDF quadruped");
  o->shorthand("--base-pos", "state.base_pos", "trunk origin x,y,z in World [m]");
  o->shorthand("--base-quat", "state.base_quat", "trunk orientation quaternion w,x,y,z");
  o->shorthand("--q", "state.q", "12 joint angles [rad] (default: nominal pose)");
  o->shorthand("--u", "state.u", "18 speeds (default: zero)");
  o->shorthand("--qdd", "state.qdd", "12 joint accelerations [rad/s^2]; adds w_l to the output");
  sub->add_option("--out", args->out, "write the JSON to this file instead of stdout");
  sub->callback([args, sub, o] {
    require(!(given(*sub, "--out") && args->out.empty()), "--out: empty path (give a file)");
    const Settings st = o->resolve();
    DynamicsArgs a = *args;
    a.robot = st.robot;
    a.base_pos = st.state.base_pos;
    a.base_quat = st.state.base_quat;
    a.q = st.state.q;
    a.u = st.state.u;
    a.qdd = st.state.qdd;
    runDynamics(a);
  });
}

}  // namespace trotlab::cli
