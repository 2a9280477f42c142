#include "analysis/settings_file.hpp"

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

fs::path findDataPath(const std::string& relative) {
  if (const char* env = std::getenv("TROTLAB_DATA_DIR")) return fs::path(env) / relative;
  return fs::path(TROTLAB_SOURCE_DIR) / relative;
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

std::string formatSettingsFile(Settings s, const std::vector<std::string>& sections,
                               const std::string& started_utc,
                               const std::vector<std::string>& robots) {
  auto quoted = [](const std::string& v) {
    std::string q = "\"";
    for (char c : v) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  };
  std::string out =
      "# trotlab settings: the complete effective settings of this run (every key, defaults\n"
      "# filled in). Reproduce the run with: trotlab SUBCOMMAND --config settings.yaml --out DIR\n"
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
  out += s.control.mpc.latency == "measured"
             ? "  reproducible: false  # mpc.latency = measured: the run depends on this "
               "machine's speed and load\n"
             : "  reproducible: true  # same settings, same outputs (timings aside)\n";
  out +=
      "  started_utc: " + quoted(started_utc) + "\n"
      "  finished_utc: " + quoted(nowUtc()) + "\n";
  return out + writeSettingsYaml(s, sections);
}

void writeSettingsFile(const fs::path& dir, const Settings& s,
                       const std::vector<std::string>& sections, const std::string& started_utc,
                       const std::vector<std::string>& robots, const std::string& name) {
  writeFileAtomically(dir / name, formatSettingsFile(s, sections, started_utc, robots));
}

}  // namespace trotlab
