#pragma once
// The trunk disturbance of a rollout, decomposed along the control chain (leg-inertia
// compensation, (5.26)-(5.27)). Per control tick, all wrenches [force; moment] about the
// robot's CoM in World axes, over the hold that follows the tick:
//   w_trunk  the trunk controller's desired wrench (PD or MPC), before compensation;
//   w_ic     the compensation added to it, (5.26) w_l = M_ua qdd_d (zero without IC);
//   w_l_d    M_ua qdd_d, whether or not the configuration adds it;
//   w_l_a    M_ua qdd of the legs' actual accelerations over the hold;
//   w_F      the wrench of the distribution's forces: the mapper's at the contact points, the
//            WBC's at the foot centres (where its Jacobian applies them);
//   w_li     the share of the stance leg impedance (LI): the forces its torques add;
//   w_net    the wrench that moves the trunk: m (a_P - g), I_W wdot + w x I_W w of the
//            trunk's actual acceleration over the hold (P the trunk point at the CoM, I_W
//            the composite inertia at the nominal pose: the MPC's single rigid body), less
//            any push;
// and the errors of each link of the chain, which add up to the residual:
//   e_map   = w_F - (w_trunk + w_ic)           what the distribution could not realise;
//   e_ic    = w_ic - w_l_a                     the compensation against the legs' reaction;
//   e_plant = w_net - (w_F + w_li - w_l_a)     what the plant did otherwise (contact forces
//                                              against commanded, leg bias terms, inertia);
//   residual = w_net - w_trunk = e_map + w_li + e_ic + e_plant.
#include <array>
#include <string>
#include <vector>

#include "models/model.hpp"
#include "sim/rollout.hpp"

namespace trotlab {

/// The quantities of the decomposition, in column order.
const std::vector<std::string>& disturbanceQuantities();

struct TrunkDisturbance {
  /// RMS over the window of each component [fx, fy, fz, mx, my, mz] of each quantity, in
  /// the order of disturbanceQuantities() [N, N m].
  std::vector<Vec6> rms;
  long ticks = 0;
  /// On ticks with two stance feet, the moment about the line through their contact points
  /// that the wrench asks for: no contact force there can make it. RMS over those ticks of
  /// w_trunk's, w_ic's and their sum's [N m], and the ticks.
  double rms_line_trunk = 0.0, rms_line_ic = 0.0, rms_line_total = 0.0;
  long line_ticks = 0;
  /// RMS of the force's and the moment's norm of quantity i [N], [N m].
  double rmsForce(int i) const;
  double rmsMoment(int i) const;
};

/// One tick's quantities, in the order of disturbanceQuantities(): sample s and the next
/// one (the hold between them); I_B the composite inertia at the nominal pose in the trunk
/// frame; data: scratch for `model`.
std::vector<Vec6> calcTrunkDisturbanceAt(const Model& model, Data& data, const Mat3& I_B,
                                         const RolloutSample& s, const RolloutSample& next);

/// The moment of wrench w (about p_WC) about the line through p_1 and p_2 [N m].
double calcSupportLineMoment(const Vec6& w, const Vec3& p_WC, const Vec3& p_1, const Vec3& p_2);

/// The decomposition over the ticks in [from, to] of a rollout on `model`.
TrunkDisturbance calcTrunkDisturbance(const Model& model, const RolloutResult& r, double from,
                                      double to);

/// CSV headers ("rms_<quantity>_<component>[unit]") and cells (6 significant digits).
std::vector<std::string> disturbanceHeaders();
std::vector<std::string> disturbanceCells(const TrunkDisturbance& d);

}  // namespace trotlab
