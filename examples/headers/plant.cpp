// The opening example of hyperarm/plant.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/plant.hpp"

int main() {
  // example begin
  auto p =
      hyperarm::PlantCoefficients::from_physical({.EI = 2.0, .I_rho = 0.5, .b1 = 0.2, .c1 = -1.0, .l = 1.0});
  auto ref = hyperarm::reachable_reference(p, /*tip angle*/ 0.3);  // MATH.md §6
  // example end
  // a = EI / I_rho, b = -b1 / I_rho, c = -c1 / I_rho, d = 1 / EI; the reference reaches the tip angle.
  bool coefficients = p.a == 4.0 && p.b == -0.4 && p.c == 2.0 && p.d == 0.5;
  return coefficients && ref.ok() && std::abs(ref.tip_angle - 0.3) < 1e-14 ? 0 : 1;
}
