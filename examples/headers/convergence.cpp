// The opening example of hyperarm/convergence.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/convergence.hpp"

int main() {
  auto max_error = [](int N) { return 3.0 / (double(N) * N); };  // an error that falls as h^2
  // example begin
  hyperarm::ConvergenceStudy study("marching, manufactured Neumann");
  for (int N : {16, 32, 64}) study.add(1.0 / N, N, max_error(N));
  double p = study.observed_orders().back();  // -> 2 for a second-order scheme
  // example end
  return std::abs(p - 2.0) < 1e-12 ? 0 : 1;
}
