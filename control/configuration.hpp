#pragma once
// Control configurations C1-C6 of the thesis' Table 5.3.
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
  std::string describe() const;  ///< "QP+LI+GC"
};

/// C1 = QP+LI+GC, C2 = QP+LI+GC+IC, C3 = QP+LI+IC, C4 = LI+IC+MPC, C5 = IC+MPC, C6 = MPC.
/// InputError for other names.
ControlConfiguration findConfiguration(const std::string& name);
std::vector<std::string> configurationNames();

}  // namespace trotlab
