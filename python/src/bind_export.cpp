// The Python bindings: the design as a discrete-time controller (export.hpp).
#include "common.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/schedule.hpp"

namespace hyperarm::python {

// The closed-loop check and the sampled loop's robustness.
namespace {
// A Python step(u) -> torque as a ControllerStep (empty for None), holding the GIL while it runs.
ControllerStep python_step(const py::object& step, int inputs) {
  if (step.is_none()) return {};
  std::shared_ptr<py::function> held = hold(step.cast<py::function>());
  return [held, inputs](const double* u) {
    py::gil_scoped_acquire acquire;
    py::array_t<double> a(inputs);
    std::copy(u, u + inputs, a.mutable_data());
    return (*held)(a).cast<double>();
  };
}
// A stop for a long call with the GIL released: true once Python has a pending signal (Ctrl-C),
// whose exception raise_if_interrupted() then raises.
struct Interruption {
  std::shared_ptr<bool> seen = std::make_shared<bool>(false);
  [[nodiscard]] std::function<bool()> stop() const {
    return [seen = seen] {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) *seen = true;
      return *seen;
    };
  }
  void raise_if_interrupted() const {
    if (*seen) throw py::error_already_set();
  }
};
}  // namespace

void bind_state(py::module_& m) {
  py::class_<ControllerState>(m, "ControllerState", D("ControllerState"))
      .def(py::init<const DiscreteController&>(), py::arg("controller"))
      .def("reset", &ControllerState::reset, "back to the initial state")
      .def(
          "step",
          [](ControllerState& s, const py::handle& u) {
            const std::vector<double> v = real_vector(u, "u");
            const int m = s.controller().inputs();
            if (static_cast<int>(v.size()) != m)
              throw FieldError("u", "must hold the controller's " + std::to_string(m) + " readings, got " +
                                        std::to_string(v.size()));
            return s.step(v.data());
          },
          py::arg("u"), "one sample: the readings in, the torque to apply until the next sample out")
      .def_property_readonly("state", [](const ControllerState& s) { return as_array(s.state()); }, "x")
      .def_property_readonly("computed", &ControllerState::computed, "the last step's law torque (before the delay)")
      .def_property_readonly("rejected", &ControllerState::rejected, "samples whose readings were not finite");
}

void bind_check(py::module_& m) {
  bind_result<ControllerRun>(m, "ControllerRun", D("ControllerRun"))
      .def_property_readonly("relative_tip_error", &ControllerRun::relative_tip_error, "tip_error / tip_scale");
  bind_result<ControllerCheck>(m, "ControllerCheck", D("ControllerCheck"));
  m.attr("check_tolerance") = check_tolerance;
  def(
      m, "check_controller",
      [](const ClosedLoop& loop, const DiscreteController& c, double t_end, const py::object& step,
         double tolerance) {
        const ControllerStep fn = python_step(step, c.inputs());
        const Interruption interruption;
        ControllerCheck k;
        {
          py::gil_scoped_release release;
          k = check_controller(loop, c, t_end, fn, interruption.stop(), tolerance);
        }
        interruption.raise_if_interrupted();
        return k;
      },
      py::arg("loop"), py::arg("controller"), py::arg("t_end"), py::arg("step") = py::none(),
      py::arg("tolerance") = check_tolerance,
      "The exported controller beside the continuous design on a finer finite-difference plant, "
      "with the verdict (export --check without the compiler); step(u) -> torque replaces the recursion");
  def(
      m, "run_controller",
      [](const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop& plant, double t_end,
         const py::object& step) {
        const ControllerStep fn = python_step(step, c.inputs());
        const Interruption interruption;
        ControllerRun r;
        {
          py::gil_scoped_release release;
          r = run_controller(loop, c, plant, t_end, fn, interruption.stop());
        }
        interruption.raise_if_interrupted();
        return r;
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

// The scheduled design as one controller (schedule.hpp).
void bind_scheduled(py::module_& m) {
  bind_result<ScheduledController>(m, "ScheduledController", D("ScheduledController"), false)
      .def_property_readonly("order", &ScheduledController::order, "the shared state's size")
      .def_property_readonly("inputs", &ScheduledController::inputs, "2 or 3 sensors");
  def(
      m, "export_schedule",
      [](const SegmentSpec& spec, const ScheduleSpec& path, const py::kwargs& kw) {
        const ExportOptions o =
            options_from(kw, table_options<ExportOptions>(), ExportOptions{}, "export_schedule");
        try {
          py::gil_scoped_release release;
          return export_schedule(spec, path, o);
        } catch (const FieldError& e) {  // "export.order" is the keyword order
          throw FieldError(e.field.rfind("export.", 0) == 0 ? e.field.substr(7) : e.field, e.rest);
        }
      },
      py::arg("spec"), py::arg("path"),
      ("export_schedule(spec, path, " + defaults_of(table_options<ExportOptions>()) +
       ")\nThe design scheduled along path as one discrete-time controller whose step takes the path's "
       "parameter (order must be 0)")
          .c_str());
  py::class_<ScheduledControllerState>(m, "ScheduledControllerState", D("ScheduledControllerState"))
      .def(py::init<const ScheduledController&>(), py::arg("controller"))
      .def("reset", &ScheduledControllerState::reset, "back to the initial state")
      .def(
          "step",
          [](ScheduledControllerState& s, const py::handle& u, double p) {
            const std::vector<double> v = real_vector(u, "u");
            if (static_cast<int>(v.size()) != s.controller().inputs())
              throw FieldError("u", "must hold the controller's " + std::to_string(s.controller().inputs()) +
                                        " readings, got " + std::to_string(v.size()));
            return s.step(v.data(), p);
          },
          py::arg("u"), py::arg("p"),
          "one sample: the readings and the path's parameter in, the torque to apply until the next sample "
          "out")
      .def_property_readonly(
          "state", [](const ScheduledControllerState& s) { return as_array(s.state()); }, "w")
      .def_property_readonly("rejected", &ScheduledControllerState::rejected, "samples not taken");
  bind_result<ScheduleCheck>(m, "ScheduleCheck", D("ScheduleCheck"));
  def(
      m, "check_schedule",
      [](const SegmentSpec& spec, const ScheduleSpec& path, const ScheduledController& c,
         const SimulationOptions& o, const py::object& step, double tolerance) {
        ScheduledStep fn;
        if (!step.is_none()) {
          std::shared_ptr<py::function> held = hold(step.cast<py::function>());
          fn = [held, m = c.inputs()](const double* u, double p) {
            py::gil_scoped_acquire acquire;
            py::array_t<double> a(m);
            std::copy(u, u + m, a.mutable_data());
            return (*held)(a, p).cast<double>();
          };
        }
        py::gil_scoped_release release;
        return check_schedule(spec, path, c, o, fn, tolerance);
      },
      py::arg("spec"), py::arg("path"), py::arg("controller"), py::arg("options"),
      py::arg("step") = py::none(), py::arg("tolerance") = check_tolerance,
      "The scheduled controller at its period on the spec's plant along run_schedule's ramp, beside "
      "run_schedule; step(u, p) -> torque runs beside the recursion");
  def(
      m, "generate_c",
      [](const ScheduledController& c, const std::string& provenance, const std::string& name) {
        const GeneratedCode code = generate_c(c, provenance, name);
        return py::make_tuple(code.header, code.source);
      },
      py::arg("controller"), py::arg("provenance") = "", py::arg("name") = "hyperarm_scheduled",
      "(header, source): the scheduled controller as C99, <name>.h and <name>.c");
}

void init_export(py::module_& m) {
  bind_result<DiscreteController>(m, "DiscreteController", D("DiscreteController"), false)
      .def_property_readonly("order", &DiscreteController::order, "the state's size")
      .def_property_readonly("inputs", &DiscreteController::inputs, "2 or 3 sensors")
      .def_property_readonly("sample_period", [](const DiscreteController& c) { return c.options.sample_period; },
                             "options.sample_period")
      .def_property_readonly("method", [](const DiscreteController& c) { return to_string(c.options.method); },
                             "options.method")
      .def_property_readonly("delay_samples", [](const DiscreteController& c) { return c.options.delay_samples; },
                             "options.delay_samples")
      .def_property_readonly("precision", [](const DiscreteController& c) { return to_string(c.options.precision); },
                             "options.precision");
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
  bind_state(m);
  def(
      m, "generate_c",
      [](const DiscreteController& c, const std::string& provenance, const std::string& name) {
        const GeneratedCode code = generate_c(c, provenance, name);
        return py::make_tuple(code.header, code.source);
      },
      py::arg("controller"), py::arg("provenance") = "", py::arg("name") = "hyperarm_controller",
      "(header, source): the controller as C99, <name>.h and <name>.c");
  bind_scheduled(m);
}

}  // namespace hyperarm::python
