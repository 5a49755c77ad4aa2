// The Python bindings: modal costs.
#include "common.hpp"

namespace hyperarm::python {

void init_modal(py::module_& m) {
  bind_result<ModalCosts>(m, "ModalCosts", D("ModalCosts"));
  def(m, "modal_costs", [](const ClosedLoop& loop, double t_end, const py::kwargs& kw) {
    const ModalOptions o = options_from(kw, modal_option_fields(), ModalOptions{}, "modal_costs");
    py::gil_scoped_release release;
    return modal_costs(loop, t_end, o);
  }, py::arg("loop"), py::arg("t_end"),
     ("modal_costs(loop, t_end, " + defaults_of(modal_option_fields()) + ")\nOptions: ModalOptions (modal.hpp).").c_str());
  def(m, "modal_inapplicability", &modal_inapplicability, py::arg("spec"));
}

}  // namespace hyperarm::python
