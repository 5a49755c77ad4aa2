// The Python bindings: tuning.
#include "common.hpp"

namespace hyperarm::python {

namespace {

// The tunable parameters, an evaluation, the tuning problem.
void bind_problem(py::module_& m) {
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
  pickle_members(par, "Parameter", &Parameter::name, &Parameter::lower, &Parameter::upper, &Parameter::start,
                 &Parameter::free);
  def(m, "tunable_parameters", &tunable_parameters);

  bind_result<Evaluation>(m, "Evaluation", D("Evaluation"))
      .def_property_readonly("terms", [](const Evaluation& e) {
        py::dict d;
        for (const auto& [k, v] : e.terms) d[py::str(k)] = v;
        return d;
      }, "objective components, for the record: {term: value}");

  // The design parameters and the perturbations are no fields (a list of Parameter, of triples).
  auto ts = bind_struct<TuningSpec>(
      m, "TuningSpec", D("TuningSpec", "What tune() minimises: base design, free parameters, weights, constraints"),
      false);
  ts.def(py::init([](const SegmentSpec& base, const std::vector<Parameter>& parameters, const py::kwargs& kw) {
           TuningSpec s;
           s.base = base;
           s.parameters = parameters;
           for (const auto& [k, v] : kw) py::setattr(py::cast(&s, py::return_value_policy::reference), k, v);
           s.validate("");
           return s;
         }),
         py::arg("base"), py::arg("parameters") = std::vector<Parameter>{},
         "TuningSpec(base, parameters, **fields): the start design, its free parameters and any field by keyword")
      .def_property(
          "parameters", [](const TuningSpec& s) { return s.parameters; },
          [](TuningSpec& s, const std::vector<Parameter>& v) { s.parameters = v; },
          "the design parameters (tunable_parameters()) and their bounds")
      .def_property(
          "perturbations", [](const TuningSpec& s) { return s.perturbations; },
          [](TuningSpec& s, const std::vector<std::array<double, 3>>& v) { s.perturbations = v; },
          "scale factors (> 0) of (a, b, c) of the true plant, one triple per plant");
}

// tune, multistart and one evaluation.
void bind_results(py::module_& m) {
  bind_result<TuningResult>(m, "TuningResult", D("TuningResult"), false)
      .def_property_readonly("status", [](const TuningResult& r) { return to_string(r.optimization.status); },
                             "optimization.status")
      .def_property_readonly("message", [](const TuningResult& r) { return r.optimization.message; },
                             "optimization.message")
      .def_property_readonly("ok", [](const TuningResult& r) { return is_success(r.optimization.status); },
                             "optimization.ok()")
      .def_property_readonly("history", [](const TuningResult& r) { return r.optimization.history; },
                             "optimization.history: every evaluation in order")
      .def_property_readonly("objectives", [](const TuningResult& r) {
        std::vector<double> v;
        for (const auto& e : r.optimization.history) v.push_back(e.objective);
        return as_array(v);
      }, "the history's objectives");
  def(m, "tune", [](const TuningSpec& spec, const py::kwargs& kw) {
    const OptimizerOptions o = options_from(kw, optimizer_option_fields(), OptimizerOptions{}, "tune");
    spec.validate();
    o.validate();
    py::gil_scoped_release release;
    return tune(spec, o);
  }, py::arg("spec"), ("tune(spec, " + defaults_of(optimizer_option_fields()) + ")\nOptions: OptimizerOptions (tuning.hpp).").c_str());
  bind_result<MultistartResult>(m, "MultistartResult", D("MultistartResult"), false);
  def(m, "tune_multistart", [](const TuningSpec& spec, int starts, const py::kwargs& kw) {
    const OptimizerOptions o = options_from(kw, optimizer_option_fields(), OptimizerOptions{}, "tune_multistart");
    spec.validate();
    o.validate();
    py::gil_scoped_release release;
    return tune_multistart(spec, o, starts);
  }, py::arg("spec"), py::arg("starts"),
     ("tune_multistart(spec, starts, " + defaults_of(optimizer_option_fields()) +
      ")\nStart 0 at the parameters' start, start k > 0 drawn from (seed, k); on spec.threads threads.").c_str());
  def(m, "evaluate_design", [](const TuningSpec& spec, const SegmentSpec& design) {
    py::gil_scoped_release release;
    return evaluate_design(spec, design);
  }, py::arg("spec"), py::arg("design"), "The tuning objective, its terms and constraints for one design");
}

}  // namespace

void init_tuning(py::module_& m) {
  bind_problem(m);
  bind_results(m);
}

}  // namespace hyperarm::python
