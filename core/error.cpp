#include "core/error.hpp"

#include <cstdio>

namespace trotlab {

void require(bool cond, const std::string& message) {
  if (!cond) throw InputError(message);
}

std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace trotlab
