#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "core/json_writer.hpp"
#include "core/parse.hpp"
#include "core/settings.hpp"

namespace trotlab {

std::string Range::str() const {
  return std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
}

void checkRange(const std::string& name, double value, const std::string& unit, const Range& r) {
  if (!std::isfinite(value) || !r.contains(value)) {
    throw InputError(name + " = " + fmt(value) + (unit.empty() ? "" : " " + unit) +
                     " is outside the allowed range " + r.str());
  }
}

void SettingsDocumenter::field(const char* key, double& v, const char* unit, const Range& r,
                               const char* doc) {
  out_ << "  " << key << " [" << unit << "] = " << fmt(v) << "  " << r.str() << "  " << doc
       << "\n";
}
void SettingsDocumenter::field(const char* key, int& v, const char* unit, const Range& r,
                               const char* doc) {
  out_ << "  " << key << " [" << unit << "] = " << v << "  " << r.str() << "  " << doc << "\n";
}

struct YamlSettingsReader::Impl {
  YAML::Node node;
  std::string where;
  std::set<std::string> read;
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

namespace {
double scalarAsDouble(const YAML::Node& n, const std::string& name) {
  if (!n.IsScalar()) throw InputError(name + ": expected a number");
  return parseDouble(name, n.Scalar());
}
}  // namespace

void YamlSettingsReader::field(const char* key, double& v, const char*, const Range&,
                               const char*) {
  impl_->read.insert(key);
  if (!impl_->node || impl_->node.IsNull()) return;
  const YAML::Node n = impl_->node[key];
  if (n) v = scalarAsDouble(n, impl_->where + "." + key);
}

void YamlSettingsReader::field(const char* key, int& v, const char*, const Range& r,
                               const char*) {
  impl_->read.insert(key);
  if (!impl_->node || impl_->node.IsNull()) return;
  const YAML::Node n = impl_->node[key];
  if (!n) return;
  const std::string name = impl_->where + "." + key;
  if (!n.IsScalar()) throw InputError(name + ": expected a number");
  // The range is checked after reading; here only what fits an int.
  const int lo = r.lo < -2e9 ? std::numeric_limits<int>::min() : static_cast<int>(std::ceil(r.lo));
  const int hi = r.hi > 2e9 ? std::numeric_limits<int>::max() : static_cast<int>(std::floor(r.hi));
  v = parseInteger(name, n.Scalar(), lo, hi);
}

void YamlSettingsReader::finish() {
  if (!impl_->node || impl_->node.IsNull()) return;
  for (const auto& kv : impl_->node) {
    if (!kv.first.IsScalar()) throw InputError(impl_->where + ": a key that is not a single name");
    const std::string k = kv.first.Scalar();
    if (!impl_->read.count(k)) {
      std::string allowed;
      for (const auto& a : impl_->read) allowed += (allowed.empty() ? "" : ", ") + a;
      throw InputError(impl_->where + ": unknown key '" + k + "' (allowed: " + allowed + ")");
    }
  }
}

}  // namespace trotlab
