/// @file
/// hyperarm/grid.hpp — the grids on [0, l] and their Neumann Laplacians, shared by the closed loop,
/// the plant simulator and the spectral proof (one discretisation, written once): the uniform grid
/// with second differences and ghost nodes, and the Legendre–Gauss–Lobatto grid of a spectral
/// (Galerkin) discretisation of degree N.
///
/// Example (examples/headers/grid.cpp, compiled and run by the tests):
/// @code
///   const hyperarm::UniformGrid g = hyperarm::uniform_grid(1.0, 64);  // s_j = j h, trapezoid w_j
///   std::vector<Eigen::Triplet<double>> t;
///   hyperarm::add_neumann_laplacian(t, g, /*scale*/ 2.0);  // 2 L_h at rows/cols 0..N
/// @endcode
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cmath>
#include <functional>
#include <vector>

#include "hyperarm/names.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm {

/// A uniform grid of N intervals on [0, l] with trapezoid weights.
struct UniformGrid {
  int N = 0;              ///< intervals
  double h = 0.0;         ///< l / N
  std::vector<double> s;  ///< nodes s_j = j h, j = 0..N (s_N = l exactly)
  std::vector<double> w;  ///< trapezoid weights (h/2 at the ends, h inside)
  /// Trapezoid L2 norm of nodal values v_j (v has at least N + 1 entries from `offset`).
  template <class V>
  [[nodiscard]] double norm(const V& v, int offset = 0) const {
    double acc = 0.0;
    for (int j = 0; j <= N; ++j) acc += w[j] * v[offset + j] * v[offset + j];
    return std::sqrt(acc);
  }
};

/// Throws std::invalid_argument unless l > 0 and N >= 1.
UniformGrid uniform_grid(double l, int N);

/// Adds scale * L_h at (row0 + j, col0 + k): L_h q_j = (q_{j-1} - 2 q_j + q_{j+1}) / h^2 on the
/// nodes 0..N with the Neumann ghost nodes q_{-1} = q_1 and q_{N+1} = q_{N-1}. Robin conditions
/// add their ghost-node terms to the first and last rows on top of it.
void add_neumann_laplacian(std::vector<Eigen::Triplet<double>>& triplets, const UniformGrid& grid,
                           double scale, int row0 = 0, int col0 = 0);

/// How the closed loop discretises space (SegmentSpec::space).
enum class SpaceScheme {
  finite_difference,  ///< N intervals, second differences, ghost nodes: second order
  spectral,  ///< degree N on the Legendre–Gauss–Lobatto nodes, Galerkin with that quadrature: spectral
};
/// The names of SpaceScheme's values.
template <>
struct EnumNames<SpaceScheme> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{SpaceScheme::finite_difference, "finite_difference"},
                                    std::pair{SpaceScheme::spectral, "spectral"}};
};

/// Legendre–Gauss–Lobatto nodes x_0 = -1 < ... < x_N = 1 (N >= 1) and their weights.
void legendre_lobatto(int N, std::vector<double>& x, std::vector<double>& w);

/// The closed loop's grid: nodes s_0 = 0 < ... < s_N = l, quadrature weights w_j (trapezoid, or the
/// Lobatto weights) and the Neumann Laplacian L: for a field u with u_s(0) = g0, u_s(l) = gl,
///   u_ss at the nodes ~ L u + (gl / w_N) e_N - (g0 / w_0) e_0,
/// where finite differences give the ghost-node second difference (w_N = h / 2: the ghost-node
/// terms 2 gl / h) and the spectral grid gives the Galerkin form L = -W^{-1} D^T W D.
struct SpaceGrid {
  ///@{
  /// N: intervals (finite differences) or the polynomial degree (spectral), the one rule of each.
  static constexpr Range intervals_range = Range::count(1, 1e9), degree_range = Range::count(4, 400);
  ///@}
  SpaceScheme scheme = SpaceScheme::finite_difference;  ///< the discretisation
  int N = 0;                ///< intervals or degree
  double l = 0.0;           ///< the segment's length
  double h = 0.0;           ///< l / N (the spacing for finite differences)
  std::vector<double> s;    ///< the nodes s_j
  std::vector<double> w;    ///< the quadrature weights w_j
  Eigen::MatrixXd laplacian;  ///< spectral only (dense); finite differences build it from h
  Eigen::MatrixXd derivative;  ///< spectral only: the Lobatto differentiation matrix D on [0, l]
  [[nodiscard]] int nodes() const { return N + 1; }  ///< N + 1
  /// v / w_j at a boundary node j (0 or N): with finite differences 2 v / h exactly.
  [[nodiscard]] double boundary(double v, int j) const {
    return scheme == SpaceScheme::finite_difference ? 2.0 * v / h : v / w[j];
  }
  /// The quadrature L2 norm of nodal values v_j (v has at least N + 1 entries from `offset`).
  template <class V>
  [[nodiscard]] double norm(const V& v, int offset = 0) const {
    double acc = 0.0;
    for (int j = 0; j <= N; ++j) acc += w[j] * v[offset + j] * v[offset + j];
    return std::sqrt(acc);
  }
};

/// Throws FieldError ("l", "N") unless l > 0 and N is in intervals_range (degree_range, spectral).
SpaceGrid space_grid(SpaceScheme scheme, double l, int N);
/// Adds scale * L of `grid` at (row0 + j, col0 + k).
void add_neumann_laplacian(std::vector<Eigen::Triplet<double>>& triplets, const SpaceGrid& grid, double scale,
                           int row0 = 0, int col0 = 0);
/// Adds scale * L_p, the Neumann operator (1/i) (e u_s)_s of a tapered segment (MATH.md §12): for
/// finite differences the conservative form (1/i_j) (e_{j+1/2} (u_{j+1} - u_j) - e_{j-1/2} (u_j - u_{j-1})) / h^2
/// (the boundary half cells as the ghost nodes), for the spectral grid the weak form
/// -(W I)^{-1} D^T W E D with E, I the profiles at the nodes. `e(s)`, `i(s)`: the profiles (> 0).
void add_profile_laplacian(std::vector<Eigen::Triplet<double>>& triplets, const SpaceGrid& grid,
                           const std::function<double(double)>& e, const std::function<double(double)>& i,
                           double scale, int row0 = 0, int col0 = 0);

}  // namespace hyperarm
