#include "analysis/leg_inertia.hpp"

#include <cmath>
#include <cstdio>

#include "control/gait/swing.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "core/progress.hpp"

namespace trotlab {

std::vector<LegInertiaSample> runLegInertia(const Model& model, const LegInertiaSettings& s,
                                            const GaitSequence& sequence) {
  const GaitSchedule gait(sequence, s.gait.step_frequency, s.gait.duty_factor);
  const Vec3 v_H(s.forward_velocity, s.lateral_velocity, 0.0);
  const long n = static_cast<long>(std::llround(s.cycles * gait.getPeriod() * s.rate));
  const double height = model.getNominalTrunkHeight();
  Data data(model);
  RobotState x;
  const Vec12 q_nom = model.getNominalJointAngles();
  Vec12 q_prev = q_nom;
  std::vector<LegInertiaSample> out;
  out.reserve(n);
  Progress progress("leg-inertia " + model.name(), n);
  for (long k = 0; k < n; ++k) {
    LegInertiaSample smp;
    smp.t = k / s.rate;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const FootReference ref = calcFootReference(gait, s.gait.step_height, leg, smp.t,
                                                  model.getNominalFootPositions()[leg], v_H);
      JointReference jr;
      try {
        jr = calcJointReference(model.legKinematics(leg), leg, ref, q_prev.segment<3>(3 * leg),
                                q_nom.segment<3>(3 * leg));
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " at t = " + fmt(smp.t) +
                         " s; lower the velocity or the step height");
      }
      smp.phase[leg] = ref.phase;
      smp.q_d.segment<3>(3 * leg) = jr.q;
      smp.qd_d.segment<3>(3 * leg) = jr.qd;
      smp.qdd_d.segment<3>(3 * leg) = jr.qdd;
    }
    q_prev = smp.q_d;
    // Trunk level at the nominal height, moving at the commanded velocity.
    x.p_WB = Vec3(v_H.x() * smp.t, v_H.y() * smp.t, height);
    x.q = smp.q_d;
    x.u.setZero();
    x.u.segment<3>(3) = v_H;
    x.u.tail<12>() = smp.qd_d;
    smp.p_WB = x.p_WB;
    setState(model, data, x);
    calcMassMatrix(model, data);
    smp.w_l = calcLegInertiaWrench(model, data, smp.qdd_d);  // (5.26)
    out.push_back(smp);
    progress.update(k + 1);
  }
  progress.finish();
  return out;
}

LegInertiaSummary summarizeLegInertia(const Model& model,
                                      const std::vector<LegInertiaSample>& samples) {
  LegInertiaSummary r;
  r.robot = model.name();
  r.total_mass = model.getTotalMass();
  r.legs_mass = model.getLegsMass();
  r.mg = r.total_mass * kGravity;
  r.reference_moment = r.mg * model.getHalfTrunkLength();
  double sf = 0.0, sm = 0.0;
  for (const auto& smp : samples) {
    const double f = smp.w_l.force.norm(), m = smp.w_l.moment.norm();
    sf += f * f;
    sm += m * m;
    r.peak_force = std::max(r.peak_force, f);
    r.peak_moment = std::max(r.peak_moment, m);
  }
  if (!samples.empty()) {
    r.rms_force = std::sqrt(sf / samples.size());
    r.rms_moment = std::sqrt(sm / samples.size());
  }
  return r;
}

void writeLegInertiaCsv(const Model& model, const std::vector<LegInertiaSample>& samples,
                        const std::filesystem::path& path) {
  std::vector<std::string> header{"t[s]", "base_x[m]", "base_y[m]"};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    header.push_back("swing_" + std::string(kLegNames[leg]) + "[-]");
    header.push_back("phase_" + std::string(kLegNames[leg]) + "[-]");
  }
  const auto labels = model.jointLabels();
  for (const auto& l : labels) header.push_back("q_d_" + l + "[rad]");
  for (const auto& l : labels) header.push_back("qd_d_" + l + "[rad/s]");
  for (const auto& l : labels) header.push_back("qdd_d_" + l + "[rad/s^2]");
  for (const char* c : {"fx", "fy", "fz"}) header.push_back(std::string("wl_") + c + "[N]");
  for (const char* c : {"mx", "my", "mz"}) header.push_back(std::string("wl_") + c + "[N*m]");
  header.insert(header.end(), {"wl_force_norm[N]", "wl_moment_norm[N*m]", "mg[N]",
                               "mg_half_length[N*m]"});
  const LegInertiaSummary ref = summarizeLegInertia(model, {});
  CsvWriter csv(path, header);
  std::vector<double> row;
  for (const auto& smp : samples) {
    row.clear();
    row.push_back(smp.t);
    row.push_back(smp.p_WB.x());
    row.push_back(smp.p_WB.y());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      row.push_back(smp.phase[leg].swing ? 1.0 : 0.0);
      row.push_back(smp.phase[leg].progress);
    }
    for (const Vec12* v : {&smp.q_d, &smp.qd_d, &smp.qdd_d})
      for (int j = 0; j < kNumJoints; ++j) row.push_back((*v)[j]);
    for (int i = 0; i < 3; ++i) row.push_back(smp.w_l.force[i]);
    for (int i = 0; i < 3; ++i) row.push_back(smp.w_l.moment[i]);
    row.insert(row.end(), {smp.w_l.force.norm(), smp.w_l.moment.norm(), ref.mg,
                           ref.reference_moment});
    csv.row(row);
  }
  csv.commit();
}

std::string writeLegInertiaSummary(const std::vector<LegInertiaSummary>& rows,
                                   const std::filesystem::path& path) {
  CsvWriter csv(path, {"robot", "total_mass[kg]", "legs_mass[kg]", "legs_mass_ratio[-]", "mg[N]",
                       "ref_moment[N*m]", "rms_force[N]", "peak_force[N]", "rms_force_mg[-]",
                       "peak_force_mg[-]", "rms_moment[N*m]", "peak_moment[N*m]",
                       "rms_moment_ref[-]", "peak_moment_ref[-]"});
  std::string text;
  char line[512];
  std::snprintf(line, sizeof line, "%-10s %8s %7s %9s %9s %8s %8s %10s %10s %8s %8s\n", "robot",
                "mass[kg]", "legs[-]", "rmsF[N]", "peakF[N]", "rmsF/mg", "peakF/mg",
                "rmsM[N*m]", "peakM[N*m]", "rmsM/ref", "peakM/ref");
  text += line;
  for (const auto& r : rows) {
    const double ratio = r.legs_mass / r.total_mass;
    csv.rowCells({r.robot, formatNumber(r.total_mass, 9), formatNumber(r.legs_mass, 9),
                  formatNumber(ratio, 9), formatNumber(r.mg, 9),
                  formatNumber(r.reference_moment, 9), formatNumber(r.rms_force, 9),
                  formatNumber(r.peak_force, 9), formatNumber(r.rms_force / r.mg, 9),
                  formatNumber(r.peak_force / r.mg, 9), formatNumber(r.rms_moment, 9),
                  formatNumber(r.peak_moment, 9),
                  formatNumber(r.rms_moment / r.reference_moment, 9),
                  formatNumber(r.peak_moment / r.reference_moment, 9)});
    std::snprintf(line, sizeof line,
                  "%-10s %8.2f %7.3f %9.2f %9.2f %8.4f %8.4f %10.2f %10.2f %8.4f %8.4f\n",
                  r.robot.c_str(), r.total_mass, ratio, r.rms_force, r.peak_force,
                  r.rms_force / r.mg, r.peak_force / r.mg, r.rms_moment, r.peak_moment,
                  r.rms_moment / r.reference_moment, r.peak_moment / r.reference_moment);
    text += line;
  }
  csv.commit();
  return text;
}

}  // namespace trotlab
