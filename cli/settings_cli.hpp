#pragma once
// The settings tree on the command line: --config FILE (a YAML settings tree; a run's
// settings.yaml is one), --set KEY=VALUE (repeatable), and each subcommand's flags as
// shorthands for keys. Precedence: the subcommand's defaults < the config file < flags and
// --set; a key given twice on the command line is an error, not "last one wins".
#include <CLI/CLI.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/settings_file.hpp"
#include "analysis/settings_tree.hpp"

namespace trotlab::cli {

class SettingsOptions {
 public:
  /// Adds --config and --set to `sub`; `defaults` are the subcommand's (shown in --help).
  /// `sections` lists the top-level keys this subcommand uses (others in a config file or
  /// --set are errors: they would have no effect).
  SettingsOptions(CLI::App& sub, Settings defaults, std::vector<std::string> sections);

  /// A flag that sets `key` (its value parsed and checked as the key's).
  void shorthand(const std::string& flag, const std::string& key, const std::string& doc);
  /// A repeatable flag whose values make the list `key`.
  void listShorthand(const std::string& flag, const std::string& key, const std::string& doc);
  /// A flag without value that sets the boolean `key` to true.
  /// A flag without a value that sets `key` to `value` ("true" for a flag key).
  void switchShorthand(const std::string& flag, const std::string& key, const std::string& doc,
                       const std::string& value = "true");

  /// The effective settings: defaults, then the config file (relative paths in it resolved
  /// against its folder), then flags and --set in the order given.
  Settings resolve() const;
  /// The keys set on the command line by the last resolve(), each with the flag or "--set"
  /// that set it.
  const std::map<std::string, std::string>& givenKeys() const { return *given_; }
  /// The top-level keys this subcommand takes.
  const std::vector<std::string>& sections() const { return sections_; }

 private:
  struct Shorthand {
    std::string flag, key;
    bool is_switch = false;
    std::string switch_value;  ///< what a switch sets
    std::shared_ptr<std::string> value;
    std::shared_ptr<bool> on;
    std::shared_ptr<std::vector<std::string>> values;  ///< list shorthands
  };
  CLI::App& sub_;
  Settings defaults_;
  std::string doc_;  ///< documentation of the defaults (one line per key)
  std::vector<std::string> sections_;
  std::shared_ptr<std::string> config_;
  std::shared_ptr<std::vector<std::string>> sets_;
  std::vector<Shorthand> shorthands_;
  std::shared_ptr<std::map<std::string, std::string>> given_ =
      std::make_shared<std::map<std::string, std::string>>();
};

}  // namespace trotlab::cli
