// The table of configuration keys (registry.hpp). Adding a key is one row here.
#include "hyperarm/config/registry.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <cmath>

namespace hyperarm::config {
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

// A key from the row `name` of a library struct's field table (fields.hpp): its type, rule,
// choices, help (with `note` appended, or `help` in its place) and the field it reads and sets
// through `at` (the struct inside the scenario). `path`: the struct's name in the library's
// messages when the command line calls it ("" = its fields by name alone).
struct Row {
  std::string name, key;
  std::string path;
  std::string note = {}, help = {};
};
template <class S, class At>
Key row(const FieldTable<S>& table, Scope scope, At at, const Row& r) {
  const Field<S>& f = find_field(table, r.name);
  const Kind kind = f.type == FieldType::integer ? Kind::integer
                    : f.type == FieldType::list  ? Kind::list
                    : f.type == FieldType::choice || f.type == FieldType::text || f.type == FieldType::choices
                        ? Kind::text
                                                                                : Kind::number;
  Key k = head(r.key, kind, scope, (r.help.empty() ? f.help : r.help) + r.note, f.rule, f.choices);
  k.paths = {field_name(r.path, f.name)};
  k.member = std::string(S::type_name) + "::" + f.member;
  k.unit = f.unit;
  const auto read = field_of(at);
  k.get = [read, &f](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    const auto v = f.get(read(s, g));
    if (!v) return std::nullopt;
    if (const auto* d = std::get_if<double>(&*v)) return *d;
    if (const auto* t = std::get_if<std::string>(&*v)) return *t;
    if (const auto* l = std::get_if<std::vector<double>>(&*v)) return l->empty() ? std::nullopt : std::optional<ConfigValue>(*l);
    return std::nullopt;  // flags are not keys
  };
  k.set = [at, &f](Scenario& s, SegmentInput& g, const ConfigValue& v) {
    // Text without aliases: a name outside the choices is refused (the loader probes for aliases).
    if (f.type == FieldType::text && !f.choices.empty() &&
        std::find(f.choices.begin(), f.choices.end(), std::get<std::string>(v)) == f.choices.end())
      throw std::invalid_argument("not one of the choices: " + std::get<std::string>(v));
    std::visit([&](const auto& x) { f.set(at(s, g), FieldValue(x)); }, v);
  };
  return k;
}

// Every row of S that the configuration offers (not library-only), in its table's order, but
// `skip`: the key `key_prefix` + name, the library's name `path`.name, a note appended where given.
template <class S, class At>
std::vector<Key> rows(Scope scope, At at, const std::string& key_prefix, const std::string& path,
                      const std::map<std::string, std::string>& notes = {},
                      const std::vector<std::string>& skip = {}) {
  std::vector<Key> k;
  for (const auto& f : S::fields()) {
    if (f.library_only || std::find(skip.begin(), skip.end(), f.name) != skip.end()) continue;
    const auto note = notes.find(f.name);
    k.push_back(row(S::fields(), scope, at, {f.name, key_prefix + f.name, path, note == notes.end() ? "" : note->second}));
  }
  return k;
}
void append(std::vector<Key>& to, std::vector<Key> more) {
  for (auto& k : more) to.push_back(std::move(k));
}

Key& find_key_in(std::vector<Key>& keys, const std::string& name) {
  for (auto& k : keys)
    if (k.key == name) return k;
  throw std::logic_error("no key " + name);
}

// The physical form sets its parameters and marks the segment as given physically.
Key physical(const std::string& name, std::string help) {
  const auto& f = find_field(PhysicalParameters::fields(), name);
  Key k = head("plant." + name, Kind::number, Scope::segment, std::move(help), f.rule);
  k.paths = {"plant." + name};  // PhysicalParameters::validate("plant")
  k.member = std::string(PhysicalParameters::type_name) + "::" + f.member;
  k.unit = f.unit;
  k.get = [](const Scenario&, const SegmentInput&) -> std::optional<ConfigValue> { return std::nullopt; };
  k.set = [&f](Scenario&, SegmentInput& g, const ConfigValue& v) {
    f.set(g.physical, std::get<double>(v));
    g.physical_form = true;
  };
  return k;
}

const Range& plant_rule(const std::string& name) { return rule_of<PlantCoefficients>(name); }
const Range& physical_rule(const std::string& name) { return rule_of<PhysicalParameters>(name); }

// The model and the plant simulated.
std::vector<Key> plant_keys() {
  constexpr Scope seg = Scope::segment;
  std::vector<Key> k;
  append(k, rows<PlantCoefficients>(seg, SEG(spec.plant), "plant.", "plant"));
  k.push_back(physical("EI", "bending stiffness (physical form; excludes a, b, c, d)"));
  k.push_back(physical("I_rho", "rotational inertia density (physical form)"));
  k.push_back(physical("b1", "distributed damping (physical form)"));
  k.push_back(physical("c1", "elastic foundation term (physical form)"));
  const std::vector<Key> truth = {
      optional_number("truth.a", seg, "a of the plant simulated (absent = plant.a)", plant_rule("a"), SEG(truth_a)),
      optional_number("truth.b", seg, "b of the plant simulated (absent = plant.b)", plant_rule("b"), SEG(truth_b)),
      optional_number("truth.c", seg, "c of the plant simulated (absent = plant.c)", plant_rule("c"), SEG(truth_c)),
      optional_number("truth.d", seg, "d of the plant simulated (absent = plant.d)", plant_rule("d"), SEG(truth_d)),
      optional_number("truth.EI", seg, "EI of the plant simulated (physical form; absent = the model's)",
                      physical_rule("EI"), SEG(truth_EI)),
      optional_number("truth.I_rho", seg, "I_rho of the plant simulated (physical form)", physical_rule("I_rho"),
                      SEG(truth_I_rho)),
      optional_number("truth.b1", seg, "b1 of the plant simulated (physical form)", physical_rule("b1"),
                      SEG(truth_b1)),
      optional_number("truth.c1", seg, "c1 of the plant simulated (physical form)", physical_rule("c1"),
                      SEG(truth_c1)),
  };
  k.insert(k.end(), truth.begin(), truth.end());
  for (auto& t : k)
    if (t.key.rfind("truth.", 0) == 0) t.paths = {"true_plant." + t.key.substr(6)};
  append(k, rows<Taper>(seg, SEG(spec.taper), "taper.", "taper"));
  return k;
}

// The design: observer, controller, the kernel and gain solvers, the spectral proof.
std::vector<Key> design_keys() {
  constexpr Scope seg = Scope::segment, scn = Scope::scenario;
  const auto& D = ObserverDesignOptions::fields();
  const std::string limits = " (also bounded by limits.memory_gb, limits.seconds)";
  std::vector<Key> k = {row(D, scn, SEG(spec.observer_options), {"variant", "observer.variant", "options"})};
  append(k, rows<ObserverTarget>(seg, SEG(spec.observer), "observer.", "observer"));
  append(k, rows<ControllerSpec>(seg, SEG(spec.controller), "controller.", "controller"));
  find_key_in(k, "controller.cbar").paths.push_back("cbar_c");  // controller_kappa_problem(plant, cbar_c)
  append(k, rows<GoursatOptions>(scn, SEG(spec.observer_options.kernel), "kernel.", "options.kernel", {{"grid", limits}}));
  append(k, rows<FredholmOptions>(scn, SEG(spec.observer_options.fredholm), "gains.", "options.fredholm",
                                  {{"nodes", " (also bounded by limits.seconds)"}}));
  k.push_back(row(D, scn, SEG(spec.observer_options), {"gains_tolerance", "gains.tolerance", "options"}));
  const auto& S = SpectrumOptions::fields();
  k.push_back(row(S, scn, SCN(spectrum_options), {"discretisation", "spectrum.discretisation", "options"}));
  k.push_back(row(S, scn, SCN(spectrum_options), {"N", "spectrum.N", "options", " (also bounded by limits.*)"}));
  k.push_back(row(SpectrumCheck::fields(), scn, SCN(spectrum_options.check),
                  {"tolerance", "spectrum.tolerance", "options.check"}));
  k.push_back(number("limits.memory_gb", scn, "refuse a solve whose estimated peak memory exceeds it (GB)",
                     Range::positive(), SCN(limits.memory_gb)));
  k.push_back(number("limits.seconds", scn, "refuse a solve whose estimated time on one core exceeds it",
                     Range::positive(), SCN(limits.seconds)));
  return k;
}

// The run: reference, sensors, actuator, initial state, time integration.
std::vector<Key> run_keys() {
  constexpr Scope seg = Scope::segment, scn = Scope::scenario;
  const auto& Sim = SimulationOptions::fields();
  const auto& Seg = SegmentSpec::fields();
  std::vector<Key> k = {
      optional_number("reference.tip_angle", scn,
                      "desired tip angle q^d(l) (tracks the reachable steady state)", Range::finite(),
                      SCN(tip_angle)),
      list("reference.curve",
           "desired curve q^d(s) = sum_k c_k s^k, [c0, c1, ...] (projected; replaces the tip angle)",
           SCN(reference_curve)),
  };
  append(k, rows<SensorSpec>(seg, SEG(spec.sensors), "sensors.", "sensors"));
  k.push_back(row(Seg, seg, SEG(spec), {"tau_max", "actuator.tau_max", ""}));
  const std::vector<Key> initial = {
      number("initial.offset", seg, "initial shape q(0,s) = offset + bend (s/l)^2", Range::finite(),
             SEG(initial.offset)),
      number("initial.bend", seg, "initial shape q(0,s) = offset + bend (s/l)^2", Range::finite(),
             SEG(initial.bend)),
      number("initial.guess", seg, "initial observer state q^(0,s) = guess", Range::finite(), SEG(initial.guess)),
  };
  k.insert(k.end(), initial.begin(), initial.end());
  k.push_back(row(Sim, scn, SCN(simulation), {"t_end", "simulation.t_end", "simulation"}));
  k.push_back(row(Sim, scn, SCN(simulation), {"dt", "simulation.dt", "simulation"}));
  k.back().paths.push_back("dt");  // a TimeStepper's own step
  k.push_back(row(Seg, scn, SEG(spec), {"N", "simulation.N", "", " (also bounded by limits.*)"}));
  k.push_back(row(Seg, scn, SEG(spec), {"space", "simulation.space", ""}));
  k.push_back(row(Sim, scn, SCN(simulation), {"scheme", "simulation.scheme", "simulation"}));
  k.push_back(row(Sim, scn, SCN(simulation), {"output_interval", "simulation.output_interval", "simulation"}));
  k.push_back(row(Sim, scn, SCN(simulation), {"max_steps", "simulation.max_steps", "simulation", " (also for tuning runs)"}));
  k.push_back(row(Seg, scn, SEG(spec), {"viscosity", "simulation.viscosity", ""}));
  k.push_back(list("simulation.shape_times", find_field(Sim, "shape_times").help, SCN(shape_times)));
  k.back().paths = {"simulation.shape_times"};  // an optional of the scenario's, resolved into the row
  k.push_back(integer("simulation.segments", scn, "identical segments in the arm (or give [[segment]] tables)",
                      Range::count(1, 100), SCN(segments)));
  return k;
}

// tuning.bounds.<parameter>: a tunable parameter's interval.
Key bounds_key(const std::string& name) {
  Key k = head("tuning.bounds." + name, Kind::list, Scope::scenario,
               "[lower, upper]: tune " + name + " from its configured value", Range::finite());
  k.get = [name](const Scenario& s, const SegmentInput&) -> std::optional<ConfigValue> {
    auto it = s.bounds.find(name);
    if (it == s.bounds.end()) return std::nullopt;
    return it->second;
  };
  k.set = [name](Scenario& s, SegmentInput&, const ConfigValue& v) { s.bounds[name] = std::get<std::vector<double>>(v); };
  return k;
}

// The tuning: NLopt, the bounds of each tunable parameter, the objective and its constraints.
std::vector<Key> tuning_keys() {
  constexpr Scope scn = Scope::scenario;
  const auto& O = OptimizerOptions::fields();
  const auto& T = TuningSpec::fields();
  std::vector<Key> k = rows<OptimizerOptions>(scn, SCN(optimizer), "tuning.", "options", {}, {"seed"});
  k.push_back(row(O, scn, SCN(optimizer), {"seed", "tuning.seed", "options", {}, "NLopt seed and the seed of tuning.samples"}));
  for (const auto& p : tunable_parameter_table()) k.push_back(bounds_key(p.name));
  append(k, rows<TuningWeights>(scn, SCN(tuning.weights), "tuning.w_", "tuning.weights"));
  append(k, rows<TuningConstraints>(scn, SCN(tuning.constraints), "tuning.", "tuning.constraints"));
  k.push_back(row(T, scn, SCN(tuning), {"robust", "tuning.robust", "tuning"}));
  k.push_back(row(T, scn, SCN(tuning), {"objective", "tuning.objective", "tuning", "; robust ones use robustness.*"}));
  k.push_back(row(T, scn, SCN(tuning), {"box", "tuning.box", "tuning"}));
  const std::vector<Key> robust = {
      list("tuning.scale_a", "robust: scale factors of a, one per plant", SCN(scale_a)),
      list("tuning.scale_b", "robust: scale factors of b", SCN(scale_b)),
      list("tuning.scale_c", "robust: scale factors of c", SCN(scale_c)),
      optional_number("tuning.samples", scn, "robust: sampled plants (a, b, c scaled uniformly in 1 +- spread)",
                      Range::count(1, 1000), SCN(samples), Kind::integer),
      number("tuning.spread", scn, "robust: relative spread of the sampled scale factors", Range::closed(0, 0.9),
             SCN(spread)),
  };
  k.insert(k.end(), robust.begin(), robust.end());
  k.push_back(row(T, scn, SCN(tuning), {"N", "tuning.N", "tuning"}));
  const auto& Sim = SimulationOptions::fields();
  k.push_back(row(Sim, scn, SCN(tuning.simulation), {"t_end", "tuning.t_end", "tuning.simulation", {}, "horizon of the tuning simulations"}));
  k.push_back(row(Sim, scn, SCN(tuning.simulation), {"dt", "tuning.dt", "tuning.simulation", {}, "time step of the tuning simulations"}));
  k.push_back(row(T, scn, SCN(tuning), {"spectrum_N", "tuning.spectrum_N", "tuning"}));
  append(k, rows<ModalOptions>(scn, SCN(tuning.modal), "tuning.modal_", "tuning.modal"));
  k.push_back(integer("tuning.starts", scn,
                      "multistart: runs from the configured start and from starts-1 points drawn in the bounds",
                      Range::count(1, 100000), SCN(starts)));
  k.back().paths = {"starts"};  // tune_multistart(spec, options, starts)
  k.push_back(row(T, scn, SCN(tuning), {"threads", "tuning.threads", "tuning"}));
  return k;
}

// The robustness analysis and its map.
std::vector<Key> robustness_keys() {
  constexpr Scope scn = Scope::scenario;
  const auto& R = RobustnessOptions::fields();
  std::vector<Key> k = {text("robustness.parameters", find_field(R, "parameters").help, {},
                             SCN(robustness_parameters))};
  k.back().paths = {"robustness.parameters", "tuning.robustness.parameters"};
  append(k, rows<RobustnessOptions>(scn, SCN(robustness), "robustness.", "robustness", {}, {"parameters"}));
  const std::vector<Key> map = {
      choice<Uncertain>("robustness.map_x", scn, "stability map: the parameter along x", SCN(map_x)),
      choice<Uncertain>("robustness.map_y", scn, "stability map: the parameter along y", SCN(map_y)),
      number("robustness.map_span", scn, "stability map: scale factors in [1 - span, 1 + span]", Range::open(0, 1),
             SCN(map_span)),
      integer("robustness.map_points", scn, "stability map: points per axis", Range::count(2, 1000), SCN(map_points)),
      text("robustness.compare",
           "run: a config whose design the robustness section sets beside (e.g. examples/robust.toml)", {},
           SCN(robustness_compare)),
      integer("robustness.refine", scn, "1: the radius again on 2N, to show it is resolved", Range::count(0, 1),
              SCN(refine)),
  };
  k.insert(k.end(), map.begin(), map.end());
  // RobustnessAnalysis::map(x, y, span, nx, ny) names its arguments.
  for (auto& key : k)
    if (key.key.rfind("robustness.map_", 0) == 0) {
      const std::string arg = key.key.substr(15);
      key.paths = {arg == "points" ? "nx" : arg};
      if (arg == "points") key.paths.push_back("ny");
    }
  // A robust tuning's search reads the same keys (TuningSpec::robustness).
  for (auto& key : k)
    if (!key.paths.empty() && key.paths.size() == 1) key.paths.push_back("tuning." + key.paths[0]);
  return k;
}

// The exported controller.
std::vector<Key> export_keys() {
  constexpr Scope scn = Scope::scenario;
  return rows<ExportOptions>(scn, SCN(export_options), "export.", "options");
}

std::vector<Key> build_registry() {
  std::vector<Key> k;
  for (auto&& part :
       {plant_keys(), design_keys(), run_keys(), tuning_keys(), robustness_keys(), export_keys()})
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

std::string key_for_field(const std::string& field) {
  for (const auto& k : registry()) {
    if (k.member == field) return k.key;
    for (const auto& p : k.paths)
      if (p == field) return k.key;
  }
  return "";
}

std::string key_of_member(std::string_view type, std::string_view member) {
  static const std::map<std::string, std::string, std::less<>> keys = [] {
    std::map<std::string, std::string, std::less<>> m;
    for (const auto& k : registry())
      if (!k.member.empty()) m.emplace(k.member, k.key);  // emplace keeps the first
    return m;
  }();
  const std::string name = std::string(type) + "::" + std::string(member);
  const auto hit = keys.find(name);
  return hit == keys.end() ? name : hit->second;
}

std::string keyed_message(const FieldError& e) {
  const std::string key = key_for_field(e.field);
  return (key.empty() ? e.field : key) + " " + e.rest;
}

std::string describe(const Key& k) {
  std::string r = k.help;
  if (!k.unit.empty()) r += " [" + k.unit + "]";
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

}  // namespace hyperarm::config
