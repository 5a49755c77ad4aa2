// The configuration keys, each a row of the table of the struct it sets (registry.hpp): one
// rows<S> line per struct turns its rows into keys.
#include "hyperarm/config/registry.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <cmath>

namespace hyperarm::config {
namespace {

// A key: the row `f` of a struct S inside the scenario (`at` finds it), named `key`, with its type,
// rule, choices, unit and help (`note` appended) from the row, and the names `paths` that the
// library gives the field in a rule's violation (FieldError) when it validates S under them.
template <class S, class At>
Key row(const Field<S>& f, Scope scope, At at, std::string key, const std::vector<std::string>& paths,
        const std::string& note) {
  Key k;
  k.key = std::move(key);
  k.kind = f.type == FieldType::integer  ? Kind::integer
           : f.type == FieldType::list   ? Kind::list
           : f.type == FieldType::number ? Kind::number
                                         : Kind::text;
  k.scope = scope;
  k.help = f.help + note;
  k.unit = f.unit;
  k.rule = f.rule;
  k.choices = f.choices;
  for (const auto& p : paths) k.paths.push_back(field_name(p, f.name));
  k.member = std::string(S::type_name) + "::" + f.member;
  // Getters read through a const_cast and never write.
  k.get = [at, &f](const Scenario& s, const SegmentInput& g) -> std::optional<ConfigValue> {
    const auto v = f.get(at(const_cast<Scenario&>(s), const_cast<SegmentInput&>(g)));
    if (!v) return std::nullopt;
    if (const auto* d = std::get_if<double>(&*v)) return *d;
    if (const auto* t = std::get_if<std::string>(&*v)) return *t;
    if (const auto* l = std::get_if<std::vector<double>>(&*v))
      return l->empty() && !f.optional ? std::nullopt : std::optional<ConfigValue>(*l);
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

// How a struct's rows become keys: the key of row `name` is `prefix` + name, unless renamed; the
// library names the field `path`.name for each of `paths`; `notes` are appended to a row's help
// ("*": to every row's); only the rows in `only` are keys when it is not empty, and never `skip`
// rows nor library-only ones.
struct Rows {
  std::string prefix;
  std::vector<std::string> paths;
  std::map<std::string, std::string> notes = {};
  std::vector<std::string> only = {};
  std::vector<std::string> skip = {};
  std::map<std::string, std::string> renamed = {};
};
template <class S, class At>
void rows(std::vector<Key>& to, Scope scope, At at, const Rows& r) {
  for (const auto& f : S::fields()) {
    const auto listed = [&f](const std::vector<std::string>& names) {
      return std::find(names.begin(), names.end(), f.name) != names.end();
    };
    if (f.library_only || listed(r.skip) || (!r.only.empty() && !listed(r.only))) continue;
    const auto renamed = r.renamed.find(f.name);
    const auto note = r.notes.find(f.name), all = r.notes.find("*");
    to.push_back(
        row(f, scope, at, renamed == r.renamed.end() ? r.prefix + f.name : renamed->second, r.paths,
            (note == r.notes.end() ? "" : note->second) + (all == r.notes.end() ? "" : all->second)));
  }
}

#define SEG(expr) \
  [](Scenario&, SegmentInput & g) -> auto& { return g.expr; }
#define SCN(expr) \
  [](Scenario & s, SegmentInput&) -> auto& { return s.expr; }

// The model and the plant simulated.
void plant_keys(std::vector<Key>& k) {
  constexpr Scope seg = Scope::segment;
  rows<PlantCoefficients>(k, seg, SEG(spec.plant), {"plant.", {"plant"}});
  rows<RodModel>(k, seg, SEG(spec.rod), {"rod.", {"rod"}, {}, {}, {}, {{"model", "plant.model"}}});
  rows<PhysicalInput>(k, seg, SEG(physical), {"plant.", {"plant"}});
  rows<TruthInput>(k, seg, SEG(truth), {"truth.", {"true_plant"}});
  rows<PhysicalInput>(k, seg, SEG(truth.physical),
                      {"truth.", {"true_plant"}, {{"*", "; of the plant simulated"}}});
  rows<Taper>(k, seg, SEG(spec.taper), {"taper.", {"taper"}});
}

// The design: observer, controller, the kernel and gain solvers, the spectral proof, the limits.
void design_keys(std::vector<Key>& k) {
  constexpr Scope seg = Scope::segment, scn = Scope::scenario;
  const std::string limits = " (also bounded by limits.memory_gb, limits.seconds)";
  const std::vector<std::string> options = {"options",
                                            "observer_options"};  // design_observer's, SegmentSpec's
  rows<ObserverDesignOptions>(k, scn, SEG(spec.observer_options), {"observer.", options, {}, {"variant"}});
  rows<ObserverTarget>(k, seg, SEG(spec.observer), {"observer.", {"observer"}});
  rows<ControllerSpec>(k, seg, SEG(spec.controller), {"controller.", {"controller"}});
  rows<GoursatOptions>(k, scn, SEG(spec.observer_options.kernel),
                       {"kernel.", {"options.kernel", "observer_options.kernel"}, {{"grid", limits}}});
  rows<FredholmOptions>(k, scn, SEG(spec.observer_options.fredholm),
                        {"gains.",
                         {"options.fredholm", "observer_options.fredholm"},
                         {{"nodes", " (also bounded by limits.seconds)"}}});
  rows<ObserverDesignOptions>(
      k, scn, SEG(spec.observer_options),
      {"", options, {}, {"gains_tolerance"}, {}, {{"gains_tolerance", "gains.tolerance"}}});
  rows<SpectrumOptions>(k, scn, SCN(spectrum_options),
                        {"spectrum.", {"options"}, {{"N", " (also bounded by limits.*)"}}});
  rows<SpectrumCheck>(k, scn, SCN(spectrum_options.check),
                      {"spectrum.", {"options.check"}, {}, {"tolerance"}});
  rows<Limits>(k, scn, SCN(limits), {"limits.", {"limits"}});
}

// The run: reference, sensors, actuator, initial state, time integration.
void run_keys(std::vector<Key>& k) {
  constexpr Scope seg = Scope::segment, scn = Scope::scenario;
  rows<ReferenceInput>(k, scn, SCN(reference), {"reference.", {"reference"}});
  rows<SensorSpec>(k, seg, SEG(spec.sensors), {"sensors.", {"sensors"}});
  rows<SegmentSpec>(k, seg, SEG(spec), {"actuator.", {""}, {}, {"tau_max"}});
  rows<InitialShape>(k, seg, SEG(initial), {"initial.", {"initial"}});
  rows<SimulationOptions>(
      k, scn, SCN(simulation),
      {"simulation.", {"simulation"}, {{"max_steps", " (also for tuning runs)"}}, {}, {"shape_times"}});
  rows<SegmentSpec>(k, scn, SEG(spec),
                    {"simulation.", {""}, {{"N", " (also bounded by limits.*)"}}, {}, {"tau_max"}});
  rows<RunInput>(k, scn, SCN(run), {"simulation.", {"simulation"}});
}

// tuning.bounds.<parameter>: a tunable parameter's interval.
Key bounds_key(const std::string& name) {
  Key k;
  k.key = "tuning.bounds." + name;
  k.kind = Kind::list;
  k.help = "[lower, upper]: tune " + name + " from its configured value";
  k.get = [name](const Scenario& s, const SegmentInput&) -> std::optional<ConfigValue> {
    auto it = s.bounds.find(name);
    if (it == s.bounds.end()) return std::nullopt;
    return it->second;
  };
  k.set = [name](Scenario& s, SegmentInput&, const ConfigValue& v) {
    s.bounds[name] = std::get<std::vector<double>>(v);
  };
  return k;
}

// The tuning: NLopt, the bounds of each tunable parameter, the objective and its constraints.
void tuning_keys(std::vector<Key>& k) {
  constexpr Scope scn = Scope::scenario;
  rows<OptimizerOptions>(k, scn, SCN(optimizer), {"tuning.", {"options"}});
  for (const auto& p : tunable_parameter_table()) k.push_back(bounds_key(p.name));
  rows<TuningWeights>(k, scn, SCN(tuning.weights), {"tuning.w_", {"tuning.weights"}});
  rows<TuningConstraints>(k, scn, SCN(tuning.constraints), {"tuning.", {"tuning.constraints"}});
  rows<TuningSpec>(k, scn, SCN(tuning),
                   {"tuning.", {"tuning"}, {{"objective", "; robust ones use robustness.*"}}});
  rows<TuningInput>(k, scn, SCN(tuning_input), {"tuning.", {"tuning"}});
  rows<SimulationOptions>(
      k, scn, SCN(tuning.simulation),
      {"tuning.", {"tuning.simulation"}, {{"*", " of the tuning simulations"}}, {"t_end", "dt"}});
  rows<ModalOptions>(k, scn, SCN(tuning.modal), {"tuning.modal_", {"tuning.modal"}});
}

// The robustness analysis and its map (a robust tuning's search reads the same keys:
// TuningSpec::robustness).
void robustness_keys(std::vector<Key>& k) {
  constexpr Scope scn = Scope::scenario;
  const std::vector<std::string> paths = {"robustness", "tuning.robustness"};
  rows<RobustnessInput>(k, scn, SCN(robustness_input), {"robustness.", paths, {}, {"parameters"}});
  rows<RobustnessOptions>(k, scn, SCN(robustness), {"robustness.", paths, {}, {}, {"parameters"}});
  rows<MapOptions>(k, scn, SCN(robustness_input.map), {"robustness.map_", {"robustness.map"}});
  rows<RobustnessInput>(k, scn, SCN(robustness_input), {"robustness.", paths, {}, {"compare", "refine"}});
}

std::vector<Key> build_registry() {
  std::vector<Key> k;
  plant_keys(k);
  design_keys(k);
  run_keys(k);
  tuning_keys(k);
  robustness_keys(k);
  rows<ExportOptions>(k, Scope::scenario, SCN(export_options), {"export.", {"options"}});
  rows<RodValidityOptions>(k, Scope::scenario, SCN(rod_validity), {"validity.", {"validity"}});
  rows<EquilibriumOptions>(k, Scope::scenario, SCN(equilibrium), {"equilibrium.", {"equilibrium"}});
  rows<SetPointOptions>(k, Scope::scenario, SCN(set_points), {"set_points.", {"set_points"}});
  rows<ScheduleSpec>(k, Scope::scenario, SCN(schedule), {"schedule.", {"schedule"}});
  return k;
}

#undef SEG
#undef SCN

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

std::string closest_key(const std::string& key) {
  std::vector<std::string> names;
  for (const auto& k : registry()) names.push_back(k.key);
  if (std::string near = closest_name(key, names, 3); !near.empty()) return near;  // only close spellings
  // Else a key of the same table whose help names what was written: plant.lenght -> plant.l
  // ("segment length"), the short keys' meaning spelled out.
  const std::size_t dot = key.rfind('.');
  if (dot == std::string::npos || key.size() - dot - 1 < 4) return "";
  const std::string table = key.substr(0, dot + 1), leaf = key.substr(dot + 1);
  std::vector<std::string> words;
  std::vector<const Key*> owners;
  for (const auto& k : registry()) {
    if (k.key.rfind(table, 0) != 0) continue;
    std::string w;
    for (const char ch : k.help + " ") {
      if (std::isalpha(static_cast<unsigned char>(ch))) {
        w += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      } else if (!w.empty()) {
        if (w.size() >= 4) {
          words.push_back(w);
          owners.push_back(&k);
        }
        w.clear();
      }
    }
  }
  const std::string word = closest_name(leaf, words, 2);
  if (word.empty()) return "";
  return owners[std::find(words.begin(), words.end(), word) - words.begin()]->key;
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
