#include "control/configuration.hpp"

#include "core/error.hpp"

namespace trotlab {

std::vector<std::string> configurationNames() { return {"C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8"}; }

ControlConfiguration findConfiguration(const std::string& name) {
  ControlConfiguration c;
  c.name = name;
  if (name == "C1") { c.qp = c.li = c.gc = true; }
  else if (name == "C2") { c.qp = c.li = c.gc = c.ic = true; }
  else if (name == "C3") { c.qp = c.li = c.ic = true; }
  else if (name == "C4") { c.li = c.ic = c.mpc = true; }
  else if (name == "C5") { c.ic = c.mpc = true; }
  else if (name == "C6") { c.mpc = true; }
  else if (name == "C7") { c.mpc = c.wbc = true; }
  else if (name == "C8") { c.qp = c.gc = c.wbc = true; }
  else {
    throw InputError("unknown configuration '" + name +
                     "' (allowed: C1, C2, C3, C4, C5, C6, C7, C8)");
  }
  return c;
}

std::string ControlConfiguration::describe() const {
  std::string s;
  auto add = [&](bool on, const char* n) {
    if (on) s += (s.empty() ? "" : "+") + std::string(n);
  };
  add(qp, wbc ? "PD" : "QP");  // QP: the PD trunk controller's torque mapper
  add(li, "LI");
  add(gc, "GC");
  add(ic, "IC");
  add(mpc, "MPC");
  add(wbc, "WBC");
  return s;
}

}  // namespace trotlab
