// A Python class for a struct with a field table (hyperarm/fields.hpp), all of it from the table
// and the struct's parts: the keyword constructor with the rows' defaults, a typed property per
// row (its docstring the row's help, unit and rule; a value outside the rule is refused as it is
// set, naming the attribute), a property per part (the nested struct by reference), repr,
// equality, pickling by the rows and parts, validate() and the table itself (S.fields()).
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/status.hpp"
#include "hyperarm/version.hpp"

namespace hyperarm::python {

namespace py = pybind11;

// A Python value as the row's type (a TypeError-like ValueError naming the keyword otherwise).
template <class O>
FieldValue field_value(const Field<O>& f, const py::handle& v) {
  try {
    switch (f.type) {
      case FieldType::integer:
        if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) throw py::cast_error();
        return static_cast<double>(v.cast<long long>());
      case FieldType::number:
        if (py::isinstance<py::bool_>(v)) throw py::cast_error();
        return v.cast<double>();
      case FieldType::flag: return v.cast<bool>();
      case FieldType::choice:
      case FieldType::text: return std::string(py::str(v));
      case FieldType::list: return v.cast<std::vector<double>>();
      case FieldType::choices: {  // a list of names, or the names comma-separated
        if (py::isinstance<py::str>(v)) return std::string(py::str(v));
        std::string t;
        for (const auto& x : v) t += (t.empty() ? "" : ",") + std::string(py::str(x));
        return t;
      }
    }
  } catch (const py::cast_error&) {
  }
  throw std::invalid_argument(f.name + " has the wrong type (" +
                              std::string(py::str(py::type::of(v).attr("__name__"))) + ")");
}

// The row's value as a Python object (None when absent; a list of names for choices).
template <class O>
py::object field_object(const Field<O>& f, const O& o) {
  const auto v = f.get(o);
  if (!v) return py::none();
  if (const auto* d = std::get_if<double>(&*v))
    return f.type == FieldType::integer ? py::object(py::int_(static_cast<long long>(*d))) : py::object(py::float_(*d));
  if (const auto* b = std::get_if<bool>(&*v)) return py::bool_(*b);
  if (const auto* t = std::get_if<std::string>(&*v)) {
    if (f.type != FieldType::choices) return py::str(*t);
    py::list names;
    std::string item;
    for (std::istringstream in(*t); std::getline(in, item, ',');) names.append(item);
    return names;
  }
  return py::cast(std::get<std::vector<double>>(*v));
}

// The value as Python writes it (16, 0.001, True, 'marching', [..], None).
template <class O>
std::string show_field(const Field<O>& f, const O& o) {
  return std::string(py::repr(field_object(f, o)));
}

// Sets the row from a Python value and checks the row's own rule, naming `name`.
template <class O>
void set_field(const Field<O>& f, O& o, const py::handle& v, const std::string& name) {
  if (v.is_none() && f.optional) {
    f.clear(o);
    return;
  }
  O trial = o;
  f.set(trial, field_value(f, v));
  check_field(trial, f, name);
  o = std::move(trial);
}

// A row's docstring: its help, unit and rule (or choices).
template <class O>
std::string row_doc(const Field<O>& f) {
  std::string d = f.help;
  if (!f.unit.empty()) d += " [" + f.unit + "]";
  if (f.type == FieldType::number || f.type == FieldType::integer) d += "; " + f.rule.describe();
  if (!f.choices.empty()) {
    std::string c;
    for (const auto& n : f.choices) c += (c.empty() ? "" : " | ") + n;
    d += "; " + c;
  }
  return d;
}

// The rows of a field table as dicts (name, member, type, rule, choices, unit, help, library_only,
// tunable, default).
template <class S>
py::list table_rows() {
  py::list out;
  const S defaults{};
  for (const auto& f : S::fields()) {
    py::dict d;
    d["name"] = f.name;
    d["member"] = f.member;
    d["type"] = to_string(f.type);
    d["rule"] = f.rule.describe();
    d["choices"] = f.choices;
    d["unit"] = f.unit;
    d["help"] = f.help;
    d["library_only"] = f.library_only;
    d["tunable"] = f.tunable;
    d["default"] = field_object(f, defaults);
    out.append(d);
  }
  return out;
}

// Every row of `s` as a keyword argument {name: value} (a call's options from a struct).
template <class S>
py::dict keywords_of(const S& s) {
  py::dict d;
  for (const auto& f : S::fields()) d[py::str(f.name)] = field_object(f, s);
  return d;
}

// The names of S's rows and parts, in the table's order, parts last.
template <class S>
std::vector<std::string> described_names() {
  std::vector<std::string> names;
  for (const auto& f : S::fields()) names.push_back(f.name);
  for_each_part<S>([&](const auto& p) { names.emplace_back(p.name); });
  return names;
}

// The state of an S for pickling: {name: value} of the rows and the parts.
template <class S>
py::dict described_state(const S& s) {
  py::dict d;
  for (const auto& f : S::fields()) d[py::str(f.name)] = field_object(f, s);
  for_each_part<S>([&](const auto& p) { d[py::str(p.name)] = py::cast(s.*(p.member)); });
  return d;
}

// The constructor's first docstring line, "__init__(name=default, ..., part=...)" (the stubs read it).
template <class S>
std::string init_signature() {
  const S defaults{};
  std::string s;
  for (const auto& f : S::fields()) s += (s.empty() ? "" : ", ") + f.name + "=" + show_field(f, defaults);
  for_each_part<S>([&](const auto& p) { s += (s.empty() ? "" : ", ") + std::string(p.name) + "=..."; });
  return "__init__(" + s + ")\n\nEvery field by keyword (its rule checked), then the struct's own rules.";
}

// S from keywords: each an attribute of S's class (a row, a part or an attribute of its own).
template <class S>
S from_keywords(const py::kwargs& kw) {
  S s{};
  py::object self = py::cast(&s, py::return_value_policy::reference);
  const py::object type = py::type::of(self);
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k);
    if (!py::hasattr(type, key.c_str())) {
      std::string known;
      for (const auto& n : described_names<S>()) known += (known.empty() ? "" : ", ") + n;
      throw py::type_error(std::string(S::type_name) + "() got an unknown keyword '" + key + "' (" + known + ")");
    }
    py::setattr(self, k, v);
  }
  if constexpr (requires(const S& x) { x.validate(std::string()); }) s.validate("");
  return s;
}

// A property per row and per part (an optional part by value, the others by reference).
template <class S>
void add_properties(py::class_<S>& c) {
  for (const auto& f : S::fields()) {
    const Field<S>* row = &f;
    c.def_property(
        f.name.c_str(), [row](const S& s) { return field_object(*row, s); },
        [row](S& s, const py::object& v) { set_field(*row, s, v, row->name); }, row_doc(f).c_str());
  }
  for_each_part<S>([&](const auto& p) {
    using T = std::remove_reference_t<decltype(std::declval<S&>().*(p.member))>;
    auto member = p.member;
    if constexpr (detail::is_optional<T>::value) {
      c.def_property(
          p.name, [member](const S& s) -> py::object { return s.*member ? py::cast(*(s.*member)) : py::none(); },
          [member](S& s, const py::object& v) {
            if (v.is_none())
              (s.*member).reset();
            else
              s.*member = v.cast<typename T::value_type>();
          },
          p.help);
    } else {
      c.def_property(
          p.name, [member](S& s) -> T& { return s.*member; }, [member](S& s, const T& v) { s.*member = v; },
          py::return_value_policy::reference_internal, p.help);
    }
  });
}

// Pickling by the rows and parts, with the type's name and the version in front.
template <class S>
void add_pickling(py::class_<S>& c) {
  c.def(py::pickle([](const S& s) { return py::make_tuple(std::string(S::type_name), version(), described_state(s)); },
                   [](const py::tuple& t) {
                     if (t.size() != 3 || t[0].cast<std::string>() != S::type_name ||
                         t[1].cast<std::string>() != version())
                       throw std::runtime_error(std::string("cannot unpickle ") + S::type_name +
                                                ": the state was written by another hyperarm version or is not a " +
                                                S::type_name);
                     S out{};
                     py::object self = py::cast(&out, py::return_value_policy::reference);
                     for (const auto& [k, v] : t[2].cast<py::dict>()) py::setattr(self, k, v);
                     return out;
                   }));
}

// Python's class for S: see the file's comment. `pickle`: only for a struct every member of which
// is a row or a part (a state without the others would be silently incomplete).
template <class S>
py::class_<S> bind_struct(py::module_& m, const char* name, const char* doc, bool pickle = true) {
  py::class_<S> c(m, name, doc);
  c.def(py::init(&from_keywords<S>), init_signature<S>().c_str());
  add_properties(c);
  c.def("__repr__", [name = std::string(name)](const py::object& self) {
    std::string out;
    for (const auto& n : described_names<S>())
      out += (out.empty() ? "" : ", ") + n + "=" + std::string(py::repr(self.attr(n.c_str())));
    return name + "(" + out + ")";
  });
  c.def("__eq__", [](const S& a, const py::object& b) -> py::object {
    if (!py::isinstance<S>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
    return py::bool_(described_state(a).equal(described_state(b.cast<const S&>())));
  });
  c.attr("__hash__") = py::none();  // mutable, compared by value
  if constexpr (requires(const S& x) { x.validate(std::string()); })
    c.def("validate", &S::validate, py::arg("prefix") = "",
          "Throws ValueError naming the first field (under prefix) that breaks its rule");
  c.def_static("fields", &table_rows<S>,
               "The field table: one dict per field (name, type, rule, unit, help, default, ...)");
  if (pickle) add_pickling(c);
  return c;
}

}  // namespace hyperarm::python
