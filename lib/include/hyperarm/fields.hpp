/// @file
/// hyperarm/fields.hpp — each field of an options or spec struct described once, beside its member.
///
/// A struct S with a table defines, right after its members, `static const FieldTable<S>& fields()`
/// and its own name, `static constexpr const char* type_name = "S";`. Each row is the one
/// description of a member: the name users write (the Python keyword, the last part of a
/// configuration key), the member, its rule (a Range, rules.hpp) or choices (names.hpp), its unit,
/// one line of help and flags (library only, tunable). Everything else reads the rows: validate()
/// walks them (check_fields) and adds only the rules that tie fields together; the member's
/// Doxygen brief (docs/field_docs.py), the configuration keys and default.toml, the Python
/// keywords, properties, docstrings, repr, equality, pickling and stubs, and the key reference.
///
///   using S = hyperarm::GoursatOptions;
///   const auto& row = hyperarm::find_field(S::fields(), "grid");
///   row.rule.describe();                                  // "in [2, 32768]"
///   S o;
///   row.set(o, 64.0);                                     // o.grid = 64
///   hyperarm::check_fields(o, S::fields(), "kernel");     // throws FieldError("kernel.grid", ...)
///                                                         //   for a value outside its rule
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include "hyperarm/names.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm {

/// A field's kind of value: a number, a whole number, a flag, one of named choices, a text, a list
/// of numbers, a list of named choices (held as their names, comma-separated).
enum class FieldType { number, integer, flag, choice, text, list, choices };
/// The names of FieldType's values.
template <>
struct EnumNames<FieldType> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{FieldType::number, "number"},
                                    std::pair{FieldType::integer, "integer"},
                                    std::pair{FieldType::flag, "flag"},
                                    std::pair{FieldType::choice, "choice"},
                                    std::pair{FieldType::text, "text"},
                                    std::pair{FieldType::list, "list"},
                                    std::pair{FieldType::choices, "choices"}};
};

/// A field's value: numbers (integers too) as double, flags as bool, choices and text as string.
using FieldValue = std::variant<double, bool, std::string, std::vector<double>>;

template <class S>
struct Field;
namespace detail {
/// How a row reads and writes its member: one set of plain functions per kind of member and type
/// (not per row), handed the row, which holds the member pointer.
template <class S>
struct FieldOps {
  std::optional<FieldValue> (*get)(const S&, const Field<S>&);
  void (*set)(S&, const FieldValue&, const Field<S>&);
  void (*clear)(S&, const Field<S>&);  ///< nullptr for a row that is never absent
};
}  // namespace detail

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
  const detail::FieldOps<S>* ops = nullptr;  ///< how the member is read and written (field())
  std::array<unsigned char, sizeof(int S::*)> pointer{};  ///< the member pointer's bytes (field())

  /// The value (nullopt when absent).
  [[nodiscard]] std::optional<FieldValue> get(const S& s) const { return ops->get(s, *this); }
  /// Assigns a value of the row's type.
  void set(S& s, const FieldValue& v) const { ops->set(s, v, *this); }
  /// An optional row: makes it absent (nothing for the others).
  void clear(S& s) const {
    if (ops->clear) ops->clear(s, *this);
  }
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
template <class T>
struct is_enum_vector : std::false_type {};
template <NamedEnum E>
struct is_enum_vector<std::vector<E>> : std::true_type {
  using type = E;
};
}  // namespace detail

namespace detail {
template <class T>
constexpr bool is_number = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;
template <class T>
constexpr bool is_number<std::optional<T>> = is_number<T>;

// The row's member pointer, stored as bytes (every data member pointer of S has one size).
template <class S, class T>
T S::*member_of(const Field<S>& f) {
  static_assert(sizeof(T S::*) == sizeof(int S::*), "data member pointers of one size");
  T S::*m;
  std::memcpy(&m, f.pointer.data(), sizeof m);
  return m;
}
template <class S, class T>
Field<S> row_of(std::string name, T S::*m, std::string unit, std::string help, const FieldOps<S>* ops) {
  Field<S> f;
  f.name = name;
  f.member = std::move(name);
  f.unit = std::move(unit);
  f.help = std::move(help);
  f.ops = ops;
  std::memcpy(f.pointer.data(), &m, sizeof m);
  return f;
}
// The operations of each kind of member.
template <class S, class T>
constexpr FieldOps<S> number_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> {
      return static_cast<double>(s.*member_of<S, T>(f));
    },
    [](S& s, const FieldValue& v, const Field<S>& f) { s.*member_of<S, T>(f) = static_cast<T>(std::get<double>(v)); },
    nullptr};
template <class S, class T>
constexpr FieldOps<S> optional_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> {
      const T& x = s.*member_of<S, T>(f);
      if (!x) return std::nullopt;
      return static_cast<double>(*x);
    },
    [](S& s, const FieldValue& v, const Field<S>& f) {
      s.*member_of<S, T>(f) = static_cast<typename T::value_type>(std::get<double>(v));
    },
    [](S& s, const Field<S>& f) { (s.*member_of<S, T>(f)).reset(); }};
template <class S>
constexpr FieldOps<S> limit_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> {
      const double x = s.*member_of<S, double>(f);
      if (std::isinf(x) && x > 0) return std::nullopt;
      return x;
    },
    [](S& s, const FieldValue& v, const Field<S>& f) { s.*member_of<S, double>(f) = std::get<double>(v); },
    [](S& s, const Field<S>& f) { s.*member_of<S, double>(f) = std::numeric_limits<double>::infinity(); }};
// A value held as itself in FieldValue (a flag, a text, a list).
template <class S, class T>
constexpr FieldOps<S> plain_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> { return s.*member_of<S, T>(f); },
    [](S& s, const FieldValue& v, const Field<S>& f) { s.*member_of<S, T>(f) = std::get<T>(v); }, nullptr};
template <class S>
constexpr FieldOps<S> optional_list_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> {
      const auto& x = s.*member_of<S, std::optional<std::vector<double>>>(f);
      if (!x) return std::nullopt;
      return *x;
    },
    [](S& s, const FieldValue& v, const Field<S>& f) {
      s.*member_of<S, std::optional<std::vector<double>>>(f) = std::get<std::vector<double>>(v);
    },
    [](S& s, const Field<S>& f) { (s.*member_of<S, std::optional<std::vector<double>>>(f)).reset(); }};
template <class S, class E>
constexpr FieldOps<S> enum_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> { return to_string(s.*member_of<S, E>(f)); },
    [](S& s, const FieldValue& v, const Field<S>& f) {
      s.*member_of<S, E>(f) = parse_enum<E>(std::get<std::string>(v), f.name);
    },
    nullptr};
template <class S, class E>
constexpr FieldOps<S> enums_ops{
    [](const S& s, const Field<S>& f) -> std::optional<FieldValue> {
      std::string t;
      for (E e : s.*member_of<S, std::vector<E>>(f)) {
        if (!t.empty()) t += ',';
        t += to_string(e);
      }
      return t;
    },
    [](S& s, const FieldValue& v, const Field<S>& f) {
      std::vector<E> out;
      std::string item;
      for (std::istringstream in(std::get<std::string>(v)); std::getline(in, item, ',');) {
        item.erase(0, item.find_first_not_of(' '));
        item.erase(item.find_last_not_of(' ') + 1);
        out.push_back(parse_enum<E>(item, f.name));  // an empty item is refused
      }
      s.*member_of<S, std::vector<E>>(f) = std::move(out);
    },
    nullptr};
}  // namespace detail

/// The row of a number for the member `m` of S, called `name` (the name users write): a double
/// (number), an int or unsigned (integer) or a std::optional of one (optional), obeying `rule`.
template <class S, class T>
  requires detail::is_number<T>
Field<S> field(std::string name, T S::*m, Range rule, std::string unit, std::string help) {
  if constexpr (detail::is_optional<T>::value) {
    Field<S> f = detail::row_of(std::move(name), m, std::move(unit), std::move(help), &detail::optional_ops<S, T>);
    f.type = detail::is_count<typename T::value_type> ? FieldType::integer : FieldType::number;
    f.optional = true;
    f.rule = rule;
    return f;
  } else {
    Field<S> f = detail::row_of(std::move(name), m, std::move(unit), std::move(help), &detail::number_ops<S, T>);
    f.type = detail::is_count<T> ? FieldType::integer : FieldType::number;
    f.rule = rule;
    return f;
  }
}

/// The row of a value without a rule for the member `m` of S, called `name`: a bool (flag), a
/// named enum (choice), a std::string (text), a std::vector<double> (list; every entry finite; an
/// optional one may be absent) or a std::vector of a named enum (choices: "a,b,c" as a value; an empty item is refused).
template <class S, class T>
  requires(!detail::is_number<T>)
Field<S> field(std::string name, T S::*m, std::string unit, std::string help) {
  const auto row = [&](const detail::FieldOps<S>* ops, FieldType type) {
    Field<S> f = detail::row_of(std::move(name), m, std::move(unit), std::move(help), ops);
    f.type = type;
    return f;
  };
  if constexpr (std::is_same_v<T, bool>) {
    return row(&detail::plain_ops<S, bool>, FieldType::flag);
  } else if constexpr (NamedEnum<T>) {
    Field<S> f = row(&detail::enum_ops<S, T>, FieldType::choice);
    f.choices = enum_names<T>();
    return f;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return row(&detail::plain_ops<S, std::string>, FieldType::text);
  } else if constexpr (detail::is_enum_vector<T>::value) {
    using E = typename detail::is_enum_vector<T>::type;
    Field<S> f = row(&detail::enums_ops<S, E>, FieldType::choices);
    f.choices = enum_names<E>();
    return f;
  } else if constexpr (std::is_same_v<T, std::optional<std::vector<double>>>) {
    Field<S> f = row(&detail::optional_list_ops<S>, FieldType::list);
    f.optional = true;
    return f;
  } else {
    static_assert(std::is_same_v<T, std::vector<double>>, "a field is a number, flag, enum, text or list");
    return row(&detail::plain_ops<S, std::vector<double>>, FieldType::list);
  }
}

/// A limit held as a double whose +infinity means "none": optional, absent when +inf.
template <class S>
Field<S> limit_field(std::string name, double S::*m, Range rule, std::string unit, std::string help) {
  Field<S> f = detail::row_of(std::move(name), m, std::move(unit), std::move(help), &detail::limit_ops<S>);
  f.type = FieldType::number;
  f.optional = true;
  f.rule = rule;
  return f;
}

/// A member that is a struct with a table of its own, or an optional one (SegmentSpec::plant,
/// SegmentSpec::true_plant): its name and one line of help. A struct lists such members, next to
/// its table, as `static constexpr auto parts()`, a std::tuple of part(...); the front ends reach
/// the nested fields through them (the Python attributes spec.observer_options.fredholm.nodes).
template <class S, class T>
struct Part {
  const char* name;  ///< as users write it
  T S::*member;      ///< the member
  const char* help;  ///< one line
};
/// The part called `name` for the member `m`.
template <class S, class T>
constexpr Part<S, T> part(const char* name, T S::*m, const char* help) {
  return {name, m, help};
}
/// Calls f(p) for each part p of S (S::parts()); nothing when S has none.
template <class S, class F>
void for_each_part(F&& f) {
  if constexpr (requires { S::parts(); }) std::apply([&](const auto&... p) { (f(p), ...); }, S::parts());
}

/// The row called `name`; throws std::invalid_argument when the table has none.
template <class S>
const Field<S>& find_field(const FieldTable<S>& table, const std::string& name) {
  for (const auto& f : table)
    if (f.name == name) return f;
  throw std::invalid_argument("no field '" + name + "'");
}

/// The rule of S's member `member` (its row's); throws std::logic_error when S's table has none.
template <class S>
const Range& rule_of(const std::string& member) {
  for (const auto& f : S::fields())
    if (f.member == member) return f.rule;
  throw std::logic_error(std::string(S::type_name) + " has no field '" + member + "'");
}

/// How a front end spells a field in the library's messages: from the struct's type name and the
/// member ("GoursatOptions", "grid"), its own words ("kernel.grid" on the command line).
using FieldSpeller = std::string (*)(std::string_view type, std::string_view member);
/// Installs `speller` for every message built after it (nullptr: the default, "GoursatOptions::grid").
/// A front end calls it once at start-up, before any other thread runs.
void set_field_speller(FieldSpeller speller);
/// The field `type`::`member` as the installed speller spells it.
std::string spell_field(std::string_view type, std::string_view member);

/// How messages other than a rule's violation (a result's status, an exception) refer to a field:
/// spell_field(S::type_name, member), "GoursatOptions::grid" unless a front end spells it in its
/// own words. Throws std::logic_error when S's table has no row for the member.
template <class S>
std::string member_name(const std::string& member) {
  for (const auto& f : S::fields())
    if (f.member == member) return spell_field(S::type_name, member);
  throw std::logic_error(std::string(S::type_name) + " has no field '" + member + "'");
}

/// Checks the row `f` of `s` against its rule (a number or integer; an absent optional passes;
/// a list's entries finite); throws FieldError naming `name`.
template <class S>
void check_field(const S& s, const Field<S>& f, const std::string& name) {
  if (f.type != FieldType::number && f.type != FieldType::integer && f.type != FieldType::list) return;
  const auto v = f.get(s);
  if (!v) return;
  if (f.type == FieldType::list) {
    for (double x : std::get<std::vector<double>>(*v)) Range::finite().check(name, x);
    return;
  }
  f.rule.check(name, std::get<double>(*v));
}

/// Checks every row of `s` (check_field); throws FieldError naming "prefix.name" for the first
/// violation.
template <class S>
void check_fields(const S& s, const FieldTable<S>& table, const std::string& prefix) {
  for (const auto& f : table) check_field(s, f, field_name(prefix, f.name));
}

}  // namespace hyperarm
