// The opening example of hyperarm/export.hpp, compiled and run by the tests.
#include <stdexcept>
#include <string>

#include "hyperarm/export.hpp"

int main() {
  // example begin
  const hyperarm::ClosedLoop loop(hyperarm::default_scenario());
  const hyperarm::DiscreteController c = hyperarm::export_controller(loop, {.sample_period = 1e-3});
  if (!c.ok()) throw std::runtime_error(c.message);
  const double rho = hyperarm::sampled_radius(loop, c);          // < 1: the sampled loop is stable
  const hyperarm::GeneratedCode code = hyperarm::generate_c(c);  // hyperarm_controller.h and .c
  // example end
  // The default: the observer's 2 (12 + 1) states on the spectral grid of degree 12 and, for foh,
  // the last two readings; a stable sampled loop; the step function in the source.
  return c.order() == 2 * (12 + 1) + 2 && rho < 1.0 &&
                 code.source.find("hyperarm_controller_step") != std::string::npos
             ? 0
             : 1;
}
