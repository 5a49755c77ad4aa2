// The opening example of hyperarm/taper.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>

#include "hyperarm/taper.hpp"

int main() {
  // example begin
  hyperarm::Taper cone{.law = hyperarm::TaperLaw::cone, .radius_ratio = 0.5};
  hyperarm::LiouvilleMap map = hyperarm::liouville_map(hyperarm::PlantCoefficients{}, cone);
  if (!map.ok()) throw std::runtime_error(map.message);
  double travel = map.L;                         // sigma(l)
  double reaction = map.reaction(0.5 * travel);  // c~ at the middle
  // example end
  // EI and I_rho both ~ r^4: the wave speed is the reference one (a = 1, l = 1: sigma(l) = 1); at
  // the middle r = 3/4, r' = -1/2 and c~ = c <r^4>/<r^2> / r^2 - 2 r'^2 / r^2 (MATH.md §12).
  const double mean2 = (1 - 0.125) / 1.5, mean4 = (1 - 1.0 / 32) / 2.5, r = 0.75;
  const double exact = 3.0 * (mean4 / mean2) / (r * r) - 2 * 0.25 / (r * r);
  return std::abs(travel - 1.0) < 1e-13 && std::abs(reaction - exact) < 1e-9 ? 0 : 1;
}
