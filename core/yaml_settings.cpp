#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/json_writer.hpp"
#include "core/parse.hpp"
#include "core/settings.hpp"

namespace trotlab {

std::string Range::str() const {
  return std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]") +
         (automatic ? " or auto" : "");
}

namespace {
std::string joined(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

/// The integers of a range, clipped to int.
void intBounds(const Range& r, int& lo, int& hi) {
  lo = r.lo < -2147483648.0 ? std::numeric_limits<int>::min()
                            : static_cast<int>(std::ceil(r.lo + (r.lo_open ? 0.5 : 0.0)));
  hi = r.hi > 2147483647.0 ? std::numeric_limits<int>::max()
                           : static_cast<int>(std::floor(r.hi - (r.hi_open ? 0.5 : 0.0)));
}

bool parseBool(const std::string& name, const std::string& text) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw InputError(name + ": '" + text + "' is not a boolean (true or false)");
}

/// "[a, b]" (a YAML flow list, items may be quoted) -> {"a", "b"}; "" or "[]" -> {}; any
/// other text is one item (so that "700@1+0.1@world:0,1,0" stays one push).
std::vector<std::string> parseNameList(const std::string& name, const std::string& text) {
  const auto b = text.find_first_not_of(" \t"), e = text.find_last_not_of(" \t");
  const std::string t = (b == std::string::npos) ? "" : text.substr(b, e - b + 1);
  if (t.empty()) return {};
  if (t.front() != '[') return {t};
  YAML::Node n;
  try {
    n = YAML::Load(t);
  } catch (const YAML::Exception&) {
    throw InputError(name + ": '" + text + "' is not a list like [a, b]");
  }
  if (!n.IsSequence()) throw InputError(name + ": '" + text + "' is not a list like [a, b]");
  std::vector<std::string> items;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) throw InputError(name + " item " + std::to_string(i + 1) + ": expected a single value");
    items.push_back(n[i].Scalar());
  }
  return items;
}

/// A YAML scalar that reads back as the same string, also inside a flow list: plain when
/// it is a simple word, else double-quoted with escapes.
std::string yamlScalar(const std::string& s) {
  const bool plain =
      !s.empty() && s.find_first_of(",[]{}#&*!|>'\"%@`:\\ \t\r\n") == std::string::npos &&
      s.front() != '-' && s.front() != '?' && s != "~" && s != "null" && s != "true" &&
      s != "false";
  if (plain) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') q += '\\', q += c;
    else if (c == '\n') q += "\\n";
    else if (c == '\t') q += "\\t";
    else if (c == '\r') q += "\\r";
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      q += buf;
    } else q += c;
  }
  return q + "\"";
}
}  // namespace

void checkRange(const std::string& name, double value, const std::string& unit, const Range& r) {
  if (r.automatic && isAuto(value)) return;
  if (!std::isfinite(value) || !r.contains(value)) {
    throw InputError(name + " = " + fmt(value) + (unit.empty() ? "" : " " + unit) +
                     " is outside the allowed range " + r.str());
  }
}

void checkChoice(const std::string& name, const std::string& value, const Choices& choices) {
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    throw InputError(name + ": '" + value + "' is not one of " + joined(choices));
  }
}

std::string checkQuantity(const std::string& name, const std::string& value, const char* unit,
                          const Range& r, const Choices& words) {
  if (std::find(words.begin(), words.end(), value) != words.end()) return value;
  double x = 0.0;
  try {
    x = parseDouble(name, value);
  } catch (const InputError&) {
    throw InputError(name + ": '" + value + "' is neither a number [" + unit + "] in " + r.str() +
                     " nor one of " + joined(words));
  }
  checkRange(name, x, unit, r);
  return formatShortestNumber(x);
}

// ---- documentation --------------------------------------------------------------------------

void SettingsDocumenter::field(const char* key, double& v, const char* unit, const Range& r,
                               const char* doc) {
  out_ << "  " << path_.name(key) << " [" << unit << "] = " << (isAuto(v) ? "auto" : fmt(v))
       << "  " << r.str() << "  " << doc << "\n";
}
void SettingsDocumenter::field(const char* key, int& v, const char* unit, const Range& r,
                               const char* doc) {
  out_ << "  " << path_.name(key) << " [" << unit << "] = " << v << "  " << r.str() << "  "
       << doc << "\n";
}
void SettingsDocumenter::flag(const char* key, bool& v, const char* doc) {
  out_ << "  " << path_.name(key) << " = " << (v ? "true" : "false") << "  true|false  " << doc
       << "\n";
}
void SettingsDocumenter::choice(const char* key, std::string& v, const Choices& c,
                                const char* doc) {
  out_ << "  " << path_.name(key) << " = " << v << "  " << joined(c, "|") << "  " << doc << "\n";
}
void SettingsDocumenter::quantity(const char* key, std::string& v, const char* unit,
                                  const Range& r, const Choices& words, const char* doc) {
  out_ << "  " << path_.name(key) << " [" << unit << "] = " << v << "  " << r.str() << "|"
       << joined(words, "|") << "  " << doc << "\n";
}
void SettingsDocumenter::text(const char* key, std::string& v, const char* doc) {
  out_ << "  " << path_.name(key) << " = " << (v.empty() ? "\"\"" : v) << "  " << doc << "\n";
}
void SettingsDocumenter::list(const char* key, std::vector<std::string>& v, const char* doc) {
  out_ << "  " << path_.name(key) << " = [" << joined(v) << "]  " << doc << "\n";
}

// ---- YAML reading ---------------------------------------------------------------------------

struct YamlSettingsReader::Impl {
  YAML::Node node;
  std::string where;
  std::set<std::string> read;
  std::string name(const char* key) const {
    if (where.empty()) return key;
    return where + (where.back() == ':' ? " " : ".") + key;
  }
  /// The node of `key` (and marks it read); false if the key is absent.
  bool get(const char* key, YAML::Node& out) {
    read.insert(key);
    if (!node || !node.IsMap()) return false;
    const YAML::Node& map = node;  // const: a lookup must not insert the key
    const YAML::Node n = map[key];
    if (!n.IsDefined()) return false;
    out = n;
    return true;
  }
  std::string scalar(const YAML::Node& n, const char* key, const char* what) const {
    if (!n.IsScalar()) {
      throw InputError(name(key) + ": expected " + what +
                       (n.IsSequence() ? ", not a list" : n.IsMap() ? ", not a map" : ""));
    }
    return n.Scalar();
  }
};

YamlSettingsReader::YamlSettingsReader(const YAML::Node& node, std::string where)
    : impl_(new Impl{node, std::move(where), {}}) {
  if (node && !node.IsNull() && !node.IsMap()) {
    const std::string w = impl_->where;
    delete impl_;
    impl_ = nullptr;
    throw InputError(w + ": expected a map of settings");
  }
}

YamlSettingsReader::~YamlSettingsReader() { delete impl_; }

std::string YamlSettingsReader::childWhere(const char* key) const { return impl_->name(key); }

YAML::Node YamlSettingsReader::child(const char* key) {
  YAML::Node n;
  if (!impl_->get(key, n)) return YAML::Node();  // absent: an empty section
  return n;
}

void YamlSettingsReader::field(const char* key, double& v, const char* unit, const Range& r,
                               const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  const std::string text = impl_->scalar(n, key, r.automatic ? "a number or auto" : "a number");
  v = r.automatic && text == "auto" ? kAuto : parseDouble(impl_->name(key), text);
  checkRange(impl_->name(key), v, unit, r);
}

void YamlSettingsReader::field(const char* key, int& v, const char* unit, const Range& r,
                               const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  int lo = 0, hi = 0;
  intBounds(r, lo, hi);
  (void)unit;
  v = parseInteger(impl_->name(key), impl_->scalar(n, key, "a whole number"), lo, hi);
}

void YamlSettingsReader::flag(const char* key, bool& v, const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  v = parseBool(impl_->name(key), impl_->scalar(n, key, "true or false"));
}

void YamlSettingsReader::choice(const char* key, std::string& v, const Choices& c, const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  const std::string s = impl_->scalar(n, key, ("one of " + joined(c)).c_str());
  checkChoice(impl_->name(key), s, c);
  v = s;
}

void YamlSettingsReader::quantity(const char* key, std::string& v, const char* unit,
                                  const Range& r, const Choices& words, const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  const std::string what = "a number [" + std::string(unit) + "] or one of " + joined(words);
  v = checkQuantity(impl_->name(key), impl_->scalar(n, key, what.c_str()), unit, r, words);
}

void YamlSettingsReader::text(const char* key, std::string& v, const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  v = impl_->scalar(n, key, "a single name or path");
}

void YamlSettingsReader::list(const char* key, std::vector<std::string>& v, const char*) {
  YAML::Node n;
  if (!impl_->get(key, n)) return;
  if (n.IsNull()) {
    v.clear();
    return;
  }
  if (!n.IsSequence()) {
    throw InputError(impl_->name(key) + ": expected a list, e.g. [a, b]" +
                     (n.IsMap() ? " (got a map)" : " (got one value)"));
  }
  std::vector<std::string> items;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      throw InputError(impl_->name(key) + " item " + std::to_string(i + 1) +
                       ": expected a single value");
    }
    items.push_back(n[i].Scalar());
  }
  v = items;
}

void YamlSettingsReader::finish() {
  if (!impl_->node || impl_->node.IsNull()) return;
  for (const auto& kv : impl_->node) {
    if (!kv.first.IsScalar()) throw InputError(impl_->where + ": a key that is not a single name");
    const std::string k = kv.first.Scalar();
    if (!impl_->read.count(k)) {
      throw InputError(impl_->name(k.c_str()) + ": unknown key (allowed here: " +
                       joined(std::vector<std::string>(impl_->read.begin(), impl_->read.end())) +
                       ")");
    }
  }
}

// ---- YAML writing ---------------------------------------------------------------------------

bool YamlSettingsWriter::wanted(const char* key) const {
  return indent_ > 0 || only_.empty() || std::find(only_.begin(), only_.end(), key) != only_.end();
}

void YamlSettingsWriter::line(const std::string& text, const std::string& comment) {
  out_ << std::string(static_cast<std::size_t>(indent_), ' ') << text;
  if (!comment.empty()) out_ << "  # " << comment;
  out_ << '\n';
}
void YamlSettingsWriter::field(const char* key, double& v, const char* unit, const Range& r,
                               const char* doc) {
  if (!wanted(key)) return;
  line(std::string(key) + ": " + (isAuto(v) ? std::string("auto") : formatShortestNumber(v)),
       std::string("[") + unit + "] " + r.str() + " " + doc);
}
void YamlSettingsWriter::field(const char* key, int& v, const char* unit, const Range& r,
                               const char* doc) {
  if (!wanted(key)) return;
  line(std::string(key) + ": " + std::to_string(v),
       std::string("[") + unit + "] " + r.str() + " " + doc);
}
void YamlSettingsWriter::flag(const char* key, bool& v, const char* doc) {
  if (!wanted(key)) return;
  line(std::string(key) + ": " + (v ? "true" : "false"), doc);
}
void YamlSettingsWriter::choice(const char* key, std::string& v, const Choices& c,
                                const char* doc) {
  if (!wanted(key)) return;
  line(std::string(key) + ": " + yamlScalar(v), joined(c, "|") + " " + doc);
}
void YamlSettingsWriter::quantity(const char* key, std::string& v, const char* unit,
                                  const Range& r, const Choices& words, const char* doc) {
  if (!wanted(key)) return;
  line(std::string(key) + ": " + yamlScalar(v),
       std::string("[") + unit + "] " + r.str() + "|" + joined(words, "|") + " " + doc);
}
void YamlSettingsWriter::text(const char* key, std::string& v, const char* doc) {
  if (!wanted(key)) return;
  line(std::string(key) + ": " + (v.empty() ? std::string("\"\"") : yamlScalar(v)), doc);
}
void YamlSettingsWriter::list(const char* key, std::vector<std::string>& v, const char* doc) {
  if (!wanted(key)) return;
  std::string items;
  for (const auto& i : v) items += (items.empty() ? "" : ", ") + yamlScalar(i);
  line(std::string(key) + ": [" + items + "]", doc);
}

// ---- --set ----------------------------------------------------------------------------------

bool SettingsSetter::matches(const char* key) {
  const std::string full = path_.name(key);
  keys_.push_back(full);
  if (done_ || full != key_) return false;
  done_ = true;
  return true;
}

void SettingsSetter::field(const char* key, double& v, const char* unit, const Range& r,
                           const char*) {
  if (!matches(key)) return;
  const double x = r.automatic && value_ == "auto" ? kAuto : parseDouble(name(key), value_);
  checkRange(name(key), x, unit, r);
  v = x;
}
void SettingsSetter::field(const char* key, int& v, const char*, const Range& r, const char*) {
  if (!matches(key)) return;
  int lo = 0, hi = 0;
  intBounds(r, lo, hi);
  v = parseInteger(name(key), value_, lo, hi);
}
void SettingsSetter::flag(const char* key, bool& v, const char*) {
  if (matches(key)) v = parseBool(name(key), value_);
}
void SettingsSetter::choice(const char* key, std::string& v, const Choices& c, const char*) {
  if (!matches(key)) return;
  checkChoice(name(key), value_, c);
  v = value_;
}
void SettingsSetter::quantity(const char* key, std::string& v, const char* unit, const Range& r,
                              const Choices& words, const char*) {
  if (matches(key)) v = checkQuantity(name(key), value_, unit, r, words);
}
void SettingsSetter::text(const char* key, std::string& v, const char*) {
  if (matches(key)) v = value_;
}
void SettingsSetter::list(const char* key, std::vector<std::string>& v, const char*) {
  if (matches(key)) v = parseNameList(name(key), value_);
}

void SettingsSetter::finish() const {
  if (done_) return;
  // Suggest the keys of the same section (or, for a bad section, the sections).
  const auto dot = key_.rfind('.');
  const std::string section = dot == std::string::npos ? "" : key_.substr(0, dot + 1);
  std::vector<std::string> near;
  std::set<std::string> sections;
  for (const auto& k : keys_) {
    if (!section.empty() && k.rfind(section, 0) == 0) near.push_back(k);
    const auto d = k.find('.');
    sections.insert(d == std::string::npos ? k : k.substr(0, d));
  }
  const std::string allowed =
      near.empty() ? "sections and keys: " +
                         joined(std::vector<std::string>(sections.begin(), sections.end()))
                   : "keys of " + section.substr(0, section.size() - 1) + ": " + joined(near);
  throw InputError(what_ + " " + key_ + "=" + value_ + ": unknown key (" + allowed + ")");
}

}  // namespace trotlab
