// The metrics record against hand-computed values, and the batch runner's independence of
// its thread count.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/batch.hpp"
#include "analysis/rollout_metrics.hpp"

namespace trotlab {
namespace {

// A synthetic run: velocity error e_x = +-a alternating (mean 0, RMS a), e_y = b
// constant, roll = c t; MPC solve times 1..100 ms.
TEST(RolloutMetrics, MatchHandComputedStatistics) {
  RolloutResult r;
  const double a = 0.2, b = -0.05, c = 0.01;
  for (int k = 0; k <= 100; ++k) {
    RolloutSample s;
    s.t = 0.01 * k;
    s.v_cmd_H = Vec3(0.5, 0.0, 0.0);
    s.v_H = Vec3(0.5 - (k % 2 ? a : -a), -b, 0.0);
    s.rpy = Vec3(c * s.t, 0.0, 0.0);
    s.x.p_WB = Vec3(0.3 * s.t, 0.4 * s.t, 0.6);
    r.samples.push_back(s);
  }
  for (int i = 1; i <= 100; ++i) {
    MpcSolveRecord rec;
    rec.solve_time = 0.001 * i;
    rec.status = i == 7 ? QpStatus::MaxIterations : QpStatus::Solved;
    r.mpc_solves.push_back(rec);
  }
  TouchdownEvent e;
  e.leg = 1;
  for (double err : {0.03, 0.04}) {
    e.t_touchdown = 0.5;
    e.error_apex = err;
    r.touchdowns.push_back(e);
  }
  e.t_touchdown = 0.05;  // before the window: not counted
  e.error_apex = 1.0;
  r.touchdowns.push_back(e);
  r.end_time = 1.0;
  r.wall_time = 0.5;
  // Window [0.1, 1.0]: samples 10..100, 91 of them, 46 even (e_x = -a) and 45 odd.
  const RolloutMetrics m = calcRolloutMetrics(r, 0.6, 0.1, 1.0, 25.0);
  EXPECT_NEAR(m.mean_verr_x, a * (45.0 - 46.0) / 91.0, 1e-12);
  EXPECT_NEAR(m.rms_verr_x, a, 1e-12);
  EXPECT_NEAR(m.max_verr_x, a, 1e-12);
  EXPECT_NEAR(m.mean_verr_y, b, 1e-12);
  EXPECT_NEAR(m.rms_verr, std::hypot(a, b), 1e-12);
  EXPECT_NEAR(m.max_roll, c * 1.0, 1e-12);
  double sum2 = 0.0;
  for (int k = 10; k <= 100; ++k) sum2 += std::pow(c * 0.01 * k, 2);
  EXPECT_NEAR(m.rms_roll, std::sqrt(sum2 / 91.0), 1e-12);
  EXPECT_NEAR(m.distance, 0.5, 1e-12);  // |(0.3, 0.4)| over 1 s
  EXPECT_NEAR(m.rms_height_error, 0.0, 1e-12);
  EXPECT_EQ(m.prediction[1].touchdowns, 2);
  EXPECT_NEAR(m.prediction[1].rms, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2), 1e-12);
  EXPECT_NEAR(m.prediction_all.max, 0.04, 1e-12);
  EXPECT_EQ(m.prediction_all.touchdowns, 2);
  EXPECT_EQ(m.mpc_solves, 100);
  EXPECT_EQ(m.mpc_failures, 1);
  // Nearest rank: the median of 1..100 ms is the 50th, p99 the 99th; the period is 40 ms.
  EXPECT_NEAR(m.mpc_solve_time_median, 0.050, 1e-12);
  EXPECT_NEAR(m.mpc_solve_time_p99, 0.099, 1e-12);
  EXPECT_NEAR(m.mpc_solve_time_max, 0.100, 1e-12);
  EXPECT_EQ(m.mpc_overruns, 60);
  EXPECT_NEAR(m.real_time_factor, 2.0, 1e-12);
  EXPECT_FALSE(m.fell());
  // Every metric has a header and a cell; fall_time is empty when it did not fall.
  EXPECT_EQ(metricHeaders().size(), metricCells(m).size());
  EXPECT_EQ(metricCells(m)[1], "");
  r.status = RolloutStatus::Fell;
  EXPECT_EQ(metricCells(calcRolloutMetrics(r, 0.6, 0.1, 1.0))[1], "1");
  // Outcome and compute columns split the record.
  EXPECT_EQ(metricHeaders(true, false).size() + metricHeaders(false, true).size(),
            metricHeaders().size());
  EXPECT_EQ(metricHeaders(false, true).front(), "mpc_solve_time_median[s]");
}

// The same rollouts on 1, 2 and 4 threads: identical outcome metrics, in job order.
TEST(Batch, ResultsDoNotDependOnTheThreadCount) {
  RolloutJobBuilder builder;
  std::vector<RolloutJob> jobs;
  for (const char* robot : {"hyq", "hyqreal"}) {
    for (const char* c : {"C1", "C5"}) {
      Settings st;
      st.robot = robot;
      st.controller = c;
      st.rollout.duration = 0.4;
      st.rollout.settle = 0.2;
      st.rollout.ramp = 0.1;
      st.rollout.command.v_H.x() = 0.3;
      jobs.push_back(builder.build(st, std::string(robot) + "_" + c));
    }
  }
  EXPECT_EQ(jobs[0].model, jobs[1].model) << "one Model per robot";
  std::vector<std::vector<std::string>> reference;
  for (int threads : {1, 2, 4}) {
    BatchOptions o;
    o.jobs = threads;
    o.keep_results = false;
    std::size_t calls = 0;
    o.on_done = [&](std::size_t, const RolloutJob&, const RolloutOutcome& out) {
      ++calls;
      EXPECT_FALSE(out.result.samples.empty()) << "on_done sees the full result";
    };
    const std::vector<RolloutOutcome> out = runBatch(jobs, o);
    ASSERT_EQ(out.size(), jobs.size());
    EXPECT_EQ(calls, jobs.size());
    std::vector<std::vector<std::string>> cells;
    for (const auto& r : out) {
      EXPECT_TRUE(r.result.samples.empty()) << "freed (keep_results = false)";
      cells.push_back(metricCells(r.metrics, true, false));
    }
    if (reference.empty()) reference = cells;
    EXPECT_EQ(cells, reference) << threads << " threads";
  }
}

// Bad settings are refused when the job is built, not on a worker thread.
TEST(Batch, BadSettingsAreRefusedWhenTheJobIsBuilt) {
  RolloutJobBuilder builder;
  Settings st;
  st.controller = "C1";
  st.rollout.log_mpc = true;  // C1 has no MPC
  EXPECT_THROW(builder.build(st, "x"), InputError);
  st.rollout.log_mpc = false;
  st.switches = {"C9@1"};
  EXPECT_THROW(builder.build(st, "x"), InputError);
  st.switches = {};
  st.pushes = {"700@x"};
  EXPECT_THROW(builder.build(st, "x"), InputError);
}

}  // namespace
}  // namespace trotlab
