#pragma once
// Gait scheduler: which legs swing when, for a gait sequence G, step frequency f_s and
// duty factor D_f (thesis 2.1 "Gait parameters", 5.3). Time t = 0 is the start of a cycle:
// a leg with phase offset o lifts off at t = (n + o) / f_s and touches down
// (1 - D_f) / f_s later, for every integer n.
#include <array>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "core/types.hpp"

namespace trotlab {

/// Ranges of the gait timing, written once: a period of at most 10 s, a swing and a stance
/// of at least 1 % of it.
inline const Range kStepFrequencyRange = Range::closed(0.1, 10.0);  ///< [Hz]
inline const Range kDutyFactorRange = Range::closed(0.01, 0.99);    ///< [-]
inline const Range kStepHeightRange = Range::closed(0.0, 0.5);      ///< [m]

std::vector<std::string> gaitSequenceNames();

/// Gait sequence and timing parameters.
struct GaitSettings {
  std::string sequence = "trot";  ///< G: trot, pace, bound, crawl
  double step_frequency = kAuto;  ///< f_s [Hz] (auto: scaled with the robot's leg length)
  double duty_factor = 0.6;       ///< D_f [-], stance time / step period
  double step_height = kAuto;     ///< h_s [m], apex of the swing above the lift-off height
  template <class V>
  void visit(V& v) {
    v.choice("sequence", sequence, gaitSequenceNames(), "gait sequence G");
    v.field("step_frequency", step_frequency, "Hz", kStepFrequencyRange.orAuto(),
            "f_s; auto: scaled with the robot (robot check prints the value and its law)");
    v.field("duty_factor", duty_factor, "-", kDutyFactorRange, "D_f");
    v.field("step_height", step_height, "m", kStepHeightRange.orAuto(),
            "h_s; auto: scaled with the robot (robot check prints the value and its law)");
  }
};

/// A gait sequence G: the lift-off phase of each leg within the cycle, in [0, 1).
struct GaitSequence {
  std::string name;
  std::array<double, kNumLegs> offsets{};  ///< LF, RF, LH, RH [cycles]
};

/// trot (LF+RH, then RF+LH), pace (LF+LH, RF+RH), bound (LF+RF, LH+RH),
/// crawl (lateral sequence LF, RH, RF, LH a quarter cycle apart).
GaitSequence findGaitSequence(const std::string& name);
std::vector<std::string> gaitSequenceNames();

/// The smallest duty factor at which the legs that lift off together (a "swing group": the
/// legs of one phase offset) swing one group at a time, so that the feet of every other group
/// support the robot: 1 - the smallest phase gap between consecutive groups (trot, pace,
/// bound: 0.5; crawl: 0.75).
double calcSmallestSupportingDutyFactor(const GaitSequence& sequence);

/// Where a leg is in its cycle.
struct LegPhase {
  bool swing = false;
  double progress = 0.0;   ///< [0, 1) through the current swing or stance
  double elapsed = 0.0;    ///< [s] since the phase began
  double remaining = 0.0;  ///< [s] until it ends (Delta t_i of (4.3) in swing)
};

/// A lift-off or touchdown (5.3).
struct StanceChange {
  double t = 0.0;   ///< [s] absolute time
  double dt = 0.0;  ///< [s] Delta t[k], from the query time
  int leg = 0;
  bool liftoff = false;
  std::string label() const;  ///< "L_LF", "T_RH"
};

class GaitSchedule {
 public:
  /// InputError if f_s <= 0 or D_f outside (0, 1).
  GaitSchedule(GaitSequence sequence, double step_frequency, double duty_factor);

  double getPeriod() const { return 1.0 / fs_; }
  double getSwingDuration() const { return (1.0 - df_) / fs_; }
  double getStanceDuration() const { return df_ / fs_; }
  double getStepFrequency() const { return fs_; }
  double getDutyFactor() const { return df_; }
  const GaitSequence& getSequence() const { return seq_; }

  LegPhase findLegPhase(int leg, double t) const;
  /// Lift-off of cycle n of a leg [s]; its touchdown is getSwingDuration() later.
  double findLiftoffTime(int leg, int cycle) const { return (cycle + seq_.offsets[leg]) / fs_; }
  /// The stance changes with t0 <= t < t0 + cycles / f_s, ordered by time, then leg.
  std::vector<StanceChange> calcStanceChanges(double t0, int cycles) const;

 private:
  GaitSequence seq_;
  double fs_, df_;
};

}  // namespace trotlab
