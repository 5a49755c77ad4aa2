// The Python bindings: the design as a discrete-time controller (export.hpp).
#include "common.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/robustness.hpp"

namespace hyperarm::python {

// The closed-loop check and the sampled loop's robustness.
void bind_check(py::module_& m) {
  auto run = outcome(py::class_<ControllerRun>(m, "ControllerRun", D("ControllerRun")));
  for (auto [name, member] :
       {std::pair{"t", &ControllerRun::t}, std::pair{"tip", &ControllerRun::tip},
        std::pair{"tau", &ControllerRun::tau}, std::pair{"observer_error", &ControllerRun::observer_error},
        std::pair{"design_tip", &ControllerRun::design_tip},
        std::pair{"design_tau", &ControllerRun::design_tau},
        std::pair{"design_observer_error", &ControllerRun::design_observer_error}})
    run.def_property_readonly(name, [member](const ControllerRun& r) { return as_array(r.*member); });
  for (auto [name, member] :
       {std::pair{"tip_error", &ControllerRun::tip_error}, std::pair{"tip_scale", &ControllerRun::tip_scale},
        std::pair{"tau_error", &ControllerRun::tau_error},
        std::pair{"tau_rms_error", &ControllerRun::tau_rms_error},
        std::pair{"tau_scale", &ControllerRun::tau_scale},
        std::pair{"observer_error_gap", &ControllerRun::observer_error_gap},
        std::pair{"observer_error_rms_gap", &ControllerRun::observer_error_rms_gap},
        std::pair{"observer_error_scale", &ControllerRun::observer_error_scale},
        std::pair{"code_error", &ControllerRun::code_error}})
    run.def_readonly(name, member);
  run.def_readonly("saturated", &ControllerRun::saturated)
      .def_property_readonly("relative_tip_error", &ControllerRun::relative_tip_error);
  add_repr(run, "ControllerRun", {"status", "relative_tip_error", "tau_rms_error", "code_error"});
  def(
      m, "run_controller",
      [](const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop& plant, double t_end,
         const py::object& step) {
        ControllerStep fn;
        std::shared_ptr<py::function> held;
        if (!step.is_none()) {
          held = hold(step.cast<py::function>());
          fn = [held, m = c.inputs()](const double* u) {
            py::gil_scoped_acquire acquire;
            py::array_t<double> a(m);
            std::copy(u, u + m, a.mutable_data());
            return (*held)(a).cast<double>();
          };
        }
        py::gil_scoped_release release;
        return run_controller(loop, c, plant, t_end, fn);
      },
      py::arg("loop"), py::arg("controller"), py::arg("plant"), py::arg("t_end"),
      py::arg("step") = py::none(),
      "The exported controller in closed loop with plant's plant (exactly sampled) beside the continuous "
      "design on it; step(u) -> torque replaces the controller's recursion");
  def(
      m, "sampled_abscissa",
      [](const DiscreteController& c, const ClosedLoop& plant) {
        py::gil_scoped_release release;
        return sampled_abscissa(c, plant);
      },
      py::arg("controller"), py::arg("plant"), "log(rho) / T of the sampled loop with plant's plant");
  def(
      m, "sampled_robustness",
      [](const SegmentSpec& design, const DiscreteController& c, const py::kwargs& kw) {
        RobustnessOptions o =
            options_from(kw, robustness_option_fields(), RobustnessOptions{}, "sampled_robustness");
        o.validate();
        py::gil_scoped_release release;
        return std::make_shared<RobustnessAnalysis>(sampled_robustness(design, c, o));
      },
      py::arg("design"), py::arg("controller"),
      "The robustness analysis (radius, margins, map) of the exported controller's sampled loops");
}

void init_export(py::module_& m) {
  auto dc = outcome(py::class_<DiscreteController>(m, "DiscreteController", D("DiscreteController")));
  dc
      .def_property_readonly("A", [](const DiscreteController& c) { return as_matrix(c.A); })
      .def_property_readonly("B", [](const DiscreteController& c) { return as_matrix(c.B); })
      .def_property_readonly("C", [](const DiscreteController& c) { return as_matrix(c.C); })
      .def_property_readonly("D", [](const DiscreteController& c) { return as_matrix(c.D); })
      .def_property_readonly("u_ref", [](const DiscreteController& c) { return as_array(c.u_ref); })
      .def_property_readonly("x0", [](const DiscreteController& c) { return as_array(c.x0); })
      .def_property_readonly("x0_input", [](const DiscreteController& c) { return as_matrix(c.x0_input); })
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
  bind_check(m);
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
