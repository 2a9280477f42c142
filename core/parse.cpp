#include "core/parse.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace trotlab {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}
}  // namespace

double parseDouble(const std::string& what, const std::string& text) {
  const std::string t = trim(text);
  double value = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (t.empty() || ec != std::errc() || ptr != last) {
    throw InputError(what + ": '" + text + "' is not a number");
  }
  if (!std::isfinite(value)) throw InputError(what + ": '" + text + "' is not a finite number");
  return value;
}

int parseInteger(const std::string& what, const std::string& text, int lo, int hi) {
  const double d = parseDouble(what, text);
  if (d != std::floor(d)) throw InputError(what + ": '" + text + "' is not an integer");
  if (d < lo || d > hi) {
    throw InputError(what + " = " + trim(text) + " is outside the allowed range [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(d);
}

std::vector<double> parseDoubleList(const std::string& what, const std::string& text,
                                    std::size_t expected, double max_abs) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                            : comma - start);
    const std::string name = what + " item " + std::to_string(values.size() + 1);
    values.push_back(parseDouble(name, item));
    if (max_abs > 0.0 && std::abs(values.back()) > max_abs) {
      throw InputError(name + " = " + trim(item) + " is outside the allowed range [-" +
                       fmt(max_abs) + ", " + fmt(max_abs) + "]");
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (expected > 0 && values.size() != expected) {
    throw InputError(what + ": expected " + std::to_string(expected) +
                     " comma-separated numbers, got " + std::to_string(values.size()));
  }
  return values;
}

}  // namespace trotlab
