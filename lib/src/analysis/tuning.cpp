// The closed-loop tuning problem of hyperarm/tuning.hpp: the tunable parameters, the objective
// (simulated, modal or robust costs) and its constraints, tune and multistart.
#include "hyperarm/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

#include "core/timer.hpp"
#include "hyperarm/parallel.hpp"

namespace hyperarm {

// ---------------------------------------------------------------- closed-loop tuning
namespace {
template <class S>
void add_tunable(std::vector<TunableParameter>& t, const std::string& member, S SegmentSpec::*part) {
  for (const Field<S>& f : S::fields())
    if (f.tunable)
      t.push_back({member + "." + f.name,
                   [&f, part](const SegmentSpec& s) { return std::get<double>(*f.get(s.*part)); },
                   [&f, part](SegmentSpec& s, double v) { f.set(s.*part, v); }});
}
}  // namespace

const std::vector<TunableParameter>& tunable_parameter_table() {
  static const std::vector<TunableParameter> table = [] {
    std::vector<TunableParameter> t;
    add_tunable(t, "observer", &SegmentSpec::observer);
    add_tunable(t, "controller", &SegmentSpec::controller);
    return t;
  }();
  return table;
}

std::vector<std::string> tunable_parameters() {
  std::vector<std::string> names;
  for (const auto& p : tunable_parameter_table()) names.emplace_back(p.name);
  return names;
}

namespace {
const TunableParameter& tunable(const std::string& name) {
  for (const auto& p : tunable_parameter_table())
    if (name == p.name) return p;
  std::string list;
  for (const auto& n : tunable_parameters()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("tuning parameter '" + name + "' is not tunable (" + list + ")");
}
}  // namespace

double parameter_value(const SegmentSpec& spec, const std::string& name) { return tunable(name).get(spec); }

SegmentSpec apply_parameters(const SegmentSpec& base, const std::vector<Parameter>& params,
                             const std::vector<double>& x) {
  SegmentSpec s = base;
  for (std::size_t i = 0; i < params.size(); ++i) tunable(params[i].name).set(s, x[i]);
  return s;
}

TuningSpec TuningSpec::on_this_process(int n_threads) const {
  TuningSpec s = *this;
  s.threads = n_threads;
  s.processes = {};
  s.robustness.processes = {};
  return s;
}

void TuningSpec::validate(const std::string& prefix) const {
  const auto name = [&prefix](const std::string& f) { return field_name(prefix, f); };
  if (parameters.empty()) throw FieldError(name("parameters"), "must hold at least one parameter");
  for (const auto& p : parameters) (void)apply_parameters(base, {p}, {p.start});
  simulation.validate(name("simulation"));
  check_scheme(base, simulation);
  check_fields(weights, TuningWeights::fields(), name("weights"));
  check_fields(constraints, TuningConstraints::fields(), name("constraints"));
  if (!(constraints.tau_max > 0)) throw FieldError(name("constraints.tau_max"), "must be > 0");
  check_fields(*this, fields(), prefix);
  if (robust != RobustMode::nominal && perturbations.empty())
    throw FieldError(name("robust"), "= " + to_string(robust) + " needs " + name("perturbations"));
  for (const auto& f : perturbations)
    for (double v : f) Range::positive().check(name("perturbations") + " (scale factor)", v);
  robustness.validate(name("robustness"));
  modal.validate(name("modal"));
}

namespace {

// The robust objectives: no simulation, the closed-loop spectra of robustness.hpp.
Evaluation robust_evaluation(const TuningSpec& spec, const SegmentSpec& design) {
  Evaluation e;
  e.objective = std::numeric_limits<double>::quiet_NaN();
  e.constraints.assign(3, 1.0);
  const RobustnessAnalysis A(design, spec.robustness);
  if (!A.ok()) {
    e.reason = "design refused: " + A.message();
    return e;
  }
  const double nominal = A.abscissa({1, 1, 1, 1});
  const double cond = A.loop().observer().condition_number;
  if (spec.objective == TuningObjective::radius) {
    const RobustRadius r = A.radius();
    if (!r.ok()) {
      e.reason = r.message;
      return e;
    }
    e.objective = -r.radius;
    e.terms = {
        {"radius", r.radius}, {"worst_abscissa", r.worst.abscissa}, {"evaluations", double(r.evaluations)}};
  } else {
    const WorstPlant w = A.worst_plant(spec.box, true);
    e.objective = std::isfinite(w.abscissa) ? w.abscissa : std::numeric_limits<double>::quiet_NaN();
    e.terms = {{"box_abscissa", w.abscissa}};
    if (!std::isfinite(e.objective)) {
      e.reason = "eigenvalues failed";
      return e;
    }
  }
  e.terms.emplace_back("spectral_abscissa", nominal);
  e.terms.emplace_back("condition_number", cond);
  e.constraints = {-1.0, std::log10(cond / spec.constraints.max_condition),
                   nominal + spec.constraints.sigma_min};
  e.feasible = true;
  for (double g : e.constraints)
    if (!(g <= 1e-8)) e.feasible = false;
  if (!e.feasible)
    e.reason = e.constraints[1] > 0
                   ? "cond(I - K) above " + member_name<TuningConstraints>("max_condition")
                   : "the model's spectral abscissa above -" + member_name<TuningConstraints>("sigma_min");
  return e;
}

}  // namespace

namespace {

// The plants the cost is averaged (or maximised) over: the model, or its perturbations.
std::vector<std::optional<PlantCoefficients>> cost_plants(const TuningSpec& spec,
                                                          const PlantCoefficients& model) {
  std::vector<std::optional<PlantCoefficients>> plants;
  if (spec.robust == RobustMode::nominal) return {std::nullopt};
  for (const auto& f : spec.perturbations) {
    PlantCoefficients p = model;
    p.a *= f[0];
    p.b *= f[1];
    p.c *= f[2];
    plants.push_back(p);
  }
  return plants;
}

// Noise amplification: the L2 norms of the observer's output-injection gains and of the controller's
// kernel row, and |k(l, l)| (a tapered segment's: its gains on the arm and its law's row times d,
// which are those for a uniform one).
double gain_norms(const ClosedLoop& loop, double l) {
  double n10 = 0, n11 = 0, nk = 0;
  const bool kernel = loop.controller_kernel().ok();
  const TaperedDesign* t = loop.tapered();
  const double d = loop.spec().plant.d;
  for (int j = 0; j < loop.nodes(); ++j) {
    const double sj = loop.grid()[j], wj = loop.weights()[j];
    n10 += wj * std::pow(t ? t->k10(sj) : loop.observer().k10(sj), 2);
    n11 += wj * std::pow(t ? t->k11(sj) : loop.observer().k11(sj), 2);
    if (kernel) nk += wj * std::pow(t ? d * t->law.density(sj) : loop.controller_kernel().at(l, sj).ks, 2);
  }
  double gains = std::sqrt(n10) + std::sqrt(n11) + std::sqrt(nk);
  if (kernel) gains += std::abs(t ? d * t->law.tip : loop.controller_kernel()(l, l));
  return gains;
}

// The weighted cost of one simulated run and its terms, accumulated over the plants.
struct CostTotals {
  double total = 0, ise = 0, effort = 0, observer = 0, gains = 0, tau = 0, cond = 0, abscissa = -INFINITY;
};

// The run on one plant: its cost J and terms, or why it failed.
struct CostRun {
  std::string reason;
  double J = 0, ise = 0, effort = 0, observer = 0, gains = 0, tau = 0, cond = 0, abscissa = 0;
  // As bytes for distributed_map: the eight values bit for bit, then the reason.
  [[nodiscard]] std::string packed() const {
    std::string b;
    for (double v : {J, ise, effort, observer, gains, tau, cond, abscissa}) b += pack_double(v);
    return b + reason;
  }
  static CostRun unpacked(const std::string& b) {
    CostRun r;
    double* fields[] = {&r.J, &r.ise, &r.effort, &r.observer, &r.gains, &r.tau, &r.cond, &r.abscissa};
    for (std::size_t k = 0; k < 8; ++k) *fields[k] = unpack_double(b, 8 * k);
    r.reason = b.substr(64);
    return r;
  }
};

CostRun cost_run(const TuningSpec& spec, const SegmentSpec& s) {
  CostRun r;
  const ClosedLoop loop(s);
  if (!loop.ok()) return {.reason = "design refused: " + loop.message()};
  bool costed = false;
  if (choose_cost_scheme(loop, spec.simulation.scheme).scheme == TimeScheme::modal) {
    ModalOptions mo = spec.modal;
    mo.tau_interval = spec.simulation.output_interval;
    const ModalCosts m = modal_costs(loop, spec.simulation.t_end, mo);
    if (m.ok()) {
      r.ise = m.ise, r.effort = m.effort, r.observer = m.observer_ise, r.tau = m.max_abs_tau;
      r.abscissa = m.spectral_abscissa;  // the union of the targets' spectra, exactly
      costed = true;
    } else if (spec.simulation.scheme == TimeScheme::modal) {
      return {.reason = member_name<SimulationOptions>("scheme") + " = modal: " + m.message};
    }  // auto: a loop the modal solution does not describe after all (resonance, ...) is simulated
  }
  if (!costed) {
    const SimulationResult sim = simulate(loop, spec.simulation);
    if (!sim.ok()) return {.reason = "simulation failed: " + sim.message};
    r.ise = sim.ise, r.effort = sim.effort, r.observer = sim.observer_ise, r.tau = sim.max_abs_tau;
    SegmentSpec coarse = s;
    coarse.N = spec.spectrum_N;
    const SpectrumResult sr = closed_loop_spectrum(ClosedLoop(coarse));
    r.abscissa = sr.ok() ? sr.spectral_abscissa : INFINITY;
  }
  r.gains = gain_norms(loop, s.plant.l);
  r.J = spec.weights.tracking * r.ise + spec.weights.effort * r.effort + spec.weights.observer * r.observer +
        spec.weights.noise * r.gains;
  if (!std::isfinite(r.J)) return {.reason = "objective not finite (the run diverged)"};
  r.cond = loop.observer().condition_number;
  return r;
}

Evaluation cost_evaluation(const TuningSpec& spec, SegmentSpec nominal) {
  Evaluation e;
  e.objective = std::numeric_limits<double>::quiet_NaN();
  e.constraints.assign(3, 1.0);
  nominal.N = spec.N;
  const auto plants = cost_plants(spec, nominal.plant);
  // The plants in parallel, summed in their order: the result does not depend on the threads.
  const std::vector<std::string> bytes =
      distributed_map(plants.size(), spec.threads, spec.processes, [&](std::size_t i) {
        SegmentSpec s = nominal;
        s.true_plant = plants[i];
        return cost_run(spec, s).packed();
      });
  std::vector<CostRun> runs;
  for (const std::string& b : bytes) runs.push_back(CostRun::unpacked(b));
  CostTotals t;
  if (spec.robust == RobustMode::worst) t.total = -INFINITY;
  const std::size_t count = plants.size();
  for (const CostRun& r : runs) {
    if (!r.reason.empty()) {
      e.reason = r.reason;
      return e;
    }
    t.total = spec.robust == RobustMode::worst ? std::max(t.total, r.J) : t.total + r.J / count;
    t.ise += r.ise / count;
    t.effort += r.effort / count;
    t.observer += r.observer / count;
    t.gains = r.gains;
    t.tau = std::max(t.tau, r.tau);
    t.cond = std::max(t.cond, r.cond);
    t.abscissa = std::max(t.abscissa, r.abscissa);
  }
  e.objective = t.total;
  e.terms = {{"tracking_ise", t.ise},          {"effort", t.effort},   {"observer_ise", t.observer},
             {"gain_norms", t.gains},          {"max_abs_tau", t.tau}, {"condition_number", t.cond},
             {"spectral_abscissa", t.abscissa}};
  e.constraints = {std::isfinite(spec.constraints.tau_max) ? t.tau / spec.constraints.tau_max - 1.0 : -1.0,
                   std::log10(t.cond / spec.constraints.max_condition),
                   t.abscissa + spec.constraints.sigma_min};
  e.feasible = true;
  for (double g : e.constraints)
    if (!(g <= 1e-8)) e.feasible = false;
  if (!e.feasible) {
    if (e.constraints[0] > 0)
      e.reason = "max |tau| above " + member_name<TuningConstraints>("tau_max");
    else if (e.constraints[1] > 0)
      e.reason = "cond(I - K) above " + member_name<TuningConstraints>("max_condition");
    else
      e.reason = "spectral abscissa above -" + member_name<TuningConstraints>("sigma_min");
  }
  return e;
}

}  // namespace

Evaluation evaluate_design(const TuningSpec& spec, const SegmentSpec& design) {
  try {
    return spec.objective == TuningObjective::cost ? cost_evaluation(spec, design)
                                                   : robust_evaluation(spec, design);
  } catch (const std::invalid_argument& ex) {
    Evaluation e;
    e.objective = std::numeric_limits<double>::quiet_NaN();
    e.constraints.assign(3, 1.0);
    e.reason = std::string("design refused: ") + ex.what();
    return e;
  }
}

Objective tuning_objective(const TuningSpec& spec) {
  spec.validate();
  return [spec](const std::vector<double>& x) {
    return evaluate_design(spec, apply_parameters(spec.base, spec.parameters, x));
  };
}

TuningResult tune(const TuningSpec& spec, const OptimizerOptions& options, const Progress& progress) {
  // tuning.max_time_s also inside an evaluation: its runs stop at the limit (on one process; over
  // processes each rank's clock would differ, so there the limit is checked between evaluations).
  TuningSpec timed = spec;
  if (options.max_time_s > 0 && !spec.processes.distributed()) {
    const auto limit = detail::Clock::now() + std::chrono::duration<double>(options.max_time_s);
    timed.simulation.stop = [limit] { return detail::Clock::now() > limit; };
  }
  const Objective f = tuning_objective(timed);
  TuningResult r;
  OptimizerOptions o = options;
  o.processes = spec.processes;  // the objective is collective exactly when the spec's plants are
  r.optimization = optimize(spec.parameters, f, 3, o, progress);
  // The start and the best as evaluated during the search (every evaluation is deterministic), or
  // run again without the time limit when the limit stopped that evaluation.
  const Objective again = tuning_objective(spec);
  auto evaluation_at = [&](const std::vector<double>& x) {
    for (const Evaluation& e : r.optimization.history)
      if (e.x == x && e.reason.find("stopped") == std::string::npos) return e;
    Evaluation e = again(x);
    e.x = x;
    return e;
  };
  std::vector<double> x0;
  for (const auto& p : spec.parameters) x0.push_back(p.start);
  r.start = evaluation_at(x0);
  r.best_x = r.optimization.best_index >= 0 ? r.optimization.history[r.optimization.best_index].x : x0;
  r.best = evaluation_at(r.best_x);
  r.best.x = r.best_x;
  r.best_spec = apply_parameters(spec.base, spec.parameters, r.best_x);
  return r;
}

std::vector<double> multistart_point(const std::vector<Parameter>& params, unsigned long long seed, int k) {
  std::vector<double> x;
  std::mt19937_64 rng(seed * 1000003ULL + static_cast<unsigned long long>(k));
  for (const Parameter& p : params) {
    std::uniform_real_distribution<double> u(p.lower, p.upper);
    const double draw = u(rng);  // drawn for every parameter, so that each start's draws are fixed
    x.push_back(k == 0 || !p.free ? p.start : draw);
  }
  return x;
}

TuningResult tune_from(const TuningSpec& spec, const OptimizerOptions& options, int k) {
  if (k < 0) throw FieldError("k", "(the start's index) must be >= 0, got " + std::to_string(k));
  TuningSpec s = spec;
  const std::vector<double> x = multistart_point(spec.parameters, options.seed, k);
  for (std::size_t i = 0; i < x.size(); ++i) s.parameters[i].start = x[i];
  OptimizerOptions o = options;
  o.seed = options.seed + static_cast<unsigned>(k);
  return tune(s, o);
}

int best_start(const std::vector<double>& objectives, const std::vector<bool>& feasible) {
  int best = -1;
  for (std::size_t k = 0; k < objectives.size(); ++k)
    if (feasible[k] && std::isfinite(objectives[k]) && (best < 0 || objectives[k] < objectives[best]))
      best = static_cast<int>(k);
  return best;
}

MultistartResult tune_multistart(const TuningSpec& spec, const OptimizerOptions& options, int starts) {
  if (starts < 1) throw FieldError("starts", "must be >= 1, got " + std::to_string(starts));
  const TuningSpec inner = spec.on_this_process(1);  // the starts are the parallel part
  MultistartResult m;
  m.starts.resize(static_cast<std::size_t>(starts));
  parallel_for(m.starts.size(), spec.threads,
               [&](std::size_t k) { m.starts[k] = tune_from(inner, options, static_cast<int>(k)); });
  std::vector<double> f;
  std::vector<bool> ok;
  for (const auto& r : m.starts) {
    f.push_back(r.best.objective);
    ok.push_back(r.best.feasible);
  }
  m.best = best_start(f, ok);
  return m;
}

}  // namespace hyperarm

