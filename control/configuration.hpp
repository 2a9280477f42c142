#pragma once
// Control configurations: C1-C6 of the thesis' Table 5.3, and C7-C8 with whole-body control
// in place of the torque mapper (the thesis' future work, 5.6).
#include <string>
#include <vector>

namespace trotlab {

struct ControlConfiguration {
  std::string name;
  bool qp = false;   ///< PD trunk controller (2.15)-(2.16) + torque mapper (5.2)
  bool li = false;   ///< stance leg impedance
  bool gc = false;   ///< gravity compensation: m g feed-forward in the PD trunk wrench.
                     ///< (The legs' joint-space h_a is added in every configuration.)
  bool ic = false;   ///< leg inertia compensation (5.26)-(5.27)
  bool mpc = false;  ///< MPC trunk controller (5.22)
  bool wbc = false;  ///< whole-body control distributes the trunk wrench (instead of the
                     ///< torque mapper); it sees the legs' inertia, so no IC
  std::string describe() const;  ///< "QP+LI+GC"
};

/// C1 = QP+LI+GC, C2 = QP+LI+GC+IC, C3 = QP+LI+IC, C4 = LI+IC+MPC, C5 = IC+MPC, C6 = MPC,
/// C7 = MPC+WBC, C8 = PD+GC+WBC. InputError for other names.
ControlConfiguration findConfiguration(const std::string& name);
std::vector<std::string> configurationNames();

}  // namespace trotlab
