// hyperarm._core — the Python bindings of the library, one to one with the C++ names.
//
// Conventions (python/README.md): enums are their to_string names ('dirichlet', 'marching');
// options are keyword arguments of the call, their defaults the C++ ones (read from the option
// structs, never repeated here); `lambda` is spelled `lam`; results are callable where the C++
// ones are; status and message as in C++; std::invalid_argument (bad input, naming the field)
// is ValueError. Long solves release the GIL; a Python callable re-acquires it for each call.
#include <pybind11/complex.h>
#include <pybind11/eval.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <deque>
#include <memory>
#include <type_traits>
#include <sstream>
#include <string>
#include <vector>

#include "hyperarm/config/scenario.hpp"
#include "hyperarm_docs.hpp"  // generated from the headers (python/header_docs.py)
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fredholm.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/tuning.hpp"

namespace py = pybind11;
using namespace hyperarm;

namespace {

// ---- Python callables inside C++ solves ----
// The py::function lives in a shared_ptr whose deleter takes the GIL: the std::function copies
// that the solvers make (with the GIL released) never touch a Python reference count.
std::shared_ptr<py::function> hold(py::function f) {
  return {new py::function(std::move(f)), [](py::function* p) {
            py::gil_scoped_acquire gil;
            delete p;
          }};
}

// A Python callable of one or two floats as a C++ function; a result that is not a real number
// is a ValueError naming `what`.
std::function<double(double)> callable1(py::function f, std::string what) {
  auto h = hold(std::move(f));
  return [h, what](double x) {
    py::gil_scoped_acquire gil;
    py::object r = (*h)(x);
    try {
      return r.cast<double>();
    } catch (const py::cast_error&) {
      throw std::invalid_argument(what + " must return a real number, got " +
                                  std::string(py::str(py::type::of(r).attr("__name__"))));
    }
  };
}
std::function<double(double, double)> callable2(py::function f, std::string what) {
  auto h = hold(std::move(f));
  return [h, what](double x, double y) {
    py::gil_scoped_acquire gil;
    py::object r = (*h)(x, y);
    try {
      return r.cast<double>();
    } catch (const py::cast_error&) {
      throw std::invalid_argument(what + " must return a real number, got " +
                                  std::string(py::str(py::type::of(r).attr("__name__"))));
    }
  };
}

// A numpy-vectorised callable (arrays in, an array of the same length out) as batch evaluators:
// one Python call per set of points; the pointwise form calls it on arrays of length 1.
std::vector<double> batch_result(const py::object& r, std::size_t n, const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
  if (!a) throw std::invalid_argument(what + " (vectorized) must return an array of real numbers");
  if (a.ndim() == 0 || (a.size() == 1 && n != 1)) return std::vector<double>(n, *a.data());  // a constant
  if (static_cast<std::size_t>(a.size()) != n)
    throw std::invalid_argument(what + " (vectorized) returned " + std::to_string(a.size()) + " values for " +
                                std::to_string(n) + " points");
  return {a.data(), a.data() + n};
}
Field2::Batch batch2(std::shared_ptr<py::function> h, std::string what) {
  return [h, what](const double* x, const double* y, double* out, std::size_t n) {
    py::gil_scoped_acquire gil;
    py::array_t<double> X(static_cast<py::ssize_t>(n), x), Y(static_cast<py::ssize_t>(n), y);
    const auto v = batch_result((*h)(X, Y), n, what);
    std::copy(v.begin(), v.end(), out);
  };
}
Field2::Batch1 batch1(std::shared_ptr<py::function> h, std::string what) {
  return [h, what](const double* t, double* out, std::size_t n) {
    py::gil_scoped_acquire gil;
    py::array_t<double> T(static_cast<py::ssize_t>(n), t);
    const auto v = batch_result((*h)(T), n, what);
    std::copy(v.begin(), v.end(), out);
  };
}
Field2 vectorized2(py::function f, const std::string& what) {
  auto b = batch2(hold(std::move(f)), what);
  return Field2::function([b](double x, double y) { double o; b(&x, &y, &o, 1); return o; }, b);
}
Field2::Batch1 vectorized1_batch(py::function f, const std::string& what) { return batch1(hold(std::move(f)), what); }
std::function<double(double)> pointwise(const Field2::Batch1& b) {
  return [b](double t) { double o; b(&t, &o, 1); return o; };
}

// ---- numpy arrays in ----
std::string shape_of(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// A 1-D array of real numbers (float or integer dtype), as doubles; anything else is a ValueError
// naming `what`, the shape and the dtype.
std::vector<double> real_vector(const py::handle& obj, const std::string& what) {
  py::array a = py::array::ensure(obj);
  if (!a) throw std::invalid_argument(what + " must be a 1-D array of real numbers");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw std::invalid_argument(what + " must be a 1-D array of real numbers, got dtype " +
                                std::string(py::str(a.dtype())));
  if (a.ndim() != 1)
    throw std::invalid_argument(what + " must be a 1-D array, got shape " + shape_of(a));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  return {d.data(), d.data() + d.size()};
}

// Field2.of_x / of_y from a callable (pointwise, or vectorized over arrays) or from samples.
Field2 one_variable_field(Field2::Kind kind, const py::object& f, double lo, double hi, bool vectorized) {
  const std::string what = "Field2." + to_string(kind);
  Field2::Fn1 fn;
  Field2::Batch1 batch;
  if (py::isinstance<py::function>(f) && vectorized) {
    batch = vectorized1_batch(f.cast<py::function>(), what);
    fn = pointwise(batch);
  } else if (py::isinstance<py::function>(f)) {
    fn = callable1(f.cast<py::function>(), what);
  } else {
    fn = UniformSamples(real_vector(f, what + " samples"), lo, hi);
  }
  return kind == Field2::Kind::of_x ? Field2::of_x(std::move(fn), std::move(batch))
                                    : Field2::of_y(std::move(fn), std::move(batch));
}

template <class T>
py::array_t<double> as_array(const std::vector<T>& v, double T::*field) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  auto m = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) m(i) = v[i].*field;
  return out;
}
py::array_t<double> as_array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}
py::array_t<std::complex<double>> as_array(const std::vector<std::complex<double>>& v) {
  return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(v.size()), v.data());
}
py::array_t<double> as_array(const Eigen::VectorXd& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// ---- enums as their names ----
template <class C, class E>
void enum_field(py::class_<C>& c, const char* name, E C::*field, const char* field_name) {
  c.def_property(
      name, [field](const C& self) { return to_string(self.*field); },
      [field, field_name](C& self, const std::string& v) { self.*field = parse_enum<E>(v, field_name); });
}

// A repr of the listed attributes: Name(a=1.0, b='x').
template <class C>
void add_repr(py::class_<C>& c, const std::string& name, std::vector<std::string> fields) {
  c.def("__repr__", [name, fields](const py::object& self) {
    std::string s = name + "(";
    for (std::size_t i = 0; i < fields.size(); ++i)
      s += (i ? ", " : "") + fields[i] + "=" + std::string(py::repr(self.attr(fields[i].c_str())));
    return s + ")";
  });
}

// A docstring: the binding's own summary (how to call it from Python), then the comment of the C++
// declaration `name` in the public headers. Kept alive for the module's lifetime.
const char* D(const std::string& name, const std::string& summary = "") {
  static std::deque<std::string> store;
  std::string doc = summary;
  const std::string header = hyperarm_docs::lookup(name);
  if (!header.empty()) doc += (doc.empty() ? "" : "\n\n") + header + "\n\n(C++: hyperarm::" + name + ")";
  store.push_back(doc);
  return store.back().c_str();
}

// m.def with the docstring D(name, the binding's own summary, if any).
template <class T>
constexpr bool is_text = std::is_convertible_v<std::decay_t<T>, const char*> && !std::is_same_v<std::decay_t<T>, std::nullptr_t>;
template <class F, class... Extra>
void def(py::module_& m, const char* name, F&& f, Extra&&... extra) {
  std::string summary;
  ([&] { if constexpr (is_text<Extra>) summary += extra; }(), ...);
  m.def(name, std::forward<F>(f), std::forward<Extra>(extra)..., D(name, summary));
}

Field2 field2_from(const py::object& v, const std::string& what) {
  if (py::isinstance<Field2>(v)) return v.cast<Field2>();
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return Field2::constant(v.cast<double>());
  if (py::isinstance<py::function>(v)) return Field2::function(callable2(v.cast<py::function>(), what));
  throw std::invalid_argument(what + " must be a number, a Field2 or a callable f(x, y)");
}
Field1 field1_from(const py::object& v, const std::string& what) {
  if (py::isinstance<Field1>(v)) return v.cast<Field1>();
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return Field1::constant(v.cast<double>());
  if (py::isinstance<py::function>(v)) return Field1::function(callable1(v.cast<py::function>(), what));
  throw std::invalid_argument(what + " must be a number, a Field1 or a callable f(x)");
}
std::function<double(double)> profile_from(const py::object& v, const std::string& what) {
  if (v.is_none()) return {};
  if (py::isinstance<py::function>(v)) return callable1(v.cast<py::function>(), what);
  throw std::invalid_argument(what + " must be a callable f(s) or None");
}

// Vectorised evaluation of f(x) or f(x, y) over numpy arrays (or scalars).
py::object map1(const std::function<double(double)>& f, const py::object& x) {
  if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) return py::float_(f(x.cast<double>()));
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!a) throw std::invalid_argument("the argument must be a number or an array of numbers");
  py::array_t<double> out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  const double* in = a.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < a.size(); ++i) o[i] = f(in[i]);
  }
  return out;
}
py::object map2(const std::function<double(double, double)>& f, const py::object& x, const py::object& y) {
  const bool scalars = (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) &&
                       (py::isinstance<py::float_>(y) || py::isinstance<py::int_>(y));
  if (scalars) return py::float_(f(x.cast<double>(), y.cast<double>()));
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  auto b = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(y);
  if (!a || !b) throw std::invalid_argument("x and y must be numbers or arrays of numbers");
  py::module_ np = py::module_::import("numpy");
  py::tuple ab = np.attr("broadcast_arrays")(a, b);
  auto A = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(np.attr("ascontiguousarray")(ab[0]));
  auto B = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(np.attr("ascontiguousarray")(ab[1]));
  py::array_t<double> out(std::vector<py::ssize_t>(A.shape(), A.shape() + A.ndim()));
  const double *pa = A.data(), *pb = B.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < A.size(); ++i) o[i] = f(pa[i], pb[i]);
  }
  return out;
}

// Keyword options onto an options struct: every keyword must name a field (ValueError otherwise).
// Each option also shows its value, so that the docstrings list the C++ defaults (read from a
// default-constructed struct, never written here).
template <class O>
struct Option {
  std::string name;
  std::function<void(O&, const py::handle&)> set;
  std::function<std::string(const O&)> show;
};
template <class O>
using Options = std::vector<Option<O>>;
template <class O>
O options_from(const py::kwargs& kw, const Options<O>& fields, O o, const std::string& call) {
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k);
    bool found = false;
    for (const auto& f : fields)
      if (f.name == key) {
        f.set(o, v);
        found = true;
      }
    if (!found) {
      std::string known;
      for (const auto& f : fields) known += (known.empty() ? "" : ", ") + f.name;
      throw std::invalid_argument(call + ": unknown option '" + key + "' (options: " + known + ")");
    }
  }
  return o;
}
// "name=default, ..." of the options (prefix before each name), from a default-constructed O.
template <class O>
std::string defaults_of(const Options<O>& fields, const std::string& prefix = "", const O& o = O{}) {
  std::string s;
  for (const auto& f : fields) s += (s.empty() ? "" : ", ") + prefix + f.name + "=" + f.show(o);
  return s;
}
// A Python value as the row's type (a TypeError-like ValueError naming the keyword otherwise).
template <class O>
FieldValue field_value(const Field<O>& f, const py::handle& v) {
  try {
    switch (f.type) {
      case FieldType::integer:
        if (!py::isinstance<py::int_>(v)) throw py::cast_error();
        return static_cast<double>(v.cast<long long>());
      case FieldType::number: return v.cast<double>();
      case FieldType::flag: return v.cast<bool>();
      case FieldType::choice:
      case FieldType::text: return std::string(py::str(v));
      case FieldType::list: return v.cast<std::vector<double>>();
    }
  } catch (const py::cast_error&) {
  }
  throw std::invalid_argument(f.name + " has the wrong type (" +
                              std::string(py::str(py::type::of(v).attr("__name__"))) + ")");
}
// The value as Python writes it (16, 0.001, True, 'marching', [..], None).
template <class O>
std::string show_field(const Field<O>& f, const O& o) {
  const auto v = f.get(o);
  if (!v) return "None";
  if (const auto* d = std::get_if<double>(&*v))
    return f.type == FieldType::integer ? std::to_string(static_cast<long long>(*d))
                                        : std::string(py::repr(py::float_(*d)));
  if (const auto* b = std::get_if<bool>(&*v)) return *b ? "True" : "False";
  if (const auto* t = std::get_if<std::string>(&*v)) return "'" + *t + "'";
  return std::string(py::repr(py::cast(std::get<std::vector<double>>(*v))));
}
// The keyword options of a struct: every row of its field table (fields.hpp), but `skip`.
template <class O>
Options<O> table_options(const std::vector<std::string>& skip = {}) {
  Options<O> out;
  for (const auto& f : O::fields()) {
    if (std::find(skip.begin(), skip.end(), f.name) != skip.end()) continue;
    out.push_back({f.name, [&f](O& o, const py::handle& v) { f.set(o, field_value(f, v)); },
                   [&f](const O& o) { return show_field(f, o); }});
  }
  return out;
}

Options<GoursatOptions> goursat_option_fields() { return table_options<GoursatOptions>(); }
Options<FredholmOptions> fredholm_option_fields() { return table_options<FredholmOptions>(); }
Options<SimulationOptions> simulation_option_fields() { return table_options<SimulationOptions>(); }
Options<ModalOptions> modal_option_fields() { return table_options<ModalOptions>(); }
Options<OptimizerOptions> optimizer_option_fields() { return table_options<OptimizerOptions>(); }

// parameters: a list of names in Python (the table's row is the configuration's text "a,b,c,d").
Options<RobustnessOptions> robustness_option_fields() {
  using O = RobustnessOptions;
  auto fields = table_options<O>({"parameters"});
  fields.push_back({"parameters",
                    [](O& o, const py::handle& v) {
                      o.parameters.clear();
                      for (const auto& p : v) o.parameters.push_back(parse_enum<Uncertain>(py::str(p), "parameters"));
                    },
                    [](const O& o) {
                      std::string s;
                      for (Uncertain u : o.parameters) s += (s.empty() ? "'" : ", '") + to_string(u) + "'";
                      return "[" + s + "]";
                    }});
  return fields;
}

// ObserverDesignOptions: variant, closed_form_kernels, gains_tolerance, the kernel options
// prefixed kernel_ (kernel_method, kernel_grid, ...) and the Fredholm ones (rule, nodes, ...).
ObserverDesignOptions design_options_from(const py::kwargs& kw, ObserverDesignOptions o = {}) {
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k);
    if (key == "variant") {
      o.variant = parse_enum<ObserverVariant>(py::str(v), "variant");
    } else if (key == "closed_form_kernels") {
      o.closed_form_kernels = v.cast<bool>();
    } else if (key == "gains_tolerance") {
      o.gains_tolerance = v.cast<double>();
    } else if (key.rfind("kernel_", 0) == 0) {
      py::kwargs one;
      one[py::str(key.substr(7))] = v;
      o.kernel = options_from(one, goursat_option_fields(), o.kernel, "design_observer");
    } else {
      py::kwargs one;
      one[py::str(key)] = v;
      o.fredholm = options_from(one, fredholm_option_fields(), o.fredholm, "design_observer");
    }
  }
  return o;
}

// The rows of a field table as dicts (name, member, type, rule, unit, help, library_only,
// default): what the keywords of the calls that take the struct accept.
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
    d["default"] = py::eval(show_field(f, defaults));
    out.append(d);
  }
  return out;
}
py::dict field_tables() {
  py::dict t;
  t["GoursatOptions"] = table_rows<GoursatOptions>();
  t["FredholmOptions"] = table_rows<FredholmOptions>();
  t["ObserverDesignOptions"] = table_rows<ObserverDesignOptions>();
  t["SimulationOptions"] = table_rows<SimulationOptions>();
  t["ModalOptions"] = table_rows<ModalOptions>();
  t["OptimizerOptions"] = table_rows<OptimizerOptions>();
  t["RobustnessOptions"] = table_rows<RobustnessOptions>();
  t["PlantCoefficients"] = table_rows<PlantCoefficients>();
  t["PhysicalParameters"] = table_rows<PhysicalParameters>();
  t["ObserverTarget"] = table_rows<ObserverTarget>();
  t["ControllerSpec"] = table_rows<ControllerSpec>();
  t["SensorSpec"] = table_rows<SensorSpec>();
  t["SegmentSpec"] = table_rows<SegmentSpec>();
  t["SpectrumOptions"] = table_rows<SpectrumOptions>();
  t["TuningSpec"] = table_rows<TuningSpec>();
  return t;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "hyperarm: boundary observers and boundary control of continuum arm segments by backstepping";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  // ---------------------------------------------------------------- fields and Goursat problems
  py::class_<UniformSamples>(m, "UniformSamples", D("UniformSamples", "Samples on the uniform grid lo + i (hi - lo)/(n - 1), read back by local cubic "
                             "Lagrange interpolation (fourth order; n >= 4)."))
      .def(py::init([](const py::object& values, double lo, double hi) {
             return UniformSamples(real_vector(values, "samples"), lo, hi);
           }),
           py::arg("values"), py::arg("lo"), py::arg("hi"))
      .def("__call__", [](const UniformSamples& s, const py::object& t) { return map1(s, t); }, py::arg("t"))
      .def_property_readonly("values", [](const UniformSamples& s) { return as_array(s.values()); })
      .def_property_readonly("lo", &UniformSamples::lo)
      .def_property_readonly("hi", &UniformSamples::hi)
      .def("__repr__", [](const UniformSamples& s) {
        return "UniformSamples(n=" + std::to_string(s.values().size()) + ", lo=" + py::repr(py::float_(s.lo())).cast<std::string>() +
               ", hi=" + py::repr(py::float_(s.hi())).cast<std::string>() + ")";
      });

  py::class_<Field2>(m, "Field2", D("Field2", "A coefficient on the triangle: constant, f(x, y), or a function of x or y alone."))
      .def(py::init<>())
      .def_static("constant", &Field2::constant, py::arg("value"))
      .def_static("function", [](py::function f, bool vectorized) {
                    if (vectorized) return vectorized2(std::move(f), "Field2.function");
                    return Field2::function(callable2(std::move(f), "Field2.function"));
                  },
                  py::arg("fn"), py::arg("vectorized") = false,
                  "f(x, y): a callable of two floats, or (vectorized=True) of two arrays returning an array, "
                  "called once per set of points")
      .def_static(
          "of_x",
          [](const py::object& f, double lo, double hi, bool vectorized) {
            return one_variable_field(Field2::Kind::of_x, f, lo, hi, vectorized);
          },
          py::arg("fn_or_samples"), py::arg("lo") = 0.0, py::arg("hi") = 1.0, py::arg("vectorized") = false,
          "(x, y) -> fn(x): a callable of one float (of an array with vectorized=True), or samples on the "
          "uniform grid of [lo, hi]")
      .def_static(
          "of_y",
          [](const py::object& f, double lo, double hi, bool vectorized) {
            return one_variable_field(Field2::Kind::of_y, f, lo, hi, vectorized);
          },
          py::arg("fn_or_samples"), py::arg("lo") = 0.0, py::arg("hi") = 1.0, py::arg("vectorized") = false,
          "(x, y) -> fn(y): a callable of one float (of an array with vectorized=True), or samples on the "
          "uniform grid of [lo, hi]")
      .def_property_readonly("kind", [](const Field2& f) { return to_string(f.kind()); })
      .def("__call__", [](const Field2& f, const py::object& x, const py::object& y) { return map2(f, x, y); },
           py::arg("x"), py::arg("y"))
      .def("__repr__", [](const Field2& f) {
        return f.is_constant() ? "Field2.constant(" + py::repr(py::float_(f.constant_value())).cast<std::string>() + ")"
                               : "Field2(" + to_string(f.kind()) + ")";
      });

  py::class_<Field1>(m, "Field1", D("Field1", "Data on a line: alpha + beta x, f(x), or samples."))
      .def(py::init<>())
      .def_static("affine", &Field1::affine, py::arg("alpha"), py::arg("beta"))
      .def_static("constant", &Field1::constant, py::arg("alpha"))
      .def_static("function", [](py::function f, bool vectorized) {
                    if (vectorized) {
                      auto b = vectorized1_batch(std::move(f), "Field1.function");
                      return Field1::function(pointwise(b), b);
                    }
                    return Field1::function(callable1(std::move(f), "Field1.function"));
                  },
                  py::arg("fn"), py::arg("vectorized") = false,
                  "f(x): a callable of one float, or (vectorized=True) of an array returning an array")
      .def_static(
          "samples",
          [](const py::object& v, double lo, double hi) {
            return Field1::samples(UniformSamples(real_vector(v, "Field1.samples"), lo, hi));
          },
          py::arg("values"), py::arg("lo") = 0.0, py::arg("hi") = 1.0)
      .def_property_readonly("is_affine", &Field1::is_affine)
      .def_property_readonly("alpha", &Field1::alpha)
      .def_property_readonly("beta", &Field1::beta)
      .def("__call__", [](const Field1& f, const py::object& x) { return map1(f, x); }, py::arg("x"))
      .def("__repr__", [](const Field1& f) {
        return f.is_affine() ? "Field1.affine(" + py::repr(py::float_(f.alpha())).cast<std::string>() + ", " +
                                   py::repr(py::float_(f.beta())).cast<std::string>() + ")"
                             : std::string("Field1(function)");
      });

  py::class_<GoursatProblem> gp(m, "GoursatProblem", D("GoursatProblem", "K_xx - K_yy = lam(x,y) K + f(x,y) on 0 <= y <= x <= L, K(x,x) = h(x), "
                                "K_y(x,0) = g(x) (neumann) or K(x,0) = g(x) (dirichlet)"));
  gp.def(py::init([](double L, const std::string& edge, const py::object& lam, const py::object& f,
                     const py::object& h, const py::object& g) {
           GoursatProblem p;
           p.L = L;
           p.edge = parse_enum<EdgeCondition>(edge, "edge");
           p.lambda = field2_from(lam, "lam");
           p.f = field2_from(f, "f");
           p.h = field1_from(h, "h");
           p.g = field1_from(g, "g");
           p.validate("GoursatProblem");
           return p;
         }),
         py::arg("L") = GoursatProblem{}.L, py::arg("edge") = to_string(GoursatProblem{}.edge),
         py::arg("lam") = 0.0, py::arg("f") = 0.0, py::arg("h") = 0.0, py::arg("g") = 0.0)
      .def_readwrite("L", &GoursatProblem::L)
      .def_readwrite("lam", &GoursatProblem::lambda)
      .def_readwrite("f", &GoursatProblem::f)
      .def_readwrite("h", &GoursatProblem::h)
      .def_readwrite("g", &GoursatProblem::g);
  enum_field(gp, "edge", &GoursatProblem::edge, "edge");
  add_repr(gp, "GoursatProblem", {"L", "edge", "lam", "f", "h", "g"});
  def(m, "has_closed_form", &has_closed_form, py::arg("problem"));

  py::class_<GoursatSummary> gs(m, "GoursatSummary", D("GoursatSummary"));
  gs.def_property_readonly("status", [](const GoursatSummary& s) { return to_string(s.status); })
      .def_readonly("message", &GoursatSummary::message)
      .def_property_readonly("method", [](const GoursatSummary& s) { return to_string(s.method); })
      .def_readonly("grid", &GoursatSummary::grid)
      .def_readonly("nodes", &GoursatSummary::nodes)
      .def_readonly("error_estimate", &GoursatSummary::error_estimate)
      .def_readonly("residual", &GoursatSummary::residual)
      .def_readonly("iterations", &GoursatSummary::iterations)
      .def_readonly("wall_time_s", &GoursatSummary::wall_time_s)
      .def_readonly("setup_time_s", &GoursatSummary::setup_time_s);
  add_repr(gs, "GoursatSummary", {"status", "method", "grid", "nodes", "error_estimate", "wall_time_s"});

  py::class_<GoursatSolution>(m, "GoursatSolution", D("GoursatSolution", "The computed kernel: sol(x, y), sol.evaluate(x, y), sol.grid()"))
      .def_property_readonly("ok", &GoursatSolution::ok)
      .def_property_readonly("status", [](const GoursatSolution& s) { return to_string(s.summary().status); })
      .def_property_readonly("message", [](const GoursatSolution& s) { return s.summary().message; })
      .def_property_readonly("summary", &GoursatSolution::summary)
      .def_property_readonly("L", &GoursatSolution::L)
      .def(
          "__call__",
          [](const GoursatSolution& s, const py::object& x, const py::object& y) {
            if (!s.ok()) throw std::invalid_argument("the solve failed (" + to_string(s.summary().status) + "): " + s.summary().message);
            return map2([&s](double a, double b) { return s(a, b); }, x, y);
          },
          py::arg("x"), py::arg("y"), "K at (x, y) in the triangle (numbers or arrays)")
      .def(
          "evaluate",
          [](const GoursatSolution& s, double x, double y) {
            const KernelValue v = s.evaluate(x, y);
            return py::make_tuple(v.K, v.Kx, v.Ky);
          },
          py::arg("x"), py::arg("y"), "(K, K_x, K_y) at (x, y)")
      .def(
          "grid",
          [](const GoursatSolution& s) {
            const auto g = s.grid();
            return py::make_tuple(as_array(g, &GridPoint::x), as_array(g, &GridPoint::y), as_array(g, &GridPoint::K));
          },
          "(x, y, K): the nodes the method computed and its values there")
      .def("__repr__", [](const GoursatSolution& s) {
        return "GoursatSolution(" + std::string(py::repr(py::cast(s.summary()))) + ")";
      });

  def(m, 
      "solve_goursat",
      [](const GoursatProblem& p, const py::kwargs& kw) {
        const GoursatOptions o = options_from(kw, goursat_option_fields(), GoursatOptions{}, "solve_goursat");
        py::gil_scoped_release release;
        return solve_goursat(p, o);
      },
      py::arg("problem"),
      ("solve_goursat(problem, " + defaults_of(goursat_option_fields()) + ")\nOptions: GoursatOptions (goursat.hpp).")
          .c_str());
  def(m, "bessel_series", &bessel_series, py::arg("m"), py::arg("w"));
  def(m, "closed_form", [](const GoursatProblem& p, double x, double y) {
    const KernelValue v = closed_form(p, x, y);
    return py::make_tuple(v.K, v.Kx, v.Ky);
  }, py::arg("problem"), py::arg("x"), py::arg("y"), "(K, K_x, K_y) of a problem with a closed form");

  // ---------------------------------------------------------------- plant, targets, kernels
  py::class_<PlantCoefficients> pc(m, "PlantCoefficients", D("PlantCoefficients", "q_tt = a q_ss + b q_t + c q on (0, l), q_s(t, l) = d tau"));
  pc.def(py::init([](double a, double b, double c, double d, double l) {
           PlantCoefficients p{.a = a, .b = b, .c = c, .d = d, .l = l};
           p.validate();
           return p;
         }),
         py::arg("a") = PlantCoefficients{}.a, py::arg("b") = PlantCoefficients{}.b, py::arg("c") = PlantCoefficients{}.c,
         py::arg("d") = PlantCoefficients{}.d, py::arg("l") = PlantCoefficients{}.l)
      .def_readwrite("a", &PlantCoefficients::a)
      .def_readwrite("b", &PlantCoefficients::b)
      .def_readwrite("c", &PlantCoefficients::c)
      .def_readwrite("d", &PlantCoefficients::d)
      .def_readwrite("l", &PlantCoefficients::l)
      .def("validate", &PlantCoefficients::validate, py::arg("prefix") = "plant")
      .def_static("from_physical", [](double EI, double I_rho, double b1, double c1, double l) {
        return PlantCoefficients::from_physical({.EI = EI, .I_rho = I_rho, .b1 = b1, .c1 = c1, .l = l});
      }, py::arg("EI") = PhysicalParameters{}.EI, py::arg("I_rho") = PhysicalParameters{}.I_rho,
         py::arg("b1") = PhysicalParameters{}.b1, py::arg("c1") = PhysicalParameters{}.c1, py::arg("l") = PhysicalParameters{}.l);
  add_repr(pc, "PlantCoefficients", {"a", "b", "c", "d", "l"});

  py::class_<ObserverTarget> ot(m, "ObserverTarget", D("ObserverTarget"));
  ot.def(py::init([](double cbar, double theta, double C0, double C1, double damping) {
           ObserverTarget t{.cbar = cbar, .theta = theta, .C0 = C0, .C1 = C1, .damping = damping};
           t.validate();
           return t;
         }),
         py::arg("cbar") = ObserverTarget{}.cbar, py::arg("theta") = ObserverTarget{}.theta,
         py::arg("C0") = ObserverTarget{}.C0, py::arg("C1") = ObserverTarget{}.C1,
         py::arg("damping") = ObserverTarget{}.damping)
      .def_readwrite("cbar", &ObserverTarget::cbar)
      .def_readwrite("theta", &ObserverTarget::theta)
      .def_readwrite("C0", &ObserverTarget::C0)
      .def_readwrite("C1", &ObserverTarget::C1)
      .def_readwrite("damping", &ObserverTarget::damping);
  add_repr(ot, "ObserverTarget", {"cbar", "theta", "C0", "C1", "damping"});

  py::class_<TriangleKernel>(m, "TriangleKernel", D("TriangleKernel", "A kernel on its triangle in the plant's (s, z): k(s, z), k.at(s, z)"))
      .def_property_readonly("ok", &TriangleKernel::ok)
      .def_property_readonly("kind", [](const TriangleKernel& k) { return to_string(k.kind()); })
      .def_property_readonly("l", &TriangleKernel::l)
      .def_property_readonly("problem", &TriangleKernel::problem)
      .def_property_readonly("solution", &TriangleKernel::solution)
      .def("contains", &TriangleKernel::contains, py::arg("s"), py::arg("z"))
      .def("__call__", [](const TriangleKernel& k, const py::object& s, const py::object& z) {
        return map2([&k](double a, double b) { return k(a, b); }, s, z);
      }, py::arg("s"), py::arg("z"))
      .def("at", [](const TriangleKernel& k, double s, double z) {
        const KernelDerivatives d = k.at(s, z);
        return py::make_tuple(d.k, d.ks, d.kz);
      }, py::arg("s"), py::arg("z"), "(k, k_s, k_z)")
      .def("exact", [](const TriangleKernel& k, double s, double z) {
        const KernelDerivatives d = k.exact(s, z);
        return py::make_tuple(d.k, d.ks, d.kz);
      }, py::arg("s"), py::arg("z"), "(k, k_s, k_z) of the closed form (ValueError when there is none)");

  def(m, "observer_k0_problem", [](const PlantCoefficients& p, const ObserverTarget& t, const py::object& c) {
    return observer_k0_problem(p, t, profile_from(c, "c"));
  }, py::arg("plant"), py::arg("target"), py::arg("c") = py::none());
  def(m, "observer_k1_problem", [](const PlantCoefficients& p, const ObserverTarget& t, const py::object& c) {
    return observer_k1_problem(p, t, profile_from(c, "c"));
  }, py::arg("plant"), py::arg("target"), py::arg("c") = py::none());
  def(m, "controller_kappa_problem", [](const PlantCoefficients& p, double cbar_c, const py::object& c) {
    return controller_kappa_problem(p, cbar_c, profile_from(c, "c"));
  }, py::arg("plant"), py::arg("cbar_c"), py::arg("c") = py::none());
  def(m, "solve_controller_kernel", [](const PlantCoefficients& p, double cbar_c, const py::object& c, const py::kwargs& kw) {
    const GoursatOptions o = options_from(kw, goursat_option_fields(), GoursatOptions{}, "solve_controller_kernel");
    auto profile = profile_from(c, "c");
    py::gil_scoped_release release;
    return solve_controller_kernel(p, cbar_c, o, profile);
  }, py::arg("plant"), py::arg("cbar_c"), py::arg("c") = py::none());

  // ---------------------------------------------------------------- Fredholm operator
  py::class_<FredholmSolution>(m, "FredholmSolution", D("FredholmSolution", "A gain g(s): callable, with its nodes and values"))
      .def_property_readonly("nodes", [](const FredholmSolution& g) { return as_array(g.nodes); })
      .def_property_readonly("values", [](const FredholmSolution& g) { return as_array(g.values); })
      .def_readonly("residual", &FredholmSolution::residual)
      .def("__call__", [](const FredholmSolution& g, const py::object& s) {
        return map1([&g](double x) { return g(x); }, s);
      }, py::arg("s"))
      .def("derivative", [](const FredholmSolution& g, const py::object& s) {
        return map1([&g](double x) { return g.derivative(x); }, s);
      }, py::arg("s"));

  py::class_<FredholmOperator, std::shared_ptr<FredholmOperator>>(m, "FredholmOperator", D("FredholmOperator", "I - K with K g(s) = int_0^s lower(s, z) g(z) dz + int_s^l upper(s, z) g(z) dz, factored once"))
      .def(py::init([](py::function lower, py::function upper, double l, const py::kwargs& kw) {
             const FredholmOptions o = options_from(kw, fredholm_option_fields(), FredholmOptions{}, "FredholmOperator");
             auto lo = callable2(std::move(lower), "lower"), up = callable2(std::move(upper), "upper");
             py::gil_scoped_release release;
             return std::make_shared<FredholmOperator>(lo, up, l, o);
           }),
           py::arg("lower"), py::arg("upper"), py::arg("l"))
      .def_property_readonly("ok", &FredholmOperator::ok)
      .def_property_readonly("status", [](const FredholmOperator& f) { return to_string(f.summary().status); })
      .def_property_readonly("message", [](const FredholmOperator& f) { return f.summary().message; })
      .def_property_readonly("condition_number", [](const FredholmOperator& f) { return f.summary().condition_number; })
      .def_property_readonly("nodes", [](const FredholmOperator& f) { return as_array(f.nodes()); })
      .def("solve", [](const FredholmOperator& op, const py::object& f) {
        if (py::isinstance<py::function>(f)) {
          auto fn = callable1(f.cast<py::function>(), "f");
          py::gil_scoped_release release;
          return op.solve(fn);
        }
        const auto v = real_vector(f, "f (values at the nodes)");
        if (v.size() != op.nodes().size())
          throw std::invalid_argument("f (values at the nodes) must have " + std::to_string(op.nodes().size()) +
                                      " entries, got " + std::to_string(v.size()));
        py::gil_scoped_release release;
        return op.solve_values(v);
      }, py::arg("f"), "g with (I - K) g = f; f a callable or its values at the nodes")
      .def("apply", [](const FredholmOperator& op, const py::object& g) {
        const auto v = real_vector(g, "g");
        if (v.size() != op.nodes().size())
          throw std::invalid_argument("g must have " + std::to_string(op.nodes().size()) + " entries, got " + std::to_string(v.size()));
        return as_array(op.apply(v));
      }, py::arg("g"), "(I - K) g at the nodes")
      .def("equation_residual", [](const FredholmOperator& op, const FredholmSolution& g, py::function f) {
        auto fn = callable1(std::move(f), "f");
        py::gil_scoped_release release;
        return op.equation_residual(g, fn);
      }, py::arg("g"), py::arg("f"));

  // ---------------------------------------------------------------- observer design, spectra
  py::class_<ObserverDesign>(m, "ObserverDesign", D("ObserverDesign", "Kernels k0, k1, boundary gains k00, k01 and gains k10(s), k11(s)"))
      .def_property_readonly("ok", &ObserverDesign::ok)
      .def_property_readonly("status", [](const ObserverDesign& d) { return to_string(d.status); })
      .def_readonly("message", &ObserverDesign::message)
      .def_readonly("warnings", &ObserverDesign::warnings)
      .def_property_readonly("variant", [](const ObserverDesign& d) { return to_string(d.variant); })
      .def_readonly("plant", &ObserverDesign::plant)
      .def_readonly("target", &ObserverDesign::target)
      .def_property_readonly("k0", [](const ObserverDesign& d) { return d.kernels.k0; })
      .def_property_readonly("k1", [](const ObserverDesign& d) { return d.kernels.k1; })
      .def_readonly("k00", &ObserverDesign::k00)
      .def_readonly("k01", &ObserverDesign::k01)
      .def_readonly("k10", &ObserverDesign::k10)
      .def_readonly("k11", &ObserverDesign::k11)
      .def_readonly("condition_number", &ObserverDesign::condition_number)
      .def_readonly("residual", &ObserverDesign::residual)
      .def_readonly("equation_residual", &ObserverDesign::equation_residual)
      .def_readonly("predicted_decay_rate", &ObserverDesign::predicted_decay_rate)
      .def_readonly("wall_time_s", &ObserverDesign::wall_time_s)
      .def("__repr__", [](const ObserverDesign& d) {
        std::ostringstream s;
        s.precision(10);
        s << "ObserverDesign(status='" << to_string(d.status) << "', variant='" << to_string(d.variant)
          << "', k00=" << d.k00 << ", k01=" << d.k01 << ", predicted_decay_rate=" << d.predicted_decay_rate << ")";
        return s.str();
      });
  m.def("field_tables", &field_tables,
        "The field table of each options and spec struct: {struct: [{name, member, type, rule, choices, unit, "
        "help, library_only, default}, ...]} (hyperarm/fields.hpp).");
  def(m, "design_observer", [](const PlantCoefficients& p, const ObserverTarget& t, const py::object& c, const py::kwargs& kw) {
    const ObserverDesignOptions o = design_options_from(kw);
    auto profile = profile_from(c, "c");
    py::gil_scoped_release release;
    return design_observer(p, t, o, profile);
  }, py::arg("plant") = PlantCoefficients{}, py::arg("target") = ObserverTarget{}, py::arg("c") = py::none(),
     ("design_observer(plant, target, c=None, variant='" + to_string(ObserverDesignOptions{}.variant) +
      "', closed_form_kernels=" + (ObserverDesignOptions{}.closed_form_kernels ? "True" : "False") +
      ", gains_tolerance=" + std::string(py::repr(py::float_(ObserverDesignOptions{}.gains_tolerance))) + ", " +
      defaults_of(fredholm_option_fields()) + ", " +
      defaults_of(goursat_option_fields(), "kernel_", ObserverDesignOptions{}.kernel) +
      ")\nOptions: ObserverDesignOptions (observer.hpp); the Fredholm ones by name, the kernel ones "
      "prefixed kernel_.")
         .c_str());
  def(m, "target_spectrum", [](double a, double b, double cbar, double l, int modes) {
    return as_array(target_spectrum(a, b, cbar, l, modes));
  }, py::arg("a"), py::arg("b"), py::arg("cbar"), py::arg("l"), py::arg("modes"));
  def(m, "observer_target", [](const ObserverDesign& d, int modes) { return as_array(observer_target(d, modes)); },
        py::arg("design"), py::arg("modes"));

  py::class_<SpectrumResult> sr(m, "SpectrumResult", D("SpectrumResult"));
  sr.def_property_readonly("ok", &SpectrumResult::ok)
      .def_property_readonly("status", [](const SpectrumResult& s) { return to_string(s.status); })
      .def_readonly("message", &SpectrumResult::message)
      .def_property_readonly("discretisation", [](const SpectrumResult& s) { return to_string(s.discretisation); })
      .def_readonly("N", &SpectrumResult::N)
      .def_property_readonly("spatial", [](const SpectrumResult& s) { return as_array(s.spatial); })
      .def_property_readonly("eigenvalues", [](const SpectrumResult& s) { return as_array(s.eigenvalues); })
      .def_readonly("spectral_abscissa", &SpectrumResult::spectral_abscissa)
      .def_readonly("error_estimate", &SpectrumResult::error_estimate)
      .def_readonly("wall_time_s", &SpectrumResult::wall_time_s)
      .def("slowest", [](const SpectrumResult& s, int m) { return as_array(slowest_modes(s.eigenvalues, m)); },
           py::arg("m"), "the m slowest eigenvalues (|Im| ascending, then Re descending)");
  add_repr(sr, "SpectrumResult", {"status", "discretisation", "N", "spectral_abscissa", "error_estimate"});
  const SpectrumOptions spectrum_defaults;
  def(m, "error_system_spectrum", [](const ObserverDesign& d, const std::string& discretisation, int N, int modes, double tolerance) {
    SpectrumOptions o{.discretisation = parse_enum<Discretisation>(discretisation, "discretisation"), .N = N,
                      .check = {.modes = modes, .tolerance = tolerance}};
    py::gil_scoped_release release;
    return error_system_spectrum(d, o);
  }, py::arg("design"), py::arg("discretisation") = to_string(spectrum_defaults.discretisation),
     py::arg("N") = spectrum_defaults.N, py::arg("modes") = spectrum_defaults.check.modes,
     py::arg("tolerance") = spectrum_defaults.check.tolerance,
     "Eigenvalues of the semi-discrete observer error system; modes > 0 estimates their error against N/2");
  def(m, "max_mode_error", [](const py::object& ev, const py::object& target, int m) {
    auto cv = [](const py::object& o) { return o.cast<std::vector<std::complex<double>>>(); };
    return max_mode_error(cv(ev), cv(target), m);
  }, py::arg("eigenvalues"), py::arg("target"), py::arg("m"));

  // ---------------------------------------------------------------- closed loop and simulation
  py::class_<ControllerSpec> cs(m, "ControllerSpec", D("ControllerSpec"));
  cs.def(py::init([](const std::string& type, double cbar, double damping) {
           ControllerSpec c{.type = parse_enum<ControllerType>(type, "type"), .cbar = cbar, .damping = damping};
           c.validate();
           return c;
         }),
         py::arg("type") = to_string(ControllerSpec{}.type), py::arg("cbar") = ControllerSpec{}.cbar,
         py::arg("damping") = ControllerSpec{}.damping)
      .def_readwrite("cbar", &ControllerSpec::cbar)
      .def_readwrite("damping", &ControllerSpec::damping);
  enum_field(cs, "type", &ControllerSpec::type, "type");
  add_repr(cs, "ControllerSpec", {"type", "cbar", "damping"});

  py::class_<SegmentSpec> ss(m, "SegmentSpec", D("SegmentSpec", "One segment: model, observer target and options, law, sensors, grid"));
  ss.def(py::init([](const py::kwargs& kw) {
           SegmentSpec s;
           for (const auto& [k, v] : kw) py::setattr(py::cast(&s, py::return_value_policy::reference), k, v);
           return s;
         }))
      .def_readwrite("plant", &SegmentSpec::plant)
      .def_readwrite("true_plant", &SegmentSpec::true_plant)
      .def_readwrite("observer", &SegmentSpec::observer)
      .def_readwrite("controller", &SegmentSpec::controller)
      .def_readwrite("tau_max", &SegmentSpec::tau_max)
      .def_readwrite("N", &SegmentSpec::N)
      .def_readwrite("viscosity", &SegmentSpec::viscosity)
      .def_property("tip_angle", [](const SegmentSpec& s) -> py::object {
        return s.reference.active ? py::object(py::float_(s.reference.tip_angle)) : py::object(py::none());
      }, [](SegmentSpec& s, const py::object& v) {
        s.reference.active = !v.is_none();
        s.reference.tip_angle = v.is_none() ? 0.0 : v.cast<double>();
      }, "reference tip angle q^d(l) (None: regulate to 0)")
      .def_property("noise", [](const SegmentSpec& s) { return s.sensors.noise; },
                    [](SegmentSpec& s, double v) { s.sensors.noise = v; })
      .def_property("sample_period", [](const SegmentSpec& s) { return s.sensors.sample_period; },
                    [](SegmentSpec& s, double v) { s.sensors.sample_period = v; })
      .def_property("seed", [](const SegmentSpec& s) { return s.sensors.seed; },
                    [](SegmentSpec& s, unsigned v) { s.sensors.seed = v; })
      .def_property("initial_shape", [](const SegmentSpec& s) { return s.initial_shape; },
                    [](SegmentSpec& s, const py::object& f) { s.initial_shape = profile_from(f, "initial_shape"); })
      .def_property("initial_guess", [](const SegmentSpec& s) { return s.initial_guess; },
                    [](SegmentSpec& s, const py::object& f) { s.initial_guess = profile_from(f, "initial_guess"); })
      .def_property("variant", [](const SegmentSpec& s) { return to_string(s.observer_options.variant); },
                    [](SegmentSpec& s, const std::string& v) { s.observer_options.variant = parse_enum<ObserverVariant>(v, "variant"); })
      .def_property("gains_nodes", [](const SegmentSpec& s) { return s.observer_options.fredholm.nodes; },
                    [](SegmentSpec& s, int n) { s.observer_options.fredholm.nodes = n; })
      .def("validate", &SegmentSpec::validate, py::arg("prefix") = "");
  enum_field(ss, "space", &SegmentSpec::space, "space");
  add_repr(ss, "SegmentSpec", {"plant", "true_plant", "observer", "controller", "tip_angle", "N", "space"});

  py::class_<ClosedLoop, std::shared_ptr<ClosedLoop>>(m, "ClosedLoop", D("ClosedLoop", "Plant + observer + law, semi-discrete: x' = M x + f"))
      .def(py::init([](const SegmentSpec& s) {
             py::gil_scoped_release release;
             return std::make_shared<ClosedLoop>(s);
           }),
           py::arg("spec") = SegmentSpec{})
      .def_property_readonly("ok", &ClosedLoop::ok)
      .def_property_readonly("status", [](const ClosedLoop& c) { return to_string(c.status()); })
      .def_property_readonly("message", &ClosedLoop::message)
      .def_property_readonly("spec", &ClosedLoop::spec)
      .def_property_readonly("observer", &ClosedLoop::observer)
      .def_property_readonly("controller_kernel", &ClosedLoop::controller_kernel)
      .def_property_readonly("size", &ClosedLoop::size)
      .def_property_readonly("grid", [](const ClosedLoop& c) { return as_array(c.grid()); })
      .def_property_readonly("weights", [](const ClosedLoop& c) { return as_array(c.weights()); })
      .def_property_readonly("reference", [](const ClosedLoop& c) { return as_array(c.reference()); })
      .def_property_readonly("reference_torque", &ClosedLoop::reference_torque)
      .def("matrix", [](const ClosedLoop& c) {
        const Eigen::MatrixXd M(c.matrix());
        py::array_t<double> out({M.rows(), M.cols()});
        auto o = out.mutable_unchecked<2>();
        for (Eigen::Index i = 0; i < M.rows(); ++i)
          for (Eigen::Index j = 0; j < M.cols(); ++j) o(i, j) = M(i, j);
        return out;
      }, "M as a dense array (size x size)")
      .def_property_readonly("forcing", [](const ClosedLoop& c) { return as_array(c.forcing()); })
      .def("initial_state", [](const ClosedLoop& c) { return as_array(c.initial_state()); });
  def(m, "closed_loop_spectrum", [](const ClosedLoop& c, int modes, double tolerance) {
    py::gil_scoped_release release;
    return closed_loop_spectrum(c, {.modes = modes, .tolerance = tolerance});
  }, py::arg("loop"), py::arg("modes") = SpectrumCheck{}.modes, py::arg("tolerance") = SpectrumCheck{}.tolerance);
  def(m, "closed_loop_target", [](const SegmentSpec& s, int modes) { return as_array(closed_loop_target(s, modes)); },
        py::arg("spec"), py::arg("modes"));

  py::class_<SimulationResult> sim(m, "SimulationResult", D("SimulationResult", "Time series as arrays, shapes, metrics"));
  sim.def_property_readonly("ok", &SimulationResult::ok)
      .def_property_readonly("status", [](const SimulationResult& r) { return to_string(r.status); })
      .def_readonly("message", &SimulationResult::message)
      .def_property_readonly("scheme", [](const SimulationResult& r) { return to_string(r.scheme); })
      .def_readonly("scheme_reason", &SimulationResult::scheme_reason)
      .def_property_readonly("t", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::t); })
      .def_property_readonly("q0", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::q0); })
      .def_property_readonly("ql", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::ql); })
      .def_property_readonly("qh0", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::qh0); })
      .def_property_readonly("qhl", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::qhl); })
      .def_property_readonly("tau", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::tau); })
      .def_property_readonly("observer_error", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::observer_error); })
      .def_property_readonly("tracking_error", [](const SimulationResult& r) { return as_array(r.series, &TimeSample::tracking_error); })
      .def_property_readonly("shape_times", [](const SimulationResult& r) {
        std::vector<double> t;
        for (const auto& s : r.shapes) t.push_back(s.first);
        return as_array(t);
      })
      .def_property_readonly("shapes", [](const SimulationResult& r) {
        const py::ssize_t n = r.shapes.empty() ? 0 : static_cast<py::ssize_t>(r.shapes[0].second.size());
        py::array_t<double> out({static_cast<py::ssize_t>(r.shapes.size()), n});
        auto o = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.shapes.size(); ++i)
          for (py::ssize_t j = 0; j < n; ++j) o(i, j) = r.shapes[i].second[j];
        return out;
      }, "q(t_k, s_j): one row per shape time, one column per grid node")
      .def_readonly("settling_time", &SimulationResult::settling_time)
      .def_readonly("overshoot", &SimulationResult::overshoot)
      .def_readonly("final_error", &SimulationResult::final_error)
      .def_readonly("ise", &SimulationResult::ise)
      .def_readonly("effort", &SimulationResult::effort)
      .def_readonly("observer_ise", &SimulationResult::observer_ise)
      .def_readonly("max_abs_tau", &SimulationResult::max_abs_tau)
      .def_readonly("observer_decay_rate", &SimulationResult::observer_decay_rate)
      .def_readonly("predicted_decay_rate", &SimulationResult::predicted_decay_rate)
      .def_readonly("steps", &SimulationResult::steps)
      .def_readonly("wall_time_s", &SimulationResult::wall_time_s);
  add_repr(sim, "SimulationResult", {"status", "scheme", "final_error", "ise", "max_abs_tau", "observer_decay_rate"});
  def(m, "simulate", [](const ClosedLoop& loop, const py::kwargs& kw) {
    SimulationOptions o = options_from(kw, simulation_option_fields(), SimulationOptions{}, "simulate");
    o.validate();
    py::gil_scoped_release release;
    return simulate(loop, o);
  }, py::arg("loop"), ("simulate(loop, " + defaults_of(simulation_option_fields()) + ")\nOptions: SimulationOptions (closed_loop.hpp).").c_str());

  // ---------------------------------------------------------------- modal costs
  py::class_<ModalCosts> mc(m, "ModalCosts", D("ModalCosts"));
  mc.def_property_readonly("status", [](const ModalCosts& r) { return to_string(r.status); })
      .def_readonly("message", &ModalCosts::message)
      .def_property_readonly("ok", &ModalCosts::ok)
      .def_readonly("ise", &ModalCosts::ise)
      .def_readonly("effort", &ModalCosts::effort)
      .def_readonly("observer_ise", &ModalCosts::observer_ise)
      .def_readonly("final_error", &ModalCosts::final_error)
      .def_readonly("max_abs_tau", &ModalCosts::max_abs_tau)
      .def_readonly("ise_error", &ModalCosts::ise_error)
      .def_readonly("effort_error", &ModalCosts::effort_error)
      .def_readonly("observer_error", &ModalCosts::observer_error)
      .def_readonly("spectral_abscissa", &ModalCosts::spectral_abscissa)
      .def_readonly("observer_modes", &ModalCosts::observer_modes)
      .def_readonly("controller_modes", &ModalCosts::controller_modes)
      .def_readonly("wall_time_s", &ModalCosts::wall_time_s);
  add_repr(mc, "ModalCosts", {"status", "ise", "effort", "observer_ise", "ise_error", "effort_error", "observer_error"});
  def(m, "modal_costs", [](const ClosedLoop& loop, double t_end, const py::kwargs& kw) {
    const ModalOptions o = options_from(kw, modal_option_fields(), ModalOptions{}, "modal_costs");
    py::gil_scoped_release release;
    return modal_costs(loop, t_end, o);
  }, py::arg("loop"), py::arg("t_end"),
     ("modal_costs(loop, t_end, " + defaults_of(modal_option_fields()) + ")\nOptions: ModalOptions (modal.hpp).").c_str());
  def(m, "modal_inapplicability", &modal_inapplicability, py::arg("spec"));

  // ---------------------------------------------------------------- tuning
  py::class_<Parameter> par(m, "Parameter", D("Parameter"));
  par.def(py::init([](const std::string& name, double lower, double upper, double start, bool free) {
            return Parameter{name, lower, upper, start, free};
          }),
          py::arg("name"), py::arg("lower"), py::arg("upper"), py::arg("start"), py::arg("free") = true)
      .def_readwrite("name", &Parameter::name)
      .def_readwrite("lower", &Parameter::lower)
      .def_readwrite("upper", &Parameter::upper)
      .def_readwrite("start", &Parameter::start)
      .def_readwrite("free", &Parameter::free);
  add_repr(par, "Parameter", {"name", "lower", "upper", "start", "free"});
  def(m, "tunable_parameters", &tunable_parameters);

  py::class_<Evaluation> ev(m, "Evaluation", D("Evaluation"));
  ev.def_property_readonly("x", [](const Evaluation& e) { return as_array(e.x); })
      .def_readonly("objective", &Evaluation::objective)
      .def_property_readonly("constraints", [](const Evaluation& e) { return as_array(e.constraints); })
      .def_readonly("feasible", &Evaluation::feasible)
      .def_readonly("reason", &Evaluation::reason)
      .def_property_readonly("terms", [](const Evaluation& e) {
        py::dict d;
        for (const auto& [k, v] : e.terms) d[py::str(k)] = v;
        return d;
      })
      .def_readonly("time_s", &Evaluation::time_s);
  add_repr(ev, "Evaluation", {"objective", "feasible", "reason"});

  py::class_<TuningSpec> ts(m, "TuningSpec", D("TuningSpec", "What tune() minimises: base design, free parameters, weights, constraints"));
  ts.def(py::init([](const SegmentSpec& base, const std::vector<Parameter>& parameters, const py::kwargs& kw) {
           TuningSpec s;
           s.base = base;
           s.parameters = parameters;
           for (const auto& [k, v] : kw) py::setattr(py::cast(&s, py::return_value_policy::reference), k, v);
           return s;
         }),
         py::arg("base") = SegmentSpec{}, py::arg("parameters") = std::vector<Parameter>{})
      .def_readwrite("base", &TuningSpec::base)
      .def_readwrite("parameters", &TuningSpec::parameters)
      .def_readwrite("N", &TuningSpec::N)
      .def_readwrite("spectrum_N", &TuningSpec::spectrum_N)
      .def_readwrite("threads", &TuningSpec::threads)
      .def_readwrite("perturbations", &TuningSpec::perturbations)
      .def_property("t_end", [](const TuningSpec& s) { return s.simulation.t_end; }, [](TuningSpec& s, double v) { s.simulation.t_end = v; })
      .def_property("dt", [](const TuningSpec& s) { return s.simulation.dt; }, [](TuningSpec& s, double v) { s.simulation.dt = v; })
      .def_property("modal_observer_modes", [](const TuningSpec& s) { return s.modal.observer_modes; }, [](TuningSpec& s, int v) { s.modal.observer_modes = v; })
      .def_property("modal_controller_modes", [](const TuningSpec& s) { return s.modal.controller_modes; }, [](TuningSpec& s, int v) { s.modal.controller_modes = v; })
      .def_property("scheme", [](const TuningSpec& s) { return to_string(s.simulation.scheme); },
                    [](TuningSpec& s, const std::string& v) { s.simulation.scheme = parse_enum<TimeScheme>(v, "scheme"); })
      .def_property("w_tracking", [](const TuningSpec& s) { return s.weights.tracking; }, [](TuningSpec& s, double v) { s.weights.tracking = v; })
      .def_property("w_effort", [](const TuningSpec& s) { return s.weights.effort; }, [](TuningSpec& s, double v) { s.weights.effort = v; })
      .def_property("w_observer", [](const TuningSpec& s) { return s.weights.observer; }, [](TuningSpec& s, double v) { s.weights.observer = v; })
      .def_property("w_noise", [](const TuningSpec& s) { return s.weights.noise; }, [](TuningSpec& s, double v) { s.weights.noise = v; })
      .def_property("tau_max", [](const TuningSpec& s) { return s.constraints.tau_max; }, [](TuningSpec& s, double v) { s.constraints.tau_max = v; })
      .def_property("max_condition", [](const TuningSpec& s) { return s.constraints.max_condition; }, [](TuningSpec& s, double v) { s.constraints.max_condition = v; })
      .def_property("sigma_min", [](const TuningSpec& s) { return s.constraints.sigma_min; }, [](TuningSpec& s, double v) { s.constraints.sigma_min = v; })
      .def("validate", &TuningSpec::validate, py::arg("prefix") = "tuning");
  enum_field(ts, "robust", &TuningSpec::robust, "robust");
  enum_field(ts, "objective", &TuningSpec::objective, "objective");
  add_repr(ts, "TuningSpec", {"parameters", "N", "t_end", "dt", "scheme", "robust", "objective"});

  py::class_<TuningResult> tr(m, "TuningResult", D("TuningResult"));
  tr.def_property_readonly("status", [](const TuningResult& r) { return to_string(r.optimization.status); })
      .def_property_readonly("message", [](const TuningResult& r) { return r.optimization.message; })
      .def_property_readonly("ok", [](const TuningResult& r) { return is_success(r.optimization.status); })
      .def_property_readonly("history", [](const TuningResult& r) { return r.optimization.history; })
      .def_property_readonly("objectives", [](const TuningResult& r) {
        std::vector<double> v;
        for (const auto& e : r.optimization.history) v.push_back(e.objective);
        return as_array(v);
      })
      .def_readonly("start", &TuningResult::start)
      .def_readonly("best", &TuningResult::best)
      .def_readonly("best_spec", &TuningResult::best_spec)
      .def_property_readonly("best_x", [](const TuningResult& r) { return as_array(r.best_x); });
  add_repr(tr, "TuningResult", {"status", "start", "best"});
  def(m, "tune", [](const TuningSpec& spec, const py::kwargs& kw) {
    const OptimizerOptions o = options_from(kw, optimizer_option_fields(), OptimizerOptions{}, "tune");
    spec.validate();
    o.validate();
    py::gil_scoped_release release;
    return tune(spec, o);
  }, py::arg("spec"), ("tune(spec, " + defaults_of(optimizer_option_fields()) + ")\nOptions: OptimizerOptions (tuning.hpp).").c_str());
  py::class_<MultistartResult> msr(m, "MultistartResult", D("MultistartResult"));
  msr.def_readonly("starts", &MultistartResult::starts).def_readonly("best", &MultistartResult::best);
  add_repr(msr, "MultistartResult", {"best"});
  def(m, "tune_multistart", [](const TuningSpec& spec, int starts, const py::kwargs& kw) {
    const OptimizerOptions o = options_from(kw, optimizer_option_fields(), OptimizerOptions{}, "tune_multistart");
    spec.validate();
    o.validate();
    if (starts < 1) throw std::invalid_argument("starts must be >= 1, got " + std::to_string(starts));
    py::gil_scoped_release release;
    return tune_multistart(spec, o, starts);
  }, py::arg("spec"), py::arg("starts"),
     ("tune_multistart(spec, starts, " + defaults_of(optimizer_option_fields()) +
      ")\nStart 0 at the parameters' start, start k > 0 drawn from (seed, k); on spec.threads threads.").c_str());
  def(m, "evaluate_design", [](const TuningSpec& spec, const SegmentSpec& design) {
    py::gil_scoped_release release;
    return evaluate_design(spec, design);
  }, py::arg("spec"), py::arg("design"), "The tuning objective, its terms and constraints for one design");

  // ---------------------------------------------------------------- robustness
  auto scale_from = [](const py::object& o) {
    const auto v = real_vector(o, "scale (a, b, c, d)");
    if (v.size() != 4) throw std::invalid_argument("scale must have 4 entries (a, b, c, d), got " + std::to_string(v.size()));
    return PlantScale{v[0], v[1], v[2], v[3]};
  };
  auto scale_to = [](const PlantScale& s) { return as_array(std::vector<double>(s.begin(), s.end())); };
  py::class_<RobustRadius> rr(m, "RobustRadius", D("RobustRadius", "The largest box of relative plant errors the design survives"));
  rr.def_property_readonly("ok", &RobustRadius::ok)
      .def_property_readonly("status", [](const RobustRadius& r) { return to_string(r.status); })
      .def_readonly("message", &RobustRadius::message)
      .def_readonly("radius", &RobustRadius::radius)
      .def_readonly("at_least", &RobustRadius::at_least)
      .def_readonly("nominal_abscissa", &RobustRadius::nominal_abscissa)
      .def_property_readonly("worst_scale", [scale_to](const RobustRadius& r) { return scale_to(r.worst.scale); })
      .def_property_readonly("worst_abscissa", [](const RobustRadius& r) { return r.worst.abscissa; })
      .def_readonly("worst_plant", &RobustRadius::worst_plant)
      .def_readonly("evaluations", &RobustRadius::evaluations)
      .def_readonly("wall_time_s", &RobustRadius::wall_time_s);
  add_repr(rr, "RobustRadius", {"status", "radius", "at_least", "nominal_abscissa", "worst_plant"});
  py::class_<Margins> mg(m, "Margins", D("Margins", "How far each parameter alone may rise and fall"));
  mg.def_property_readonly("ok", &Margins::ok)
      .def_property_readonly("status", [](const Margins& r) { return to_string(r.status); })
      .def_readonly("message", &Margins::message)
      .def_property_readonly("margins", [](const Margins& r) {
        py::dict d;
        for (const Margin& x : r.margins) {
          py::dict one;
          one["rise"] = x.rise;
          one["fall"] = x.fall;
          one["rise_at_least"] = x.rise_at_least;
          one["fall_at_least"] = x.fall_at_least;
          d[py::str(to_string(x.parameter))] = one;
        }
        return d;
      }, "{parameter: {rise, fall, rise_at_least, fall_at_least}}")
      .def_readonly("evaluations", &Margins::evaluations);
  add_repr(mg, "Margins", {"status", "margins"});
  py::class_<StabilityMap> smap(m, "StabilityMap", D("StabilityMap", "The closed-loop abscissa over a grid of two scale factors"));
  smap.def_property_readonly("ok", &StabilityMap::ok)
      .def_property_readonly("status", [](const StabilityMap& r) { return to_string(r.status); })
      .def_readonly("message", &StabilityMap::message)
      .def_property_readonly("x", [](const StabilityMap& r) { return to_string(r.x); })
      .def_property_readonly("y", [](const StabilityMap& r) { return to_string(r.y); })
      .def_property_readonly("x_scales", [](const StabilityMap& r) { return as_array(r.x_scales); })
      .def_property_readonly("y_scales", [](const StabilityMap& r) { return as_array(r.y_scales); })
      .def_property_readonly("abscissa", [](const StabilityMap& r) {
        py::array_t<double> out({static_cast<py::ssize_t>(r.x_scales.size()), static_cast<py::ssize_t>(r.y_scales.size())});
        std::copy(r.abscissa.begin(), r.abscissa.end(), out.mutable_data());
        return out;
      }, "abscissa[i, j] at (x_scales[i], y_scales[j])")
      .def_readonly("evaluations", &StabilityMap::evaluations);
  add_repr(smap, "StabilityMap", {"status", "x", "y"});
  py::class_<RobustnessAnalysis, std::shared_ptr<RobustnessAnalysis>>(m, "RobustnessAnalysis", D("RobustnessAnalysis", "RobustnessAnalysis(design, " + defaults_of(robustness_option_fields()) +
                                    ")\nRobustness of a design to a plant that is not the model: radius, margins, maps"))
      .def(py::init([](const SegmentSpec& design, const py::kwargs& kw) {
             using O = RobustnessOptions;
             O o;
             const auto fields = robustness_option_fields();
             o = options_from(kw, fields, o, "RobustnessAnalysis");
             o.validate();
             py::gil_scoped_release release;
             return std::make_shared<RobustnessAnalysis>(design, o);
           }),
           py::arg("design"))
      .def_property_readonly("ok", &RobustnessAnalysis::ok)
      .def_property_readonly("message", &RobustnessAnalysis::message)
      .def("abscissa", [scale_from](const RobustnessAnalysis& a, const py::object& scale) {
        const PlantScale s = scale_from(scale);
        py::gil_scoped_release release;
        return a.abscissa(s);
      }, py::arg("scale"), "the closed-loop abscissa on the model scaled by (a, b, c, d)")
      .def("radius", [](const RobustnessAnalysis& a) {
        py::gil_scoped_release release;
        return a.radius();
      })
      .def("margins", [](const RobustnessAnalysis& a) {
        py::gil_scoped_release release;
        return a.margins();
      })
      .def("map", [](const RobustnessAnalysis& a, const std::string& x, const std::string& y, double span, int nx, int ny) {
        const Uncertain ux = parse_enum<Uncertain>(x, "x"), uy = parse_enum<Uncertain>(y, "y");
        py::gil_scoped_release release;
        return a.map(ux, uy, span, nx, ny);
      }, py::arg("x") = to_string(config::Scenario{}.map_x), py::arg("y") = to_string(config::Scenario{}.map_y),
         py::arg("span") = config::Scenario{}.map_span, py::arg("nx") = config::Scenario{}.map_points,
         py::arg("ny") = config::Scenario{}.map_points);

  // ---------------------------------------------------------------- configuration files
  py::class_<config::Scenario> sc(m, "Scenario", D("Scenario", "A TOML configuration, resolved (the command line's keys)"));
  sc.def_readonly("segment", &config::Scenario::segment)
      .def_property_readonly("plant", &config::Scenario::plant)
      .def_property_readonly("observer", &config::Scenario::observer)
      .def_readonly("arm", &config::Scenario::arm)
      .def_readonly("tuning", &config::Scenario::tuning)
      .def_property_readonly("simulation", [](const config::Scenario& s) {
        py::dict d;
        d["t_end"] = s.simulation.t_end;
        d["dt"] = s.simulation.dt;
        d["scheme"] = to_string(s.simulation.scheme);
        d["output_interval"] = s.simulation.output_interval;
        d["shape_times"] = s.simulation.shape_times;
        d["max_steps"] = s.simulation.max_steps;
        return d;
      }, "the simulation options as keyword arguments of simulate()")
      .def_property_readonly("values", [](const config::Scenario& s) {
        py::dict d;
        for (const auto& [k, v] : s.resolved) std::visit([&](const auto& x) { d[py::str(k)] = x; }, v);
        return d;
      }, "every key with its final value");
  def(m, "load_config", [](const py::object& path, const std::vector<std::string>& set) {
    return config::load_scenario(path.is_none() ? std::string() : std::string(py::str(path)), set);
  }, py::arg("path") = py::none(), py::arg("set") = std::vector<std::string>{},
     "load_config(path=None, set=['plant.c=2', ...]): the file (None: the defaults) with the overrides, validated");

  // Fields and properties without a docstring of their own get their header comment (X.field).
  const py::object property = py::module_::import("builtins").attr("property");
  for (const auto& item : m.attr("__dict__").cast<py::dict>()) {
    const py::object cls = py::reinterpret_borrow<py::object>(item.second);
    if (!py::isinstance<py::type>(cls)) continue;
    const std::string cname = py::str(item.first);
    const py::dict attrs = cls.attr("__dict__");
    std::vector<std::pair<py::object, py::object>> updates;
    for (const auto& a : attrs) {
      const py::object v = py::reinterpret_borrow<py::object>(a.second);
      if (!py::isinstance(v, property)) continue;
      const py::object own = v.attr("__doc__");
      if (!own.is_none() && !std::string(py::str(own)).empty()) continue;
      const std::string doc = hyperarm_docs::lookup(cname + "." + std::string(py::str(a.first)));
      if (doc.empty()) continue;
      updates.emplace_back(py::reinterpret_borrow<py::object>(a.first),
                           property(v.attr("fget"), v.attr("fset"), v.attr("fdel"), doc));
    }
    for (const auto& [name, prop] : updates) py::setattr(cls, name, prop);
  }
}
