// The opening example of hyperarm/closed_loop.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>
#include "hyperarm/closed_loop.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec spec;       // plant, observer target, controller, reference, ...
  spec.true_plant = spec.plant;     // the plant simulated (here: the model itself)
  spec.N = 48;                      // grid intervals
  hyperarm::ClosedLoop loop(spec);  // designs, the law's feedback, the operator
  if (!loop.ok()) throw std::runtime_error(loop.message());
  auto sim = hyperarm::simulate(loop, {.t_end = 10.0, .dt = 0.01});
  auto eig = hyperarm::closed_loop_spectrum(loop);  // eig.spectral_abscissa = b/2 = -0.25
  // example end
  return sim.ok() && eig.ok() && std::abs(eig.spectral_abscissa + 0.25) < 1e-3 ? 0 : 1;
}
