#include "cli/settings_cli.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "analysis/batch.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "models/model.hpp"
#include "models/robot_description.hpp"


namespace trotlab::cli {

namespace fs = std::filesystem;

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// The line of `key` in the documentation `doc` (default, range), for --help.
std::string defaultText(const std::string& doc, const std::string& key) {
  std::istringstream lines(doc);
  std::string line;
  while (std::getline(lines, line)) {
    const std::string head = "  " + key + " ";
    if (line.rfind(head, 0) == 0) return line.substr(2);
  }
  return key;
}

}  // namespace

SettingsOptions::SettingsOptions(CLI::App& sub, Settings defaults,
                                 std::vector<std::string> sections)
    : sub_(sub),
      defaults_(std::move(defaults)),
      sections_(std::move(sections)),
      config_(std::make_shared<std::string>()),
      sets_(std::make_shared<std::vector<std::string>>()) {
  sub.add_option("--config", *config_,
                 "YAML settings tree (sections and keys below; a run's settings.yaml is one); "
                 "flags and --set override it");
  sub.add_option("--set", *sets_,
                 "KEY=VALUE: set one key of the settings tree by its dotted name, e.g. "
                 "--set mpc.samples=40; repeatable, applied after --config");
  // The keys this subcommand takes, with unit, default and range.
  SettingsDocumenter d;
  Settings shown = defaults_;
  shown.visit(d);
  doc_ = d.str();
  std::istringstream lines(doc_);
  std::string line, footer = "Settings (KEY [unit] = default  range  meaning):\n";
  while (std::getline(lines, line)) {
    const std::string key = line.substr(2, line.find_first_of(" .", 2) - 2);
    if (std::find(sections_.begin(), sections_.end(), key) != sections_.end()) {
      footer += line + "\n";
    }
  }
  sub.footer(footer);
}

void SettingsOptions::shorthand(const std::string& flag, const std::string& key,
                                const std::string& doc) {
  Shorthand s{flag, key, false, "", std::make_shared<std::string>(), nullptr, nullptr};
  sub_.add_option(flag, *s.value, doc + " (= --set " + key + "; " + defaultText(doc_, key) + ")")
      ->type_name("VALUE");
  shorthands_.push_back(s);
}

void SettingsOptions::listShorthand(const std::string& flag, const std::string& key,
                                    const std::string& doc) {
  Shorthand s{flag, key, false, "", nullptr, nullptr, std::make_shared<std::vector<std::string>>()};
  sub_.add_option(flag, *s.values, doc + " (repeatable; = --set " + key + "=[...])")
      ->type_name("VALUE");
  shorthands_.push_back(s);
}

void SettingsOptions::switchShorthand(const std::string& flag, const std::string& key,
                                      const std::string& doc, const std::string& value) {
  Shorthand s{flag, key, true, value, nullptr, std::make_shared<bool>(false), nullptr};
  sub_.add_flag(flag, *s.on, doc + " (= --set " + key + "=" + value + ")");
  shorthands_.push_back(s);
}

Settings SettingsOptions::resolve() const {
  Settings s = defaults_;
  auto allowed = [&](const std::string& key, const std::string& what) {
    const std::string top = key.substr(0, key.find('.'));
    if (std::find(sections_.begin(), sections_.end(), top) == sections_.end()) {
      throw InputError(what + ": '" + top + "' has no effect on 'trotlab " + sub_.get_name() +
                       "' (it takes: " + joined(sections_) + ")");
    }
  };
  if (!config_->empty()) {
    const fs::path path(*config_);
    readSettingsFile(path, "--config", sections_, "trotlab " + sub_.get_name(), s);
  }
  // Command line: flags and --set, each key at most once.
  std::map<std::string, std::string> given;  // key -> where
  auto apply = [&](const std::string& key, const std::string& value, const std::string& what) {
    allowed(key, what);
    const auto it = given.find(key);
    if (it != given.end()) {
      throw InputError(what + ": " + key + " is already set by " + it->second +
                       " (give each key once)");
    }
    given[key] = what;
    setSetting(s, key + "=" + value, what);
  };
  for (const auto& sh : shorthands_) {
    if (sh.is_switch) {
      if (*sh.on) apply(sh.key, sh.switch_value, sh.flag);
    } else if (sh.values) {
      if (!sh.values->empty()) {
        std::string list = "[";
        for (const auto& v : *sh.values) {
          std::string q = "\"";
          for (char c : v) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
          list += (list.size() > 1 ? ", " : "") + q + "\"";
        }
        apply(sh.key, list + "]", sh.flag);
      }
    } else if (const CLI::Option* o = sub_.get_option_no_throw(sh.flag); o && o->count() > 0) {
      apply(sh.key, *sh.value, sh.flag);
    }
  }
  for (const auto& a : *sets_) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set '" + a + "': expected KEY=VALUE, e.g. mpc.samples=40");
    }
    apply(a.substr(0, eq), a.substr(eq + 1), "--set");
  }
  checkSettings(s, "");
  // Keys left `auto` take this robot's values, so that the settings a run records are the
  // numbers it ran with (with `robot: all` each run's job resolves its own).
  if (s.robot != "all") resolveRobotDefaults(*Model::load(s.robot), s);
  *given_ = given;
  return s;
}

}  // namespace trotlab::cli
