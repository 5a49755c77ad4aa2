// The opening example of hyperarm/manufactured.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/manufactured.hpp"

int main() {
  // example begin
  auto m = hyperarm::manufactured_goursat(hyperarm::EdgeCondition::neumann, 1.3);
  hyperarm::GoursatOptions opts{.method = hyperarm::GoursatMethod::marching, .grid = 64};
  auto sol = hyperarm::solve_goursat(m.problem, opts);
  double err = std::abs(sol(0.4, 0.1) - m.exact(0.4, 0.1).K);
  // example end
  return sol.ok() && err < 1e-3 ? 0 : 1;
}
