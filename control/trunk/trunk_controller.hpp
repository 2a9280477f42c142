#pragma once
// The trunk-controller interface (Fig. 5.1's "trunk controller" block): the measured state and
// the planned contacts in, the desired wrench on the trunk out. Implemented by the PD
// workspace controller (2.15)-(2.16) and the MPC (5.22)-(5.23).
#include <array>

#include "control/controller_io.hpp"

namespace trotlab {

/// What a trunk controller sees at one control tick.
struct TrunkContext {
  const ControllerInput* in = nullptr;
  const Data* data = nullptr;  ///< the measured state set, dynamics computed
  Mat3 R_WB = Mat3::Identity(), R_WH = Mat3::Identity();
  double dt = 0.0;             ///< [s] since the previous tick
  long tick = 0;               ///< control ticks since reset
  std::array<bool, kNumLegs> stance{};    ///< feet that carry the trunk this tick
  std::array<Vec3, kNumLegs> p_contact;   ///< their contact points, World [m]
  std::array<Vec3, kNumLegs> next_foothold;  ///< each leg's planned touchdown, World [m]
  double ground = 0.0;  ///< reference ground height under the robot [m]
  double height_lo = -1e300, height_hi = 1e300;  ///< CoM heights keeping the feet in reach [m]
  bool gravity_compensation = false;  ///< GC: the PD wrench carries m g
};

/// A trunk controller's answer for one tick.
struct TrunkCommand {
  Wrench w_d;              ///< desired wrench about the CoM, World [N, N m]
  int source = 0;          ///< 0 PD, 1 MPC, 2 MPC last solution shifted, 3 PD fallback
  bool mpc_solved = false; ///< an MPC solve ran this tick
};

class TrunkController {
 public:
  virtual ~TrunkController() = default;
  virtual TrunkCommand calcCommand(const TrunkContext& c) = 0;
};

}  // namespace trotlab
