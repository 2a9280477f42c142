#include "analysis/rollout_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/plot.hpp"
#include "core/csv_writer.hpp"
#include "core/json_writer.hpp"

namespace trotlab {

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
  for (const char* c : {"x", "y", "z"}) h.push_back(std::string("com_") + c + "[m]");
  CsvWriter csv(path, h);
  std::vector<double> row;
  Data data(model);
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
    setState(model, data, s.x);  // the robot CoM, what the MPC predicts
    for (int i = 0; i < 3; ++i) row.push_back(data.p_WC[i]);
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
      row.assign({rec.t, double(j + 1), rec.t_origin + (j + 1) * rec.dt});
      for (int i = 0; i < 12; ++i) row.push_back(rec.x_ref[j][i]);
      for (int i = 0; i < 12; ++i) row.push_back(rec.x_pred[j][i]);
      csv.row(row);
    }
  }
  csv.commit();
}

}  // namespace

bool hasMpcLog(const RolloutResult& r) {
  return !r.mpc_solves.empty() && !r.mpc_solves.front().x_ref.empty();
}

std::string writeRolloutOutputs(const std::filesystem::path& dir, const std::string& prefix,
                                const Model& model, const RolloutResult& r,
                                const RolloutMetrics& m, const RolloutSettings& s,
                                const std::string& controller) {
  writeTimeSeries(dir / (prefix + "rollout.csv"), model, r);
  writeTouchdowns(dir / (prefix + "touchdowns.csv"), r);
  if (hasMpcLog(r)) {
    writeMpcLog(dir / (prefix + "mpc.csv"), r);
  }
  if (!r.qp_export.empty()) writeFileAtomically(dir / (prefix + "mpc_qp.json"), r.qp_export);
  auto num = [](double v) { return formatNumber(v, 6); };
  std::ostringstream y;
  y << "# trotlab rollout summary: the run's metrics (SI units; the metrics window excludes\n"
       "# the settle and ramp time). Marked (this machine): timings, not reproducible.\n";
  y << "robot: " << model.name() << "\n";
  y << "controller: \"" << controller << "\"\n";
  y << "command: {vf: " << num(s.command.v_H.x()) << ", vy: " << num(s.command.v_H.y())
    << ", yaw_rate: " << num(s.command.yaw_rate) << "}  # [m/s, m/s, rad/s]\n";
  y << formatMetricsYaml(m);
  writeFileAtomically(dir / (prefix + "summary.yaml"), y.str());
  std::string pushes;
  for (const Push& p : s.pushes) pushes += (pushes.empty() ? "" : " ") + num(p.start);
  const std::string status = m.fell() ? std::string(toString(m.status)) + " at " +
                                             formatNumber(m.end_time, 4) + " s"
                                       : std::string(toString(m.status));
  // Configuration switches: where the samples' configuration changes ("T NAME" pairs).
  // With switches, the first configuration is labelled at the start as well.
  std::string switches;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    if (r.samples[i].configuration != r.samples[i - 1].configuration) {
      switches += (switches.empty() ? "" : " ") + num(r.samples[i].t) + " " +
                  r.samples[i].configuration;
    }
  }
  if (!switches.empty()) {
    switches = num(r.samples.front().t) + " " + r.samples.front().configuration + " " + switches;
  }
  renderPlot("rollout.gp",
             {{"csv", (dir / (prefix + "rollout.csv")).string()},
              {"title", model.name() + " " + controller + ": " + status},
              {"pushes", pushes},
              {"switches", switches},
              {"fall", m.fell() ? formatNumber(m.end_time, 6) : ""}},
             dir / (prefix + "rollout.png"));
  if (hasMpcLog(r)) {
    // One solve against what happened: the first solve at or after the middle of the
    // metrics window (plots/mpc_prediction.gp takes any other solve time).
    const double middle = 0.5 * (m.window_start + m.window_end);
    double solve = r.mpc_solves.back().t;
    for (const MpcSolveRecord& rec : r.mpc_solves) {
      if (rec.t >= middle - 1e-9 && !rec.x_pred.empty()) {
        solve = rec.t;
        break;
      }
    }
    renderPlot("mpc_prediction.gp",
               {{"csv", (dir / (prefix + "mpc.csv")).string()},
                {"rollout", (dir / (prefix + "rollout.csv")).string()},
                {"solve", num(solve)},
                {"title", model.name() + " " + controller}},
               dir / (prefix + "mpc_prediction.png"));
  }
  return y.str();
}

}  // namespace trotlab
