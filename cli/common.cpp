#include "cli/common.hpp"

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "models/model.hpp"

namespace trotlab::cli {

std::vector<std::string> resolveRobots(const std::string& robot) {
  std::vector<std::string> robots;
  if (robot == "all") robots = shippedRobotNames();
  else robots.push_back(robot);
  for (const auto& r : robots) Model::load(r);
  return robots;
}

namespace {
// Options take text and are parsed strictly by trotlab (one message style for all).
std::string helpText(const std::string& unit, const std::string& doc, const std::string& def) {
  return doc + (unit.empty() ? "" : " [" + unit + "]") + " (default " + def + ")";
}
}  // namespace

CLI::Option* addNumber(CLI::App& app, const std::string& name, double& value,
                       const std::string& unit, const std::string& doc) {
  auto* opt = app.add_option_function<std::string>(
      name, [&value, name](const std::string& s) { value = parseDouble(name, s); },
      helpText(unit, doc, fmt(value)));
  opt->type_name("NUM");
  return opt;
}

CLI::Option* addInteger(CLI::App& app, const std::string& name, int& value,
                        const std::string& unit, const std::string& doc, const Range& range) {
  const int lo = static_cast<int>(std::ceil(std::max(range.lo, -2147483648.0)));
  const int hi = static_cast<int>(std::floor(std::min(range.hi, 2147483647.0)));
  auto* opt = app.add_option_function<std::string>(
      name, [&value, name, lo, hi](const std::string& s) { value = parseInteger(name, s, lo, hi); },
      helpText(unit, doc, std::to_string(value)));
  opt->type_name("INT");
  return opt;
}

ControlConfiguration findConfigurationFor(const std::string& what, const std::string& name) {
  try {
    return findConfiguration(name);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

}  // namespace trotlab::cli
