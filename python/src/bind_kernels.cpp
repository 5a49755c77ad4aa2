// The Python bindings: plant, targets, kernels.
#include "common.hpp"

namespace hyperarm::python {

void init_kernels(py::module_& m) {
  auto pc = bind_struct<PlantCoefficients>(
      m, "PlantCoefficients", D("PlantCoefficients", "q_tt = a q_ss + b q_t + c q on (0, l), q_s(t, l) = d tau"));
  pc.def_static(
      "from_physical",
      [](const py::kwargs& kw) {
        PhysicalParameters p;
        py::object self = py::cast(&p, py::return_value_policy::reference);
        for (const auto& [k, v] : kw) {
          if (!py::hasattr(py::type::of(self), py::str(k).cast<std::string>().c_str()))
            throw py::type_error("from_physical() got an unknown keyword '" + std::string(py::str(k)) +
                                 "' (EI, I_rho, b1, c1, l)");
          py::setattr(self, k, v);
        }
        return PlantCoefficients::from_physical(p);
      },
      ("from_physical(" + [] {
        std::string s;
        for (const auto& f : PhysicalParameters::fields())
          s += (s.empty() ? "" : ", ") + f.name + "=" + show_field(f, PhysicalParameters{});
        return s;
      }() + ")\n\nThe coefficients of physical parameters (PhysicalParameters' fields by keyword)").c_str());
  bind_struct<ObserverTarget>(m, "ObserverTarget", D("ObserverTarget"));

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
