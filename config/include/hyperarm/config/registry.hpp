// The key registry of the command line: every configuration key once, with its type, scope, help,
// the library's Range for it, its default (read from the struct it sets) and the field it sets.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hyperarm/config/scenario.hpp"

namespace hyperarm::config {

enum class Kind { number, integer, text, list };
enum class Scope {
  scenario,  ///< one value for the whole run
  segment,   ///< may be overridden per segment ([[segment]] tables, --set segment[i].key=value)
};

/// One configuration key: its name, type, scope, help, unit, rule, and access to what it sets.
struct Key {
  std::string key;                   ///< "plant.a", "simulation.N", ...
  Kind kind = Kind::number;          ///< the kind of value
  Scope scope = Scope::scenario;     ///< scenario or per segment
  std::string help;                  ///< what the key is
  std::string unit;                  ///< its unit ("" for counts, names, flags and ratios)
  Range rule;                        ///< numbers (lists: every entry finite)
  std::vector<std::string> choices;  ///< text keys: the accepted names
  /// The current value (the default on a default Scenario); nullopt = absent (no default).
  std::function<std::optional<ConfigValue>(const Scenario&, const SegmentInput&)> get;
  /// Sets the field; the value has been checked against kind, rule and choices.
  std::function<void(Scenario&, SegmentInput&, const ConfigValue&)> set;
  /// The names the library gives this field in a rule's violation (FieldError::field): its path
  /// under each struct it is validated in, "N" for simulation.N (SegmentSpec::N),
  /// "options.fredholm.nodes" and "observer_options.fredholm.nodes" for gains.nodes.
  std::vector<std::string> paths;
  /// The field as the library names it in its other messages before a front end spells it
  /// (fields.hpp's member_name): "FredholmOptions::nodes" for gains.nodes; "" for keys of the
  /// command line's own.
  std::string member;
};

const std::vector<Key>& registry();
const Key* find_key(const std::string& key);
/// The closest of `names` to `word` by edit distance, if within max_distance (for "did you mean"), or "".
std::string closest_name(const std::string& word, const std::vector<std::string>& names,
                         std::size_t max_distance);
/// The closest known key to `key`, or "".
std::string closest_key(const std::string& key);
/// The key whose library name (Key::paths or Key::member) is `field`, or "" when none is.
std::string key_for_field(const std::string& field);
/// The key that sets the library's field `type`::`member` ("gains.nodes" for FredholmOptions,
/// nodes), or "type::member" when no key does; a member of two keys (SimulationOptions::dt:
/// simulation.dt and tuning.dt) is named by the first, the scenario's own. The command line
/// installs it as the library's FieldSpeller (fields.hpp), so that the library's messages name
/// fields by their keys.
std::string key_of_member(std::string_view type, std::string_view member);
/// The message of a library's FieldError with the field named by its key (unchanged when the
/// field has none), e.g. "options.fredholm.nodes must be ..." -> "gains.nodes must be ...".
std::string keyed_message(const FieldError& e);
/// "wave speed squared EI/I_rho [m^2/s^2]; > 0; per segment; default 1" — the line `hyperarm keys` prints.
std::string describe(const Key& k);

/// Mutually exclusive groups of keys: giving one side in a source drops the other side given by
/// an earlier source; giving both in one source is an error with `message`.
struct Exclusive {
  std::vector<std::string> first;   ///< one side's keys
  std::vector<std::string> second;  ///< the other side's
  std::string message;              ///< the error when one source gives both
};
const std::vector<Exclusive>& exclusive_groups();

}  // namespace hyperarm::config
