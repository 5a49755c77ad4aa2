// The opening example of hyperarm/grid.hpp, compiled and run by the tests.
#include <cmath>
#include <vector>
#include "hyperarm/grid.hpp"

int main() {
  // example begin
  const hyperarm::UniformGrid g = hyperarm::uniform_grid(1.0, 64);  // s_j = j h, trapezoid w_j
  std::vector<Eigen::Triplet<double>> t;
  hyperarm::add_neumann_laplacian(t, g, /*scale*/ 2.0);  // 2 L_h at rows/cols 0..N
  // example end
  // L_h annihilates constants (Neumann) and the weights sum to l.
  Eigen::SparseMatrix<double> L(65, 65);
  L.setFromTriplets(t.begin(), t.end());
  double w = 0;
  for (double x : g.w) w += x;
  return (L * Eigen::VectorXd::Ones(65)).norm() < 1e-9 && std::abs(w - 1.0) < 1e-14 ? 0 : 1;
}
