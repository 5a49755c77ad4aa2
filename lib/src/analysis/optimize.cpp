// The NLopt wrapper of hyperarm/tuning.hpp: algorithms, options, the optimisation over the free
// parameters with its history, feasibility and stopping rules.
#include "hyperarm/tuning.hpp"

#include "hyperarm/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlopt.hpp>
#include <random>
#include <set>
#include <stdexcept>
#include "core/timer.hpp"

namespace hyperarm {
namespace {

const std::map<std::string, nlopt::algorithm>& algorithms() {
  static const std::map<std::string, nlopt::algorithm> m = {
      {"LN_BOBYQA", nlopt::LN_BOBYQA},     {"LN_COBYLA", nlopt::LN_COBYLA},
      {"LN_SBPLX", nlopt::LN_SBPLX},       {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L}, {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"GN_ISRES", nlopt::GN_ISRES},       {"G_MLSL_LDS", nlopt::G_MLSL_LDS}};
  return m;
}

nlopt::algorithm algorithm_of(const std::string& name, const std::string& field) {
  auto it = algorithms().find(name);
  if (it == algorithms().end()) {
    std::string list;
    for (const auto& [k, v] : algorithms()) list += (list.empty() ? "" : ", ") + k;
    throw FieldError(field, "must be one of " + list + "; got '" + name + "'");
  }
  return it->second;
}

// NLopt's return codes, in one place.
OptimizerStatus status_of(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return OptimizerStatus::success;
    case nlopt::STOPVAL_REACHED: return OptimizerStatus::stopval_reached;
    case nlopt::FTOL_REACHED: return OptimizerStatus::ftol_reached;
    case nlopt::XTOL_REACHED: return OptimizerStatus::xtol_reached;
    case nlopt::MAXEVAL_REACHED: return OptimizerStatus::maxeval_reached;
    case nlopt::MAXTIME_REACHED: return OptimizerStatus::maxtime_reached;
    case nlopt::INVALID_ARGS: return OptimizerStatus::invalid_args;
    case nlopt::OUT_OF_MEMORY: return OptimizerStatus::out_of_memory;
    case nlopt::ROUNDOFF_LIMITED: return OptimizerStatus::roundoff_limited;
    case nlopt::FORCED_STOP: return OptimizerStatus::forced_stop;
    default: return OptimizerStatus::failure;
  }
}

}  // namespace

bool is_success(OptimizerStatus s) {
  return s == OptimizerStatus::success || s == OptimizerStatus::stopval_reached ||
         s == OptimizerStatus::ftol_reached || s == OptimizerStatus::xtol_reached ||
         s == OptimizerStatus::maxeval_reached || s == OptimizerStatus::maxtime_reached;
}

std::vector<std::string> supported_algorithms() {
  std::vector<std::string> v;
  for (const auto& [k, a] : algorithms()) v.push_back(k);
  return v;
}

bool supports_constraints(const std::string& a) { return a == "LN_COBYLA" || a == "GN_ISRES"; }

void OptimizerOptions::validate(const std::string& prefix) const {
  (void)algorithm_of(algorithm, field_name(prefix, "algorithm"));
  if (algorithm == "G_MLSL_LDS") {
    (void)algorithm_of(local_algorithm, field_name(prefix, "local_algorithm"));
    // MLSL runs its local optimiser from each sample point: a global algorithm there (itself
    // included) is no local search and NLopt fails or recurses on it. Known before the run.
    if (local_algorithm.rfind("LN_", 0) != 0) {
      std::string locals;
      for (const auto& a : supported_algorithms())
        if (a.rfind("LN_", 0) == 0) locals += (locals.empty() ? "" : ", ") + a;
      throw FieldError(
          field_name(prefix, "local_algorithm"),
          "must be a local algorithm for G_MLSL_LDS (" + locals + "), got '" + local_algorithm + "'");
    }
  }
  check_fields(*this, fields(), prefix);
}

namespace {

// Checks the parameters and returns the indices of the free ones.
std::vector<int> free_parameters(const std::vector<Parameter>& params) {
  std::set<std::string> names;
  std::vector<int> free;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Parameter& p = params[i];
    if (p.name.empty() || !names.insert(p.name).second)
      throw std::invalid_argument("tuning parameters need distinct, non-empty names ('" + p.name + "')");
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !std::isfinite(p.start))
      throw std::invalid_argument("tuning parameter " + p.name + ": bounds and start must be finite");
    if (p.free && !(p.lower < p.upper))
      throw std::invalid_argument("tuning parameter " + p.name + ": lower must be < upper");
    if (p.start < p.lower || p.start > p.upper)
      throw std::invalid_argument("tuning parameter " + p.name + ": start must lie in [lower, upper]");
    if (p.free) free.push_back(static_cast<int>(i));
  }
  return free;
}

// NLopt's optimiser over the free parameters: algorithm, bounds, stopping rules, the local one.
nlopt::opt make_optimizer(const std::vector<Parameter>& params, const std::vector<int>& free,
                          const OptimizerOptions& o) {
  const unsigned n = static_cast<unsigned>(free.size());
  nlopt::opt opt(algorithm_of(o.algorithm, "algorithm"), n);
  std::vector<double> lb(n), ub(n);
  for (unsigned k = 0; k < n; ++k) {
    lb[k] = params[free[k]].lower;
    ub[k] = params[free[k]].upper;
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_maxeval(o.max_evaluations);
  if (o.ftol_rel > 0) opt.set_ftol_rel(o.ftol_rel);
  if (o.xtol_rel > 0) opt.set_xtol_rel(o.xtol_rel);
  // Over processes the limit is checked after each evaluation on process 0's clock (optimize).
  if (o.max_time_s > 0 && !o.processes.distributed()) opt.set_maxtime(o.max_time_s);
  if (o.algorithm == "G_MLSL_LDS") {
    nlopt::opt local(algorithm_of(o.local_algorithm, "local_algorithm"), n);
    if (o.xtol_rel > 0) local.set_xtol_rel(o.xtol_rel);
    if (o.ftol_rel > 0) local.set_ftol_rel(o.ftol_rel);
    local.set_maxeval(std::max(10, o.max_evaluations / 10));
    opt.set_local_optimizer(local);
  }
  return opt;
}

// A point counts as feasible when its objective is finite and every g_i <= 1e-8 (NLopt's constrained
// algorithms converge onto active constraints from either side to about this accuracy).
void mark_feasibility(Evaluation& e, int n_constraints) {
  constexpr double kConstraintTolerance = 1e-8;
  if (static_cast<int>(e.constraints.size()) != n_constraints) e.constraints.resize(n_constraints, 1.0);
  if (!std::isfinite(e.objective)) e.feasible = false;
  if (e.feasible)
    for (double g : e.constraints)
      if (!(g <= kConstraintTolerance)) e.feasible = false;
}

// Runs NLopt and turns its outcome (or its exception) into a status and a message.
void run_optimizer(nlopt::opt& opt, std::vector<double>& x, const std::string& algorithm,
                   OptimizationResult& res) {
  double fmin = 0.0;
  try {
    res.status = status_of(opt.optimize(x, fmin));
    res.message = "NLopt " + algorithm + ": " + to_string(res.status);
  } catch (const nlopt::roundoff_limited&) {
    res.status = OptimizerStatus::roundoff_limited;
    res.message = "NLopt " + algorithm + ": stopped by round-off (the best point found is kept)";
  } catch (const nlopt::forced_stop&) {
    res.status = OptimizerStatus::forced_stop;
    res.message = "NLopt " + algorithm + ": forced stop";
  } catch (const std::bad_alloc&) {
    res.status = OptimizerStatus::out_of_memory;
    res.message = "NLopt " + algorithm + ": out of memory";
  } catch (const std::invalid_argument& e) {
    res.status = OptimizerStatus::invalid_args;
    res.message = std::string("NLopt ") + algorithm + ": invalid arguments (" + e.what() + ")";
  } catch (const std::runtime_error& e) {
    res.status = OptimizerStatus::failure;
    res.message = std::string("NLopt ") + algorithm + ": failure (" + e.what() + ")";
  }
}

// The evaluation and its score behind NLopt's C callbacks, and the time-up flag they honour.
template <class Evaluate, class Score>
struct Callbacks {
  Evaluate* ev;
  Score* sc;
  const bool* time_up;
};

// The objective (scored) and, for an algorithm with native constraints (n_constraints > 0), the
// constraints of the same evaluations.
template <class Ctx>
void connect(nlopt::opt& opt, Ctx& ctx, int n_constraints) {
  opt.set_min_objective(
      [](unsigned, const double* xx, double*, void* data) -> double {
        auto* c = static_cast<Ctx*>(data);
        const double v = (*c->sc)((*c->ev)(xx));
        if (*c->time_up) throw nlopt::forced_stop();
        return v;
      },
      &ctx);
  if (n_constraints > 0) {
    std::vector<double> tol(n_constraints, 1e-10);  // NLopt's own tolerance, tighter than ours
    opt.add_inequality_mconstraint(
        [](unsigned m, double* result, unsigned, const double* xx, double*, void* data) {
          auto* c = static_cast<Ctx*>(data);
          const Evaluation& e = (*c->ev)(xx);
          for (unsigned i = 0; i < m; ++i) result[i] = std::isfinite(e.objective) ? e.constraints[i] : 1.0;
        },
        &ctx, tol);
  }
}

// The outcome after NLopt: a time limit on process 0's clock, or no feasible point at all.
void settle_status(OptimizationResult& res, bool time_up, const std::string& algorithm) {
  if (time_up) {
    res.status = OptimizerStatus::maxtime_reached;
    res.message = "NLopt " + algorithm + ": maxtime_reached (" + member_name<OptimizerOptions>("max_time_s") +
                  ", on process 0's clock)";
  }
  if (res.best_index < 0 && (is_success(res.status) || res.status == OptimizerStatus::roundoff_limited)) {
    res.status = OptimizerStatus::no_feasible_point;
    res.message = "NLopt " + algorithm + ": no evaluated design was feasible";
  }
}

}  // namespace

OptimizationResult optimize(const std::vector<Parameter>& params, const Objective& objective,
                            int n_constraints, const OptimizerOptions& o, const Progress& progress) {
  o.validate();
  if (!objective) throw std::invalid_argument("optimize: the objective must not be empty");
  const std::vector<int> free = free_parameters(params);
  const auto t0 = detail::Clock::now();
  OptimizationResult res;
  const bool native = supports_constraints(o.algorithm);
  std::vector<double> full(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) full[i] = params[i].start;
  double best = std::numeric_limits<double>::infinity();
  bool time_up = false;  // over processes: tuning.max_time_s passed on process 0's clock

  // One evaluation per distinct point; NLopt may ask for the objective and the constraints of
  // the same point separately.
  auto evaluate = [&](const double* xf) -> const Evaluation& {
    std::vector<double> x = full;
    for (std::size_t k = 0; k < free.size(); ++k) x[free[k]] = xf[k];
    if (!res.history.empty() && res.history.back().x == x) return res.history.back();
    const auto te = detail::Clock::now();
    Evaluation e = objective(x);
    e.x = x;
    e.time_s = detail::seconds_since(te);
    mark_feasibility(e, n_constraints);
    res.history.push_back(std::move(e));
    const Evaluation& last = res.history.back();
    if (last.feasible && last.objective < best) {
      best = last.objective;
      res.best_index = static_cast<int>(res.history.size()) - 1;
    }
    const double elapsed = detail::seconds_since(t0);
    if (progress) progress(static_cast<int>(res.history.size()), best, elapsed);
    if (o.max_time_s > 0 && o.processes.distributed() && agree_on_first(o.processes, elapsed > o.max_time_s))
      time_up = true;
    return last;
  };
  auto scored = [&](const Evaluation& e) {
    if (!std::isfinite(e.objective)) return o.penalty * 10.0;
    if (native) return e.objective;
    double v = 0.0;
    for (double g : e.constraints) v += std::max(0.0, g);
    return e.objective + o.penalty * v;
  };

  if (free.empty()) {
    (void)evaluate(nullptr);
    res.status = res.best_index >= 0 ? OptimizerStatus::success : OptimizerStatus::no_feasible_point;
    res.message = "no free parameters: evaluated the start point";
    res.wall_time_s = detail::seconds_since(t0);
    return res;
  }
  const unsigned n = static_cast<unsigned>(free.size());
  nlopt::srand(o.seed);
  nlopt::opt opt = make_optimizer(params, free, o);
  std::vector<double> x(n);
  for (unsigned k = 0; k < n; ++k) x[k] = params[free[k]].start;
  Callbacks<decltype(evaluate), decltype(scored)> ctx{&evaluate, &scored, &time_up};
  connect(opt, ctx, native ? n_constraints : 0);
  run_optimizer(opt, x, o.algorithm, res);
  settle_status(res, time_up, o.algorithm);
  res.wall_time_s = detail::seconds_since(t0);
  return res;
}


}  // namespace hyperarm
