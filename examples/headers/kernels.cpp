// The opening example of hyperarm/kernels.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/kernels.hpp"

int main() {
  // example begin
  hyperarm::PlantCoefficients plant{.a = 1, .b = -0.5, .c = 3, .d = 1, .l = 1};
  hyperarm::ObserverTarget target{.cbar = -2, .theta = 0.5};
  auto ker = hyperarm::solve_observer_kernels(plant, target);
  double gain = ker.k01;                                // k1(l, l) - k0(l, l)
  hyperarm::KernelDerivatives d = ker.k1.at(0.2, 0.9);  // k1 and its derivatives at (s, z)
  // example end
  // k01 = C1 + (theta/2) mu l - C0 with mu = (c - cbar)/a = 5 (MATH.md §4).
  return std::abs(gain - 1.25) < 1e-12 && std::isfinite(d.k) ? 0 : 1;
}
