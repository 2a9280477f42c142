#pragma once
// A small deterministic JSON writer (numbers with 17 significant digits, round-trip exact).
#include <Eigen/Core>
#include <sstream>
#include <string>
#include <vector>

namespace trotlab {

class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double x);
  JsonWriter& value(const std::string& s);
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& value(bool b);
  JsonWriter& value(int i);
  /// A vector as one array.
  JsonWriter& value(const Eigen::VectorXd& v);
  /// A matrix as an array of row arrays.
  JsonWriter& matrix(const Eigen::MatrixXd& m);
  JsonWriter& strings(const std::vector<std::string>& v);
  std::string str() const { return out_.str() + "\n"; }

 private:
  void separate();
  void writeString(const std::string& s);
  void newlineIndent();
  std::ostringstream out_;
  std::vector<bool> first_;  // per open container: nothing written yet
  bool after_key_ = false;
};

/// Formats a double with `digits` significant digits; finite values only.
std::string formatNumber(double x, int digits);
/// The shortest decimal that reads back as the same double (0.4, not 0.40000000000000002).
std::string formatShortestNumber(double x);

}  // namespace trotlab
