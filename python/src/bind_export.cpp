// The Python bindings: the design as a discrete-time controller (export.hpp).
#include "common.hpp"
#include "hyperarm/export.hpp"

namespace hyperarm::python {

void init_export(py::module_& m) {
  py::class_<DiscreteController> dc(m, "DiscreteController", D("DiscreteController"));
  dc.def_property_readonly("status", [](const DiscreteController& c) { return to_string(c.status); })
      .def_readonly("message", &DiscreteController::message)
      .def_property_readonly("ok", &DiscreteController::ok)
      .def_property_readonly("A", [](const DiscreteController& c) { return as_matrix(c.A); })
      .def_property_readonly("B", [](const DiscreteController& c) { return as_matrix(c.B); })
      .def_property_readonly("C", [](const DiscreteController& c) { return as_matrix(c.C); })
      .def_property_readonly("D", [](const DiscreteController& c) { return as_matrix(c.D); })
      .def_property_readonly("u_ref", [](const DiscreteController& c) { return as_array(c.u_ref); })
      .def_property_readonly("x0", [](const DiscreteController& c) { return as_array(c.x0); })
      .def_readonly("tau_ref", &DiscreteController::tau_ref)
      .def_readonly("tau_max", &DiscreteController::tau_max)
      .def_readonly("full_order", &DiscreteController::full_order)
      .def_readonly("dropped", &DiscreteController::dropped)
      .def_property_readonly("order", &DiscreteController::order)
      .def_property_readonly("inputs", &DiscreteController::inputs)
      .def_property_readonly("sample_period",
                             [](const DiscreteController& c) { return c.options.sample_period; })
      .def_property_readonly("method",
                             [](const DiscreteController& c) { return to_string(c.options.method); })
      .def_property_readonly("delay_samples",
                             [](const DiscreteController& c) { return c.options.delay_samples; })
      .def_property_readonly("precision",
                             [](const DiscreteController& c) { return to_string(c.options.precision); });
  add_repr(dc, "DiscreteController", {"status", "order", "inputs", "sample_period", "tau_ref"});
  def(
      m, "export_controller",
      [](const ClosedLoop& loop, const py::kwargs& kw) {
        const ExportOptions o =
            options_from(kw, table_options<ExportOptions>(), ExportOptions{}, "export_controller");
        try {
          py::gil_scoped_release release;
          return export_controller(loop, o);
        } catch (const FieldError& e) {  // "options.order" is the keyword order
          throw FieldError(e.field.rfind("options.", 0) == 0 ? e.field.substr(8) : e.field, e.rest);
        }
      },
      py::arg("loop"),
      ("export_controller(loop, " + defaults_of(table_options<ExportOptions>()) +
       ")\nThe design as a discrete-time controller (export.hpp); the scenario's keys: "
       "load_config(...).export_options")
          .c_str());
  def(
      m, "sampled_radius",
      [](const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop* plant) {
        py::gil_scoped_release release;
        return sampled_radius(loop, c, plant);
      },
      py::arg("loop"), py::arg("controller"), py::arg("plant") = nullptr,
      "The spectral radius of the sampled closed loop (below 1: stable); plant: another loop's plant");
  def(
      m, "generate_c",
      [](const DiscreteController& c, const std::string& provenance, const std::string& name) {
        const GeneratedCode code = generate_c(c, provenance, name);
        return py::make_tuple(code.header, code.source);
      },
      py::arg("controller"), py::arg("provenance") = "", py::arg("name") = "hyperarm_controller",
      "(header, source): the controller as C99, <name>.h and <name>.c");
}

}  // namespace hyperarm::python
