// The loader: TOML and --set values checked against the registry, then applied to a Scenario
// that starts from the library's defaults, then resolved (plant forms, functions, the arm, tuning).
#include "hyperarm/config/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <toml++/toml.h>

#include "hyperarm/config/registry.hpp"

namespace hyperarm::config {
namespace {

using Values = std::map<std::string, ConfigValue>;

std::string describe_source(const std::string& src) { return src.empty() ? "" : " (" + src + ")"; }

// Whether s is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF):
// what a TOML file can hold, so that a value set on the command line is written back as it was.
bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > s.size()) return false;
    unsigned long cp = len == 1 ? c : c & (0x7F >> len);
    for (int k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    const unsigned long least[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < least[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

// The key's type, rule and choices; `name` is what the messages call it (with segment[i].).
ConfigValue check_value(const Key& spec, const std::string& name, const ConfigValue& v,
                        const std::string& src) {
  const std::string where = describe_source(src);
  if (spec.kind == Kind::list) {
    if (!std::holds_alternative<std::vector<double>>(v))
      throw ConfigError(name + " must be a list of numbers (" + spec.help + ")" + where);
    for (double d : std::get<std::vector<double>>(v))
      if (!std::isfinite(d)) throw ConfigError(name + " entries must be finite" + where);
    return v;
  }
  if (spec.kind == Kind::text) {
    if (!std::holds_alternative<std::string>(v))
      throw ConfigError(name + " must be a string (" + describe(spec) + ")" + where);
    const std::string& s = std::get<std::string>(v);
    if (!valid_utf8(s)) throw ConfigError(name + " must be UTF-8 text (TOML's encoding)" + where);
    if (!spec.choices.empty()) {
      bool found = false;
      for (const auto& c : spec.choices) found = found || c == s;
      // Aliases are accepted by the setter's parser; anything else is refused here.
      if (!found) {
        try {
          Scenario probe;
          spec.set(probe, probe.input, v);
        } catch (const std::invalid_argument&) {
          std::string list;
          for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
          throw ConfigError(name + " must be one of " + list + "; got '" + s + "'" + where);
        }
      }
    }
    return v;
  }
  if (!std::holds_alternative<double>(v))
    throw ConfigError(name + " must be a number (" + spec.help + ")" + where);
  const double d = std::get<double>(v);
  if (!std::isfinite(d)) throw ConfigError(name + " must be finite, got " + format_number(d) + where);
  if (spec.kind == Kind::integer && d != std::floor(d))
    throw ConfigError(name + " must be an integer, got " + format_number(d) + where);
  try {
    spec.rule.check(name, d);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what() + where);
  }
  return v;
}

const Key& known(const std::string& key, const std::string& src) {
  if (const Key* k = find_key(key)) return *k;
  const std::string near = closest_key(key);
  throw ConfigError("unknown config key '" + key + "'" + describe_source(src) +
                    (near.empty() ? "" : "; did you mean '" + near + "'?"));
}

ConfigValue toml_value(const toml::node& node, const Key& spec, const std::string& name,
                       const std::string& src) {
  if (const auto* arr = node.as_array()) {
    std::vector<double> xs;
    for (const auto& el : *arr) {
      auto d = el.value<double>();
      if (!d || !(el.is_floating_point() || el.is_integer()))
        throw ConfigError(name + " must be a list of numbers (" + spec.help + ")" + describe_source(src));
      xs.push_back(*d);
    }
    return xs;
  }
  if (auto d = node.value<double>(); d && (node.is_floating_point() || node.is_integer())) return *d;
  if (auto s = node.value<std::string>(); s && node.is_string()) return *s;
  throw ConfigError(name + " has an unsupported type (" + spec.help + ")" + describe_source(src));
}

// Tables nest at most this deep: every key is a few levels (segment[i].observer_options...), and a
// file of thousands of levels is refused before any recursion over them could exhaust the stack.
constexpr int kMaxTableDepth = 16;

// Flattens a table into key -> value; [[segment]] arrays go to `segments`, one map per table.
void flatten(const toml::table& t, const std::string& prefix, Values& out, std::vector<Values>* segments,
             const std::string& src, const std::string& shown = "", int depth = 0) {
  if (depth > kMaxTableDepth)
    throw ConfigError("tables nested deeper than " + std::to_string(kMaxTableDepth) + " levels (at '" +
                      prefix.substr(0, 80) + (prefix.size() > 80 ? "...'" : "'") + "): no key is that deep" +
                      describe_source(src));
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, key, out, segments, src, shown, depth + 1);
      continue;
    }
    if (key == "segment" && segments && node.is_array_of_tables()) {
      for (const auto& el : *node.as_array()) {
        segments->emplace_back();
        const std::string seg = "segment[" + std::to_string(segments->size()) + "].";
        flatten(*el.as_table(), "", segments->back(), nullptr, src, seg, depth + 1);
      }
      continue;
    }
    const Key& spec = known(key, src);
    if (!shown.empty() && spec.scope != Scope::segment)
      throw ConfigError(shown + key + ": " + key + " is not set per segment" + describe_source(src));
    out[key] = check_value(spec, shown + key, toml_value(node, spec, shown + key, src), src);
  }
}

// Merges one source into `merged`: a side of an exclusive group drops the other side given by
// earlier sources; one source giving both sides is an error.
bool has_any(const Values& v, const std::vector<std::string>& keys) {
  for (const auto& k : keys)
    if (v.count(k)) return true;
  return false;
}

// One source may not give both sides of an exclusive group (`prefix`: the segment's, "segment[i].").
void check_exclusive(const Values& source, const std::string& src, const std::string& prefix = "") {
  for (const auto& g : exclusive_groups())
    if (has_any(source, g.first) && has_any(source, g.second))
      throw ConfigError(prefix + g.message + describe_source(src));
}

void merge(Values& merged, const Values& source, const std::string& src) {
  check_exclusive(source, src);
  for (const auto& g : exclusive_groups()) {
    const bool a = has_any(source, g.first), b = has_any(source, g.second);
    for (const auto& k : (a ? g.second : b ? g.first : std::vector<std::string>{})) merged.erase(k);
  }
  for (const auto& [k, v] : source) merged[k] = v;
}

// A scenario is a few kilobytes of TOML; anything past this is not one (and /dev/zero never ends).
constexpr std::uintmax_t kMaxConfigBytes = 4u << 20;

// The line of `text` whose key or table header is more than kMaxTableDepth levels deep (dots outside quotes)
// (0 when none): TOML's parser builds such a path by recursion, so it is refused before parsing.
int too_deep_line(const std::string& text) {
  int line = 1, dots = 0;
  char quote = 0;
  bool comment = false, value = false;
  for (const char ch : text) {
    if (ch == '\n') {
      if (dots >= kMaxTableDepth) return line;
      ++line;
      dots = 0;
      quote = 0;
      comment = value = false;
    } else if (comment || value) {
      continue;
    } else if (quote) {
      if (ch == quote) quote = 0;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#') {
      comment = true;
    } else if (ch == '=') {
      value = true;  // the value's dots are numbers', not a path's
    } else if (ch == '.') {
      ++dots;
    }
  }
  return dots >= kMaxTableDepth ? line : 0;
}

toml::table parse_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError("config file '" + path + "' does not exist");
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError("config file '" + path + "' is not a regular file");
  if (std::filesystem::file_size(path, ec) > kMaxConfigBytes || ec)
    throw ConfigError("config file '" + path + "' is larger than 4 MiB: not a scenario");
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read config file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  if (const int line = too_deep_line(ss.str()))
    throw ConfigError("config file '" + path + "' line " + std::to_string(line) + ": a key or table nested deeper than " +
                      std::to_string(kMaxTableDepth) + " levels: no key is that deep");
  try {
    return toml::parse(ss.str(), path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "malformed TOML in '" << path << "' at line " << e.source().begin.line << ", column "
       << e.source().begin.column << ": " << e.description();
    throw ConfigError(os.str());
  }
}

ConfigValue parse_number(const std::string& text) {
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0') return d;
  return text;
}

ConfigValue parse_set_value(const Key& spec, const std::string& text, const std::string& s) {
  if (spec.kind == Kind::text) return text;
  if (spec.kind != Kind::list) return parse_number(text);
  std::vector<double> xs;
  std::string t = text;
  const bool opens = !t.empty() && t.front() == '[', closes = !t.empty() && t.back() == ']';
  if (opens != closes || (opens && t.size() < 2))
    throw ConfigError(spec.key + " must be a list of numbers, [a, b, ...] or a, b, ... (--set " + s + ")");
  if (opens) t = t.substr(1, t.size() - 2);
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const ConfigValue x = parse_number(item);
    if (!std::holds_alternative<double>(x))
      throw ConfigError(spec.key + " must be a list of numbers (--set " + s + ")");
    xs.push_back(std::get<double>(x));
  }
  return xs;
}

// "segment[3].plant.a" -> (3, "plant.a"); (0, key) for a top-level key.
std::pair<int, std::string> split_segment(const std::string& key, const std::string& src) {
  if (key.rfind("segment[", 0) != 0) return {0, key};
  const auto close = key.find("].");
  char* end = nullptr;
  const long i = close == std::string::npos ? 0 : std::strtol(key.c_str() + 8, &end, 10);
  if (close == std::string::npos || end != key.c_str() + close || i < 1 || i > 100)
    throw ConfigError("'" + key + "': a segment key reads segment[i].key with i in [1, 100]" +
                      describe_source(src));
  return {static_cast<int>(i), key.substr(close + 2)};
}

// The sources in order (file, then each --set), merged.
struct Given {
  Values top;
  std::vector<Values> segments;  // [[segment]] tables and segment[i] overrides, i = index + 1
  int file_tables = 0;           // [[segment]] tables in the file
};

Given read_sources(const std::string& path, const std::vector<std::string>& sets) {
  Given g;
  if (!path.empty()) {
    Values file;
    std::vector<Values> segs;
    flatten(parse_file(path), "", file, &segs, path);
    merge(g.top, file, path);
    g.file_tables = static_cast<int>(segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i) {
      g.segments.emplace_back();
      check_exclusive(segs[i], path, "segment[" + std::to_string(i + 1) + "].");
      merge(g.segments.back(), segs[i], path + ", segment[" + std::to_string(i + 1) + "]");
    }
  }
  Values command_line;  // every top-level --set, for the exclusive groups: one source
  std::map<int, Values> segment_lines;  // and every --set of each segment[i]
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set expects key=value, got '" + s + "'");
    const std::string src = "--set " + s;
    const auto [index, key] = split_segment(s.substr(0, eq), src);
    const Key& spec = known(key, src);
    const std::string text = s.substr(eq + 1);
    if (text.empty()) throw ConfigError(s.substr(0, eq) + " needs a value (" + src + ")");
    const std::string name = s.substr(0, eq);
    Values one{{key, check_value(spec, name, parse_set_value(spec, text, s), src)}};
    if (index == 0) {
      merge(g.top, one, src);
      command_line[key] = one[key];
      check_exclusive(command_line, "the --set options");
      continue;
    }
    if (spec.scope != Scope::segment)
      throw ConfigError(name + ": " + key +
                        " is not set per segment (only plant, truth, observer, controller, "
                        "sensors, actuator and initial keys are)" +
                        describe_source(src));
    if (static_cast<int>(g.segments.size()) < index) g.segments.resize(index);
    merge(g.segments[index - 1], one, src);
    segment_lines[index][key] = one[key];
    check_exclusive(segment_lines[index], "the --set options", "segment[" + std::to_string(index) + "].");
  }
  return g;
}

void apply(Scenario& sc, SegmentInput& seg, const Values& values, const std::string& prefix) {
  for (const Key& k : registry()) {
    auto it = values.find(k.key);
    if (it == values.end()) continue;
    if (!prefix.empty() && k.scope != Scope::segment)
      throw ConfigError(prefix + k.key + ": " + k.key + " is not set per segment");
    k.set(sc, seg, it->second);
  }
}

// The segment's plant from its form, its simulated plant, and its initial shapes.
SegmentSpec resolve_segment(const Scenario& sc, SegmentInput& in) {
  SegmentSpec sp = in.spec;
  if (in.physical.given()) {
    PhysicalParameters given = in.physical.over(PhysicalParameters{});
    given.l = sp.plant.l;
    sp.plant = PlantCoefficients::from_physical(given);
    in.spec.plant = sp.plant;
    in.physical = {};  // from here on the coefficients carry it
  }
  sp.plant.validate("plant");
  sp.observer.validate("observer");
  sp.controller.validate("controller");
  sp.taper.validate("taper");
  if (const GoursatOptions& k = sp.observer_options.kernel;
      k.extrapolation > 0 && (k.method == GoursatMethod::marching || k.method == GoursatMethod::sparse) &&
      (k.grid % (1 << k.extrapolation) != 0 || k.grid / (1 << k.extrapolation) < 4)) {
    const int f = 1 << k.extrapolation;
    throw ConfigError("kernel.extrapolation = " + std::to_string(k.extrapolation) + " halves kernel.grid " +
                      std::to_string(k.extrapolation) + " times: kernel.grid must be a multiple of " +
                      std::to_string(f) + " and >= " + std::to_string(4 * f) + ", got " + std::to_string(k.grid));
  }
  if (const TruthInput& t = in.truth; t.a || t.b || t.c || t.d) {
    PlantCoefficients p = sp.plant;
    p.a = t.a.value_or(p.a);
    p.b = t.b.value_or(p.b);
    p.c = t.c.value_or(p.c);
    p.d = t.d.value_or(p.d);
    sp.true_plant = p;
  }
  if (in.truth.physical.given()) {
    // The model's physical parameters with the given ones in their place.
    sp.true_plant = PlantCoefficients::from_physical(in.truth.physical.over(sp.plant.physical()));
  }
  const InitialShape init = in.initial;
  const double l = sp.plant.l;
  sp.initial_shape = [init, l](double s) { return init.offset + init.bend * (s / l) * (s / l); };
  sp.initial_guess = [g = init.guess](double) { return g; };
  sp.reference = {};
  if (sc.reference.tip_angle && sc.reference.curve.empty()) {
    sp.reference.active = true;
    sp.reference.tip_angle = *sc.reference.tip_angle;
  }
  if (!sc.reference.curve.empty()) {
    const auto c = sc.reference.curve;
    sp.reference.active = true;
    sp.reference.curve = [c](double s) {
      double v = 0.0;
      for (std::size_t k = c.size(); k-- > 0;) v = v * s + c[k];
      return v;
    };
  }
  return sp;
}

void resolve_tuning(Scenario& sc) {
  TuningSpec& tu = sc.tuning;
  tu.base = sc.segment;
  tu.simulation.scheme = sc.simulation.scheme;
  tu.simulation.output_interval = sc.simulation.output_interval;
  tu.simulation.max_steps = sc.simulation.max_steps;
  tu.simulation.shape_times.clear();
  for (const std::string& name : tunable_parameters()) {
    auto it = sc.bounds.find(name);
    if (it == sc.bounds.end()) continue;
    const auto& b = it->second;
    if (b.size() != 2 || !(b[0] < b[1]))
      throw ConfigError("tuning.bounds." + name + " must be [lower, upper] with lower < upper");
    const double start = parameter_value(sc.segment, name);
    if (start < b[0] || start > b[1])
      throw ConfigError("tuning.bounds." + name + ": the start value " + format_number(start) + " of " +
                        name + " must lie within the bounds");
    tu.parameters.push_back({name, b[0], b[1], start, true});
  }
  const std::size_t m = std::max({sc.tuning_input.scale_a.size(), sc.tuning_input.scale_b.size(), sc.tuning_input.scale_c.size()});
  for (const auto* v : {&sc.tuning_input.scale_a, &sc.tuning_input.scale_b, &sc.tuning_input.scale_c})
    if (!v->empty() && v->size() != m)
      throw ConfigError(
          "tuning.scale_a, tuning.scale_b and tuning.scale_c must have the same length (or be absent)");
  auto at = [](const std::vector<double>& v, std::size_t i) { return v.empty() ? 1.0 : v[i]; };
  for (std::size_t i = 0; i < m; ++i)
    tu.perturbations.push_back({at(sc.tuning_input.scale_a, i), at(sc.tuning_input.scale_b, i), at(sc.tuning_input.scale_c, i)});
  if (sc.tuning_input.samples) {
    if (m > 0) throw ConfigError("tuning: give tuning.scale_* or tuning.samples, not both");
    std::mt19937_64 rng(sc.optimizer.seed);
    std::uniform_real_distribution<double> u(1.0 - sc.tuning_input.spread, 1.0 + sc.tuning_input.spread);
    for (int i = 0; i < *sc.tuning_input.samples; ++i) tu.perturbations.push_back({u(rng), u(rng), u(rng)});
  }
}

void resolve_robustness(Scenario& sc) {
  // The text through the row of RobustnessOptions' table, which parses it.
  try {
    find_field(RobustnessOptions::fields(), "parameters").set(sc.robustness, sc.robustness_input.parameters);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("robustness." + std::string(e.what()));
  }
  sc.robustness.validate();
  sc.tuning.robustness = sc.robustness;
  if (sc.robustness_input.map.x == sc.robustness_input.map.y)
    throw ConfigError("robustness.map_x and robustness.map_y must differ, both are " + to_string(sc.robustness_input.map.x));
}

// Every key with its final value (per-segment overrides as segment[i].key).
Values record(const Scenario& sc, const Given& given) {
  Values r;
  static const Scenario defaults;
  for (const Key& k : registry())
    if (auto v = k.get(sc, sc.input))
      r[k.key] = *v;
    else if (k.kind == Kind::list && k.get(defaults, defaults.input))  // emptied: kept, so that it is written
      r[k.key] = std::vector<double>{};
  for (std::size_t i = 0; i < given.segments.size(); ++i)
    for (const auto& [k, v] : given.segments[i]) r["segment[" + std::to_string(i + 1) + "]." + k] = v;
  return r;
}

void resolve_arm(Scenario& sc, const Given& given) {
  const int files = given.file_tables, tables = static_cast<int>(given.segments.size());
  if (files > 0 && given.top.count("simulation.segments") && sc.run.segments != files)
    throw ConfigError("simulation.segments = " + std::to_string(sc.run.segments) + " but the config describes " +
                      std::to_string(files) + " segments ([[segment]] tables); give one or the other");
  const int count = std::max(sc.run.segments, files);
  if (const Key* k = find_key("simulation.segments"); k && !k->rule.contains(count))
    throw ConfigError("the config describes " + std::to_string(count) +
                      " segments ([[segment]] tables); simulation.segments must be " + k->rule.describe() +
                      ", got " + std::to_string(count));
  if (tables > count)
    throw ConfigError("segment[" + std::to_string(tables) + "]: the arm has " + std::to_string(count) +
                      " segment(s) (simulation.segments or [[segment]] tables)");
  sc.run.segments = count;
  sc.arm.clear();
  for (int i = 0; i < count; ++i) {
    SegmentInput si = sc.input;
    const std::string prefix = "segment[" + std::to_string(i + 1) + "].";
    try {
      if (i < tables) apply(sc, si, given.segments[i], prefix);
      sc.arm.push_back(resolve_segment(sc, si));
      // An arm's segment is checked whole here, so that every rule names it (the top-level
      // segment alone is checked where it is used: gains still runs a target at cbar = 0).
      if (count > 1 || tables > 0) sc.arm.back().validate("");
    } catch (const std::invalid_argument& e) {
      throw ConfigError(prefix + e.what());
    }
  }
}

}  // namespace

PhysicalParameters PhysicalInput::over(PhysicalParameters base) const {
  base.EI = EI.value_or(base.EI);
  base.I_rho = I_rho.value_or(base.I_rho);
  base.b1 = b1.value_or(base.b1);
  base.c1 = c1.value_or(base.c1);
  return base;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& sets) {
  const Given given = read_sources(path, sets);
  Scenario sc;
  try {
    apply(sc, sc.input, given.top, "");
    if (!sc.reference.curve.empty()) sc.reference.tip_angle.reset();
    sc.segment = resolve_segment(sc, sc.input);
    resolve_arm(sc, given);
    sc.simulation.shape_times =
        sc.run.shape_times ? *sc.run.shape_times
                       : std::vector<double>{0.0, 0.5 * sc.simulation.t_end, sc.simulation.t_end};
    resolve_tuning(sc);
    resolve_robustness(sc);
    sc.rod_validity.validate();  // validity.*: the lists' rules beside their fields'
    // The closed loop and the run are validated where they are used (ClosedLoop, simulate):
    // cbar = 0 is refused there but must still run for `gains` (with a warning).
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  sc.resolved = record(sc, given);
  return sc;
}

std::vector<std::pair<std::string, std::string>> known_keys() {
  std::vector<std::pair<std::string, std::string>> r;
  for (const auto& k : registry()) r.emplace_back(k.key, describe(k));
  return r;
}

namespace {
// A value as TOML writes it: a number in its shortest exact form (a float with ".0" unless it is
// an integer key's), a text as a TOML string escaped by toml++'s own formatter, a list of numbers.
std::string toml_scalar(const std::string& key, const ConfigValue& v) {
  if (const auto* d = std::get_if<double>(&v)) {
    const Key* k = find_key(key);
    const bool integral = k && k->kind == Kind::integer;
    std::string s = format_number(*d);
    if (!integral && s.find_first_of(".eE") == std::string::npos && s.find("inf") == std::string::npos &&
        s.find("nan") == std::string::npos)
      s += ".0";
    return s;
  }
  if (const auto* text = std::get_if<std::string>(&v)) {
    std::ostringstream os;
    os << toml::toml_formatter(toml::table{{"v", *text}}, toml::toml_formatter::default_flags &
                                                              ~toml::format_flags::allow_literal_strings);
    const std::string line = os.str();
    const std::size_t at = line.find(" = ") + 3, end = line.find_last_not_of('\n');
    return line.substr(at, end + 1 - at);
  }
  std::string out = "[";
  const auto& xs = std::get<std::vector<double>>(v);
  for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? ", " : "") + toml_scalar("", xs[i]);
  return out + "]";
}
}  // namespace

std::string to_toml(const std::map<std::string, ConfigValue>& values) {
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> tables;
  std::map<int, std::vector<std::pair<std::string, std::string>>> segments;
  int count = 0;  // simulation.segments: an arm with [[segment]] tables has that many of them
  for (const auto& [k, v] : values) {
    const auto [index, key] = split_segment(k, "");
    if (index > 0) {
      segments[index].emplace_back(key, toml_scalar(key, v));
      continue;
    }
    if (k == "simulation.segments" && std::holds_alternative<double>(v))
      count = static_cast<int>(std::get<double>(v));
    const auto dot = k.rfind('.');
    tables[k.substr(0, dot)].emplace_back(k.substr(dot + 1), toml_scalar(k, v));
  }
  std::string out;
  for (const auto& [t, kvs] : tables) {
    out += "[" + t + "]\n";
    for (const auto& [k, v] : kvs) out += k + " = " + v + "\n";
    out += "\n";
  }
  if (!segments.empty()) {
    const int n = std::max(count, segments.rbegin()->first);
    for (int i = 1; i <= n; ++i) {
      out += "[[segment]]\n";
      if (segments.count(i))
        for (const auto& [k, v] : segments[i]) out += k + " = " + v + "\n";
      out += "\n";
    }
  }
  return out;
}

std::string defaults_toml() {
  const Scenario defaults;
  std::string out =
      "# hyperarm default scenario: an unstable segment (c > 0), MATH.md's running example.\n"
      "# Generated by `hyperarm keys --toml` from the key registry (every default is the library's);\n"
      "# a test checks that this file is that output. `hyperarm keys` lists every key with its rule.\n";
  std::string table;
  for (const Key& k : registry()) {
    const auto v = k.get(defaults, defaults.input);
    if (!v) continue;
    const auto dot = k.key.rfind('.');
    const std::string t = k.key.substr(0, dot);
    if (t != table) {
      out += "\n[" + t + "]\n";
      table = t;
    }
    out += k.key.substr(dot + 1) + " = " + toml_scalar(k.key, *v) + "   # " + k.help + "\n";
  }
  return out;
}

}  // namespace hyperarm::config
