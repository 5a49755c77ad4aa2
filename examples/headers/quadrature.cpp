// The opening example of hyperarm/quadrature.hpp, compiled and run by the tests.
#include <cmath>
#include <vector>
#include "hyperarm/quadrature.hpp"

int main() {
  // example begin
  auto gl = hyperarm::gauss_legendre(8, 0.0, 2.0);          // nodes and weights on [0, 2]
  double I = gl.integrate([](double x) { return x * x; });  // 8/3 to a few ulps

  std::vector<double> nodes = hyperarm::chebyshev_lobatto_nodes(16, 0, 1), values;
  for (double x : nodes) values.push_back(std::sin(x));
  hyperarm::BarycentricInterpolant p(nodes, values);
  double v = p(0.3), dv = p.derivative(0.3);
  // example end
  bool ok = std::abs(I - 8.0 / 3.0) < 1e-14 && std::abs(v - std::sin(0.3)) < 1e-13 &&
            std::abs(dv - std::cos(0.3)) < 1e-11;
  return ok ? 0 : 1;
}
