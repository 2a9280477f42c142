#include "analysis/spec_reading.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>

#include "analysis/settings_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "models/robot_description.hpp"

namespace trotlab {

namespace fs = std::filesystem;

std::string joinedText(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string yamlQuoted(const std::string& v) {
  std::string q = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') q += '\\', q += c;
    else if (c == '\n') q += "\\n";
    else q += c;
  }
  return q + "\"";
}

namespace {

/// Finds a dotted key's kind, unit and range.
struct KeyFinder {
  std::string key, kind, unit;  ///< kind: double, int, flag, choice, quantity, text, list
  double lo = 0.0, hi = 0.0;
  SettingsPath path;
  bool hit(const char* k) { return kind.empty() && path.name(k) == key; }
  void field(const char* k, double&, const char* u, const Range& r, const char*) {
    if (hit(k)) kind = "double", unit = u, lo = r.lo, hi = r.hi;
  }
  void field(const char* k, int&, const char* u, const Range& r, const char*) {
    if (hit(k)) kind = "int", unit = u, lo = r.lo, hi = r.hi;
  }
  void flag(const char* k, bool&, const char*) {
    if (hit(k)) kind = "flag", unit = "-";
  }
  void choice(const char* k, std::string&, const Choices&, const char*) {
    if (hit(k)) kind = "choice", unit = "-";
  }
  void quantity(const char* k, std::string&, const char* u, const Range& r, const Choices&,
                const char*) {
    if (hit(k)) kind = "quantity", unit = u, lo = r.lo, hi = r.hi;
  }
  void text(const char* k, std::string&, const char*) {
    if (hit(k)) kind = "text", unit = "-";
  }
  void list(const char* k, std::vector<std::string>&, const char*) {
    if (hit(k)) kind = "list", unit = "-";
  }
  template <class S>
  void section(const char* k, S& s) {
    path.enter(k, s, *this);
  }
};

/// Reads a numeric key's value.
struct ValueFinder {
  std::string key;
  double value = 0.0;
  bool found = false;
  SettingsPath path;
  bool hit(const char* k) { return !found && path.name(k) == key; }
  void field(const char* k, double& v, const char*, const Range&, const char*) {
    if (hit(k)) value = v, found = true;
  }
  void field(const char* k, int& v, const char*, const Range&, const char*) {
    if (hit(k)) value = v, found = true;
  }
  void flag(const char*, bool&, const char*) {}
  void choice(const char*, std::string&, const Choices&, const char*) {}
  void quantity(const char*, std::string&, const char*, const Range&, const Choices&, const char*) {}
  void text(const char*, std::string&, const char*) {}
  void list(const char*, std::vector<std::string>&, const char*) {}
  template <class S>
  void section(const char* k, S& s) {
    path.enter(k, s, *this);
  }
};

}  // namespace

double findSpecValue(const Settings& s, const std::string& key) {
  ValueFinder f;
  f.key = key;
  Settings copy = s;
  copy.visit(f);
  if (!f.found) throw InputError("'" + key + "' is not a numeric key of the settings tree");
  return f.value;
}

SpecKey findSpecKey(const std::string& key, const std::string& where, bool allow_robot) {
  KeyFinder f;
  f.key = key;
  Settings s;
  s.visit(f);
  if (f.kind.empty()) {
    // The setter's message lists the keys of the section.
    Settings probe;
    setSetting(probe, key + "=0", where);
    throw InputError(where + ": unknown key '" + key + "'");
  }
  const std::string top = key.substr(0, key.find('.'));
  if (std::find(kRolloutSections.begin(), kRolloutSections.end(), top) == kRolloutSections.end()) {
    throw InputError(where + ": '" + key + "' has no effect on the spec's rollouts (they take: " +
                     joinedText(kRolloutSections) + ")");
  }
  if (!allow_robot && (key == "robot" || key == "controller")) {
    throw InputError(where + ": '" + key + "' is given by the spec's " + key + "s list, not as a "
                     "parameter");
  }
  return {f.key, f.kind, f.unit, f.lo, f.hi};
}

std::string specValueText(const YAML::Node& n, const std::string& where) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) {
    std::string s = "[";
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) throw InputError(where + ": a list item must be a single value");
      s += (i ? ", " : "") + yamlQuoted(n[i].Scalar());
    }
    return s + "]";
  }
  throw InputError(where + ": expected a value or a list of values, not a map");
}

void checkSpecKeys(const YAML::Node& map, const std::string& where,
               const std::vector<std::string>& allowed) {
  if (!map.IsMap()) throw InputError(where + ": expected a map");
  for (const auto& kv : map) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      throw InputError(where + ": unknown key '" + k + "' (allowed: " + joinedText(allowed) + ")");
    }
  }
}

std::vector<std::string> readSpecList(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence()) throw InputError(where + ": expected a list, e.g. [a, b]");
  std::vector<std::string> v;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) throw InputError(where + " item " + std::to_string(i + 1) +
                                           ": expected a single value");
    v.push_back(n[i].Scalar());
  }
  if (v.empty()) throw InputError(where + ": the list is empty");
  return v;
}

double readSpecNumber(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw InputError(where + ": expected a number");
  return parseDouble(where, n.Scalar());
}

double unitUniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

std::string flowList(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + yamlQuoted(v[i]);
  return s + "]";
}

std::string robotLabel(const std::string& spec) { return fs::path(spec).stem().string(); }

std::vector<std::string> readSpecBase(const YAML::Node& root, const std::string& where,
                                      const fs::path& folder, const std::vector<std::string>& sets,
                                      const std::string& command, Settings& base) {
  if (root["base"]) {
    if (!root["base"].IsScalar()) throw InputError(where + ": base: expected a file name");
    fs::path file = root["base"].Scalar();
    if (file.is_relative()) file = folder / file;
    readSettingsFile(file, where + ": base", kRolloutSections, command, base);
  }
  readSettingsTree(root["settings"], where + ": settings", kRolloutSections, command, folder,
                   base);
  std::vector<std::string> set_keys;
  for (const auto& a : sets) {
    const std::string key = a.substr(0, a.find('='));
    findSpecKey(key, "--set", true);
    if (std::find(set_keys.begin(), set_keys.end(), key) != set_keys.end()) {
      throw InputError("--set: " + key + " is given twice (give each key once)");
    }
    set_keys.push_back(key);
    setSetting(base, a, "--set");
  }
  checkSettings(base, "settings.");
  return set_keys;
}

std::vector<SpecScenario> readSpecScenarios(const YAML::Node& sc, const std::string& where,
                                            const fs::path& folder, const Settings& base,
                                            std::set<std::string>& keys) {
  if (!sc) return {{"default", {}}};
  if (!sc.IsSequence() || sc.size() == 0) {
    throw InputError(where + ": scenarios: expected a non-empty list");
  }
  std::vector<SpecScenario> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < sc.size(); ++i) {
    const std::string w = where + ": scenarios item " + std::to_string(i + 1);
    checkSpecKeys(sc[i], w, {"name", "set"});
    if (!sc[i]["name"] || !sc[i]["name"].IsScalar()) throw InputError(w + ": needs a name");
    SpecScenario s;
    s.name = sc[i]["name"].Scalar();
    if (s.name.empty() || s.name.find_first_of(" ,/;\"") != std::string::npos) {
      throw InputError(w + ": name '" + s.name + "' must be one word (no spaces, , / ; \")");
    }
    if (!names.insert(s.name).second) throw InputError(w + ": name '" + s.name + "' is used twice");
    if (sc[i]["set"]) {
      const YAML::Node set = sc[i]["set"];
      if (!set.IsMap()) throw InputError(w + ".set: expected a map of dotted keys to values");
      for (const auto& kv : set) {
        const std::string key = kv.first.Scalar();
        findSpecKey(key, w + ".set");
        std::string value = specValueText(kv.second, w + ".set." + key);
        // A path in a scenario is relative to the spec, as in a config file.
        if (key == "scenario" && !value.empty() && fs::path(value).is_relative()) {
          value = (folder / value).lexically_normal().string();
        }
        Settings probe = base;
        setSetting(probe, key + "=" + value, w + ".set");
        s.set.emplace_back(key, value);
        keys.insert(key);
      }
    }
    out.push_back(s);
  }
  return out;
}

void applyScenario(Settings& s, const SpecScenario& scenario) {
  for (const auto& [k, v] : scenario.set) setSetting(s, k + "=" + v, "scenario " + scenario.name);
}

std::vector<int> readSpecSeeds(const YAML::Node& root, const std::string& where) {
  std::vector<int> seeds;
  if (root["seeds"] && root["trials"]) throw InputError(where + ": give seeds or trials, not both");
  if (root["seeds"]) {
    for (const auto& s : readSpecList(root["seeds"], where + ": seeds"))
      seeds.push_back(parseInteger(where + ": seeds", s, 0, 2147483647));
  } else if (root["trials"]) {
    const int n = parseInteger(where + ": trials",
                               root["trials"].IsScalar() ? root["trials"].Scalar() : "?", 1, 10000);
    for (int k = 1; k <= n; ++k) seeds.push_back(k);
  } else {
    seeds.push_back(0);
  }
  if (std::set<int>(seeds.begin(), seeds.end()).size() != seeds.size()) {
    throw InputError(where + ": seeds: a seed is given twice");
  }
  return seeds;
}

void readSpecStartOffset(const YAML::Node& root, const std::string& where, double& offset_y,
                         double& offset_yaw) {
  const YAML::Node o = root["start_offset"];
  if (!o) return;
  checkSpecKeys(o, where + ": start_offset", {"y", "yaw"});
  if (o["y"]) offset_y = readSpecNumber(o["y"], where + ": start_offset.y");
  if (o["yaw"]) offset_yaw = readSpecNumber(o["yaw"], where + ": start_offset.yaw");
  checkRange(where + ": start_offset.y", offset_y, "m", Range::closed(0, 10));
  checkRange(where + ": start_offset.yaw", offset_yaw, "rad", Range::closed(0, 3.2));
}

void applySeedOffset(Settings& s, int seed, double offset_y, double offset_yaw) {
  if (seed <= 0) return;
  std::mt19937_64 g(static_cast<std::uint64_t>(seed));
  const double y = offset_y * (2.0 * unitUniform(g) - 1.0);
  const double yaw = offset_yaw * (2.0 * unitUniform(g) - 1.0);
  s.rollout.start.y() += y;
  s.rollout.start.z() += yaw;
}

}  // namespace trotlab
