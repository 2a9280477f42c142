#include "control/footholds/touchdown_recorder.hpp"

namespace trotlab {

void TouchdownRecorder::record(const ControllerInput& in,
                               const std::array<LegPhase, kNumLegs>& phase,
                               const std::array<bool, kNumLegs>& stance,
                               const std::array<Vec3, kNumLegs>& target_W,
                               const std::array<Vec3, kNumLegs>& p_contact,
                               ControllerOutput& out) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Track& tr = tracks_[leg];
    const bool swinging = in.walking && phase[leg].swing && !stance[leg];
    if (swinging) {
      // The predicted touchdown (4.3), adjusted on the terrain (4.3.3) and frozen after the
      // apex (4.3.4), as the foothold planner computed it.
      const Vec3& p_hat = target_W[leg];
      if (!tr.in_swing) {
        tr = Track{};
        tr.in_swing = true;
        tr.t_liftoff = in.t;
        tr.at_liftoff = p_hat;
      }
      if (!tr.have_apex && phase[leg].progress >= 0.5) {
        tr.at_apex = p_hat;
        tr.have_apex = true;
      }
      tr.history.push_back(p_hat);
      out.foothold[leg] = p_hat;
      continue;
    }
    const Vec3& p_c = p_contact[leg];
    if (tr.in_swing && stance[leg]) {
      TouchdownEvent ev;
      ev.leg = leg;
      ev.t_liftoff = tr.t_liftoff;
      ev.t_touchdown = in.t;
      ev.predicted_at_liftoff = tr.at_liftoff;
      ev.predicted_at_apex = tr.have_apex ? tr.at_apex : tr.history.back();
      ev.actual = p_c;
      auto herr = [&](const Vec3& p) { return (p - p_c).head<2>().norm(); };
      ev.error_apex = herr(ev.predicted_at_apex);
      ev.error_liftoff = herr(ev.predicted_at_liftoff);
      double sum = 0.0;
      for (const Vec3& p : tr.history) sum += herr(p);
      ev.error_mean = tr.history.empty() ? 0.0 : sum / tr.history.size();
      out.touchdowns.push_back(ev);
      tr.in_swing = false;
    }
    if (!tr.in_swing) out.foothold[leg] = p_c;
    else if (!tr.history.empty()) out.foothold[leg] = tr.history.back();
  }
}

}  // namespace trotlab
