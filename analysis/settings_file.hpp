#pragma once
// settings.yaml: the complete effective settings of a run plus its provenance, written into
// every output folder; `--config settings.yaml` reproduces the run.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/settings_tree.hpp"
#include "core/data_path.hpp"

namespace YAML {
class Node;
}

namespace trotlab {

/// The command line of this process (set once by main), for provenance.
void setCommandLine(int argc, char** argv);
const std::string& commandLine();


/// Reads a settings tree from the YAML map `root` onto `s` (absent keys keep their value):
/// only the top-level keys in `sections` are allowed (`command` names who takes them, for
/// the message), a `provenance` section is skipped, and relative paths (robot, scenario,
/// touchdowns) resolve against `folder`. `where` names the source in messages.
void readSettingsTree(const YAML::Node& root, const std::string& where,
                      const std::vector<std::string>& sections, const std::string& command,
                      const std::filesystem::path& folder, Settings& s);
/// readSettingsTree() of a YAML file (its folder resolves relative paths); `what` names the
/// option that gave it ("--config").
void readSettingsFile(const std::filesystem::path& path, const std::string& what,
                      const std::vector<std::string>& sections, const std::string& command,
                      Settings& s);

/// Now as ISO 8601 UTC.
std::string nowUtc();

/// "trotlab VERSION (commit COMMIT)".
std::string versionText();

/// The `provenance` section of a settings.yaml: version, commit, command line, the robots'
/// URDF files and their SHA-256, whether the run is reproducible byte for byte, `extra`
/// (indented lines), start and end time.
std::string formatProvenance(const std::vector<std::string>& robots,
                             const std::string& started_utc, bool reproducible,
                             const std::string& extra);

/// The settings text of a run: a `provenance` section that --config ignores (version,
/// commit, command line, the robots' URDF files and their SHA-256, start and end time), then
/// the complete tree.
/// `sections`: the top-level keys of the command that ran (the file holds all of its keys).
std::string formatSettingsFile(Settings s, const std::vector<std::string>& sections,
                               const std::string& started_utc,
                               const std::vector<std::string>& robots);

/// Writes DIR/NAME (default settings.yaml), see formatSettingsFile.
void writeSettingsFile(const std::filesystem::path& dir, const Settings& s,
                       const std::vector<std::string>& sections, const std::string& started_utc,
                       const std::vector<std::string>& robots,
                       const std::string& name = "settings.yaml");

}  // namespace trotlab
