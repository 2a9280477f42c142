#include "tuning/tune.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "analysis/batch.hpp"
#include "analysis/plot.hpp"
#include "analysis/settings_file.hpp"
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

const char* kCache = "tune_cache.csv";

/// The numeric metrics of the record (outcome and compute), by name.
std::vector<std::string> numericMetricNames() {
  std::vector<std::string> names;
  for (const auto& h : metricHeaders()) {
    const std::string n = h.substr(0, h.find('['));
    if (n == "status" || n == "reason" || n == "fall_time") continue;
    names.push_back(n);
  }
  return names;
}

std::string formatValue(const TuneParameter& p, double v) {
  return p.integer ? std::to_string(std::lround(v)) : formatShortestNumber(v);
}

std::vector<std::pair<std::string, double>> readWeights(const YAML::Node& n, const std::string& where,
                                                        const std::vector<std::string>& allowed,
                                                        const char* what, bool positive) {
  if (!n || !n.IsMap() || n.size() == 0) throw InputError(where + ": expected a map of metric names to " + what);
  std::vector<std::pair<std::string, double>> out;
  for (const auto& kv : n) {
    const std::string m = kv.first.Scalar();
    checkChoice(where, m, allowed);
    const double w = readSpecNumber(kv.second, where + "." + m);
    if (positive) checkRange(where + "." + m, w, "-", Range::openLow(0.0, 1e6));
    out.emplace_back(m, w);
  }
  return out;
}

std::string canonicalText(const TuneSpec& s) {
  std::string t = "settings:  # the base of every run (complete tree)\n";
  Settings base = s.base;
  std::string tree = writeSettingsYaml(base, kRolloutSections), ind;
  std::size_t at = 0;
  while (at < tree.size()) {
    const std::size_t e = tree.find('\n', at);
    ind += "  " + tree.substr(at, e - at) + "\n";
    at = e + 1;
  }
  t += ind;
  auto scenarios = [&](const std::vector<SpecScenario>& sc, const std::string& pad) {
    std::string o;
    for (const auto& x : sc) {
      o += pad + "- name: " + yamlQuoted(x.name) + "\n" + pad + "  set: {";
      for (std::size_t i = 0; i < x.set.size(); ++i) {
        o += (i ? ", " : "") + yamlQuoted(x.set[i].first) + ": " + yamlQuoted(x.set[i].second);
      }
      o += "}\n";
    }
    return o;
  };
  auto seeds = [](const std::vector<int>& v) {
    std::vector<std::string> s;
    for (int x : v) s.push_back(std::to_string(x));
    return "[" + joinedText(s) + "]";
  };
  t += "scenarios:\n" + scenarios(s.scenarios, "  ");
  t += "seeds: " + seeds(s.seeds) + "\n";
  t += "start_offset: {y: " + formatShortestNumber(s.offset_y) + ", yaw: " +
       formatShortestNumber(s.offset_yaw) + "}\n";
  t += "parameters:\n";
  for (const auto& p : s.parameters) {
    t += "  - {keys: " + flowList(p.keys) + ", min: " + formatShortestNumber(p.lo) +
         ", max: " + formatShortestNumber(p.hi) + ", scale: " + (p.log ? "log" : "linear") +
         ", init: " + formatValue(p, p.init) + "}\n";
  }
  t += "objective:\n  metrics: {";
  for (std::size_t i = 0; i < s.objective.size(); ++i) {
    t += (i ? ", " : "") + s.objective[i].first + ": " + formatShortestNumber(s.objective[i].second);
  }
  t += "}\n  fall_penalty: " + formatShortestNumber(s.fall_penalty) + "\n";
  t += "constraints: [";
  for (std::size_t i = 0; i < s.constraints.size(); ++i) {
    t += std::string(i ? ", " : "") + "{metric: " + s.constraints[i].first +
         ", max: " + formatShortestNumber(s.constraints[i].second) + "}";
  }
  t += "]\n";
  const TunerSettings& a = s.tuner;
  t += "algorithm: {name: " + a.algorithm + ", local: " + a.local_algorithm +
       ", max_evals: " + std::to_string(a.max_evals) + ", max_time: " +
       formatShortestNumber(a.max_time) + ", xtol_rel: " + formatShortestNumber(a.xtol_rel) +
       ", ftol_rel: " + formatShortestNumber(a.ftol_rel) + ", seed: " + std::to_string(a.seed) +
       "}\n";
  t += "validation:\n  scenarios:\n" + scenarios(s.validation_scenarios, "    ");
  t += "  seeds: " + seeds(s.validation_seeds) + "\n";
  return t;
}

}  // namespace

double calcRunCost(const std::vector<double>& metrics, const std::vector<double>& m0,
                   const std::vector<double>& weights, double penalty, bool fell,
                   double missing_fraction) {
  if (fell) return penalty + std::clamp(missing_fraction, 0.0, 1.0);
  double c = 0.0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    c += weights[k] * (m0[k] > 0.0 ? metrics[k] / m0[k] : metrics[k]);
  }
  return std::min(c, penalty);
}

TuneSpec loadTuneSpec(const fs::path& given, const std::vector<std::string>& sets, int max_evals,
                      double max_time, const std::string& algorithm) {
  const std::string where = "tune spec " + given.string();
  const fs::path file = fs::absolute(given);
  const YAML::Node root = loadYamlFile(given, "--config");
  if (!root || !root.IsMap()) throw InputError(where + ": must be a YAML map (see trotlab tune --help)");
  checkSpecKeys(root, where,
                {"provenance", "base", "settings", "scenarios", "seeds", "trials", "start_offset",
                 "parameters", "objective", "constraints", "algorithm", "validation"});
  const fs::path folder = file.parent_path();
  TuneSpec spec;
  const std::vector<std::string> set_keys =
      readSpecBase(root, where, folder, sets, "trotlab tune", spec.base);
  std::set<std::string> scenario_keys;
  spec.scenarios = readSpecScenarios(root["scenarios"], where, folder, spec.base, scenario_keys);
  spec.seeds = readSpecSeeds(root, where);
  readSpecStartOffset(root, where, spec.offset_y, spec.offset_yaw);
  // Parameters.
  const YAML::Node ps = root["parameters"];
  if (!ps || !ps.IsSequence() || ps.size() == 0) {
    throw InputError(where + ": parameters: expected a non-empty list of {key, min, max}");
  }
  std::set<std::string> tuned;
  std::optional<Settings> robot_defaults;  // spec.base resolved for its robot, if needed
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string w = where + ": parameters item " + std::to_string(i + 1);
    checkSpecKeys(ps[i], w, {"key", "keys", "min", "max", "scale", "init"});
    TuneParameter p;
    if (ps[i]["key"] && ps[i]["keys"]) throw InputError(w + ": give key or keys, not both");
    if (ps[i]["key"]) {
      if (!ps[i]["key"].IsScalar()) throw InputError(w + ".key: expected one key");
      p.keys = {ps[i]["key"].Scalar()};
    } else if (ps[i]["keys"]) {
      p.keys = readSpecList(ps[i]["keys"], w + ".keys");
    } else {
      throw InputError(w + ": needs key (or keys, tied)");
    }
    if (!ps[i]["min"] || !ps[i]["max"]) throw InputError(w + ": needs min and max");
    p.lo = readSpecNumber(ps[i]["min"], w + ".min");
    p.hi = readSpecNumber(ps[i]["max"], w + ".max");
    const std::string scale = ps[i]["scale"] ? ps[i]["scale"].Scalar() : "linear";
    checkChoice(w + ".scale", scale, {"linear", "log"});
    p.log = scale == "log";
    if (!(p.lo < p.hi)) throw InputError(w + ": min (" + fmt(p.lo) + ") must be below max (" + fmt(p.hi) + ")");
    if (p.log && p.lo <= 0.0) throw InputError(w + ": a log scale needs min > 0");
    p.integer = true;
    std::string unit;
    for (const auto& k : p.keys) {
      const SpecKey info = findSpecKey(k, w);
      if (info.kind != "double" && info.kind != "int") {
        throw InputError(w + ": '" + k + "' is not numeric (" + info.kind + "); only numbers can be tuned");
      }
      if (!tuned.insert(k).second) throw InputError(w + ": '" + k + "' is tuned twice");
      if (scenario_keys.count(k)) throw InputError(w + ": '" + k + "' is both tuned and set by a scenario");
      if (std::find(set_keys.begin(), set_keys.end(), k) != set_keys.end()) {
        throw InputError("--set: '" + k + "' is tuned by the spec (--set cannot fix it)");
      }
      checkRange(w + ".min", p.lo, info.unit, Range::closed(info.lo, info.hi));
      checkRange(w + ".max", p.hi, info.unit, Range::closed(info.lo, info.hi));
      p.integer = p.integer && info.kind == "int";
      if (unit.empty()) unit = info.unit;
    }
    if (ps[i]["init"]) {
      p.init = readSpecNumber(ps[i]["init"], w + ".init");
    } else {
      // The default; a key that scales with the robot starts from the robot's value.
      if (!robot_defaults) {
        robot_defaults = spec.base;
        resolveRobotDefaults(*Model::load(spec.base.robot), *robot_defaults);
      }
      p.init = findSpecValue(*robot_defaults, p.keys.front());
    }
    if (p.init < p.lo || p.init > p.hi) {
      throw InputError(w + ": the initial value " + fmt(p.init) + (ps[i]["init"] ? "" : " (the default)") +
                       " is outside [" + fmt(p.lo) + ", " + fmt(p.hi) + "] (give init or widen the bounds)");
    }
    spec.parameters.push_back(p);
    spec.units.push_back(unit);
  }
  // Objective and constraints.
  const std::vector<std::string> metrics = numericMetricNames();
  if (!root["objective"]) throw InputError(where + ": objective: expected {metrics: {NAME: WEIGHT}}");
  checkSpecKeys(root["objective"], where + ": objective", {"metrics", "fall_penalty"});
  spec.objective = readWeights(root["objective"]["metrics"], where + ": objective.metrics", metrics,
                               "weights", true);
  if (root["objective"]["fall_penalty"]) {
    spec.fall_penalty = readSpecNumber(root["objective"]["fall_penalty"], where + ": objective.fall_penalty");
    checkRange(where + ": objective.fall_penalty", spec.fall_penalty, "-", Range::closed(1.0, 1e6));
  }
  if (root["constraints"]) {
    const YAML::Node c = root["constraints"];
    if (!c.IsSequence()) throw InputError(where + ": constraints: expected a list of {metric, max}");
    std::vector<std::string> allowed = metrics;
    allowed.push_back("fall_rate");
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string w = where + ": constraints item " + std::to_string(i + 1);
      checkSpecKeys(c[i], w, {"metric", "max"});
      if (!c[i]["metric"] || !c[i]["max"]) throw InputError(w + ": needs metric and max");
      const std::string m = c[i]["metric"].Scalar();
      checkChoice(w + ".metric", m, allowed);
      spec.constraints.emplace_back(m, readSpecNumber(c[i]["max"], w + ".max"));
    }
  }
  // Algorithm.
  if (root["algorithm"]) {
    const YAML::Node a = root["algorithm"];
    const std::string w = where + ": algorithm";
    checkSpecKeys(a, w, {"name", "local", "max_evals", "max_time", "xtol_rel", "ftol_rel", "seed"});
    TunerSettings& t = spec.tuner;
    if (a["name"]) t.algorithm = a["name"].Scalar();
    if (a["local"]) t.local_algorithm = a["local"].Scalar();
    if (a["max_evals"]) t.max_evals = parseInteger(w + ".max_evals", a["max_evals"].Scalar(), 1, 100000);
    if (a["max_time"]) t.max_time = readSpecNumber(a["max_time"], w + ".max_time");
    if (a["xtol_rel"]) t.xtol_rel = readSpecNumber(a["xtol_rel"], w + ".xtol_rel");
    if (a["ftol_rel"]) t.ftol_rel = readSpecNumber(a["ftol_rel"], w + ".ftol_rel");
    if (a["seed"]) t.seed = static_cast<unsigned>(parseInteger(w + ".seed", a["seed"].Scalar(), 0, 2147483647));
    checkTuneAlgorithm(w + ".name", t.algorithm);
    checkTuneAlgorithm(w + ".local", t.local_algorithm);
    checkRange(w + ".max_time", t.max_time, "s", Range::closed(0, 1e7));
    checkRange(w + ".xtol_rel", t.xtol_rel, "-", Range::closed(0, 1));
    checkRange(w + ".ftol_rel", t.ftol_rel, "-", Range::closed(0, 1));
  }
  if (!algorithm.empty()) {
    checkTuneAlgorithm("--algorithm", algorithm);
    spec.tuner.algorithm = algorithm;
  }
  if (max_evals >= 0) spec.tuner.max_evals = max_evals;
  if (max_time >= 0.0) spec.tuner.max_time = max_time;
  // Validation: held-out scenarios and seeds (default: the tuning's own).
  spec.validation_scenarios = spec.scenarios;
  spec.validation_seeds = spec.seeds;
  if (root["validation"]) {
    const YAML::Node v = root["validation"];
    checkSpecKeys(v, where + ": validation", {"scenarios", "seeds", "trials"});
    if (v["scenarios"]) {
      std::set<std::string> keys;
      spec.validation_scenarios = readSpecScenarios(v["scenarios"], where + ": validation", folder,
                                                    spec.base, keys);
      for (const auto& k : keys) {
        if (tuned.count(k)) throw InputError(where + ": validation: '" + k + "' is tuned");
      }
    }
    if (v["seeds"] || v["trials"]) spec.validation_seeds = readSpecSeeds(v, where + ": validation");
  }
  // A tuning writes no run's files: what only they would show has no effect.
  for (const auto* list : {&spec.scenarios, &spec.validation_scenarios}) {
    for (const auto& sc : *list) {
      Settings probe = spec.base;
      applyScenario(probe, sc);
      if (probe.rollout.log_mpc || probe.rollout.export_qp_at >= 0.0) {
        throw InputError(where + ": " +
                         (probe.rollout.log_mpc ? "rollout.log_mpc" : "rollout.export_qp_at") +
                         " has no effect on a tuning (it writes no run's files)");
      }
    }
  }
  spec.text = canonicalText(spec);
  spec.hash = calcSha256(spec.text);
  return spec;
}

namespace {

/// Runs of one point: every scenario x seed, keyed by their settings' hash.
struct PointRuns {
  std::vector<std::string> labels;  ///< scenario/seed
  std::vector<Settings> settings;
  std::vector<std::string> keys;
};

PointRuns pointRuns(const TuneSpec& spec, const Model& model, const std::vector<double>& values,
                    const std::vector<SpecScenario>& scenarios, const std::vector<int>& seeds) {
  PointRuns r;
  for (const auto& sc : scenarios) {
    for (int seed : seeds) {
      Settings s = spec.base;
      applyScenario(s, sc);
      for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
        for (const auto& k : spec.parameters[i].keys) {
          setSetting(s, k + "=" + formatValue(spec.parameters[i], values[i]), "parameter");
        }
      }
      applySeedOffset(s, seed, spec.offset_y, spec.offset_yaw);
      r.labels.push_back(sc.name + "/" + std::to_string(seed));
      // The key hashes the settings with the `auto` keys resolved (a cache written with other
      // scaled defaults is not taken for these).
      Settings resolved = s;
      resolveRobotDefaults(model, resolved);
      r.keys.push_back(calcSha256(writeSettingsYaml(resolved, kRolloutSections)).substr(0, 16));
      r.settings.push_back(std::move(s));
    }
  }
  return r;
}

/// The evaluation cache: each run's metric cells (outcome, then compute) by key, in memory
/// and appended to DIR/tune_cache.csv as runs finish.
class RunCache {
 public:
  RunCache(const fs::path& dir, const std::string& header, bool resume) {
    const fs::path path = dir / kCache;
    std::error_code ec;
    if (fs::exists(path, ec) && !resume) {
      throw InputError(dir.string() + " already holds a tuning (" + kCache +
                       "): --resume continues it; or choose another --out");
    }
    const std::vector<std::string> lines = readLogLines(path);
    if (!lines.empty() && lines.front() != header) {
      throw InputError(dir.string() + " holds a tuning of another spec (the spec changed since it "
                       "ran): use a new --out, or the spec it ran with (its settings.yaml)");
    }
    const std::size_t n = metricHeaders().size();
    for (std::size_t i = 1; i < lines.size(); ++i) {
      auto c = parseCsvLine(lines[i]);
      if (c.size() != n + 1) throw InputError(path.string() + " line " + std::to_string(i + 1) + ": wrong number of fields");
      cells_[c[0]] = std::vector<std::string>(c.begin() + 1, c.end());
    }
    log_ = std::make_unique<AppendLog>(path);
    if (lines.empty()) log_->append(header);
  }
  const std::vector<std::string>* find(const std::string& key) const {
    auto it = cells_.find(key);
    return it == cells_.end() ? nullptr : &it->second;
  }
  void add(const std::string& key, std::vector<std::string> cells) {
    std::string line = key;
    for (auto& c : cells) {
      for (char& ch : c)
        if (ch == '\n' || ch == '\r') ch = ' ';
      line += "," + quoteCsvField(c);
    }
    log_->append(line);
    cells_[key] = std::move(cells);
  }

 private:
  std::map<std::string, std::vector<std::string>> cells_;
  std::unique_ptr<AppendLog> log_;
};

/// Metric cells -> the numbers the objective needs.
struct MetricColumns {
  std::vector<std::string> headers = metricHeaders();
  std::size_t index(const std::string& name) const {
    for (std::size_t i = 0; i < headers.size(); ++i)
      if (headers[i].substr(0, headers[i].find('[')) == name) return i;
    throw std::logic_error("no metric " + name);
  }
};

double cellNumber(const std::string& s) { return s.empty() ? 0.0 : std::strtod(s.c_str(), nullptr); }

/// Runs (or finds in the cache) every run of a point; returns the cells of each.
std::vector<std::vector<std::string>> evaluateRuns(const PointRuns& pr, RunCache& cache,
                                                   const TuneOptions& o) {
  RolloutJobBuilder builder;
  std::vector<RolloutJob> jobs;
  std::vector<std::size_t> which;
  std::set<std::string> queued;
  for (std::size_t i = 0; i < pr.settings.size(); ++i) {
    if (cache.find(pr.keys[i]) || queued.count(pr.keys[i])) continue;
    queued.insert(pr.keys[i]);
    jobs.push_back(builder.build(pr.settings[i], pr.labels[i]));
    which.push_back(i);
  }
  BatchOptions bo;
  bo.jobs = o.jobs;
  bo.keep_results = false;
  bo.on_done = [&](std::size_t j, const RolloutJob&, const RolloutOutcome& out) {
    cache.add(pr.keys[which[j]], metricCells(out.metrics));
  };
  runBatch(jobs, bo);
  std::vector<std::vector<std::string>> cells;
  for (const auto& k : pr.keys) cells.push_back(*cache.find(k));
  return cells;
}

struct Objective {
  const TuneSpec& spec;
  MetricColumns cols;
  std::vector<std::size_t> metric_cols;
  std::vector<double> weights;
  double penalty = 0.0;
  std::vector<std::vector<double>> m0;  ///< per run: the objective metrics at the initial point

  Objective(const TuneSpec& s) : spec(s) {
    double sum = 0.0;
    for (const auto& [m, w] : s.objective) sum += w;
    for (const auto& [m, w] : s.objective) {
      metric_cols.push_back(cols.index(m));
      weights.push_back(w / sum);  // the initial point's objective is 1
    }
    penalty = s.fall_penalty;
  }
  /// The objective and constraints of a point's run cells (the first call sets m0).
  TuneValue value(const std::vector<std::vector<std::string>>& cells,
                  const std::vector<Settings>& settings) {
    const std::size_t status = cols.index("status"), end = cols.index("end_time");
    if (m0.empty()) {
      for (const auto& c : cells) {
        std::vector<double> v;
        for (std::size_t k : metric_cols) v.push_back(cellNumber(c[k]));
        m0.push_back(v);
      }
    }
    TuneValue out;
    double total = 0.0;
    long falls = 0;
    for (std::size_t r = 0; r < cells.size(); ++r) {
      std::vector<double> v;
      for (std::size_t k : metric_cols) v.push_back(cellNumber(cells[r][k]));
      const bool fell = cells[r][status] != "ok";
      falls += fell;
      const double planned = settings[r].rollout.settle + settings[r].rollout.duration;
      total += calcRunCost(v, m0[r], weights, penalty, fell, 1.0 - cellNumber(cells[r][end]) / planned);
    }
    out.objective = total / static_cast<double>(cells.size());
    for (const auto& [m, max] : spec.constraints) {
      if (m == "fall_rate") {
        out.constraints.push_back(double(falls) / cells.size() - max);
        continue;
      }
      const std::size_t k = cols.index(m);
      double worst = -1e300;
      for (const auto& c : cells) worst = std::max(worst, cellNumber(c[k]));
      out.constraints.push_back(worst - max);
    }
    return out;
  }
};

std::string fmtTime(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%ldm%02lds", long(s) / 60, long(s) % 60);
  return b;
}

}  // namespace

std::string runTuning(const TuneSpec& spec, const fs::path& dir, const TuneOptions& o) {
  const std::string started = nowUtc();
  const auto t0 = std::chrono::steady_clock::now();
  ensureOutputDirectory(dir);
  RunCache cache(dir, "trotlab tune cache v1,spec=" + spec.hash, o.resume);
  const std::shared_ptr<const Model> model = Model::load(spec.base.robot);  // for the run keys
  Objective objective(spec);
  struct Logged {
    TuneStep step;
    std::vector<std::string> labels;
    std::vector<std::vector<std::string>> cells;
  };
  std::vector<Logged> log;
  const bool tty = ::isatty(2) == 1;
  long rollouts = 0;
  auto evaluate = [&](const std::vector<double>& values) {
    const PointRuns pr = pointRuns(spec, *model, values, spec.scenarios, spec.seeds);
    const auto cells = evaluateRuns(pr, cache, o);
    rollouts += static_cast<long>(cells.size());
    log.push_back({TuneStep{}, pr.labels, cells});
    return objective.value(cells, pr.settings);
  };
  auto on_step = [&](const TuneStep& s) {
    log.back().step = s;
    if (tty) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\rtune: evaluation %d of %d, best objective %.5g, %s elapsed\033[K",
                   s.index + 1, spec.tuner.max_evals + 1, s.best, fmtTime(el).c_str());
    }
  };
  const TuneOutcome outcome =
      runTuner(spec.parameters, spec.tuner, spec.constraints.size(), evaluate, on_step);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (tty) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "tune: %zu evaluations, best objective %.5g (evaluation %d), %s\n",
               outcome.steps.size(), outcome.steps[outcome.best].objective,
               outcome.steps[outcome.best].index, outcome.stop.c_str());
  // tune_log.csv and tune_runs.csv.
  std::vector<std::string> h{"eval[-]", "objective[-]", "best[-]", "feasible[-]"};
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    h.push_back(spec.parameters[i].keys.front() + "[" + spec.units[i] + "]");
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    h.push_back("u_" + spec.parameters[i].keys.front() + "[-]");
  for (const auto& [m, max] : spec.constraints) h.push_back("constraint_" + m + "[-]");
  CsvWriter csv(dir / "tune_log.csv", h);
  std::vector<std::string> rh{"eval[-]", "scenario", "seed[-]"};
  for (const auto& x : metricHeaders()) rh.push_back(x);
  CsvWriter runs(dir / "tune_runs.csv", rh);
  for (const auto& l : log) {
    const TuneStep& s = l.step;
    bool feasible = true;
    for (double c : s.value.constraints) feasible = feasible && c <= 0.0;
    std::vector<std::string> c{std::to_string(s.index), formatNumber(s.objective, 9),
                               formatNumber(s.best, 9), feasible ? "1" : "0"};
    for (std::size_t i = 0; i < s.values.size(); ++i) c.push_back(formatValue(spec.parameters[i], s.values[i]));
    for (double u : s.u) c.push_back(formatNumber(u, 9));
    for (double v : s.value.constraints) c.push_back(formatNumber(v, 9));
    csv.rowCells(c);
    for (std::size_t r = 0; r < l.cells.size(); ++r) {
      const std::string& lab = l.labels[r];
      std::vector<std::string> rc{std::to_string(s.index), lab.substr(0, lab.rfind('/')),
                                  lab.substr(lab.rfind('/') + 1)};
      rc.insert(rc.end(), l.cells[r].begin(), l.cells[r].end());
      runs.rowCells(rc);
    }
  }
  csv.commit();
  runs.commit();
  // best.yaml: the tuned tree in the sections rollouts and studies both take.
  const TuneStep& best = outcome.steps[outcome.best];
  const TuneStep& init = outcome.steps.front();
  Settings tuned = spec.base;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    for (const auto& k : spec.parameters[i].keys)
      setSetting(tuned, k + "=" + formatValue(spec.parameters[i], best.values[i]), "parameter");
  std::vector<std::string> sections{"robot", "control_rate", "command", "gait", "trunk", "mapper",
                                    "legs", "ik", "mpc", "plant", "rollout"};
  for (const auto& p : spec.parameters)
    for (const auto& k : p.keys) {
      const std::string top = k.substr(0, k.find('.'));
      if (std::find(sections.begin(), sections.end(), top) == sections.end()) sections.push_back(top);
    }
  writeFileAtomically(dir / "best.yaml",
                      "# trotlab tune: the tuned settings (evaluation " + std::to_string(best.index) +
                          ", objective " + formatNumber(best.objective, 9) +
                          "). trotlab rollout --config best.yaml and the studies take it.\n" +
                          formatProvenance({spec.base.robot}, started,
                                           spec.base.control.mpc.latency != "measured", "") +
                          writeSettingsYaml(tuned, sections));
  // Validation: initial and best on the held-out scenarios and seeds.
  Objective vobj(spec);
  const PointRuns vi = pointRuns(spec, *model, init.values, spec.validation_scenarios, spec.validation_seeds);
  const PointRuns vb = pointRuns(spec, *model, best.values, spec.validation_scenarios, spec.validation_seeds);
  const auto ci = evaluateRuns(vi, cache, o), cb = evaluateRuns(vb, cache, o);
  const double jv_init = vobj.value(ci, vi.settings).objective, jv_best = vobj.value(cb, vb.settings).objective;
  std::vector<std::string> vh{"scenario", "seed[-]", "status_initial", "status_best"};
  for (const auto& [m, w] : spec.objective) {
    const std::string u = objective.cols.headers[objective.cols.index(m)].substr(
        objective.cols.headers[objective.cols.index(m)].find('['));
    vh.push_back(m + "_initial" + u);
    vh.push_back(m + "_best" + u);
  }
  CsvWriter val(dir / "validation.csv", vh);
  std::string text = "validation (held-out scenarios and seeds): objective initial " +
                     formatNumber(jv_init, 5) + ", best " + formatNumber(jv_best, 5) + "\n";
  const std::size_t status = objective.cols.index("status");
  for (std::size_t r = 0; r < ci.size(); ++r) {
    const std::string& lab = vi.labels[r];
    std::vector<std::string> c{lab.substr(0, lab.rfind('/')), lab.substr(lab.rfind('/') + 1),
                               ci[r][status], cb[r][status]};
    text += "  " + lab + ":";
    for (const auto& [m, w] : spec.objective) {
      const std::size_t k = objective.cols.index(m);
      c.push_back(ci[r][k]);
      c.push_back(cb[r][k]);
      text += " " + m + " " + ci[r][k] + " -> " + cb[r][k];
    }
    text += " (" + ci[r][status] + " -> " + cb[r][status] + ")\n";
    val.rowCells(c);
  }
  val.commit();
  renderPlot("tune.gp",
             {{"csv", (dir / "tune_log.csv").string()},
              {"nparams", std::to_string(spec.parameters.size())},
              {"title", "tune " + spec.tuner.algorithm + ": " + std::to_string(outcome.steps.size()) +
                            " evaluations"}},
             dir / "tune.png");
  writeFileAtomically(dir / "settings.yaml",
                      "# trotlab tune settings: the complete spec. Rerun with: trotlab tune "
                      "--config settings.yaml --out DIR\n" +
                          formatProvenance({spec.base.robot}, started,
                                           spec.base.control.mpc.latency != "measured",
                                           "  spec_sha256: \"" + spec.hash + "\"\n") +
                          spec.text);
  std::string summary = "tune " + spec.tuner.algorithm + ": " + std::to_string(outcome.steps.size()) +
                        " evaluations (" + outcome.stop +
                        (spec.constraints.empty() ? ""
                         : outcome.nlopt_constraints ? ", NLopt's constraints"
                                                     : ", constraints as penalties") +
                        "), objective initial " + formatNumber(init.objective, 5) + ", best " +
                        formatNumber(best.objective, 5) + " at evaluation " + std::to_string(best.index) + "\n";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    summary += "  " + joinedText(spec.parameters[i].keys, " = ") + ": " +
               formatValue(spec.parameters[i], init.values[i]) + " -> " +
               formatValue(spec.parameters[i], best.values[i]) + " " + spec.units[i] + "\n";
  }
  summary += text;
  summary += "timing: " + std::to_string(rollouts) + " rollouts in " + formatNumber(wall, 4) +
             " s (" + formatNumber(rollouts / std::max(wall, 1e-9), 4) + " rollouts/s, cached ones included)\n";
  return summary;
}

}  // namespace trotlab
