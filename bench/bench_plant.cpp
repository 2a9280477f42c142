// Plant cost: one simulated second of a robot standing under joint PD control.
#include <benchmark/benchmark.h>

#include "sim/plant.hpp"

namespace {

using namespace trotlab;

void BM_PlantStandOneSecond(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  PlantSettings ps;
  ps.time_step = st.range(0) * 1e-6;
  Plant plant(model, std::make_shared<FlatTerrain>(), ps);
  const Vec12 q0 = model->getNominalJointAngles();
  double fz = 0.0;
  for (auto _ : st) {
    RobotState x;
    x.p_WB.z() = model->getNominalTrunkHeight() + 0.005;
    x.q = q0;
    plant.reset(x);
    for (int k = 0; k < 250; ++k) {  // 250 Hz joint PD, 1 s
      const RobotState s = plant.getState();
      Vec12 tau = 800.0 * (q0 - s.q) - 20.0 * s.u.tail<12>();
      plant.setJointTorques(tau);
      plant.advance(0.004);
    }
    fz = 0.0;
    for (const auto& c : plant.getContacts()) fz += c.force_W.z();
  }
  st.counters["sum_Fz_over_mg"] = fz / (model->getTotalMass() * kGravity);
  st.counters["height"] = plant.getState().p_WB.z();
}

}  // namespace

BENCHMARK(BM_PlantStandOneSecond)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);
