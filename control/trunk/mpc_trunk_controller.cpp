#include "control/trunk/mpc_trunk_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace trotlab {

MpcTrunkController::MpcTrunkController(std::unique_ptr<MpcController> mpc,
                                       const MpcSettings& settings, double task_rate,
                                       PdTrunkController& fallback)
    : mpc_(std::move(mpc)), rate_(settings.rate), task_rate_(task_rate), fallback_(fallback) {
  ticks_per_solve_ = std::max(1, static_cast<int>(std::lround(task_rate / settings.rate)));
  measured_latency_ = settings.latency == "measured";
  fixed_latency_ = measured_latency_ ? 0.0 : std::stod(settings.latency);  // checked by the caller
  compensate_ = settings.delay_compensation != 0;
}

double MpcTrunkController::calcCompensatedDelay() const {
  double latency = fixed_latency_;
  if (measured_latency_) {
    // The median of the recent solves: a plan that takes longer arrives a little after its
    // first sample and is indexed from there; planning for the slowest solve would delay
    // every plan by more than most need (a fine-sampled MPC tracks worse for it).
    latency = 0.0;
    const int n = std::min<int>(solves_, recent_solve_times_.size());
    std::array<double, 8> recent = recent_solve_times_;
    for (int i = 1; i < n; ++i) {  // insertion sort of the n recorded
      for (int j = i; j > 0 && recent[j - 1] > recent[j]; --j) std::swap(recent[j - 1], recent[j]);
    }
    if (n) latency = recent[n / 2];
  }
  // The plan acts from the first control tick at or after the latency.
  return std::ceil(latency * task_rate_ - 1e-6) / task_rate_;
}

std::vector<HeldForces> MpcTrunkController::calcHeldForces(double t, double delay) const {
  std::vector<HeldForces> held;
  const double dt = mpc_->getSamplingTime();
  const int n = static_cast<int>(last_.forces.size());
  double tau = t;
  const double t_end = t + delay;
  while (tau < t_end - 1e-12 && n > 0) {
    // The sample in force at tau (the index rule of calcCommand), to its end or t_end (the
    // pieces add up to the delay: a boundary that rounding puts at tau moves on a sample).
    const int j = std::clamp(static_cast<int>(std::floor((tau - t_solution_) / dt + 1e-9)), 0, n - 1);
    double end = j == n - 1 ? t_end : std::min(t_end, t_solution_ + (j + 1) * dt);
    if (!(end > tau)) end = std::min(t_end, tau + dt);
    held.push_back({end - tau, last_.forces[j]});
    tau = end;
  }
  return held;
}

bool MpcTrunkController::isPlanUsable(double t) const {
  // An open-loop plan goes stale: it is used for two MPC periods at most.
  if (!have_solution_) return false;
  const int j = static_cast<int>(std::floor((t - t_solution_) / mpc_->getSamplingTime() + 1e-9));
  return j < static_cast<int>(last_.forces.size()) &&
         t - t_solution_ <= 2.0 / rate_ + plan_latency_ + 1e-9;
}

void MpcTrunkController::reset() {
  have_solution_ = false;
  pending_.reset();
  log_.clear();
  solves_ = 0;
  recent_solve_times_.fill(0.0);
}

TrunkCommand MpcTrunkController::calcCommand(const TrunkContext& c) {
  const ControllerInput& in = *c.in;
  const Data& data = *c.data;
  TrunkCommand cmd;
  const bool solve_now = !pending_ && (!have_solution_ || c.tick % ticks_per_solve_ == 0);
  bool applied_now = false;
  if (solve_now) {
    const auto t0 = std::chrono::steady_clock::now();
    MpcInput mi;
    mi.gait_time = in.gait_time;
    mi.walking = in.walking;
    const Mat3& R_WB = c.R_WB;
    mi.rpy = Vec3(std::atan2(R_WB(2, 1), R_WB(2, 2)), std::asin(std::clamp(-R_WB(2, 0), -1.0, 1.0)),
                  std::atan2(R_WB(1, 0), R_WB(0, 0)));
    mi.p_WC = data.p_WC;
    mi.v_WC = data.v_WC;
    mi.w_WB = in.x.u.head<3>();
    mi.v_WB = in.x.u.segment<3>(3);
    mi.p_WB = in.x.p_WB;
    mi.stance = c.stance;
    mi.p_contact = c.p_contact;
    mi.next_foothold = c.next_foothold;
    mi.has_next_foothold = in.walking;
    mi.v_cmd_H = in.walking ? in.command.v_H : Vec3::Zero();
    mi.yaw_rate = in.walking ? in.command.yaw_rate : 0.0;
    // Delay compensation: the plan will act only after the latency, with the plan in use
    // held until then, so it is solved from the state predicted for then (not where the PD
    // fallback acts meanwhile: its wrench is not the MPC's model).
    double delay = compensate_ ? calcCompensatedDelay() : 0.0;
    if (delay > 0.0 && !isPlanUsable(in.t + delay)) delay = 0.0;
    if (delay > 0.0) mi = mpc_->calcDelayedInput(mi, calcHeldForces(in.t, delay));
    const MpcProblem pb = mpc_->buildProblem(mi);
    MpcResult r = mpc_->solve(pb);
    cmd.mpc_solved = true;
    MpcSolveRecord rec;
    rec.t = in.t;
    rec.t_origin = in.t + delay;
    rec.status = r.status;
    rec.variables = r.qp_variables;
    rec.iterations = r.qp_iterations;
    rec.dt = pb.dt;
    rec.solve_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (logging_) {
      rec.x_ref = pb.x_ref;
      rec.x_pred = r.status == QpStatus::Solved ? r.x_pred
                   : have_solution_            ? last_.x_pred
                                               : std::vector<MpcState>{};
      // A failed solve logs the plan in use, whose first sample is its own.
      if (r.status != QpStatus::Solved && have_solution_) rec.t_origin = t_solution_;
    }
    recent_solve_times_[solves_++ % recent_solve_times_.size()] = rec.solve_time;
    if (r.status == QpStatus::Solved) {
      const double latency = measured_latency_ ? rec.solve_time : fixed_latency_;
      // A compensated plan starts at its first sample, or when the solve is done if later.
      pending_ = PendingPlan{std::move(r), rec.t_origin, in.t + std::max(latency, delay)};
    } else {
      rec.fallback = true;
    }
    log_.push_back(std::move(rec));
  }
  if (pending_ && in.t + 1e-9 >= pending_->t_apply) {
    // The plan's latency has passed: it replaces the one in use, indexed from its first
    // sample (the time of the state it was solved from, or the compensated delay later).
    last_ = std::move(pending_->result);
    t_solution_ = pending_->t_origin;
    plan_latency_ = std::max(0.0, pending_->t_apply - pending_->t_origin);
    have_solution_ = true;
    applied_now = true;
    pending_.reset();
  }
  // (5.23) from the input in force now: the newest solution's first input, or, after a
  // failed solve, the last good solution shifted to the current time.
  std::array<Vec3, kNumLegs> F;
  F.fill(Vec3::Zero());
  cmd.source = 1;
  bool ok = have_solution_;
  if (ok) {
    const int j = static_cast<int>(std::floor((in.t - t_solution_) / mpc_->getSamplingTime() + 1e-9));
    if (!isPlanUsable(in.t)) {
      ok = false;
    } else {
      F = last_.forces[j];
      if (j > 0 || (solve_now && log_.back().fallback)) cmd.source = 2;
    }
  }
  if (!ok) {
    // No usable MPC solution: the baseline PD trunk controller with gravity compensation.
    w_mpc_ = fallback_.calcWrench(c, 1.0 / task_rate_, true);
    cmd.source = 3;
  } else if (solve_now || applied_now || cmd.source == 2) {
    // Held (zero-order hold) until the next solve: w_MPC about the CoM at solve time.
    w_mpc_ = calcMpcWrench(F, c.p_contact, data.p_WC);
  }
  cmd.w_d = w_mpc_;
  return cmd;
}

}  // namespace trotlab
