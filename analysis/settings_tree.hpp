#pragma once
// The settings tree: every parameter of every subcommand under one dotted name
// (`mpc.weight_orientation`, `gait.step_frequency`), with its default, unit and range written
// once in the struct that uses it. A config file, `--set KEY=VALUE`, the flags (shorthands
// for keys) and every output folder's settings.yaml all speak this tree.
#include <string>
#include <vector>

#include "analysis/leg_inertia.hpp"
#include "analysis/margin_study.hpp"
#include "analysis/replay.hpp"
#include "analysis/studies.hpp"
#include "control/configuration.hpp"
#include "control/footholds/foothold_evaluation.hpp"
#include "control/locomotion_controller.hpp"
#include "control/footholds/terrain_awareness.hpp"
#include "sim/plant.hpp"
#include "sim/rollout.hpp"

namespace trotlab {

/// What the margin study reads besides its settings.
struct MarginInputs {
  std::string path;        ///< "x0,y0,x1,y1" [m]: straight path through the scenario
  std::string touchdowns;  ///< a rollout's touchdowns.csv
  template <class V>
  void visit(V& v) {
    v.text("path", path, "x0,y0,x1,y1 [m]: maps cut along this path through the scenario");
    v.text("touchdowns", touchdowns, "a rollout's touchdowns.csv (its error_apex[m] column)");
  }
};

/// Where `trotlab footholds` evaluates: a heightmap or a scenario, at a nominal foothold.
struct FootholdLookup {
  std::string heightmap;    ///< heightmap CSV (or scenario, at the top level)
  std::string at;           ///< "x,y" [m]
  double yaw = 0.0;         ///< [rad]
  std::string ground = "terrain";  ///< [m] or "terrain": the height under --at
  template <class V>
  void visit(V& v) {
    v.text("heightmap", heightmap,
           "heightmap CSV (rows = y, columns = x, heights [m], cells of 2 cm); without "
           "query.at it must be 15 x 15 and its centre cell is the nominal");
    v.text("at", at, "nominal foothold x,y in World [m]");
    v.field("yaw", yaw, "rad", Range::closed(-10.0, 10.0), "robot heading (map x axis)");
    v.quantity("ground", ground, "m", Range::closed(-100.0, 100.0), {"terrain"},
               "ground height under the nominal geometry; terrain: the terrain's height at "
               "query.at");
  }
};

/// The state `trotlab dynamics` evaluates (comma-separated numbers).
struct StateQuery {
  std::string base_pos = "0,0,0";   ///< [m]
  std::string base_quat = "1,0,0,0";
  std::string q, u, qdd;            ///< "" = nominal pose, zero speeds, no w_l
  template <class V>
  void visit(V& v) {
    v.text("base_pos", base_pos, "trunk origin x,y,z in World [m]");
    v.text("base_quat", base_quat, "trunk orientation quaternion w,x,y,z [-]");
    v.text("q", q, "12 joint angles [rad], LF,RF,LH,RH x HAA,HFE,KFE (\"\": nominal pose)");
    v.text("u", u,
           "18 speeds: trunk angular velocity [rad/s] and origin velocity [m/s] in World axes, "
           "then 12 joint speeds [rad/s] (\"\": zero)");
    v.text("qdd", qdd, "12 joint accelerations [rad/s^2]; adds w_l to the output (\"\": none)");
  }
};

/// What `trotlab gait` lists.
struct GaitTableSettings {
  int cycles = 2;
  template <class V>
  void visit(V& v) {
    v.field("cycles", cycles, "-", Range::closed(1, 1000), "gait cycles to list");
  }
};

/// What `trotlab heightmaps generate` makes.
struct DatasetSettings {
  int count = 1000;     ///< examples
  double noise = 0.03;  ///< [m]
  int seed = 1;
  template <class V>
  void visit(V& v) {
    v.field("count", count, "-", Range::closed(1, 1000000), "examples (about 3.6 kB each)");
    v.field("noise", noise, "m", Range::closed(0.0, 1.0),
            "std of the zero-mean Gaussian noise on the written heights");
    v.field("seed", seed, "-", Range::closed(0, 2147483647), "RNG seed of the maps and noise");
  }
};

/// The top-level keys `trotlab rollout` takes (a study's per-run settings hold these).
inline const std::vector<std::string> kRolloutSections{
    "robot", "controller", "scenario", "control_rate", "pushes", "switches", "command", "gait",
    "trunk", "mapper", "legs", "ik", "mpc", "wbc", "footholds", "swing_reach", "plant", "rollout"};

struct Settings {
  std::string robot = "hyqreal";
  std::string controller = "C1";
  std::vector<std::string> controllers{"C1", "C5"};
  std::string scenario;  ///< "" = flat ground
  std::string leg = "LF";
  std::vector<std::string> pushes;    ///< FORCE@START+DURATION[@frame:x,y,z]
  std::vector<std::string> switches;  ///< CONFIG@TIME
  ControllerSettings control;  ///< gait, trunk, mapper, legs, ik, mpc; task rate
  RolloutSettings rollout;     ///< also the velocity command (command.*)
  PlantSettings plant;
  FootholdEvaluationSettings footholds;
  SwingReachSettings swing_reach;
  StudySettings study;
  LegInertiaSettings leg_inertia;
  MarginStudySettings margin;
  MarginInputs margin_inputs;
  FootholdLookup query;
  DatasetSettings dataset;
  StateQuery state;
  GaitTableSettings gait_table;
  ReplaySettings replay;

  template <class V>
  void visit(V& v) {
    v.text("robot", robot, "hyq, hyqreal or a URDF path (studies also: all)");
    v.choice("controller", controller, configurationNames(),
             "configuration of a rollout (C1 = QP+LI+GC ... C6 = MPC, C7 = MPC+WBC, C8 = PD+GC+WBC)");
    v.list("controllers", controllers, "configurations a study compares (terrain, push)");
    v.text("scenario", scenario, "terrain scenario YAML (\"\": flat ground)");
    v.choice("leg", leg, {"LF", "RF", "LH", "RH"}, "leg of the foothold tools and margin study");
    v.field("control_rate", control.task_rate, "Hz", Range::closed(10.0, 10000.0).orAuto(),
            "controller task rate (torques held in between; the MPC rate divides it); "
            "auto: scaled with the robot (robot check prints the value and its law)");
    v.list("pushes", pushes,
           "rollout pushes FORCE@START+DURATION [N@s+s], optionally @body:x,y,z or @world:x,y,z");
    v.list("switches", switches, "configuration switches CONFIG@TIME [s], e.g. C2@3.0");
    v.section("command", rollout.command);
    v.section("gait", control.gait);
    v.section("trunk", control.trunk);
    v.section("mapper", control.mapper);
    v.section("legs", control.legs);
    v.section("ik", control.ik);
    v.section("mpc", control.mpc);
    v.section("wbc", control.wbc);
    v.section("footholds", footholds);
    v.section("swing_reach", swing_reach);
    v.section("plant", plant);
    v.section("rollout", rollout);
    v.section("study", study);
    v.section("leg_inertia", leg_inertia);
    v.section("margin", margin);
    v.section("margin_inputs", margin_inputs);
    v.section("query", query);
    v.section("dataset", dataset);
    v.section("state", state);
    v.section("gait_table", gait_table);
    v.section("replay", replay);
  }
};

}  // namespace trotlab
