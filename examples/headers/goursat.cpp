// The opening example of hyperarm/goursat.hpp, compiled and run by the tests (the lines between
// the markers must equal the header's; tests/test_header_examples.cpp checks it).
#include <cmath>
#include "hyperarm/goursat.hpp"

int main() {
  // example begin
  hyperarm::GoursatProblem p;
  p.L = 1.0;
  p.lambda = hyperarm::Field2::constant(-5.0);
  p.h = hyperarm::Field1::affine(0.0, 2.5);  // h(x) = -lambda x / 2
  auto sol = hyperarm::solve_goursat(p, {.method = hyperarm::GoursatMethod::high_order});
  hyperarm::KernelValue v = sol.evaluate(0.7, 0.2);  // K, K_x, K_y
  // example end
  // The Bessel closed form of the same problem (MATH.md §4).
  auto exact = hyperarm::solve_goursat(p, {.method = hyperarm::GoursatMethod::exact});
  return sol.ok() && std::abs(v.K - exact.evaluate(0.7, 0.2).K) < 1e-10 ? 0 : 1;
}
