// Plant cost: one simulated second of a robot standing under joint PD control.
#include <benchmark/benchmark.h>

#include "control/configuration.hpp"
#include "sim/rollout.hpp"
#include "sim/simbody_plant.hpp"
#include "sim/srb_plant.hpp"

namespace {

using namespace trotlab;

void BM_PlantStandOneSecond(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  PlantSettings ps;
  ps.time_step = st.range(0) * 1e-6;
  SimbodyPlant plant(model, std::make_shared<FlatTerrain>(), ps);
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

namespace {

// A 10 s trot at 0.5 m/s on flat ground (HyQReal; C1 = PD trunk control, C5 = MPC + IC) on
// either plant. Counters: the rollout's real-time factor, the plant's own (simulated time /
// time inside Plant::applyControl and Plant::advance) and the plant's share of the rollout's
// wall time (the rest is the controller).
void BM_Rollout10s(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  PlantSettings ps;
  ps.model = st.range(0) == 0 ? "simbody" : "srb";
  const ControlConfiguration config = findConfiguration(st.range(1) == 1 ? "C1" : "C5");
  RolloutSettings rs;
  rs.duration = 10.0;
  rs.command.v_H.x() = 0.5;
  RolloutResult r;
  long steps = 0, passes = 0;
  for (auto _ : st) {
    const auto plant = makePlant(model, std::make_shared<FlatTerrain>(), ps);
    ControllerSettings cs;
    LocomotionController controller(model, config, cs, findGaitSequence(cs.gait.sequence));
    r = runRollout(*plant, controller, rs, {}, false);
    if (const auto* srb = dynamic_cast<const SrbPlant*>(plant.get())) {
      steps = srb->getStepCount();
      passes = srb->getPlacementPasses();
    }
  }
  if (passes > 0) st.counters["placement_passes_per_tick"] = passes / (r.end_time * 250.0);
  if (steps > 0) st.counters["cvode_steps_per_tick"] = steps / (r.end_time * 250.0);
  const double simulated = r.end_time;
  st.counters["status_ok"] = r.status == RolloutStatus::Ok;
  st.counters["rtf"] = simulated / r.wall_time;
  st.counters["plant_rtf"] = simulated / r.plant_time;
  st.counters["plant_share"] = r.plant_time / r.wall_time;
  st.SetLabel(ps.model + " " + config.name);
}

}  // namespace

// Args: plant (0 simbody, 1 srb), configuration (1 = C1, 5 = C5).
BENCHMARK(BM_Rollout10s)
    ->Args({0, 1})->Args({1, 1})->Args({0, 5})->Args({1, 5})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)
    ->ReportAggregatesOnly(false);

namespace {

// Setting up a controller (C1, HyQReal): with a fresh model instance (arg 0: the workspace
// reach's IK is computed) and with the same instance again (arg 1: memoised, as in a sweep or
// a tuning run, whose runs share one model per robot).
void BM_ControllerSetUp(benchmark::State& st) {
  const auto shared = Model::load("hyqreal");
  const ControlConfiguration config = findConfiguration("C1");
  for (auto _ : st) {
    st.PauseTiming();
    const auto model = st.range(0) == 0 ? Model::load("hyqreal") : shared;
    st.ResumeTiming();
    ControllerSettings cs;
    LocomotionController controller(model, config, cs, findGaitSequence(cs.gait.sequence));
    benchmark::DoNotOptimize(controller.getTaskRate());
  }
}

}  // namespace

BENCHMARK(BM_ControllerSetUp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

namespace {

// The reduced plant alone: one simulated second of standing on four feet, each pushed with a
// quarter of the weight plus a fore-aft force that changes every hold (front and hind feet
// opposite, so that the body stays), 250 holds.
void BM_SrbPlantStandOneSecond(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  PlantSettings ps;
  ps.model = "srb";
  SrbPlant plant(model, std::make_shared<FlatTerrain>(), ps);
  ControllerOutput out;
  out.q_d = model->getNominalJointAngles();
  out.stance.fill(true);
  const double w = model->getTotalMass() * kGravity;
  // Vertical shares that put the weight's line through the CoM (no pitching moment).
  const auto& p_BF = model->getNominalFootPositions();
  const double x_c = plant.getCenterOfMassInTrunk().x();
  const double x_f = 0.5 * (p_BF[LF].x() + p_BF[RF].x()), x_h = 0.5 * (p_BF[LH].x() + p_BF[RH].x());
  const double front = 0.5 * w * (x_c - x_h) / (x_f - x_h), hind = 0.5 * w - front;
  long steps = 0;
  for (auto _ : st) {
    plant.reset(standingState(*model));
    for (int k = 0; k < 250; ++k) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        out.F_c[leg] = Vec3((isFront(leg) ? 0.02 : -0.02) * w * std::sin(0.1 * k), 0.0,
                             isFront(leg) ? front : hind);
      }
      plant.applyControl(out);
      plant.advance(0.004);
    }
    steps = plant.getStepCount();
  }
  st.counters["cvode_steps_per_tick"] = steps / 250.0;
  st.counters["height"] = plant.getState().p_WB.z();
}

}  // namespace

BENCHMARK(BM_SrbPlantStandOneSecond)->Unit(benchmark::kMillisecond);
