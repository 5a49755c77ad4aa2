#include "hyperarm/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hyperarm {
namespace {

void check_interval(const char* fn, double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || !(b > a)) {
    throw std::invalid_argument(std::string(fn) + ": interval [a, b] must be finite with b > a, got [" +
                                std::to_string(a) + ", " + std::to_string(b) + "]");
  }
}

void check_count(const char* fn, const char* field, int n, int min) {
  if (n < min) {
    throw std::invalid_argument(std::string(fn) + ": " + field + " must be >= " + std::to_string(min) +
                                ", got " + std::to_string(n));
  }
}

}  // namespace

double QuadratureRule::integrate(const std::function<double(double)>& f) const {
  double s = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i) s += weights[i] * f(nodes[i]);
  return s;
}

QuadratureRule QuadratureRule::mapped(double na, double nb) const {
  check_interval("QuadratureRule::mapped", na, nb);
  QuadratureRule r;
  r.a = na;
  r.b = nb;
  const double scale = (nb - na) / (b - a);
  r.nodes.resize(nodes.size());
  r.weights.resize(weights.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    r.nodes[i] = na + (nodes[i] - a) * scale;
    r.weights[i] = weights[i] * scale;
  }
  return r;
}

void legendre_p(int n, double x, double& p, double& dp) {
  double p0 = 1.0, p1 = x;
  if (n == 0) {
    p = 1.0;
    dp = 0.0;
    return;
  }
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p = p1;
  // P_n'(x) = n (x P_n - P_{n-1}) / (x^2 - 1); never called at x = +-1 by the rules below.
  dp = n * (x * p1 - p0) / (x * x - 1.0);
}

namespace {
QuadratureRule gauss_legendre_unit(int n) {
  std::vector<double> x(n), w(n);
  const int half = (n + 1) / 2;
  const double nn = n;
  for (int k = 1; k <= half; ++k) {
    // Tricomi's asymptotic initial guess for the k-th largest root.
    const double theta = std::numbers::pi * (k - 0.25) / (nn + 0.5);
    double r = std::cos(theta) * (1.0 - 1.0 / (8.0 * nn * nn) + 1.0 / (8.0 * nn * nn * nn));
    double p = 0.0, dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      legendre_p(n, r, p, dp);
      const double dr = p / dp;
      r -= dr;
      if (std::abs(dr) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(r)) break;
    }
    legendre_p(n, r, p, dp);
    const double wk = 2.0 / ((1.0 - r * r) * dp * dp);
    x[n - k] = r;
    x[k - 1] = -r;
    w[n - k] = wk;
    w[k - 1] = wk;
  }
  if (n % 2 == 1) x[n / 2] = 0.0;  // exact centre
  QuadratureRule rule;
  rule.nodes = std::move(x);
  rule.weights = std::move(w);
  rule.a = -1.0;
  rule.b = 1.0;
  return rule;
}
}  // namespace

QuadratureRule gauss_legendre(int n, double a, double b) {
  check_count("gauss_legendre", "n", n, 1);
  check_interval("gauss_legendre", a, b);
  // The rules on [-1, 1] are kept per thread (up to 512 points: at most ~2 MB), since designs and
  // modal evaluations ask for the same few sizes thousands of times.
  constexpr int kCached = 512;
  thread_local std::vector<QuadratureRule> cache(kCached + 1);
  if (n > kCached) {
    const QuadratureRule rule = gauss_legendre_unit(n);
    return (a == -1.0 && b == 1.0) ? rule : rule.mapped(a, b);
  }
  QuadratureRule& rule = cache[n];
  if (rule.nodes.empty()) rule = gauss_legendre_unit(n);
  return (a == -1.0 && b == 1.0) ? rule : rule.mapped(a, b);
}

std::vector<double> chebyshev_lobatto_nodes(int n, double a, double b) {
  check_count("chebyshev_lobatto_nodes", "n", n, 1);
  check_interval("chebyshev_lobatto_nodes", a, b);
  std::vector<double> x(n + 1);
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  for (int k = 0; k <= n; ++k) {
    // sin form keeps the symmetry exact: -cos(k pi/n) = sin(pi (2k - n) / (2n)).
    const double t = std::sin(std::numbers::pi * (2.0 * k - n) / (2.0 * n));
    x[k] = c + h * t;
  }
  x.front() = a;
  x.back() = b;
  return x;
}

QuadratureRule clenshaw_curtis(int n, double a, double b) {
  check_count("clenshaw_curtis", "n", n, 1);
  check_interval("clenshaw_curtis", a, b);
  QuadratureRule rule;
  rule.a = -1.0;
  rule.b = 1.0;
  rule.nodes = chebyshev_lobatto_nodes(n, -1.0, 1.0);
  rule.weights.assign(n + 1, 0.0);
  // Weights of x_k = cos(k pi / n) (Trefethen, Spectral Methods in MATLAB, clencurt);
  // the increasing ordering used here is symmetric, so the same weights apply.
  for (int k = 0; k <= n; ++k) {
    const double ck = (k == 0 || k == n) ? 1.0 : 2.0;
    double s = 0.0;
    for (int j = 1; j <= n / 2; ++j) {
      const double bj = (2 * j == n) ? 1.0 : 2.0;
      s += bj / (4.0 * j * j - 1.0) * std::cos(2.0 * j * k * std::numbers::pi / n);
    }
    rule.weights[k] = ck / n * (1.0 - s);
  }
  return (a == -1.0 && b == 1.0) ? rule : rule.mapped(a, b);
}

QuadratureRule composite_trapezoid(int n, double a, double b) {
  check_count("composite_trapezoid", "n", n, 1);
  check_interval("composite_trapezoid", a, b);
  QuadratureRule rule;
  rule.a = a;
  rule.b = b;
  rule.nodes.resize(n + 1);
  rule.weights.assign(n + 1, (b - a) / n);
  for (int k = 0; k <= n; ++k) rule.nodes[k] = a + (b - a) * k / n;
  rule.nodes.back() = b;
  rule.weights.front() *= 0.5;
  rule.weights.back() *= 0.5;
  return rule;
}

std::vector<double> barycentric_weights(const std::vector<double>& nodes) {
  const std::size_t n = nodes.size();
  if (n == 0) throw std::invalid_argument("barycentric_weights: nodes must not be empty");
  std::vector<double> w(n, 1.0);
  // Computed in log-magnitude form to avoid overflow for many nodes.
  std::vector<double> logw(n, 0.0);
  std::vector<int> sign(n, 1);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t k = 0; k < n; ++k) {
      if (k == j) continue;
      const double d = nodes[j] - nodes[k];
      if (d == 0.0) throw std::invalid_argument("barycentric_weights: nodes must be distinct");
      logw[j] -= std::log(std::abs(d));
      if (d < 0) sign[j] = -sign[j];
    }
  }
  const double mx = *std::max_element(logw.begin(), logw.end());
  for (std::size_t j = 0; j < n; ++j) w[j] = sign[j] * std::exp(logw[j] - mx);
  return w;
}

std::vector<double> chebyshev_lobatto_weights(int n) {
  check_count("chebyshev_lobatto_weights", "n", n, 1);
  std::vector<double> w(n + 1);
  // Nodes are increasing (x_k = -cos(k pi/n)); weights (-1)^(n-k), halved at the ends.
  for (int k = 0; k <= n; ++k) w[k] = ((n - k) % 2 == 0) ? 1.0 : -1.0;
  w.front() *= 0.5;
  w.back() *= 0.5;
  return w;
}

namespace {
// The index of the node nearest to t (the barycentric formulas treat it apart).
std::size_t nearest_node(const std::vector<double>& x, double t) {
  std::size_t i = 0;
  double best = std::abs(t - x[0]);
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double d = std::abs(t - x[k]);
    if (d < best) {
      best = d;
      i = k;
    }
  }
  return i;
}
}  // namespace

void barycentric_basis(const std::vector<double>& x, const std::vector<double>& w, double t, double* l,
                       double* dl) {
  const std::size_t n = x.size();
  // The nearest node is treated apart so that values and derivatives stay accurate as t
  // approaches it (no cancellation; exact Kronecker values at the node itself).
  const std::size_t i = nearest_node(x, t);
  const double delta = t - x[i];
  double sr = 0.0, s2r = 0.0;
  if (dl) {
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i) continue;
      const double dk = t - x[k];
      const double rk = w[k] / dk;
      l[k] = rk;  // temporarily r_k
      sr += rk;
      s2r += rk / dk;
    }
  } else {  // values only: one division a node
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i) continue;
      const double rk = w[k] / (t - x[k]);
      l[k] = rk;
      sr += rk;
    }
  }
  const double den = w[i] + delta * sr;
  if (dl) {
    const double common = (w[i] + delta * delta * s2r) / (den * den);
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i) continue;
      const double rk = l[k];
      const double lk = rk * delta / den;
      dl[k] = rk * common - lk / (t - x[k]);
    }
    const double li = w[i] / den;
    dl[i] = li * (delta * s2r - sr) / den;
  }
  const double scale = delta / den;
  l[i] = 0.0;
  for (std::size_t k = 0; k < n; ++k) l[k] *= scale;
  l[i] = w[i] / den;
}

BarycentricInterpolant::BarycentricInterpolant(std::vector<double> nodes, std::vector<double> values,
                                               std::vector<double> weights)
    : x_(std::move(nodes)), f_(std::move(values)), w_(std::move(weights)) {
  if (x_.empty()) throw std::invalid_argument("BarycentricInterpolant: nodes must not be empty");
  if (f_.size() != x_.size()) {
    throw std::invalid_argument("BarycentricInterpolant: values.size() must equal nodes.size()");
  }
  if (w_.empty()) w_ = barycentric_weights(x_);
  if (w_.size() != x_.size()) {
    throw std::invalid_argument("BarycentricInterpolant: weights.size() must equal nodes.size()");
  }
}

void BarycentricInterpolant::basis(double x, double* l, double* dl) const {
  barycentric_basis(x_, w_, x, l, dl);
}

double BarycentricInterpolant::operator()(double x) const {
  // The values-only form of barycentric_basis folded into one sum (no basis stored): with i the
  // nearest node and delta = x - x_i, p(x) = (w_i f_i + delta sum_k r_k f_k) / (w_i + delta sum_k r_k)
  // = f_i + delta (sum_k r_k (f_k - f_i)) / (w_i + delta sum_k r_k), r_k = w_k / (x - x_k) over k != i:
  // exact at the nodes.
  const std::size_t n = x_.size(), i = nearest_node(x_, x);
  const double delta = x - x_[i];
  double sr = 0.0, srf = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == i) continue;
    const double rk = w_[k] / (x - x_[k]);
    sr += rk;
    srf += rk * f_[k];
  }
  return f_[i] + delta * (srf - f_[i] * sr) / (w_[i] + delta * sr);
}

double BarycentricInterpolant::derivative(double x) const {
  std::vector<double> l(x_.size()), dl(x_.size());
  basis(x, l.data(), dl.data());
  double s = 0.0;
  for (std::size_t k = 0; k < x_.size(); ++k) s += dl[k] * f_[k];
  return s;
}

std::vector<double> differentiation_matrix(const std::vector<double>& x, const std::vector<double>& w) {
  const std::size_t n = x.size();
  std::vector<double> d(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double diag = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double v = (w[j] / w[i]) / (x[i] - x[j]);
      d[i * n + j] = v;
      diag -= v;  // rows of D annihilate constants
    }
    d[i * n + i] = diag;
  }
  return d;
}

std::vector<double> chebyshev_coefficients(const std::vector<double>& f) {
  const int n = static_cast<int>(f.size()) - 1;
  if (n < 1) throw std::invalid_argument("chebyshev_coefficients: needs at least two values");
  std::vector<double> c(n + 1, 0.0), cs(2 * n);  // cos(pi m / n), m mod 2n
  for (int m = 0; m < 2 * n; ++m) cs[m] = std::cos(M_PI * m / n);
  for (int j = 0; j <= n; ++j) {
    double acc = 0.0;
    for (int k = 0; k <= n; ++k) {
      double v = cs[(j * k) % (2 * n)] * f[k];
      if (k == 0 || k == n) v *= 0.5;
      acc += v;
    }
    c[j] = (2.0 / n) * acc * ((j % 2) ? -1.0 : 1.0);
    if (j == 0 || j == n) c[j] *= 0.5;
  }
  return c;
}

namespace {
// The coefficients of int_{-1}^u p for p = sum c_j T_j (one degree more, zero at u = -1):
// int T_0 = T_1, int T_1 = T_2 / 4, int T_j = T_{j+1} / (2 (j + 1)) - T_{j-1} / (2 (j - 1)).
std::vector<double> antiderivative_coefficients(const std::vector<double>& c) {
  const int n = static_cast<int>(c.size()) - 1;
  std::vector<double> C(n + 2, 0.0);
  for (int j = 0; j <= n; ++j) {
    if (j == 0) {
      C[1] += c[0];
    } else if (j == 1) {
      C[2] += 0.25 * c[1];
    } else {
      C[j + 1] += c[j] / (2.0 * (j + 1));
      C[j - 1] -= c[j] / (2.0 * (j - 1));
    }
  }
  double at_minus_one = 0.0;
  for (int j = 0; j <= n + 1; ++j) at_minus_one += C[j] * ((j % 2) ? -1.0 : 1.0);
  C[0] -= at_minus_one;
  return C;
}
}  // namespace

std::vector<double> chebyshev_cumulative_integral(const std::vector<double>& f, double half_length) {
  const int n = static_cast<int>(f.size()) - 1;
  const std::vector<double> C = antiderivative_coefficients(chebyshev_coefficients(f));
  std::vector<double> out(n + 1), cs(2 * n);  // cos(pi m / n), m mod 2n
  for (int m = 0; m < 2 * n; ++m) cs[m] = std::cos(M_PI * m / n);
  for (int k = 0; k <= n; ++k) {  // x_k = -cos(k pi / n) = cos((n - k) pi / n)
    double v = 0.0;
    for (int j = 0; j <= n + 1; ++j) v += C[j] * cs[(j * (n - k)) % (2 * n)];
    out[k] = half_length * v;
  }
  return out;
}

ChebyshevSeries::ChebyshevSeries(double a, double b, std::vector<double> coefficients)
    : a_(a), b_(b), c_(std::move(coefficients)) {
  if (!(b > a)) throw std::invalid_argument("ChebyshevSeries: needs a < b");
  if (c_.empty()) c_.push_back(0.0);
}

double ChebyshevSeries::operator()(double x) const {
  // Clenshaw's recurrence b_j = c_j + 2 u b_{j+1} - b_{j+2}; p = c_0 + u b_1 - b_2.
  const double u = (2.0 * x - a_ - b_) / (b_ - a_);
  double b1 = 0.0, b2 = 0.0;
  for (std::size_t j = c_.size() - 1; j >= 1; --j) {
    const double b0 = c_[j] + 2.0 * u * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  return c_[0] + u * b1 - b2;
}

ChebyshevSeries chebyshev_antiderivative(const std::function<double(double)>& fn, double a, double b, int n) {
  const std::vector<double> x = chebyshev_lobatto_nodes(n, a, b);
  std::vector<double> f(n + 1);
  for (int k = 0; k <= n; ++k) f[k] = fn(x[k]);
  std::vector<double> C = antiderivative_coefficients(chebyshev_coefficients(f));
  const double half_length = 0.5 * (b - a);
  double largest = 0.0;
  for (double& v : C) {
    v *= half_length;
    largest = std::max(largest, std::abs(v));
  }
  // Chop the tail whose sum (a bound on its contribution, |T_j| <= 1) is below rounding.
  double tail = 0.0;
  while (C.size() > 1 && tail + std::abs(C.back()) <= 1e-16 * largest) {
    tail += std::abs(C.back());
    C.pop_back();
  }
  return ChebyshevSeries(a, b, std::move(C));
}

}  // namespace hyperarm
