#pragma once
// Reading the specs of sweeps and tunings: keys of the settings tree named in a spec, their
// values as --set takes them, lists, scenarios and seeds, each error naming where it is.
#include <cstdint>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "analysis/settings_tree.hpp"

namespace YAML {
class Node;
}

namespace trotlab {

/// A key of the settings tree that a spec varies: its kind (double, int, flag, choice,
/// quantity, text, list), unit and range.
struct SpecKey {
  std::string key, kind, unit;
  double lo = 0.0, hi = 0.0;
};

/// The key's kind, unit and range; InputError if it is unknown, not a rollout's key, or
/// robot / controller (which a spec lists on their own) unless `allow_robot`.
SpecKey findSpecKey(const std::string& key, const std::string& where, bool allow_robot = false);

/// The current value of a numeric key (double or int) of `s`.
double findSpecValue(const Settings& s, const std::string& key);

/// A YAML value as --set takes it: a scalar's text, a sequence as a flow list.
std::string specValueText(const YAML::Node& n, const std::string& where);

/// InputError unless `map` is a map whose keys are all in `allowed`.
void checkSpecKeys(const YAML::Node& map, const std::string& where,
                   const std::vector<std::string>& allowed);

/// A non-empty list of single values.
std::vector<std::string> readSpecList(const YAML::Node& n, const std::string& where);

/// A single number.
double readSpecNumber(const YAML::Node& n, const std::string& where);

/// A named set of overrides of the base settings (a scenario of a sweep or tuning).
struct SpecScenario {
  std::string name;
  std::vector<std::pair<std::string, std::string>> set;  ///< dotted key, value (as --set)
};

/// The base tree of a spec: `base: FILE` (relative to `folder`), then `settings: {...}`,
/// then the --set assignments `sets`; returns the keys --set gave. `command` names the
/// subcommand in messages.
std::vector<std::string> readSpecBase(const YAML::Node& root, const std::string& where,
                                      const std::filesystem::path& folder,
                                      const std::vector<std::string>& sets,
                                      const std::string& command, Settings& base);

/// `scenarios: [{name, set: {KEY: VALUE}}]` (absent: one scenario "default"), each value
/// checked on `base`; the keys set are added to `keys`.
std::vector<SpecScenario> readSpecScenarios(const YAML::Node& node, const std::string& where,
                                            const std::filesystem::path& folder,
                                            const Settings& base, std::set<std::string>& keys);

/// Applies a scenario's overrides.
void applyScenario(Settings& s, const SpecScenario& scenario);

/// `seeds: [..]` or `trials: N` (= seeds 1..N); absent: [0].
std::vector<int> readSpecSeeds(const YAML::Node& root, const std::string& where);

/// `start_offset: {y, yaw}` into offset_y [m] and offset_yaw [rad] (absent: unchanged).
void readSpecStartOffset(const YAML::Node& root, const std::string& where, double& offset_y,
                         double& offset_yaw);

/// A seed's start pose: seed 0 the base one, seed s > 0 offset in y and yaw uniformly
/// within +-offset_y [m] and +-offset_yaw [rad].
void applySeedOffset(Settings& s, int seed, double offset_y, double offset_yaw);

/// A uniform number in [0, 1) from a 64-bit generator, the same on every platform.
double unitUniform(std::mt19937_64& g);

std::string joinedText(const std::vector<std::string>& v, const std::string& sep = ", ");
/// A YAML double-quoted string.
std::string yamlQuoted(const std::string& v);
/// ["a", "b"]
std::string flowList(const std::vector<std::string>& v);
/// The robot's name for labels: a shipped name, or the URDF file's stem.
std::string robotLabel(const std::string& spec);

}  // namespace trotlab
