#pragma once
// The MPC trunk controller of thesis 5.3-5.4: contact sequence task (5.3)-(5.4), CoM
// reference (5.5)-(5.8), simplified centroidal model (5.9)-(5.19) linearised at the
// reference and discretised with an exact zero-order hold (5.20), and the QP (5.22) in two
// formulations behind one interface: condensed (5.21) solved densely (Goldfarb-Idnani) and
// sparse (states kept as variables, stage-wise) solved by the Riccati interior point
// (qp/riccati_qp.hpp). The first input gives w_MPC (5.23).
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/gait/gait.hpp"
#include "control/trunk/workspace.hpp"
#include "core/settings.hpp"
#include "core/types.hpp"
#include <Eigen/Sparse>

#include "qp/qp.hpp"
#include "qp/stage_qp.hpp"

namespace trotlab {

inline constexpr int kMpcStates = 15;  ///< x = [Theta; r; omega; r_dot; g] (5.17)
inline constexpr int kMpcInputs = 12;  ///< u = [F_LF; F_RF; F_LH; F_RH]
using MpcState = Eigen::Matrix<double, kMpcStates, 1>;
using MpcA = Eigen::Matrix<double, kMpcStates, kMpcStates>;
using MpcB = Eigen::Matrix<double, kMpcStates, kMpcInputs>;

enum class MpcFormulation { Condensed, Sparse, Auto };
/// "condensed" | "sparse" | "auto".
MpcFormulation findMpcFormulation(const std::string& name);
std::string toString(MpcFormulation f);
/// Horizons up to this many samples solve faster condensed, longer ones sparse: where the
/// two formulations' p99 solve times cross in the closed loop (HyQReal C5 rollouts, warm
/// started; cold single QPs, bench/trotlab_bench --benchmark_filter=QpSolvers, cross at
/// longer horizons, as the warm active set is fast on average but has slow solves). `auto`
/// picks by it.
inline constexpr int kMpcCondensedMaxSamples = 30;
/// Auto resolved for a horizon of `samples`; the others as they are.
MpcFormulation resolveMpcFormulation(MpcFormulation f, int samples);

/// Longest horizon served: the condensed solve's cost grows as N^3 and the sparse one's as
/// N, and both must finish a rollout in a time a user can wait for.
inline constexpr int kMaxMpcSamples = 160;

struct MpcSettings {
  int horizon_cycles = 2;   ///< gait cycles in the horizon (5.3): 2 = 8 footholds
  int samples = 20;         ///< N, constant sampling dt_s = horizon / N
  double sample_time = 0.0; ///< [s] dt_s; > 0 overrides samples: N = round(horizon / dt_s)
  double rate = kAuto;      ///< [Hz] solves per second (divides the task rate); auto: scaled
  double weight_orientation = 1.0;  ///< L on Theta [1/rad^2]
  double weight_position = 1.0;     ///< L on r_x, r_y [1/m^2]
  double weight_height = 1.0;       ///< L on r_z [1/m^2]
  double weight_angular_velocity = 1.0;  ///< L on omega [s^2/rad^2]
  double weight_velocity = 1.0;     ///< L on r_dot [s^2/m^2]
  double weight_input = kAuto;      ///< K [1/N^2] (auto: scaled with the robot's weight)
  int warm_start = 1;               ///< 1: warm-start each solve from the last one
  double friction = 0.55;           ///< mu of the friction pyramid [-] (= mapper.friction)
  double f_min = 10.0;              ///< u_min on F_z [N] (= mapper.f_min)
  double f_max = 2000.0;            ///< u_max on F_z [N] (= mapper.f_max)
  double height_offset = -1.0;      ///< Delta z [m] CoM above the foothold plane; < 0: nominal
  int max_qp_iterations = 2000;     ///< active-set changes / IPM iterations (<= 200) per solve
  std::string formulation = "condensed";  ///< condensed (5.21) or sparse
  double attitude_gain = 1.0;       ///< [-] share of the footholds plane's roll and pitch in
                                    ///< the attitude reference (1 = the plane, 0 = level)
  double reference_smoothing = 0.25;  ///< [s] height, roll and pitch references averaged
                                      ///< over this window (0 = the plane's steps)
  /// [s] a solve's result is applied this long after the state it was solved from (the
  /// previous plan is held until then), or "measured": the solve's own compute time.
  std::string latency = "0";
  int delay_compensation = 1;  ///< 1: solve from the state predicted at the plan's start
  template <class V>
  void visit(V& v) {
    v.choice("formulation", formulation, {"condensed", "sparse", "auto"},
             "QP form: condensed (forces only, dense active set; fastest for short horizons), "
             "sparse (states and forces, Riccati interior point; cost linear in N) or auto "
             "(condensed up to N = 30 samples, sparse beyond)");
    v.field("horizon_cycles", horizon_cycles, "-", Range::closed(1, 10), "gait cycles H");
    v.field("samples", samples, "-", Range::closed(1, kMaxMpcSamples),
            "horizon samples N (solve cost grows as N^3 condensed, N sparse)");
    v.field("sample_time", sample_time, "s", Range::closed(0, 100),
            "sampling time dt_s (0: horizon / N)");
    v.field("rate", rate, "Hz", Range::openLow(0.0, 1e4).orAuto(),
            "MPC rate (divides the task rate); auto: scaled with the robot (robot check prints the value and its law)");
    v.field("weight_orientation", weight_orientation, "1/rad^2", Range::closed(0, 1e9), "L_Theta");
    v.field("weight_position", weight_position, "1/m^2", Range::closed(0, 1e9), "L_r (x, y)");
    v.field("weight_height", weight_height, "1/m^2", Range::closed(0, 1e9), "L_r (z)");
    v.field("weight_angular_velocity", weight_angular_velocity, "s^2/rad^2",
            Range::closed(0, 1e9), "L_omega");
    v.field("weight_velocity", weight_velocity, "s^2/m^2", Range::closed(0, 1e9), "L_rdot");
    v.field("weight_input", weight_input, "1/N^2", Range::openLow(0, 1e3).orAuto(),
            "K (> 0); auto: scaled with the robot (robot check prints the value and its law) "
            "and raised as (dt_ref / dt_s)^2 where the MPC samples finer than the thesis' "
            "N = 20 over two gait cycles (dt_ref)");
    v.field("warm_start", warm_start, "-", Range::closed(0, 1),
            "1: warm starts across solves (active set / shifted primal)");
    // friction, f_min and f_max: the controller sets the mapper's (one pyramid, one key).
    v.field("height_offset", height_offset, "m", Range::closed(-1, 5),
            "Delta z (negative: the nominal CoM height)");
    v.field("attitude_gain", attitude_gain, "-", Range::closed(0, 1),
            "share of the footholds plane's roll and pitch in the attitude reference "
            "(1 = follow the plane as in (5.5)-(5.8), 0 = keep the trunk level)");
    v.field("reference_smoothing", reference_smoothing, "s", Range::closed(0, 10),
            "the footholds plane steps when a foot lands on a new height; height, roll and "
            "pitch references are averaged over this window centred on each sample (a ramp "
            "across the step instead of a vertical-velocity spike); 0 = steps");
    v.quantity("latency", latency, "s", Range::closed(0, 1), {"measured"},
               "a solve's result is applied this long after the state it was solved from, the "
               "previous plan held until then, as on a robot; 'measured': the solve's own "
               "compute time (the run then depends on the machine's speed and load and is "
               "not reproducible byte for byte); 0 = at once");
    v.field("delay_compensation", delay_compensation, "-", Range::closed(0, 1),
            "with a latency: 1 = solve from the state predicted for the time the plan starts "
            "to act (the plan in use integrated over the latency by the MPC's model) and "
            "index the new plan from then; 0 = solve from the measured state and index the "
            "plan from its time (the latency's first samples are skipped)");
    v.field("max_qp_iterations", max_qp_iterations, "-", Range::closed(1, 10000),
            "QP iterations per solve (beyond: failed solve, fallback)");
  }
};

/// Everything the MPC needs about the robot and its current situation.
struct MpcInput {
  double gait_time = 0.0;  ///< [s]
  bool walking = true;
  Vec3 rpy = Vec3::Zero();      ///< trunk roll, pitch, yaw [rad]
  Vec3 p_WC = Vec3::Zero();     ///< CoM [m]
  Vec3 w_WB = Vec3::Zero();     ///< angular velocity, World [rad/s]
  Vec3 v_WC = Vec3::Zero();     ///< CoM velocity [m/s]
  Vec3 v_WB = Vec3::Zero();     ///< trunk origin velocity (foothold prediction) [m/s]
  Vec3 p_WB = Vec3::Zero();     ///< trunk origin [m]
  std::array<bool, kNumLegs> stance{};  ///< legs in stance now
  std::array<Vec3, kNumLegs> p_contact; ///< current contact points (stance legs) [m]
  /// Next touchdown of each swinging leg as the swing controller targets it (adjusted,
  /// 4.3.4); used if has_next_foothold.
  std::array<Vec3, kNumLegs> next_foothold;
  bool has_next_foothold = false;
  Vec3 v_cmd_H = Vec3::Zero();  ///< commanded velocity, horizontal frame [m/s]
  double yaw_rate = 0.0;        ///< [rad/s]
};

/// The reference, contact schedule and model over the horizon (built before solving).
struct MpcProblem {
  double dt = 0.0;                         ///< sampling time dt_s [s]
  double gait_time = 0.0;                  ///< [s] when it was built
  MpcState x0 = MpcState::Zero();
  std::vector<MpcState> x_ref;             ///< x_d[1..N]
  std::vector<std::array<bool, kNumLegs>> stance;       ///< input interval j = 0..N-1
  std::vector<std::array<Vec3, kNumLegs>> footholds;    ///< p_i for interval j
  std::vector<MpcA> A;                     ///< A_d[j]
  std::vector<MpcB> B;                     ///< B_d[j]
  std::vector<StanceChange> changes;       ///< contact sequence (5.3)
  std::vector<std::array<Vec3, kNumLegs>> change_footholds;  ///< footholds after each change
};

/// Forces held over one piece of a latency: `forces` [N] for `duration` [s].
struct HeldForces {
  double duration = 0.0;
  std::array<Vec3, kNumLegs> forces = [] {  // (Eigen leaves a Vec3 uninitialised)
    std::array<Vec3, kNumLegs> f;
    f.fill(Vec3::Zero());
    return f;
  }();
};

struct MpcResult {
  QpStatus status = QpStatus::Solved;
  std::vector<std::array<Vec3, kNumLegs>> forces;  ///< u*[0..N-1] per leg [N]
  std::vector<MpcState> x_pred;                    ///< predicted x[1..N]
  int qp_variables = 0, qp_iterations = 0;
  double objective = 0.0;
};

/// N for a horizon [s] under `s`: mpc.samples, or round(horizon / mpc.sample_time) where a
/// sampling time is set (unchecked: MpcController rejects an N out of range).
double findMpcSampleCount(const MpcSettings& s, double horizon);

/// The continuous model (5.18)/(5.19) at attitude Theta, footholds p (relative to r_ref).
void calcMpcContinuousModel(double mass, const Mat3& I_B, const Vec3& rpy,
                            const std::array<Vec3, kNumLegs>& p_rel, MpcA& A, MpcB& B);
/// Exact ZOH discretisation of (A, B) over dt (A^3 = 0 for this model: closed form).
void discretizeMpcModel(const MpcA& A, const MpcB& B, double dt, MpcA& Ad, MpcB& Bd);
/// T(Theta) of (5.15): Theta_dot = T omega.
Mat3 calcEulerRateMatrix(const Vec3& rpy);

class MpcController {
 public:
  MpcController(double mass, const Mat3& I_B, double nominal_com_height,
                std::array<Vec3, kNumLegs> p_nom_H, const GaitSchedule& gait, MpcSettings s,
                MpcFormulation formulation);
  ~MpcController();

  /// Builds the reference, contact schedule and the discretised models.
  MpcProblem buildProblem(const MpcInput& in) const;
  /// `in` advanced by the latency the pieces of `held` add up to, the forces held over it
  /// (the plan in use): the state integrated with the continuous model (5.18)-(5.19),
  /// linearised at each piece's start (attitude, CoM; the contact points, a landing leg's at
  /// its next foothold) with an exact zero-order hold per piece, the gait time
  /// moved on, and each leg whose stance changes by the schedule within the latency
  /// switched (a touchdown at its next foothold). The state the MPC solves from when its
  /// plan can act only after the latency (delay compensation).
  MpcInput calcDelayedInput(const MpcInput& in, const std::vector<HeldForces>& held) const;
  /// Solves the QP of `problem` (warm-started from the last solution).
  MpcResult solve(const MpcProblem& problem);
  /// The QP as solved by the condensed formulation (variables: stance forces only).
  QpProblem buildCondensedQp(const MpcProblem& problem,
                             std::vector<std::pair<int, int>>* var_map = nullptr) const;
  /// The QP as solved by the sparse formulation: stages k = 0..N, nx = 12 (the constant
  /// gravity state as the dynamics' affine term), inputs the stance feet's forces.
  StageQp buildStageQp(const MpcProblem& problem) const;
  const MpcSettings& settings() const { return s_; }
  /// The formulation in use (auto resolved by the horizon).
  MpcFormulation formulation() const { return formulation_; }
  /// Maps a predicted (nominal) foothold in World to the one used (terrain-aware contact
  /// sequence, 5.3); default: same xy on flat ground z = 0.
  void setFootholdFunction(std::function<Vec3(int, const Vec3&)> f) { foothold_fn_ = std::move(f); }
  /// Per leg the least (x) and most (y) CoM height above its foothold that keeps the foot
  /// reachable; the height reference z_ref of the plane is clamped into them
  /// (findHeightBounds). Default: unbounded.
  void setHeightBounds(const std::array<Vec2, kNumLegs>& com_above_foot) {
    com_above_foot_ = com_above_foot;
    has_height_bounds_ = true;
  }
  /// The next solve also writes its QP (matrices and bounds) as JSON, see takeQpExport().
  void requestQpExport() { export_requested_ = true; }
  /// The exported QP of the last solve that was asked for one (empty if none); format:
  /// {"formulation", "n", "objective": "1/2 x^T H x + g^T x", "H", "g", "A_eq", "b_eq",
  ///  "A_in", "b_in", "x"} with matrices as {"rows", "cols", "triplets": [[i, j, value]...]}
  /// (0-based, every stored entry; H holds both triangles) and constraints
  /// A_eq x = b_eq, A_in x >= b_in; "x" is trotlab's solution.
  std::string takeQpExport() { return std::move(exported_); }
  double getSamplingTime() const;

  struct SparseImpl;

 private:
  MpcResult solveCondensed(const MpcProblem& p);
  MpcResult solveSparse(const MpcProblem& p);
  double mass_;
  Mat3 I_B_;
  double com_height_;
  std::array<Vec3, kNumLegs> p_nom_H_;
  GaitSchedule gait_;
  MpcSettings s_;
  MpcFormulation formulation_;
  std::unique_ptr<SparseImpl> sparse_;
  std::function<Vec3(int, const Vec3&)> foothold_fn_;
  std::array<Vec2, kNumLegs> com_above_foot_{};
  bool has_height_bounds_ = false;
  // Warm start of the condensed QP: the last solve's active constraints as
  // (time of their interval from that solve's start, leg, pyramid row), and its gait time.
  struct ActiveKey {
    double t;
    int leg, row;
  };
  std::vector<ActiveKey> last_active_;
  double last_gait_time_ = 0.0;
  bool export_requested_ = false;
  std::string exported_;
};

/// (5.23) w_MPC from the first input: [sum F; sum (p_i - r) x F_i], World, about the CoM.
Wrench calcMpcWrench(const std::array<Vec3, kNumLegs>& F, const std::array<Vec3, kNumLegs>& p,
                     const Vec3& p_WC);

}  // namespace trotlab
