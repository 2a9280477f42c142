#include "control/trunk/mpc.hpp"

#include <cmath>
#include <type_traits>

#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "qp/sparse_qp.hpp"
#include "qp/stage_qp.hpp"

namespace trotlab {

MpcFormulation findMpcFormulation(const std::string& name) {
  if (name == "condensed") return MpcFormulation::Condensed;
  if (name == "sparse") return MpcFormulation::Sparse;
  if (name == "auto") return MpcFormulation::Auto;
  throw InputError("mpc.formulation: unknown '" + name + "' (allowed: condensed, sparse, auto)");
}

std::string toString(MpcFormulation f) {
  switch (f) {
    case MpcFormulation::Condensed: return "condensed";
    case MpcFormulation::Sparse: return "sparse";
    default: return "auto";
  }
}

MpcFormulation resolveMpcFormulation(MpcFormulation f, int samples) {
  if (f != MpcFormulation::Auto) return f;
  return samples <= kMpcCondensedMaxSamples ? MpcFormulation::Condensed : MpcFormulation::Sparse;
}

namespace {

Mat3 rotationFromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

template <class M>
void writeMatrix(JsonWriter& j, const M& m) {
  j.beginObject();
  j.key("rows").value(static_cast<int>(m.rows()));
  j.key("cols").value(static_cast<int>(m.cols()));
  j.key("triplets").beginArray();
  Eigen::SparseMatrix<double> sm;
  if constexpr (std::is_base_of_v<Eigen::SparseMatrixBase<M>, M>) sm = m;
  else sm = m.sparseView(0.0, 0.0);
  for (int c = 0; c < sm.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(sm, c); it; ++it) {
      j.beginArray().value(static_cast<int>(it.row())).value(static_cast<int>(it.col()))
          .value(it.value()).endArray();
    }
  j.endArray();
  j.endObject();
}

/// The stage structure (qp/stage_qp.hpp) as JSON: x0 and per stage A, B, c, Q, S, R, q, r,
/// C, D, d (matrices as {"rows", "cols", "triplets"}; absent terms as empty matrices).
void writeStageQp(JsonWriter& j, const StageQp& qp) {
  j.beginObject();
  j.key("form").value(
      "sum_k 1/2 x_k^T Q_k x_k + u_k^T S_k x_k + 1/2 u_k^T R_k u_k + q_k^T x_k + r_k^T u_k, "
      "x_{k+1} = A_k x_k + B_k u_k + c_k, C_k x_k + D_k u_k >= d_k, x_0 given");
  j.key("x0").value(qp.x0);
  j.key("stages").beginArray();
  for (const QpStage& st : qp.stages) {
    j.beginObject();
    for (const auto& [name, m] : {std::pair<const char*, const Eigen::MatrixXd*>{"A", &st.A},
                                  {"B", &st.B}, {"Q", &st.Q}, {"S", &st.S}, {"R", &st.R},
                                  {"C", &st.C}, {"D", &st.D}}) {
      j.key(name);
      writeMatrix(j, *m);
    }
    j.key("c").value(st.c);
    j.key("q").value(st.q);
    j.key("r").value(st.r);
    j.key("d").value(st.d);
    j.endObject();
  }
  j.endArray();
  j.endObject();
}

template <class MH, class MA>
std::string qpToJson(const std::string& formulation, const MH& H, const Eigen::VectorXd& g,
                     const MA& A_eq, const Eigen::VectorXd& b_eq, const MA& A_in,
                     const Eigen::VectorXd& b_in, const Eigen::VectorXd& x,
                     const StageQp* stages = nullptr,
                     const std::vector<std::pair<int, int>>* var_map = nullptr) {
  JsonWriter j;
  j.beginObject();
  j.key("formulation").value(formulation);
  j.key("n").value(static_cast<int>(g.size()));
  j.key("objective").value("1/2 x^T H x + g^T x, s.t. A_eq x = b_eq, A_in x >= b_in");
  j.key("H");
  writeMatrix(j, H);
  j.key("g").value(g);
  j.key("A_eq");
  writeMatrix(j, A_eq);
  j.key("b_eq").value(b_eq);
  j.key("A_in");
  writeMatrix(j, A_in);
  j.key("b_in").value(b_in);
  j.key("x").value(x);
  if (var_map) {  // condensed: variable i is component c (0..11: leg * 3 + axis) of u_j
    j.key("var_map").beginArray();
    for (const auto& [jj, c] : *var_map) j.beginArray().value(jj).value(c).endArray();
    j.endArray();
  }
  if (stages) {
    j.key("stage_qp");
    writeStageQp(j, *stages);
  }
  j.endObject();
  return j.str();
}

/// A stage QP exported as its sparse form (toSparse) with the stage structure beside it.
std::string stageQpToJson(const std::string& formulation, const StageQp& qp,
                          const StageQpSolution& sol) {
  const SparseQpProblem sp = qp.toSparse();
  const Eigen::VectorXd x = sol.u.empty() ? Eigen::VectorXd::Zero(sp.numVariables()) : sol.toSparse().x;
  return qpToJson(formulation, sp.H, sp.g, sp.A_eq, sp.b_eq, sp.A_in, sp.b_in, x, &qp);
}

// State blocks of (5.17).
constexpr int kTheta = 0, kPos = 3, kOmega = 6, kVel = 9, kGrav = 12;

}  // namespace

Mat3 calcEulerRateMatrix(const Vec3& rpy) {
  // (5.15) for R = Rz(psi) Ry(theta) Rx(phi), omega in World axes.
  const double ct = std::cos(rpy.y()), tt = std::tan(rpy.y());
  const double cp = std::cos(rpy.z()), sp = std::sin(rpy.z());
  Mat3 T;
  T << cp / ct, sp / ct, 0.0, -sp, cp, 0.0, tt * cp, tt * sp, 1.0;
  return T;
}

void calcMpcContinuousModel(double mass, const Mat3& I_B, const Vec3& rpy,
                            const std::array<Vec3, kNumLegs>& p_rel, MpcA& A, MpcB& B) {
  A.setZero();
  B.setZero();
  A.block<3, 3>(kTheta, kOmega) = calcEulerRateMatrix(rpy);  // Theta_dot = T omega (5.16)
  A.block<3, 3>(kPos, kVel).setIdentity();                    // r_dot
  A.block<3, 3>(kVel, kGrav).setIdentity();                   // r_ddot = sum F / m + g (5.9)
  const Mat3 R = rotationFromRpy(rpy);
  const Mat3 I_inv = (R * I_B * R.transpose()).inverse();     // (5.12)
  for (int leg = 0; leg < kNumLegs; ++leg) {
    B.block<3, 3>(kOmega, 3 * leg) = I_inv * skew(p_rel[leg]);  // (5.10)
    B.block<3, 3>(kVel, 3 * leg) = Mat3::Identity() / mass;
  }
}

void discretizeMpcModel(const MpcA& A, const MpcB& B, double dt, MpcA& Ad, MpcB& Bd) {
  // exp([[A, B], [0, 0]] dt) with A^3 = 0 and A^2 B = 0 for this model (A^2 only maps g
  // into r, and no input drives g): Ad = I + A dt + A^2 dt^2/2, Bd = B dt + A B dt^2/2.
  Ad = MpcA::Identity() + A * dt + A * A * (0.5 * dt * dt);
  Bd = B * dt + A * B * (0.5 * dt * dt);
}

Wrench calcMpcWrench(const std::array<Vec3, kNumLegs>& F, const std::array<Vec3, kNumLegs>& p,
                     const Vec3& p_WC) {
  Wrench w;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    w.force += F[leg];
    w.moment += (p[leg] - p_WC).cross(F[leg]);
  }
  return w;
}

MpcController::MpcController(double mass, const Mat3& I_B, double nominal_com_height,
                             std::array<Vec3, kNumLegs> p_nom_H, const GaitSchedule& gait,
                             MpcSettings s, MpcFormulation formulation)
    : mass_(mass),
      I_B_(I_B),
      com_height_(nominal_com_height),
      p_nom_H_(p_nom_H),
      gait_(gait),
      s_(s),
      formulation_(formulation) {
  checkSettings(s_, "mpc.");
  require(!isAuto(s_.weight_input) && !isAuto(s_.f_min) && !isAuto(s_.f_max),
          "mpc: weight_input, f_min and f_max must be numbers (auto is resolved for a robot "
          "by resolveScaledDefaults)");
  require(s_.f_min < s_.f_max, "mpc.f_min must be below mpc.f_max");
  const double horizon = s_.horizon_cycles * gait_.getPeriod();
  if (s_.sample_time > 0.0) {
    if (horizon < s_.sample_time) {
      throw InputError("mpc: the horizon (" + fmt(horizon) + " s = " +
                       std::to_string(s_.horizon_cycles) + " gait cycles) is shorter than one "
                       "sample (mpc.sample_time = " + fmt(s_.sample_time) + " s)");
    }
    const double n = findMpcSampleCount(s_, horizon);
    checkRange("mpc samples (horizon " + fmt(horizon) + " s / mpc.sample_time " +
                   fmt(s_.sample_time) + " s)",
               n, "", Range::closed(1, kMaxMpcSamples));
    s_.samples = static_cast<int>(n);
  }
  formulation_ = resolveMpcFormulation(formulation_, s_.samples);
}

double findMpcSampleCount(const MpcSettings& s, double horizon) {
  return s.sample_time > 0.0 ? std::round(horizon / s.sample_time) : static_cast<double>(s.samples);
}

double MpcController::getSamplingTime() const {
  return s_.horizon_cycles * gait_.getPeriod() / s_.samples;
}

MpcInput MpcController::calcDelayedInput(const MpcInput& in,
                                         const std::vector<HeldForces>& held) const {
  MpcInput out = in;
  MpcState x;
  x << in.rpy, in.p_WC, in.w_WB, in.v_WC, 0.0, 0.0, -kGravity;
  double delay = 0.0;
  for (const HeldForces& piece : held) {
    if (!(piece.duration > 0.0)) continue;
    delay += piece.duration;
    std::array<Vec3, kNumLegs> p_rel;
    Eigen::Matrix<double, kMpcInputs, 1> u;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      // The force acts at the contact point; a leg in swing now that the plan gives a force
      // lands within the latency, at its next foothold.
      const bool acts = piece.forces[leg].squaredNorm() > 0.0;
      const Vec3& p_c =
          !in.stance[leg] && in.has_next_foothold ? in.next_foothold[leg] : in.p_contact[leg];
      p_rel[leg] = acts ? Vec3(p_c - x.segment<3>(kPos)) : Vec3::Zero();
      u.segment<3>(3 * leg) = acts ? piece.forces[leg] : Vec3::Zero();
    }
    MpcA Ac, Ad;
    MpcB Bc, Bd;
    calcMpcContinuousModel(mass_, I_B_, x.segment<3>(kTheta), p_rel, Ac, Bc);
    discretizeMpcModel(Ac, Bc, piece.duration, Ad, Bd);  // (5.20)
    x = Ad * x + Bd * u;
  }
  out.rpy = x.segment<3>(kTheta);
  out.p_WC = x.segment<3>(kPos);
  out.w_WB = x.segment<3>(kOmega);
  out.v_WC = x.segment<3>(kVel);
  out.p_WB = in.p_WB + (out.p_WC - in.p_WC);
  out.v_WB = in.v_WB + (out.v_WC - in.v_WC);
  out.gait_time = in.gait_time + delay;
  if (in.walking) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegPhase now = gait_.findLegPhase(leg, in.gait_time);
      if (now.remaining > delay) continue;  // no change of this leg within the latency
      const bool stance = !gait_.findLegPhase(leg, out.gait_time).swing;
      if (stance && !in.stance[leg] && in.has_next_foothold) out.p_contact[leg] = in.next_foothold[leg];
      out.stance[leg] = stance;
    }
  }
  return out;
}

MpcProblem MpcController::buildProblem(const MpcInput& in) const {
  MpcProblem pb;
  const int N = s_.samples;
  pb.dt = getSamplingTime();
  pb.gait_time = in.gait_time;
  const double yaw = in.rpy.z();
  const Mat3 R_WH = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 v_W = R_WH * Vec3(in.v_cmd_H.x(), in.v_cmd_H.y(), 0.0);
  const double dz = s_.height_offset >= 0.0 ? s_.height_offset : com_height_;

  // Contact sequence task (5.3): stance changes over the horizon, footholds (5.4).
  const Vec3 half_step = 0.5 * gait_.getStanceDuration() * v_W;  // l_s / 2
  const Vec3 v_xy(in.v_WB.x(), in.v_WB.y(), 0.0);
  auto predictFoothold = [&](int leg, double dt_k) {
    Vec3 p_bar = in.p_WB + R_WH * p_nom_H_[leg];  // ellipse centre now
    Vec3 p = p_bar + half_step + dt_k * v_xy;
    p.z() = 0.0;
    // Terrain-aware contact sequence (5.3): the foothold evaluation adjusts p.
    return foothold_fn_ ? foothold_fn_(leg, p) : p;
  };
  std::array<Vec3, kNumLegs> current;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegPhase ph = gait_.findLegPhase(leg, in.gait_time);
    if (in.stance[leg]) current[leg] = in.p_contact[leg];
    else if (in.has_next_foothold) current[leg] = in.next_foothold[leg];
    else current[leg] = predictFoothold(leg, ph.swing ? ph.remaining : 0.0);
  }
  pb.changes = in.walking ? gait_.calcStanceChanges(in.gait_time, s_.horizon_cycles)
                          : std::vector<StanceChange>{};
  std::array<Vec3, kNumLegs> latest = current;
  for (const StanceChange& c : pb.changes) {
    if (!c.liftoff) latest[c.leg] = predictFoothold(c.leg, c.dt);
    pb.change_footholds.push_back(latest);
  }
  // Footholds and stance of each leg at time tau from now.
  auto footholdsAt = [&](double tau, std::array<bool, kNumLegs>& st) {
    std::array<Vec3, kNumLegs> p = current;
    for (std::size_t k = 0; k < pb.changes.size(); ++k) {
      if (pb.changes[k].dt > tau) break;
      p = pb.change_footholds[k];
    }
    for (int leg = 0; leg < kNumLegs; ++leg) {
      st[leg] = in.walking ? !gait_.findLegPhase(leg, in.gait_time + tau).swing : true;
    }
    return p;
  };

  // CoM reference (5.5)-(5.8) at the sample times t_j = j dt. x, y and yaw follow the
  // command continuously ((5.5)-(5.6) evaluated at t_j); height, roll and pitch come from
  // the plane through the footholds in force at t_j (zero-order hold between changes).
  std::vector<Vec3> rpy_ref(N + 1);
  std::vector<double> z_ref(N + 1);
  for (int j = 0; j <= N; ++j) {
    const double t = j * pb.dt;
    std::array<bool, kNumLegs> st;
    const auto p = footholdsAt(t, st);
    // Least-squares plane z = a + b x + c y through the 4 footholds.
    Eigen::Matrix<double, 4, 3> M;
    Eigen::Vector4d zf;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      M.row(leg) << 1.0, p[leg].x(), p[leg].y();
      zf[leg] = p[leg].z();
    }
    const Vec3 abc = M.colPivHouseholderQr().solve(zf);
    const Vec3 centre = 0.25 * (p[0] + p[1] + p[2] + p[3]);
    const double psi = yaw + t * in.yaw_rate;
    // Slopes along the heading and across it.
    const double sx = abc.y() * std::cos(psi) + abc.z() * std::sin(psi);
    const double sy = -abc.y() * std::sin(psi) + abc.z() * std::cos(psi);
    rpy_ref[j] = Vec3(s_.attitude_gain * std::atan(sy), -s_.attitude_gain * std::atan(sx), psi);
    z_ref[j] = abc.x() + abc.y() * centre.x() + abc.z() * centre.y() + dz;
    if (has_height_bounds_) {
      std::array<double, kNumLegs> z_feet;
      for (int leg = 0; leg < kNumLegs; ++leg) z_feet[leg] = p[leg].z();
      double lo, hi;
      findHeightBounds(z_feet, com_above_foot_, lo, hi);
      z_ref[j] = clampToBounds(z_ref[j], lo, hi);
    }
  }
  // The plane steps when a foothold on a new height comes into force: a centred moving
  // average over reference_smoothing (the present before sample 0, the last sample after
  // the horizon) turns each step into a ramp across it, so the vertical velocity and roll
  // and pitch rate references stay bounded (|step| / window) instead of |step| / dt.
  const int half = static_cast<int>(std::lround(0.5 * s_.reference_smoothing / pb.dt));
  if (half > 0) {
    const std::vector<double> z_raw = z_ref;
    const std::vector<Vec3> rpy_raw = rpy_ref;
    for (int j = 0; j <= N; ++j) {
      double z = 0.0, roll = 0.0, pitch = 0.0;
      for (int k = j - half; k <= j + half; ++k) {
        const int kk = std::clamp(k, 0, N);
        z += z_raw[kk];
        roll += rpy_raw[kk].x();
        pitch += rpy_raw[kk].y();
      }
      const double w = 1.0 / (2 * half + 1);
      z_ref[j] = w * z;
      rpy_ref[j].x() = w * roll;
      rpy_ref[j].y() = w * pitch;
    }
  }
  pb.x_ref.resize(N);
  const Vec3 g(0, 0, -kGravity);
  for (int j = 1; j <= N; ++j) {
    const double t = j * pb.dt;
    const double dpsi = t * in.yaw_rate;
    MpcState x;
    Vec3 r = in.p_WC + Eigen::AngleAxisd(dpsi, Vec3::UnitZ()).toRotationMatrix() * (t * v_W);
    r.z() = z_ref[j];
    // Rates by numerical differentiation (backward) of the sampled references.
    Vec3 rpy_dot = (rpy_ref[j] - rpy_ref[j - 1]) / pb.dt;
    rpy_dot.z() = in.yaw_rate;
    const Vec3 omega = calcEulerRateMatrix(rpy_ref[j]).inverse() * rpy_dot;
    Vec3 v = v_W;
    v.z() = (z_ref[j] - z_ref[j - 1]) / pb.dt;
    x << rpy_ref[j], r, omega, v, g;
    pb.x_ref[j - 1] = x;
  }
  pb.x0 << in.rpy, in.p_WC, in.w_WB, in.v_WC, g;

  // Contact schedule (G) and models per input interval j (0 .. N-1).
  pb.stance.resize(N);
  pb.footholds.resize(N);
  pb.A.resize(N);
  pb.B.resize(N);
  for (int j = 0; j < N; ++j) {
    std::array<bool, kNumLegs> st;
    // The interval's contact state is taken at its middle; the first one is the measured.
    pb.footholds[j] = footholdsAt(j == 0 ? 0.0 : (j + 0.5) * pb.dt, st);
    pb.stance[j] = j == 0 ? in.stance : st;
    const MpcState& xr = j == 0 ? pb.x0 : pb.x_ref[j - 1];
    const Vec3 r_lin = j == 0 ? in.p_WC : Vec3(xr.segment<3>(kPos));
    const Vec3 rpy_lin = j == 0 ? Vec3(rpy_ref[0]) : Vec3(xr.segment<3>(kTheta));
    std::array<Vec3, kNumLegs> p_rel;
    for (int leg = 0; leg < kNumLegs; ++leg) p_rel[leg] = pb.footholds[j][leg] - r_lin;
    MpcA Ac;
    MpcB Bc;
    calcMpcContinuousModel(mass_, I_B_, rpy_lin, p_rel, Ac, Bc);
    discretizeMpcModel(Ac, Bc, pb.dt, pb.A[j], pb.B[j]);
  }
  return pb;
}

namespace {
Eigen::Matrix<double, kMpcStates, 1> stateWeights(const MpcSettings& s) {
  Eigen::Matrix<double, kMpcStates, 1> L;
  L << Vec3::Constant(s.weight_orientation),
      Vec3(s.weight_position, s.weight_position, s.weight_height),
      Vec3::Constant(s.weight_angular_velocity), Vec3::Constant(s.weight_velocity),
      Vec3::Zero();  // g is constant: no cost
  return L;
}

// Friction pyramid and normal bounds on one foot force (World z normal), 6 rows.
void frictionRows(const MpcSettings& s, Eigen::Matrix<double, 6, 3>& C, Eigen::Matrix<double, 6, 1>& d) {
  const double mu = s.friction;
  C << -1, 0, mu,  //  mu Fz - Fx >= 0
      1, 0, mu,    //  mu Fz + Fx >= 0
      0, -1, mu,   //  mu Fz - Fy >= 0
      0, 1, mu,    //  mu Fz + Fy >= 0
      0, 0, 1,     //  Fz >= f_min
      0, 0, -1;    // -Fz >= -f_max
  d << 0, 0, 0, 0, s.f_min, -s.f_max;
}
}  // namespace

QpProblem MpcController::buildCondensedQp(const MpcProblem& pb,
                                          std::vector<std::pair<int, int>>* var_map) const {
  // (5.21) X = A_bar x0 + B_bar u over the stance forces only (G = 0 eliminated), then
  // H = 2 (B_bar^T L B_bar + K), g = 2 B_bar^T L (A_bar x0 - X_d), built in O(N^2) by the
  // backward recursion Y[j][k] = L G[j][k] + A_j^T Y[j+1][k] (G[j][k] = d x_j / d u_k).
  const int N = static_cast<int>(pb.A.size());
  const auto Lw = stateWeights(s_);
  std::vector<int> offset(N + 1, 0);
  std::vector<std::vector<int>> cols(N);  // input components (0..11) kept per interval
  for (int j = 0; j < N; ++j) {
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (pb.stance[j][leg])
        for (int c = 0; c < 3; ++c) cols[j].push_back(3 * leg + c);
    offset[j + 1] = offset[j] + static_cast<int>(cols[j].size());
  }
  const int n = offset[N];
  if (var_map) {
    var_map->clear();
    for (int j = 0; j < N; ++j)
      for (int c : cols[j]) var_map->push_back({j, c});
  }
  // The g rows of every G and B are zero (no input drives g) and A_d = I + A dt + A^2 dt^2/2
  // has only the blocks (Theta, omega), (r, r_dot), (r_dot, g), (r, g) off the identity, so
  // products are done on the 12 rows [Theta; r; omega; r_dot] with those blocks alone.
  using Blk = Eigen::Matrix<double, 12, Eigen::Dynamic, 0, 12, kMpcInputs>;
  std::vector<Blk> Bs(N);  // B_j restricted to the kept inputs (12 rows)
  for (int j = 0; j < N; ++j) {
    Bs[j].resize(12, cols[j].size());
    for (std::size_t c = 0; c < cols[j].size(); ++c)
      Bs[j].col(c) = pb.B[j].col(cols[j][c]).head<12>();
  }
  auto applyA = [&](int j, const Blk& G) {  // A_d[j] G
    Blk out = G;
    out.middleRows<3>(kTheta).noalias() += pb.A[j].block<3, 3>(kTheta, kOmega) * G.middleRows<3>(kOmega);
    out.middleRows<3>(kPos).noalias() += pb.A[j].block<3, 3>(kPos, kVel) * G.middleRows<3>(kVel);
    return out;
  };
  auto applyAT = [&](int j, const Blk& Y) {  // (A_d[j]^T Y) on the 12 rows
    Blk out = Y;
    out.middleRows<3>(kOmega).noalias() += pb.A[j].block<3, 3>(kTheta, kOmega).transpose() * Y.middleRows<3>(kTheta);
    out.middleRows<3>(kVel).noalias() += pb.A[j].block<3, 3>(kPos, kVel).transpose() * Y.middleRows<3>(kPos);
    return out;
  };
  const Eigen::Matrix<double, 12, 1> L12 = Lw.head<12>();
  // Free response e_j = x_j(u = 0) - x_ref_j, and the gradient recursion.
  std::vector<MpcState> e(N + 1);
  MpcState x = pb.x0;
  for (int j = 1; j <= N; ++j) {
    x = pb.A[j - 1] * x;
    e[j] = x - pb.x_ref[j - 1];
  }
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Zero(n, n);
  qp.g = Eigen::VectorXd::Zero(n);
  {
    Blk y = Blk::Zero(12, 1);  // y[j] = L e_j + A_j^T y[j+1]
    for (int j = N; j >= 1; --j) {
      Blk le(12, 1);
      le.col(0) = L12.cwiseProduct(e[j].head<12>());
      y = (j < N ? Blk(applyAT(j, y) + le) : le);
      const int k = j - 1;  // input k influences x_j onwards: g_k = 2 B_k^T y[k+1]
      if (Bs[k].cols()) qp.g.segment(offset[k], Bs[k].cols()) = 2.0 * Bs[k].transpose() * y;
    }
  }
  std::vector<Blk> G(N + 1);
  for (int k = 0; k < N; ++k) {
    const int mk = static_cast<int>(Bs[k].cols());
    if (!mk) continue;
    // G[j] = d x_j / d u_k for j = k+1..N, then Y[j] backwards; H_ik = 2 B_i^T Y[i+1].
    G[k + 1] = Bs[k];
    for (int j = k + 1; j < N; ++j) G[j + 1] = applyA(j, G[j]);
    Blk Y(12, mk);
    for (int j = N; j >= k + 1; --j) {
      if (j < N) Y = applyAT(j, Y) + L12.asDiagonal() * G[j];
      else Y = L12.asDiagonal() * G[j];
      const int i = j - 1;  // the input whose B multiplies Y[i+1] = Y[j]
      const int mi = static_cast<int>(Bs[i].cols());
      if (i >= k && mi) {
        qp.H.block(offset[i], offset[k], mi, mk).noalias() = 2.0 * Bs[i].transpose() * Y;
        if (i != k)
          qp.H.block(offset[k], offset[i], mk, mi) = qp.H.block(offset[i], offset[k], mi, mk).transpose();
      }
    }
  }
  qp.H.diagonal().array() += 2.0 * s_.weight_input;
  // Friction pyramid and bounds per stance force.
  const int m_feet = n / 3;
  qp.A_in = Eigen::MatrixXd::Zero(6 * m_feet, n);
  qp.b_in = Eigen::VectorXd::Zero(6 * m_feet);
  Eigen::Matrix<double, 6, 3> C;
  Eigen::Matrix<double, 6, 1> d;
  frictionRows(s_, C, d);
  for (int f = 0; f < m_feet; ++f) {
    qp.A_in.block<6, 3>(6 * f, 3 * f) = C;
    qp.b_in.segment<6>(6 * f) = d;
  }
  qp.A_eq.resize(0, n);
  qp.b_eq.resize(0);
  return qp;
}

MpcResult MpcController::solve(const MpcProblem& p) {
  return formulation_ == MpcFormulation::Condensed ? solveCondensed(p) : solveSparse(p);
}

MpcResult MpcController::solveCondensed(const MpcProblem& pb) {
  std::vector<std::pair<int, int>> map;
  const QpProblem qp = buildCondensedQp(pb, &map);
  DenseQpSettings ds;
  ds.max_iterations = s_.max_qp_iterations;
  // Constraint rows: 6 per stance force triple, in the order of `map` (3 entries a foot).
  std::vector<int> guess;
  if (s_.warm_start && !last_active_.empty()) {
    const double shift = pb.gait_time - last_gait_time_;
    for (std::size_t f = 0; 3 * f < map.size(); ++f) {
      const int j = map[3 * f].first, leg = map[3 * f].second / 3;
      for (const ActiveKey& k : last_active_) {
        if (k.leg == leg && std::abs(k.t - shift - j * pb.dt) < 0.5 * pb.dt) {
          guess.push_back(static_cast<int>(6 * f) + k.row);
        }
      }
    }
  }
  const QpSolution sol = s_.warm_start ? solveDenseQp(qp, ds, guess) : solveDenseQp(qp, ds);
  if (sol.ok()) {
    last_active_.clear();
    last_gait_time_ = pb.gait_time;
    for (Eigen::Index i = 0; i < sol.lambda_in.size(); ++i) {
      if (sol.lambda_in[i] <= 0.0) continue;
      const std::size_t f = static_cast<std::size_t>(i / 6);
      last_active_.push_back({map[3 * f].first * pb.dt, map[3 * f].second / 3,
                              static_cast<int>(i % 6)});
    }
  }
  if (export_requested_) {
    const StageQp stages = buildStageQp(pb);
    exported_ = qpToJson("condensed", qp.H, qp.g, qp.A_eq, qp.b_eq, qp.A_in, qp.b_in, sol.x,
                         &stages, &map);
    export_requested_ = false;
  }
  MpcResult r;
  r.status = sol.status;
  r.qp_variables = qp.numVariables();
  r.qp_iterations = sol.iterations;
  r.objective = sol.objective;
  const int N = static_cast<int>(pb.A.size());
  r.forces.assign(N, std::array<Vec3, kNumLegs>{});
  for (auto& f : r.forces) f.fill(Vec3::Zero());
  if (!sol.ok()) return r;
  for (std::size_t v = 0; v < map.size(); ++v)
    r.forces[map[v].first][map[v].second / 3][map[v].second % 3] = sol.x[v];
  MpcState x = pb.x0;
  for (int j = 0; j < N; ++j) {
    Eigen::Matrix<double, kMpcInputs, 1> u;
    for (int leg = 0; leg < kNumLegs; ++leg) u.segment<3>(3 * leg) = r.forces[j][leg];
    x = pb.A[j] * x + pb.B[j] * u;
    r.x_pred.push_back(x);
  }
  return r;
}

}  // namespace trotlab

// ---------------------------------------------------------------------------------------
// Sparse formulation: the stage-wise QP, states kept as variables, solved by the Riccati
// interior point (qp/riccati_qp.hpp). The gravity state g is constant and enters the
// dynamics as their affine term, so the stages have nx = 12; each interval's inputs are the
// forces of its stance feet only (nu = 3 per stance foot).

#include "qp/riccati_qp.hpp"

namespace trotlab {

struct MpcController::SparseImpl {
  RiccatiQpSolver solver;
  StageQpSolution last;  // previous solution (warm start), with its stance pattern
  std::vector<std::array<bool, kNumLegs>> last_stance;
  double last_gait_time = 0.0;
};

MpcController::~MpcController() = default;

StageQp MpcController::buildStageQp(const MpcProblem& pb) const {
  const int N = static_cast<int>(pb.A.size());
  constexpr int nx = 12;
  const auto Lw = stateWeights(s_);
  const Eigen::Matrix<double, nx, 1> L12 = Lw.head<nx>();
  const Vec3 g = pb.x0.segment<3>(kGrav);
  Eigen::Matrix<double, 6, 3> Cf;
  Eigen::Matrix<double, 6, 1> df;
  frictionRows(s_, Cf, df);
  StageQp qp;
  qp.x0 = pb.x0.head<nx>();
  qp.stages.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    QpStage& st = qp.stages[k];
    if (k > 0) {  // (5.22) state cost on x_k against x_ref[k-1]
      st.Q = (2.0 * L12).asDiagonal();
      st.q = -2.0 * L12.cwiseProduct(pb.x_ref[k - 1].head<nx>());
    }
    std::vector<int> legs;
    if (k < N)
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (pb.stance[k][leg]) legs.push_back(leg);
    const int nu = 3 * static_cast<int>(legs.size());
    st.R = Eigen::MatrixXd::Identity(nu, nu) * (2.0 * s_.weight_input);
    st.r = Eigen::VectorXd::Zero(nu);
    st.C = Eigen::MatrixXd::Zero(2 * nu, 0);
    st.D = Eigen::MatrixXd::Zero(2 * nu, nu);
    st.d = Eigen::VectorXd::Zero(2 * nu);
    if (k < N) {
      st.A = pb.A[k].topLeftCorner<nx, nx>();
      st.c = pb.A[k].block<nx, 3>(0, kGrav) * g;
      st.B.resize(nx, nu);
      for (std::size_t i = 0; i < legs.size(); ++i) {
        st.B.middleCols<3>(3 * i) = pb.B[k].block<nx, 3>(0, 3 * legs[i]);
        st.D.block<6, 3>(6 * i, 3 * i) = Cf;  // friction pyramid and normal bounds
        st.d.segment<6>(6 * i) = df;
      }
    }
  }
  return qp;
}

MpcResult MpcController::solveSparse(const MpcProblem& pb) {
  if (!sparse_) sparse_ = std::make_unique<SparseImpl>();
  const int N = static_cast<int>(pb.A.size());
  const StageQp qp = buildStageQp(pb);
  // Warm start: the previous solution shifted by the time elapsed, leg by leg; a foot
  // that was not in stance there starts from its share of the weight.
  StageQpSolution warm;
  const StageQpSolution* warm_ptr = nullptr;
  if (s_.warm_start && !sparse_->last.u.empty()) {
    const int shift = static_cast<int>(std::lround((pb.gait_time - sparse_->last_gait_time) / pb.dt));
    warm.u.resize(N);
    warm.x.resize(N + 1);
    for (int k = 0; k < N; ++k) {
      const int old = std::min(k + std::max(shift, 0), static_cast<int>(sparse_->last.u.size()) - 1);
      int n_stance = 0;
      for (int leg = 0; leg < kNumLegs; ++leg) n_stance += pb.stance[k][leg];
      warm.u[k].resize(qp.stages[k].nu());
      int i = 0, i_old = 0;
      std::array<int, kNumLegs> at_old{};
      for (int leg = 0; leg < kNumLegs; ++leg) {
        at_old[leg] = sparse_->last_stance[old][leg] ? i_old : -1;
        if (sparse_->last_stance[old][leg]) i_old += 3;
      }
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (!pb.stance[k][leg]) continue;
        warm.u[k].segment<3>(i) = at_old[leg] >= 0
                                      ? Eigen::Vector3d(sparse_->last.u[old].segment<3>(at_old[leg]))
                                      : Eigen::Vector3d(0, 0, mass_ * kGravity / std::max(n_stance, 1));
        i += 3;
      }
    }
    warm_ptr = &warm;
  }
  RiccatiQpSettings rs;
  rs.max_iterations = std::min(s_.max_qp_iterations, 200);
  const StageQpSolution sol = sparse_->solver.solve(qp, rs, warm_ptr);
  if (export_requested_) {
    exported_ = stageQpToJson("sparse", qp, sol);
    export_requested_ = false;
  }
  MpcResult r;
  r.status = sol.status;
  r.qp_variables = qp.numVariables();
  r.qp_iterations = sol.iterations;
  r.objective = sol.objective;
  r.forces.assign(N, std::array<Vec3, kNumLegs>{});
  for (auto& f : r.forces) f.fill(Vec3::Zero());
  if (!sol.ok()) return r;
  sparse_->last = sol;
  sparse_->last_stance = pb.stance;
  sparse_->last_gait_time = pb.gait_time;
  for (int j = 0; j < N; ++j) {
    int i = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!pb.stance[j][leg]) continue;
      r.forces[j][leg] = sol.u[j].segment<3>(i);
      i += 3;
    }
    MpcState x;
    x << sol.x[j + 1], pb.x0.segment<3>(kGrav);
    r.x_pred.push_back(x);
  }
  return r;
}

}  // namespace trotlab
