#pragma once
// One settings struct per algorithm (TOWR / OCS2 style). Each struct lists its fields once,
// with unit, valid range or choices and meaning, in a member template `visit(V&)`; the
// visitors below use that one list to load YAML (rejecting unknown keys and wrong types),
// write it back, set a field by its dotted name (`--set mpc.samples=40`), check ranges and
// print documentation.
//
//   struct SwingSettings {
//     double step_height = 0.10;
//     std::string shape = "ellipse";
//     template <class V> void visit(V& v) {
//       v.field("step_height", step_height, "m", Range::closed(0.0, 0.5), "apex height h_s");
//       v.choice("shape", shape, {"ellipse", "spline"}, "swing path");
//     }
//   };
//
// Field kinds: field (double or int, with unit and range), flag (bool), choice (one of a
// list of names), quantity (a number with unit and range, or one of a few words, e.g.
// `mpc.latency: 0.01 | measured`), text (a name or path), list (names), and section (a
// nested struct with its own visit(), addressed as "section.key").
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace YAML {
class Node;
}

namespace trotlab {

/// The value of a number key that scales with the robot: `auto` in YAML and --set, resolved
/// to a number from the robot's own size where a robot is bound (control/scaled_defaults.hpp).
inline constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();
inline bool isAuto(double v) { return std::isnan(v); }

/// A valid range; bounds may be open (exclusive) or closed (inclusive). `automatic`: the key
/// may also be `auto` (kAuto).
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool automatic = false;
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range openLow(double lo, double hi) { return {lo, hi, true, false}; }
  /// This range, or `auto`.
  Range orAuto() const {
    Range r = *this;
    r.automatic = true;
    return r;
  }
  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string str() const;
};

using Choices = std::vector<std::string>;

/// Checks a value against its range: InputError naming `name`, the value and the range.
void checkRange(const std::string& name, double value, const std::string& unit, const Range& r);
/// InputError naming `name` unless `value` is one of `choices`.
void checkChoice(const std::string& name, const std::string& value, const Choices& choices);
/// A quantity's text, normalised: one of `words`, or a number within `r` (written in its
/// shortest round-trip form). InputError naming `name`, the value and what is allowed.
std::string checkQuantity(const std::string& name, const std::string& value, const char* unit,
                          const Range& r, const Choices& words);

/// Dotted names of nested sections: "mpc.samples".
class SettingsPath {
 public:
  explicit SettingsPath(std::string prefix = "") : prefix_(std::move(prefix)) {}
  std::string name(const char* key) const { return prefix_ + key; }
  template <class S, class V>
  void enter(const char* key, S& s, V& visitor) {
    const std::string saved = prefix_;
    prefix_ += std::string(key) + ".";
    s.visit(visitor);
    prefix_ = saved;
  }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string prefix_;
};

/// Visitor: checks every field's range and every choice. With the prefix "--" the fields
/// are named as the flags that set them (max_margin -> --max-margin).
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix) : path_(std::move(prefix)) {}
  void field(const char* key, double& v, const char* unit, const Range& r, const char*) {
    checkRange(name(key), v, unit, r);
  }
  void field(const char* key, int& v, const char* unit, const Range& r, const char*) {
    checkRange(name(key), v, unit, r);
  }
  void flag(const char*, bool&, const char*) {}
  void choice(const char* key, std::string& v, const Choices& c, const char*) {
    checkChoice(name(key), v, c);
  }
  void quantity(const char* key, std::string& v, const char* unit, const Range& r,
                const Choices& words, const char*) {
    checkQuantity(name(key), v, unit, r, words);
  }
  void text(const char*, std::string&, const char*) {}
  void list(const char*, std::vector<std::string>&, const char*) {}
  template <class S>
  void section(const char* key, S& s) {
    path_.enter(key, s, *this);
  }

 private:
  std::string name(const char* key) const {
    std::string n = path_.name(key);
    if (path_.prefix().rfind("--", 0) == 0) {
      for (char& c : n) c = (c == '_') ? '-' : c;
    }
    return n;
  }
  SettingsPath path_;
};

/// Visitor: one line per field, "key [unit] = default  range  doc".
class SettingsDocumenter {
 public:
  void field(const char* key, double& v, const char* unit, const Range& r, const char* doc);
  void field(const char* key, int& v, const char* unit, const Range& r, const char* doc);
  void flag(const char* key, bool& v, const char* doc);
  void choice(const char* key, std::string& v, const Choices& c, const char* doc);
  void quantity(const char* key, std::string& v, const char* unit, const Range& r,
                const Choices& words, const char* doc);
  void text(const char* key, std::string& v, const char* doc);
  void list(const char* key, std::vector<std::string>& v, const char* doc);
  template <class S>
  void section(const char* key, S& s) {
    path_.enter(key, s, *this);
  }
  std::string str() const { return out_.str(); }

 private:
  SettingsPath path_;
  std::ostringstream out_;
};

/// Visitor: reads fields from a YAML map; unknown keys, wrong types (a list where one value
/// belongs, text for a number) and values out of their range are InputErrors.
class YamlSettingsReader {
 public:
  /// `node` must be a map (or null: nothing to read); `where` names it in messages.
  YamlSettingsReader(const YAML::Node& node, std::string where);
  ~YamlSettingsReader();
  YamlSettingsReader(const YamlSettingsReader&) = delete;
  YamlSettingsReader& operator=(const YamlSettingsReader&) = delete;
  void field(const char* key, double& v, const char* unit, const Range& r, const char* doc);
  void field(const char* key, int& v, const char* unit, const Range& r, const char* doc);
  void flag(const char* key, bool& v, const char* doc);
  void choice(const char* key, std::string& v, const Choices& c, const char* doc);
  void quantity(const char* key, std::string& v, const char* unit, const Range& r,
                const Choices& words, const char* doc);
  void text(const char* key, std::string& v, const char* doc);
  void list(const char* key, std::vector<std::string>& v, const char* doc);
  template <class S>
  void section(const char* key, S& s) {
    YamlSettingsReader sub(child(key), childWhere(key));
    s.visit(sub);
    sub.finish();
  }
  /// Throws if the map holds a key that no field read.
  void finish();

 private:
  YAML::Node child(const char* key);  ///< the section's map (marks the key as read)
  std::string childWhere(const char* key) const;
  struct Impl;
  Impl* impl_;
};

/// Visitor: the settings as YAML text, every field with its unit, range and meaning as a
/// comment; numbers with 17 significant digits so that reading it back gives the same bits.
class YamlSettingsWriter {
 public:
  YamlSettingsWriter() = default;
  /// Only these top-level keys (all if empty): a run's file holds the keys its command takes.
  explicit YamlSettingsWriter(std::vector<std::string> only) : only_(std::move(only)) {}
  void field(const char* key, double& v, const char* unit, const Range& r, const char* doc);
  void field(const char* key, int& v, const char* unit, const Range& r, const char* doc);
  void flag(const char* key, bool& v, const char* doc);
  void choice(const char* key, std::string& v, const Choices& c, const char* doc);
  void quantity(const char* key, std::string& v, const char* unit, const Range& r,
                const Choices& words, const char* doc);
  void text(const char* key, std::string& v, const char* doc);
  void list(const char* key, std::vector<std::string>& v, const char* doc);
  template <class S>
  void section(const char* key, S& s) {
    if (!wanted(key)) return;
    line(std::string(key) + ":", "");
    indent_ += 2;
    s.visit(*this);
    indent_ -= 2;
  }
  std::string str() const { return out_.str(); }

 private:
  bool wanted(const char* key) const;
  void line(const std::string& text, const std::string& comment);
  std::vector<std::string> only_;
  int indent_ = 0;
  std::ostringstream out_;
};

/// Visitor: sets one field by its dotted name from text ("mpc.samples", "40"): parsed as the
/// field's type, checked against its range or choices. InputError naming the key if the
/// value is bad; unknown keys are reported by finish() with the keys that do exist.
class SettingsSetter {
 public:
  SettingsSetter(std::string key, std::string value, std::string what)
      : key_(std::move(key)), value_(std::move(value)), what_(std::move(what)) {}
  void field(const char* key, double& v, const char* unit, const Range& r, const char* doc);
  void field(const char* key, int& v, const char* unit, const Range& r, const char* doc);
  void flag(const char* key, bool& v, const char* doc);
  void choice(const char* key, std::string& v, const Choices& c, const char* doc);
  void quantity(const char* key, std::string& v, const char* unit, const Range& r,
                const Choices& words, const char* doc);
  void text(const char* key, std::string& v, const char* doc);
  void list(const char* key, std::vector<std::string>& v, const char* doc);
  template <class S>
  void section(const char* key, S& s) {
    path_.enter(key, s, *this);
  }
  void finish() const;

 private:
  bool matches(const char* key);
  std::string name(const char* key) const { return what_ + " " + path_.name(key); }
  std::string key_, value_, what_;
  SettingsPath path_;
  bool done_ = false;
  std::vector<std::string> keys_;  ///< every key seen, for the message of finish()
};

template <class S>
void checkSettings(S& s, const std::string& prefix) {
  RangeChecker c(prefix);
  s.visit(c);
}

template <class S>
std::string documentSettings(S& s) {
  SettingsDocumenter d;
  s.visit(d);
  return d.str();
}

/// Reads `s` from the YAML map `node` (fields absent keep their value), then checks ranges.
template <class S>
void readSettings(const YAML::Node& node, const std::string& where, S& s) {
  YamlSettingsReader r(node, where);
  s.visit(r);
  r.finish();
  checkSettings(s, where + ".");
}

template <class S>
std::string writeSettingsYaml(S& s, std::vector<std::string> only = {}) {
  YamlSettingsWriter w(std::move(only));
  s.visit(w);
  return w.str();
}

/// Applies "KEY=VALUE" (as given to --set) to `s`; `what` names the source ("--set").
template <class S>
void setSetting(S& s, const std::string& assignment, const std::string& what) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(what + " '" + assignment + "': expected KEY=VALUE, e.g. mpc.samples=40");
  }
  SettingsSetter setter(assignment.substr(0, eq), assignment.substr(eq + 1), what);
  s.visit(setter);
  setter.finish();
}

}  // namespace trotlab
