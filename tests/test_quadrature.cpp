#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hyperarm/convergence.hpp"
#include "hyperarm/quadrature.hpp"

using namespace hyperarm;
constexpr double eps = std::numeric_limits<double>::epsilon();

TEST(GaussLegendre, ClosedFormNodesAndWeights) {
  auto g1 = gauss_legendre(1);
  EXPECT_EQ(g1.nodes[0], 0.0);
  EXPECT_EQ(g1.weights[0], 2.0);
  auto g2 = gauss_legendre(2);
  EXPECT_NEAR(g2.nodes[1], 1.0 / std::sqrt(3.0), 2 * eps);
  EXPECT_NEAR(g2.nodes[0], -1.0 / std::sqrt(3.0), 2 * eps);
  EXPECT_NEAR(g2.weights[0], 1.0, 2 * eps);
  auto g3 = gauss_legendre(3);
  EXPECT_EQ(g3.nodes[1], 0.0);
  EXPECT_NEAR(g3.nodes[2], std::sqrt(0.6), 2 * eps);
  EXPECT_NEAR(g3.weights[1], 8.0 / 9.0, 2 * eps);
  EXPECT_NEAR(g3.weights[2], 5.0 / 9.0, 2 * eps);
  auto g5 = gauss_legendre(5);
  const double x2 = std::sqrt(5.0 + 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
  EXPECT_NEAR(g5.nodes[4], x2, 2 * eps);
  EXPECT_NEAR(g5.weights[4], (322.0 - 13.0 * std::sqrt(70.0)) / 900.0, 4 * eps);
}

TEST(GaussLegendre, NodesAreRootsToAFewUlps) {
  // Refine each node by Newton in long double and compare: a few ulps for any n.
  for (int n : {7, 50, 200, 1000}) {
    auto g = gauss_legendre(n);
    for (int i = 0; i < n; ++i) {
      long double r = g.nodes[i];
      for (int it = 0; it < 3; ++it) {
        long double p0 = 1.0L, p1 = r;
        for (int k = 2; k <= n; ++k) {
          long double p2 = ((2.0L * k - 1.0L) * r * p1 - (k - 1.0L) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        long double dp = n * (r * p1 - p0) / (r * r - 1.0L);
        r -= p1 / dp;
      }
      const double ulp = std::max(std::abs(g.nodes[i]), 1e-3) * eps;
      EXPECT_LE(std::abs(static_cast<long double>(g.nodes[i]) - r), 4.0L * ulp) << "n=" << n << " i=" << i;
    }
  }
}

TEST(GaussLegendre, ExactForDegree2nMinus1) {
  for (int n : {1, 2, 5, 16, 40}) {
    auto g = gauss_legendre(n, 0.0, 1.0);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      const double I = g.integrate([k](double x) { return std::pow(x, k); });
      EXPECT_NEAR(I, 1.0 / (k + 1), 8 * n * eps) << "n=" << n << " k=" << k;
    }
    if (n <= 5) {  // and not exact for degree 2n (visible at small n)
      const double I = g.integrate([n](double x) { return std::pow(x, 2 * n); });
      EXPECT_GT(std::abs(I - 1.0 / (2 * n + 1)), 1e3 * eps) << n;
    }
  }
}

TEST(GaussLegendre, AnalyticIntegrandToMachinePrecision) {
  auto g = gauss_legendre(20, 0.0, 2.0);
  EXPECT_NEAR(g.integrate([](double x) { return std::exp(x); }), std::exp(2.0) - 1.0, 16 * eps);
}

TEST(ClenshawCurtis, WeightsAndExactness) {
  auto c2 = clenshaw_curtis(2);
  EXPECT_NEAR(c2.weights[0], 1.0 / 3.0, 2 * eps);
  EXPECT_NEAR(c2.weights[1], 4.0 / 3.0, 2 * eps);
  EXPECT_NEAR(c2.weights[2], 1.0 / 3.0, 2 * eps);
  for (int n : {4, 9, 32}) {
    auto c = clenshaw_curtis(n, -1.0, 3.0);
    EXPECT_EQ(c.nodes.front(), -1.0);
    EXPECT_EQ(c.nodes.back(), 3.0);
    for (int k = 0; k <= n; ++k) {
      const double exact = (std::pow(3.0, k + 1) - std::pow(-1.0, k + 1)) / (k + 1);
      const double I = c.integrate([k](double x) { return std::pow(x, k); });
      EXPECT_NEAR(I, exact, 64 * eps * std::pow(3.0, k + 1)) << n << " " << k;
    }
  }
}

TEST(CompositeTrapezoid, SecondOrderAndExactForLinear) {
  auto t = composite_trapezoid(7, 0.0, 2.0);
  EXPECT_NEAR(t.integrate([](double x) { return 3.0 * x - 1.0; }), 4.0, 8 * eps);
  ConvergenceStudy study("trapezoid exp");
  for (int n : {8, 16, 32, 64}) {
    auto r = composite_trapezoid(n, 0.0, 1.0);
    study.add(1.0 / n, n,
              std::abs(r.integrate([](double x) { return std::exp(x); }) - (std::exp(1.0) - 1.0)));
  }
  for (double p : study.observed_orders()) EXPECT_GE(p, 1.9);
}

TEST(Barycentric, ReproducesPolynomialsAndDerivatives) {
  auto poly = [](double x) { return 1.0 - 2.0 * x + 0.5 * x * x * x - 0.25 * std::pow(x, 7); };
  auto dpoly = [](double x) { return -2.0 + 1.5 * x * x - 1.75 * std::pow(x, 6); };
  for (bool cheb : {true, false}) {
    const int n = 9;
    std::vector<double> x =
        cheb ? chebyshev_lobatto_nodes(n, -1.0, 2.0) : gauss_legendre(n + 1, -1.0, 2.0).nodes;
    std::vector<double> f;
    for (double xi : x) f.push_back(poly(xi));
    BarycentricInterpolant p(x, f, cheb ? chebyshev_lobatto_weights(n) : std::vector<double>{});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 2.0);
    for (int i = 0; i < 50; ++i) {
      const double t = u(rng);
      EXPECT_NEAR(p(t), poly(t), 200 * eps) << t;
      EXPECT_NEAR(p.derivative(t), dpoly(t), 2000 * eps) << t;
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(p(x[i]), f[i]);
      EXPECT_NEAR(p.derivative(x[i] + 1e-13), dpoly(x[i] + 1e-13),
                  5000 * eps);  // next to a node: no cancellation
    }
  }
}

TEST(Barycentric, ChebyshevWeightsMatchGeneralFormula) {
  const int n = 12;
  auto x = chebyshev_lobatto_nodes(n);
  auto w = barycentric_weights(x);
  auto wc = chebyshev_lobatto_weights(n);
  const double scale = w[0] / wc[0];
  for (int k = 0; k <= n; ++k) EXPECT_NEAR(w[k], scale * wc[k], 1e3 * eps * std::abs(scale)) << k;
}

TEST(Barycentric, DifferentiationMatrixExactOnPolynomials) {
  const int n = 8;
  auto x = chebyshev_lobatto_nodes(n, 0.0, 1.0);
  auto D = differentiation_matrix(x, chebyshev_lobatto_weights(n));
  for (int i = 0; i <= n; ++i) {
    double s = 0.0;
    for (int j = 0; j <= n; ++j) s += D[i * (n + 1) + j] * std::pow(x[j], 5);
    EXPECT_NEAR(s, 5.0 * std::pow(x[i], 4), 1e3 * eps);
  }
}

TEST(ChebyshevSeries, ClenshawMatchesTheDefinition) {
  // T_j(u) = cos(j acos u) on [-1, 1], mapped to [a, b] = [0.5, 2].
  const std::vector<double> c{0.3, -1.2, 0.75, 0.0, 2.5e-3, -0.4};
  const ChebyshevSeries p(0.5, 2.0, c);
  for (int i = 0; i <= 40; ++i) {
    const double x = 0.5 + 1.5 * i / 40.0, u = (2.0 * x - 2.5) / 1.5;
    double ref = 0.0;
    for (std::size_t j = 0; j < c.size(); ++j)
      ref += c[j] * std::cos(j * std::acos(std::clamp(u, -1.0, 1.0)));
    EXPECT_NEAR(p(x), ref, 50 * eps) << x;
  }
  EXPECT_EQ(ChebyshevSeries()(0.3), 0.0);
  EXPECT_THROW(ChebyshevSeries(1.0, 1.0, {1.0}), std::invalid_argument);
}

TEST(ChebyshevSeries, AntiderivativeOfClosedForms) {
  // int_a^x exp = e^x - e^a (spectral), and a cubic's antiderivative: exact, chopped to degree 4.
  const ChebyshevSeries E = chebyshev_antiderivative([](double x) { return std::exp(x); }, -0.5, 1.5);
  const ChebyshevSeries P =
      chebyshev_antiderivative([](double x) { return 1.0 - 3.0 * x * x * x; }, 0.0, 2.0);
  for (int i = 0; i <= 50; ++i) {
    const double x = -0.5 + 2.0 * i / 50.0, y = 2.0 * i / 50.0;
    EXPECT_NEAR(E(x), std::exp(x) - std::exp(-0.5), 20 * eps * std::exp(1.5)) << x;
    EXPECT_NEAR(P(y), y - 0.75 * std::pow(y, 4), 100 * eps * 12.0) << y;
  }
  EXPECT_NEAR(E(-0.5), 0.0, 10 * eps);
  EXPECT_EQ(P.coefficients().size(), 5u);   // degree 4: the rest is rounding, chopped
  EXPECT_LT(E.coefficients().size(), 30u);  // exp on an interval of length 2: about 20 terms
}

TEST(Quadrature, InvalidArgumentsNameTheRule) {
  EXPECT_THROW(gauss_legendre(0), std::invalid_argument);
  EXPECT_THROW(gauss_legendre(4, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(clenshaw_curtis(0), std::invalid_argument);
  EXPECT_THROW(composite_trapezoid(3, 0.0, std::nan("")), std::invalid_argument);
  try {
    gauss_legendre(-2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n must be >= 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(barycentric_weights({0.0, 1.0, 1.0}), std::invalid_argument);
}
