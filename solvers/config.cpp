#include "config.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <toml++/toml.h>

#include "default_config.hpp"  // generated from examples/default.toml

namespace hyperarm::cli {
namespace {

enum class Kind { number, integer, text, list };

struct KeySpec {
  std::string key;
  Kind kind;
  std::string help;
};

const std::vector<KeySpec>& registry() {
  static const std::vector<KeySpec> keys = {
      {"plant.a", Kind::number, "wave speed squared EI/I_rho, > 0"},
      {"plant.b", Kind::number, "damping -b1/I_rho (<= 0 dissipative), finite"},
      {"plant.c", Kind::number, "reaction -c1/I_rho (> 0 unstable), finite"},
      {"plant.d", Kind::number, "input gain 1/EI, > 0"},
      {"plant.l", Kind::number, "segment length, > 0"},
      {"plant.EI", Kind::number, "bending stiffness, > 0 (physical form; excludes a, b, c, d)"},
      {"plant.I_rho", Kind::number, "rotational inertia density, > 0 (physical form)"},
      {"plant.b1", Kind::number, "distributed damping, >= 0 (physical form)"},
      {"plant.c1", Kind::number, "elastic foundation term, finite (physical form)"},
      {"observer.cbar", Kind::number, "observer target reaction cbar, finite"},
      {"observer.theta", Kind::number, "split of the diagonal jump, in [0, 1]"},
      {"observer.C0", Kind::number, "k0(l, l), finite"},
      {"observer.C1", Kind::number, "k1(0, 0), finite"},
      {"controller.cbar", Kind::number, "controller target reaction cbar_c, finite"},
      {"kernel.method", Kind::text, "exact | marching | high_order | sparse"},
      {"kernel.grid", Kind::integer, "lattice intervals M for marching/sparse, >= 2"},
      {"kernel.degree", Kind::integer, "Chebyshev degree n for high_order, in [4, 60]"},
      {"observer.variant", Kind::text, "corrected (MATH.md) | paper (printed (4.23)-(4.24))"},
      {"gains.rule", Kind::text, "gauss_legendre | clenshaw_curtis | trapezoid | naive"},
      {"gains.nodes", Kind::integer, "Fredholm nodes n, in [2, 2000]"},
      {"spectrum.N", Kind::integer, "intervals (finite_difference) or degree (collocation), in [4, 4000]"},
      {"spectrum.discretisation", Kind::text, "finite_difference | collocation"},
      {"controller.type", Kind::text, "none | paper | state_feedback | output_feedback"},
      {"controller.damping", Kind::number, "boundary damper c_d of the controller target, >= 0"},
      {"reference.tip_angle", Kind::number, "desired tip angle q^d(l) (activates tracking)"},
      {"reference.curve", Kind::list, "desired curve q^d(s) = sum_k c_k s^k, coefficients [c0, c1, ...] (projected)"},
      {"sensors.noise", Kind::number, "std of additive sensor noise, >= 0"},
      {"sensors.sample_period", Kind::number, "sampling period (0 = continuous), >= 0"},
      {"sensors.seed", Kind::integer, "noise seed, >= 0"},
      {"actuator.tau_max", Kind::number, "torque limit |tau| <= tau_max, > 0 (absent = none)"},
      {"initial.offset", Kind::number, "initial shape q(0,s) = offset + bend (s/l)^2"},
      {"initial.bend", Kind::number, "initial shape q(0,s) = offset + bend (s/l)^2"},
      {"initial.guess", Kind::number, "initial observer state q^(0,s) = guess"},
      {"simulation.t_end", Kind::number, "simulated time, > 0"},
      {"simulation.dt", Kind::number, "time step, > 0"},
      {"simulation.N", Kind::integer, "spatial intervals, in [4, 100000]"},
      {"simulation.scheme", Kind::text, "crank_nicolson | rk4"},
      {"simulation.output_interval", Kind::number, "time-series spacing, > 0"},
      {"simulation.viscosity", Kind::number, "numerical viscosity eta, >= 0"},
      {"simulation.shape_times", Kind::list, "times at which shapes.csv records the backbone"},
      {"simulation.segments", Kind::integer, "number of identical segments in the arm, in [1, 100]"},
      {"tuning.algorithm", Kind::text, "LN_BOBYQA | LN_COBYLA | LN_SBPLX | LN_NELDERMEAD | GN_DIRECT_L | GN_CRS2_LM | GN_ISRES | G_MLSL_LDS"},
      {"tuning.local_algorithm", Kind::text, "local optimiser of G_MLSL_LDS"},
      {"tuning.max_evaluations", Kind::integer, "evaluation budget, >= 1"},
      {"tuning.ftol_rel", Kind::number, "relative objective tolerance, >= 0"},
      {"tuning.xtol_rel", Kind::number, "relative parameter tolerance, >= 0"},
      {"tuning.max_time_s", Kind::number, "time limit in s (0 = none)"},
      {"tuning.seed", Kind::integer, "NLopt seed (stochastic algorithms)"},
      {"tuning.bounds.observer.cbar", Kind::list, "[lower, upper]: tune observer.cbar from its configured value"},
      {"tuning.bounds.observer.theta", Kind::list, "[lower, upper]: tune observer.theta"},
      {"tuning.bounds.observer.C0", Kind::list, "[lower, upper]: tune observer.C0"},
      {"tuning.bounds.observer.C1", Kind::list, "[lower, upper]: tune observer.C1"},
      {"tuning.bounds.controller.cbar", Kind::list, "[lower, upper]: tune controller.cbar"},
      {"tuning.bounds.controller.damping", Kind::list, "[lower, upper]: tune controller.damping"},
      {"tuning.w_tracking", Kind::number, "weight of int ||q - q^r||^2, >= 0"},
      {"tuning.w_effort", Kind::number, "weight r of int tau^2, >= 0"},
      {"tuning.w_observer", Kind::number, "weight of int ||q~||^2, >= 0"},
      {"tuning.w_noise", Kind::number, "weight of the gain norms, >= 0"},
      {"tuning.tau_max", Kind::number, "constraint max |tau| <= tau_max, > 0"},
      {"tuning.max_condition", Kind::number, "constraint cond(I - K) <= limit, > 1"},
      {"tuning.sigma_min", Kind::number, "constraint spectral abscissa <= -sigma_min"},
      {"tuning.robust", Kind::text, "nominal | mean | worst"},
      {"tuning.scale_a", Kind::list, "robust: scale factors of a, one per instance"},
      {"tuning.scale_b", Kind::list, "robust: scale factors of b"},
      {"tuning.scale_c", Kind::list, "robust: scale factors of c"},
      {"tuning.samples", Kind::integer, "robust: number of sampled plants (a, b, c scaled uniformly in 1 +- spread)"},
      {"tuning.spread", Kind::number, "robust: relative spread of the sampled scale factors, in [0, 0.9]"},
      {"tuning.N", Kind::integer, "grid of the tuning simulations, in [4, 4096]"},
      {"tuning.t_end", Kind::number, "horizon of the tuning simulations, > 0"},
      {"tuning.dt", Kind::number, "time step of the tuning simulations, > 0"},
      {"tuning.spectrum_N", Kind::integer, "grid of the abscissa constraint, in [4, 400]"},
  };
  return keys;
}

const KeySpec* find_key(const std::string& k) {
  for (const auto& s : registry())
    if (s.key == k) return &s;
  return nullptr;
}

std::string describe_source(const std::string& src) { return src.empty() ? "" : " (" + src + ")"; }

ConfigValue check_type(const KeySpec& spec, const ConfigValue& v, const std::string& src) {
  if (spec.kind == Kind::list) {
    if (!std::holds_alternative<std::vector<double>>(v))
      throw ConfigError(spec.key + " must be a list of numbers (" + spec.help + ")" + describe_source(src));
    for (double d : std::get<std::vector<double>>(v))
      if (!std::isfinite(d)) throw ConfigError(spec.key + " entries must be finite" + describe_source(src));
    return v;
  }
  if (spec.kind == Kind::text) {
    if (!std::holds_alternative<std::string>(v))
      throw ConfigError(spec.key + " must be a string (" + spec.help + ")" + describe_source(src));
    return v;
  }
  if (!std::holds_alternative<double>(v))
    throw ConfigError(spec.key + " must be a number (" + spec.help + ")" + describe_source(src));
  const double d = std::get<double>(v);
  if (!std::isfinite(d)) throw ConfigError(spec.key + " must be finite, got " + std::to_string(d) + describe_source(src));
  if (spec.kind == Kind::integer && d != std::floor(d))
    throw ConfigError(spec.key + " must be an integer, got " + std::to_string(d) + describe_source(src));
  return v;
}

void flatten(const toml::table& t, const std::string& prefix, std::map<std::string, ConfigValue>& out,
             const std::string& src) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, key, out, src);
      continue;
    }
    const KeySpec* spec = find_key(key);
    if (!spec) throw ConfigError("unknown config key '" + key + "'" + describe_source(src));
    ConfigValue v;
    if (const auto* arr = node.as_array()) {
      std::vector<double> xs;
      for (const auto& el : *arr) {
        auto d = el.value<double>();
        if (!d || !(el.is_floating_point() || el.is_integer()))
          throw ConfigError(key + " must be a list of numbers (" + spec->help + ")" + describe_source(src));
        xs.push_back(*d);
      }
      v = xs;
    } else if (auto d = node.value<double>(); d && (node.is_floating_point() || node.is_integer())) v = *d;
    else if (auto s = node.value<std::string>(); s && node.is_string()) v = *s;
    else throw ConfigError(key + " has an unsupported type (" + spec->help + ")" + describe_source(src));
    out[key] = check_type(*spec, v, src);
  }
}

ConfigValue parse_set_value(const std::string& text) {
  if (text.empty()) return text;
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (end && *end == '\0') return d;
  return text;
}

}  // namespace

std::string default_config_toml() { return kDefaultConfigToml; }

std::string to_toml(const std::map<std::string, ConfigValue>& values) {
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> tables;
  for (const auto& [k, v] : values) {
    const auto dot = k.rfind('.');
    const std::string table = k.substr(0, dot), key = k.substr(dot + 1);
    std::ostringstream os;
    os.precision(17);
    if (std::holds_alternative<double>(v)) {
      const double d = std::get<double>(v);
      if (d == std::floor(d) && std::abs(d) < 1e15 && find_key(k) && find_key(k)->kind == Kind::integer) os << (long long)d;
      else os << std::showpoint << d;
    } else if (std::holds_alternative<std::string>(v)) {
      os << '"' << std::get<std::string>(v) << '"';
    } else {
      os << '[';
      const auto& xs = std::get<std::vector<double>>(v);
      for (std::size_t i = 0; i < xs.size(); ++i) os << (i ? ", " : "") << std::showpoint << xs[i];
      os << ']';
    }
    tables[table].emplace_back(key, os.str());
  }
  std::string out;
  for (const auto& [t, kvs] : tables) {
    out += "[" + t + "]\n";
    for (const auto& [k, v] : kvs) out += k + " = " + v + "\n";
    out += "\n";
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> known_keys() {
  std::vector<std::pair<std::string, std::string>> r;
  for (const auto& s : registry()) r.emplace_back(s.key, s.help);
  return r;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& sets) {
  std::map<std::string, ConfigValue> values;
  // The default scenario first, then the file, then --set.
  flatten(toml::parse(default_config_toml()), "", values, "default scenario");
  if (!path.empty()) {
    std::ifstream in(path);
    if (!in) throw ConfigError("cannot read config file '" + path + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    toml::table tbl;
    try {
      tbl = toml::parse(ss.str(), path);
    } catch (const toml::parse_error& e) {
      std::ostringstream os;
      os << "malformed TOML in '" << path << "' at line " << e.source().begin.line << ", column "
         << e.source().begin.column << ": " << e.description();
      throw ConfigError(os.str());
    }
    std::map<std::string, ConfigValue> from_file;
    flatten(tbl, "", from_file, path);
    // A file that gives physical parameters replaces the default coefficients.
    const bool physical = from_file.count("plant.EI") || from_file.count("plant.I_rho") ||
                          from_file.count("plant.b1") || from_file.count("plant.c1");
    if (physical) {
      for (const char* k : {"plant.a", "plant.b", "plant.c", "plant.d"}) {
        if (from_file.count(k))
          throw ConfigError(std::string("plant: give either coefficients (a, b, c, d) or physical parameters "
                                        "(EI, I_rho, b1, c1), not both; '") + path + "' sets " + k);
        values.erase(k);
      }
    }
    // A file that asks for a curve replaces the default tip angle (and the other way round).
    if (from_file.count("reference.curve") && !from_file.count("reference.tip_angle")) values.erase("reference.tip_angle");
    if (from_file.count("reference.tip_angle") && !from_file.count("reference.curve")) values.erase("reference.curve");
    for (auto& [k, v] : from_file) values[k] = v;
  }
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set expects key=value, got '" + s + "'");
    const std::string key = s.substr(0, eq);
    const KeySpec* spec = find_key(key);
    if (!spec) throw ConfigError("unknown config key '" + key + "' (--set " + s + ")");
    const std::string text = s.substr(eq + 1);
    if (text.empty()) throw ConfigError(key + " needs a value (--set " + s + ")");
    ConfigValue v;
    if (spec->kind == Kind::text) v = text;
    else if (spec->kind == Kind::list) {
      std::vector<double> xs;
      std::string t = text;
      if (!t.empty() && t.front() == '[') t.erase(0, 1);
      if (!t.empty() && t.back() == ']') t.pop_back();
      std::stringstream ss(t);
      std::string item;
      while (std::getline(ss, item, ',')) {
        const ConfigValue x = parse_set_value(item);
        if (!std::holds_alternative<double>(x)) throw ConfigError(key + " must be a list of numbers (--set " + s + ")");
        xs.push_back(std::get<double>(x));
      }
      v = xs;
    } else v = parse_set_value(text);
    values[key] = check_type(*spec, v, "--set " + s);
    if (key == "reference.curve") values.erase("reference.tip_angle");
    if (key == "reference.tip_angle") values.erase("reference.curve");
    if (key == "plant.EI" || key == "plant.I_rho" || key == "plant.b1" || key == "plant.c1") {
      for (const char* k : {"plant.a", "plant.b", "plant.c", "plant.d"}) values.erase(k);
    }
  }

  Scenario sc;
  auto num = [&](const std::string& k, double fallback) {
    auto it = values.find(k);
    return it == values.end() ? fallback : std::get<double>(it->second);
  };
  const bool physical = values.count("plant.EI") || values.count("plant.I_rho") || values.count("plant.b1") ||
                        values.count("plant.c1");
  try {
    if (physical) {
      if (values.count("plant.a") || values.count("plant.b") || values.count("plant.c") || values.count("plant.d"))
        throw ConfigError("plant: give either coefficients (a, b, c, d) or physical parameters (EI, I_rho, b1, c1), not both");
      PhysicalParameters pp;
      pp.EI = num("plant.EI", pp.EI);
      pp.I_rho = num("plant.I_rho", pp.I_rho);
      pp.b1 = num("plant.b1", pp.b1);
      pp.c1 = num("plant.c1", pp.c1);
      pp.l = num("plant.l", pp.l);
      sc.plant = PlantCoefficients::from_physical(pp);
    } else {
      sc.plant.a = num("plant.a", sc.plant.a);
      sc.plant.b = num("plant.b", sc.plant.b);
      sc.plant.c = num("plant.c", sc.plant.c);
      sc.plant.d = num("plant.d", sc.plant.d);
      sc.plant.l = num("plant.l", sc.plant.l);
      sc.plant.validate("plant");
    }
    sc.observer.cbar = num("observer.cbar", sc.observer.cbar);
    sc.observer.theta = num("observer.theta", sc.observer.theta);
    sc.observer.C0 = num("observer.C0", sc.observer.C0);
    sc.observer.C1 = num("observer.C1", sc.observer.C1);
    sc.observer.validate("observer");
    sc.controller_cbar = num("controller.cbar", sc.controller_cbar);
    require_finite("controller.cbar", sc.controller_cbar);
    if (auto it = values.find("kernel.method"); it != values.end()) {
      try {
        sc.kernel_options.method = parse_goursat_method(std::get<std::string>(it->second));
      } catch (const std::invalid_argument& e) {
        throw ConfigError(std::string("kernel.") + e.what());
      }
    }
    const double grid = num("kernel.grid", sc.kernel_options.grid);
    if (grid < 2 || grid > 32768) throw ConfigError("kernel.grid must be in [2, 32768], got " + std::to_string(grid));
    sc.kernel_options.grid = static_cast<int>(grid);
    const double degree = num("kernel.degree", sc.kernel_options.degree);
    if (degree < 4 || degree > 60) throw ConfigError("kernel.degree must be in [4, 60], got " + std::to_string(degree));
    sc.kernel_options.degree = static_cast<int>(degree);
    auto text = [&](const std::string& k, const std::string& fallback) {
      auto it = values.find(k);
      return it == values.end() ? fallback : std::get<std::string>(it->second);
    };
    auto wrap = [](const std::string& key, auto&& parse) {
      try {
        return parse();
      } catch (const std::invalid_argument& e) {
        std::string m = e.what();
        throw ConfigError(m.rfind(key, 0) == 0 ? m : key + ": " + m);
      }
    };
    sc.observer_options.variant =
        wrap("observer.variant", [&] { return parse_observer_variant(text("observer.variant", "corrected")); });
    sc.observer_options.kernel = sc.kernel_options;
    sc.observer_options.fredholm.rule =
        wrap("gains.rule", [&] { return parse_fredholm_rule(text("gains.rule", "gauss_legendre")); });
    const double fn = num("gains.nodes", sc.observer_options.fredholm.nodes);
    if (fn < 2 || fn > 2000) throw ConfigError("gains.nodes must be in [2, 2000], got " + std::to_string(fn));
    sc.observer_options.fredholm.nodes = static_cast<int>(fn);
    sc.spectrum_options.discretisation = wrap("spectrum.discretisation", [&] {
      return parse_discretisation(text("spectrum.discretisation", "finite_difference"));
    });
    const double sn = num("spectrum.N", sc.spectrum_options.N);
    if (sn < 4 || sn > 4000) throw ConfigError("spectrum.N must be in [4, 4000], got " + std::to_string(sn));
    sc.spectrum_options.N = static_cast<int>(sn);

    // Closed loop.
    SegmentSpec& seg = sc.segment;
    seg.plant = sc.plant;
    seg.observer = sc.observer;
    seg.observer_options = sc.observer_options;
    seg.controller.type =
        wrap("controller.type", [&] { return parse_controller_type(text("controller.type", "output_feedback")); });
    seg.controller.cbar = sc.controller_cbar;
    seg.controller.damping = num("controller.damping", 0.0);
    if (values.count("reference.tip_angle") && values.count("reference.curve"))
      throw ConfigError("reference: give reference.tip_angle or reference.curve, not both");
    if (values.count("reference.tip_angle")) {
      seg.reference.active = true;
      seg.reference.tip_angle = num("reference.tip_angle", 0.0);
    }
    if (auto it = values.find("reference.curve"); it != values.end()) {
      const auto c = std::get<std::vector<double>>(it->second);
      if (c.empty()) throw ConfigError("reference.curve must list at least one coefficient");
      seg.reference.active = true;
      seg.reference.curve = [c](double s) {
        double v = 0.0;
        for (std::size_t k = c.size(); k-- > 0;) v = v * s + c[k];
        return v;
      };
    }
    seg.sensors.noise = num("sensors.noise", 0.0);
    seg.sensors.sample_period = num("sensors.sample_period", 0.0);
    const double seed = num("sensors.seed", 1.0);
    if (seed < 0 || seed > 4294967295.0) throw ConfigError("sensors.seed must be in [0, 2^32 - 1]");
    seg.sensors.seed = static_cast<unsigned>(seed);
    if (values.count("actuator.tau_max")) seg.tau_max = num("actuator.tau_max", 0.0);
    const double off = num("initial.offset", 0.1), bend = num("initial.bend", 0.2), guess = num("initial.guess", 0.0);
    const double l = sc.plant.l;
    seg.initial_shape = [off, bend, l](double s) { return off + bend * (s / l) * (s / l); };
    seg.initial_guess = [guess](double) { return guess; };
    const double simN = num("simulation.N", 128);
    if (simN < 4 || simN > 100000) throw ConfigError("simulation.N must be in [4, 100000], got " + std::to_string(simN));
    seg.N = static_cast<int>(simN);
    seg.viscosity = num("simulation.viscosity", 0.0);
    sc.simulation.t_end = num("simulation.t_end", 30.0);
    sc.simulation.dt = num("simulation.dt", 0.01);
    sc.simulation.output_interval = num("simulation.output_interval", 0.05);
    sc.simulation.scheme = wrap("simulation.scheme", [&] { return parse_time_scheme(text("simulation.scheme", "crank_nicolson")); });
    if (auto it = values.find("simulation.shape_times"); it != values.end())
      sc.simulation.shape_times = std::get<std::vector<double>>(it->second);
    else
      sc.simulation.shape_times = {0.0, 0.5 * sc.simulation.t_end, sc.simulation.t_end};
    const double segs = num("simulation.segments", 1);
    if (segs < 1 || segs > 100) throw ConfigError("simulation.segments must be in [1, 100], got " + std::to_string(segs));
    sc.segments = static_cast<int>(segs);
    // Tuning.
    TuningSpec& tu = sc.tuning;
    tu.base = seg;
    for (const std::string& name : tunable_parameters()) {
      auto it = values.find("tuning.bounds." + name);
      if (it == values.end()) continue;
      const auto& bnd = std::get<std::vector<double>>(it->second);
      if (bnd.size() != 2 || !(bnd[0] < bnd[1]))
        throw ConfigError("tuning.bounds." + name + " must be [lower, upper] with lower < upper");
      const double start = name == "observer.cbar"      ? seg.observer.cbar
                           : name == "observer.theta"   ? seg.observer.theta
                           : name == "observer.C0"      ? seg.observer.C0
                           : name == "observer.C1"      ? seg.observer.C1
                           : name == "controller.cbar"  ? seg.controller.cbar
                                                        : seg.controller.damping;
      if (start < bnd[0] || start > bnd[1])
        throw ConfigError("tuning.bounds." + name + ": the start value " + std::to_string(start) + " of " + name +
                          " must lie within the bounds");
      tu.parameters.push_back({name, bnd[0], bnd[1], start, true});
    }
    tu.weights = {num("tuning.w_tracking", 1.0), num("tuning.w_effort", 0.01), num("tuning.w_observer", 0.1),
                  num("tuning.w_noise", 0.0)};
    tu.constraints.tau_max = values.count("tuning.tau_max") ? num("tuning.tau_max", 0.0) : INFINITY;
    tu.constraints.max_condition = num("tuning.max_condition", 1e6);
    tu.constraints.sigma_min = num("tuning.sigma_min", 0.05);
    tu.robust = wrap("tuning.robust", [&] { return parse_robust_mode(text("tuning.robust", "nominal")); });
    {
      auto list = [&](const std::string& k) {
        auto it = values.find(k);
        return it == values.end() ? std::vector<double>{} : std::get<std::vector<double>>(it->second);
      };
      const auto sa = list("tuning.scale_a"), sb = list("tuning.scale_b"), scl = list("tuning.scale_c");
      const std::size_t m = std::max({sa.size(), sb.size(), scl.size()});
      for (const auto* v : {&sa, &sb, &scl})
        if (!v->empty() && v->size() != m)
          throw ConfigError("tuning.scale_a, tuning.scale_b and tuning.scale_c must have the same length (or be absent)");
      for (std::size_t i = 0; i < m; ++i)
        tu.perturbations.push_back({sa.empty() ? 1.0 : sa[i], sb.empty() ? 1.0 : sb[i], scl.empty() ? 1.0 : scl[i]});
      if (values.count("tuning.samples")) {
        if (m > 0) throw ConfigError("tuning: give tuning.scale_* or tuning.samples, not both");
        const double ns = num("tuning.samples", 0), spread = num("tuning.spread", 0.1);
        if (ns < 1 || ns > 1000) throw ConfigError("tuning.samples must be in [1, 1000]");
        if (!(spread >= 0 && spread <= 0.9)) throw ConfigError("tuning.spread must be in [0, 0.9]");
        std::mt19937_64 rng(static_cast<unsigned>(num("tuning.seed", 42)));
        std::uniform_real_distribution<double> u(1.0 - spread, 1.0 + spread);
        for (int i = 0; i < static_cast<int>(ns); ++i) tu.perturbations.push_back({u(rng), u(rng), u(rng)});
      }
    }
    const double tN = num("tuning.N", 32);
    if (tN < 4 || tN > 4096) throw ConfigError("tuning.N must be in [4, 4096], got " + std::to_string(tN));
    tu.base.N = static_cast<int>(tN);
    tu.simulation = sc.simulation;
    tu.simulation.t_end = num("tuning.t_end", 10.0);
    tu.simulation.dt = num("tuning.dt", 0.02);
    tu.simulation.shape_times.clear();
    tu.spectrum_N = static_cast<int>(num("tuning.spectrum_N", 12));
    OptimizerOptions& op = sc.optimizer;
    op.algorithm = text("tuning.algorithm", "LN_COBYLA");
    op.local_algorithm = text("tuning.local_algorithm", "LN_BOBYQA");
    op.max_evaluations = static_cast<int>(num("tuning.max_evaluations", 100));
    op.ftol_rel = num("tuning.ftol_rel", 1e-6);
    op.xtol_rel = num("tuning.xtol_rel", 1e-6);
    op.max_time_s = num("tuning.max_time_s", 0.0);
    op.seed = static_cast<unsigned>(num("tuning.seed", 42));

    // The closed loop and the run are validated where they are used (ClosedLoop, simulate):
    // c̄ = 0 is refused there but must still run for `gains` (with a warning).
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  // Record what was used, the plant always in coefficient form too.
  sc.resolved = values;
  sc.resolved["plant.a"] = sc.plant.a;
  sc.resolved["plant.b"] = sc.plant.b;
  sc.resolved["plant.c"] = sc.plant.c;
  sc.resolved["plant.d"] = sc.plant.d;
  sc.resolved["plant.l"] = sc.plant.l;
  return sc;
}

}  // namespace hyperarm::cli
