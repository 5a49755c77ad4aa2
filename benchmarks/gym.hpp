// PDEControlGym's reaction-diffusion kernel, for the benchmarks of the kernels (bench_kernels.cpp)
// and of a user's own program (installed/bench_installed.cpp): K_xx - K_yy = beta(y) K,
// K(x, 0) = 0, K(x, x) = -1/2 int_0^x beta, beta = 50 T_8(y), on the triangle of side 1.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "hyperarm/goursat.hpp"

namespace gym {

inline double chebyshev_T(int n, double y) { return std::cos(n * std::acos(std::clamp(y, -1.0, 1.0))); }

// lambda as a function of (x, y) (kind 0), as Field2::of_y (1), or of_y from 201 samples of beta (2).
inline hyperarm::GoursatProblem problem(int kind = 1) {
  using namespace hyperarm;
  GoursatProblem p;
  p.edge = EdgeCondition::dirichlet;
  const auto beta = [](double y) { return 50.0 * chebyshev_T(8, y); };
  if (kind == 0) p.lambda = Field2::function([beta](double, double y) { return beta(y); });
  if (kind == 1) p.lambda = Field2::of_y(beta);
  if (kind == 2) {
    std::vector<double> v;
    for (int i = 0; i <= 200; ++i) v.push_back(beta(i / 200.0));
    p.lambda = Field2::of_y(UniformSamples(v, 0.0, 1.0));
  }
  p.h = Field1::function([](double x) { return -25.0 * (chebyshev_T(9, x) / 9.0 - chebyshev_T(7, x) / 7.0); });
  return p;
}

// max |K - K_ref| / max |K_ref| on a 101-point lattice of the triangle, K_ref by high order at degree 40.
inline double error(const hyperarm::GoursatSolution& s) {
  using namespace hyperarm;
  static const GoursatSolution ref = solve_goursat(problem(1), {.method = GoursatMethod::high_order, .degree = 40});
  double e = 0.0, scale = 0.0;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= i; ++j) {
      e = std::max(e, std::abs(s(i / 100.0, j / 100.0) - ref(i / 100.0, j / 100.0)));
      scale = std::max(scale, std::abs(ref(i / 100.0, j / 100.0)));
    }
  return e / scale;
}

}  // namespace gym
