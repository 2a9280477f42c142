#include "analysis/rollout_metrics.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/json_writer.hpp"

namespace trotlab {

namespace {

/// Signed mean, RMS and max |.| of a series.
struct Stats {
  double sum = 0.0, sum2 = 0.0, max = 0.0;
  long n = 0;
  void add(double v) {
    sum += v;
    sum2 += v * v;
    max = std::max(max, std::abs(v));
    ++n;
  }
  double mean() const { return n ? sum / n : 0.0; }
  double rms() const { return n ? std::sqrt(sum2 / n) : 0.0; }
};

/// The q-quantile by the nearest rank (no interpolation: the value of one solve).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
}

struct HeaderCollector {
  bool outcome, compute;
  std::vector<std::string> out;
  bool want(MetricKind k) const { return k == MetricKind::Outcome ? outcome : compute; }
  void word(const char* name, const std::string&, const char*) {
    if (outcome) out.push_back(name);
  }
  void number(const char* name, const char* unit, double, const char*, MetricKind k, bool) {
    if (want(k)) out.push_back(std::string(name) + "[" + unit + "]");
  }
  void count(const char* name, long, const char*, MetricKind k) {
    if (want(k)) out.push_back(std::string(name) + "[-]");
  }
};

struct CellCollector {
  bool outcome, compute;
  std::vector<std::string> out;
  bool want(MetricKind k) const { return k == MetricKind::Outcome ? outcome : compute; }
  void word(const char*, const std::string& v, const char*) {
    if (outcome) out.push_back(v);
  }
  void number(const char*, const char*, double v, const char*, MetricKind k, bool present) {
    if (want(k)) out.push_back(present ? formatNumber(v, 6) : "");
  }
  void count(const char*, long v, const char*, MetricKind k) {
    if (want(k)) out.push_back(std::to_string(v));
  }
};

struct YamlCollector {
  std::string out;
  void word(const char* name, const std::string& v, const char* doc) {
    const bool plain = !v.empty() && std::all_of(v.begin(), v.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    std::string q = "\"";
    for (char c : v) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    out += std::string(name) + ": " + (plain ? v : q + "\"") + "  # " + doc + "\n";
  }
  void number(const char* name, const char* unit, double v, const char* doc, MetricKind k,
              bool present) {
    out += std::string(name) + ": " + (present ? formatNumber(v, 6) : "~") + "  # [" + unit +
           "] " + doc + (k == MetricKind::Compute ? " (this machine)" : "") + "\n";
  }
  void count(const char* name, long v, const char* doc, MetricKind k) {
    out += std::string(name) + ": " + std::to_string(v) + "  # " + doc +
           (k == MetricKind::Compute ? " (this machine)" : "") + "\n";
  }
};

}  // namespace

RolloutMetrics calcRolloutMetrics(const RolloutResult& r, double nominal_height, double from,
                                  double to, double mpc_rate) {
  RolloutMetrics m;
  m.status = r.status;
  m.reason = r.reason;
  m.end_time = r.end_time;
  // A run that ended (fell, or was that short) before the window began is measured over
  // all it ran: never an inverted window, never zeros for want of samples.
  if (to < from) from = r.samples.empty() ? to : r.samples.front().t;
  m.window_start = from;
  m.window_end = to;
  if (!r.samples.empty()) {
    m.distance = (r.samples.back().x.p_WB - r.samples.front().x.p_WB).head<2>().norm();
  }
  Stats ex, ey, eyaw, ev, roll, pitch, height, wf, wm, vx, vy;
  for (const RolloutSample& s : r.samples) {
    if (s.t < from - 1e-12 || s.t > to + 1e-12) continue;
    const Vec3 e = s.v_cmd_H - s.v_H;
    ex.add(e.x());
    ey.add(e.y());
    eyaw.add(s.yaw_rate_cmd - s.x.u[2]);
    ev.add(e.head<2>().norm());
    roll.add(s.rpy.x());
    pitch.add(s.rpy.y());
    height.add(s.x.p_WB.z() - nominal_height);
    wf.add(s.ctrl.w_l.force.norm());
    wm.add(s.ctrl.w_l.moment.norm());
    vx.add(s.v_H.x());
    vy.add(s.v_H.y());
  }
  m.mean_vx = vx.mean();
  m.mean_vy = vy.mean();
  m.mean_verr_x = ex.mean(), m.rms_verr_x = ex.rms(), m.max_verr_x = ex.max;
  m.mean_verr_y = ey.mean(), m.rms_verr_y = ey.rms(), m.max_verr_y = ey.max;
  m.mean_verr_yaw_rate = eyaw.mean(), m.rms_verr_yaw_rate = eyaw.rms();
  m.max_verr_yaw_rate = eyaw.max;
  m.mean_verr = ev.mean(), m.rms_verr = ev.rms(), m.max_verr = ev.max;
  m.rms_roll = roll.rms(), m.max_roll = roll.max;
  m.rms_pitch = pitch.rms(), m.max_pitch = pitch.max;
  m.rms_height_error = height.rms(), m.max_height_error = height.max;
  m.rms_wl_force = wf.rms(), m.max_wl_force = wf.max;
  m.rms_wl_moment = wm.rms(), m.max_wl_moment = wm.max;
  std::array<Stats, kNumLegs> apex, mean;
  Stats all;
  for (const TouchdownEvent& e : r.touchdowns) {
    if (e.t_touchdown < from - 1e-12 || e.t_touchdown > to + 1e-12) continue;
    apex[e.leg].add(e.error_apex);
    mean[e.leg].add(e.error_mean);
    all.add(e.error_apex);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.prediction[leg] = {apex[leg].n, apex[leg].rms(), apex[leg].max, mean[leg].rms()};
  }
  Stats all_mean;
  for (const auto& s : mean) {
    all_mean.sum2 += s.sum2;
    all_mean.n += s.n;
  }
  m.prediction_all = {all.n, all.rms(), all.max, all_mean.rms()};
  m.torque_clips = r.torque_clips;
  m.mapper_failures = r.mapper_failures;
  std::vector<double> times;
  for (const MpcSolveRecord& rec : r.mpc_solves) {
    times.push_back(rec.solve_time);
    m.mpc_failures += rec.status != QpStatus::Solved;
    if (mpc_rate > 0.0 && rec.solve_time > 1.0 / mpc_rate) ++m.mpc_overruns;
  }
  m.mpc_solves = static_cast<long>(times.size());
  m.mpc_solve_time_median = quantile(times, 0.5);
  m.mpc_solve_time_p99 = quantile(times, 0.99);
  m.mpc_solve_time_max = quantile(times, 1.0);
  m.wall_time = r.wall_time;
  m.real_time_factor = r.wall_time > 0.0 ? r.end_time / r.wall_time : 0.0;
  m.plant_time = r.plant_time;
  m.plant_real_time_factor = r.plant_time > 0.0 ? r.end_time / r.plant_time : 0.0;
  return m;
}

RolloutMetrics calcRolloutMetrics(const RolloutResult& r, double nominal_height,
                                  double mpc_rate) {
  return calcRolloutMetrics(r, nominal_height, r.metrics_start, r.end_time, mpc_rate);
}

std::vector<std::string> metricHeaders(bool outcome, bool compute) {
  HeaderCollector c{outcome, compute, {}};
  RolloutMetrics().visit(c);
  return c.out;
}

std::vector<std::string> metricCells(const RolloutMetrics& m, bool outcome, bool compute) {
  CellCollector c{outcome, compute, {}};
  m.visit(c);
  return c.out;
}

std::string formatMetricsYaml(const RolloutMetrics& m) {
  YamlCollector c;
  m.visit(c);
  return c.out;
}

}  // namespace trotlab
