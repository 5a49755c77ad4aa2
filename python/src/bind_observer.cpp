// The Python bindings: observer design, spectra.
#include "common.hpp"

namespace hyperarm::python {

namespace {
// SpectrumResult: eigenvalues, abscissa, estimate.
void bind_spectrum_result(py::module_& m) {
  bind_result<SpectrumResult>(m, "SpectrumResult", D("SpectrumResult"))
      .def(
          "slowest", [](const SpectrumResult& s, int m) { return as_array(slowest_modes(s.eigenvalues, m)); },
          py::arg("m"), "the m slowest eigenvalues (|Im| ascending, then Re descending)");
}
}  // namespace

void init_observer(py::module_& m) {
  bind_result<ObserverDesign>(m, "ObserverDesign", D("ObserverDesign", "Kernels k0, k1, boundary gains k00, k01 and gains k10(s), k11(s)"), false)
      .def_property_readonly("k0", [](const ObserverDesign& d) { return d.kernels.k0; }, "kernels.k0")
      .def_property_readonly("k1", [](const ObserverDesign& d) { return d.kernels.k1; }, "kernels.k1");
  m.def(
      "field_tables", &field_tables,
      "The field table of each options and spec struct: {struct: [{name, member, type, rule, choices, unit, "
      "help, library_only, tunable, default}, ...]} (hyperarm/fields.hpp).");
  def(m, "design_observer", [](const PlantCoefficients& p, const ObserverTarget& t, const py::object& c, const py::kwargs& kw) {
    const ObserverDesignOptions o = design_options_from(kw);
    auto profile = profile_from(c, "c");
    py::gil_scoped_release release;
    return design_observer(p, t, o, profile);
  }, py::arg("plant") = PlantCoefficients{}, py::arg("target") = ObserverTarget{}, py::arg("c") = py::none(),
     ("design_observer(plant, target, c=None, variant='" + to_string(ObserverDesignOptions{}.variant) +
      "', closed_form_kernels=" + (ObserverDesignOptions{}.closed_form_kernels ? "True" : "False") +
      ", gains_tolerance=" + std::string(py::repr(py::float_(ObserverDesignOptions{}.gains_tolerance))) + ", " +
      defaults_of(fredholm_option_fields()) + ", " +
      defaults_of(goursat_option_fields(), "kernel_", ObserverDesignOptions{}.kernel) +
      ")\nOptions: ObserverDesignOptions (observer.hpp); the Fredholm ones by name, the kernel ones "
      "prefixed kernel_.")
         .c_str());
  def(m, "target_spectrum", [](double a, double b, double cbar, double l, int modes) {
    return as_array(target_spectrum(a, b, cbar, l, modes));
  }, py::arg("a"), py::arg("b"), py::arg("cbar"), py::arg("l"), py::arg("modes"));
  def(m, "observer_target", [](const ObserverDesign& d, int modes) { return as_array(observer_target(d, modes)); },
        py::arg("design"), py::arg("modes"));

  bind_spectrum_result(m);
  const SpectrumOptions spectrum_defaults;
  def(m, "error_system_spectrum", [](const ObserverDesign& d, const std::string& discretisation, int N, int modes, double tolerance) {
    SpectrumOptions o{.discretisation = parse_enum<Discretisation>(discretisation, "discretisation"), .N = N,
                      .check = {.modes = modes, .tolerance = tolerance}};
    py::gil_scoped_release release;
    return error_system_spectrum(d, o);
  }, py::arg("design"), py::arg("discretisation") = to_string(spectrum_defaults.discretisation),
     py::arg("N") = spectrum_defaults.N, py::arg("modes") = spectrum_defaults.check.modes,
     py::arg("tolerance") = spectrum_defaults.check.tolerance,
     "Eigenvalues of the semi-discrete observer error system; modes > 0 estimates their error against N/2");
  def(m, "max_mode_error", [](const py::object& ev, const py::object& target, int m) {
    auto cv = [](const py::object& o) { return o.cast<std::vector<std::complex<double>>>(); };
    return max_mode_error(cv(ev), cv(target), m);
  }, py::arg("eigenvalues"), py::arg("target"), py::arg("m"));
}

}  // namespace hyperarm::python
