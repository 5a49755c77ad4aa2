// Helpers shared by the binding files (bind_<area>.cpp, one init_<area>(module) each): Python
// callables inside C++ solves, numpy arrays in and out, enums as names, keyword options from the
// field tables (hyperarm/fields.hpp), docstrings from the headers.
#pragma once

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
#include "hyperarm/arm.hpp"
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/set_point.hpp"
#include "hyperarm/schedule.hpp"
#include "hyperarm/environment.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/fredholm.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/tuning.hpp"
#include "hyperarm/version.hpp"
#include "bind_result.hpp"
#include "bind_struct.hpp"

namespace hyperarm::python {

namespace py = pybind11;
using namespace hyperarm;

// ---- Python callables inside C++ solves ----
// The py::function lives in a shared_ptr whose deleter takes the GIL: the std::function copies
// that the solvers make (with the GIL released) never touch a Python reference count.
inline std::shared_ptr<py::function> hold(py::function f) {
  return {new py::function(std::move(f)), [](py::function* p) {
            py::gil_scoped_acquire gil;
            delete p;
          }};
}

// A Python callable of one or two floats as a C++ function; a result that is not a real number
// is a ValueError naming `what`.
inline std::function<double(double)> callable1(py::function f, std::string what) {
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
inline std::function<double(double, double)> callable2(py::function f, std::string what) {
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
inline std::vector<double> batch_result(const py::object& r, std::size_t n, const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
  if (!a) throw std::invalid_argument(what + " (vectorized) must return an array of real numbers");
  if (a.ndim() == 0 || (a.size() == 1 && n != 1)) return std::vector<double>(n, *a.data());  // a constant
  if (static_cast<std::size_t>(a.size()) != n)
    throw std::invalid_argument(what + " (vectorized) returned " + std::to_string(a.size()) + " values for " +
                                std::to_string(n) + " points");
  return {a.data(), a.data() + n};
}
inline Field2::Batch batch2(std::shared_ptr<py::function> h, std::string what) {
  return [h, what](const double* x, const double* y, double* out, std::size_t n) {
    py::gil_scoped_acquire gil;
    py::array_t<double> X(static_cast<py::ssize_t>(n), x), Y(static_cast<py::ssize_t>(n), y);
    const auto v = batch_result((*h)(X, Y), n, what);
    std::copy(v.begin(), v.end(), out);
  };
}
inline Field2::Batch1 batch1(std::shared_ptr<py::function> h, std::string what) {
  return [h, what](const double* t, double* out, std::size_t n) {
    py::gil_scoped_acquire gil;
    py::array_t<double> T(static_cast<py::ssize_t>(n), t);
    const auto v = batch_result((*h)(T), n, what);
    std::copy(v.begin(), v.end(), out);
  };
}
inline Field2 vectorized2(py::function f, const std::string& what) {
  auto b = batch2(hold(std::move(f)), what);
  return Field2::function([b](double x, double y) { double o; b(&x, &y, &o, 1); return o; }, b);
}
inline Field2::Batch1 vectorized1_batch(py::function f, const std::string& what) { return batch1(hold(std::move(f)), what); }
inline std::function<double(double)> pointwise(const Field2::Batch1& b) {
  return [b](double t) { double o; b(&t, &o, 1); return o; };
}

// ---- numpy arrays in ----
inline std::string shape_of(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// `obj` as an array of real numbers (float or integer dtype: no complex part dropped, no text
// parsed); anything else is a ValueError naming `what` and the dtype (`shape`: "a 1-D array").
inline py::array real_array(const py::handle& obj, const std::string& what, const std::string& shape = "an array") {
  py::array a = py::array::ensure(obj);
  const char kind = a ? a.dtype().kind() : 0;
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw std::invalid_argument(what + " must be " + shape + " of real numbers" +
                                (a ? ", got dtype " + std::string(py::str(a.dtype())) : std::string()));
  return a;
}

// A 1-D array of real numbers (float or integer dtype), as doubles; anything else is a ValueError
// naming `what`, the shape and the dtype.
inline std::vector<double> real_vector(const py::handle& obj, const std::string& what) {
  const py::array a = real_array(obj, what, "a 1-D array");
  if (a.ndim() != 1)
    throw std::invalid_argument(what + " must be a 1-D array, got shape " + shape_of(a));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  return {d.data(), d.data() + d.size()};
}

// Field2.of_x / of_y from a callable (pointwise, or vectorized over arrays) or from samples.
inline Field2 one_variable_field(Field2::Kind kind, const py::object& f, double lo, double hi, bool vectorized) {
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
inline py::array_t<double> as_array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}
inline py::array_t<std::complex<double>> as_array(const std::vector<std::complex<double>>& v) {
  return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(v.size()), v.data());
}
// A dense matrix as a 2-D numpy array (a copy).
inline py::array_t<double> as_matrix(const Eigen::MatrixXd& M) {
  py::array_t<double> out({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  auto a = out.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) a(r, c) = M(r, c);
  return out;
}
inline py::array_t<double> as_array(const Eigen::VectorXd& v) {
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

// ---- pickling (copy, deepcopy, multiprocessing) of plain results and specs ----
// Pickling of C by the listed members (every member that the result holds): the state is a tuple
// of them, in this order, with the class's name and the package's version in front, so that a
// state of another layout is refused with a message instead of misread.
template <class C, class... P>
  requires(std::is_member_object_pointer_v<P> && ...)
void pickle_members(py::class_<C>& c, const char* name, P... members) {
  c.def(py::pickle(
      [=](const C& self) {
        return py::make_tuple(std::string(name), version(), py::make_tuple(member_state(self.*members)...));
      },
      [=](const py::tuple& t) {
        if (t.size() != 3 || t[0].cast<std::string>() != name || t[1].cast<std::string>() != version())
          throw std::runtime_error(std::string("cannot unpickle ") + name +
                                   ": the state was written by another " + "hyperarm version or is not a " +
                                   name);
        const auto state = t[2].cast<py::tuple>();
        if (state.size() != sizeof...(P)) throw std::runtime_error(std::string("cannot unpickle ") + name);
        C out{};
        std::size_t i = 0;
        (restore_member(state[i++], out.*members), ...);
        return out;
      }));
}

// A docstring: the binding's own summary (how to call it from Python), then the comment of the C++
// declaration `name` in the public headers (module.cpp). Kept alive for the module's lifetime.
const char* D(const std::string& name, const std::string& summary = "");

// m.def with the docstring D(name, the binding's own summary, if any).
template <class T>
constexpr bool is_text = std::is_convertible_v<std::decay_t<T>, const char*> && !std::is_same_v<std::decay_t<T>, std::nullptr_t>;
template <class F, class... Extra>
void def(py::module_& m, const char* name, F&& f, Extra&&... extra) {
  std::string summary;
  ([&] { if constexpr (is_text<Extra>) summary += extra; }(), ...);
  m.def(name, std::forward<F>(f), std::forward<Extra>(extra)..., D(name, summary));
}

inline Field2 field2_from(const py::object& v, const std::string& what) {
  if (py::isinstance<Field2>(v)) return v.cast<Field2>();
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return Field2::constant(v.cast<double>());
  if (py::isinstance<py::function>(v)) return Field2::function(callable2(v.cast<py::function>(), what));
  throw std::invalid_argument(what + " must be a number, a Field2 or a callable f(x, y)");
}
inline Field1 field1_from(const py::object& v, const std::string& what) {
  if (py::isinstance<Field1>(v)) return v.cast<Field1>();
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return Field1::constant(v.cast<double>());
  if (py::isinstance<py::function>(v)) return Field1::function(callable1(v.cast<py::function>(), what));
  throw std::invalid_argument(what + " must be a number, a Field1 or a callable f(x)");
}
inline std::function<double(double)> profile_from(const py::object& v, const std::string& what) {
  if (v.is_none()) return {};
  if (py::isinstance<py::function>(v)) return callable1(v.cast<py::function>(), what);
  throw std::invalid_argument(what + " must be a callable f(s) or None");
}

// Vectorised evaluation of f(x) or f(x, y) over numpy arrays (or scalars).
inline py::object map1(const std::function<double(double)>& f, const py::object& x) {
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
inline py::object map2(const std::function<double(double, double)>& f, const py::object& x, const py::object& y) {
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
// The keywords onto o, unchecked (options_from checks).
template <class O>
O apply_options(const py::kwargs& kw, const Options<O>& fields, O o, const std::string& call) {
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
      // As Python does for an unexpected keyword argument.
      throw py::type_error(call + "() got an unknown option '" + key + "' (options: " + known + ")");
    }
  }
  return o;
}
// The keywords onto o, then o's rules: a FieldError names the keyword as the caller wrote it.
template <class O>
O options_from(const py::kwargs& kw, const Options<O>& fields, O o, const std::string& call) {
  o = apply_options(kw, fields, std::move(o), call);
  if constexpr (requires(const O& x) { x.validate(std::string()); }) o.validate("");
  return o;
}
// "name=default, ..." of the options (prefix before each name), from a default-constructed O.
template <class O>
std::string defaults_of(const Options<O>& fields, const std::string& prefix = "", const O& o = O{}) {
  std::string s;
  for (const auto& f : fields) s += (s.empty() ? "" : ", ") + prefix + f.name + "=" + f.show(o);
  return s;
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

inline Options<GoursatOptions> goursat_option_fields() { return table_options<GoursatOptions>(); }
inline Options<FredholmOptions> fredholm_option_fields() { return table_options<FredholmOptions>(); }
inline Options<SimulationOptions> simulation_option_fields() { return table_options<SimulationOptions>(); }
inline Options<ModalOptions> modal_option_fields() { return table_options<ModalOptions>(); }
inline Options<OptimizerOptions> optimizer_option_fields() { return table_options<OptimizerOptions>(); }

inline Options<RobustnessOptions> robustness_option_fields() { return table_options<RobustnessOptions>(); }

// ObserverDesignOptions: variant, closed_form_kernels, gains_tolerance, the kernel options
// prefixed kernel_ (kernel_method, kernel_grid, ...) and the Fredholm ones (rule, nodes, ...).
inline ObserverDesignOptions design_options_from(const py::kwargs& kw, ObserverDesignOptions o = {}) {
  py::kwargs own, kernel, fredholm;
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k);
    bool is_own = false;
    for (const auto& f : ObserverDesignOptions::fields()) is_own = is_own || f.name == key;
    if (key.rfind("kernel_", 0) == 0)
      kernel[py::str(key.substr(7))] = v;
    else
      (is_own ? own : fredholm)[py::str(key)] = v;
  }
  o = apply_options(own, table_options<ObserverDesignOptions>(), std::move(o), "design_observer");
  o.kernel = apply_options(kernel, goursat_option_fields(), o.kernel, "design_observer");
  o.fredholm = apply_options(fredholm, fredholm_option_fields(), o.fredholm, "design_observer");
  try {
    o.validate("");
  } catch (const FieldError& e) {  // "kernel.grid" is the keyword kernel_grid, "fredholm.nodes" nodes
    std::string name = e.field;
    if (name.rfind("kernel.", 0) == 0) name = "kernel_" + name.substr(7);
    if (name.rfind("fredholm.", 0) == 0) name = name.substr(9);
    throw FieldError(name, e.rest);
  }
  return o;
}

inline py::dict field_tables() {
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
  t["TuningWeights"] = table_rows<TuningWeights>();
  t["TuningConstraints"] = table_rows<TuningConstraints>();
  t["SpectrumCheck"] = table_rows<SpectrumCheck>();
  t["Taper"] = table_rows<Taper>();
  return t;
}

// Laws of one's own (bind_arm.cpp). Python's LawReading: a copy of a LawReading's arrays, what a
// Python law receives; Python's Law: a UserLaw callable from Python (the built-in laws).
struct OwnedReading {
  double t = 0.0;
  SegmentReading y;
  std::vector<double> estimate, estimate_rate, state, rate;
  static OwnedReading of(const LawReading& r);
  [[nodiscard]] LawReading view() const;
};
struct PyLaw {
  UserLaw law;
  std::string name;
};
// A law argument (a hyperarm Law, or a Python callable law(reading) -> torque) as a UserLaw; the
// Python law's exception reaches the caller.
UserLaw user_law_from(const py::object& law);

// The binding of each area, called in this order by the module (types before the calls that name
// them).
void init_options(py::module_& m);  // the option structs with tables, before the calls that take them
void init_goursat(py::module_& m);
void init_kernels(py::module_& m);
void init_fredholm(py::module_& m);
void init_observer(py::module_& m);
void init_taper(py::module_& m);  // Taper, LiouvilleMap, TaperedDesign, before SegmentSpec
void init_laws(py::module_& m);  // LawReading and Law, before the loop that returns them
void init_closed_loop(py::module_& m);
void init_modal(py::module_& m);
void init_tuning(py::module_& m);
void init_robustness(py::module_& m);
void init_config(py::module_& m);
void init_arm(py::module_& m);
void init_export(py::module_& m);
void init_studies(py::module_& m);  // after the loop, the options and the exported controller
void init_rod_data(py::module_& m);  // before the closed loop, whose SegmentSpec holds a RodModel
void init_rod(py::module_& m);      // after the exported controller (run_controller_on_rod)

}  // namespace hyperarm::python
