#include "tuning/tuner.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <stdexcept>

#include "core/error.hpp"

namespace trotlab {

double TuneParameter::toValue(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  double v = log ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
  v = std::clamp(v, lo, hi);  // no evaluation outside the bounds, whatever the rounding
  if (integer) v = std::clamp(std::round(v), std::ceil(lo), std::floor(hi));
  return v;
}

double TuneParameter::toUnit(double value) const {
  const double u = log ? (std::log(value) - std::log(lo)) / (std::log(hi) - std::log(lo))
                       : (value - lo) / (hi - lo);
  return std::clamp(u, 0.0, 1.0);
}

namespace {

nlopt_algorithm findAlgorithm(const std::string& where, const std::string& name) {
  const nlopt_algorithm a = nlopt_algorithm_from_string(name.c_str());
  if (static_cast<int>(a) < 0 || a >= NLOPT_NUM_ALGORITHMS) {
    throw InputError(where + ": '" + name + "' is not an NLopt algorithm (e.g. LN_BOBYQA, "
                     "LN_COBYLA, LN_NELDERMEAD, LN_SBPLX, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, "
                     "G_MLSL_LDS)");
  }
  return a;
}

bool derivativeFree(const std::string& name) {
  return name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0 || name.rfind("G_MLSL", 0) == 0 ||
         name.rfind("AUGLAG", 0) == 0;
}

struct Driver {
  const std::vector<TuneParameter>& parameters;
  const TunerSettings& settings;
  std::size_t constraints;
  const std::function<TuneValue(const std::vector<double>&)>& evaluate;
  const std::function<void(const TuneStep&)>& on_step;
  bool nlopt_constraints = false;
  TuneOutcome out;
  std::map<std::vector<double>, std::size_t> seen;  ///< a point asked again: its step
  std::exception_ptr error;  ///< an evaluation's exception, rethrown after NLopt stopped
  std::vector<double> init_u, init_values;  ///< the initial point: its values exactly

  static double violation(const TuneValue& v) {
    double s = 0.0;
    for (double c : v.constraints) s += std::max(0.0, c);
    return s;
  }
  bool better(const TuneStep& a, const TuneStep& b) const {
    const double va = violation(a.value), vb = violation(b.value);
    if ((va <= 0.0) != (vb <= 0.0)) return va <= 0.0;  // feasible first
    return a.objective < b.objective;
  }
  const TuneStep& step(const std::vector<double>& u) {
    auto it = seen.find(u);
    if (it != seen.end()) return out.steps[it->second];
    TuneStep s;
    s.index = static_cast<int>(out.steps.size());
    s.u = u;
    if (u == init_u) {
      s.values = init_values;  // not through the scale and back (799.99... for 800)
    } else {
      for (std::size_t i = 0; i < parameters.size(); ++i) s.values.push_back(parameters[i].toValue(u[i]));
    }
    s.value = evaluate(s.values);
    if (s.value.constraints.size() != constraints) {
      throw std::logic_error("tuner: the evaluation gave the wrong number of constraints");
    }
    s.objective = s.value.objective + (nlopt_constraints ? 0.0 : settings.penalty * violation(s.value));
    if (out.steps.empty() || better(s, out.steps[out.best])) out.best = out.steps.size();
    out.steps.push_back(s);
    out.steps.back().best = out.steps[out.best].objective;
    seen[u] = out.steps.size() - 1;
    if (on_step) on_step(out.steps.back());
    return out.steps.back();
  }
};

struct ConstraintData {
  Driver* driver;
  std::size_t index;
};

// NLopt's wrapper turns any exception of a callback into a bare "nlopt failure": the
// evaluation's own exception is kept and rethrown once NLopt has stopped.
double objectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* d = static_cast<Driver*>(data);
  try {
    return d->step(std::vector<double>(x, x + n)).objective;
  } catch (...) {
    d->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

double constraintCallback(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  auto* c = static_cast<ConstraintData*>(data);
  try {
    return c->driver->step(std::vector<double>(x, x + n)).value.constraints[c->index];
  } catch (...) {
    c->driver->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

void checkTuneAlgorithm(const std::string& where, const std::string& name) {
  findAlgorithm(where, name);
  if (!derivativeFree(name)) {
    throw InputError(where + ": '" + name + "' needs gradients; trotlab's objectives have none "
                     "(use an LN_*, GN_*, G_MLSL* or AUGLAG* algorithm)");
  }
}

TuneOutcome runTuner(const std::vector<TuneParameter>& parameters, const TunerSettings& s,
                     std::size_t constraints,
                     const std::function<TuneValue(const std::vector<double>& values)>& evaluate,
                     const std::function<void(const TuneStep&)>& on_step) {
  checkTuneAlgorithm("algorithm", s.algorithm);
  checkTuneAlgorithm("local_algorithm", s.local_algorithm);
  require(!parameters.empty(), "parameters: nothing to tune");
  const unsigned n = static_cast<unsigned>(parameters.size());
  Driver d{parameters, s, constraints, evaluate, on_step, false, {}, {}, nullptr, {}, {}};
  nlopt::opt opt(static_cast<nlopt::algorithm>(findAlgorithm("algorithm", s.algorithm)), n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  if (s.algorithm.rfind("G_MLSL", 0) == 0 || s.algorithm.rfind("AUGLAG", 0) == 0) {
    nlopt::opt local(static_cast<nlopt::algorithm>(findAlgorithm("local_algorithm", s.local_algorithm)),
                     n);
    local.set_xtol_rel(s.xtol_rel);
    local.set_ftol_rel(s.ftol_rel);
    opt.set_local_optimizer(local);
  }
  std::vector<ConstraintData> cdata(constraints);
  if (constraints > 0) {
    try {
      for (std::size_t i = 0; i < constraints; ++i) {
        cdata[i] = {&d, i};
        opt.add_inequality_constraint(constraintCallback, &cdata[i], 1e-9);
      }
      d.nlopt_constraints = true;
    } catch (const std::invalid_argument&) {
      opt.remove_inequality_constraints();  // the algorithm takes none: penalties
      d.nlopt_constraints = false;
    }
  }
  d.out.nlopt_constraints = d.nlopt_constraints;
  opt.set_min_objective(objectiveCallback, &d);
  if (s.max_evals > 0) opt.set_maxeval(s.max_evals);
  if (s.max_time > 0.0) opt.set_maxtime(s.max_time);
  opt.set_xtol_rel(s.xtol_rel);
  opt.set_ftol_rel(s.ftol_rel);
  nlopt::srand(s.seed);
  std::vector<double> x;
  for (const auto& p : parameters) {
    x.push_back(p.toUnit(p.init));
    d.init_values.push_back(p.integer ? std::round(p.init) : p.init);
  }
  d.init_u = x;
  d.step(x);  // the initial point first: the rollout objective normalises by it
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, f);
    d.out.stop = nlopt_result_to_string(static_cast<nlopt_result>(r));
  } catch (const nlopt::roundoff_limited&) {
    d.out.stop = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    if (d.error) std::rethrow_exception(d.error);
    d.out.stop = "FORCED_STOP";
  } catch (const std::runtime_error& e) {
    if (d.error) std::rethrow_exception(d.error);
    d.out.stop = std::string("FAILURE: ") + e.what();
  }
  return d.out;
}

}  // namespace trotlab
