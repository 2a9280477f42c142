#include "analysis/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "analysis/settings_file.hpp"
#include "core/atomic_file.hpp"
#include "core/csv_table.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/json_writer.hpp"
#include "models/model.hpp"
#include "sim/rollout.hpp"
#include "terrain/heightmap.hpp"
#include "terrain/terrain.hpp"

namespace trotlab {

namespace {

/// A JSON array of numbers with a fixed number of decimals (trailing zeros dropped):
/// positions to 0.1 mm are plenty for a picture and keep the file small.
class NumberArray {
 public:
  explicit NumberArray(int decimals) : decimals_(decimals) {}
  void add(double x) {
    if (!text_.empty()) text_ += ',';
    if (!std::isfinite(x)) {
      text_ += "null";
      return;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals_, x);
    std::string s(buf);
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    text_ += s;
  }
  void add(const Vec3& v) {
    for (int i = 0; i < 3; ++i) add(v[i]);
  }
  std::string str() const { return "[" + text_ + "]"; }

 private:
  int decimals_;
  std::string text_;
};

std::string jsonText(const std::string& s) {
  JsonWriter w;
  w.value(s);
  std::string t = w.str();
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return t;
}

std::filesystem::path runFile(const ReplayRun& run, const std::string& name) {
  return run.dir / (run.prefix + name);
}

std::string replaceOnce(std::string text, const std::string& marker, const std::string& with,
                        const std::string& where) {
  const auto at = text.find(marker);
  if (at == std::string::npos) throw InputError(where + " has no " + marker + " marker");
  text.replace(at, marker.size(), with);
  return text;
}

/// "</script" inside embedded text would end the script element early.
std::string escapeScriptEnd(std::string s) {
  for (std::size_t at = 0; (at = s.find("</", at)) != std::string::npos; at += 3)
    s.replace(at, 2, "<\\/");
  return s;
}

/// The equivalent box of a body's inertia: the solid box of the same mass and principal
/// moments (I_1 = m (b^2 + c^2) / 12, ...), along the principal axes, centred at the CoM.
BoxShape calcEquivalentBox(const MassProps& body) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(body.inertia_com);
  const Vec3 I = es.eigenvalues();
  Mat3 R = es.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) *= -1.0;  // a rotation
  const double m = std::max(body.mass, 1e-9);
  BoxShape box;
  box.size = Vec3(6.0 * (I.y() + I.z() - I.x()) / m, 6.0 * (I.x() + I.z() - I.y()) / m,
                  6.0 * (I.x() + I.y() - I.z()) / m);
  for (int i = 0; i < 3; ++i) box.size[i] = std::sqrt(std::max(box.size[i], 1e-6));
  box.X_BG.linear() = R;
  box.X_BG.translation() = body.com;
  return box;
}

/// The configuration switches "C2@3.0" as [time, name] pairs.
std::string formatSwitches(const std::vector<std::string>& switches) {
  std::string out = "[";
  for (const std::string& s : switches) {
    const auto at = s.find('@');
    if (at == std::string::npos) continue;
    char* end = nullptr;
    const std::string time = s.substr(at + 1);
    const double t = std::strtod(time.c_str(), &end);
    if (time.empty() || *end != '\0' || !std::isfinite(t)) {
      throw InputError("replay: switch '" + s + "' is not CONFIG@TIME");
    }
    if (out.size() > 1) out += ',';
    out += "{\"t\":" + formatShortestNumber(t) + ",\"name\":" + jsonText(s.substr(0, at)) + "}";
  }
  return out + "]";
}

std::string formatPushes(const std::vector<std::string>& pushes) {
  std::string out = "[";
  for (const std::string& text : pushes) {
    const Push p = parsePush(text);
    if (out.size() > 1) out += ',';
    out += "{\"start\":" + formatShortestNumber(p.start) +
           ",\"duration\":" + formatShortestNumber(p.duration) +
           ",\"force\":" + formatShortestNumber(p.magnitude) + ",\"text\":" + jsonText(text) +
           "}";
  }
  return out + "]";
}

std::string formatTerrain(const Terrain& terrain, double x0, double x1, double y0, double y1) {
  if (dynamic_cast<const FlatTerrain*>(&terrain) != nullptr) {
    NumberArray z(4);
    z.add(terrain.findHeight(0.0, 0.0));
    return "{\"flat\":true,\"z\":" + z.str().substr(1, z.str().size() - 2) +
           ",\"x0\":" + formatShortestNumber(x0) + ",\"x1\":" + formatShortestNumber(x1) +
           ",\"y0\":" + formatShortestNumber(y0) + ",\"y1\":" + formatShortestNumber(y1) + "}";
  }
  // A heightmap (a scenario) is shown whole where it lies within reach of the path.
  if (const auto* map = dynamic_cast<const HeightMap*>(&terrain)) {
    const double reach = 4.0;  // [m]
    x0 = std::max(std::min(x0, map->x0()), x0 - reach);
    x1 = std::min(std::max(x1, map->xLast()), x1 + reach);
    y0 = std::max(std::min(y0, map->y0()), y0 - reach);
    y1 = std::min(std::max(y1, map->yLast()), y1 + reach);
  }
  double h = 0.02;  // [m] the scenarios' cell size
  auto count = [&](double a, double b) { return static_cast<long>(std::ceil((b - a) / h)) + 1; };
  while (count(x0, x1) * count(y0, y1) > 250000) h *= 1.25;
  const long nx = count(x0, x1), ny = count(y0, y1);
  NumberArray z(4);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) z.add(terrain.findHeight(x0 + i * h, y0 + j * h));
  return "{\"flat\":false,\"x0\":" + formatShortestNumber(x0) + ",\"y0\":" +
         formatShortestNumber(y0) + ",\"h\":" + formatShortestNumber(h) +
         ",\"nx\":" + std::to_string(nx) + ",\"ny\":" + std::to_string(ny) +
         ",\"z\":" + z.str() + "}";
}

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string readScalar(const YAML::Node& n, const char* key) {
  if (!n.IsMap() || !n[key] || !n[key].IsScalar()) return "";
  const std::string s = n[key].Scalar();
  return s == "~" ? "" : s;
}

}  // namespace

std::string formatReplayHtml(const ReplayRun& run, const Model& model, const Terrain& terrain,
                             const ReplaySettings& settings) {
  const std::filesystem::path settings_path = runFile(run, "settings.yaml");
  const std::string settings_text = readInputFile(findReadablePath(settings_path), "replay", kMaxConfigBytes);
  Settings st;
  readSettingsFile(findReadablePath(settings_path), "replay", kRolloutSections, "rollout", st);
  const std::filesystem::path summary_path = runFile(run, "summary.yaml");
  const std::string summary_text = readInputFile(findReadablePath(summary_path), "replay", kMaxConfigBytes);
  const YAML::Node summary = loadYamlFile(findReadablePath(summary_path), "replay");

  // Frames: the run's samples thinned to the replay's frame rate.
  const CsvTable ro = CsvTable::read(runFile(run, "rollout.csv"), "replay");
  if (ro.rows() < 2) {
    throw InputError("replay: '" + runFile(run, "rollout.csv").string() +
                     "' has fewer than 2 samples");
  }
  const int c_t = ro.getColumn("t[s]");
  const double period = ro.getNumber(1, c_t) - ro.getNumber(0, c_t);
  if (!(period > 0.0)) {
    throw InputError("replay: '" + runFile(run, "rollout.csv").string() +
                     "': the times t[s] do not increase");
  }
  const std::size_t step =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(1.0 / settings.frame_rate / period)));
  int c_base[6];
  const char* base_names[] = {"x[m]", "y[m]", "z[m]", "roll[rad]", "pitch[rad]", "yaw[rad]"};
  for (int i = 0; i < 6; ++i) c_base[i] = ro.getColumn(base_names[i]);
  const auto labels = model.jointLabels();
  std::vector<int> c_q;
  for (const auto& l : labels) c_q.push_back(ro.getColumn("q_" + l + "[rad]"));
  struct LegColumns {
    int grf[3], contact, stance, foothold[2];
  };
  std::array<LegColumns, kNumLegs> c_leg;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const std::string l(kLegNames[leg]);
    const char* xyz[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) c_leg[leg].grf[i] = ro.getColumn("grf_" + l + "_" + xyz[i] + "[N]");
    c_leg[leg].contact = ro.getColumn("contact_" + l + "[-]");
    c_leg[leg].stance = ro.getColumn("stance_" + l + "[-]");
    for (int i = 0; i < 2; ++i)
      c_leg[leg].foothold[i] = ro.getColumn("foothold_" + l + "_" + xyz[i] + "[m]");
  }
  int c_push[3];
  for (int i = 0; i < 3; ++i)
    c_push[i] = ro.getColumn(std::string("push_f") + "xyz"[i] + "[N]");

  // Every row is checked, not only the frames kept: times increase, the columns read hold
  // numbers (a predicted foothold may be empty: none).
  for (std::size_t r = 0; r < ro.rows(); ++r) {
    if (r > 0 && !(ro.getNumber(r, c_t) > ro.getNumber(r - 1, c_t))) {
      throw InputError("replay: '" + runFile(run, "rollout.csv").string() + "' line " +
                       std::to_string(r + 2) + ": t[s] does not increase");
    }
    for (int c : c_base) ro.getNumber(r, c);
    for (int c : c_q) ro.getNumber(r, c);
    for (const LegColumns& l : c_leg) {
      for (int c : l.grf) ro.getNumber(r, c);
      ro.getNumber(r, l.contact);
      ro.getNumber(r, l.stance);
      for (int c : l.foothold) ro.getNumberOr(r, c, 0.0);
    }
    for (int c : c_push) ro.getNumber(r, c);
  }
  Data data(model);
  NumberArray t(4), base(4), quat(5), legs(4), com(4), grf(1), contact(0), stance(0),
      foothold(4), push(1);
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_min = x_min,
         y_max = -x_min;
  std::size_t frames = 0;
  for (std::size_t r = 0; r < ro.rows(); r += step, ++frames) {
    t.add(ro.getNumber(r, c_t));
    RobotState x;
    x.p_WB = Vec3(ro.getNumber(r, c_base[0]), ro.getNumber(r, c_base[1]), ro.getNumber(r, c_base[2]));
    const Mat3 R_WB = (Eigen::AngleAxisd(ro.getNumber(r, c_base[5]), Vec3::UnitZ()) *
                       Eigen::AngleAxisd(ro.getNumber(r, c_base[4]), Vec3::UnitY()) *
                       Eigen::AngleAxisd(ro.getNumber(r, c_base[3]), Vec3::UnitX()))
                          .toRotationMatrix();
    x.quat_WB = Quat(R_WB).normalized();
    for (int j = 0; j < kNumJoints; ++j) x.q[j] = ro.getNumber(r, c_q[j]);
    base.add(x.p_WB);
    for (double c : {x.quat_WB.w(), x.quat_WB.x(), x.quat_WB.y(), x.quat_WB.z()}) quat.add(c);
    x_min = std::min(x_min, x.p_WB.x());
    x_max = std::max(x_max, x.p_WB.x());
    y_min = std::min(y_min, x.p_WB.y());
    y_max = std::max(y_max, x.p_WB.y());
    // The leg as a chain of points: HAA, HFE and KFE joint origins, then the foot centre.
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegFrames f = model.legKinematics(leg).calcLegFrames(x.q.segment<3>(3 * leg));
      for (const Vec3& p_B : f.o_B) legs.add(x.p_WB + R_WB * p_B);
      legs.add(x.p_WB + R_WB * f.p_BF);
      for (int i = 0; i < 3; ++i) grf.add(ro.getNumber(r, c_leg[leg].grf[i]));
      contact.add(ro.getNumber(r, c_leg[leg].contact));
      stance.add(ro.getNumber(r, c_leg[leg].stance));
      const double fx = ro.getNumberOr(r, c_leg[leg].foothold[0], std::nan(""));
      const double fy = ro.getNumberOr(r, c_leg[leg].foothold[1], std::nan(""));
      foothold.add(fx);
      foothold.add(fy);
      foothold.add(std::isfinite(fx) && std::isfinite(fy) ? terrain.findHeight(fx, fy) : fx);
    }
    setState(model, data, x);
    com.add(data.p_WC);
    for (int i = 0; i < 3; ++i) push.add(ro.getNumber(r, c_push[i]));
  }

  // Touchdowns: where each foot landed and where it was predicted (at the swing apex).
  const CsvTable td = CsvTable::read(runFile(run, "touchdowns.csv"), "replay");
  std::string touchdowns = "[";
  if (td.rows() > 0) {
    const int c_leg_name = td.getColumn("leg");
    const int c_td = td.getColumn("t_touchdown[s]");
    const int c_act[3] = {td.getColumn("actual_x[m]"), td.getColumn("actual_y[m]"),
                          td.getColumn("actual_z[m]")};
    const int c_pred[2] = {td.getColumn("pred_apex_x[m]"), td.getColumn("pred_apex_y[m]")};
    const int c_err = td.getColumn("error_apex[m]");
    for (std::size_t r = 0; r < td.rows(); ++r) {
      int leg = -1;
      for (int k = 0; k < kNumLegs; ++k)
        if (td.getCell(r, c_leg_name) == kLegNames[k]) leg = k;
      if (leg < 0) continue;
      NumberArray e(4);
      e.add(leg);
      e.add(td.getNumber(r, c_td));
      for (int c : c_act) e.add(td.getNumber(r, c));
      const double px = td.getNumberOr(r, c_pred[0], std::nan(""));
      const double py = td.getNumberOr(r, c_pred[1], std::nan(""));
      e.add(px);
      e.add(py);
      e.add(std::isfinite(px) && std::isfinite(py) ? terrain.findHeight(px, py) : px);
      e.add(td.getNumberOr(r, c_err, std::nan("")));
      if (touchdowns.size() > 1) touchdowns += ',';
      touchdowns += e.str();
    }
  }
  touchdowns += "]";

  // The MPC's predicted CoM trajectories, one per solve (when the run logged them).
  std::string mpc = "[";
  if (run.read_mpc && std::filesystem::exists(findReadablePath(runFile(run, "mpc.csv")))) {
    const CsvTable m = CsvTable::read(runFile(run, "mpc.csv"), "replay");
    const int c_solve = m.getColumn("solve_t[s]");
    const int c_pred[3] = {m.getColumn("pred_x[m]"), m.getColumn("pred_y[m]"),
                           m.getColumn("pred_z[m]")};
    std::size_t r = 0;
    while (r < m.rows()) {
      const std::string& solve = m.getCell(r, c_solve);
      const double solve_t = m.getNumber(r, c_solve);
      NumberArray pts(4);
      for (; r < m.rows() && m.getCell(r, c_solve) == solve; ++r)
        for (int c : c_pred) pts.add(m.getNumber(r, c));
      if (mpc.size() > 1) mpc += ',';
      mpc += "{\"t\":" + formatShortestNumber(solve_t) + ",\"p\":" + pts.str() + "}";
    }
  }
  mpc += "]";

  // Shapes: the trunk as the box of its inertia, legs as capsules through the joints.
  const RobotDescription& desc = model.description();
  std::vector<BoxShape> boxes = desc.trunk_boxes;
  const bool from_urdf = !boxes.empty();
  if (!from_urdf) boxes.push_back(calcEquivalentBox(desc.trunk));
  NumberArray trunk_boxes(5), foot_radius(4);
  for (const BoxShape& b : boxes) {
    const Quat q(b.X_BG.linear());
    trunk_boxes.add(b.X_BG.translation());
    for (double c : {q.w(), q.x(), q.y(), q.z()}) trunk_boxes.add(c);
    trunk_boxes.add(b.size);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) foot_radius.add(desc.legs[leg].foot_radius);

  const double margin = 1.0;  // [m] terrain shown around the path
  const std::string status = readScalar(summary, "status");
  JsonWriter meta;
  meta.beginObject()
      .key("robot").value(model.name())
      .key("controller").value(readScalar(summary, "controller"))
      .key("status").value(status)
      .key("reason").value(readScalar(summary, "reason"))
      .key("fall_time").value(readScalar(summary, "fall_time"))
      .key("end_time").value(readScalar(summary, "end_time"))
      .key("run").value((run.dir / run.prefix).string())
      .key("settings").value(settings_text)
      .key("summary").value(summary_text)
      .key("weight").value(model.getTotalMass() * kGravity)
      .key("nominal_height").value(model.getNominalTrunkHeight())
      .endObject();
  std::string d = "{\"meta\":" + meta.str();
  d += ",\"frames\":" + std::to_string(frames) + ",\"t\":" + t.str() + ",\"base\":" + base.str() +
       ",\"quat\":" + quat.str() + ",\"legs\":" + legs.str() + ",\"com\":" + com.str() +
       ",\"grf\":" + grf.str() + ",\"contact\":" + contact.str() + ",\"stance\":" +
       stance.str() + ",\"foothold\":" + foothold.str() + ",\"push\":" + push.str();
  d += ",\"touchdowns\":" + touchdowns + ",\"mpc\":" + mpc;
  d += ",\"pushes\":" + formatPushes(st.pushes) + ",\"switches\":" + formatSwitches(st.switches);
  d += ",\"trunk\":{\"boxes\":" + trunk_boxes.str() + ",\"from_urdf\":" +
       (from_urdf ? "true" : "false") + "}";
  d += ",\"foot_radius\":" + foot_radius.str();
  d += ",\"terrain\":" +
       formatTerrain(terrain, x_min - margin, x_max + margin, y_min - margin, y_max + margin) + "}";

  const std::filesystem::path viewer = findDataPath("plots/replay.html");
  std::string html = readInputFile(viewer, "replay viewer", kMaxConfigBytes);
  const std::filesystem::path three(settings.three_js);
  const std::string three_text = readInputFile(
      three, "replay.three_js (install Debian's libjs-three)", std::size_t{16} << 20);
  const std::filesystem::path orbit =
      three.parent_path() / "examples/js/controls/OrbitControls.js";
  const std::string orbit_text = readInputFile(
      orbit, "replay.three_js: OrbitControls.js beside it (Debian's libjs-three has it)",
      std::size_t{1} << 20);
  html = replaceOnce(html, "/*@THREE@*/", escapeScriptEnd(three_text), viewer.string());
  html = replaceOnce(html, "/*@ORBIT@*/", escapeScriptEnd(orbit_text), viewer.string());
  html = replaceOnce(html, "/*@DATA@*/", "const REPLAY = " + escapeScriptEnd(d) + ";",
                     viewer.string());
  html = replaceOnce(html, "@TITLE@",
                     escapeHtml(model.name() + " " + readScalar(summary, "controller") + " (" +
                                status + ")"),
                     viewer.string());
  return html;
}

void writeReplay(const ReplayRun& run, const Model& model, const Terrain& terrain,
                 const ReplaySettings& settings, const std::filesystem::path& out) {
  writeFileAtomically(out, formatReplayHtml(run, model, terrain, settings));
}

}  // namespace trotlab
