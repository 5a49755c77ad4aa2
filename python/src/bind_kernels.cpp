// The Python bindings: plant, targets, kernels.
#include "common.hpp"

namespace hyperarm::python {

void init_kernels(py::module_& m) {
  py::class_<PlantCoefficients> pc(m, "PlantCoefficients", D("PlantCoefficients", "q_tt = a q_ss + b q_t + c q on (0, l), q_s(t, l) = d tau"));
  pc.def(py::init([](double a, double b, double c, double d, double l) {
           PlantCoefficients p{.a = a, .b = b, .c = c, .d = d, .l = l};
           p.validate("");  // named as the keyword ("a must be > 0")
           return p;
         }),
         py::arg("a") = PlantCoefficients{}.a, py::arg("b") = PlantCoefficients{}.b, py::arg("c") = PlantCoefficients{}.c,
         py::arg("d") = PlantCoefficients{}.d, py::arg("l") = PlantCoefficients{}.l)
      .def_readwrite("a", &PlantCoefficients::a)
      .def_readwrite("b", &PlantCoefficients::b)
      .def_readwrite("c", &PlantCoefficients::c)
      .def_readwrite("d", &PlantCoefficients::d)
      .def_readwrite("l", &PlantCoefficients::l)
      .def("validate", &PlantCoefficients::validate, py::arg("prefix") = "plant")
      .def_static("from_physical", [](double EI, double I_rho, double b1, double c1, double l) {
        return PlantCoefficients::from_physical({.EI = EI, .I_rho = I_rho, .b1 = b1, .c1 = c1, .l = l});
      }, py::arg("EI") = PhysicalParameters{}.EI, py::arg("I_rho") = PhysicalParameters{}.I_rho,
         py::arg("b1") = PhysicalParameters{}.b1, py::arg("c1") = PhysicalParameters{}.c1, py::arg("l") = PhysicalParameters{}.l);
  add_repr(pc, "PlantCoefficients", {"a", "b", "c", "d", "l"});
  pickle_table(pc);

  py::class_<ObserverTarget> ot(m, "ObserverTarget", D("ObserverTarget"));
  ot.def(py::init([](double cbar, double theta, double C0, double C1, double damping) {
           ObserverTarget t{.cbar = cbar, .theta = theta, .C0 = C0, .C1 = C1, .damping = damping};
           t.validate("");
           return t;
         }),
         py::arg("cbar") = ObserverTarget{}.cbar, py::arg("theta") = ObserverTarget{}.theta,
         py::arg("C0") = ObserverTarget{}.C0, py::arg("C1") = ObserverTarget{}.C1,
         py::arg("damping") = ObserverTarget{}.damping)
      .def_readwrite("cbar", &ObserverTarget::cbar)
      .def_readwrite("theta", &ObserverTarget::theta)
      .def_readwrite("C0", &ObserverTarget::C0)
      .def_readwrite("C1", &ObserverTarget::C1)
      .def_readwrite("damping", &ObserverTarget::damping);
  add_repr(ot, "ObserverTarget", {"cbar", "theta", "C0", "C1", "damping"});
  pickle_table(ot);

  py::class_<TriangleKernel>(m, "TriangleKernel", D("TriangleKernel", "A kernel on its triangle in the plant's (s, z): k(s, z), k.at(s, z)"))
      .def_property_readonly("ok", &TriangleKernel::ok)
      .def_property_readonly("kind", [](const TriangleKernel& k) { return to_string(k.kind()); })
      .def_property_readonly("l", &TriangleKernel::l)
      .def_property_readonly("problem", &TriangleKernel::problem)
      .def_property_readonly("solution", &TriangleKernel::solution)
      .def("contains", &TriangleKernel::contains, py::arg("s"), py::arg("z"))
      .def("__call__", [](const TriangleKernel& k, const py::object& s, const py::object& z) {
        return map2([&k](double a, double b) { return k(a, b); }, s, z);
      }, py::arg("s"), py::arg("z"))
      .def("at", [](const TriangleKernel& k, double s, double z) {
        const KernelDerivatives d = k.at(s, z);
        return py::make_tuple(d.k, d.ks, d.kz);
      }, py::arg("s"), py::arg("z"), "(k, k_s, k_z)")
      .def("exact", [](const TriangleKernel& k, double s, double z) {
        const KernelDerivatives d = k.exact(s, z);
        return py::make_tuple(d.k, d.ks, d.kz);
      }, py::arg("s"), py::arg("z"), "(k, k_s, k_z) of the closed form (ValueError when there is none)");

  def(m, "observer_k0_problem", [](const PlantCoefficients& p, const ObserverTarget& t, const py::object& c) {
    return observer_k0_problem(p, t, profile_from(c, "c"));
  }, py::arg("plant"), py::arg("target"), py::arg("c") = py::none());
  def(m, "observer_k1_problem", [](const PlantCoefficients& p, const ObserverTarget& t, const py::object& c) {
    return observer_k1_problem(p, t, profile_from(c, "c"));
  }, py::arg("plant"), py::arg("target"), py::arg("c") = py::none());
  def(m, "controller_kappa_problem", [](const PlantCoefficients& p, double cbar_c, const py::object& c) {
    return controller_kappa_problem(p, cbar_c, profile_from(c, "c"));
  }, py::arg("plant"), py::arg("cbar_c"), py::arg("c") = py::none());
  def(m, "solve_controller_kernel", [](const PlantCoefficients& p, double cbar_c, const py::object& c, const py::kwargs& kw) {
    const GoursatOptions o = options_from(kw, goursat_option_fields(), GoursatOptions{}, "solve_controller_kernel");
    auto profile = profile_from(c, "c");
    py::gil_scoped_release release;
    return solve_controller_kernel(p, cbar_c, o, profile);
  }, py::arg("plant"), py::arg("cbar_c"), py::arg("c") = py::none());
}

}  // namespace hyperarm::python
