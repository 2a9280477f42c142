// One whole-body-control tick (QP build + solve) on the states of a C7 and a C8 trot: the
// ticks of a 4 s HyQReal rollout at 0.5 m/s replayed one by one, each timed; median and p99.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "control/distribution/wbc.hpp"
#include "control/locomotion_controller.hpp"
#include "control/scaled_defaults.hpp"
#include "models/composite_inertia.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"

namespace {

using namespace trotlab;

void BM_WbcTick(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  const ControlConfiguration config = findConfiguration(st.range(0) == 7 ? "C7" : "C8");
  LocomotionController ctrl(model, config, ControllerSettings{}, findGaitSequence("trot"));
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), PlantSettings{});
  RolloutSettings rs;
  rs.command.v_H = Vec3(0.5, 0, 0);
  rs.duration = 4.0;
  const RolloutResult r = runRollout(plant, ctrl, rs);
  const ControllerSettings& cs = ctrl.settings();
  WholeBodyController wbc(model, cs.mapper, cs.legs, cs.wbc, model->getTotalMass(),
                          ctrl.getCentroidalInertia());
  Data data(*model);
  std::vector<double> times;
  long relaxed = 0;
  for (auto _ : st) {
    times.clear();
    relaxed = 0;
    for (const RolloutSample& s : r.samples) {
      ControllerInput in;
      in.x = s.x;
      in.t = s.t;
      setState(*model, data, s.x);
      calcDynamics(*model, data);
      DistributionInput d;
      d.in = &in;
      d.data = &data;
      d.w_d = s.ctrl.w_d;
      d.stance = s.ctrl.stance;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        d.p_contact[leg] = data.p_WF[leg] - model->description().legs[leg].foot_radius * Vec3::UnitZ();
        d.normals[leg] = Vec3::UnitZ();
      }
      d.q_d = s.ctrl.q_d;
      d.qd_d = s.ctrl.qd_d;
      d.qdd_d = s.ctrl.qdd_d;
      const auto t0 = std::chrono::steady_clock::now();
      const WbcSolution sol = wbc.solve(d);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      relaxed += !(sol.swing_hard && sol.torque_limited);
      benchmark::DoNotOptimize(sol.tau.data());
    }
  }
  if (times.empty()) {
    st.SkipWithError("the rollout recorded no ticks");
    return;
  }
  std::sort(times.begin(), times.end());
  st.counters["ticks"] = static_cast<double>(times.size());
  st.counters["median_us"] = 1e6 * times[times.size() / 2];
  st.counters["p99_us"] = 1e6 * times[std::min(times.size() - 1, times.size() * 99 / 100)];
  st.counters["relaxed_ticks"] = static_cast<double>(relaxed);
  st.counters["rollout_rtf"] = r.end_time / r.wall_time;
  st.SetLabel(config.name + " HyQReal trot 0.5 m/s");
}

}  // namespace

// Arg: configuration (7 = C7, 8 = C8).
BENCHMARK(BM_WbcTick)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(3);
