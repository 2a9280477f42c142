#include "analysis/margin_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/plot.hpp"
#include "core/atomic_file.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/json_writer.hpp"
#include "core/progress.hpp"
#include "terrain/scenario.hpp"

namespace trotlab {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double quantileOf(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::floor(pos));
  if (k + 1 >= v.size()) return v.back();
  return v[k] + (pos - k) * (v[k + 1] - v[k]);
}

std::string num(double x) { return formatNumber(x, 6); }
}  // namespace

MapRng::MapRng(std::uint64_t seed) {
  std::uint64_t x = seed;
  s_[0] = splitmix(x);
  s_[1] = splitmix(x);
}

std::uint64_t MapRng::next() {  // xorshift128+
  std::uint64_t a = s_[0];
  const std::uint64_t b = s_[1];
  s_[0] = b;
  a ^= a << 23;
  s_[1] = a ^ b ^ (a >> 17) ^ (b >> 26);
  return s_[1] + b;
}

double MapRng::uniform(double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(next() >> 11) * 0x1.0p-53);
}

int MapRng::integer(int lo, int hi) {
  return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
}

double MapRng::normal() {
  double u1 = uniform(0.0, 1.0);
  if (u1 < 1e-300) u1 = 1e-300;
  const double u2 = uniform(0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

std::shared_ptr<HeightMap> generateObstacleTerrain(MapRng& rng, double resolution,
                                                   std::string* label) {
  const int half = static_cast<int>(std::ceil(0.30 / resolution - 1e-9));
  auto map = std::make_shared<HeightMap>(-half * resolution, -half * resolution, resolution,
                                         2 * half + 1, 2 * half + 1, 0.0);
  const double u = rng.uniform(0.0, 1.0);
  const int count = u < 0.1 ? 0 : (u < 0.7 ? 1 : 2);
  std::string what;
  for (int o = 0; o < count; ++o) {
    const int kind = rng.integer(0, 3);
    const double x = rng.uniform(-0.15, 0.15), y = rng.uniform(-0.15, 0.15);
    const double yaw = rng.uniform(-kPi, kPi);
    if (kind == 0) {
      addBox(*map, x, y, yaw, rng.uniform(0.04, 0.40), rng.uniform(0.04, 0.60),
             rng.uniform(0.03, 0.25));
      what += what.empty() ? "bar" : "+bar";
    } else if (kind == 1) {
      addGap(*map, x, y, yaw, rng.uniform(0.02, 0.20), rng.uniform(0.20, 0.80),
             -rng.uniform(0.05, 0.30));
      what += what.empty() ? "gap" : "+gap";
    } else if (kind == 2) {
      const double hgt = rng.uniform(0.03, 0.20) * (rng.integer(0, 1) ? 1.0 : -1.0);
      addStep(*map, 0.8 * x, 0.8 * y, yaw, hgt);
      what += what.empty() ? "step" : "+step";
    } else {
      const double length = rng.uniform(0.30, 0.60), width = rng.uniform(0.30, 0.60);
      const int slats = rng.integer(3, 6);
      const double sw = rng.uniform(0.03, std::min(0.10, length / slats));
      addPallet(*map, x, y, yaw, length, width, rng.uniform(0.10, 0.15), slats, sw);
      what += what.empty() ? "pallet" : "+pallet";
    }
  }
  if (label) *label = what.empty() ? "flat" : what;
  return map;
}

FootholdMap footholdMapAt(const Model& model, int leg, const Terrain& terrain,
                          const Vec2& p_W_nominal, double yaw, double ground_z,
                          const FootholdEvaluationSettings& s) {
  const Vec3 hip =
      calcNominalHipPosition(model, leg, Vec3(p_W_nominal.x(), p_W_nominal.y(), ground_z), yaw);
  return extractFootholdMap(terrain, hip, yaw, p_W_nominal, s.cells, s.resolution);
}

namespace {
constexpr double kMaxPathMaps = 1e5;  // maps cut along one scenario path
constexpr double kMaxTouchdownError = 10.0;  // [m] a foothold prediction error beyond any leg
}  // namespace

int findLegIndex(const std::string& name) {
  for (int leg = 0; leg < kNumLegs; ++leg)
    if (name == kLegNames[leg]) return leg;
  throw InputError("--leg: '" + name + "' is not a leg (LF, RF, LH, RH)");
}

std::vector<double> readTouchdownErrors(const std::filesystem::path& path, int leg) {
  std::istringstream f(readInputFile(path, "--touchdowns", kMaxTableBytes));
  std::string line;
  if (!std::getline(f, line)) throw InputError("--touchdowns: '" + path.string() + "' is empty");
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) {
      if (!c.empty() && c.back() == '\r') c.pop_back();
      out.push_back(c);
    }
    return out;
  };
  const auto header = split(line);
  int c_leg = -1, c_err = -1;
  for (int k = 0; k < static_cast<int>(header.size()); ++k) {
    if (header[k] == "leg") c_leg = k;
    if (header[k] == "error_apex[m]") c_err = k;
  }
  if (c_leg < 0 || c_err < 0) {
    throw InputError("--touchdowns: '" + path.string() +
                     "' has no 'leg' and 'error_apex[m]' columns (a rollout's touchdowns.csv)");
  }
  std::vector<double> errors;
  int row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty() || line == "\r") continue;
    const auto cells = split(line);
    if (static_cast<int>(cells.size()) != static_cast<int>(header.size())) {
      throw InputError("--touchdowns: '" + path.string() + "' line " + std::to_string(row) +
                       " has " + std::to_string(cells.size()) + " cells, the header " +
                       std::to_string(header.size()));
    }
    const std::string at = "--touchdowns: '" + path.string() + "' line " + std::to_string(row);
    bool known = false;
    for (const auto& name : kLegNames) known = known || cells[c_leg] == name;
    if (!known) throw InputError(at + ": leg '" + cells[c_leg] + "' is not a leg (LF, RF, LH, RH)");
    if (leg >= 0 && cells[c_leg] != kLegNames[leg]) continue;
    char* end = nullptr;
    const double e = std::strtod(cells[c_err].c_str(), &end);
    if (end == cells[c_err].c_str() || *end != '\0' || !std::isfinite(e) || e < 0.0 ||
        e > kMaxTouchdownError) {
      throw InputError(at + ": error_apex '" + cells[c_err] + "' is outside the allowed range [0, " +
                       fmt(kMaxTouchdownError) + "] m");
    }
    errors.push_back(e);
  }
  if (errors.empty()) {
    throw InputError("--touchdowns: '" + path.string() + "' has no touchdowns" +
                     (leg >= 0 ? " of leg " + std::string(kLegNames[leg]) : std::string()));
  }
  return errors;
}

std::string runMarginStudy(const MarginStudyInput& in, const MarginStudySettings& s,
                           const std::filesystem::path& dir) {
  MarginStudySettings st = s;
  checkSettings(st, "study.");
  FootholdEvaluationSettings fs = in.footholds;
  checkSettings(fs, "footholds.");
  require(fs.cells % 2 == 1, "footholds.cells = " + std::to_string(fs.cells) +
                                 " must be odd (the nominal foothold is the centre cell)");
  const int max_allowed = (fs.cells - 1) / 2;
  require(st.max_margin <= max_allowed,
          "--max-margin = " + std::to_string(st.max_margin) +
              " cells is larger than the map (at most (cells - 1) / 2 = " +
              std::to_string(max_allowed) + ")");
  const auto model = Model::load(in.robot);
  require(st.maps > 0 || !in.paths.empty(),
          "margin study: no heightmaps (--maps 0 and no --scenario path)");
  for (const ScenarioPath& path : in.paths) {
    const double maps = std::floor((path.to - path.from).norm() / st.path_step + 1e-9) + 1.0;
    require(maps <= kMaxPathMaps,
            "--path of " + fmt((path.to - path.from).norm()) + " m at study.path_step = " +
                fmt(st.path_step) + " m gives " + fmt(maps) + " maps, more than the " +
                fmt(kMaxPathMaps) + " allowed (a longer path_step or a shorter path)");
  }

  // Errors first: bad files fail before any work or output.
  std::vector<double> errors;
  double e_q = 0.0, required = 0.0;
  int m_req = -1;
  if (!in.touchdowns.empty()) {
    errors = readTouchdownErrors(in.touchdowns, in.leg);
    e_q = quantileOf(errors, st.quantile);
    required = e_q + st.map_drift + st.tracking;
    m_req = static_cast<int>(std::ceil(required / fs.resolution - 1e-9));
  }
  const int m_top = std::min(max_allowed, std::max(st.max_margin, m_req));

  // The heightmap family.
  struct Item {
    FootholdMap map;
    std::string source, label;
  };
  std::vector<Item> items;
  MapRng rng(static_cast<std::uint64_t>(st.seed));
  for (int k = 0; k < st.maps; ++k) {
    std::string label;
    const auto terrain = generateObstacleTerrain(rng, fs.resolution, &label);
    items.push_back({footholdMapAt(*model, in.leg, *terrain, Vec2::Zero(), 0.0, 0.0, fs),
                     "generated", label});
  }
  for (std::size_t p = 0; p < in.paths.size(); ++p) {
    const ScenarioPath& path = in.paths[p];
    const Vec2 d = path.to - path.from;
    const double len = d.norm();
    const double yaw = len > 0 ? std::atan2(d.y(), d.x()) : 0.0;
    const int count = static_cast<int>(std::floor(len / st.path_step + 1e-9)) + 1;
    for (int k = 0; k < count; ++k) {
      const Vec2 at = len > 0 ? Vec2(path.from + d * (k * st.path_step / len)) : path.from;
      // Hip above the dominant surface: the median of the map's heights.
      FootholdMap probe = extractFootholdMap(*path.terrain, Vec3(at.x(), at.y(), 0.0), yaw, at,
                                             fs.cells, fs.resolution);
      const double ground = quantileOf(probe.heights, 0.5);
      char lab[64];
      std::snprintf(lab, sizeof lab, "%.3f,%.3f", at.x(), at.y());
      items.push_back({footholdMapAt(*model, in.leg, *path.terrain, at, yaw, ground, fs),
                       "path" + std::to_string(p), lab});
    }
  }

  const int nm = m_top + 1;
  std::vector<std::vector<int>> counts(nm, std::vector<int>(items.size()));
  std::vector<std::vector<int>> optimal(nm, std::vector<int>(items.size()));
  std::vector<std::vector<int>> found(nm, std::vector<int>(items.size()));
  Progress progress("margin study", static_cast<long>(nm * items.size()));
  FootholdEvaluation e;
  for (int m = 0; m < nm; ++m) {
    fs.margin = m;
    const FootholdEvaluator ev(*model, in.leg, fs);
    for (std::size_t k = 0; k < items.size(); ++k) {
      ev.evaluate(items[k].map, {}, e);
      counts[m][k] = e.feasibleCount();
      optimal[m][k] = e.optimal_row * fs.cells + e.optimal_col;
      found[m][k] = e.found;
      progress.update(static_cast<long>(m * items.size() + k + 1));
    }
  }
  progress.finish();

  struct Row {
    double mean, median, p10, p25, p75, p90, none, share;
  };
  std::vector<Row> rows(nm);
  double mean0 = 0.0;
  for (int m = 0; m < nm; ++m) {
    std::vector<double> v(counts[m].begin(), counts[m].end());
    Row r{};
    double sum = 0.0, none = 0.0;
    for (double x : v) {
      sum += x;
      none += x == 0.0;
    }
    r.mean = sum / v.size();
    r.median = quantileOf(v, 0.5);
    r.p10 = quantileOf(v, 0.1);
    r.p25 = quantileOf(v, 0.25);
    r.p75 = quantileOf(v, 0.75);
    r.p90 = quantileOf(v, 0.9);
    r.none = none / v.size();
    if (m == 0) mean0 = r.mean;
    r.share = mean0 > 0 ? r.mean / mean0 : 0.0;
    rows[m] = r;
  }

  ensureOutputDirectory(dir);
  CsvWriter csv(dir / "margin.csv",
                {"margin[cells]", "margin[m]", "maps[-]", "mean_feasible[-]",
                 "median_feasible[-]", "p10_feasible[-]", "p25_feasible[-]",
                 "p75_feasible[-]", "p90_feasible[-]",
                 "no_feasible_fraction[-]", "feasible_share_vs_m0[-]"});
  for (int m = 0; m < nm; ++m) {
    const Row& r = rows[m];
    csv.rowCells({std::to_string(m), num(m * fs.resolution), std::to_string(items.size()),
                  num(r.mean), num(r.median), num(r.p10), num(r.p25), num(r.p75), num(r.p90),
                  num(r.none),
                  num(r.share)});
  }
  CsvWriter maps(dir / "margin_maps.csv", {"map[-]", "source", "label", "margin[cells]",
                                            "feasible[-]", "found[-]", "optimal[-]"});
  for (std::size_t k = 0; k < items.size(); ++k) {
    for (int m = 0; m < nm; ++m) {
      maps.rowCells({std::to_string(k), items[k].source, "\"" + items[k].label + "\"",
                     std::to_string(m), std::to_string(counts[m][k]), std::to_string(found[m][k]),
                     std::to_string(optimal[m][k])});
    }
  }
  std::unique_ptr<CsvWriter> err;
  if (m_req >= 0) {
    err = std::make_unique<CsvWriter>(
        dir / "margin_errors.csv",
        std::vector<std::string>{"leg", "touchdowns[-]", "quantile[-]", "error_q[m]",
                                 "error_max[m]", "map_drift[m]", "tracking[m]", "required[m]",
                                 "margin[cells]", "mean_feasible[-]", "feasible_share_vs_m0[-]",
                                 "no_feasible_fraction[-]"});
    const bool fits = m_req <= m_top;
    err->rowCells({std::string(kLegNames[in.leg]), std::to_string(errors.size()),
                   num(st.quantile), num(e_q), num(*std::max_element(errors.begin(), errors.end())),
                   num(st.map_drift), num(st.tracking), num(required), std::to_string(m_req),
                   // Empty: the required margin exceeds --max-margin (no result there).
                   fits ? num(rows[m_req].mean) : "", fits ? num(rows[m_req].share) : "",
                   fits ? num(rows[m_req].none) : ""});
  }
  csv.commit();
  maps.commit();
  if (err) err->commit();

  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "Margin study: %s leg %s, %zu heightmaps (%d generated, seed %d), %d x %d cells "
                "of %.3g m\n\n",
                model->name().c_str(), std::string(kLegNames[in.leg]).c_str(), items.size(),
                st.maps, st.seed, fs.cells, fs.cells, fs.resolution);
  o << buf;
  std::snprintf(buf, sizeof buf, "%-8s %-9s %-9s %-8s %-8s %-8s %-10s %s\n", "margin", "[m]",
                "mean", "median", "p10", "p90", "none[%]", "share_vs_0");
  o << buf;
  for (int m = 0; m < nm; ++m) {
    const Row& r = rows[m];
    std::snprintf(buf, sizeof buf, "%-8d %-9.3f %-9.2f %-8.1f %-8.1f %-8.1f %-10.2f %.3f%s\n", m,
                  m * fs.resolution, r.mean, r.median, r.p10, r.p90, 100.0 * r.none, r.share,
                  m == m_req ? "   <- required" : "");
    o << buf;
  }
  if (m_req >= 0) {
    std::snprintf(buf, sizeof buf,
                  "\nPrediction errors (%zu touchdowns of %s): q%.0f = %.4f m (max %.4f m); "
                  "+ map drift %.4f m + tracking %.4f m = %.4f m -> margin %d cells (%.3f m)\n",
                  errors.size(), std::string(kLegNames[in.leg]).c_str(), 100 * st.quantile, e_q,
                  *std::max_element(errors.begin(), errors.end()), st.map_drift, st.tracking,
                  required, m_req, m_req * fs.resolution);
    o << buf;
    if (m_req <= m_top) {
      std::snprintf(buf, sizeof buf,
                    "Cost: %.2f feasible footholds per map on average (%.1f%% of margin 0), "
                    "%.1f%% of the maps without any feasible foothold\n",
                    rows[m_req].mean, 100 * rows[m_req].share, 100 * rows[m_req].none);
    } else {
      std::snprintf(buf, sizeof buf,
                    "Cost: the margin exceeds the map ((cells - 1) / 2 = %d cells): no foothold "
                    "can be evaluated with it\n", max_allowed);
    }
    o << buf;
  }
  renderPlot("margin.gp",
             {{"csv", (dir / "margin.csv").string()},
              {"req", std::to_string(m_req <= m_top ? m_req : -1)},
              {"title", model->name() + " " + std::string(kLegNames[in.leg]) + ": " +
                            std::to_string(items.size()) + " heightmaps"}},
             dir / "margin.png");
  return o.str();
}

}  // namespace trotlab
