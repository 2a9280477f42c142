#pragma once
// The MPC as a trunk controller (5.22)-(5.23): solves at mpc.rate, holds the plan's first
// input (optionally after a latency), falls back to the last plan shifted and then to the PD
// trunk controller with gravity compensation.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "control/trunk/mpc.hpp"
#include "control/trunk/pd_trunk_controller.hpp"

namespace trotlab {

/// One MPC solve, for logs (Fig. 5.4) and statistics.
struct MpcSolveRecord {
  double t = 0.0;         ///< [s] time of the measured state the solve started from
  double t_origin = 0.0;  ///< [s] time of the plan's first sample (t + the compensated delay)
  QpStatus status = QpStatus::Solved;
  int variables = 0, iterations = 0;
  double solve_time = 0.0;  ///< [s] wall clock of build + solve
  double dt = 0.0;          ///< sampling time [s]
  std::vector<MpcState> x_ref, x_pred;
  bool fallback = false;    ///< the controller used a fallback after this solve
};

class MpcTrunkController final : public TrunkController {
 public:
  /// `fallback`: the PD controller used when no plan is usable (it must outlive this).
  /// task_rate [Hz]: control ticks per second (settings.rate divides it).
  MpcTrunkController(std::unique_ptr<MpcController> mpc, const MpcSettings& settings,
                     double task_rate, PdTrunkController& fallback);
  /// Forgets the plans, the log and the solve times (the held wrench stays until the next
  /// solve).
  void reset();
  TrunkCommand calcCommand(const TrunkContext& c) override;
  /// The MPC wrench in use (5.23), held between solves [N, N m].
  const Wrench& getHeldWrench() const { return w_mpc_; }
  MpcController& mpc() { return *mpc_; }
  const std::vector<MpcSolveRecord>& getLog() const { return log_; }
  void setLogging(bool on) { logging_ = on; }

 private:
  /// The delay a solve started at the present is compensated for [s]: the latency (the
  /// measured one: the median of the last solves), in whole control ticks.
  double calcCompensatedDelay() const;
  /// The forces the plan in use applies over [t, t + delay] (pieces adding up to delay).
  std::vector<HeldForces> calcHeldForces(double t, double delay) const;
  /// Whether the plan in use still acts at time t (not past its samples, not stale).
  bool isPlanUsable(double t) const;
  std::unique_ptr<MpcController> mpc_;
  double rate_, task_rate_;
  PdTrunkController& fallback_;
  int ticks_per_solve_ = 10;
  bool measured_latency_ = false;
  double fixed_latency_ = 0.0;  ///< [s]
  bool compensate_ = true;      ///< mpc.delay_compensation
  bool have_solution_ = false;
  double t_solution_ = 0.0;     ///< [s] time of the first sample of the plan in use
  double plan_latency_ = 0.0;   ///< [s] how long after its first sample the plan took effect
  MpcResult last_;
  /// A solved plan waiting for its latency to pass (mpc.latency); no new solve starts
  /// while one is pending, as a solver busy on a robot.
  struct PendingPlan {
    MpcResult result;
    double t_origin = 0.0, t_apply = 0.0;
  };
  std::optional<PendingPlan> pending_;
  std::array<double, 8> recent_solve_times_{};  ///< [s] ring of the last solves' times
  int solves_ = 0;
  Wrench w_mpc_;
  bool logging_ = false;
  std::vector<MpcSolveRecord> log_;
};

}  // namespace trotlab
