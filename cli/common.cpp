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
    if (!kv.first.IsScalar()) {
      throw InputError("--config: '" + path.string() + "': a key that is not a single name");
    }
    const std::string k = kv.first.Scalar();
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

std::string configScalar(const YAML::Node& cfg, const std::string& key, const std::string& where) {
  const YAML::Node n = cfg[key];
  if (!n.IsScalar()) {
    throw InputError(where + ": " + key + " must be a single value" +
                     (n.IsSequence() ? ", not a list" : n.IsMap() ? ", not a map" : ""));
  }
  return n.Scalar();
}

std::vector<std::string> configList(const YAML::Node& cfg, const std::string& key,
                                    const std::string& where, const std::string& example) {
  const YAML::Node n = cfg[key];
  if (!n.IsSequence()) {
    throw InputError(where + ": " + key + " must be a list, e.g. " + key + ": " + example);
  }
  if (n.size() == 0) throw InputError(where + ": " + key + " is empty (e.g. " + example + ")");
  std::vector<std::string> items;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      throw InputError(where + ": " + key + " item " + std::to_string(i + 1) +
                       " must be a single value (e.g. " + example + ")");
    }
    items.push_back(n[i].Scalar());
  }
  return items;
}

int configInteger(const YAML::Node& cfg, const std::string& key, const std::string& where, int lo,
                  int hi) {
  return parseInteger(where + ": " + key, configScalar(cfg, key, where), lo, hi);
}

}  // namespace trotlab::cli
