/// @file
/// hyperarm/names.hpp — one table of names per enum, read by to_string, parsing and help texts.
///
/// Each public enum specialises EnumNames<E> next to its definition with the spelling of every
/// value (the first entry of a value is its name; later entries are accepted aliases):
///
///   template <> struct hyperarm::EnumNames<hyperarm::TimeScheme> {
///     static constexpr std::array table{std::pair{TimeScheme::crank_nicolson, "crank_nicolson"},
///                                       std::pair{TimeScheme::rk4, "rk4"}};
///   };
///   hyperarm::to_string(hyperarm::TimeScheme::rk4);                          // "rk4"
///   hyperarm::parse_enum<hyperarm::TimeScheme>("rk4", "scheme");  // TimeScheme::rk4
///   hyperarm::enum_choices<hyperarm::TimeScheme>();                          // "crank_nicolson | rk4"
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hyperarm {

template <class E>
struct EnumNames;  ///< specialised per enum: static constexpr std::array<std::pair<E, const char*>, N> table

template <class E>
concept NamedEnum = requires {
  EnumNames<E>::table;
};

/// The name of a value ("unknown" for a value outside the table).
template <NamedEnum E>
std::string to_string(E e) {
  for (const auto& [v, n] : EnumNames<E>::table)
    if (v == e) return n;
  return "unknown";
}

/// The names of every value, in table order, without aliases.
template <NamedEnum E>
std::vector<std::string> enum_names() {
  std::vector<std::string> out;
  for (const auto& [v, n] : EnumNames<E>::table)
    if (to_string(v) == n) out.emplace_back(n);
  return out;
}

/// "a | b | c" (or with another separator), for help texts and messages.
template <NamedEnum E>
std::string enum_choices(std::string_view separator = " | ") {
  std::string out;
  for (const auto& n : enum_names<E>()) out += (out.empty() ? "" : std::string(separator)) + n;
  return out;
}

/// The value named `name`; throws std::invalid_argument("<field> must be one of a, b; got 'x'").
template <NamedEnum E>
E parse_enum(const std::string& name, const std::string& field) {
  for (const auto& [v, n] : EnumNames<E>::table)
    if (name == n) return v;
  throw std::invalid_argument(field + " must be one of " + enum_choices<E>(", ") + "; got '" + name + "'");
}

}  // namespace hyperarm
