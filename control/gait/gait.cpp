#include "control/gait/gait.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace trotlab {

std::vector<std::string> gaitSequenceNames() { return {"trot", "pace", "bound", "crawl"}; }

GaitSequence findGaitSequence(const std::string& name) {
  if (name == "trot") return {name, {0.0, 0.5, 0.5, 0.0}};
  if (name == "pace") return {name, {0.0, 0.5, 0.0, 0.5}};
  if (name == "bound") return {name, {0.0, 0.0, 0.5, 0.5}};
  if (name == "crawl") return {name, {0.0, 0.5, 0.75, 0.25}};
  std::string allowed;
  for (const auto& n : gaitSequenceNames()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw InputError("--gait: unknown gait '" + name + "' (allowed: " + allowed + ")");
}

double calcSmallestSupportingDutyFactor(const GaitSequence& sequence) {
  std::vector<double> phases;
  for (double o : sequence.offsets) phases.push_back(o - std::floor(o));
  std::sort(phases.begin(), phases.end());
  phases.erase(std::unique(phases.begin(), phases.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               phases.end());
  if (phases.size() < 2) return 1.0;  // all legs together: no support while they swing
  double gap = 1.0 - phases.back() + phases.front();  // across the cycle's end
  for (std::size_t i = 1; i < phases.size(); ++i) gap = std::min(gap, phases[i] - phases[i - 1]);
  return 1.0 - gap;
}

std::string StanceChange::label() const {
  return std::string(liftoff ? "L_" : "T_") + std::string(kLegNames[leg]);
}

GaitSchedule::GaitSchedule(GaitSequence sequence, double step_frequency, double duty_factor)
    : seq_(std::move(sequence)), fs_(step_frequency), df_(duty_factor) {
  checkRange("step frequency f_s", fs_, "Hz", kStepFrequencyRange);
  checkRange("duty factor D_f", df_, "", kDutyFactorRange);
  for (double& o : seq_.offsets) {
    require(std::isfinite(o), "gait phase offset is not finite");
    o -= std::floor(o);
  }
}

LegPhase GaitSchedule::findLegPhase(int leg, double t) const {
  const double cycle = fs_ * t - seq_.offsets[leg];
  double phi = cycle - std::floor(cycle);  // [0, 1): 0 = lift-off
  if (phi >= 1.0) phi = 0.0;
  const double swing_share = 1.0 - df_;
  LegPhase p;
  p.swing = phi < swing_share;
  if (p.swing) {
    p.progress = phi / swing_share;
    p.elapsed = phi / fs_;
    p.remaining = getSwingDuration() - p.elapsed;
  } else {
    p.progress = (phi - swing_share) / df_;
    p.elapsed = (phi - swing_share) / fs_;
    p.remaining = getStanceDuration() - p.elapsed;
  }
  return p;
}

std::vector<StanceChange> GaitSchedule::calcStanceChanges(double t0, int cycles) const {
  const double t_end = t0 + cycles / fs_;
  // A tolerance keeps events at exactly t0 (lift-off at t = 0) and drops those at t_end.
  const double eps = 1e-9 / fs_;
  std::vector<StanceChange> out;
  const int n0 = static_cast<int>(std::floor(fs_ * t0)) - 1;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int n = n0; n <= n0 + cycles + 2; ++n) {
      const double lo = findLiftoffTime(leg, n);
      const double td = lo + getSwingDuration();
      if (lo >= t0 - eps && lo < t_end - eps) out.push_back({lo, lo - t0, leg, true});
      if (td >= t0 - eps && td < t_end - eps) out.push_back({td, td - t0, leg, false});
    }
  }
  std::sort(out.begin(), out.end(), [&](const StanceChange& a, const StanceChange& b) {
    if (std::abs(a.t - b.t) > eps) return a.t < b.t;
    return a.leg < b.leg;
  });
  for (auto& c : out) c.dt = std::max(0.0, c.dt);
  return out;
}

}  // namespace trotlab
