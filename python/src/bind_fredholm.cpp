// The Python bindings: Fredholm operator.
#include "common.hpp"

namespace hyperarm::python {

void init_fredholm(py::module_& m) {
  bind_result<FredholmSummary>(m, "FredholmSummary", D("FredholmSummary"));
  bind_result<FredholmSolution>(m, "FredholmSolution", D("FredholmSolution", "A gain g(s): callable, with its nodes and values"), false)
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
      .def_property_readonly("summary", &FredholmOperator::summary, "the factorisation's outcome and sizes")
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
}

}  // namespace hyperarm::python
