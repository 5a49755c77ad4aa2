// Quick start (the README's): observer kernels of an unstable segment, checked against MATH.md.
#include <cmath>
#include <cstdio>
#include <hyperarm/kernels.hpp>

int main() {
  hyperarm::PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  hyperarm::ObserverTarget target{.cbar = -2.0, .theta = 0.5, .C0 = 0.0, .C1 = 0.0};

  auto ker = hyperarm::solve_observer_kernels(plant, target);  // spectral method by default
  if (!ker.ok()) {
    std::fprintf(stderr, "kernel solve failed: %s\n", ker.k1.solution().summary().message.c_str());
    return 1;
  }
  const double err = std::abs(ker.k1(0.25, 0.75) - ker.k1.exact(0.25, 0.75).k);
  std::printf("k00 = %.15g  k01 = %.15g  k1(0.25, 0.75) = %.15g  |error| = %.1e  (%.1f us)\n", ker.k00, ker.k01,
              ker.k1(0.25, 0.75), err, 1e6 * ker.k1.solution().summary().wall_time_s);
  // MATH.md: k01 = C1 + theta mu l / 2 - C0 with mu = (c - cbar)/a = 5.
  return (std::abs(ker.k01 - 1.25) < 1e-13 && err < 1e-12) ? 0 : 1;
}
