// The Python bindings: the closed loop stepped from outside (hyperarm/arm.hpp), for laws and
// policies of one's own and the environments of hyperarm.env.
#include "common.hpp"
#include "hyperarm/arm.hpp"

namespace hyperarm::python {

namespace {
// The segments of an arm from a Scenario (its arm), one SegmentSpec, or a list of them.
std::vector<SegmentSpec> segments_from(const py::object& s) {
  if (py::isinstance<config::Scenario>(s)) {
    const auto& sc = s.cast<const config::Scenario&>();
    return sc.arm.empty() ? std::vector<SegmentSpec>{sc.segment} : sc.arm;
  }
  if (py::isinstance<SegmentSpec>(s)) return {s.cast<SegmentSpec>()};
  std::vector<SegmentSpec> out;
  for (const auto& x : s) {
    if (!py::isinstance<SegmentSpec>(x))
      throw std::invalid_argument("segments must be a Scenario, a SegmentSpec or a list of SegmentSpec");
    out.push_back(x.cast<SegmentSpec>());
  }
  return out;
}
// One torque per segment from a number or a 1-D array.
std::vector<double> torques_from(const py::handle& tau) {
  if (py::isinstance<py::float_>(tau) || py::isinstance<py::int_>(tau)) return {tau.cast<double>()};
  return real_vector(tau, "tau");
}
py::array_t<double> vec(const std::vector<double>& v) { return as_array(v); }
// The arm's backbone from its segments' profiles (closed_loop.hpp), for render().
void bind_backbone(py::module_& m) {
  def(
      m, "backbone",
      [](const std::vector<std::vector<double>>& profiles, const std::vector<double>& lengths) {
        return backbone(profiles, lengths);
      },
      py::arg("profiles"), py::arg("lengths"));
}
}  // namespace

void init_arm(py::module_& m) {
  py::class_<ArmSimulation, std::shared_ptr<ArmSimulation>> a(
      m, "ArmSimulation",
      D("ArmSimulation",
        "An arm stepped one sample period at a time under torques of one's own: "
        "ArmSimulation(scenario_or_segments, sample_period=0.01, dt=0.0); reset(seed); "
        "step(tau)"));
  a.def(py::init([](const py::object& segments, double sample_period, double dt) {
          const ArmOptions o{.sample_period = sample_period, .dt = dt};
          o.validate("");  // named as the keyword ("sample_period must be > 0")
          std::vector<SegmentSpec> segs = segments_from(segments);
          py::gil_scoped_release release;
          return std::make_shared<ArmSimulation>(std::move(segs), o);
        }),
        py::arg("segments"), py::arg("sample_period") = ArmOptions{}.sample_period,
        py::arg("dt") = ArmOptions{}.dt)
      .def_property_readonly("ok", &ArmSimulation::ok)
      .def_property_readonly("success", &ArmSimulation::ok)
      .def_property_readonly("status", [](const ArmSimulation& s) { return to_string(s.status()); })
      .def_property_readonly("message", &ArmSimulation::message)
      .def_property_readonly("segments", &ArmSimulation::segments)
      .def_property_readonly("t", &ArmSimulation::time)
      .def_property_readonly("periods", &ArmSimulation::periods)
      .def_property_readonly("sample_period",
                             [](const ArmSimulation& s) { return s.options().sample_period; })
      .def(
          "reset",
          [](ArmSimulation& s, unsigned long long seed, const py::object& q0) {
            std::vector<std::vector<double>> profiles;
            if (!q0.is_none())
              for (const auto& p : q0) profiles.push_back(real_vector(p, "q0[i]"));
            s.reset(seed, profiles);
          },
          py::arg("seed") = 1, py::arg("q0") = py::none(),
          "back to t = 0 (q0: one nodal profile per segment, at rest; None = the scenario's shape)")
      .def(
          "step", [](ArmSimulation& s, const py::object& tau) { s.step(torques_from(tau)); }, py::arg("tau"),
          "one sample period with tau[i] held on segment i")
      .def_property_readonly(
          "sensors",
          [](const ArmSimulation& s) {
            py::array_t<double> out({static_cast<py::ssize_t>(s.segments()), py::ssize_t{3}});
            auto o = out.mutable_unchecked<2>();
            for (int i = 0; i < s.segments(); ++i) {
              o(i, 0) = s.sensors()[i].y0;
              o(i, 1) = s.sensors()[i].yl;
              o(i, 2) = s.sensors()[i].yl_rate;
            }
            return out;
          },
          "(segments, 3): y0, yl and the tip rate of each segment at this sample")
      .def(
          "builtin_torques", [](const ArmSimulation& s) { return vec(s.builtin_torques()); },
          "the built-in law's torque of each segment at this sample")
      .def_property_readonly("applied_torques",
                             [](const ArmSimulation& s) { return vec(s.applied_torques()); })
      .def(
          "state", [](const ArmSimulation& s, int i) { return vec(s.state(i)); }, py::arg("i") = 0,
          "q(t, s_j) of segment i")
      .def(
          "velocity", [](const ArmSimulation& s, int i) { return vec(s.velocity(i)); }, py::arg("i") = 0)
      .def(
          "estimate", [](const ArmSimulation& s, int i) { return vec(s.estimate(i)); }, py::arg("i") = 0,
          "the observer's q^(t, s_j) of segment i")
      .def(
          "reference", [](const ArmSimulation& s, int i) { return vec(s.reference(i)); }, py::arg("i") = 0)
      .def(
          "weights", [](const ArmSimulation& s, int i) { return vec(s.loop(i).weights()); }, py::arg("i") = 0,
          "the quadrature weights of segment i's grid (its norms, the reward's)");
  a.def("__repr__", [](const ArmSimulation& s) {
    return "ArmSimulation(status='" + to_string(s.status()) + "', segments=" + std::to_string(s.segments()) +
           ", t=" + format_number(s.time()) + ", sample_period=" + format_number(s.options().sample_period) +
           ")";
  });
  bind_backbone(m);
}

}  // namespace hyperarm::python
