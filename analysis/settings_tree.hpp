#pragma once
// The settings tree: every parameter of every subcommand under one dotted name
// (`mpc.weight_orientation`, `gait.step_frequency`), with its default, unit and range written
// once in the struct that uses it. A config file, `--set KEY=VALUE`, the flags (shorthands
// for keys) and every output folder's settings.yaml all speak this tree.
#include <string>
#include <vector>

#include "analysis/leg_inertia.hpp"
#include "analysis/margin_study.hpp"
#include "analysis/studies.hpp"
#include "control/configuration.hpp"
#include "control/foothold_evaluation.hpp"
#include "control/locomotion_controller.hpp"
#include "control/terrain_awareness.hpp"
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

/// The top-level keys `trotlab rollout` takes (a study's per-run settings hold these).
inline const std::vector<std::string> kRolloutSections{
    "robot", "controller", "scenario", "control_rate", "pushes", "switches", "command", "gait",
    "trunk", "mapper", "legs", "ik", "mpc", "footholds", "swing_reach", "plant", "rollout"};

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

  template <class V>
  void visit(V& v) {
    v.text("robot", robot, "hyq, hyqreal or a URDF path (studies also: all)");
    v.choice("controller", controller, configurationNames(),
             "configuration of a rollout (C1 = QP+LI+GC ... C6 = MPC)");
    v.list("controllers", controllers, "configurations a study compares (terrain, push)");
    v.text("scenario", scenario, "terrain scenario YAML (\"\": flat ground)");
    v.choice("leg", leg, {"LF", "RF", "LH", "RH"}, "leg of the foothold tools and margin study");
    v.field("control_rate", control.task_rate, "Hz", Range::closed(10.0, 10000.0),
            "controller task rate (torques held in between; the MPC rate divides it)");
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
    v.section("footholds", footholds);
    v.section("swing_reach", swing_reach);
    v.section("plant", plant);
    v.section("rollout", rollout);
    v.section("study", study);
    v.section("leg_inertia", leg_inertia);
    v.section("margin", margin);
    v.section("margin_inputs", margin_inputs);
  }
};

}  // namespace trotlab
