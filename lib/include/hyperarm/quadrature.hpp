/// @file
/// hyperarm/quadrature.hpp — quadrature rules and barycentric Lagrange interpolation.
///
/// The rules every other module builds on (kernel solvers, Fredholm solver, simulator):
///
/// Example (examples/headers/quadrature.cpp, compiled and run by the tests):
/// @code
///   auto gl = hyperarm::gauss_legendre(8, 0.0, 2.0);          // nodes and weights on [0, 2]
///   double I = gl.integrate([](double x) { return x * x; });  // 8/3 to a few ulps
///
///   std::vector<double> nodes = hyperarm::chebyshev_lobatto_nodes(16, 0, 1), values;
///   for (double x : nodes) values.push_back(std::sin(x));
///   hyperarm::BarycentricInterpolant p(nodes, values);
///   double v = p(0.3), dv = p.derivative(0.3);
/// @endcode
///
/// Nodes are returned in increasing order. Invalid arguments throw std::invalid_argument naming
/// the function, the field and the rule.
#pragma once

#include <functional>
#include <vector>

namespace hyperarm {

/// A quadrature rule: sum_i weights[i] f(nodes[i]) approximates the integral over [a, b].
struct QuadratureRule {
  std::vector<double> nodes;    ///< increasing
  std::vector<double> weights;  ///< same length as nodes
  double a = 0.0;               ///< lower end of the interval of integration
  double b = 0.0;               ///< upper end

  [[nodiscard]] std::size_t size() const { return nodes.size(); }  ///< the number of points
  /// sum_i weights[i] f(nodes[i]).
  [[nodiscard]] double integrate(const std::function<double(double)>& f) const;
  /// The same rule mapped affinely onto [a, b].
  [[nodiscard]] QuadratureRule mapped(double a, double b) const;
};

/// Gauss–Legendre rule with n >= 1 points on [a, b]: exact for polynomials of degree <= 2n - 1.
/// Nodes by Newton iteration on the three-term recurrence from asymptotic initial guesses,
/// symmetric by construction; accurate to a few ulps for any n.
QuadratureRule gauss_legendre(int n, double a = -1.0, double b = 1.0);

/// Clenshaw–Curtis rule with n + 1 points (the Chebyshev extreme points, n >= 1) on [a, b]:
/// exact for polynomials of degree <= n. Endpoints included.
QuadratureRule clenshaw_curtis(int n, double a = -1.0, double b = 1.0);

/// Composite trapezoid rule with n >= 1 equal panels (n + 1 points) on [a, b]. Second order.
QuadratureRule composite_trapezoid(int n, double a = -1.0, double b = 1.0);

/// Legendre polynomial P_n(x) and its derivative by the three-term recurrence.
void legendre_p(int n, double x, double& p, double& dp);

/// Chebyshev extreme (Gauss–Lobatto) points x_k = (a+b)/2 - (b-a)/2 cos(k pi / n), k = 0..n,
/// increasing, endpoints exact. n >= 1.
std::vector<double> chebyshev_lobatto_nodes(int n, double a = -1.0, double b = 1.0);

/// Barycentric weights for arbitrary distinct nodes (O(n^2)), scaled to max |w| = 1.
std::vector<double> barycentric_weights(const std::vector<double>& nodes);
/// Barycentric weights of the Chebyshev extreme points (closed form: (-1)^k, halved at the ends).
std::vector<double> chebyshev_lobatto_weights(int n);

/// Barycentric Lagrange interpolation (second, "true" form): stable for Chebyshev-like nodes.
class BarycentricInterpolant {
 public:
  BarycentricInterpolant() = default;  ///< empty
  /// nodes distinct; values.size() == nodes.size(); weights empty = compute them.
  BarycentricInterpolant(std::vector<double> nodes, std::vector<double> values,
                         std::vector<double> weights = {});

  [[nodiscard]] double operator()(double x) const;  ///< the interpolant at x (exact at the nodes)
  [[nodiscard]] double derivative(double x) const;  ///< its derivative at x
  [[nodiscard]] const std::vector<double>& nodes() const { return x_; }    ///< the nodes
  [[nodiscard]] const std::vector<double>& values() const { return f_; }   ///< the values at the nodes
  [[nodiscard]] const std::vector<double>& weights() const { return w_; }  ///< the barycentric weights

  /// Lagrange basis values l_j(x) (and, when dl != nullptr, l_j'(x)), written to l[0..n].
  /// Exact at nodes (l_j(x_i) = delta_ij).
  void basis(double x, double* l, double* dl = nullptr) const;

 private:
  std::vector<double> x_, f_, w_;
};

/// Lagrange basis values l_j(x) for given nodes and barycentric weights (free function form,
/// used where the interpolant's values change but its nodes do not).
void barycentric_basis(const std::vector<double>& nodes, const std::vector<double>& weights, double x,
                       double* l, double* dl = nullptr);

/// Chebyshev coefficients c_0..c_n of the interpolant through values f_k at the increasing Lobatto
/// points x_k = -cos(k pi / n) (n >= 1): p(x) = sum c_j T_j(x) on [-1, 1] (O(n^2)).
std::vector<double> chebyshev_coefficients(const std::vector<double>& f);
/// The values at the same points of int_{-1}^{x_k} p, times half_length (the integral over [a, x]
/// of a function sampled at chebyshev_lobatto_nodes(n, a, b), with half_length = (b - a) / 2):
/// exact for the interpolant, spectrally accurate for smooth functions.
std::vector<double> chebyshev_cumulative_integral(const std::vector<double>& f, double half_length);
/// A Chebyshev series p(x) = sum_j c_j T_j(u), u = (2x - a - b) / (b - a), on [a, b], evaluated by
/// Clenshaw's recurrence (one multiply-add a coefficient, no division).
class ChebyshevSeries {
 public:
  ChebyshevSeries() = default;  ///< p = 0 on [-1, 1]
  /// a < b; coefficients c_0, c_1, ... (empty = the zero series).
  ChebyshevSeries(double a, double b, std::vector<double> coefficients);
  [[nodiscard]] double operator()(double x) const;                              ///< p(x)
  [[nodiscard]] const std::vector<double>& coefficients() const { return c_; }  ///< c_0, c_1, ...
  [[nodiscard]] double a() const { return a_; }                                 ///< the interval's left end
  [[nodiscard]] double b() const { return b_; }                                 ///< the interval's right end

 private:
  double a_ = -1.0, b_ = 1.0;
  std::vector<double> c_{0.0};
};

/// F(x) = int_a^x fn on [a, b], integrating the degree-n Chebyshev interpolant of fn (n + 1
/// evaluations) exactly; the series is chopped where its tail sums to below rounding.
ChebyshevSeries chebyshev_antiderivative(const std::function<double(double)>& fn, double a, double b,
                                         int n = 64);

/// Differentiation matrix D (row-major, n x n) with (D f)_i = p'(x_i) for the interpolant p.
std::vector<double> differentiation_matrix(const std::vector<double>& nodes,
                                           const std::vector<double>& weights);

}  // namespace hyperarm
