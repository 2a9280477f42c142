// The tuner on analytic objectives through the same parameter, bounds and log-scale
// machinery the rollout tuning uses, and the run cost's ordering of fallen runs.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tuning/tune.hpp"
#include "tuning/tuner.hpp"

namespace trotlab {
namespace {

TuneParameter param(double lo, double hi, bool log, double init) {
  TuneParameter p;
  p.keys = {"x"};
  p.lo = lo, p.hi = hi, p.log = log, p.init = init;
  return p;
}

TEST(TuneParameter, MapsTheUnitIntervalOntoItsScale) {
  const TuneParameter lin = param(-2.0, 3.0, false, 0.0), lg = param(1e-3, 10.0, true, 1.0);
  EXPECT_DOUBLE_EQ(lin.toValue(0.0), -2.0);
  EXPECT_DOUBLE_EQ(lin.toValue(1.0), 3.0);
  EXPECT_DOUBLE_EQ(lin.toValue(0.5), 0.5);
  EXPECT_NEAR(lg.toValue(0.5), std::sqrt(1e-3 * 10.0), 1e-12);  // geometric midpoint
  EXPECT_NEAR(lg.toValue(lg.toUnit(0.37)), 0.37, 1e-12);
  EXPECT_DOUBLE_EQ(lg.toValue(-0.3), 1e-3);  // clamped: never outside the bounds
  EXPECT_DOUBLE_EQ(lg.toValue(1.7), 10.0);
  TuneParameter n = param(5, 80, false, 20);
  n.integer = true;
  EXPECT_EQ(n.toValue(0.1), std::round(5 + 0.1 * 75));
}

// A quadratic with its minimum at x = 1 (linear scale) and y = 0.1 (log scale, 1e-4 .. 10):
// BOBYQA finds it, and no evaluation leaves the box.
TEST(Tuner, FindsTheMinimumOfAQuadraticOnLinearAndLogScales) {
  const std::vector<TuneParameter> ps{param(-2.0, 3.0, false, -1.5), param(1e-4, 10.0, true, 5.0)};
  TunerSettings s;
  s.max_evals = 300;
  s.xtol_rel = 1e-10;
  s.ftol_rel = 1e-14;
  bool inside = true;
  const auto out = runTuner(ps, s, 0, [&](const std::vector<double>& v) {
    inside = inside && v[0] >= -2.0 && v[0] <= 3.0 && v[1] >= 1e-4 && v[1] <= 10.0;
    const double a = v[0] - 1.0, b = std::log10(v[1]) + 1.0;
    return TuneValue{a * a + 3.0 * b * b, {}};
  });
  const TuneStep& best = out.steps[out.best];
  EXPECT_TRUE(inside);
  EXPECT_NEAR(best.values[0], 1.0, 1e-3);
  EXPECT_NEAR(best.values[1], 0.1, 1e-3);
  EXPECT_EQ(out.steps.front().index, 0);
  EXPECT_DOUBLE_EQ(out.steps.front().values[0], -1.5) << "the initial point comes first";
  for (std::size_t i = 1; i < out.steps.size(); ++i) {
    EXPECT_LE(out.steps[i].best, out.steps[i - 1].best) << "best so far never rises";
  }
}

// Rosenbrock's valley from (-1.2, 1): its minimum (1, 1), by two algorithms.
TEST(Tuner, FindsRosenbrocksMinimum) {
  for (const char* algorithm : {"LN_BOBYQA", "LN_SBPLX"}) {
    const std::vector<TuneParameter> ps{param(-2.0, 2.0, false, -1.2), param(-2.0, 2.0, false, 1.0)};
    TunerSettings s;
    s.algorithm = algorithm;
    s.max_evals = 4000;
    s.xtol_rel = 1e-12;
    s.ftol_rel = 1e-16;
    const auto out = runTuner(ps, s, 0, [](const std::vector<double>& v) {
      const double a = 1.0 - v[0], b = v[1] - v[0] * v[0];
      return TuneValue{a * a + 100.0 * b * b, {}};
    });
    EXPECT_NEAR(out.steps[out.best].values[0], 1.0, 1e-2) << algorithm;
    EXPECT_NEAR(out.steps[out.best].values[1], 1.0, 2e-2) << algorithm;
  }
}

// min x subject to x >= 0.6: COBYLA takes the constraint itself, BOBYQA through the
// penalty; both end at the bound, and a global algorithm with a seed is reproducible.
TEST(Tuner, HonoursConstraintsAndSeeds) {
  const std::vector<TuneParameter> ps{param(0.0, 1.0, false, 0.9)};
  auto f = [](const std::vector<double>& v) { return TuneValue{v[0], {0.6 - v[0]}}; };
  for (const char* algorithm : {"LN_COBYLA", "LN_BOBYQA"}) {
    TunerSettings s;
    s.algorithm = algorithm;
    s.max_evals = 200;
    s.penalty = 100.0;
    const auto out = runTuner(ps, s, 1, f);
    EXPECT_EQ(out.nlopt_constraints, std::string(algorithm) == "LN_COBYLA") << algorithm;
    EXPECT_NEAR(out.steps[out.best].values[0], 0.6, 2e-3) << algorithm;
    EXPECT_LE(out.steps[out.best].value.constraints[0], 1e-6) << "the best point is feasible";
  }
  TunerSettings s;
  s.algorithm = "GN_CRS2_LM";
  s.max_evals = 60;
  s.seed = 7;
  auto g = [](const std::vector<double>& v) { return TuneValue{std::sin(9 * v[0]) + v[0], {}}; };
  const auto a = runTuner(ps, s, 0, g), b = runTuner(ps, s, 0, g);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) EXPECT_EQ(a.steps[i].u, b.steps[i].u);
}

// G_MLSL_LDS: low-discrepancy starts, each refined by its local algorithm.
TEST(Tuner, MultiLevelSingleLinkageWithALocalAlgorithm) {
  const std::vector<TuneParameter> ps{param(-2.0, 3.0, false, -1.5), param(-2.0, 3.0, false, 2.5)};
  TunerSettings s;
  s.algorithm = "G_MLSL_LDS";
  s.local_algorithm = "LN_BOBYQA";
  s.max_evals = 1500;
  const auto out = runTuner(ps, s, 0, [](const std::vector<double>& v) {
    return TuneValue{(v[0] - 0.5) * (v[0] - 0.5) + (v[1] + 1.0) * (v[1] + 1.0), {}};
  });
  EXPECT_NEAR(out.steps[out.best].values[0], 0.5, 1e-3);
  EXPECT_NEAR(out.steps[out.best].values[1], -1.0, 1e-3);
}

TEST(Tuner, RefusesUnknownAndGradientAlgorithms) {
  EXPECT_THROW(checkTuneAlgorithm("algorithm", "LN_NOSUCH"), InputError);
  EXPECT_THROW(checkTuneAlgorithm("algorithm", "LD_LBFGS"), InputError);
  EXPECT_NO_THROW(checkTuneAlgorithm("algorithm", "G_MLSL_LDS"));
}

// A fallen run ranks after every standing one, however bad; among fallen runs, the one
// that lasted longer ranks first.
TEST(RunCost, AFallenRunRanksAfterEveryStandingOne) {
  const std::vector<double> w{1.0, 0.5}, m0{0.1, 0.01};
  const double P = 10.0 * 1.5;
  const double good = calcRunCost({0.05, 0.01}, m0, w, P, false, 0.0);
  const double awful = calcRunCost({1e6, 1e6}, m0, w, P, false, 0.0);
  const double fell_late = calcRunCost({0.05, 0.01}, m0, w, P, true, 0.1);
  const double fell_early = calcRunCost({0.05, 0.01}, m0, w, P, true, 0.9);
  EXPECT_NEAR(good, 1.0 * 0.5 + 0.5 * 1.0, 1e-12);  // each metric over its initial value
  EXPECT_LT(good, awful);
  EXPECT_LE(awful, P);
  EXPECT_LT(awful, fell_late);
  EXPECT_LT(fell_late, fell_early);
  EXPECT_NEAR(calcRunCost({0.3}, {0.0}, {2.0}, P, false, 0.0), 0.6, 1e-12) << "m0 = 0: raw";
}

}  // namespace
}  // namespace trotlab
