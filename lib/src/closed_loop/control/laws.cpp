// The table of control laws: one row per law (control.hpp says how to add one).
#include <stdexcept>

#include "hyperarm/control.hpp"

namespace hyperarm {

const std::vector<ControlLaw>& control_laws() {
  static const std::vector<ControlLaw> laws = {
      {ControllerType::output_feedback, "backstepping output feedback (corrected observer)", true, true,
       ObserverVariant::corrected, build_output_feedback},
      {ControllerType::state_feedback, "backstepping state feedback (ideal, full state)", true, false,
       ObserverVariant::corrected, build_state_feedback},
      {ControllerType::paper, "paper: static law (4.14) + printed observer", false, false,
       ObserverVariant::paper, build_paper_law},
      {ControllerType::none, "no control", false, false, ObserverVariant::corrected, build_no_control},
  };
  return laws;
}

const ControlLaw& control_law(ControllerType type) {
  for (const auto& law : control_laws())
    if (law.type == type) return law;
  throw std::invalid_argument(member_name<ControllerSpec>("type") + ": no law is registered for '" +
                              to_string(type) + "'");
}

}  // namespace hyperarm
