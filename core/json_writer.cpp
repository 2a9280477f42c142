#include "core/json_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace trotlab {

std::string formatNumber(double x, int digits) {
  if (!std::isfinite(x)) throw std::runtime_error("refusing to write a non-finite number");
  if (x == 0.0) x = 0.0;  // no "-0"
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string formatShortestNumber(double x) {
  for (int digits = 15; digits < 17; ++digits) {
    const std::string s = formatNumber(x, digits);
    if (std::strtod(s.c_str(), nullptr) == x) return s;
  }
  return formatNumber(x, 17);
}

void JsonWriter::newlineIndent() {
  out_ << '\n' << std::string(2 * first_.size(), ' ');
}

void JsonWriter::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ << ',';
    first_.back() = false;
    newlineIndent();
  }
}

JsonWriter& JsonWriter::beginObject() {
  separate();
  out_ << '{';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::endObject() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) newlineIndent();
  out_ << '}';
  return *this;
}
JsonWriter& JsonWriter::beginArray() {
  separate();
  out_ << '[';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::endArray() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) newlineIndent();
  out_ << ']';
  return *this;
}
JsonWriter& JsonWriter::key(const std::string& k) {
  separate();
  writeString(k);
  out_ << ": ";
  after_key_ = true;
  return *this;
}
JsonWriter& JsonWriter::value(double x) {
  separate();
  out_ << formatNumber(x, 17);
  return *this;
}
JsonWriter& JsonWriter::value(int i) {
  separate();
  out_ << i;
  return *this;
}
JsonWriter& JsonWriter::value(bool b) {
  separate();
  out_ << (b ? "true" : "false");
  return *this;
}
JsonWriter& JsonWriter::value(const std::string& s) {
  separate();
  writeString(s);
  return *this;
}
void JsonWriter::writeString(const std::string& s) {
  out_ << '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out_ << '\\' << c;
    else if (c == '\n') out_ << "\\n";
    else out_ << c;
  }
  out_ << '"';
}
JsonWriter& JsonWriter::value(const Eigen::VectorXd& v) {
  separate();
  out_ << '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) out_ << (i ? ", " : "") << formatNumber(v[i], 17);
  out_ << ']';
  return *this;
}
JsonWriter& JsonWriter::matrix(const Eigen::MatrixXd& m) {
  beginArray();
  for (Eigen::Index r = 0; r < m.rows(); ++r) value(Eigen::VectorXd(m.row(r).transpose()));
  return endArray();
}
JsonWriter& JsonWriter::strings(const std::vector<std::string>& v) {
  separate();
  out_ << '[';
  for (std::size_t i = 0; i < v.size(); ++i) out_ << (i ? ", " : "") << '"' << v[i] << '"';
  out_ << ']';
  return *this;
}

}  // namespace trotlab
