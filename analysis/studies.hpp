#pragma once
// The control studies of thesis 5.5 on trotlab's plant: leg-inertia compensation across the
// configurations C1-C6, and foothold prediction under pushes.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/rollout_report.hpp"
#include "control/footholds/foothold_evaluation.hpp"
#include "control/footholds/terrain_awareness.hpp"

namespace trotlab {

/// What the studies add to the rollouts they run (the gait, command and rollout settings
/// come from their own sections: gait, command, rollout).
struct StudySettings {
  double segment = 5.0;   ///< [s] time per configuration in the switching protocol
  double transition = 1.0;  ///< [s] after a switch, excluded from the segment metrics
  double push_force = 700.0;     ///< [N] along trunk x
  double push_duration = 0.1;    ///< [s]
  double push_first = 3.0;       ///< [s] first push (rollout time)
  double push_interval = 2.0;    ///< [s]
  int pushes = 3;
  int jobs = 2;                  ///< rollouts run in parallel
  int trials = 3;                ///< terrain: trials per robot and configuration
  int seed = 1;                  ///< terrain: seed of the trials' start offsets
  template <class V>
  void visit(V& v) {
    v.field("segment", segment, "s", Range::openLow(0, 3600), "protocol time per config");
    v.field("transition", transition, "s", Range::closed(0, 60), "excluded after a switch");
    v.field("push_force", push_force, "N", Range::closed(0, 1e5), "push magnitude");
    v.field("push_duration", push_duration, "s", Range::openLow(0, 10), "push duration");
    v.field("push_first", push_first, "s", Range::closed(0, 3600), "first push time");
    v.field("push_interval", push_interval, "s", Range::openLow(0, 3600), "time between pushes");
    v.field("pushes", pushes, "-", Range::closed(0, 100), "number of pushes");
    v.field("jobs", jobs, "-", Range::closed(1, 64),
            "parallel rollouts (results do not depend on it)");
    v.field("trials", trials, "-", Range::closed(1, 1000),
            "terrain study: trials per robot and configuration");
    v.field("seed", seed, "-", Range::closed(0, 2147483647),
            "terrain study: seed of the trials' start offsets (y, yaw)");
  }
};

struct Settings;

/// Compensation study (C1-C6 and the switching protocol per robot): returns the printed
/// table; writes into dir, each run with its own <label>_settings.yaml (a rollout's
/// settings: `trotlab rollout --config` on it replays the run).
std::string runCompensationStudy(const std::vector<std::string>& robots, const Settings& st,
                                 const std::filesystem::path& dir, bool replay = false);
/// Terrain study: crossing st.scenario (study.trials runs per robot and configuration of
/// st.controllers with seeded lateral/yaw start offsets); success, velocity, pitch, height
/// variation, foothold prediction error.
std::string runTerrainStudy(const std::vector<std::string>& robots, const Settings& st,
                            const std::filesystem::path& dir, bool replay = false);
/// Push study (st.robot, st.controllers): study.pushes pushes along trunk x.
std::string runPushStudy(const Settings& st, const std::filesystem::path& dir,
                         bool replay = false);

/// Model-mismatch study: each configuration of st.controllers on each robot, on flat ground
/// and under the study's pushes, on the full plant (Simbody) and the reduced one (the MPC's
/// single rigid body); every metric side by side (full, reduced, difference), the share of
/// the velocity and attitude error the reduced plant removes, and figures.
std::string runMismatchStudy(const std::vector<std::string>& robots, const Settings& st,
                             const std::filesystem::path& dir, bool replay = false);

}  // namespace trotlab
