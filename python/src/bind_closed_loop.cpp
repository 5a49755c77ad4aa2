// The Python bindings: closed loop and simulation.
#include "common.hpp"

namespace hyperarm::python {

namespace {

// The law and the segment specification.
void bind_specs(py::module_& m) {
  bind_struct<ControllerSpec>(m, "ControllerSpec", D("ControllerSpec"));

  // The reference and the initial shapes are no fields (callables, and the reference's switch):
  // attributes of their own. Not pickled: a state without them would be incomplete.
  auto ss = bind_struct<SegmentSpec>(
      m, "SegmentSpec", D("SegmentSpec", "One segment: model, observer target and options, law, sensors, grid"), false);
  ss.def_property(
        "tip_angle",
        [](const SegmentSpec& s) -> py::object {
          return s.reference.active ? py::object(py::float_(s.reference.tip_angle)) : py::object(py::none());
        },
        [](SegmentSpec& s, const py::object& v) {
          s.reference.active = !v.is_none();
          s.reference.tip_angle = v.is_none() ? 0.0 : v.cast<double>();
        },
        "reference tip angle q^d(l) (None: regulate to 0)")
      .def_property(
          "initial_shape", [](const SegmentSpec& s) { return s.initial_shape; },
          [](SegmentSpec& s, const py::object& f) { s.initial_shape = profile_from(f, "initial_shape"); },
          "q(0, s) (None = 0)")
      .def_property(
          "initial_guess", [](const SegmentSpec& s) { return s.initial_guess; },
          [](SegmentSpec& s, const py::object& f) { s.initial_guess = profile_from(f, "initial_guess"); },
          "the observer's q^(0, s) (None = 0)");
  def(m, "default_scenario", &default_scenario);
}

// The closed loop and its spectrum.
void bind_loop(py::module_& m) {
  py::class_<ClosedLoop, std::shared_ptr<ClosedLoop>>(
      m, "ClosedLoop", D("ClosedLoop", "Plant + observer + law, semi-discrete: x' = M x + f"))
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
      .def_property_readonly(
          "tapered",
          [](const ClosedLoop& c) -> py::object { return c.tapered() ? py::cast(*c.tapered()) : py::none(); },
          "a tapered segment's design (TaperedDesign), None for a uniform one")
      .def_property_readonly(
          "equilibrium",
          [](const ClosedLoop& c) -> py::object {
            return c.equilibrium() ? py::cast(*c.equilibrium()) : py::none();
          },
          "a linearised design's equilibrium (NonlinearEquilibrium; controller.linearise = equilibrium), else None")
      .def_property_readonly("bias", [](const ClosedLoop& c) { return as_array(c.bias()); },
                             "the forcing no input carries: a linearised design's observer load (else 0)")
      .def_property_readonly("nonlinear", &ClosedLoop::nonlinear,
                             "the plant simulated is the sine-Gordon plant (plant.model = sine_gordon)")
      .def(
          "load", [](const ClosedLoop& c, const Eigen::VectorXd& x) { return as_array(c.load(x)); }, py::arg("x"),
          "the sine-Gordon plant's load beyond matrix(): x' = M x + f + load(x)")
      .def_property_readonly("size", &ClosedLoop::size)
      .def_property_readonly("grid", [](const ClosedLoop& c) { return as_array(c.grid()); })
      .def_property_readonly("weights", [](const ClosedLoop& c) { return as_array(c.weights()); })
      .def_property_readonly("reference", [](const ClosedLoop& c) { return as_array(c.reference()); })
      .def_property_readonly("reference_torque", &ClosedLoop::reference_torque)
      .def(
          "matrix", [](const ClosedLoop& c) { return as_matrix(Eigen::MatrixXd(c.matrix())); },
          "M as a dense array (size x size)")
      .def_property_readonly("forcing", [](const ClosedLoop& c) { return as_array(c.forcing()); })
      .def(
          "open_matrix", [](const ClosedLoop& c) { return as_matrix(Eigen::MatrixXd(c.open_matrix())); },
          "plant + observer with the sensors and the torque as inputs, dense (size x size)")
      .def_property_readonly("input_y", [](const ClosedLoop& c) { return as_matrix(c.input_y()); },
                             "B_y (size x 2): the sensors' entry into the observer")
      .def_property_readonly("input_tau", [](const ClosedLoop& c) { return as_array(c.input_tau()); },
                             "B_tau (size): the tip torque's entry into plant and observer")
      .def(
          "law",
          [](const ClosedLoop& c) {
            return py::make_tuple(as_array(Eigen::VectorXd(c.law_x().transpose())),
                                  as_array(Eigen::VectorXd(c.law_y().transpose())), c.law_offset());
          },
          "(K_x, K_y, tau_0): the law tau = K_x x + K_y y + tau_0, y = (q(0), q(l))")
      .def("initial_state", [](const ClosedLoop& c) { return as_array(c.initial_state()); })
      .def(
          "builtin_law",
          [](const ClosedLoop& c) {
            return PyLaw{c.builtin_law(), to_string(c.spec().controller.type)};
          },
          "the built-in law as a law of one's own: law(reading) -> torque (not saturated), to wrap");
  def(m, "closed_loop_spectrum", [](const ClosedLoop& c, int modes, double tolerance) {
    py::gil_scoped_release release;
    return closed_loop_spectrum(c, {.modes = modes, .tolerance = tolerance});
  }, py::arg("loop"), py::arg("modes") = SpectrumCheck{}.modes, py::arg("tolerance") = SpectrumCheck{}.tolerance);
  def(m, "closed_loop_target", [](const SegmentSpec& s, int modes) { return as_array(closed_loop_target(s, modes)); },
        py::arg("spec"), py::arg("modes"));
}

// The loop's steady state and the set-point study (set_point.hpp).
void bind_set_point(py::module_& m) {
  bind_result<LoopEquilibrium>(m, "LoopEquilibrium", D("LoopEquilibrium"));
  bind_result<SetPointRow>(m, "SetPointRow", D("SetPointRow"));
  bind_result<SetPointStudy>(m, "SetPointStudy", D("SetPointStudy"));
  def(
      m, "segment_weight", [](const SegmentSpec& s) { return segment_weight(s); }, py::arg("spec"),
      "the gravity spec's nonlinear plants carry (rod.gravity on the sine_gordon and rod models; none on the "
      "linear one), as nonlinear_equilibrium takes it");
  def(m, "loop_equilibrium", [](const ClosedLoop& c) {
    py::gil_scoped_release release;
    return loop_equilibrium(c);
  }, py::arg("loop"), "the loop's steady state on its plant (Newton) and its decay linearised there");
  def(m, "set_point_study",
      [](const SegmentSpec& s, const std::vector<double>& tips, const std::optional<SimulationOptions>& run) {
        py::gil_scoped_release release;
        return set_point_study(s, tips, run);
      },
      py::arg("spec"), py::arg("tips"), py::arg("run") = py::none(),
      "for each tip angle, the fixed design (controller.linearise = none) and the linearised one: steady "
      "tip error and decay kept on the spec's plant; with run (SimulationOptions), each loop simulated from "
      "the spec's initial state");
  bind_struct<ScheduleSpec>(m, "ScheduleSpec", D("ScheduleSpec"));
  bind_result<ScheduledRun>(m, "ScheduledRun", D("ScheduledRun"));
  def(m, "run_schedule",
      [](const SegmentSpec& s, const ScheduleSpec& path, const SimulationOptions& o) {
        py::gil_scoped_release release;
        return run_schedule(s, path, o);
      },
      py::arg("spec"), py::arg("path"), py::arg("options"),
      "the segment ramped along a path of set points by designs at its points, interpolated between them");
}

// The simulation and its result.
void bind_simulation(py::module_& m) {
  bind_result<TimeSample>(m, "TimeSample", D("TimeSample"));
  auto sim = bind_result<SimulationResult>(m, "SimulationResult", D("SimulationResult", "Time series as arrays, shapes, metrics"));
  add_columns(sim, &SimulationResult::series);
  sim.def_property_readonly("shape_times", [](const SimulationResult& r) {
        std::vector<double> t;
        for (const auto& s : r.shapes) t.push_back(s.first);
        return as_array(t);
      }, "the times of the shapes")
      .def_property_readonly("shapes", [](const SimulationResult& r) {
        const py::ssize_t n = r.shapes.empty() ? 0 : static_cast<py::ssize_t>(r.shapes[0].second.size());
        py::array_t<double> out({static_cast<py::ssize_t>(r.shapes.size()), n});
        auto o = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.shapes.size(); ++i)
          for (py::ssize_t j = 0; j < n; ++j) o(i, j) = r.shapes[i].second[j];
        return out;
      }, "(t, q(t, s_j)) as a matrix q(t_k, s_j): one row per shape time (shape_times), one column per grid node");
  def(
      m, "simulate",
      [](const ClosedLoop& loop, const py::kwargs& kw) {
        py::kwargs rest;
        py::object law = py::none();
        for (const auto& [k, v] : kw)
          if (std::string(py::str(k)) == "law")
            law = py::reinterpret_borrow<py::object>(v);
          else
            rest[k] = v;
        SimulationOptions o = options_from(rest, simulation_option_fields(), SimulationOptions{}, "simulate");
        if (!law.is_none()) o.law = user_law_from(law);
        o.validate();
        py::gil_scoped_release release;
        return simulate(loop, o);
      },
      py::arg("loop"),
      ("simulate(loop, law=None, " + defaults_of(simulation_option_fields()) +
       ")\nlaw: a law of one's own, law(reading) -> torque (reading: a LawReading with t, y = [y0, yl, "
       "tip rate], estimate, estimate_rate, state, rate), or loop.builtin_law(); evaluated once per sample "
       "period.\n"
       "Options: SimulationOptions (closed_loop.hpp).")
          .c_str());
}

}  // namespace

void init_closed_loop(py::module_& m) {
  bind_specs(m);
  bind_loop(m);
  bind_set_point(m);
  bind_simulation(m);
}

}  // namespace hyperarm::python
