// MPC solve time against the horizon N, both formulations (median and p99 reported by
// Google Benchmark's repetitions), and one whole 250 Hz control tick.
#include <benchmark/benchmark.h>

#include "control/locomotion_controller.hpp"
#include "sim/rollout.hpp"

namespace {

using namespace trotlab;

struct Fixture {
  std::shared_ptr<const Model> model = Model::load("hyqreal");
  ControllerSettings cs;
  std::unique_ptr<LocomotionController> ctrl;
  MpcInput in;
  explicit Fixture(int N) {
    cs.mpc.samples = N;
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

// One whole control tick with the MPC solving (every 10th tick at 25 Hz solves).
void BM_ControlTickC5(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  Plant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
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
BENCHMARK(BM_MpcBuildOnly)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlTickC5)->Unit(benchmark::kMicrosecond);
