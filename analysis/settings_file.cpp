#include "analysis/settings_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include <cstdlib>
#include <ctime>

#include "core/atomic_file.hpp"
#include "core/input_file.hpp"
#include "core/sha256.hpp"
#include "models/robot_description.hpp"

#ifndef TROTLAB_VERSION
#define TROTLAB_VERSION "unknown"
#endif
#ifndef TROTLAB_GIT_COMMIT
#define TROTLAB_GIT_COMMIT "unknown"
#endif

namespace trotlab {

namespace fs = std::filesystem;

namespace {
std::string g_command_line;
}  // namespace

void setCommandLine(int argc, char** argv) {
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_of(" \t'\"\\$`") == std::string::npos;
    g_command_line += (i ? " " : "") + (plain ? a : "'" + a + "'");
  }
}

const std::string& commandLine() { return g_command_line; }


namespace {
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// A relative path given in a settings file is relative to the file's folder.
void resolveRelative(std::string& value, const fs::path& folder) {
  if (value.empty() || value == "all") return;
  const fs::path p(value);
  if (p.is_absolute()) return;
  // A robot named like a shipped model stays a name.
  const auto names = shippedRobotNames();
  if (std::find(names.begin(), names.end(), value) != names.end()) return;
  value = (folder / p).lexically_normal().string();
}
/// A path as the settings file records it: absolute (relative paths are the command's, from
/// its working directory), so that the file reruns the run from any folder.
void makeAbsolute(std::string& value) {
  if (value.empty() || value == "all") return;
  const auto names = shippedRobotNames();
  if (std::find(names.begin(), names.end(), value) != names.end()) return;
  std::error_code ec;
  const fs::path p = fs::absolute(fs::path(value), ec);
  if (!ec) value = p.lexically_normal().string();
}
}  // namespace

void readSettingsTree(const YAML::Node& root, const std::string& where,
                      const std::vector<std::string>& sections, const std::string& command,
                      const fs::path& folder, Settings& s) {
  if (!root || root.IsNull()) return;
  if (!root.IsMap()) throw InputError(where + " must be a YAML map of settings");
  YAML::Node tree(YAML::NodeType::Map);
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) throw InputError(where + ": a key that is not a single name");
    const std::string key = kv.first.Scalar();
    if (key == "provenance") continue;  // a settings.yaml's record of its run
    if (std::find(sections.begin(), sections.end(), key) == sections.end()) {
      throw InputError(where + ": '" + key + "' has no effect on '" + command +
                       "' (it takes: " + joined(sections) + ")");
    }
    tree[key] = kv.second;
  }
  const Settings before = s;
  YamlSettingsReader reader(tree, where + ":");
  s.visit(reader);
  reader.finish();
  if (s.robot != before.robot) resolveRelative(s.robot, folder);
  if (s.scenario != before.scenario) resolveRelative(s.scenario, folder);
  if (s.margin_inputs.touchdowns != before.margin_inputs.touchdowns) {
    resolveRelative(s.margin_inputs.touchdowns, folder);
  }
  if (s.query.heightmap != before.query.heightmap) resolveRelative(s.query.heightmap, folder);
}

void readSettingsFile(const fs::path& path, const std::string& what,
                      const std::vector<std::string>& sections, const std::string& command,
                      Settings& s) {
  const YAML::Node root = loadYamlFile(path, what);
  if (root && !root.IsNull() && !root.IsMap()) {
    throw InputError(what + ": '" + path.string() + "' must be a YAML map");
  }
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  readSettingsTree(root, what + " " + path.string(), sections, command, folder, s);
}

std::string versionText() {
  return std::string("trotlab ") + TROTLAB_VERSION + " (commit " + TROTLAB_GIT_COMMIT + ")";
}

std::string nowUtc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string formatProvenance(const std::vector<std::string>& robots,
                             const std::string& started_utc, bool reproducible,
                             const std::string& extra) {
  auto quoted = [](const std::string& v) {
    std::string q = "\"";
    for (char c : v) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  };
  std::string out =
      "provenance:  # a record of the run; --config ignores this section\n"
      "  trotlab_version: " + quoted(TROTLAB_VERSION) + "\n"
      "  git_commit: " + quoted(TROTLAB_GIT_COMMIT) + "\n"
      "  command_line: " + quoted(commandLine()) + "\n"
      "  robot_files:\n";
  for (const auto& r : robots) {
    const std::string file = findRobotUrdf(r).string();
    out += "    - {file: " + quoted(file) + ", sha256: " +
           quoted(calcSha256(readInputFile(file, "robot", kMaxUrdfBytes))) + "}\n";
  }
  // A measured latency makes the run depend on this machine's speed and load.
  out += reproducible ? "  reproducible: true  # same settings, same outputs (timings aside)\n"
                      : "  reproducible: false  # mpc.latency = measured: the run depends on "
                        "this machine's speed and load\n";
  out += extra;
  out +=
      "  started_utc: " + quoted(started_utc) + "\n"
      "  finished_utc: " + quoted(nowUtc()) + "\n";
  return out;
}

std::string formatSettingsFile(Settings s, const std::vector<std::string>& sections,
                               const std::string& started_utc,
                               const std::vector<std::string>& robots) {
  makeAbsolute(s.robot);
  makeAbsolute(s.scenario);
  makeAbsolute(s.margin_inputs.touchdowns);
  makeAbsolute(s.query.heightmap);
  return "# trotlab settings: the complete effective settings of this run (every key, defaults\n"
         "# filled in). Reproduce the run with: trotlab SUBCOMMAND --config settings.yaml --out DIR\n" +
         formatProvenance(robots, started_utc, s.control.mpc.latency != "measured", "") +
         writeSettingsYaml(s, sections);
}

void writeSettingsFile(const fs::path& dir, const Settings& s,
                       const std::vector<std::string>& sections, const std::string& started_utc,
                       const std::vector<std::string>& robots, const std::string& name) {
  writeFileAtomically(dir / name, formatSettingsFile(s, sections, started_utc, robots));
}

}  // namespace trotlab
