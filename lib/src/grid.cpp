#include "hyperarm/grid.hpp"

#include <cmath>
#include <stdexcept>

#include "hyperarm/rules.hpp"

namespace hyperarm {

UniformGrid uniform_grid(double l, int N) {
  Range::positive().check("grid.l", l);
  if (N < 1) throw std::invalid_argument("grid.N must be >= 1, got " + std::to_string(N));
  UniformGrid g;
  g.N = N;
  g.h = l / N;
  g.s.resize(N + 1);
  g.w.assign(N + 1, g.h);
  for (int j = 0; j <= N; ++j) g.s[j] = j * g.h;
  g.s.back() = l;
  g.w.front() = g.w.back() = 0.5 * g.h;
  return g;
}

void add_neumann_laplacian(std::vector<Eigen::Triplet<double>>& t, const UniformGrid& g, double scale,
                           int row0, int col0) {
  const int N = g.N;
  const double r = scale / (g.h * g.h);
  for (int j = 0; j <= N; ++j) {
    t.emplace_back(row0 + j, col0 + j, -2.0 * r);
    if (j > 0) t.emplace_back(row0 + j, col0 + j - 1, j == N ? 2.0 * r : r);
    if (j < N) t.emplace_back(row0 + j, col0 + j + 1, j == 0 ? 2.0 * r : r);
  }
}

}  // namespace hyperarm
