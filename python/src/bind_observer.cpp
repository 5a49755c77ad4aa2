// The Python bindings: observer design, spectra.
#include "common.hpp"

namespace hyperarm::python {

namespace {
// SpectrumResult: eigenvalues, abscissa, estimate.
void bind_spectrum_result(py::module_& m) {
  auto sr = outcome(py::class_<SpectrumResult>(m, "SpectrumResult", D("SpectrumResult")));
  sr
      .def_property_readonly("discretisation",
                             [](const SpectrumResult& s) { return to_string(s.discretisation); })
      .def_readonly("N", &SpectrumResult::N)
      .def_property_readonly("spatial", [](const SpectrumResult& s) { return as_array(s.spatial); })
      .def_property_readonly("eigenvalues", [](const SpectrumResult& s) { return as_array(s.eigenvalues); })
      .def_readonly("spectral_abscissa", &SpectrumResult::spectral_abscissa)
      .def_readonly("error_estimate", &SpectrumResult::error_estimate)
      .def(
          "slowest", [](const SpectrumResult& s, int m) { return as_array(slowest_modes(s.eigenvalues, m)); },
          py::arg("m"), "the m slowest eigenvalues (|Im| ascending, then Re descending)");
  add_repr(sr, "SpectrumResult", {"status", "discretisation", "N", "spectral_abscissa", "error_estimate"});
  pickle_members(sr, "SpectrumResult", &SpectrumResult::status, &SpectrumResult::message,
                 &SpectrumResult::discretisation, &SpectrumResult::N, &SpectrumResult::spatial,
                 &SpectrumResult::eigenvalues, &SpectrumResult::spectral_abscissa,
                 &SpectrumResult::error_estimate, &SpectrumResult::wall_time_s);
}
}  // namespace

void init_observer(py::module_& m) {
  outcome(py::class_<ObserverDesign>(m, "ObserverDesign", D("ObserverDesign", "Kernels k0, k1, boundary gains k00, k01 and gains k10(s), k11(s)")))
      .def_readonly("warnings", &ObserverDesign::warnings)
      .def_property_readonly("variant", [](const ObserverDesign& d) { return to_string(d.variant); })
      .def_readonly("plant", &ObserverDesign::plant)
      .def_readonly("target", &ObserverDesign::target)
      .def_property_readonly("k0", [](const ObserverDesign& d) { return d.kernels.k0; })
      .def_property_readonly("k1", [](const ObserverDesign& d) { return d.kernels.k1; })
      .def_readonly("k00", &ObserverDesign::k00)
      .def_readonly("k01", &ObserverDesign::k01)
      .def_readonly("k10", &ObserverDesign::k10)
      .def_readonly("k11", &ObserverDesign::k11)
      .def_readonly("condition_number", &ObserverDesign::condition_number)
      .def_readonly("residual", &ObserverDesign::residual)
      .def_readonly("equation_residual", &ObserverDesign::equation_residual)
      .def_readonly("predicted_decay_rate", &ObserverDesign::predicted_decay_rate)
      .def("__repr__", [](const ObserverDesign& d) {
        std::ostringstream s;
        s.precision(10);
        s << "ObserverDesign(status='" << to_string(d.status) << "', variant='" << to_string(d.variant)
          << "', k00=" << d.k00 << ", k01=" << d.k01 << ", predicted_decay_rate=" << d.predicted_decay_rate << ")";
        return s.str();
      });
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
