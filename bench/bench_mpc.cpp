// MPC solve time against the horizon N, both formulations (median and p99 reported by
// Google Benchmark's repetitions), and one whole 250 Hz control tick.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "control/locomotion_controller.hpp"
#include "control/scaled_defaults.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"

namespace {

using namespace trotlab;

struct Fixture {
  std::shared_ptr<const Model> model = Model::load("hyqreal");
  ControllerSettings cs;
  std::unique_ptr<LocomotionController> ctrl;
  MpcInput in;
  explicit Fixture(int N) {
    cs.mpc.samples = N;
    resolveScaledDefaults(calcRobotScale(*model), cs);  // the MPC below takes cs.mpc directly
    ctrl = std::make_unique<LocomotionController>(model, findConfiguration("C5"), cs,
                                                  findGaitSequence("trot"));
    // A trotting situation: LF and RH in stance, moving forward.
    const RobotState x = standingState(*model);
    Data data(*model);
    setState(*model, data, x);
    calcFootKinematics(*model, data);
    in.gait_time = 0.30;
    in.p_WC = data.p_WC;
    in.p_WB = x.p_WB;
    in.v_WC = in.v_WB = Vec3(0.5, 0, 0);
    in.v_cmd_H = Vec3(0.5, 0, 0);
    in.stance = {false, true, true, false};
    for (int leg = 0; leg < kNumLegs; ++leg)
      in.p_contact[leg] = data.p_WF[leg] - Vec3(0, 0, model->description().legs[leg].foot_radius);
  }
};

void BM_MpcSolve(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  const MpcFormulation form = st.range(1) ? MpcFormulation::Sparse : MpcFormulation::Condensed;
  MpcController mpc(f.model->getTotalMass(), f.ctrl->getCentroidalInertia(), 0.45,
                    f.model->getNominalFootPositions(), f.ctrl->gait(), f.cs.mpc, form);
  int vars = 0;
  for (auto _ : st) {
    const MpcProblem pb = mpc.buildProblem(f.in);
    const MpcResult r = mpc.solve(pb);
    vars = r.qp_variables;
    st.counters["qp_iterations"] = r.qp_iterations;
    st.counters["solved"] = r.status == QpStatus::Solved;
    benchmark::DoNotOptimize(r.forces.data());
  }
  st.counters["qp_variables"] = vars;
}

void BM_MpcBuildOnly(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  MpcController mpc(f.model->getTotalMass(), f.ctrl->getCentroidalInertia(), 0.45,
                    f.model->getNominalFootPositions(), f.ctrl->gait(), f.cs.mpc,
                    MpcFormulation::Condensed);
  for (auto _ : st) {
    const MpcProblem pb = mpc.buildProblem(f.in);
    benchmark::DoNotOptimize(mpc.buildCondensedQp(pb));
  }
}

// Median and p99 of build + solve over 300 varied trot situations (gait phase, state noise),
// as the controller meets them; warm-started from the previous situation.
void BM_MpcSolveDistribution(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  const MpcFormulation form = st.range(1) ? MpcFormulation::Sparse : MpcFormulation::Condensed;
  MpcController mpc(f.model->getTotalMass(), f.ctrl->getCentroidalInertia(), 0.45,
                    f.model->getNominalFootPositions(), f.ctrl->gait(), f.cs.mpc, form);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> times;
  for (auto _ : st) {
    times.clear();
    for (int k = 0; k < 300; ++k) {
      MpcInput in = f.in;
      in.gait_time = 0.04 * k;
      const GaitSchedule& g = f.ctrl->gait();
      for (int leg = 0; leg < kNumLegs; ++leg) in.stance[leg] = !g.findLegPhase(leg, in.gait_time).swing;
      in.v_WC += Vec3(0.1 * U(rng), 0.05 * U(rng), 0.02 * U(rng));
      in.w_WB = Vec3(0.1 * U(rng), 0.1 * U(rng), 0.05 * U(rng));
      in.rpy = Vec3(0.03 * U(rng), 0.03 * U(rng), 0.0);
      const auto t0 = std::chrono::steady_clock::now();
      const MpcResult r = mpc.solve(mpc.buildProblem(in));
      benchmark::DoNotOptimize(r.forces.data());
      times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  std::sort(times.begin(), times.end());
  st.counters["median_us"] = times[times.size() / 2];
  st.counters["p99_us"] = times[static_cast<std::size_t>(0.99 * (times.size() - 1))];
}

// One whole control tick with the MPC solving (every 10th tick at 25 Hz solves).
void BM_ControlTickC5(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  ControllerSettings cs;
  LocomotionController ctrl(model, findConfiguration("C5"), cs, findGaitSequence("trot"));
  RolloutSettings rs;
  rs.duration = 1.0;
  rs.command.v_H = Vec3(0.5, 0, 0);
  runRollout(plant, ctrl, rs);  // bring it into a trot
  ControllerInput in;
  in.walking = true;
  in.command = rs.command;
  double t = rs.settle + rs.duration;
  for (auto _ : st) {
    in.t = t;
    in.gait_time = t - rs.settle;
    in.x = plant.getState();
    for (int leg = 0; leg < kNumLegs; ++leg) in.contact[leg] = plant.getContacts()[leg].active;
    benchmark::DoNotOptimize(ctrl.update(in).tau.data());
    t += 0.004;
  }
}

}  // namespace

BENCHMARK(BM_MpcSolve)
    ->ArgsProduct({{10, 20, 40, 80, 160}, {0, 1}})
    ->ArgNames({"N", "sparse"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcSolveDistribution)
    ->ArgsProduct({{10, 20, 40, 80, 160}, {0, 1}})
    ->ArgNames({"N", "sparse"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MpcBuildOnly)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlTickC5)->Unit(benchmark::kMicrosecond);
