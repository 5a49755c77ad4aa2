// The table of configuration keys (registry.hpp). Adding a key is one row here.
#include "registry.hpp"

#include <algorithm>
#include <cmath>

namespace hyperarm::cli {
namespace {

using Get = std::function<std::optional<ConfigValue>(const Scenario&, const SegmentInput&)>;
using Set = std::function<void(Scenario&, SegmentInput&, const ConfigValue&)>;

// A field of the scenario or of the segment, as a mutable reference (read through a const_cast
// by the getters, which never write).
template <class F>
auto field_of(F f) {
  return [f](const Scenario& s, const SegmentInput& g) -> decltype(auto) {
    return f(const_cast<Scenario&>(s), const_cast<SegmentInput&>(g));
  };
}

// The description of a key, before its getter and setter.
Key head(std::string key, Kind kind, Scope scope, std::string help, Range rule,
         std::vector<std::string> choices = {}) {
  Key k;
  k.key = std::move(key);
  k.kind = kind;
  k.scope = scope;
  k.help = std::move(help);
  k.rule = rule;
  k.choices = std::move(choices);
  return k;
}

template <class F>
Key number(std::string key, Scope scope, std::string help, Range rule, F f, Kind kind = Kind::number) {
  auto read = field_of(f);
  Key k = head(std::move(key), kind, scope, std::move(help), rule);
  k.get = [read](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    return static_cast<double>(read(s, g));
  };
  k.set = [f](Scenario& s, SegmentInput& g, const ConfigValue& v) {
    using T = std::remove_reference_t<decltype(f(s, g))>;
    f(s, g) = static_cast<T>(std::get<double>(v));
  };
  return k;
}
template <class F>
Key integer(std::string key, Scope scope, std::string help, Range rule, F f) {
  return number(std::move(key), scope, std::move(help), rule, f, Kind::integer);
}
// An optional number: a std::optional field (absent = empty), or a limit held as a double whose
// +infinity means "none" (SegmentSpec::tau_max, TuningConstraints::tau_max).
template <class F>
Key optional_number(std::string key, Scope scope, std::string help, Range rule, F f,
                    Kind kind = Kind::number) {
  auto read = field_of(f);
  Key k = head(std::move(key), kind, scope, std::move(help), rule);
  k.get = [read](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    const auto& v = read(s, g);
    if constexpr (requires { v.has_value(); }) {
      if (!v) return std::nullopt;
      return static_cast<double>(*v);
    } else {
      if (std::isinf(v) && v > 0) return std::nullopt;
      return static_cast<double>(v);
    }
  };
  k.set = [f](Scenario& s, SegmentInput& g, const ConfigValue& v) {
    auto& field = f(s, g);
    using T = std::remove_reference_t<decltype(field)>;
    if constexpr (requires { field.has_value(); })
      field = static_cast<typename T::value_type>(std::get<double>(v));
    else
      field = std::get<double>(v);
  };
  return k;
}
template <class E, class F>
Key choice(std::string key, Scope scope, std::string help, F f) {
  auto read = field_of(f);
  Key k = head(std::move(key), Kind::text, scope, std::move(help), Range::finite(), enum_names<E>());
  k.get = [read](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    return to_string(read(s, g));
  };
  k.set = [f](Scenario& s, SegmentInput& g, const ConfigValue& v) {
    f(s, g) = parse_enum<E>(std::get<std::string>(v), "value");
  };
  return k;
}
template <class F>
Key text(std::string key, std::string help, std::vector<std::string> choices, F f) {
  auto read = field_of(f);
  Key k =
      head(std::move(key), Kind::text, Scope::scenario, std::move(help), Range::finite(), std::move(choices));
  k.get = [read](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    return read(s, g);
  };
  // No aliases: a name outside the choices is refused (the loader probes the setter for aliases).
  k.set = [f, names = k.choices](Scenario& s, SegmentInput& g, const ConfigValue& v) {
    const std::string& text = std::get<std::string>(v);
    if (!names.empty() && std::find(names.begin(), names.end(), text) == names.end())
      throw std::invalid_argument("not one of the choices: " + text);
    f(s, g) = text;
  };
  return k;
}
// A list of numbers; absent when empty (or when the optional is empty).
template <class F>
Key list(std::string key, std::string help, F f) {
  auto read = field_of(f);
  Key k = head(std::move(key), Kind::list, Scope::scenario, std::move(help), Range::finite());
  k.get = [read](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    const auto& v = read(s, g);
    if constexpr (requires { v.has_value(); }) {
      if (!v) return std::nullopt;
      return *v;
    } else {
      if (v.empty()) return std::nullopt;
      return v;
    }
  };
  k.set = [f](Scenario& s, SegmentInput& g, const ConfigValue& v) {
    f(s, g) = std::get<std::vector<double>>(v);
  };
  return k;
}

#define SEG(expr) \
  [](Scenario&, SegmentInput & g) -> auto& { return g.expr; }
#define SCN(expr) \
  [](Scenario & s, SegmentInput&) -> auto& { return s.expr; }

// The physical form sets its parameters and marks the segment as given physically.
Key physical(std::string key, std::string help, Range rule, double PhysicalParameters::*member) {
  Key k = head(std::move(key), Kind::number, Scope::segment, std::move(help), rule);
  k.get = [](const Scenario&, const SegmentInput&) -> std::optional<ConfigValue> { return std::nullopt; };
  k.set = [member](Scenario&, SegmentInput& g, const ConfigValue& v) {
    g.physical.*member = std::get<double>(v);
    g.physical_form = true;
  };
  return k;
}

// The model and the plant simulated.
std::vector<Key> plant_keys() {
  using P = PlantCoefficients;
  using PP = PhysicalParameters;
  constexpr Scope seg = Scope::segment;
  return {
      number("plant.a", seg, "wave speed squared EI/I_rho", P::a_rule, SEG(spec.plant.a)),
      number("plant.b", seg, "damping -b1/I_rho (< 0 dissipative)", P::b_rule, SEG(spec.plant.b)),
      number("plant.c", seg, "reaction -c1/I_rho (> 0 unstable)", P::c_rule, SEG(spec.plant.c)),
      number("plant.d", seg, "input gain 1/EI", P::d_rule, SEG(spec.plant.d)),
      number("plant.l", seg, "segment length", P::l_rule, SEG(spec.plant.l)),
      physical("plant.EI", "bending stiffness (physical form; excludes a, b, c, d)", PP::EI_rule, &PP::EI),
      physical("plant.I_rho", "rotational inertia density (physical form)", PP::I_rho_rule, &PP::I_rho),
      physical("plant.b1", "distributed damping (physical form)", PP::b1_rule, &PP::b1),
      physical("plant.c1", "elastic foundation term (physical form)", PP::c1_rule, &PP::c1),
      optional_number("truth.a", seg, "a of the plant simulated (absent = plant.a)", P::a_rule, SEG(truth_a)),
      optional_number("truth.b", seg, "b of the plant simulated (absent = plant.b)", P::b_rule, SEG(truth_b)),
      optional_number("truth.c", seg, "c of the plant simulated (absent = plant.c)", P::c_rule, SEG(truth_c)),
      optional_number("truth.d", seg, "d of the plant simulated (absent = plant.d)", P::d_rule, SEG(truth_d)),
      optional_number("truth.EI", seg, "EI of the plant simulated (physical form; absent = the model's)",
                      PP::EI_rule, SEG(truth_EI)),
      optional_number("truth.I_rho", seg, "I_rho of the plant simulated (physical form)", PP::I_rho_rule,
                      SEG(truth_I_rho)),
      optional_number("truth.b1", seg, "b1 of the plant simulated (physical form)", PP::b1_rule,
                      SEG(truth_b1)),
      optional_number("truth.c1", seg, "c1 of the plant simulated (physical form)", PP::c1_rule,
                      SEG(truth_c1)),
  };
}

// The design: observer, controller, the kernel and gain solvers, the spectral proof.
std::vector<Key> design_keys() {
  constexpr Scope seg = Scope::segment, scn = Scope::scenario;
  return {
      choice<ObserverVariant>("observer.variant", scn, "corrected (MATH.md) or paper (printed (4.23)-(4.24))",
                              SEG(spec.observer_options.variant)),
      number("observer.cbar", seg, "observer target reaction cbar (< 0 decays)", ObserverTarget::cbar_rule,
             SEG(spec.observer.cbar)),
      number("observer.theta", seg, "split of the diagonal jump", ObserverTarget::theta_rule,
             SEG(spec.observer.theta)),
      number("observer.C0", seg, "k0(l, l)", ObserverTarget::C_rule, SEG(spec.observer.C0)),
      number("observer.C1", seg, "k1(0, 0)", ObserverTarget::C_rule, SEG(spec.observer.C1)),
      number("observer.damping", seg,
             "c_o: tip-rate injection, a boundary damper on the observer error (needs dy_l/dt)",
             ObserverTarget::damping_rule, SEG(spec.observer.damping)),
      choice<ControllerType>("controller.type", seg, "the control law (control.hpp)",
                             SEG(spec.controller.type)),
      number("controller.cbar", seg, "controller target reaction cbar_c (< 0 decays)",
             ControllerSpec::cbar_rule, SEG(spec.controller.cbar)),
      number("controller.damping", seg, "boundary damper c_d of the controller target",
             ControllerSpec::damping_rule, SEG(spec.controller.damping)),
      choice<GoursatMethod>("kernel.method", scn, "kernel solver", SEG(spec.observer_options.kernel.method)),
      integer("kernel.grid", scn, "lattice intervals M (marching, sparse; also bounded by limits.memory_gb, limits.seconds)", GoursatOptions::grid_rule,
              SEG(spec.observer_options.kernel.grid)),
      integer("kernel.extrapolation", scn,
              "Richardson extrapolation over k halvings of the lattice: order 2 + 2k (Dirichlet edge), 2 + k (Neumann) (marching, sparse)",
              GoursatOptions::extrapolation_rule, SEG(spec.observer_options.kernel.extrapolation)),
      number("kernel.tolerance", scn,
             "error estimate allowed, times max(1, max|K|) (high_order raises its degree; 0 = no check)",
             GoursatOptions::tolerance_rule, SEG(spec.observer_options.kernel.tolerance)),
      integer("kernel.degree", scn, "Chebyshev degree n (high_order)", GoursatOptions::degree_rule,
              SEG(spec.observer_options.kernel.degree)),
      choice<FredholmRule>("gains.rule", scn, "Fredholm quadrature rule",
                           SEG(spec.observer_options.fredholm.rule)),
      integer("gains.nodes", scn, "Fredholm nodes n (also bounded by limits.seconds)", FredholmOptions::nodes_rule,
              SEG(spec.observer_options.fredholm.nodes)),
      number("gains.tolerance", scn, "error allowed of the gains in their integral equations (0 = no check)",
             ObserverDesignOptions::gains_tolerance_rule, SEG(spec.observer_options.gains_tolerance)),
      choice<Discretisation>("spectrum.discretisation", scn, "error-system discretisation",
                             SCN(spectrum_options.discretisation)),
      integer("spectrum.N", scn, "intervals (finite_difference) or degree (collocation) (also bounded by limits.*)",
              SpectrumOptions::N_rule, SCN(spectrum_options.N)),
      number("spectrum.tolerance", scn,
             "relative error allowed of the printed eigenvalues, estimated against N/2 (0 = no check)",
             SpectrumCheck::tolerance_rule, SCN(spectrum_options.check.tolerance)),
      number("limits.memory_gb", scn, "refuse a solve whose estimated peak memory exceeds it (GB)",
             Range::positive(), SCN(limits.memory_gb)),
      number("limits.seconds", scn, "refuse a solve whose estimated time on one core exceeds it",
             Range::positive(), SCN(limits.seconds)),
  };
}

// The run: reference, sensors, actuator, initial state, time integration.
std::vector<Key> run_keys() {
  constexpr Scope seg = Scope::segment, scn = Scope::scenario;
  return {
      optional_number("reference.tip_angle", scn,
                      "desired tip angle q^d(l) (tracks the reachable steady state)", Range::finite(),
                      SCN(tip_angle)),
      list("reference.curve",
           "desired curve q^d(s) = sum_k c_k s^k, [c0, c1, ...] (projected; replaces the tip angle)",
           SCN(reference_curve)),
      number("sensors.noise", seg, "std of additive sensor noise", SensorSpec::noise_rule,
             SEG(spec.sensors.noise)),
      number("sensors.sample_period", seg, "sampling period (0 = continuous)", SensorSpec::sample_period_rule,
             SEG(spec.sensors.sample_period)),
      integer("sensors.seed", seg, "noise seed", SensorSpec::seed_rule, SEG(spec.sensors.seed)),
      optional_number("actuator.tau_max", seg, "torque limit |tau| <= tau_max (absent = none)",
                      SegmentSpec::tau_max_rule, SEG(spec.tau_max)),
      number("initial.offset", seg, "initial shape q(0,s) = offset + bend (s/l)^2", Range::finite(),
             SEG(initial.offset)),
      number("initial.bend", seg, "initial shape q(0,s) = offset + bend (s/l)^2", Range::finite(),
             SEG(initial.bend)),
      number("initial.guess", seg, "initial observer state q^(0,s) = guess", Range::finite(),
             SEG(initial.guess)),
      number("simulation.t_end", scn, "simulated time", SimulationOptions::t_end_rule, SCN(simulation.t_end)),
      number("simulation.dt", scn, "time step", SimulationOptions::dt_rule, SCN(simulation.dt)),
      integer("simulation.N", scn,
              "spatial intervals (finite_difference) or degree (spectral) (also bounded by limits.*)",
              SegmentSpec::N_rule, SEG(spec.N)),
      choice<SpaceScheme>("simulation.space", scn,
                          "space: finite_difference (second order) or spectral (Legendre-Gauss-Lobatto)",
                          SEG(spec.space)),
      choice<TimeScheme>("simulation.scheme", scn,
                         "time integrator (auto: exact when the loop is linear and small; for tuning costs "
                         "first modal, the nominal loop's modal solution without step or grid)",
                         SCN(simulation.scheme)),
      number("simulation.output_interval", scn, "time-series spacing",
             SimulationOptions::output_interval_rule, SCN(simulation.output_interval)),
      number("simulation.max_steps", scn, "limit on t_end / dt, checked before a run (also for tuning runs)",
             SimulationOptions::max_steps_rule, SCN(simulation.max_steps)),
      number("simulation.viscosity", scn, "numerical viscosity eta", SegmentSpec::viscosity_rule,
             SEG(spec.viscosity)),
      list("simulation.shape_times",
           "times at which shapes.csv records the backbone (absent: 0, t_end/2, t_end)", SCN(shape_times)),
      integer("simulation.segments", scn, "identical segments in the arm (or give [[segment]] tables)",
              Range::count(1, 100), SCN(segments)),
  };
}

// The tuning: NLopt, the bounds of each tunable parameter, the objective and its constraints.
std::vector<Key> tuning_keys() {
  constexpr Scope scn = Scope::scenario;
  std::vector<Key> k = {
      text("tuning.algorithm", "NLopt algorithm", supported_algorithms(), SCN(optimizer.algorithm)),
      text("tuning.local_algorithm", "local optimiser of G_MLSL_LDS", supported_algorithms(),
           SCN(optimizer.local_algorithm)),
      integer("tuning.max_evaluations", scn, "evaluation budget", OptimizerOptions::max_evaluations_rule,
              SCN(optimizer.max_evaluations)),
      number("tuning.ftol_rel", scn, "relative objective tolerance", OptimizerOptions::tolerance_rule,
             SCN(optimizer.ftol_rel)),
      number("tuning.xtol_rel", scn, "relative parameter tolerance", OptimizerOptions::tolerance_rule,
             SCN(optimizer.xtol_rel)),
      number("tuning.max_time_s", scn, "time limit in s (0 = none)", OptimizerOptions::max_time_rule,
             SCN(optimizer.max_time_s)),
      integer("tuning.seed", scn, "NLopt seed and the seed of tuning.samples", OptimizerOptions::seed_rule,
              SCN(optimizer.seed)),
  };
  for (const auto& p : tunable_parameter_table()) {
    const std::string name = p.name;
    k.push_back({"tuning.bounds." + name,
                 Kind::list,
                 scn,
                 "[lower, upper]: tune " + name + " from its configured value",
                 Range::finite(),
                 {},
                 [name](const Scenario& s, const SegmentInput&) -> std::optional<ConfigValue> {
                   auto it = s.bounds.find(name);
                   if (it == s.bounds.end()) return std::nullopt;
                   return it->second;
                 },
                 [name](Scenario& s, SegmentInput&, const ConfigValue& v) {
                   s.bounds[name] = std::get<std::vector<double>>(v);
                 }});
  }
  const std::vector<Key> tail = {
      number("tuning.w_tracking", scn, "weight of int ||q - q^r||^2", TuningWeights::rule,
             SCN(tuning.weights.tracking)),
      number("tuning.w_effort", scn, "weight r of int tau^2", TuningWeights::rule,
             SCN(tuning.weights.effort)),
      number("tuning.w_observer", scn, "weight of int ||q~||^2", TuningWeights::rule,
             SCN(tuning.weights.observer)),
      number("tuning.w_noise", scn, "weight of the gain norms", TuningWeights::rule,
             SCN(tuning.weights.noise)),
      optional_number("tuning.tau_max", scn, "constraint max |tau| <= tau_max (absent = none)",
                      TuningConstraints::tau_max_rule, SCN(tuning.constraints.tau_max)),
      number("tuning.max_condition", scn, "constraint cond(I - K) <= limit",
             TuningConstraints::max_condition_rule, SCN(tuning.constraints.max_condition)),
      number("tuning.sigma_min", scn, "constraint spectral abscissa <= -sigma_min",
             TuningConstraints::sigma_min_rule, SCN(tuning.constraints.sigma_min)),
      choice<RobustMode>("tuning.robust", scn, "robust objective over the perturbed plants",
                         SCN(tuning.robust)),
      choice<TuningObjective>("tuning.objective", scn,
                              "cost (closed-loop cost), radius (maximise the robust radius), box_abscissa "
                              "(worst abscissa over the box tuning.box); robust ones use robustness.*",
                              SCN(tuning.objective)),
      number("tuning.box", scn, "box_abscissa: half-width of the box of plants", TuningSpec::box_rule,
             SCN(tuning.box)),
      list("tuning.scale_a", "robust: scale factors of a, one per plant", SCN(scale_a)),
      list("tuning.scale_b", "robust: scale factors of b", SCN(scale_b)),
      list("tuning.scale_c", "robust: scale factors of c", SCN(scale_c)),
      optional_number("tuning.samples", scn,
                      "robust: sampled plants (a, b, c scaled uniformly in 1 +- spread)",
                      Range::count(1, 1000), SCN(samples), Kind::integer),
      number("tuning.spread", scn, "robust: relative spread of the sampled scale factors",
             Range::closed(0, 0.9), SCN(spread)),
      integer("tuning.N", scn, "grid of the tuning simulations", TuningSpec::N_rule, SCN(tuning.N)),
      number("tuning.t_end", scn, "horizon of the tuning simulations", SimulationOptions::t_end_rule,
             SCN(tuning.simulation.t_end)),
      number("tuning.dt", scn, "time step of the tuning simulations", SimulationOptions::dt_rule,
             SCN(tuning.simulation.dt)),
      integer("tuning.spectrum_N", scn, "grid of the abscissa constraint", TuningSpec::spectrum_N_rule,
              SCN(tuning.spectrum_N)),
      integer("tuning.modal_observer_modes", scn,
              "modal costs: observer target modes N_o (with N_o/2, N_o/4 for the extrapolation)",
              ModalOptions::modes_rule, SCN(tuning.modal.observer_modes)),
      integer("tuning.modal_controller_modes", scn, "modal costs: free controller target modes N_c",
              ModalOptions::modes_rule, SCN(tuning.modal.controller_modes)),
      integer("tuning.starts", scn,
              "multistart: runs from the configured start and from starts-1 points drawn in the bounds",
              Range::count(1, 100000), SCN(starts)),
      integer("tuning.threads", scn, "threads for the perturbed plants of a robust cost (0 = all cores)",
              TuningSpec::threads_rule, SCN(tuning.threads)),
  };
  k.insert(k.end(), tail.begin(), tail.end());
  return k;
}

// The robustness analysis and its map.
std::vector<Key> robustness_keys() {
  constexpr Scope scn = Scope::scenario;
  return {
      text("robustness.parameters", "the coefficients that may be off, comma-separated (of a, b, c, d)", {},
           SCN(robustness_parameters)),
      integer("robustness.N", scn, "finite-difference intervals of the closed-loop spectra",
              RobustnessOptions::N_rule, SCN(robustness.N)),
      choice<SpaceScheme>("robustness.space", scn, "closed-loop spectra: finite_difference or spectral",
                          SCN(robustness.space)),
      number("robustness.required_decay", scn, "a plant fails when its abscissa > -required_decay",
             RobustnessOptions::required_decay_rule, SCN(robustness.required_decay)),
      number("robustness.r_max", scn, "largest radius searched", RobustnessOptions::r_max_rule,
             SCN(robustness.r_max)),
      number("robustness.tolerance", scn, "accuracy of the radius", RobustnessOptions::tolerance_rule,
             SCN(robustness.tolerance)),
      integer("robustness.local_evaluations", scn, "local search (LN_BOBYQA) per box",
              RobustnessOptions::evaluations_rule, SCN(robustness.local_evaluations)),
      integer("robustness.global_evaluations", scn, "global search (GN_DIRECT_L) per final box",
              RobustnessOptions::evaluations_rule, SCN(robustness.global_evaluations)),
      number("robustness.margin_rise", scn, "margins: a factor is searched up to 1 + margin_rise",
             RobustnessOptions::margin_rise_rule, SCN(robustness.margin_rise)),
      choice<Uncertain>("robustness.map_x", scn, "stability map: the parameter along x", SCN(map_x)),
      choice<Uncertain>("robustness.map_y", scn, "stability map: the parameter along y", SCN(map_y)),
      number("robustness.map_span", scn, "stability map: scale factors in [1 - span, 1 + span]",
             Range::open(0, 1), SCN(map_span)),
      integer("robustness.map_points", scn, "stability map: points per axis", Range::count(2, 1000),
              SCN(map_points)),
      text("robustness.compare",
           "run: a config whose design the robustness section sets beside (e.g. examples/robust.toml)", {},
           SCN(robustness_compare)),
      integer("robustness.refine", scn, "1: the radius again on 2N, to show it is resolved",
              Range::count(0, 1), SCN(refine)),
      integer("robustness.threads", scn, "threads for the corners of a box and the map (0 = all cores)",
              RobustnessOptions::threads_rule, SCN(robustness.threads)),
  };
}

std::vector<Key> build_registry() {
  std::vector<Key> k;
  for (auto&& part : {plant_keys(), design_keys(), run_keys(), tuning_keys(), robustness_keys()})
    k.insert(k.end(), part.begin(), part.end());
  return k;
}

#undef SEG
#undef SCN

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

}  // namespace

const std::vector<Key>& registry() {
  static const std::vector<Key> keys = build_registry();
  return keys;
}

const Key* find_key(const std::string& key) {
  for (const auto& k : registry())
    if (k.key == key) return &k;
  return nullptr;
}

std::string closest_name(const std::string& word, const std::vector<std::string>& names,
                         std::size_t max_distance) {
  std::string best;
  std::size_t bd = max_distance + 1;
  for (const auto& n : names)
    if (const std::size_t d = edit_distance(word, n); d < bd) {
      bd = d;
      best = n;
    }
  return best;
}

std::string closest_key(const std::string& key) {
  std::vector<std::string> names;
  for (const auto& k : registry()) names.push_back(k.key);
  return closest_name(key, names, 3);  // suggest only close spellings
}

std::string describe(const Key& k) {
  std::string r = k.help;
  if (k.kind == Kind::number || k.kind == Kind::integer) {
    if (k.kind == Kind::integer) r += "; an integer";
    r += "; " + k.rule.describe();
  }
  if (!k.choices.empty()) {
    std::string c;
    for (const auto& n : k.choices) c += (c.empty() ? "" : " | ") + n;
    r += "; " + c;
  }
  if (k.scope == Scope::segment) r += "; per segment";
  const Scenario defaults;
  if (const auto v = k.get(defaults, defaults.input)) {
    if (std::holds_alternative<double>(*v))
      r += "; default " + format_number(std::get<double>(*v));
    else if (std::holds_alternative<std::string>(*v))
      r += "; default " + std::get<std::string>(*v);
  }
  return r;
}

const std::vector<Exclusive>& exclusive_groups() {
  static const std::vector<Exclusive> groups = {
      {{"plant.a", "plant.b", "plant.c", "plant.d"},
       {"plant.EI", "plant.I_rho", "plant.b1", "plant.c1"},
       "plant: give either coefficients (a, b, c, d) or physical parameters (EI, I_rho, b1, c1), not both"},
      {{"truth.a", "truth.b", "truth.c", "truth.d"},
       {"truth.EI", "truth.I_rho", "truth.b1", "truth.c1"},
       "truth: give either coefficients (a, b, c, d) or physical parameters (EI, I_rho, b1, c1), not both"},
      {{"reference.tip_angle"},
       {"reference.curve"},
       "reference: give reference.tip_angle or reference.curve, not both"},
  };
  return groups;
}

}  // namespace hyperarm::cli
