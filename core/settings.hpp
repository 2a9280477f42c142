#pragma once
// One settings struct per algorithm (TOWR style). Each struct lists its fields once, with
// unit, valid range and meaning, in a member template `visit(V&)`; the visitors below use
// that list to load YAML (rejecting unknown keys), check ranges and print documentation.
//
//   struct SwingSettings {
//     double step_height = 0.10;
//     template <class V> void visit(V& v) {
//       v.field("step_height", step_height, "m", Range::closed(0.0, 0.5), "apex height h_s");
//     }
//   };
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace YAML {
class Node;
}

namespace trotlab {

/// A valid range; bounds may be open (exclusive) or closed (inclusive).
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range openLow(double lo, double hi) { return {lo, hi, true, false}; }
  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string str() const;
};

/// Checks a value against its range: InputError naming `name`, the value and the range.
void checkRange(const std::string& name, double value, const std::string& unit, const Range& r);

/// Visitor: checks every field's range. With the prefix "--" the fields are named as the
/// flags that set them (max_margin -> --max-margin).
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix) : prefix_(std::move(prefix)) {}
  void field(const char* key, double& v, const char* unit, const Range& r, const char*) {
    checkRange(name(key), v, unit, r);
  }
  void field(const char* key, int& v, const char* unit, const Range& r, const char*) {
    checkRange(name(key), v, unit, r);
  }

 private:
  std::string name(const char* key) const {
    std::string k = key;
    if (prefix_ == "--") {
      for (char& c : k) c = (c == '_') ? '-' : c;
    }
    return prefix_ + k;
  }
  std::string prefix_;
};

/// Visitor: one line per field, "key [unit] = default  (range)  doc".
class SettingsDocumenter {
 public:
  void field(const char* key, double& v, const char* unit, const Range& r, const char* doc);
  void field(const char* key, int& v, const char* unit, const Range& r, const char* doc);
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

/// Visitor: reads fields from a YAML map; unknown keys and non-numbers are InputErrors.
class YamlSettingsReader {
 public:
  /// `node` must be a map (or null: nothing to read); `where` names it in messages.
  YamlSettingsReader(const YAML::Node& node, std::string where);
  ~YamlSettingsReader();
  void field(const char* key, double& v, const char* unit, const Range& r, const char* doc);
  void field(const char* key, int& v, const char* unit, const Range& r, const char* doc);
  /// Throws if the map holds a key that no field read.
  void finish();

 private:
  struct Impl;
  Impl* impl_;
};

/// Visitor: the range of one field, found by key (flags that set a field check its range).
class RangeFinder {
 public:
  explicit RangeFinder(std::string key) : key_(std::move(key)) {}
  template <class T>
  void field(const char* key, T&, const char*, const Range& r, const char*) {
    if (key_ == key) range_ = r, found_ = true;
  }
  Range range() const {
    if (!found_) throw std::logic_error("no settings field '" + key_ + "'");
    return range_;
  }

 private:
  std::string key_;
  Range range_{0, 0};
  bool found_ = false;
};

template <class S>
Range findSettingRange(S s, const std::string& key) {
  RangeFinder f(key);
  s.visit(f);
  return f.range();
}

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

}  // namespace trotlab
