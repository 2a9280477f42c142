#include "terrain/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"

namespace trotlab {

namespace {

void requireFinite(const char* fn, const char* name, double v) {
  require(std::isfinite(v), std::string(fn) + ": " + name + " = " + fmt(v) + " must be finite");
}
void requirePositive(const char* fn, const char* name, double v) {
  require(std::isfinite(v) && v > 0.0,
          std::string(fn) + ": " + name + " = " + fmt(v) + " m must be finite and > 0");
}

// Inclusive index range [lo, hi] of the centres c0 + k res inside [a, b] (widened by a
// tolerance), clamped to [0, n - 1]; empty when lo > hi.
void indexRange(double a, double b, double c0, double res, int n, int& lo, int& hi) {
  const double eps = 1e-6;
  double flo = std::ceil((a - c0) / res - eps), fhi = std::floor((b - c0) / res + eps);
  flo = std::max(flo, 0.0);
  fhi = std::min(fhi, static_cast<double>(n - 1));
  if (!(flo <= fhi)) {
    lo = 1;
    hi = 0;
    return;
  }
  lo = static_cast<int>(flo);
  hi = static_cast<int>(fhi);
}

// Calls f(z) for every cell whose centre lies in the rotated half-open rectangle
// u in [-L/2, L/2), v in [-W/2, W/2) around (x, y).
template <class F>
void forEachCovered(HeightMap& m, double x, double y, double yaw, double length, double width,
                    F f) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double hu = 0.5 * length, hv = 0.5 * width;
  const double hx = std::abs(c) * hu + std::abs(s) * hv, hy = std::abs(s) * hu + std::abs(c) * hv;
  int jlo, jhi, ilo, ihi;
  indexRange(x - hx, x + hx, m.x0(), m.resolution(), m.cols(), jlo, jhi);
  indexRange(y - hy, y + hy, m.y0(), m.resolution(), m.rows(), ilo, ihi);
  const double tol = 1e-9 * m.resolution();
  for (int i = ilo; i <= ihi; ++i) {
    const double dy = m.cellY(i) - y;
    for (int j = jlo; j <= jhi; ++j) {
      const double dx = m.cellX(j) - x;
      const double u = c * dx + s * dy, v = -s * dx + c * dy;
      if (u >= -hu - tol && u < hu - tol && v >= -hv - tol && v < hv - tol) f(m.at(i, j));
    }
  }
}

void checkRect(const char* fn, double x, double y, double yaw, double length, double width) {
  requireFinite(fn, "x", x);
  requireFinite(fn, "y", y);
  requireFinite(fn, "yaw", yaw);
  requirePositive(fn, "length", length);
  requirePositive(fn, "width", width);
}

}  // namespace

void addBox(HeightMap& map, double x, double y, double yaw, double length, double width,
            double top) {
  checkRect("addBox", x, y, yaw, length, width);
  requireFinite("addBox", "top", top);
  forEachCovered(map, x, y, yaw, length, width, [top](double& z) { z = std::max(z, top); });
}

void addGap(HeightMap& map, double x, double y, double yaw, double length, double width,
            double floor) {
  checkRect("addGap", x, y, yaw, length, width);
  requireFinite("addGap", "floor", floor);
  forEachCovered(map, x, y, yaw, length, width, [floor](double& z) { z = floor; });
}

void addStep(HeightMap& map, double x, double y, double yaw, double height) {
  requireFinite("addStep", "x", x);
  requireFinite("addStep", "y", y);
  requireFinite("addStep", "yaw", yaw);
  require(std::isfinite(height) && height != 0.0,
          "addStep: height = " + fmt(height) + " m must be finite and != 0");
  const double c = std::cos(yaw), s = std::sin(yaw), tol = 1e-9 * map.resolution();
  for (int i = 0; i < map.rows(); ++i) {
    const double dy = map.cellY(i) - y;
    for (int j = 0; j < map.cols(); ++j) {
      if (c * (map.cellX(j) - x) + s * dy >= -tol) map.at(i, j) += height;
    }
  }
}

void addPallet(HeightMap& map, double x, double y, double yaw, double length, double width,
               double top, int slats, double slat_width) {
  checkRect("addPallet", x, y, yaw, length, width);
  requireFinite("addPallet", "top", top);
  require(slats >= 1, "addPallet: slats = " + std::to_string(slats) + " must be >= 1");
  requirePositive("addPallet", "slat_width", slat_width);
  require(slats * slat_width <= length * (1.0 + 1e-12),
          "addPallet: slats * slat_width = " + fmt(slats * slat_width) +
              " m must be <= length = " + fmt(length) + " m");
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double pitch = slats > 1 ? (length - slat_width) / (slats - 1) : 0.0;
  for (int k = 0; k < slats; ++k) {
    const double u = slats > 1 ? -0.5 * length + 0.5 * slat_width + k * pitch : 0.0;
    forEachCovered(map, x + c * u, y + s * u, yaw, slat_width, width,
                   [top](double& z) { z = std::max(z, top); });
  }
}

// ---- scenarios ------------------------------------------------------------------------------

namespace {

struct ObstacleType {
  const char* name;
  std::vector<std::string> keys;  // besides "type"
};

const std::vector<ObstacleType>& obstacleTypes() {
  static const std::vector<ObstacleType> types{
      {"bar", {"x", "y", "yaw", "length", "width", "height"}},
      {"beam", {"x", "y", "yaw", "length", "width", "height"}},
      {"gap", {"x", "y", "yaw", "length", "width", "depth"}},
      {"step", {"x", "y", "yaw", "height"}},
      {"pallet", {"x", "y", "yaw", "length", "width", "height", "slats", "slat_width"}},
  };
  return types;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& k : v) s += (s.empty() ? "" : ", ") + k;
  return s;
}

std::string typeList() {
  std::vector<std::string> names;
  for (const auto& t : obstacleTypes()) names.push_back(t.name);
  return join(names);
}

std::string keyText(const YAML::Node& key) {
  return key.IsScalar() ? key.Scalar() : std::string("<non-scalar key>");
}

// Bounds of a scenario's numbers [m], far beyond any course, so that heights stay finite
// however obstacles add up.
constexpr double kMaxCoordinate = 1e4;  // positions, extents, lengths
constexpr double kMaxHeight = 100.0;    // ground, heights, depths, steps

double toNumber(const YAML::Node& n, const std::string& name, double bound = kMaxCoordinate) {
  if (!n.IsScalar()) throw InputError(name + ": expected a number");
  const double v = parseDouble(name, n.Scalar());
  if (std::abs(v) > bound) {
    throw InputError(name + " = " + fmt(v) + " is outside the allowed range [-" + fmt(bound) +
                     ", " + fmt(bound) + "] (m, rad or count)");
  }
  return v;
}

const std::vector<std::string> kTopKeys{"resolution", "extent", "ground", "obstacles"};

void applyObstacle(HeightMap& map, const YAML::Node& o, std::size_t index, double ground,
                   const std::string& where) {
  const std::string at = where + ": obstacles[" + std::to_string(index) + "]";
  if (!o.IsMap()) {
    throw InputError(at + ": expected a map like {type: bar, x: 1.0, ...} (types: " +
                     typeList() + ")");
  }
  const YAML::Node tn = o["type"];
  if (!tn) throw InputError(at + ": missing key 'type' (allowed types: " + typeList() + ")");
  if (!tn.IsScalar()) throw InputError(at + ".type: expected one of " + typeList());
  const std::string type = tn.Scalar();
  const ObstacleType* spec = nullptr;
  for (const auto& t : obstacleTypes()) {
    if (type == t.name) spec = &t;
  }
  if (!spec) {
    throw InputError(at + ": unknown type '" + type + "' (allowed types: " + typeList() + ")");
  }
  const std::string ctx = at + " (" + type + ")";
  for (const auto& kv : o) {
    const std::string k = keyText(kv.first);
    if (k == "type") continue;
    if (std::find(spec->keys.begin(), spec->keys.end(), k) == spec->keys.end()) {
      throw InputError(ctx + ": unknown key '" + k + "' (allowed for " + type +
                       ": type, " + join(spec->keys) + ")");
    }
  }
  auto get = [&](const std::string& key, bool required, double def = 0.0) {
    const YAML::Node n = o[key];
    if (!n) {
      if (!required) return def;
      throw InputError(ctx + ": missing key '" + key + "' (" + type + " needs: type, " +
                       join(spec->keys) + "; y and yaw default to 0)");
    }
    const bool vertical = key == "height" || key == "depth";
    return toNumber(n, ctx + "." + key, vertical ? kMaxHeight : kMaxCoordinate);
  };
  auto positive = [&](const std::string& key) {
    const double v = get(key, true);
    if (!(v > 0.0)) {
      throw InputError(ctx + "." + key + " = " + fmt(v) + " m must be > 0");
    }
    return v;
  };
  const double x = get("x", true), y = get("y", false), yaw = get("yaw", false);
  try {
    if (type == "bar" || type == "beam") {
      const double length = positive("length"), width = positive("width");
      const double height = positive("height");
      addBox(map, x, y, yaw, length, width, ground + height);
    } else if (type == "gap") {
      const double length = positive("length"), width = positive("width");
      const double depth = positive("depth");
      addGap(map, x, y, yaw, length, width, ground - depth);
    } else if (type == "step") {
      const double height = get("height", true);
      if (height == 0.0) {
        throw InputError(ctx + ".height = 0 m must be != 0 (> 0 up, < 0 down)");
      }
      addStep(map, x, y, yaw, height);
    } else {  // pallet
      const double length = positive("length"), width = positive("width");
      const double height = positive("height");
      const double slats = get("slats", true);
      if (slats != std::floor(slats) || slats < 1.0 || slats > 1e6) {
        throw InputError(ctx + ".slats = " + fmt(slats) + " must be an integer >= 1");
      }
      const double slat_width = positive("slat_width");
      if (slats * slat_width > length * (1.0 + 1e-12)) {
        throw InputError(ctx + ": slats * slat_width = " + fmt(slats * slat_width) +
                         " m must be <= length = " + fmt(length) + " m");
      }
      addPallet(map, x, y, yaw, length, width, ground + height, static_cast<int>(slats),
                slat_width);
    }
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(where, 0) == 0) throw;  // already has the context
    throw InputError(ctx + ": " + msg);
  }
}

}  // namespace

std::shared_ptr<HeightMap> buildScenario(const YAML::Node& root, const std::string& where) {
  if (!root || !root.IsMap()) {
    throw InputError(where + ": expected a YAML map with keys " + join(kTopKeys));
  }
  for (const auto& kv : root) {
    const std::string k = keyText(kv.first);
    if (std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end()) {
      throw InputError(where + ": unknown key '" + k + "' (allowed: " + join(kTopKeys) + ")");
    }
  }
  double res = 0.02, ground = 0.0;
  if (root["resolution"]) res = toNumber(root["resolution"], where + ": resolution");
  if (!(res >= 0.001 && res <= 1.0)) {
    throw InputError(where + ": resolution = " + fmt(res) + " m is outside [0.001, 1]");
  }
  if (root["ground"]) ground = toNumber(root["ground"], where + ": ground", kMaxHeight);

  const YAML::Node ext = root["extent"];
  if (!ext) throw InputError(where + ": missing key 'extent' ([x_min, y_min, x_max, y_max] in m)");
  if (!ext.IsSequence() || ext.size() != 4) {
    throw InputError(where + ": extent must be a list of 4 numbers [x_min, y_min, x_max, y_max]");
  }
  double e[4];
  for (std::size_t k = 0; k < 4; ++k) {
    e[k] = toNumber(ext[k], where + ": extent[" + std::to_string(k) + "]");
  }
  if (!(e[2] > e[0]) || !(e[3] > e[1])) {
    throw InputError(where + ": extent [" + fmt(e[0]) + ", " + fmt(e[1]) + ", " + fmt(e[2]) +
                     ", " + fmt(e[3]) + "] needs x_max > x_min and y_max > y_min");
  }
  const double fcols = std::ceil((e[2] - e[0]) / res - 1e-9);
  const double frows = std::ceil((e[3] - e[1]) / res - 1e-9);
  if (fcols * frows > kMaxScenarioCells) {
    throw InputError(where + ": extent and resolution " + fmt(res) + " m give " + fmt(frows) +
                     " x " + fmt(fcols) + " = " + fmt(frows * fcols) +
                     " cells, more than the limit " + fmt(kMaxScenarioCells) +
                     " (use a coarser resolution or a smaller extent)");
  }
  if (fcols < 2 || frows < 2) {
    throw InputError(where + ": extent is smaller than 2 x 2 cells of " + fmt(res) + " m");
  }
  auto map = std::make_shared<HeightMap>(e[0] + 0.5 * res, e[1] + 0.5 * res, res,
                                         static_cast<int>(frows), static_cast<int>(fcols),
                                         ground);
  const YAML::Node obs = root["obstacles"];
  if (obs && !obs.IsNull()) {
    if (!obs.IsSequence()) {
      throw InputError(where + ": obstacles must be a list of maps (types: " + typeList() +
                       ")");
    }
    for (std::size_t k = 0; k < obs.size(); ++k) applyObstacle(*map, obs[k], k, ground, where);
  }
  return map;
}

std::shared_ptr<HeightMap> loadScenario(const std::filesystem::path& path) {
  const std::string where = "scenario '" + path.string() + "'";
  return buildScenario(loadYamlFile(path, "scenario"), where);
}

// ---- CSV ------------------------------------------------------------------------------------

std::shared_ptr<HeightMap> loadHeightmapCsv(const std::filesystem::path& path,
                                            double resolution) {
  const std::string where = "heightmap CSV '" + path.string() + "'";
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw InputError(where + ": resolution = " + fmt(resolution) + " m must be finite and > 0");
  }
  std::istringstream in(readInputFile(path, "heightmap CSV", kMaxTableBytes));
  std::vector<double> z;
  int cols = -1, rows = 0, blank_line = 0, line_no = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) {
      if (!blank_line) blank_line = line_no;
      continue;
    }
    if (blank_line) {
      throw InputError(where + ": line " + std::to_string(blank_line) +
                       " is empty (blank lines are only allowed at the end)");
    }
    int n = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::string item = line.substr(
          start, comma == std::string::npos ? std::string::npos : comma - start);
      ++n;
      const std::string cell_name =
          where + ": line " + std::to_string(line_no) + ", column " + std::to_string(n);
      z.push_back(parseDouble(cell_name, item));
      if (std::abs(z.back()) > kMaxHeight) {
        throw InputError(cell_name + " = " + fmt(z.back()) + " m is outside the allowed range [-" +
                         fmt(kMaxHeight) + ", " + fmt(kMaxHeight) + "] m");
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (cols < 0) cols = n;
    if (n != cols) {
      throw InputError(where + ": line " + std::to_string(line_no) + " has " +
                       std::to_string(n) + " values, the first line " + std::to_string(cols) +
                       " (all rows must be as long)");
    }
    ++rows;
    if (static_cast<double>(z.size()) > kMaxScenarioCells) {
      throw InputError(where + ": more than " + fmt(kMaxScenarioCells) + " cells");
    }
  }
  if (rows == 0) throw InputError(where + ": no heights (empty file)");
  if (rows < 2 || cols < 2) {
    throw InputError(where + ": " + std::to_string(rows) + " x " + std::to_string(cols) +
                     " values; at least 2 x 2 are needed");
  }
  auto map = std::make_shared<HeightMap>(0.0, 0.0, resolution, rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) map->at(i, j) = z[static_cast<std::size_t>(i) * cols + j];
  }
  return map;
}

void writeHeightmapCsv(const HeightMap& map, const std::filesystem::path& path) {
  AtomicFile f(path);
  std::ostream& out = f.stream();
  std::string line;
  char buf[32];
  for (int i = 0; i < map.rows(); ++i) {
    line.clear();
    for (int j = 0; j < map.cols(); ++j) {
      if (j) line += ',';
      const auto r = std::to_chars(buf, buf + sizeof(buf), map.at(i, j));
      line.append(buf, r.ptr);
    }
    line += '\n';
    out << line;
  }
  f.commit();
}

}  // namespace trotlab
