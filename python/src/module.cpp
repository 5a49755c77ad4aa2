// hyperarm._core — the Python bindings of the library, one to one with the C++ names.
//
// Conventions (docs/python.md): enums are their to_string names ('dirichlet', 'marching');
// options are keyword arguments of the call, their defaults the C++ ones (read from the option
// structs, never repeated here); `lambda` is spelled `lam`; results are callable where the C++
// ones are; status and message as in C++; std::invalid_argument (bad input, naming the field)
// is ValueError. Long solves release the GIL; a Python callable re-acquires it for each call.
#include "common.hpp"
#include "hyperarm/config/process.hpp"
#include "hyperarm/version.hpp"
#include "hyperarm_docs.hpp"  // generated from the headers (python/header_docs.py)

namespace hyperarm::python {

// A docstring: the binding's own summary (how to call it from Python), then the comment of the C++
// declaration `name` in the public headers. Kept alive for the module's lifetime.
const char* D(const std::string& name, const std::string& summary) {
  static std::deque<std::string> store;
  std::string doc = summary;
  const std::string header = hyperarm_docs::lookup(name);
  if (!header.empty()) doc += (doc.empty() ? "" : "\n\n") + header + "\n\n(C++: hyperarm::" + name + ")";
  store.push_back(doc);
  return store.back().c_str();
}

namespace {

// Fields and properties without a docstring of their own get their header comment (X.field).
void document_properties(py::module_& m) {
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

// Every result with `ok` also has `success`, as SciPy's and python-control's results do.
void add_success(py::module_& m) {
  const py::object property = py::module_::import("builtins").attr("property");
  for (const auto& item : m.attr("__dict__").cast<py::dict>()) {
    const py::object cls = py::reinterpret_borrow<py::object>(item.second);
    if (!py::isinstance<py::type>(cls) || !py::hasattr(cls, "ok")) continue;
    const py::object ok = cls.attr("__dict__").attr("get")("ok");
    if (ok.is_none() || !py::isinstance(ok, property)) continue;
    py::setattr(cls, "success",
                property(ok.attr("fget"), py::none(), py::none(),
                         "True when the status is success (the same as `ok`)."));
  }
}

}  // namespace
}  // namespace hyperarm::python

PYBIND11_MODULE(_core, m) {
  using namespace hyperarm::python;
  m.doc() = "hyperarm: boundary observers and boundary control of continuum arm segments by backstepping";
  m.attr("__version__") = hyperarm::version();  // CMake's project() version
  hyperarm::config::use_allocator_thresholds();  // the command line's settings (config/process.hpp)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  init_options(m);
  init_goursat(m);
  init_kernels(m);
  init_fredholm(m);
  init_observer(m);
  init_taper(m);
  init_laws(m);
  init_rod_data(m);
  init_closed_loop(m);
  init_modal(m);
  init_tuning(m);
  init_robustness(m);
  init_config(m);
  init_arm(m);
  init_export(m);
  init_studies(m);
  init_rod(m);
  document_properties(m);
  add_success(m);
}
