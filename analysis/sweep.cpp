#include "analysis/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "analysis/batch.hpp"
#include "analysis/plot.hpp"
#include "analysis/rollout_report.hpp"
#include "analysis/settings_file.hpp"
#include "analysis/spec_reading.hpp"
#include "core/append_log.hpp"
#include "core/atomic_file.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/json_writer.hpp"
#include "core/parse.hpp"
#include "core/sha256.hpp"

namespace trotlab {

namespace fs = std::filesystem;

namespace {

const char* kJournal = "sweep_journal.csv";


/// Points of one axis group: keys and rows of value texts.
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> rows;
};

Axis sampled(const YAML::Node& n, const std::string& where, bool lhs) {
  checkSpecKeys(n, where, {"count", "seed", "ranges"});
  if (!n["count"] || !n["ranges"]) throw InputError(where + ": needs count and ranges");
  const int count = parseInteger(where + ".count", n["count"].IsScalar() ? n["count"].Scalar() : "?",
                                 1, 100000);
  const int seed = n["seed"] ? parseInteger(where + ".seed", n["seed"].Scalar(), 0, 2147483647) : 1;
  const YAML::Node ranges = n["ranges"];
  if (!ranges.IsMap() || ranges.size() == 0) throw InputError(where + ".ranges: expected a map of keys");
  struct R {
    std::string key;
    SpecKey info;
    double lo, hi;
    bool log;
  };
  std::vector<R> rs;
  for (const auto& kv : ranges) {
    const std::string key = kv.first.Scalar();
    const std::string w = where + ".ranges." + key;
    SpecKey info = findSpecKey(key, w);
    if (info.kind != "double" && info.kind != "int") {
      throw InputError(w + ": only numeric keys can be sampled (this one is " + info.kind + ")");
    }
    checkSpecKeys(kv.second, w, {"min", "max", "scale"});
    if (!kv.second["min"] || !kv.second["max"]) throw InputError(w + ": needs min and max");
    const double lo = readSpecNumber(kv.second["min"], w + ".min");
    const double hi = readSpecNumber(kv.second["max"], w + ".max");
    const std::string scale = kv.second["scale"] ? kv.second["scale"].Scalar() : "linear";
    checkChoice(w + ".scale", scale, {"linear", "log"});
    if (!(lo < hi)) throw InputError(w + ": min (" + fmt(lo) + ") must be below max (" + fmt(hi) + ")");
    if (scale == "log" && lo <= 0.0) throw InputError(w + ": a log scale needs min > 0");
    checkRange(w + ".min", lo, info.unit, Range::closed(info.lo, info.hi));
    checkRange(w + ".max", hi, info.unit, Range::closed(info.lo, info.hi));
    rs.push_back({key, info, lo, hi, scale == "log"});
  }
  std::mt19937_64 g(static_cast<std::uint64_t>(seed));
  // Latin hypercube: each key's range in `count` strata, one sample per stratum, the strata
  // shuffled per key (Fisher-Yates on the same generator).
  std::vector<std::vector<int>> strata(rs.size());
  if (lhs) {
    for (auto& p : strata) {
      p.resize(count);
      for (int i = 0; i < count; ++i) p[i] = i;
      for (int i = count - 1; i > 0; --i) {
        std::swap(p[i], p[static_cast<int>(g() % static_cast<std::uint64_t>(i + 1))]);
      }
    }
  }
  Axis a;
  for (const auto& r : rs) a.keys.push_back(r.key);
  for (int i = 0; i < count; ++i) {
    std::vector<std::string> row;
    for (std::size_t k = 0; k < rs.size(); ++k) {
      const R& r = rs[k];
      const double u = lhs ? (strata[k][i] + unitUniform(g)) / count : unitUniform(g);
      double x = r.log ? std::exp(std::log(r.lo) + u * (std::log(r.hi) - std::log(r.lo)))
                       : r.lo + u * (r.hi - r.lo);
      x = std::clamp(x, r.lo, r.hi);
      row.push_back(r.info.kind == "int" ? std::to_string(std::lround(x))
                                         : formatShortestNumber(x));
    }
    a.rows.push_back(row);
  }
  return a;
}

/// The product of two axis groups (a's rows outer).
/// At most this many points: each is checked on the settings tree when the spec is read.
constexpr std::size_t kMaxSweepPoints = 100000;

Axis product(const Axis& a, const Axis& b) {
  if (!a.rows.empty() && b.rows.size() > kMaxSweepPoints / a.rows.size()) {
    throw InputError("parameters: " + std::to_string(a.rows.size()) + " x " +
                     std::to_string(b.rows.size()) + " points is more than a sweep takes (" +
                     std::to_string(kMaxSweepPoints) + ")");
  }
  Axis p;
  p.keys = a.keys;
  p.keys.insert(p.keys.end(), b.keys.begin(), b.keys.end());
  for (const auto& ra : a.rows) {
    for (const auto& rb : b.rows) {
      std::vector<std::string> r = ra;
      r.insert(r.end(), rb.begin(), rb.end());
      p.rows.push_back(r);
    }
  }
  return p;
}

std::string indent(const std::string& text, int n) {
  std::string out, pad(static_cast<std::size_t>(n), ' ');
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out += (line.empty() ? "" : pad) + line + "\n";
  return out;
}


/// The canonical spec text: the complete base tree and every point spelled out, so that
/// reading it back gives the same sweep (and the same hash).
std::string canonicalText(const SweepSpec& spec) {
  std::string t;
  t += "settings:  # the base of every run (complete tree)\n";
  Settings base = spec.base;
  t += indent(writeSettingsYaml(base, kRolloutSections), 2);
  t += "scenarios:\n";
  for (const auto& sc : spec.scenarios) {
    t += "  - name: " + yamlQuoted(sc.name) + "\n    set: {";
    for (std::size_t i = 0; i < sc.set.size(); ++i) {
      t += (i ? ", " : "") + yamlQuoted(sc.set[i].first) + ": " + yamlQuoted(sc.set[i].second);
    }
    t += "}\n";
  }
  t += "robots: " + flowList(spec.robots) + "\n";
  t += "controllers: " + flowList(spec.controllers) + "\n";
  std::vector<std::string> seeds;
  for (int s : spec.seeds) seeds.push_back(std::to_string(s));
  t += "seeds: [" + joinedText(seeds) + "]\n";
  t += "start_offset: {y: " + formatShortestNumber(spec.offset_y) +
       ", yaw: " + formatShortestNumber(spec.offset_yaw) + "}  # [m], [rad] for seeds > 0\n";
  t += "parameters:\n  points:\n    keys: " + flowList(spec.keys) + "\n";
  t += "    axes: [";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    std::vector<std::string> names;
    for (std::size_t k : spec.axes[a]) names.push_back(spec.keys[k]);
    t += (a ? ", " : "") + flowList(names);
  }
  t += "]\n    sampled_axis: " + std::to_string(spec.sampled_axis) + "\n    values:\n";
  for (const auto& p : spec.points) t += "      - " + flowList(p) + "\n";
  if (spec.points.empty()) t.replace(t.size() - std::string("    values:\n").size(),
                                     std::string::npos, "    values: []\n");
  t += "plot: {metrics: " + flowList(spec.plot_metrics) + "}\n";  // axes already in plot order
  return t;
}


}  // namespace

SweepSpec loadSweepSpec(const fs::path& given, const std::vector<std::string>& sets) {
  const std::string where = "sweep spec " + given.string();
  // Absolute paths in the canonical spec: its settings.yaml, read from another folder,
  // names the same files.
  const fs::path file = fs::absolute(given);
  const YAML::Node root = loadYamlFile(given, "--config");
  if (!root || !root.IsMap()) throw InputError(where + ": must be a YAML map (see trotlab sweep --help)");
  const std::vector<std::string> top{"provenance", "base", "settings", "scenarios", "robots",
                                     "controllers", "seeds", "trials", "start_offset",
                                     "parameters", "plot"};
  checkSpecKeys(root, where, top);
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  SweepSpec spec;
  const std::vector<std::string> set_keys =
      readSpecBase(root, where, folder, sets, "trotlab sweep", spec.base);
  std::set<std::string> scenario_keys;
  spec.scenarios = readSpecScenarios(root["scenarios"], where, folder, spec.base, scenario_keys);
  // Robots, controllers, seeds.
  for (const char* k : {"robot", "controller"}) {
    if (root[std::string(k) + "s"] && std::find(set_keys.begin(), set_keys.end(), k) != set_keys.end()) {
      throw InputError(std::string("--set: ") + k + " has no effect: the spec lists its " + k + "s");
    }
  }
  spec.robots = root["robots"] ? readSpecList(root["robots"], where + ": robots")
                               : std::vector<std::string>{spec.base.robot};
  for (auto& r : spec.robots) {
    const auto names = shippedRobotNames();
    if (std::find(names.begin(), names.end(), r) == names.end() && fs::path(r).is_relative()) {
      r = (folder / r).lexically_normal().string();
    }
  }
  spec.controllers = root["controllers"] ? readSpecList(root["controllers"], where + ": controllers")
                                         : std::vector<std::string>{spec.base.controller};
  for (const auto& c : spec.controllers) checkChoice(where + ": controllers", c, configurationNames());
  spec.seeds = readSpecSeeds(root, where);
  readSpecStartOffset(root, where, spec.offset_y, spec.offset_yaw);
  // Parameters.
  Axis points;
  points.rows.push_back({});
  std::vector<std::vector<std::string>> axes;  // keys of each axis
  int sampled_axis = -1;                       // the axis of sampled points (-1: none)
  if (root["parameters"]) {
    const YAML::Node p = root["parameters"];
    checkSpecKeys(p, where + ": parameters", {"grid", "zip", "random", "lhs", "points"});
    if (p["grid"]) {
      const YAML::Node g = p["grid"];
      if (!g.IsMap()) throw InputError(where + ": parameters.grid: expected a map of keys to value lists");
      for (const auto& kv : g) {
        const std::string key = kv.first.Scalar();
        const std::string w = where + ": parameters.grid." + key;
        findSpecKey(key, w);
        Axis a;
        a.keys.push_back(key);
        if (!kv.second.IsSequence() || kv.second.size() == 0) throw InputError(w + ": expected a non-empty list of values");
        for (std::size_t i = 0; i < kv.second.size(); ++i) a.rows.push_back({specValueText(kv.second[i], w)});
        points = product(points, a);
        axes.push_back(a.keys);
      }
    }
    if (p["zip"]) {
      const YAML::Node z = p["zip"];
      if (!z.IsSequence()) throw InputError(where + ": parameters.zip: expected a list of groups");
      for (std::size_t gi = 0; gi < z.size(); ++gi) {
        const std::string w = where + ": parameters.zip item " + std::to_string(gi + 1);
        if (!z[gi].IsMap() || z[gi].size() == 0) throw InputError(w + ": expected a map of keys to value lists");
        Axis a;
        std::size_t n = 0;
        for (const auto& kv : z[gi]) {
          const std::string key = kv.first.Scalar();
          findSpecKey(key, w + "." + key);
          if (!kv.second.IsSequence() || kv.second.size() == 0) throw InputError(w + "." + key + ": expected a non-empty list");
          if (a.keys.empty()) n = kv.second.size();
          if (kv.second.size() != n) {
            throw InputError(w + "." + key + ": " + std::to_string(kv.second.size()) +
                             " values, but the group's first key has " + std::to_string(n) +
                             " (zipped keys need equal lengths)");
          }
          a.keys.push_back(key);
        }
        for (std::size_t i = 0; i < n; ++i) {
          std::vector<std::string> row;
          for (const auto& kv : z[gi]) row.push_back(specValueText(kv.second[i], w + "." + kv.first.Scalar()));
          a.rows.push_back(row);
        }
        points = product(points, a);
        axes.push_back(a.keys);
      }
    }
    int samplers = (p["random"] ? 1 : 0) + (p["lhs"] ? 1 : 0) + (p["points"] ? 1 : 0);
    if (samplers > 1) throw InputError(where + ": parameters: give at most one of random, lhs and points");
    for (const char* kind : {"random", "lhs"}) {
      if (!p[kind]) continue;
      const Axis a = sampled(p[kind], where + ": parameters." + kind, std::string(kind) == "lhs");
      points = product(points, a);
      axes.push_back(a.keys);
      sampled_axis = static_cast<int>(axes.size()) - 1;
    }
    if (p["points"]) {
      const YAML::Node e = p["points"];
      const std::string w = where + ": parameters.points";
      checkSpecKeys(e, w, {"keys", "values", "axes", "sampled_axis"});
      if (!e["keys"] || !e["values"]) throw InputError(w + ": needs keys and values");
      Axis a;
      if (e["keys"].IsSequence() && e["keys"].size() == 0) {
        a.rows.push_back({});
      } else {
        a.keys = readSpecList(e["keys"], w + ".keys");
        for (const auto& k : a.keys) findSpecKey(k, w + ".keys");
        if (!e["values"].IsSequence()) throw InputError(w + ".values: expected a list of points");
        for (std::size_t i = 0; i < e["values"].size(); ++i) {
          const YAML::Node row = e["values"][i];
          if (!row.IsSequence() || row.size() != a.keys.size()) {
            throw InputError(w + ".values item " + std::to_string(i + 1) + ": expected a list of " +
                             std::to_string(a.keys.size()) + " values");
          }
          std::vector<std::string> r;
          for (std::size_t k = 0; k < row.size(); ++k) r.push_back(specValueText(row[k], w));
          a.rows.push_back(r);
        }
      }
      points = product(points, a);
      if (e["axes"]) {  // how the points are laid out (a sweep's own settings.yaml)
        if (!e["axes"].IsSequence()) throw InputError(w + ".axes: expected a list of key lists");
        std::vector<std::string> seen;
        for (std::size_t i = 0; i < e["axes"].size(); ++i) {
          axes.push_back(readSpecList(e["axes"][i], w + ".axes item " + std::to_string(i + 1)));
          seen.insert(seen.end(), axes.back().begin(), axes.back().end());
        }
        std::sort(seen.begin(), seen.end());
        std::vector<std::string> keys = a.keys;
        std::sort(keys.begin(), keys.end());
        if (seen != keys) throw InputError(w + ".axes: must hold each of the keys once");
        if (e["sampled_axis"]) {
          sampled_axis = parseInteger(w + ".sampled_axis",
                                      e["sampled_axis"].IsScalar() ? e["sampled_axis"].Scalar() : "?",
                                      -1, static_cast<int>(axes.size()) - 1);
        }
      } else if (!a.keys.empty()) {
        axes.push_back(a.keys);
        sampled_axis = static_cast<int>(axes.size()) - 1;
      }
    }
  }
  spec.keys = points.keys;
  spec.points = points.rows;
  if (std::set<std::string>(spec.keys.begin(), spec.keys.end()).size() != spec.keys.size()) {
    throw InputError(where + ": parameters: a key is swept twice");
  }
  for (const auto& axis : axes) {
    spec.axes.emplace_back();
    for (const auto& k : axis) {
      spec.axes.back().push_back(static_cast<std::size_t>(
          std::find(spec.keys.begin(), spec.keys.end(), k) - spec.keys.begin()));
    }
  }
  spec.sampled_axis = sampled_axis;
  for (const auto& k : spec.keys) {
    if (std::find(set_keys.begin(), set_keys.end(), k) != set_keys.end()) {
      throw InputError("--set: '" + k + "' is swept by the spec (--set cannot fix it)");
    }
    if (scenario_keys.count(k)) {
      throw InputError(where + ": '" + k + "' is both swept and set by a scenario (one place)");
    }
    spec.units.push_back(findSpecKey(k, where).unit);
  }
  // Every point's values are checked now, on the base tree.
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    Settings probe = spec.base;
    for (std::size_t k = 0; k < spec.keys.size(); ++k) {
      setSetting(probe, spec.keys[k] + "=" + spec.points[i][k],
                 where + ": parameters (point " + std::to_string(i + 1) + ")");
    }
  }
  // Plots.
  spec.plot_metrics = {"rms_verr", "rms_pitch", "rms_pred_error", "fall_rate"};
  if (root["plot"]) {
    checkSpecKeys(root["plot"], where + ": plot", {"metrics", "x", "y"});
    if (root["plot"]["metrics"]) {
      spec.plot_metrics = readSpecList(root["plot"]["metrics"], where + ": plot.metrics");
      std::vector<std::string> names{"fall_rate"};
      for (const auto& h : metricHeaders(true, false)) names.push_back(h.substr(0, h.find('[')));
      for (const auto& m : spec.plot_metrics) checkChoice(where + ": plot.metrics", m, names);
    }
  }
  // plot: {x, y}: the axes of these keys first (x, then y).
  for (const char* which : {"y", "x"}) {
    if (!root["plot"] || !root["plot"][which]) continue;
    const std::string w = where + ": plot." + which;
    if (!root["plot"][which].IsScalar()) throw InputError(w + ": expected a swept key");
    const std::string key = root["plot"][which].Scalar();
    const auto k = std::find(spec.keys.begin(), spec.keys.end(), key) - spec.keys.begin();
    if (k == static_cast<long>(spec.keys.size())) {
      throw InputError(w + ": '" + key + "' is not swept (swept: " + joinedText(spec.keys) + ")");
    }
    std::size_t a = 0;
    while (std::find(spec.axes[a].begin(), spec.axes[a].end(), static_cast<std::size_t>(k)) ==
           spec.axes[a].end()) {
      ++a;
    }
    std::rotate(spec.axes.begin(), spec.axes.begin() + a, spec.axes.begin() + a + 1);
    if (spec.sampled_axis == static_cast<int>(a)) spec.sampled_axis = 0;
    else if (spec.sampled_axis >= 0 && spec.sampled_axis < static_cast<int>(a)) ++spec.sampled_axis;
  }
  const std::size_t runs = spec.points.size() * spec.scenarios.size() * spec.robots.size() *
                           spec.controllers.size() * spec.seeds.size();
  if (runs == 0) throw InputError(where + ": the sweep has no runs");
  if (runs > kMaxSweepPoints) {
    throw InputError(where + ": " + std::to_string(runs) + " runs (at most " +
                     std::to_string(kMaxSweepPoints) + ")");
  }
  spec.text = canonicalText(spec);
  spec.hash = calcSha256(spec.text);
  return spec;
}

std::vector<SweepRun> expandSweep(const SweepSpec& spec) {
  std::vector<SweepRun> runs;
  // A run's key hashes its settings with the `auto` keys resolved for its robot, so that a
  // journal of a version whose scaled defaults differed is not taken for this one.
  std::map<std::string, std::shared_ptr<const Model>> models;
  auto keyOf = [&](const Settings& s) {
    auto& model = models[s.robot];
    if (!model) model = Model::load(s.robot);
    Settings resolved = s;
    resolveRobotDefaults(*model, resolved);
    return calcSha256(writeSettingsYaml(resolved, kRolloutSections)).substr(0, 16);
  };
  for (std::size_t p = 0; p < spec.points.size(); ++p) {
    for (std::size_t sc = 0; sc < spec.scenarios.size(); ++sc) {
      for (std::size_t r = 0; r < spec.robots.size(); ++r) {
        for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
          for (int seed : spec.seeds) {
            SweepRun run;
            run.index = runs.size();
            run.point = p, run.scenario = sc, run.robot = r, run.controller = c;
            run.seed = seed;
            Settings& s = run.settings;
            s = spec.base;
            s.robot = spec.robots[r];
            s.controller = spec.controllers[c];
            applyScenario(s, spec.scenarios[sc]);
            for (std::size_t k = 0; k < spec.keys.size(); ++k) {
              setSetting(s, spec.keys[k] + "=" + spec.points[p][k], "parameter");
            }
            applySeedOffset(s, seed, spec.offset_y, spec.offset_yaw);
            run.key = keyOf(s);
            runs.push_back(std::move(run));
          }
        }
      }
    }
  }
  return runs;
}

namespace {

std::string journalHeader(const SweepSpec& spec, std::size_t runs, int shard, int shards) {
  return "trotlab sweep journal v1,spec=" + spec.hash + ",runs=" + std::to_string(runs) +
         ",shard=" + std::to_string(shard) + "/" + std::to_string(shards);
}

/// A journal row: run index, key, outcome cells, compute cells.
struct Row {
  std::vector<std::string> outcome, compute;
};

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string formatRow(const SweepRun& run, const RolloutMetrics& m) {
  std::vector<std::string> cells{std::to_string(run.index), run.key};
  for (auto& c : metricCells(m, true, false)) cells.push_back(oneLine(c));
  for (auto& c : metricCells(m, false, true)) cells.push_back(c);
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + quoteCsvField(cells[i]);
  return line;
}

/// Reads the journal of `dir` into rows by run index; checks header and keys.
void readJournal(const fs::path& dir, const std::string& header, const std::vector<SweepRun>& runs,
                 std::map<std::size_t, Row>& rows, bool check_header_shard) {
  const std::vector<std::string> lines = readLogLines(dir / kJournal);
  if (lines.empty()) return;
  const std::string& h = lines.front();
  const auto spec_of = [](const std::string& s) {
    const auto a = s.find(",spec=");
    return a == std::string::npos ? std::string() : s.substr(a + 6, 64);
  };
  if (h.rfind("trotlab sweep journal v1,", 0) != 0) {
    throw InputError((dir / kJournal).string() + ": not a trotlab sweep journal");
  }
  if (spec_of(h) != spec_of(header)) {
    throw InputError(dir.string() + " holds a sweep of another spec (the spec changed since it "
                     "ran, or it is another sweep): use a new --out, or the spec it ran with (its "
                     "settings.yaml)");
  }
  if (check_header_shard && h != header) {
    throw InputError(dir.string() + " holds another shard of this sweep (" + h.substr(h.rfind(',') + 1) +
                     "): resume it with the same --shard");
  }
  const std::size_t n_out = metricHeaders(true, false).size(), n_cmp = metricHeaders(false, true).size();
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> c = parseCsvLine(lines[i]);
    const std::string where = (dir / kJournal).string() + " line " + std::to_string(i + 1);
    if (c.size() != 2 + n_out + n_cmp) throw InputError(where + ": wrong number of fields");
    const std::size_t idx = static_cast<std::size_t>(parseInteger(where, c[0], 0, 2147483647));
    if (idx >= runs.size() || runs[idx].key != c[1]) {
      throw InputError(where + ": run " + c[0] + " with key " + c[1] + " is not a run of this spec");
    }
    Row r;
    r.outcome.assign(c.begin() + 2, c.begin() + 2 + n_out);
    r.compute.assign(c.begin() + 2 + n_out, c.end());
    rows[idx] = r;
  }
}

double num(const std::string& s) { return s.empty() ? 0.0 : std::strtod(s.c_str(), nullptr); }

struct Group {
  std::size_t point, scenario, robot, controller;
  std::vector<std::size_t> runs;  ///< run indices (over seeds)
};

/// "scenario/robot/controller" (without the scenario when the spec has only one).
std::string groupLabel(const SweepSpec& spec, const Group& g) {
  return (spec.scenarios.size() > 1 ? spec.scenarios[g.scenario].name + "/" : std::string()) +
         robotLabel(spec.robots[g.robot]) + "/" + spec.controllers[g.controller];
}

/// The values of a point on the axes from `first` on ("samples=20;rate=25"; a zip group by
/// its first key), "all" if there are none: the line or panel the point belongs to.
std::string seriesLabel(const SweepSpec& spec, std::size_t point, std::size_t first = 1) {
  std::string s;
  for (std::size_t a = first; a < spec.axes.size(); ++a) {
    const std::size_t k = spec.axes[a].front();
    s += (s.empty() ? "" : ";") + spec.keys[k].substr(spec.keys[k].rfind('.') + 1) + "=" +
         spec.points[point][k];
  }
  return s.empty() ? "all" : s;
}

std::vector<std::string> unique(std::vector<std::string> v) {
  std::vector<std::string> out;
  for (auto& x : v)
    if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
  return out;
}

/// Writes the outputs from the journal rows. `whole`: every run of the sweep is there.
std::string writeOutputs(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                         const std::map<std::size_t, Row>& rows, const fs::path& dir,
                         const std::string& started, const std::string& provenance_extra,
                         bool whole) {
  const std::vector<std::string> out_h = metricHeaders(true, false), cmp_h = metricHeaders(false, true);
  std::vector<std::string> params;
  for (std::size_t k = 0; k < spec.keys.size(); ++k) params.push_back(spec.keys[k] + "[" + spec.units[k] + "]");
  {
    std::vector<std::string> h{"run[-]", "point[-]", "scenario", "robot", "controller", "seed[-]", "key"};
    h.insert(h.end(), params.begin(), params.end());
    h.insert(h.end(), out_h.begin(), out_h.end());
    CsvWriter csv(dir / "sweep_runs.csv", h);
    for (const auto& [i, row] : rows) {
      const SweepRun& r = runs[i];
      std::vector<std::string> c{std::to_string(i), std::to_string(r.point), spec.scenarios[r.scenario].name,
                                 robotLabel(spec.robots[r.robot]), spec.controllers[r.controller],
                                 std::to_string(r.seed), r.key};
      c.insert(c.end(), spec.points[r.point].begin(), spec.points[r.point].end());
      c.insert(c.end(), row.outcome.begin(), row.outcome.end());
      csv.rowCells(c);
    }
    csv.commit();
    std::vector<std::string> th{"run[-]", "key"};
    th.insert(th.end(), cmp_h.begin(), cmp_h.end());
    CsvWriter timing(dir / "sweep_timing.csv", th);
    for (const auto& [i, row] : rows) {
      std::vector<std::string> c{std::to_string(i), runs[i].key};
      c.insert(c.end(), row.compute.begin(), row.compute.end());
      timing.rowCells(c);
    }
    timing.commit();
  }
  std::string summary;
  long fell = 0;
  const auto status_col = static_cast<std::size_t>(
      std::find(out_h.begin(), out_h.end(), "status") - out_h.begin());
  for (const auto& [i, row] : rows) fell += row.outcome[status_col] != "ok";
  summary += "sweep: " + std::to_string(rows.size()) + " runs (" + std::to_string(spec.points.size()) +
             " points x " + std::to_string(spec.scenarios.size()) + " scenarios x " +
             std::to_string(spec.robots.size()) + " robots x " + std::to_string(spec.controllers.size()) +
             " controllers x " + std::to_string(spec.seeds.size()) + " seeds), " + std::to_string(fell) +
             " fell or diverged\n";
  if (whole) {
    // Groups: point x scenario x robot x controller, over seeds.
    std::vector<Group> groups;
    std::map<std::vector<std::size_t>, std::size_t> at;
    for (const SweepRun& r : runs) {
      const std::vector<std::size_t> k{r.point, r.scenario, r.robot, r.controller};
      auto it = at.find(k);
      if (it == at.end()) {
        it = at.emplace(k, groups.size()).first;
        groups.push_back({r.point, r.scenario, r.robot, r.controller, {}});
      }
      groups[it->second].runs.push_back(r.index);
    }
    // Rows by group (scenario, robot, controller), then by the other keys' combination (in
    // the order the points first show it), then by the first key's value: each line of a
    // plot is one contiguous block.
    std::map<std::string, std::size_t> series_rank;
    for (std::size_t p = 0; p < spec.points.size(); ++p) {
      series_rank.emplace(seriesLabel(spec, p), series_rank.size());
    }
    auto x_of = [&](std::size_t p) {
      return spec.axes.empty() ? 0.0
                               : std::strtod(spec.points[p][spec.axes[0].front()].c_str(), nullptr);
    };
    std::stable_sort(groups.begin(), groups.end(), [&](const Group& a, const Group& b) {
      const auto ka = std::make_tuple(a.scenario, a.robot, a.controller,
                                      series_rank[seriesLabel(spec, a.point)], x_of(a.point));
      const auto kb = std::make_tuple(b.scenario, b.robot, b.controller,
                                      series_rank[seriesLabel(spec, b.point)], x_of(b.point));
      return ka < kb;
    });
    // Aggregated columns: every numeric outcome metric.
    std::vector<std::size_t> cols;
    for (std::size_t j = 0; j < out_h.size(); ++j) {
      const std::string n = out_h[j].substr(0, out_h[j].find('['));
      if (n == "status" || n == "reason" || n == "fall_time" || n == "window_start" || n == "window_end") continue;
      cols.push_back(j);
    }
    std::vector<std::string> h{"point[-]", "group", "series", "scenario", "robot", "controller"};
    h.insert(h.end(), params.begin(), params.end());
    h.insert(h.end(), {"runs[-]", "fall_rate[-]"});
    for (std::size_t j : cols) {
      const std::string name = out_h[j].substr(0, out_h[j].find('[')), u = out_h[j].substr(out_h[j].find('['));
      for (const char* a : {"_mean", "_min", "_max"}) h.push_back(name + a + u);
    }
    CsvWriter csv(dir / "sweep_points.csv", h);
    std::vector<std::string> pareto_h{"point[-]", "group", "label"};
    pareto_h.insert(pareto_h.end(), params.begin(), params.end());
    pareto_h.insert(pareto_h.end(), {"mpc_solve_time_p99_mean[s]", "rms_verr_mean[m/s]",
                                     "fall_rate[-]", "front[-]"});
    const auto p99_col = std::find(cmp_h.begin(), cmp_h.end(), "mpc_solve_time_p99[s]") - cmp_h.begin();
    const auto verr_col = std::find(out_h.begin(), out_h.end(), "rms_verr[m/s]") - out_h.begin();
    const auto solves_col = std::find(out_h.begin(), out_h.end(), "mpc_solves[-]") - out_h.begin();
    bool any_mpc = false;
    std::vector<std::vector<std::string>> pareto_rows;
    for (const Group& g : groups) {
      std::vector<std::string> c{std::to_string(g.point), groupLabel(spec, g), seriesLabel(spec, g.point),
                                 spec.scenarios[g.scenario].name, robotLabel(spec.robots[g.robot]),
                                 spec.controllers[g.controller]};
      c.insert(c.end(), spec.points[g.point].begin(), spec.points[g.point].end());
      long falls = 0;
      double p99 = 0.0, verr = 0.0;
      bool mpc = false;
      for (std::size_t i : g.runs) {
        const Row& row = rows.at(i);
        falls += row.outcome[status_col] != "ok";
        p99 += num(row.compute[p99_col]);
        verr += num(row.outcome[verr_col]);
        mpc = mpc || num(row.outcome[solves_col]) > 0;
      }
      const double n = static_cast<double>(g.runs.size());
      c.push_back(std::to_string(g.runs.size()));
      c.push_back(formatNumber(falls / n, 6));
      for (std::size_t j : cols) {
        double sum = 0.0, lo = 0.0, hi = 0.0;
        bool first = true;
        for (std::size_t i : g.runs) {
          const double v = num(rows.at(i).outcome[j]);
          sum += v;
          lo = first ? v : std::min(lo, v);
          hi = first ? v : std::max(hi, v);
          first = false;
        }
        c.push_back(formatNumber(sum / n, 6));
        c.push_back(formatNumber(lo, 6));
        c.push_back(formatNumber(hi, 6));
      }
      csv.rowCells(c);
      if (mpc) {
        any_mpc = true;
        std::vector<std::string> pc{std::to_string(g.point), groupLabel(spec, g), joinedText(spec.points[g.point], "/")};
        pc.insert(pc.end(), spec.points[g.point].begin(), spec.points[g.point].end());
        pc.insert(pc.end(), {formatNumber(p99 / n, 6), formatNumber(verr / n, 6), formatNumber(falls / n, 6)});
        pareto_rows.push_back(pc);
      }
    }
    csv.commit();
    if (any_mpc) {
      // The Pareto front of each group: points that did not fall and that no other such
      // point of the group beats in both compute (p99) and tracking (RMS velocity error).
      const std::size_t nr = pareto_rows.empty() ? 0 : pareto_rows.front().size();
      for (auto& a : pareto_rows) {
        const double ta = num(a[nr - 3]), ea = num(a[nr - 2]);
        bool front = num(a[nr - 1]) == 0.0;
        for (const auto& b : pareto_rows) {
          if (!front) break;
          if (&a == &b || b[1] != a[1] || num(b[nr - 1]) != 0.0) continue;
          const double tb = num(b[nr - 3]), eb = num(b[nr - 2]);
          if (tb <= ta && eb <= ea && (tb < ta || eb < ea)) front = false;
        }
        a.push_back(front ? "1" : "0");
      }
      CsvWriter pareto(dir / "sweep_pareto.csv", pareto_h);
      for (const auto& r : pareto_rows) pareto.rowCells(r);
      pareto.commit();
    }
    // Plots: sweep_points.csv columns are 1-based in gnuplot.
    const std::string points_csv = (dir / "sweep_points.csv").string();
    std::vector<std::string> group_labels, series_labels;
    for (const Group& g : groups) {
      group_labels.push_back(groupLabel(spec, g));
      series_labels.push_back(seriesLabel(spec, g.point));
    }
    group_labels = unique(group_labels);
    series_labels = unique(series_labels);
    const std::size_t first_metric_col = 6 + params.size() + 2;  // 0-based, after fall_rate
    auto column_of = [&](const std::string& metric, const char* which) -> std::size_t {
      if (metric == "fall_rate") return 6 + params.size() + 1 + 1;
      for (std::size_t k = 0; k < cols.size(); ++k) {
        if (out_h[cols[k]].substr(0, out_h[cols[k]].find('[')) == metric) {
          const std::size_t off = std::string(which) == "mean" ? 0 : std::string(which) == "min" ? 1 : 2;
          return first_metric_col + 3 * k + off + 1;
        }
      }
      return 0;
    };
    auto label_of = [&](const std::string& metric) {
      if (metric == "fall_rate") return std::string("fall rate [-]");
      for (const auto& hh : out_h)
        if (hh.substr(0, hh.find('[')) == metric) return metric + " " + hh.substr(hh.find('['));
      return metric;
    };
    for (const std::string& metric : spec.plot_metrics) {
      const fs::path png = dir / ("sweep_" + metric + ".png");
      const std::size_t mean = column_of(metric, "mean");
      if (spec.axes.size() >= 2 && spec.sampled_axis != 0 && spec.sampled_axis != 1) {
        // Two grid axes: heatmaps on the grid's indices (pix, piy: each point's), one panel
        // per group and combination of the other axes' values (pser: each point's).
        const std::size_t kx = spec.axes[0].front(), ky = spec.axes[1].front();
        std::vector<std::string> xs, ys, ss;
        for (std::size_t p = 0; p < spec.points.size(); ++p) {
          xs.push_back(spec.points[p][kx]);
          ys.push_back(spec.points[p][ky]);
          ss.push_back(seriesLabel(spec, p, 2));
        }
        const std::vector<std::string> ux = unique(xs), uy = unique(ys), us = unique(ss);
        std::string pix, piy, pser, pgroups, pseries, ptitles;
        for (std::size_t p = 0; p < spec.points.size(); ++p) {
          pix += (p ? " " : "") + std::to_string(std::find(ux.begin(), ux.end(), xs[p]) - ux.begin());
          piy += (p ? " " : "") + std::to_string(std::find(uy.begin(), uy.end(), ys[p]) - uy.begin());
          pser += (p ? " " : "") + std::to_string(std::find(us.begin(), us.end(), ss[p]) - us.begin());
        }
        for (const auto& g : group_labels) {
          for (std::size_t k = 0; k < us.size(); ++k) {
            pgroups += (pgroups.empty() ? "" : " ") + g;
            pseries += (pseries.empty() ? "" : " ") + std::to_string(k);
            ptitles += (ptitles.empty() ? "" : " ") + g + (us.size() > 1 ? ";" + us[k] : "");
          }
        }
        renderPlot("sweep_heatmap.gp",
                   {{"csv", points_csv}, {"gcol", "2"}, {"zcol", std::to_string(mean)},
                    {"fcol", std::to_string(column_of("fall_rate", "mean"))},
                    {"pix", pix}, {"piy", piy}, {"pser", pser}, {"pgroups", pgroups},
                    {"pseries", pseries}, {"ptitles", ptitles}, {"xvals", joinedText(ux, " ")},
                    {"yvals", joinedText(uy, " ")}, {"xlabel", params[kx]}, {"ylabel", params[ky]},
                    {"zlabel", label_of(metric)}, {"title", "sweep: " + label_of(metric) + " (mean over seeds)"}},
                   png);
      } else if (!spec.axes.empty()) {
        const std::size_t kx = spec.axes[0].front();
        bool numeric = true, positive = true;
        double lo = 0.0, hi = 0.0;
        for (std::size_t i = 0; i < spec.points.size(); ++i) {
          char* end = nullptr;
          const double v = std::strtod(spec.points[i][kx].c_str(), &end);
          if (!end || *end != '\0') numeric = false;
          positive = positive && v > 0.0;
          lo = i ? std::min(lo, v) : v;
          hi = i ? std::max(hi, v) : v;
        }
        if (!numeric) continue;  // a choice swept first: the CSVs say it
        const bool logx = positive && hi / lo >= 30.0;
        const bool band = metric != "fall_rate" && metric != "crossed";  // rates: no band
        renderPlot("sweep_line.gp",
                   {{"csv", points_csv}, {"gcol", "2"}, {"scol", "3"},
                    {"groups", joinedText(group_labels, " ")}, {"series", joinedText(series_labels, " ")},
                    {"xcol", std::to_string(7 + kx)}, {"ycol", std::to_string(mean)},
                    {"locol", std::to_string(band ? column_of(metric, "min") : mean)},
                    {"hicol", std::to_string(band ? column_of(metric, "max") : mean)},
                    {"logx", logx ? "1" : "0"}, {"xlabel", params[kx]}, {"ylabel", label_of(metric)},
                    {"title", "sweep: " + label_of(metric) + (band && spec.seeds.size() > 1
                                                                    ? " (band: min-max over seeds)"
                                                                    : "")}},
                   png);
      }
    }
    if (any_mpc) {
      renderPlot("sweep_pareto.gp",
                 {{"csv", (dir / "sweep_pareto.csv").string()}, {"groups", joinedText(group_labels, " ")},
                  {"title", "compute vs tracking: MPC solve time p99 against RMS velocity error "
                            "(labels: " + joinedText(spec.keys, "/") + ")"}},
                 dir / "sweep_pareto.png");
    }
    // The best point of each group by the first plotted metric: the lowest fall rate,
    // then the lowest mean (the highest for a metric where more is better).
    const std::string m0 = spec.plot_metrics.front();
    const std::set<std::string> more_is_better{"crossed", "distance", "mean_feasible_footholds",
                                               "touchdowns", "end_time"};
    const double sign = more_is_better.count(m0) ? -1.0 : 1.0;
    const auto m0_col = std::find_if(out_h.begin(), out_h.end(), [&](const std::string& hh) {
                          return hh.substr(0, hh.find('[')) == m0;
                        }) - out_h.begin();
    if (!spec.keys.empty()) {
      struct Best {
        double fall = 0.0, value = 0.0;
        std::size_t point = 0;
      };
      std::map<std::string, Best> best;
      for (const Group& g : groups) {
        double falls = 0.0, v = 0.0;
        for (std::size_t i : g.runs) {
          const Row& row = rows.at(i);
          falls += row.outcome[static_cast<std::size_t>(status_col)] != "ok";
          if (m0 != "fall_rate") v += num(row.outcome[static_cast<std::size_t>(m0_col)]);
        }
        const Best b{falls / g.runs.size(), sign * v / g.runs.size(), g.point};
        const std::string label = groupLabel(spec, g);
        auto it = best.find(label);
        if (it == best.end() || b.fall < it->second.fall ||
            (b.fall == it->second.fall && b.value < it->second.value)) {
          best[label] = b;
        }
      }
      for (const auto& [label, b] : best) {
        std::string values;
        for (std::size_t k = 0; k < spec.keys.size(); ++k) {
          values += (values.empty() ? "" : ", ") + spec.keys[k] + " = " + spec.points[b.point][k];
        }
        summary += "  best " + m0 + " for " + label + ": " + values +
                   (m0 == "fall_rate" ? "" : " (" + formatNumber(sign * b.value, 4) + ")") +
                   ", fall rate " + formatNumber(b.fall, 3) + "\n";
      }
    }
  }
  // settings.yaml last: the spec (complete) and provenance.
  writeFileAtomically(dir / "settings.yaml",
                      "# trotlab sweep settings: the complete spec (base tree, every point). Rerun\n"
                      "# with: trotlab sweep --config settings.yaml --out DIR\n" +
                          formatProvenance(spec.robots, started,
                                           spec.base.control.mpc.latency != "measured",
                                           provenance_extra) +
                          spec.text);
  return summary;
}

}  // namespace

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::string runSweep(const SweepSpec& spec, const fs::path& dir, const SweepOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = nowUtc();
  require(o.shards >= 1 && o.shard >= 1 && o.shard <= o.shards, "--shard: expected I/N with 1 <= I <= N");
  const std::vector<SweepRun> all = expandSweep(spec);
  if (!o.keep_runs) {
    // What only a run's own files would show has no effect without them.
    for (const SweepRun& r : all) {
      if (r.settings.rollout.log_mpc || r.settings.rollout.export_qp_at >= 0.0) {
        throw InputError(std::string(r.settings.rollout.log_mpc ? "rollout.log_mpc"
                                                                : "rollout.export_qp_at") +
                         " has no effect on a sweep without --keep-runs (it writes no run's "
                         "files)");
      }
    }
  }
  const std::string header = journalHeader(spec, all.size(), o.shard, o.shards);
  ensureOutputDirectory(dir);
  const fs::path journal = dir / kJournal;
  std::error_code ec;
  const bool exists = fs::exists(journal, ec);
  if (exists && !o.resume) {
    throw InputError(dir.string() + " already holds a sweep (" + std::string(kJournal) +
                     "): --resume continues it; or choose another --out");
  }
  std::map<std::size_t, Row> rows;
  readJournal(dir, header, all, rows, true);
  // This shard's runs, and which of them are still to do.
  // With --keep-runs a finished run whose files an interruption lost runs again (its row,
  // the same, is not appended twice).
  auto run_files = [&](std::size_t i) {
    return fs::exists(dir / "runs" / ("run" + std::to_string(i) + "_summary.yaml"), ec);
  };
  std::vector<const SweepRun*> todo;
  std::size_t mine = 0;
  for (const SweepRun& r : all) {
    if (static_cast<int>(r.index % static_cast<std::size_t>(o.shards)) != o.shard - 1) continue;
    ++mine;
    if (!rows.count(r.index) || (o.keep_runs && !run_files(r.index))) todo.push_back(&r);
  }
  RolloutJobBuilder builder;
  std::vector<RolloutJob> jobs;
  for (const SweepRun* r : todo) {
    jobs.push_back(builder.build(r->settings, "run" + std::to_string(r->index)));
  }
  AppendLog log(journal);
  if (readLogLines(journal).empty()) log.append(header);
  BatchOptions bo;
  bo.jobs = o.jobs;
  bo.keep_results = false;
  bo.progress_label = "sweep";
  bo.progress_summary = true;
  double run_time = 0.0;  // summed over the runs: their own wall time
  bo.on_done = [&](std::size_t i, const RolloutJob& job, const RolloutOutcome& out) {
    run_time += out.wall_time;
    const SweepRun& r = *todo[i];
    if (!rows.count(r.index)) log.append(formatRow(r, out.metrics));
    if (o.keep_runs) {
      const fs::path runs_dir = dir / "runs";
      ensureOutputDirectory(runs_dir);
      const std::string prefix = "run" + std::to_string(r.index) + "_";
      writeRolloutOutputs(runs_dir, prefix, *job.model, out.result, out.metrics, job.rollout,
                          job.settings.controller);
      writeSettingsFile(runs_dir, job.settings, kRolloutSections, started, {job.settings.robot},
                        prefix + "settings.yaml");
    }
  };
  runBatch(jobs, bo);
  const double batch_time = secondsSince(t0);
  readJournal(dir, header, all, rows, true);
  if (rows.size() != mine) throw InputError("sweep journal incomplete after the run");
  const bool whole = o.shards == 1;
  const std::string extra = "  shard: \"" + std::to_string(o.shard) + "/" + std::to_string(o.shards) +
                            "\"\n  spec_sha256: \"" + spec.hash + "\"\n";
  const auto t_out = std::chrono::steady_clock::now();
  std::string summary = writeOutputs(spec, all, rows, dir, started, extra, whole);
  const double output_time = secondsSince(t_out);
  if (!jobs.empty()) {
    // The sweep's own cost per run: its wall time up to the last run, less the runs' own
    // wall time shared over the threads (exact for --jobs 1).
    const double n = static_cast<double>(jobs.size());
    const int threads = std::max(1, std::min<int>(o.jobs, static_cast<int>(jobs.size())));
    const double overhead = std::max(0.0, batch_time - run_time / threads) / n;
    summary += "timing: " + std::to_string(jobs.size()) + " runs in " + formatNumber(batch_time, 4) +
               " s on " + std::to_string(threads) + " threads (" + formatNumber(n / batch_time, 4) +
               " runs/s), a run " + formatNumber(run_time / n, 4) + " s; sweep overhead per run " +
               formatNumber(overhead * 1e3, 3) + " ms (" +
               formatNumber(100.0 * overhead / (run_time / n), 3) + " % of a run); outputs and plots " +
               formatNumber(output_time, 3) + " s\n";
  }
  if (!whole) {
    summary += "shard " + std::to_string(o.shard) + "/" + std::to_string(o.shards) + ": " +
               std::to_string(mine) + " of " + std::to_string(all.size()) +
               " runs; merge the shards with: trotlab sweep merge --out DIR SHARD_DIR...\n";
  }
  return summary;
}

std::string mergeSweeps(const std::vector<fs::path>& shards, const fs::path& dir) {
  const std::string started = nowUtc();
  require(!shards.empty(), "sweep merge: give the shard folders");
  // The spec from the first shard's settings.yaml (every shard must have the same).
  const SweepSpec spec = loadSweepSpec(shards.front() / "settings.yaml");
  const std::vector<SweepRun> all = expandSweep(spec);
  std::map<std::size_t, Row> rows;
  for (const fs::path& s : shards) {
    std::error_code ec;
    if (!fs::exists(s / kJournal, ec)) {
      throw InputError("sweep merge: " + s.string() + " holds no sweep journal (" + kJournal + ")");
    }
    std::map<std::size_t, Row> part;
    readJournal(s, journalHeader(spec, all.size(), 1, 1), all, part, false);
    for (auto& [i, row] : part) {
      auto it = rows.find(i);
      if (it != rows.end() && (it->second.outcome != row.outcome)) {
        throw InputError("sweep merge: run " + std::to_string(i) + " differs between shards");
      }
      rows[i] = row;
    }
  }
  if (rows.size() != all.size()) {
    throw InputError("sweep merge: " + std::to_string(all.size() - rows.size()) + " of " +
                     std::to_string(all.size()) + " runs are missing (a shard not given or not "
                     "finished: --resume it)");
  }
  ensureOutputDirectory(dir);
  // The merged journal, as the whole sweep would have left it (rows in run order).
  {
    std::string text = journalHeader(spec, all.size(), 1, 1) + "\n";
    for (const auto& [i, row] : rows) {
      std::vector<std::string> cells{std::to_string(i), all[i].key};
      cells.insert(cells.end(), row.outcome.begin(), row.outcome.end());
      cells.insert(cells.end(), row.compute.begin(), row.compute.end());
      std::string line;
      for (std::size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + quoteCsvField(cells[k]);
      text += line + "\n";
    }
    writeFileAtomically(dir / kJournal, text);
  }
  std::string extra = "  merged_from:\n";
  for (const auto& s : shards) extra += "    - " + yamlQuoted(s.string()) + "\n";
  extra += "  spec_sha256: \"" + spec.hash + "\"\n";
  return writeOutputs(spec, all, rows, dir, started, extra, true);
}

}  // namespace trotlab
