// The opening example of hyperarm/control.hpp, compiled and run by the tests.
#include <string>
#include "hyperarm/control.hpp"

int main() {
  // example begin
  const hyperarm::ControlLaw& law = hyperarm::control_law(hyperarm::ControllerType::output_feedback);
  bool solves_kappa = law.uses_kernel;  // true: the closed loop solves kappa for it
  std::string label = law.label;        // "backstepping output feedback (corrected observer)"
  // example end
  return solves_kappa && label == "backstepping output feedback (corrected observer)" ? 0 : 1;
}
