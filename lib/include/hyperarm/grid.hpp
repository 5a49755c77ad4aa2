// hyperarm/grid.hpp — the uniform grid on [0, l] and its second-difference operator, shared by
// the closed loop, the plant simulator and the spectral proof (one discretisation, written once).
//
// Example (examples/headers/grid.cpp, compiled and run by the tests):
//   const hyperarm::UniformGrid g = hyperarm::uniform_grid(1.0, 64);  // s_j = j h, trapezoid w_j
//   std::vector<Eigen::Triplet<double>> t;
//   hyperarm::add_neumann_laplacian(t, g, /*scale*/ 2.0);  // 2 L_h at rows/cols 0..N
#pragma once

#include <Eigen/Sparse>
#include <cmath>
#include <vector>

namespace hyperarm {

struct UniformGrid {
  int N = 0;              // intervals
  double h = 0.0;         // l / N
  std::vector<double> s;  // nodes s_j = j h, j = 0..N (s_N = l exactly)
  std::vector<double> w;  // trapezoid weights (h/2 at the ends, h inside)
  // Trapezoid L2 norm of nodal values v_j (v has at least N + 1 entries from `offset`).
  template <class V>
  [[nodiscard]] double norm(const V& v, int offset = 0) const {
    double acc = 0.0;
    for (int j = 0; j <= N; ++j) acc += w[j] * v[offset + j] * v[offset + j];
    return std::sqrt(acc);
  }
};

// Throws std::invalid_argument unless l > 0 and N >= 1.
UniformGrid uniform_grid(double l, int N);

// Adds scale * L_h at (row0 + j, col0 + k): L_h q_j = (q_{j-1} - 2 q_j + q_{j+1}) / h^2 on the
// nodes 0..N with the Neumann ghost nodes q_{-1} = q_1 and q_{N+1} = q_{N-1}. Robin conditions
// add their ghost-node terms to the first and last rows on top of it.
void add_neumann_laplacian(std::vector<Eigen::Triplet<double>>& triplets, const UniformGrid& grid,
                           double scale, int row0 = 0, int col0 = 0);

}  // namespace hyperarm
