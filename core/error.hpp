#pragma once
#include <stdexcept>
#include <string>

namespace trotlab {

/// Bad user input (file, flag, value, model). The CLI prints the message and exits with 2.
/// Messages name the offending value and what is allowed.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// Throws InputError(message) unless cond holds. A message built by concatenation is built
/// before the check: on a per-tick path, test first and build it only to throw.
void require(bool cond, const std::string& message);
/// The same for a fixed message (no string is built unless it throws).
inline void require(bool cond, const char* message) {
  if (!cond) throw InputError(message);
}

/// Formats a double compactly for messages ("%.6g").
std::string fmt(double x);

}  // namespace trotlab
