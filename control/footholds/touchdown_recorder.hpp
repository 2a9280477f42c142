#pragma once
// Touchdown bookkeeping (4.3): over each swing, the planned foothold at lift-off, at the apex
// and at every tick; at touchdown, how far the foot landed from them. Observes, never
// controls.
#include <array>
#include <vector>

#include "control/controller_io.hpp"
#include "control/gait/gait.hpp"

namespace trotlab {

class TouchdownRecorder {
 public:
  void reset() { tracks_.fill(Track{}); }
  /// One tick: `target_W` the legs' planned touchdowns, p_contact their contact points now.
  /// Sets out.foothold (planned touchdown while swinging, contact point otherwise) and
  /// appends this tick's touchdowns to out.touchdowns.
  void record(const ControllerInput& in, const std::array<LegPhase, kNumLegs>& phase,
              const std::array<bool, kNumLegs>& stance,
              const std::array<Vec3, kNumLegs>& target_W,
              const std::array<Vec3, kNumLegs>& p_contact, ControllerOutput& out);

 private:
  struct Track {
    bool in_swing = false;
    double t_liftoff = 0.0;
    Vec3 at_liftoff = Vec3::Zero(), at_apex = Vec3::Zero();
    bool have_apex = false;
    std::vector<Vec3> history;
  };
  std::array<Track, kNumLegs> tracks_;
};

}  // namespace trotlab
