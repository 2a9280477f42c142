#pragma once
// The leg-inertia wrench study (thesis 5.4.4): the gait is run kinematically (trunk level at
// its nominal height, moving at the commanded velocity; feet on their references) and
// w_l = M_ua qdd_d (5.26) is evaluated at the control rate.
#include <filesystem>
#include <string>
#include <vector>

#include "control/gait/gait.hpp"
#include "core/settings.hpp"
#include "models/model.hpp"

namespace trotlab {

/// The study's own settings; the gait and the velocity command are inputs (the gait and
/// command sections of the settings tree), the sampling rate is the controller's task rate.
struct LegInertiaSettings {
  double forward_velocity = 0.5;  ///< V_f along trunk x [m/s] (command.vf)
  double lateral_velocity = 0.0;  ///< V_f along trunk y [m/s] (command.vy)
  GaitSettings gait;              ///< (gait)
  double rate = 250.0;            ///< [Hz] sampling = control task rate (control_rate)
  int cycles = 3;                 ///< gait cycles simulated
  template <class V>
  void visit(V& v) {
    v.field("cycles", cycles, "-", Range::closed(1, 100), "gait cycles");
  }
};

/// One sample of the study.
struct LegInertiaSample {
  double t = 0.0;
  Vec3 p_WB = Vec3::Zero();  ///< trunk origin [m]
  std::array<LegPhase, kNumLegs> phase;
  Vec12 q_d, qd_d, qdd_d;
  Wrench w_l;
};

struct LegInertiaSummary {
  std::string robot;
  double total_mass = 0.0, legs_mass = 0.0;
  double mg = 0.0;              ///< [N]
  double reference_moment = 0.0;  ///< m g * half trunk length [N m]
  double rms_force = 0.0, peak_force = 0.0;    ///< |w_l force| [N]
  double rms_moment = 0.0, peak_moment = 0.0;  ///< |w_l moment| [N m]
};

/// Runs the study; samples in time order. InputError if a foot target is out of reach.
std::vector<LegInertiaSample> runLegInertia(const Model& model, const LegInertiaSettings& s,
                                            const GaitSequence& sequence);
LegInertiaSummary summarizeLegInertia(const Model& model,
                                      const std::vector<LegInertiaSample>& samples);

/// Writes the time series CSV (atomically).
void writeLegInertiaCsv(const Model& model, const std::vector<LegInertiaSample>& samples,
                        const std::filesystem::path& path);
/// Writes the summary table CSV (atomically) and returns it as aligned text.
std::string writeLegInertiaSummary(const std::vector<LegInertiaSummary>& rows,
                                   const std::filesystem::path& path);

}  // namespace trotlab
