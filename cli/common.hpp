#pragma once
// Shared pieces of the subcommands.
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "control/configuration.hpp"
#include "core/settings.hpp"

namespace trotlab::cli {

/// --robot values: "all" = the shipped models, else the one name or path. Each is loaded
/// once so that a bad robot fails before any work starts.
std::vector<std::string> resolveRobots(const std::string& robot);

/// True if the option was given on the command line.
inline bool given(const CLI::App& app, const std::string& name) {
  const CLI::Option* o = app.get_option_no_throw(name);
  return o != nullptr && o->count() > 0;
}

/// Adds a double option with unit and default in its help text.
CLI::Option* addNumber(CLI::App& app, const std::string& name, double& value,
                       const std::string& unit, const std::string& doc);
/// An integer flag whose values must lie in `range` (checked as it is parsed; the message
/// names the flag and the range).
CLI::Option* addInteger(CLI::App& app, const std::string& name, int& value,
                        const std::string& unit, const std::string& doc, const Range& range);

/// Seeds of every random generator; examples of heightmaps generate.
inline const Range kSeedRange = Range::closed(0, 2147483647);
inline const Range kExamplesRange = Range::closed(1, 1000000);

/// findConfiguration with the flag or key that named it in the message.
ControlConfiguration findConfigurationFor(const std::string& what, const std::string& name);

void addDynamicsCommand(CLI::App& app);
void addGaitCommand(CLI::App& app);
void addLegInertiaCommand(CLI::App& app);
void addRolloutCommand(CLI::App& app);
void addReplayCommand(CLI::App& app);
void addQpCommand(CLI::App& app);
void addRobotCommand(CLI::App& app);
void addStudyCommand(CLI::App& app);
void addSweepCommand(CLI::App& app);
void addTuneCommand(CLI::App& app);
void addFootholdsCommand(CLI::App& app);  ///< footholds, heightmaps generate

}  // namespace trotlab::cli
