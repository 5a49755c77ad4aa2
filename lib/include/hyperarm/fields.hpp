/// @file
/// hyperarm/fields.hpp — one table per options or spec struct: each field described once.
///
/// A struct S with a table declares `static const FieldTable<S>& fields();` and its own name,
/// `static constexpr const char* type_name = "S";`. Each row names the
/// field as users write it (the Python keyword, the last part of a configuration key), the C++
/// member, its type, its Range (rules.hpp) or choices (names.hpp), its unit and one line of help.
/// validate() walks the table (check_fields) and adds only the rules that tie fields together; the
/// configuration registry, the Python keywords and properties, the stubs and the key reference all
/// read the same rows, so a field is added in one place.
///
///   using S = hyperarm::GoursatOptions;
///   const auto& row = hyperarm::find_field(S::fields(), "grid");
///   row.rule.describe();                                  // "in [2, 32768]"
///   S o;
///   row.set(o, 64.0);                                     // o.grid = 64
///   hyperarm::check_fields(o, S::fields(), "kernel");     // throws FieldError("kernel.grid", ...)
///                                                         //   for a value outside its rule
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "hyperarm/names.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm {

/// A field's kind of value: a number, a whole number, a flag, one of named choices, a text, a list
/// of numbers.
enum class FieldType { number, integer, flag, choice, text, list };
/// The names of FieldType's values.
template <>
struct EnumNames<FieldType> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{FieldType::number, "number"},
                                    std::pair{FieldType::integer, "integer"},
                                    std::pair{FieldType::flag, "flag"},
                                    std::pair{FieldType::choice, "choice"},
                                    std::pair{FieldType::text, "text"},
                                    std::pair{FieldType::list, "list"}};
};

/// A field's value: numbers (integers too) as double, flags as bool, choices and text as string.
using FieldValue = std::variant<double, bool, std::string, std::vector<double>>;

/// One row of S's field table: a member's name, type, rule, unit, help, and access to it.
template <class S>
struct Field {
  std::string name;    ///< as users write it (the Python keyword, the key's last part)
  std::string member;  ///< the C++ member it is ("lambda" for the keyword "lam")
  FieldType type = FieldType::number;  ///< the kind of value
  Range rule;                        ///< number, integer (lists: every entry finite)
  std::vector<std::string> choices;  ///< choice: the enum's names
  std::string unit;                  ///< "" for a count, a flag, a name or a ratio
  std::string help;                  ///< one line
  bool optional = false;             ///< may be absent (std::optional, or a limit whose +inf is "none")
  bool library_only = false;         ///< an option of the library that the configuration does not offer
  bool tunable = false;              ///< a design parameter `tune` may free (tuning.hpp)
  /// The value (nullopt when absent) and the assignment of a value of the row's type.
  std::function<std::optional<FieldValue>(const S&)> get;
  std::function<void(S&, const FieldValue&)> set;  ///< assigns a value of the row's type

  /// A row the configuration does not offer (fluent, for the table rows).
  Field&& library() && { library_only = true; return std::move(*this); }
  /// A number that `tune` may free, as "<the segment's member>.<name>" ("observer.cbar").
  Field&& tunable_parameter() && { tunable = true; return std::move(*this); }
};
/// S's field table: one row per field, in the order the outputs list them.
template <class S>
using FieldTable = std::vector<Field<S>>;

namespace detail {
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
constexpr bool is_count = std::is_integral_v<T> && !std::is_same_v<T, bool>;
}  // namespace detail

/// A row for the member `m` of S, spelled `member` (the name users write, too). The type
/// follows the member: double (number), int/unsigned (integer), bool (flag), a named enum (choice),
/// std::string (text), std::vector<double> (list), std::optional of a number (optional).
template <class S, class T>
Field<S> field(std::string member, T S::*m, Range rule, std::string unit, std::string help) {
  Field<S> f;
  f.name = member;
  f.member = std::move(member);
  f.rule = rule;
  f.unit = std::move(unit);
  f.help = std::move(help);
  if constexpr (detail::is_optional<T>::value) {
    using V = typename T::value_type;
    f.type = detail::is_count<V> ? FieldType::integer : FieldType::number;
    f.optional = true;
    f.get = [m](const S& s) -> std::optional<FieldValue> {
      if (!(s.*m)) return std::nullopt;
      return static_cast<double>(*(s.*m));
    };
    f.set = [m](S& s, const FieldValue& v) { s.*m = static_cast<V>(std::get<double>(v)); };
  } else if constexpr (std::is_same_v<T, bool>) {
    f.type = FieldType::flag;
    f.get = [m](const S& s) -> std::optional<FieldValue> { return s.*m; };
    f.set = [m](S& s, const FieldValue& v) { s.*m = std::get<bool>(v); };
  } else if constexpr (std::is_arithmetic_v<T>) {
    f.type = detail::is_count<T> ? FieldType::integer : FieldType::number;
    f.get = [m](const S& s) -> std::optional<FieldValue> { return static_cast<double>(s.*m); };
    f.set = [m](S& s, const FieldValue& v) { s.*m = static_cast<T>(std::get<double>(v)); };
  } else if constexpr (NamedEnum<T>) {
    f.type = FieldType::choice;
    f.choices = enum_names<T>();
    f.get = [m](const S& s) -> std::optional<FieldValue> { return to_string(s.*m); };
    f.set = [m, n = f.name](S& s, const FieldValue& v) { s.*m = parse_enum<T>(std::get<std::string>(v), n); };
  } else if constexpr (std::is_same_v<T, std::string>) {
    f.type = FieldType::text;
    f.get = [m](const S& s) -> std::optional<FieldValue> { return s.*m; };
    f.set = [m](S& s, const FieldValue& v) { s.*m = std::get<std::string>(v); };
  } else {
    static_assert(std::is_same_v<T, std::vector<double>>, "a field is a number, flag, enum, text or list");
    f.type = FieldType::list;
    f.get = [m](const S& s) -> std::optional<FieldValue> { return s.*m; };
    f.set = [m](S& s, const FieldValue& v) { s.*m = std::get<std::vector<double>>(v); };
  }
  return f;
}

/// A limit held as a double whose +infinity means "none": optional, absent when +inf.
template <class S>
Field<S> limit_field(std::string member, double S::*m, Range rule, std::string unit, std::string help) {
  Field<S> f = field(std::move(member), m, rule, std::move(unit), std::move(help));
  f.optional = true;
  f.get = [m](const S& s) -> std::optional<FieldValue> {
    if (std::isinf(s.*m) && s.*m > 0) return std::nullopt;
    return s.*m;
  };
  return f;
}

/// The row called `name`; throws std::invalid_argument when the table has none.
template <class S>
const Field<S>& find_field(const FieldTable<S>& table, const std::string& name) {
  for (const auto& f : table)
    if (f.name == name) return f;
  throw std::invalid_argument("no field '" + name + "'");
}

/// How messages other than a rule's violation (a result's status, an exception) refer to a field:
/// "GoursatOptions::grid" for member_name<GoursatOptions>("grid"). A front end translates these
/// names into its own (the command line into keys, config::keyed_text). Throws std::logic_error
/// when S's table has no row for the member.
template <class S>
std::string member_name(const std::string& member) {
  for (const auto& f : S::fields())
    if (f.member == member) return std::string(S::type_name) + "::" + member;
  throw std::logic_error(std::string(S::type_name) + " has no field '" + member + "'");
}

/// Checks every number and integer of `s` against its row's rule (absent optionals skipped, list
/// entries finite); throws FieldError naming "prefix.name" for the first violation.
template <class S>
void check_fields(const S& s, const FieldTable<S>& table, const std::string& prefix) {
  for (const auto& f : table) {
    if (f.type != FieldType::number && f.type != FieldType::integer && f.type != FieldType::list) continue;
    const auto v = f.get(s);
    if (!v) continue;
    if (f.type == FieldType::list) {
      for (double x : std::get<std::vector<double>>(*v)) Range::finite().check(field_name(prefix, f.name), x);
      continue;
    }
    f.rule.check(field_name(prefix, f.name), std::get<double>(*v));
  }
}

}  // namespace hyperarm
