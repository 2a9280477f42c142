#pragma once
// The control studies of thesis 5.5 on trotlab's plant: leg-inertia compensation across the
// configurations C1-C6, and foothold prediction under pushes.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/rollout_report.hpp"
#include "control/foothold_evaluation.hpp"
#include "control/terrain_awareness.hpp"

namespace trotlab {

/// Common gait and command of the studies.
struct StudySettings {
  double vf = 0.5;        ///< [m/s]
  double fs = 1.4;        ///< [Hz]
  double df = 0.6;        ///< [-]
  double hs = 0.10;       ///< [m]
  double duration = 10.0; ///< [s] walking time of each run
  double segment = 5.0;   ///< [s] time per configuration in the switching protocol
  double transition = 1.0;  ///< [s] after a switch, excluded from the segment metrics
  double push_force = 700.0;     ///< [N] along trunk x
  double push_duration = 0.1;    ///< [s]
  double push_first = 3.0;       ///< [s] first push (rollout time)
  double push_interval = 2.0;    ///< [s]
  int pushes = 3;
  int jobs = 2;                  ///< rollouts run in parallel
  double line_gain = 0.0;        ///< [1/s] operator steering onto the start line (terrain)
  double heading_gain = 0.0;     ///< [1/s] operator steering onto heading +x (terrain)
  double finish_x = 0.0;         ///< [m] terrain: a trial crosses if its trunk reaches this
                                 ///< x without falling (0: no finish line)
  template <class V>
  void visit(V& v) {
    v.field("vf", vf, "m/s", Range::closed(-3, 3), "forward velocity");
    v.field("fs", fs, "Hz", kStepFrequencyRange, "step frequency");
    v.field("df", df, "-", kDutyFactorRange, "duty factor");
    v.field("hs", hs, "m", kStepHeightRange, "step height");
    v.field("duration", duration, "s", Range::openLow(0, 3600), "walking time per run");
    v.field("segment", segment, "s", Range::openLow(0, 3600), "protocol time per config");
    v.field("transition", transition, "s", Range::closed(0, 60), "excluded after a switch");
    v.field("push_force", push_force, "N", Range::closed(0, 1e5), "push magnitude");
    v.field("push_duration", push_duration, "s", Range::openLow(0, 10), "push duration");
    v.field("push_first", push_first, "s", Range::closed(0, 3600), "first push time");
    v.field("push_interval", push_interval, "s", Range::openLow(0, 3600), "time between pushes");
    v.field("pushes", pushes, "-", Range::closed(0, 100), "number of pushes");
    v.field("jobs", jobs, "-", Range::closed(1, 64), "parallel rollouts");
    v.field("line_gain", line_gain, "1/s", Range::closed(0, 20),
            "operator steering: sideways command -line_gain * offset from the start line "
            "along +x (terrain study default 1)");
    v.field("heading_gain", heading_gain, "1/s", Range::closed(0, 20),
            "operator steering: yaw rate command -heading_gain * yaw (terrain study default 1)");
    v.field("finish_x", finish_x, "m", Range::closed(0, 1e3),
            "terrain study: a trial has crossed (crossed = 1) if its trunk reaches this x "
            "without falling; 0: no finish line (crossed = not fallen)");
  }
};

/// Base controller/plant settings used by the studies (defaults unless a config sets them).
struct StudyBase {
  ControllerSettings controller;
  PlantSettings plant;
  FootholdEvaluationSettings footholds;  ///< terrain runs: the foothold evaluation (4.2.2)
  SwingReachSettings swing_reach;        ///< terrain runs: the adjuster's reach lookahead
  std::string sequence = "trot";
};

/// Compensation study: returns the printed table; writes into dir.
std::string runCompensationStudy(const std::vector<std::string>& robots, const StudySettings& s,
                                 const StudyBase& base, const std::filesystem::path& dir);
/// Terrain study: crossing a scenario (`trials` runs per robot and configuration with
/// seeded lateral/yaw start offsets); success, velocity, pitch, height variation, foothold
/// prediction error.
std::string runTerrainStudy(const std::vector<std::string>& robots,
                            const std::vector<std::string>& configs,
                            const std::filesystem::path& scenario, int trials, unsigned seed,
                            const StudySettings& s, const StudyBase& base,
                            const std::filesystem::path& dir);

/// Push study (HyQReal by default, C1 and C5).
std::string runPushStudy(const std::string& robot, const std::vector<std::string>& configs,
                         const StudySettings& s, const StudyBase& base,
                         const std::filesystem::path& dir);

}  // namespace trotlab
