#include "hyperarm/grid.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "hyperarm/rules.hpp"

namespace hyperarm {

UniformGrid uniform_grid(double l, int N) {
  Range::positive().check("l", l);
  SpaceGrid::intervals_range.check("N", N);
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

namespace {
// P_{N-1}(x) and P_N(x) by the three-term recurrence.
std::pair<double, double> legendre_pair(int N, double x) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= N; ++k) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return {p0, p1};
}
}  // namespace

void legendre_lobatto(int N, std::vector<double>& x, std::vector<double>& w) {
  if (N < 1) throw std::invalid_argument("legendre_lobatto: N must be >= 1, got " + std::to_string(N));
  x.assign(N + 1, 0.0);
  w.assign(N + 1, 0.0);
  for (int j = 0; j <= N; ++j) {
    double xj = -std::cos(M_PI * j / N), prev = 2.0;                   // Chebyshev-Lobatto start, increasing
    for (int it = 0; it < 100 && std::abs(xj - prev) > 1e-16; ++it) {  // Newton on (1 - x^2) P_N'(x)
      const auto [pm, pn] = legendre_pair(N, xj);
      prev = xj;
      xj = prev - (prev * pn - pm) / ((N + 1) * pn);
    }
    const double pn = legendre_pair(N, xj).second;
    x[j] = xj;
    w[j] = 2.0 / (N * (N + 1) * pn * pn);
  }
  x.front() = -1.0;
  x.back() = 1.0;
  for (int j = 0; j <= N / 2; ++j) {  // symmetry, exactly
    const double m = 0.5 * (x[N - j] - x[j]);
    x[j] = -m;
    x[N - j] = m;
    w[N - j] = w[j] = 0.5 * (w[j] + w[N - j]);
  }
}

SpaceGrid space_grid(SpaceScheme scheme, double l, int N) {
  SpaceGrid g;
  g.scheme = scheme;
  if (scheme == SpaceScheme::finite_difference) {
    const UniformGrid u = uniform_grid(l, N);
    g.N = N;
    g.l = l;
    g.h = u.h;
    g.s = u.s;
    g.w = u.w;
    return g;
  }
  Range::positive().check("l", l);
  SpaceGrid::degree_range.check("N", N);
  g.N = N;
  g.l = l;
  g.h = l / N;
  std::vector<double> x, wx;
  legendre_lobatto(N, x, wx);
  g.s.resize(N + 1);
  g.w.resize(N + 1);
  for (int j = 0; j <= N; ++j) {
    g.s[j] = 0.5 * l * (x[j] + 1.0);
    g.w[j] = 0.5 * l * wx[j];
  }
  g.s.front() = 0.0;
  g.s.back() = l;
  // D on [-1, 1]: D_ij = P_N(x_i) / (P_N(x_j) (x_i - x_j)); D_00 = -N(N+1)/4, D_NN = N(N+1)/4.
  std::vector<double> P(N + 1);
  for (int j = 0; j <= N; ++j)
    P[j] = std::sqrt(2.0 / (N * (N + 1) * wx[j])) * ((N - j) % 2 == 0 ? 1.0 : -1.0);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(N + 1, N + 1);
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j)
      if (i != j) D(i, j) = P[i] / (P[j] * (x[i] - x[j]));
  D(0, 0) = -0.25 * N * (N + 1);
  D(N, N) = 0.25 * N * (N + 1);
  D *= 2.0 / l;  // on [0, l]
  const Eigen::VectorXd W = Eigen::Map<const Eigen::VectorXd>(g.w.data(), N + 1);
  g.laplacian = -(W.cwiseInverse().asDiagonal() * (D.transpose() * W.asDiagonal() * D));
  g.derivative = std::move(D);
  return g;
}

void add_neumann_laplacian(std::vector<Eigen::Triplet<double>>& t, const SpaceGrid& g, double scale, int row0,
                           int col0) {
  if (g.scheme == SpaceScheme::finite_difference) {
    UniformGrid u;
    u.N = g.N;
    u.h = g.h;
    add_neumann_laplacian(t, u, scale, row0, col0);
    return;
  }
  for (int i = 0; i <= g.N; ++i)
    for (int j = 0; j <= g.N; ++j) t.emplace_back(row0 + i, col0 + j, scale * g.laplacian(i, j));
}

}  // namespace hyperarm

namespace hyperarm {

void add_profile_laplacian(std::vector<Eigen::Triplet<double>>& t, const SpaceGrid& g,
                           const std::function<double(double)>& e, const std::function<double(double)>& i,
                           double scale, int row0, int col0) {
  const int N = g.N;
  if (g.scheme == SpaceScheme::finite_difference) {
    const double r = scale / (g.h * g.h);
    for (int j = 0; j <= N; ++j) {
      const double ij = i(g.s[j]);
      const double left = j > 0 ? e(g.s[j] - 0.5 * g.h) : 0.0, right = j < N ? e(g.s[j] + 0.5 * g.h) : 0.0;
      const double half = (j == 0 || j == N) ? 2.0 : 1.0;  // the boundary half cells
      t.emplace_back(row0 + j, col0 + j, -half * (left + right) * r / ij);
      if (j > 0) t.emplace_back(row0 + j, col0 + j - 1, half * left * r / ij);
      if (j < N) t.emplace_back(row0 + j, col0 + j + 1, half * right * r / ij);
    }
    return;
  }
  Eigen::VectorXd E(N + 1), WI(N + 1), W(N + 1);
  for (int j = 0; j <= N; ++j) {
    E(j) = e(g.s[j]);
    W(j) = g.w[j];
    WI(j) = g.w[j] * i(g.s[j]);
  }
  const Eigen::MatrixXd& D = g.derivative;
  const Eigen::MatrixXd Lp =
      -(WI.cwiseInverse().asDiagonal() * (D.transpose() * W.cwiseProduct(E).asDiagonal() * D));
  for (int r = 0; r <= N; ++r)
    for (int c = 0; c <= N; ++c) t.emplace_back(row0 + r, col0 + c, scale * Lp(r, c));
}

}  // namespace hyperarm
