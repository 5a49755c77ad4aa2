// The opening example of hyperarm/rod.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/rod.hpp"

int main() {
  // example begin
  hyperarm::RodParameters p;  // l = EI = I_rho = rho_A = 1, 40 elements, pinned base
  p.base = hyperarm::RodBase::clamped;
  const hyperarm::Rod rod(p);
  hyperarm::RodState x = rod.straight();
  const auto statics = rod.equilibrium(x, /*tip couple*/ 1.0);          // a circular arc: theta = s
  for (int k = 0; k < 100; ++k) rod.step(x, 1e-2, /*tip couple*/ 0.0);  // released: it swings
  // example end
  return statics.ok() && std::abs(rod.tip_angle(x, 0.0)) < 1.5 && x.t > 0.99 ? 0 : 1;
}
