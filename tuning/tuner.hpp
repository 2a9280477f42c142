#pragma once
// The optimiser: NLopt over parameters with bounds and linear or log scales, in normalised
// coordinates u in [0, 1]^n (so that every algorithm sees a unit box), with optional
// inequality constraints (NLopt's where the algorithm takes them, penalties otherwise).
// The objective is any function of the parameters' values: the rollout objective of
// tune_rollouts.hpp, or an analytic one in the tests.
#include <functional>
#include <string>
#include <vector>

namespace trotlab {

/// One tuned quantity: its value moves every key in `keys` together (tied keys).
struct TuneParameter {
  std::vector<std::string> keys;
  double lo = 0.0, hi = 1.0;
  bool log = false;      ///< log scale (lo > 0)
  bool integer = false;  ///< values rounded to whole numbers
  double init = 0.0;     ///< initial value, within [lo, hi]

  double toValue(double u) const;  ///< u in [0, 1] -> value in [lo, hi] (rounded if integer)
  double toUnit(double value) const;
};

struct TunerSettings {
  std::string algorithm = "LN_BOBYQA";
  std::string local_algorithm = "LN_BOBYQA";  ///< for G_MLSL*, AUGLAG
  int max_evals = 60;
  double max_time = 0.0;   ///< [s] 0: none
  double xtol_rel = 1e-4;
  double ftol_rel = 1e-6;
  unsigned seed = 1;       ///< NLopt's random seed (stochastic algorithms)
  double penalty = 10.0;   ///< per unit of constraint violation, without NLopt constraints
};

/// What an evaluation gives: the objective and the constraint values (feasible: <= 0).
struct TuneValue {
  double objective = 0.0;
  std::vector<double> constraints;
};

/// One evaluation as the optimiser saw it.
struct TuneStep {
  int index = 0;  ///< 0 = the initial point
  std::vector<double> u, values;
  TuneValue value;
  double objective = 0.0;  ///< with penalties, as given to NLopt
  double best = 0.0;       ///< best feasible-first objective so far
};

struct TuneOutcome {
  std::vector<TuneStep> steps;
  std::size_t best = 0;   ///< index into steps
  std::string stop;       ///< NLopt's result ("MAXEVAL_REACHED", ...)
  bool nlopt_constraints = false;  ///< the algorithm took the constraints itself
};

/// InputError unless `name` is an NLopt algorithm without derivatives (LN_*, GN_*, G_MLSL*,
/// AUGLAG*): trotlab's objectives have no gradient.
void checkTuneAlgorithm(const std::string& where, const std::string& name);

/// Minimises `evaluate` from the parameters' initial values. The initial point is always
/// evaluated first. `on_step` sees each step as it is done (logs, progress).
TuneOutcome runTuner(const std::vector<TuneParameter>& parameters, const TunerSettings& settings,
                     std::size_t constraints,
                     const std::function<TuneValue(const std::vector<double>& values)>& evaluate,
                     const std::function<void(const TuneStep&)>& on_step = {});

}  // namespace trotlab
