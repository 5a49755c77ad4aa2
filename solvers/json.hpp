// The command line's JSON of the library's values, derived from their descriptions: a result's
// members (hyperarm/members.hpp) and a struct's field rows (hyperarm/fields.hpp) by their names,
// an enum by its name, numbers, flags, text and vectors as themselves, a matrix as its rows (a
// non-finite number is null, as nlohmann writes it). No member is listed here:
// a summary picks members by name, and a name that the struct does not describe is a logic_error.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm::cli {

template <class T>
nlohmann::json json_of(const T& v);

namespace detail {
template <class T>
struct is_sequence : std::false_type {};
template <class T>
struct is_sequence<std::vector<T>> : std::true_type {};
template <class T, std::size_t N>
struct is_sequence<std::array<T, N>> : std::true_type {};
}  // namespace detail

// Every described member of `r` ({name: value}), or those of `names` only, in any order.
template <class R>
nlohmann::json members_json(const R& r, std::initializer_list<const char*> names = {}) {
  nlohmann::json j = nlohmann::json::object();
  for_each_member<R>([&](const auto& m) {
    bool wanted = names.size() == 0;
    for (const char* n : names) wanted = wanted || std::string(n) == m.name;
    if (wanted) j[m.name] = json_of(r.*(m.member));
  });
  for (const char* n : names)
    if (!j.contains(n)) throw std::logic_error(std::string("members_json: no described member '") + n + "'");
  return j;
}

// Every field row of `s` ({name: value}; an absent optional as null), or those of `names` only.
template <class S>
nlohmann::json fields_json(const S& s, std::initializer_list<const char*> names = {}) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : S::fields()) {
    bool wanted = names.size() == 0;
    for (const char* n : names) wanted = wanted || f.name == n;
    if (!wanted) continue;
    const auto v = f.get(s);
    if (!v)
      j[f.name] = nullptr;
    else if (f.type == FieldType::integer)  // a count as an integer (31, not 31.0)
      j[f.name] = static_cast<long long>(std::get<double>(*v));
    else
      j[f.name] = std::visit([](const auto& x) { return nlohmann::json(x); }, *v);
  }
  for (const char* n : names)
    if (!j.contains(n)) throw std::logic_error(std::string("fields_json: no field '") + n + "'");
  return j;
}

// A value as JSON (see the file's comment).
template <class T>
nlohmann::json json_of(const T& v) {
  if constexpr (NamedEnum<T>) {
    return to_string(v);
  } else if constexpr (DescribedResult<T>) {
    return members_json(v);
  } else if constexpr (requires { T::fields(); }) {
    return fields_json(v);
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    return std::vector<double>(v.data(), v.data() + v.size());
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd> || std::is_same_v<T, Eigen::RowVectorXd>) {
    nlohmann::json rows = nlohmann::json::array();  // a matrix (a row vector too) as its rows
    for (Eigen::Index r = 0; r < v.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index c = 0; c < v.cols(); ++c) row.push_back(v(r, c));
      rows.push_back(row);
    }
    return rows;
  } else if constexpr (detail::is_sequence<T>::value) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(json_of(x));
    return a;
  } else if constexpr (std::is_same_v<T, std::complex<double>>) {
    return nlohmann::json::array({v.real(), v.imag()});  // [re, im]
  } else if constexpr (std::is_constructible_v<nlohmann::json, const T&>) {
    return v;
  } else {  // an operator, a kernel, a callable: no value to write
    throw std::logic_error("json_of: a member of no JSON form");
  }
}

}  // namespace hyperarm::cli
