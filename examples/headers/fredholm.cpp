// The opening example of hyperarm/fredholm.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>
#include "hyperarm/fredholm.hpp"

int main() {
  // example begin
  auto k0 = [](double s, double z) { return 0.5 * s * z; };    // K(s, z) below the diagonal (z < s)
  auto k1 = [](double s, double z) { return 0.2 * (s - z); };  // above it (z > s)
  double l = 1.0;
  hyperarm::FredholmOperator op(k0, k1, l, {.rule = hyperarm::FredholmRule::gauss_legendre, .nodes = 24});
  if (!op.ok()) throw std::runtime_error(op.summary().message);
  hyperarm::FredholmSolution g = op.solve([](double s) { return std::exp(s); });
  double v = g(0.3), res = g.residual;
  // example end
  // The defining equation at s = 0.3: v - int_0^l K(0.3, z) g(z) dz = exp(0.3), checked with an
  // independent composite Simpson rule on each side of the diagonal.
  auto simpson = [&](double a, double b, auto k) {
    const int n = 2000;
    double h = (b - a) / n, sum = 0;
    for (int i = 0; i <= n; ++i) {
      double z = a + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * k(0.3, z) * g(z);
    }
    return sum * h / 3;
  };
  double lhs = v - simpson(0.0, 0.3, k0) - simpson(0.3, l, k1);
  return res < 1e-13 && std::abs(lhs - std::exp(0.3)) < 1e-11 ? 0 : 1;
}
