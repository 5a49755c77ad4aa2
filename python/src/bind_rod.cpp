// The Python bindings: the planar rod (rod.hpp), its cables, its bridge to the design model, and the
// exported controller on it (export.hpp).
#include <pybind11/eigen.h>

#include "common.hpp"
#include "hyperarm/rod.hpp"
#include "hyperarm/rod_validity.hpp"

namespace hyperarm::python {

namespace {

// A profile property of RodParameters: a callable f(s) or None (the C++ function evaluated back).
void profile_property(py::class_<RodParameters>& c, const char* name,
                      std::function<double(double)> RodParameters::*member, const char* doc) {
  c.def_property(
      name,
      [member](const RodParameters& p) -> py::object {
        if (!(p.*member)) return py::none();
        return py::cpp_function(p.*member);
      },
      [member, name](RodParameters& p, const py::object& f) { p.*member = profile_from(f, std::string("rod.") + name); },
      doc);
}

void bind_rod_parameters(py::module_& m) {
  auto c = bind_struct<RodParameters>(m, "RodParameters", D("RodParameters"));
  profile_property(c, "stiffness_profile", &RodParameters::stiffness_profile,
                   "f(s) > 0 multiplying EI, GA and EA along the rod, or None (1)");
  profile_property(c, "inertia_profile", &RodParameters::inertia_profile,
                   "f(s) > 0 multiplying I_rho and b1, or None (1)");
  profile_property(c, "mass_profile", &RodParameters::mass_profile,
                   "f(s) > 0 multiplying rho_A and c_t, or None (1)");
  c.def_property(
      "distributed_load",
      [](const RodParameters& p) -> py::object {
        if (!p.distributed_load) return py::none();
        return py::cpp_function([f = p.distributed_load](double s) { return Eigen::VectorXd(f(s)); });
      },
      [](RodParameters& p, const py::object& f) {
        if (f.is_none()) {
          p.distributed_load = nullptr;
          return;
        }
        if (!py::isinstance<py::function>(f))
          throw std::invalid_argument("rod.distributed_load must be a callable f(s) -> (f_x, f_y) or None");
        auto h = hold(f.cast<py::function>());
        p.distributed_load = [h](double s) {
          py::gil_scoped_acquire gil;
          const auto v = (*h)(s).cast<std::vector<double>>();
          if (v.size() != 2) throw std::invalid_argument("rod.distributed_load must return (f_x, f_y)");
          return Eigen::Vector2d(v[0], v[1]);
        };
      },
      "a dead load per length f(s) -> (f_x, f_y) in N/m beside gravity, or None");
}

void bind_rod_data(py::module_& m) {
  bind_rod_parameters(m);
  bind_struct<RodModel>(m, "RodModel", D("RodModel"));
  bind_result<RodRecord>(m, "RodRecord", D("RodRecord"));
  py::class_<JointDrive>(m, "JointDrive", D("JointDrive"))
      .def(py::init([](double couple, double a, double b) { return JointDrive{couple, a, b}; }),
           py::arg("couple") = 0.0, py::arg("cable_a") = 0.0, py::arg("cable_b") = 0.0)
      .def_readwrite("couple", &JointDrive::couple, "N m")
      .def_readwrite("cable_a", &JointDrive::cable_a, "N, >= 0")
      .def_readwrite("cable_b", &JointDrive::cable_b, "N, >= 0")
      .def("__repr__", [](const JointDrive& d) {
        return "JointDrive(couple=" + format_number(d.couple) + ", cable_a=" + format_number(d.cable_a) +
               ", cable_b=" + format_number(d.cable_b) + ")";
      });
  py::class_<RodInput>(m, "RodInput", D("RodInput"))
      .def(py::init<double, double, double>(), py::arg("tip_couple") = 0.0, py::arg("cable_a") = 0.0,
           py::arg("cable_b") = 0.0)
      .def(py::init<double>(), py::arg("tip_couple"))
      .def_readwrite("tip_couple", &RodInput::tip_couple, "N m")
      .def_readwrite("cable_a", &RodInput::cable_a, "N, >= 0")
      .def_readwrite("cable_b", &RodInput::cable_b, "N, >= 0")
      .def_readwrite("load", &RodInput::load,
                     "generalised forces on the entries of u held over the step (N at nodes, N m at angles); "
                     "empty = none")
      .def_readwrite("joints", &RodInput::joints,
                     "the drives of the segments below the tip, one per joint from the base (a list of "
                     "JointDrive; empty = none)")
      .def("__repr__", [](const RodInput& in) {
        return "RodInput(tip_couple=" + format_number(in.tip_couple) +
               ", cable_a=" + format_number(in.cable_a) + ", cable_b=" + format_number(in.cable_b) + ")";
      });
  py::implicitly_convertible<double, RodInput>();
  py::implicitly_convertible<int, RodInput>();
  py::class_<RodState>(m, "RodState", D("RodState"))
      .def(py::init<>())
      .def_readwrite("t", &RodState::t, "the time (s)")
      .def_readwrite("u", &RodState::u,
                     "positions (m) and angles (rad), interleaved: x0, y0, theta0, x1, ...")
      .def_readwrite("v", &RodState::v, "their rates");
  bind_result<RodStepResult>(m, "RodStepResult", D("RodStepResult"));
  bind_result<CableTensions>(m, "CableTensions", D("CableTensions"));
  bind_result<IdentifiedCoefficients>(m, "IdentifiedCoefficients", D("IdentifiedCoefficients"));
  bind_result<RodControllerRun>(m, "RodControllerRun", D("RodControllerRun"));
  bind_struct<RodValidityOptions>(m, "RodValidityOptions", D("RodValidityOptions"));
  bind_result<RodValidityPoint>(m, "RodValidityPoint", D("RodValidityPoint"));
  bind_result<RodValidity>(m, "RodValidity", D("RodValidity"));
}

void bind_rod_class(py::module_& m) {
  py::class_<Rod>(m, "Rod", D("Rod"))
      .def(py::init<const RodParameters&>(), py::arg("parameters") = RodParameters{})
      .def_property_readonly("parameters", &Rod::parameters, "the parameters it was built with")
      .def_property_readonly("elements", &Rod::elements, "N, the number of elements")
      .def_property_readonly("h", &Rod::h, "the element length l / N")
      .def_property_readonly("size", &Rod::size, "the size of u and v, 3 N + 2")
      .def_property_readonly("masses", &Rod::masses, "the lumped mass of each entry of u")
      .def_static("x_index", &Rod::x_index, py::arg("node"), "node i's x in u (y = x + 1)")
      .def_static("angle_index", &Rod::angle_index, py::arg("element"), "element e's angle in u")
      .def("straight", &Rod::straight, py::arg("angle") = 0.0, "the straight, unstrained rod at rest")
      .def(
          "from_angles",
          [](const Rod& r, const py::function& theta) {
            return r.from_angles([&theta](double s) { return theta(s).cast<double>(); });
          },
          py::arg("theta"), "the rod at rest with the angles theta(s) and an unstrained backbone")
      .def(
          "step",
          [](const Rod& r, RodState& x, double dt, const RodInput& in) {
            py::gil_scoped_release release;
            return r.step(x, dt, in);
          },
          py::arg("state"), py::arg("dt"), py::arg("input") = RodInput{},
          "one implicit step of dt with input held over it (state advanced in place, or left as it was)")
      .def(
          "equilibrium",
          [](const Rod& r, RodState& x, const RodInput& in, int load_steps) {
            py::gil_scoped_release release;
            return r.equilibrium(x, in, load_steps);
          },
          py::arg("state"), py::arg("input") = RodInput{}, py::arg("load_steps") = 1,
          "the static equilibrium under input from state (its u the first guess)")
      .def("energy", &Rod::energy, py::arg("state"), "kinetic, strain and the loads' potential energy")
      .def("base_angle", &Rod::base_angle, py::arg("state"), "the angle at s = 0")
      .def("tip_angle", &Rod::tip_angle, py::arg("state"), py::arg("input") = RodInput{},
           "the angle at s = l")
      .def_property_readonly("segments", &Rod::segments, "the number of segments in series")
      .def("joint_node", &Rod::joint_node, py::arg("k"), "the node at joint k")
      .def("joint_angle", &Rod::joint_angle, py::arg("state"), py::arg("k"), py::arg("input") = RodInput{},
           "the angle at joint k, with the jump of the moment its drive makes there")
      .def("segment_angles", &Rod::segment_angles, py::arg("state"), py::arg("k"),
           py::arg("input") = RodInput{}, "the angles at segment k's two ends")
      .def("self_intersects", &Rod::self_intersects, py::arg("state"),
           "whether two elements that do not share a node cross")
      .def(
          "node", [](const Rod& r, const RodState& x, int i) { return Eigen::VectorXd(r.node(x, i)); },
          py::arg("state"), py::arg("i"), "node i's position (x, y)")
      .def(
          "cable_lengths",
          [](const Rod& r, const RodState& x, int segment) { return Eigen::VectorXd(r.cable_lengths(x, segment)); },
          py::arg("state"), py::arg("segment") = -1, "segment's cables' lengths (a, b); -1: the last segment's");
  py::class_<RodStepper>(m, "RodStepper", D("RodStepper"))
      .def(py::init<const Rod&>(), py::arg("rod"), py::keep_alive<1, 2>())
      .def(
          "step",
          [](RodStepper& s, RodState& x, double dt, const RodInput& in) {
            py::gil_scoped_release release;
            return s.step(x, dt, in);
          },
          py::arg("state"), py::arg("dt"), py::arg("input") = RodInput{}, "as Rod.step, the Jacobian kept")
      .def_property_readonly("jacobians", &RodStepper::jacobians, "the Jacobians built so far");
}

void bind_rod_functions(py::module_& m) {
  def(m, "allocate_cables", &allocate_cables, py::arg("parameters"), py::arg("couple"),
      "a commanded couple as the two cables' tensions (pretension plus the difference, held in [0, F_max])");
  def(m, "design_coefficients", &design_coefficients, py::arg("parameters"),
      "the design model's a, b, c, d that the rod reduces to (no translational inertia, small angles)");
  def(m, "rod_parameters",
      py::overload_cast<const PlantCoefficients&, const RodModel&, const std::string&>(&rod_parameters),
      py::arg("plant"), py::arg("model") = RodModel{}, py::arg("prefix") = "rod",
      "the rod whose design model is plant, with what the model leaves out from model");
  def(m, "rod_parameters",
      py::overload_cast<const PlantCoefficients&, const RodModel&, const Taper&, const std::string&>(
          &rod_parameters),
      py::arg("plant"), py::arg("model"), py::arg("taper"), py::arg("prefix") = "rod",
      "the rod of a tapered segment: its profiles on EI, GA, EA, I_rho and rho_A, the foundation as the "
      "compression it linearises");
  def(
      m, "rod_validity",
      [](const SegmentSpec& design, const RodValidityOptions& o) {
        py::gil_scoped_release release;
        return rod_validity(design, o);
      },
      py::arg("design"), py::arg("options") = RodValidityOptions{},
      "where the design keeps its promise on the rod: its decay rate and set point against amplitude, mass "
      "ratio "
      "and gravity");
  def(
      m, "identify_coefficients",
      [](const RodParameters& p, double amplitude, double duration, double dt) {
        py::gil_scoped_release release;
        return identify_coefficients(p, amplitude, duration, dt);
      },
      py::arg("parameters"), py::arg("amplitude") = 1e-4, py::arg("duration") = 2.0, py::arg("dt") = 1e-3,
      "the design model's coefficients fitted to the rod's own small free and forced motion");
  def(
      m, "run_controller_on_rod",
      [](const DiscreteController& c, const Rod& rod, const RodState& x, double t_end, int substeps,
         double angle_limit) {
        py::gil_scoped_release release;
        return run_controller_on_rod(c, rod, x, t_end, substeps, angle_limit);
      },
      py::arg("controller"), py::arg("rod"), py::arg("state"), py::arg("t_end"), py::arg("substeps") = 1,
      py::arg("angle_limit") = 2.0 * 3.141592653589793,
      "the exported controller at its sample period on the rod: its end angles the readings, its torque the "
      "tip couple");
}

}  // namespace

void init_rod_data(py::module_& m) { bind_rod_data(m); }

void init_rod(py::module_& m) {
  bind_rod_class(m);
  bind_rod_functions(m);
}

}  // namespace hyperarm::python
