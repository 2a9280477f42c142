#include "qp/qp_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace trotlab {

namespace {

struct Reader {
  std::string where;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(where + ": '" + key + "' " + what);
  }
  const YAML::Node need(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap() || !n[key]) fail(key, "is missing");
    return n[key];
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must hold numbers");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "holds '" + n.Scalar() + "', not a number");
    }
    if (!std::isfinite(v)) fail(key, "holds a number that is not finite");
    return v;
  }
  int index(const YAML::Node& n, const std::string& key, int bound) const {
    const double v = number(n, key);
    if (v != std::floor(v) || v < 0 || v >= bound) {
      fail(key, "holds the index " + n.Scalar() + " outside [0, " + std::to_string(bound) + ")");
    }
    return static_cast<int>(v);
  }
  Eigen::VectorXd vector(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) fail(key, "must be an array of numbers");
    Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
    for (std::size_t i = 0; i < n.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(n[i], key);
    return v;
  }
  Eigen::SparseMatrix<double> matrix(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) fail(key, "must be {\"rows\", \"cols\", \"triplets\"}");
    const double r = number(need(n, "rows"), key + ".rows"), c = number(need(n, "cols"), key + ".cols");
    if (r < 0 || c < 0 || r > 1e7 || c > 1e7 || r != std::floor(r) || c != std::floor(c)) {
      fail(key, "has a size that is not a count (rows, cols in [0, 1e7])");
    }
    const int rows = static_cast<int>(r), cols = static_cast<int>(c);
    const YAML::Node t = need(n, "triplets");
    if (!t.IsSequence()) fail(key + ".triplets", "must be an array of [row, col, value]");
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(t.size());
    for (const auto& e : t) {
      if (!e.IsSequence() || e.size() != 3) fail(key + ".triplets", "must hold [row, col, value]");
      trip.emplace_back(index(e[0], key, rows), index(e[1], key, cols), number(e[2], key));
    }
    Eigen::SparseMatrix<double> m(rows, cols);
    m.setFromTriplets(trip.begin(), trip.end());
    return m;
  }
};

}  // namespace

QpFile readQpFile(const std::filesystem::path& path, const std::string& what) {
  const YAML::Node root = loadYamlFile(path, what, kMaxQpFileBytes);
  Reader r{what + ": '" + path.string() + "'"};
  if (!root.IsMap()) throw InputError(r.where + " is not an exported QP (a JSON object)");
  QpFile f;
  const YAML::Node form = r.need(root, "formulation");
  f.formulation = form.IsScalar() ? form.Scalar() : "";
  f.flat.H = r.matrix(r.need(root, "H"), "H");
  f.flat.g = r.vector(r.need(root, "g"), "g");
  f.flat.A_eq = r.matrix(r.need(root, "A_eq"), "A_eq");
  f.flat.b_eq = r.vector(r.need(root, "b_eq"), "b_eq");
  f.flat.A_in = r.matrix(r.need(root, "A_in"), "A_in");
  f.flat.b_in = r.vector(r.need(root, "b_in"), "b_in");
  if (root["x"]) f.x = r.vector(root["x"], "x");
  try {
    f.flat.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(r.where + ": inconsistent problem: " + e.what());
  }
  if (f.x.size() && f.x.size() != f.flat.g.size()) r.fail("x", "does not have n entries");
  if (root["var_map"]) {
    const YAML::Node m = root["var_map"];
    if (!m.IsSequence() || static_cast<int>(m.size()) != f.flat.numVariables()) {
      r.fail("var_map", "must hold one [interval, component] per variable");
    }
    for (const auto& e : m) {
      if (!e.IsSequence() || e.size() != 2) r.fail("var_map", "must hold [interval, component]");
      f.var_map.push_back({r.index(e[0], "var_map", 1 << 20), r.index(e[1], "var_map", 12)});
    }
  }
  if (root["stage_qp"]) {
    const YAML::Node sq = root["stage_qp"];
    f.stages.x0 = r.vector(r.need(sq, "x0"), "stage_qp.x0");
    const YAML::Node st = r.need(sq, "stages");
    if (!st.IsSequence() || st.size() < 2) r.fail("stage_qp.stages", "must be an array of N + 1 >= 2 stages");
    for (std::size_t k = 0; k < st.size(); ++k) {
      const std::string at = "stage_qp.stages[" + std::to_string(k) + "].";
      QpStage s;
      const YAML::Node n = st[k];
      auto dense = [&](const char* key) {
        return Eigen::MatrixXd(r.matrix(r.need(n, key), at + key));
      };
      s.A = dense("A");
      s.B = dense("B");
      s.Q = dense("Q");
      s.S = dense("S");
      s.R = dense("R");
      s.C = dense("C");
      s.D = dense("D");
      s.c = r.vector(r.need(n, "c"), at + "c");
      s.q = r.vector(r.need(n, "q"), at + "q");
      s.r = r.vector(r.need(n, "r"), at + "r");
      s.d = r.vector(r.need(n, "d"), at + "d");
      f.stages.stages.push_back(std::move(s));
    }
    try {
      f.stages.validate();
    } catch (const std::invalid_argument& e) {
      throw InputError(r.where + ": inconsistent stage_qp: " + e.what());
    }
    f.has_stages = true;
    if (f.formulation == "condensed" && f.var_map.empty()) r.fail("var_map", "is missing");
  }
  return f;
}

void splitFlatSolution(const QpFile& f, const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>& xs,
                       std::vector<Eigen::VectorXd>& us) {
  if (!f.has_stages) throw InputError("the QP file has no stage_qp (exported before it was added)");
  const StageQp& p = f.stages;
  const int N = p.horizon();
  xs.assign(N + 1, Eigen::VectorXd());
  us.assign(N, Eigen::VectorXd());
  xs[0] = p.x0;
  if (f.formulation == "condensed") {
    // Forces by interval and component; the stage inputs are the stance forces in leg order,
    // which is the order of the kept components.
    std::vector<std::vector<double>> per(N);
    for (std::size_t i = 0; i < f.var_map.size(); ++i) {
      if (f.var_map[i].first >= N) throw InputError("var_map: an interval beyond the horizon");
      per[f.var_map[i].first].push_back(x[static_cast<Eigen::Index>(i)]);
    }
    for (int k = 0; k < N; ++k) {
      if (static_cast<int>(per[k].size()) != p.stages[k].nu()) {
        throw InputError("var_map: interval " + std::to_string(k) + " has " +
                         std::to_string(per[k].size()) + " variables, its stage " +
                         std::to_string(p.stages[k].nu()) + " inputs");
      }
      us[k] = Eigen::Map<const Eigen::VectorXd>(per[k].data(), p.stages[k].nu());
      xs[k + 1] = p.stages[k].A * xs[k] + p.stages[k].B * us[k] + p.stages[k].c;
    }
    return;
  }
  int i = 0;
  for (int k = 0; k < N; ++k) {
    const int nu = p.stages[k].nu(), nx = p.stages[k + 1].nx();
    us[k] = x.segment(i, nu);
    i += nu;
    xs[k + 1] = x.segment(i, nx);
    i += nx;
  }
}

}  // namespace trotlab
