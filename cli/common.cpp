#include "cli/common.hpp"

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"
#include "models/model.hpp"

namespace trotlab::cli {

YAML::Node loadConfig(const std::filesystem::path& path, const std::vector<std::string>& allowed) {
  const YAML::Node root = loadYamlFile(path, "--config");
  if (root.IsNull()) return root;
  if (!root.IsMap()) throw InputError("--config: '" + path.string() + "' must be a YAML map");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string a;
      for (const auto& s : allowed) a += (a.empty() ? "" : ", ") + s;
      throw InputError("--config: '" + path.string() + "': unknown key '" + k +
                       "' (allowed: " + a + ")");
    }
  }
  return root;
}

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
                        const std::string& unit, const std::string& doc) {
  auto* opt = app.add_option_function<std::string>(
      name,
      [&value, name](const std::string& s) {
        const double d = parseDouble(name, s);
        if (d != std::floor(d) || std::abs(d) > 1e9) {
          throw InputError(name + ": '" + s + "' is not an integer");
        }
        value = static_cast<int>(d);
      },
      helpText(unit, doc, std::to_string(value)));
  opt->type_name("INT");
  return opt;
}

}  // namespace trotlab::cli
