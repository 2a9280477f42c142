// One control tick's dynamics work (M, h, J_c, Jdot_c u, w_l) and its parts.
#include <benchmark/benchmark.h>

#include <random>

#include "control/gait/gait.hpp"
#include "control/gait/swing.hpp"
#include "models/model.hpp"

namespace {

using namespace trotlab;

RobotState randomState(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  RobotState x;
  x.p_WB = Vec3(U(rng), U(rng), 0.6);
  x.quat_WB = Quat(Eigen::AngleAxisd(0.2 * U(rng), Vec3::UnitX()) *
                   Eigen::AngleAxisd(0.2 * U(rng), Vec3::UnitY()) *
                   Eigen::AngleAxisd(U(rng), Vec3::UnitZ()));
  x.q = model.getNominalJointAngles();
  for (int j = 0; j < kNumJoints; ++j) x.q[j] += 0.1 * U(rng);
  for (int i = 0; i < kNumDofs; ++i) x.u[i] = U(rng);
  return x;
}

void benchTick(benchmark::State& st, const char* robot, int what) {
  const auto model = Model::load(robot);
  Data data(*model);
  std::mt19937 rng(1);
  const RobotState x = randomState(*model, rng);
  Vec12 qdd = Vec12::Constant(3.0);
  for (auto _ : st) {
    setState(*model, data, x);
    switch (what) {
      case 0:  // the whole tick
        calcMassMatrix(*model, data);
        calcBiasForces(*model, data);
        calcFootKinematics(*model, data);
        benchmark::DoNotOptimize(calcLegInertiaWrench(*model, data, qdd));
        break;
      case 1: calcMassMatrix(*model, data); break;
      case 2: calcBiasForces(*model, data); break;
      case 3: calcFootKinematics(*model, data); break;
      default: break;  // setState alone
    }
    benchmark::DoNotOptimize(data.M.data());
    benchmark::ClobberMemory();
  }
}

void BM_Tick_M_h_Jc_wl_HyQReal(benchmark::State& st) { benchTick(st, "hyqreal", 0); }
void BM_Tick_M_h_Jc_wl_HyQ(benchmark::State& st) { benchTick(st, "hyq", 0); }
void BM_SetState(benchmark::State& st) { benchTick(st, "hyqreal", 4); }
void BM_MassMatrix(benchmark::State& st) { benchTick(st, "hyqreal", 1); }
void BM_BiasForces(benchmark::State& st) { benchTick(st, "hyqreal", 2); }
void BM_FootKinematics(benchmark::State& st) { benchTick(st, "hyqreal", 3); }

void BM_LegIk(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  const LegKinematics& kin = model->legKinematics(LF);
  const Vec3 q0 = model->getNominalJointAngles().head<3>();
  const Vec3 target = kin.calcFootPosition(q0 + Vec3(0.05, 0.1, -0.1));
  for (auto _ : st) benchmark::DoNotOptimize(solveLegIk(kin, target, q0, q0));
}

void BM_SwingReference4Legs(benchmark::State& st) {
  const auto model = Model::load("hyqreal");
  const GaitSchedule gait(findGaitSequence("trot"), 1.4, 0.6);
  Vec12 q_prev = model->getNominalJointAngles();
  double t = 0.0;
  for (auto _ : st) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const FootReference ref = calcFootReference(gait, 0.1, leg, t,
                                                  model->getNominalFootPositions()[leg],
                                                  Vec3(0.5, 0, 0));
      const JointReference jr =
          calcJointReference(model->legKinematics(leg), leg, ref, q_prev.segment<3>(3 * leg),
                             model->getNominalJointAngles().segment<3>(3 * leg));
      q_prev.segment<3>(3 * leg) = jr.q;
    }
    t += 0.004;
    benchmark::DoNotOptimize(q_prev.data());
  }
}

}  // namespace

BENCHMARK(BM_Tick_M_h_Jc_wl_HyQReal);
BENCHMARK(BM_Tick_M_h_Jc_wl_HyQ);
BENCHMARK(BM_SetState);
BENCHMARK(BM_MassMatrix);
BENCHMARK(BM_BiasForces);
BENCHMARK(BM_FootKinematics);
BENCHMARK(BM_LegIk);
BENCHMARK(BM_SwingReference4Legs);
