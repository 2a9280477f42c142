#include "analysis/rollout_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/plot.hpp"
#include "core/csv_writer.hpp"
#include "core/json_writer.hpp"

namespace trotlab {

namespace {
struct Rms {
  double sum = 0.0, max = 0.0;
  long n = 0;
  void add(double v) {
    sum += v * v;
    max = std::max(max, std::abs(v));
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum / n) : 0.0; }
};
}  // namespace

RolloutMetrics calcRolloutMetrics(const RolloutResult& r, double nominal_height, double from,
                                  double to) {
  RolloutMetrics m;
  // A run that ended (fell, or was that short) before the window began is measured over
  // all it ran: never an inverted window, never zeros for want of samples.
  if (to < from) from = r.samples.empty() ? to : r.samples.front().t;
  m.window_start = from;
  m.window_end = to;
  Rms ev, roll, pitch, height, wf, wm;
  double svx = 0.0, svy = 0.0;
  for (const RolloutSample& s : r.samples) {
    if (s.t < from - 1e-12 || s.t > to + 1e-12) continue;
    ev.add((s.v_cmd_H - s.v_H).head<2>().norm());
    roll.add(s.rpy.x());
    pitch.add(s.rpy.y());
    height.add(s.x.p_WB.z() - nominal_height);
    wf.add(s.ctrl.w_l.force.norm());
    wm.add(s.ctrl.w_l.moment.norm());
    svx += s.v_H.x();
    svy += s.v_H.y();
  }
  if (ev.n) {
    m.mean_vx = svx / ev.n;
    m.mean_vy = svy / ev.n;
  }
  m.rms_velocity_error = ev.rms();
  m.max_velocity_error = ev.max;
  m.rms_roll = roll.rms();
  m.max_roll = roll.max;
  m.rms_pitch = pitch.rms();
  m.max_pitch = pitch.max;
  m.rms_height_error = height.rms();
  m.rms_wl_force = wf.rms();
  m.max_wl_force = wf.max;
  m.rms_wl_moment = wm.rms();
  m.max_wl_moment = wm.max;
  std::array<Rms, kNumLegs> apex, mean;
  for (const TouchdownEvent& e : r.touchdowns) {
    if (e.t_touchdown < from - 1e-12 || e.t_touchdown > to + 1e-12) continue;
    apex[e.leg].add(e.error_apex);
    mean[e.leg].add(e.error_mean);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.prediction[leg].touchdowns = static_cast<int>(apex[leg].n);
    m.prediction[leg].rms_apex = apex[leg].rms();
    m.prediction[leg].max_apex = apex[leg].max;
    m.prediction[leg].rms_mean = mean[leg].rms();
  }
  return m;
}

namespace {

void writeTimeSeries(const std::filesystem::path& path, const Model& model,
                     const RolloutResult& r) {
  std::vector<std::string> h{"t[s]",         "gait_t[s]",     "x[m]",           "y[m]",
                             "z[m]",         "roll[rad]",     "pitch[rad]",     "yaw[rad]",
                             "vx[m/s]",      "vy[m/s]",       "vz[m/s]",        "wx[rad/s]",
                             "wy[rad/s]",    "wz[rad/s]",     "cmd_vx_H[m/s]",  "cmd_vy_H[m/s]",
                             "vx_H[m/s]",    "vy_H[m/s]",     "verr_x_H[m/s]",  "verr_y_H[m/s]",
                             "verr[m/s]",    "wd_fx[N]",      "wd_fy[N]",       "wd_fz[N]",
                             "wd_mx[N*m]",   "wd_my[N*m]",    "wd_mz[N*m]",     "wl_fx[N]",
                             "wl_fy[N]",     "wl_fz[N]",      "wl_mx[N*m]",     "wl_my[N*m]",
                             "wl_mz[N*m]",   "push_fx[N]",    "push_fy[N]",     "push_fz[N]"};
  for (auto leg : kLegNames) {
    const std::string l(leg);
    for (const char* c : {"x", "y", "z"}) h.push_back("grf_" + l + "_" + c + "[N]");
    h.push_back("contact_" + l + "[-]");
    h.push_back("stance_" + l + "[-]");
    for (const char* c : {"x", "y", "z"}) h.push_back("fd_" + l + "_" + c + "[N]");
    for (const char* c : {"x", "y"}) h.push_back("foothold_" + l + "_" + c + "[m]");
    for (const char* c : {"x", "y", "z"}) h.push_back("foot_" + l + "_" + c + "[m]");
  }
  const auto labels = model.jointLabels();
  for (const auto& l : labels) h.push_back("q_" + l + "[rad]");
  for (const auto& l : labels) h.push_back("qd_" + l + "[rad/s]");
  for (const auto& l : labels) h.push_back("tau_" + l + "[N*m]");
  for (const auto& l : labels) h.push_back("q_d_" + l + "[rad]");
  CsvWriter csv(path, h);
  std::vector<double> row;
  for (const RolloutSample& s : r.samples) {
    row.clear();
    row.insert(row.end(), {s.t, s.gait_time});
    for (int i = 0; i < 3; ++i) row.push_back(s.x.p_WB[i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.rpy[i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.x.u[3 + i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.x.u[i]);
    row.insert(row.end(), {s.v_cmd_H.x(), s.v_cmd_H.y(), s.v_H.x(), s.v_H.y(),
                           s.v_cmd_H.x() - s.v_H.x(), s.v_cmd_H.y() - s.v_H.y(),
                           (s.v_cmd_H - s.v_H).head<2>().norm()});
    for (int i = 0; i < 3; ++i) row.push_back(s.ctrl.w_d.force[i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.ctrl.w_d.moment[i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.ctrl.w_l.force[i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.ctrl.w_l.moment[i]);
    for (int i = 0; i < 3; ++i) row.push_back(s.push_W[i]);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      for (int i = 0; i < 3; ++i) row.push_back(s.contact[leg].force_W[i]);
      row.push_back(s.contact[leg].active ? 1.0 : 0.0);
      row.push_back(s.ctrl.stance[leg] ? 1.0 : 0.0);
      for (int i = 0; i < 3; ++i) row.push_back(s.ctrl.F_d[leg][i]);
      for (int i = 0; i < 2; ++i) row.push_back(s.ctrl.foothold[leg][i]);
      for (int i = 0; i < 3; ++i) row.push_back(s.ctrl.p_WF[leg][i]);
    }
    for (int j = 0; j < kNumJoints; ++j) row.push_back(s.x.q[j]);
    for (int j = 0; j < kNumJoints; ++j) row.push_back(s.x.u[6 + j]);
    for (int j = 0; j < kNumJoints; ++j) row.push_back(s.tau_applied[j]);
    for (int j = 0; j < kNumJoints; ++j) row.push_back(s.ctrl.q_d[j]);
    csv.row(row);
  }
  csv.commit();
}

void writeTouchdowns(const std::filesystem::path& path, const RolloutResult& r) {
  CsvWriter csv(path, {"leg", "t_liftoff[s]", "t_touchdown[s]", "pred_apex_x[m]",
                       "pred_apex_y[m]", "pred_liftoff_x[m]", "pred_liftoff_y[m]",
                       "actual_x[m]", "actual_y[m]", "actual_z[m]", "error_apex[m]",
                       "error_mean[m]", "error_liftoff[m]"});
  for (const TouchdownEvent& e : r.touchdowns) {
    std::vector<std::string> c{std::string(kLegNames[e.leg])};
    for (double v : {e.t_liftoff, e.t_touchdown, e.predicted_at_apex.x(), e.predicted_at_apex.y(),
                     e.predicted_at_liftoff.x(), e.predicted_at_liftoff.y(), e.actual.x(),
                     e.actual.y(), e.actual.z(), e.error_apex, e.error_mean, e.error_liftoff})
      c.push_back(formatNumber(v, 9));
    csv.rowCells(c);
  }
  csv.commit();
}

void writeMpcLog(const std::filesystem::path& path, const RolloutResult& r) {
  std::vector<std::string> h{"solve_t[s]", "j[-]", "t[s]"};
  const char* names[] = {"roll[rad]", "pitch[rad]", "yaw[rad]", "x[m]", "y[m]", "z[m]",
                         "wx[rad/s]", "wy[rad/s]", "wz[rad/s]", "vx[m/s]", "vy[m/s]", "vz[m/s]"};
  for (const char* n : names) h.push_back(std::string("ref_") + n);
  for (const char* n : names) h.push_back(std::string("pred_") + n);
  CsvWriter csv(path, h);
  std::vector<double> row;
  for (const MpcSolveRecord& rec : r.mpc_solves) {
    for (std::size_t j = 0; j < rec.x_ref.size() && j < rec.x_pred.size(); ++j) {
      row.assign({rec.t, double(j + 1), rec.t + (j + 1) * rec.dt});
      for (int i = 0; i < 12; ++i) row.push_back(rec.x_ref[j][i]);
      for (int i = 0; i < 12; ++i) row.push_back(rec.x_pred[j][i]);
      csv.row(row);
    }
  }
  csv.commit();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

std::string writeRolloutOutputs(const std::filesystem::path& dir, const std::string& prefix,
                                const Model& model, const RolloutResult& r,
                                const RolloutSettings& s, const std::string& controller) {
  const RolloutMetrics m =
      calcRolloutMetrics(r, model.getNominalTrunkHeight(), r.metrics_start, r.end_time);
  writeTimeSeries(dir / (prefix + "rollout.csv"), model, r);
  writeTouchdowns(dir / (prefix + "touchdowns.csv"), r);
  auto num = [](double v) { return formatNumber(v, 6); };
  std::ostringstream y;
  y << "# trotlab rollout summary (SI units)\n";
  y << "robot: " << model.name() << "\n";
  y << "controller: " << controller << "\n";
  y << "status: " << r.status << "\n";
  if (!r.reason.empty()) y << "reason: \"" << r.reason << "\"\n";
  y << "command: {vf: " << num(s.command.v_H.x()) << ", vy: " << num(s.command.v_H.y())
    << ", yaw_rate: " << num(s.command.yaw_rate) << "}\n";
  y << "simulated_time: " << num(r.end_time) << "  # [s] including settle " << num(s.settle)
    << "\n";
  y << "wall_time: " << num(r.wall_time) << "  # [s]\n";
  y << "real_time_factor: " << num(r.wall_time > 0 ? r.end_time / r.wall_time : 0.0) << "\n";
  y << "metrics_window: [" << num(m.window_start) << ", " << num(m.window_end) << "]  # [s]\n";
  y << "mean_vx: " << num(m.mean_vx) << "  # [m/s] horizontal frame\n";
  y << "mean_vy: " << num(m.mean_vy) << "\n";
  y << "velocity_error: {rms: " << num(m.rms_velocity_error)
    << ", max: " << num(m.max_velocity_error) << "}  # [m/s]\n";
  y << "roll: {rms: " << num(m.rms_roll) << ", max: " << num(m.max_roll) << "}  # [rad]\n";
  y << "pitch: {rms: " << num(m.rms_pitch) << ", max: " << num(m.max_pitch) << "}  # [rad]\n";
  y << "height_error_rms: " << num(m.rms_height_error) << "  # [m]\n";
  y << "leg_inertia_wrench: {rms_force: " << num(m.rms_wl_force)
    << ", max_force: " << num(m.max_wl_force) << ", rms_moment: " << num(m.rms_wl_moment)
    << ", max_moment: " << num(m.max_wl_moment) << "}  # [N, N m]\n";
  y << "foothold_prediction_error:  # [m] horizontal, apex prediction (4.3)\n";
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto& p = m.prediction[leg];
    y << "  " << kLegNames[leg] << ": {touchdowns: " << p.touchdowns << ", rms: "
      << num(p.rms_apex) << ", max: " << num(p.max_apex)
      << ", rms_swing_mean: " << num(p.rms_mean) << "}\n";
  }
  if (!r.mpc_solves.empty()) {
    std::vector<double> times;
    long failures = 0, fallbacks = 0, vars = 0;
    for (const auto& rec : r.mpc_solves) {
      times.push_back(rec.solve_time);
      failures += rec.status != QpStatus::Solved;
      fallbacks += rec.fallback;
      vars = std::max<long>(vars, rec.variables);
    }
    y << "mpc: {solves: " << r.mpc_solves.size() << ", failures: " << failures
      << ", fallbacks: " << fallbacks << ", max_variables: " << vars
      << ", solve_time_median: " << num(percentile(times, 0.5))
      << ", solve_time_p99: " << num(percentile(times, 0.99))
      << ", solve_time_max: " << num(percentile(times, 1.0)) << "}  # [s] build + solve\n";
    if (!r.mpc_solves.front().x_ref.empty()) writeMpcLog(dir / (prefix + "mpc.csv"), r);
  }
  if (!r.qp_export.empty()) writeFileAtomically(dir / (prefix + "mpc_qp.json"), r.qp_export);
  y << "torque_clips: " << r.torque_clips << "\n";
  y << "torque_mapper_failures: " << r.mapper_failures << "\n";
  writeFileAtomically(dir / (prefix + "summary.yaml"), y.str());
  std::string pushes;
  for (const Push& p : s.pushes) pushes += (pushes.empty() ? "" : " ") + num(p.start);
  renderPlot("rollout.gp",
             {{"csv", (dir / (prefix + "rollout.csv")).string()},
              {"title", model.name() + " " + controller},
              {"pushes", pushes}},
             dir / (prefix + "rollout.png"));
  return y.str();
}

}  // namespace trotlab
