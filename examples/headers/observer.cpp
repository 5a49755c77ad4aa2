// The opening example of hyperarm/observer.hpp, compiled and run by the tests.
#include <cmath>
#include <iostream>
#include "hyperarm/observer.hpp"

int main() {
  hyperarm::PlantCoefficients plant{.a = 1, .b = -0.5, .c = 3, .d = 1, .l = 1};
  // example begin
  auto design = hyperarm::design_observer(plant, {.cbar = -2, .theta = 0.5});
  if (!design.ok()) std::cerr << design.message;
  double g = design.k10(0.4);
  // example end
  return design.ok() && std::isfinite(g) && design.residual < 1e-12 ? 0 : 1;
}
