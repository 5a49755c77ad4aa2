// The Python bindings: modal costs.
#include "common.hpp"

namespace hyperarm::python {

void init_modal(py::module_& m) {
  auto mc = outcome(py::class_<ModalCosts>(m, "ModalCosts", D("ModalCosts")));
  mc
      .def_readonly("ise", &ModalCosts::ise)
      .def_readonly("effort", &ModalCosts::effort)
      .def_readonly("observer_ise", &ModalCosts::observer_ise)
      .def_readonly("final_error", &ModalCosts::final_error)
      .def_readonly("max_abs_tau", &ModalCosts::max_abs_tau)
      .def_readonly("ise_error", &ModalCosts::ise_error)
      .def_readonly("effort_error", &ModalCosts::effort_error)
      .def_readonly("observer_error", &ModalCosts::observer_error)
      .def_readonly("spectral_abscissa", &ModalCosts::spectral_abscissa)
      .def_readonly("observer_modes", &ModalCosts::observer_modes)
      .def_readonly("controller_modes", &ModalCosts::controller_modes);
  add_repr(mc, "ModalCosts", {"status", "ise", "effort", "observer_ise", "ise_error", "effort_error", "observer_error"});
  pickle_members(mc, "ModalCosts", &ModalCosts::status, &ModalCosts::message, &ModalCosts::ise,
                 &ModalCosts::effort, &ModalCosts::observer_ise, &ModalCosts::final_error,
                 &ModalCosts::max_abs_tau, &ModalCosts::ise_error, &ModalCosts::effort_error,
                 &ModalCosts::observer_error, &ModalCosts::spectral_abscissa, &ModalCosts::observer_modes,
                 &ModalCosts::controller_modes, &ModalCosts::wall_time_s);
  def(m, "modal_costs", [](const ClosedLoop& loop, double t_end, const py::kwargs& kw) {
    const ModalOptions o = options_from(kw, modal_option_fields(), ModalOptions{}, "modal_costs");
    py::gil_scoped_release release;
    return modal_costs(loop, t_end, o);
  }, py::arg("loop"), py::arg("t_end"),
     ("modal_costs(loop, t_end, " + defaults_of(modal_option_fields()) + ")\nOptions: ModalOptions (modal.hpp).").c_str());
  def(m, "modal_inapplicability", &modal_inapplicability, py::arg("spec"));
}

}  // namespace hyperarm::python
