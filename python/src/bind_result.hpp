// A Python class for a result that describes its members (hyperarm/members.hpp), all of it from
// the description: a read-only attribute per member (its docstring the member's help and unit;
// numbers, flags and text as themselves, an enum as its name, a vector of numbers as a numpy
// array (a matrix, and a row vector, as a 2-D one), a nested result or struct as its own class), ok for an Outcome, repr, pickling by the
// members, equality of the members' values and the description itself (R.members()). A class may add views of its own after it
// (columns of a time series, a matrix of a flat vector): they are computed, not members.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <type_traits>
#include <vector>

#include "hyperarm/members.hpp"
#include "hyperarm/status.hpp"
#include "hyperarm/version.hpp"

namespace hyperarm::python {

namespace py = pybind11;

namespace result_detail {
template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_double_array : std::false_type {};
template <std::size_t N>
struct is_double_array<std::array<double, N>> : std::true_type {};
template <class T>
constexpr bool is_scalar_member = std::is_arithmetic_v<T> || NamedEnum<T>;
}  // namespace result_detail

// A member's value as Python reads it (see the file's comment).
template <class T>
py::object to_python(const T& v) {
  if constexpr (NamedEnum<T>) {
    return py::str(to_string(v));
  } else if constexpr (std::is_same_v<T, std::vector<double>> || result_detail::is_double_array<T>::value) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
  } else if constexpr (std::is_same_v<T, std::vector<std::complex<double>>>) {
    return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(v.size()), v.data());
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd> || std::is_same_v<T, Eigen::RowVectorXd>) {
    const Eigen::MatrixXd M = v;  // a row vector as a 1 x n matrix
    return py::cast(M);
  } else {
    return py::cast(v);
  }
}

// A member's state for pickling: an enum as its integer, a described record (one that is not a
// bound class of its own) as the tuple of its members, a list of them as a list; anything else
// as pybind11 casts it (numbers, text, vectors, pairs, bound picklable classes).
template <class T>
py::object member_state(const T& v);
template <class T>
void restore_member(const py::handle& h, T& v);

template <class R>
py::tuple members_state(const R& r) {
  py::list out;
  for_each_member<R>([&](const auto& m) { out.append(member_state(r.*(m.member))); });
  return py::tuple(out);
}
template <class R>
void restore_members(const py::tuple& t, R& r) {
  std::size_t n = 0;
  for_each_member<R>([&](const auto&) { ++n; });
  if (t.size() != n) throw std::runtime_error("cannot unpickle: the state has " + std::to_string(t.size()) +
                                              " members, the class " + std::to_string(n));
  std::size_t i = 0;
  for_each_member<R>([&](const auto& m) { restore_member(t[i++], r.*(m.member)); });
}

template <class T>
py::object member_state(const T& v) {
  if constexpr (std::is_enum_v<T>) {
    return py::int_(static_cast<int>(v));
  } else if constexpr (DescribedResult<T> && !std::is_base_of_v<Outcome, T>) {
    return members_state(v);
  } else if constexpr (result_detail::is_vector<T>::value) {
    if constexpr (DescribedResult<typename T::value_type> || std::is_enum_v<typename T::value_type>) {
      py::list out;
      for (const auto& x : v) out.append(member_state(x));
      return out;
    } else {
      return py::cast(v);
    }
  } else {
    return py::cast(v);
  }
}
template <class T>
void restore_member(const py::handle& h, T& v) {
  if constexpr (std::is_enum_v<T>) {
    v = static_cast<T>(h.cast<int>());
  } else if constexpr (DescribedResult<T> && !std::is_base_of_v<Outcome, T>) {
    restore_members(h.cast<py::tuple>(), v);
  } else if constexpr (result_detail::is_vector<T>::value) {
    if constexpr (DescribedResult<typename T::value_type> || std::is_enum_v<typename T::value_type>) {
      v.clear();
      for (const auto& x : h) restore_member(x, v.emplace_back());
    } else {
      v = h.cast<T>();
    }
  } else {
    v = h.cast<T>();
  }
}

// Two members' states alike, with NaN equal to NaN (a result's "none" is NaN: never slack,
// not settled), element by element through tuples and lists.
inline bool states_equal(const py::handle& a, const py::handle& b) {
  if (py::isinstance<py::float_>(a) && py::isinstance<py::float_>(b)) {
    const double x = a.cast<double>(), y = b.cast<double>();
    return x == y || (std::isnan(x) && std::isnan(y));
  }
  const bool sequences = (py::isinstance<py::tuple>(a) || py::isinstance<py::list>(a)) &&
                         (py::isinstance<py::tuple>(b) || py::isinstance<py::list>(b));
  if (!sequences) return a.equal(b);
  const auto x = py::reinterpret_borrow<py::sequence>(a), y = py::reinterpret_borrow<py::sequence>(b);
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!states_equal(x[i], y[i])) return false;
  return true;
}

// A described member's docstring: its help and unit.
template <class M>
std::string member_doc(const M& m) {
  return std::string(m.help) + (*m.unit ? std::string(" [") + m.unit + "]" : "");
}

// The description of R's members as dicts (name, unit, help).
template <class R>
py::list member_rows() {
  py::list out;
  for_each_member<R>([&](const auto& m) {
    py::dict d;
    d["name"] = m.name;
    d["unit"] = m.unit;
    d["help"] = m.help;
    out.append(d);
  });
  return out;
}

// Python's class for the described result R: see the file's comment. The repr shows the
// members that are numbers, flags or names.
// `pickle`: only for a result whose members all pickle (not one holding a kernel or an operator).
template <class R, class... Extra>
py::class_<R, Extra...> bind_result(py::module_& m, const char* name, const char* doc, bool pickle = true) {
  static_assert(DescribedResult<R>, "a result that describes its members (members.hpp)");
  py::class_<R, Extra...> c(m, name, doc);
  c.def(py::init<>(), "An empty result (status not_computed); results come from the library's calls");
  for_each_member<R>([&](const auto& mb) {
    auto member = mb.member;
    c.def_property_readonly(
        mb.name, [member](const R& r) { return to_python(r.*member); }, member_doc(mb).c_str());
  });
  if constexpr (std::is_base_of_v<Outcome, R>) c.def_property_readonly("ok", &R::ok, "status == 'success'");
  c.def("__repr__", [name = std::string(name)](const R& r) {
    std::string out;
    for_each_member<R>([&](const auto& mb) {
      using T = typename std::decay_t<decltype(mb)>::type;
      if constexpr (result_detail::is_scalar_member<T>)
        out += (out.empty() ? "" : ", ") + std::string(mb.name) + "=" + std::string(py::repr(to_python(r.*(mb.member))));
    });
    return name + "(" + out + ")";
  });
  c.def("__eq__", [](const R& a, const py::object& b) -> py::object {
    if (!py::isinstance<R>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
    return py::bool_(states_equal(members_state(a), members_state(b.cast<const R&>())));
  });
  c.attr("__hash__") = py::none();
  c.def_static("members", &member_rows<R>, "The description of the members: one dict each (name, unit, help)");
  if (pickle)
    c.def(py::pickle(
      [name = std::string(name)](const R& r) { return py::make_tuple(name, version(), members_state(r)); },
      [name = std::string(name)](const py::tuple& t) {
        if (t.size() != 3 || t[0].cast<std::string>() != name || t[1].cast<std::string>() != version())
          throw std::runtime_error("cannot unpickle " + name + ": the state was written by another hyperarm version or is not a " +
                                   name);
        R out{};
        restore_members(t[2].cast<py::tuple>(), out);
        return out;
      }));
  return c;
}

// One numpy column per described member of the records in R's member `rows` (a time series'
// t, q0, ... as attributes of R).
template <class R, class Rec, class... Extra>
void add_columns(py::class_<R, Extra...>& c, std::vector<Rec> R::*rows) {
  for_each_member<Rec>([&](const auto& mb) {
    auto member = mb.member;
    c.def_property_readonly(
        mb.name,
        [rows, member](const R& r) {
          const auto& v = r.*rows;
          py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
          auto o = out.template mutable_unchecked<1>();
          for (std::size_t i = 0; i < v.size(); ++i) o(static_cast<py::ssize_t>(i)) = static_cast<double>(v[i].*member);
          return out;
        },
        ("column: " + member_doc(mb)).c_str());
  });
}

}  // namespace hyperarm::python
