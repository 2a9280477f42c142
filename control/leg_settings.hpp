#pragma once
// The legs' settings (legs.*): swing and stance gains, touchdown detection, swing clearance
// and probing on terrain, footstep velocity feedback.
#include "core/settings.hpp"

namespace trotlab {

/// Joint-space gains of the legs. Swing: tau = M_leg (qdd_d + w^2 e + 2 zeta w e_dot) [+ h_a],
/// with M_leg the leg's 3x3 block of M. Stance (LI): tau += kp e + kd e_dot.
struct LegGainSettings {
  // auto: scaled with the robot (control/scaled_defaults.hpp).
  double swing_frequency = kAuto;    ///< swing joint PD natural frequency [rad/s]
  double swing_damping_ratio = 0.8;  ///< [-]
  double stance_kp = kAuto;  ///< stance leg impedance (LI) [N m/rad]
  double stance_kd = kAuto;  ///< [N m s/rad]
  double touchdown_progress = 0.75;  ///< [-] swing share after which contact = touchdown
  double touchdown_height_tolerance = 0.03;  ///< [m] on terrain, an early contact counts as
                                             ///< touchdown only this close below the target
  double swing_clearance = 0.03;  ///< [m] on terrain: foot clearance over obstacles crossed
  double max_step_height = 0.30;  ///< [m] on terrain: cap of the raised swing apex
  double probe_speed = 0.5;   ///< [m/s] on terrain, a foot without contact at the end of its
                              ///< swing reaches down at this speed ...
  double probe_depth = 0.10;  ///< [m] ... this far below the target foothold
  double capture_gain = 1.0;  ///< [-] footstep velocity feedback: the (4.3) prediction is
                              ///< moved by capture_gain sqrt(dz/g) (v - v_cmd)
  template <class V>
  void visit(V& v) {
    v.field("swing_frequency", swing_frequency, "rad/s", Range::closed(0, 200).orAuto(),
            "swing PD natural frequency (gains = M_leg w^2, 2 zeta w M_leg); "
            "auto: scaled with the robot (robot check prints the value and its law)");
    v.field("swing_damping_ratio", swing_damping_ratio, "-", Range::closed(0, 5),
            "swing PD damping ratio");
    v.field("stance_kp", stance_kp, "N*m/rad", Range::closed(0, 1e5).orAuto(),
            "LI stiffness; auto: scaled with the robot (robot check prints the value and its law)");
    v.field("stance_kd", stance_kd, "N*m*s/rad", Range::closed(0, 1e4).orAuto(),
            "LI damping; auto: scaled with the robot (robot check prints the value and its law)");
    v.field("touchdown_progress", touchdown_progress, "-", Range::closed(0, 1),
            "early touchdown accepted after this swing share");
    v.field("touchdown_height_tolerance", touchdown_height_tolerance, "m", Range::closed(0, 1),
            "on terrain: early contact more than this below the target foothold (a front "
            "face, not the foothold) is not a touchdown");
    v.field("swing_clearance", swing_clearance, "m", Range::closed(0, 0.5),
            "on terrain: the swing apex is raised until the foot clears obstacles on its "
            "path by this much");
    v.field("max_step_height", max_step_height, "m", Range::closed(0, 1),
            "on terrain: the raised apex is capped here");
    v.field("probe_speed", probe_speed, "m/s", Range::closed(0, 10),
            "on terrain: a foot still without contact after its swing reaches down this fast");
    v.field("probe_depth", probe_depth, "m", Range::closed(0, 1),
            "on terrain: how far below the target foothold it reaches");
    v.field("capture_gain", capture_gain, "-", Range::closed(0, 5),
            "footstep velocity feedback: the predicted foothold moves by capture_gain "
            "sqrt(dz/g) (v - v_cmd), the capture-point offset of the linear inverted "
            "pendulum of height dz (0 = the plain (4.3) prediction)");
  }
};

}  // namespace trotlab
