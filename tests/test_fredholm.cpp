#include <gtest/gtest.h>

#include <cmath>

#include "hyperarm/convergence.hpp"
#include "hyperarm/fredholm.hpp"
#include "hyperarm/manufactured.hpp"
#include "hyperarm/quadrature.hpp"

using namespace hyperarm;

namespace {
// The manufactured problem of the library (closed-form right-hand side, jump on the diagonal).
const ManufacturedFredholm mf;
const double L = mf.l;
double lower(double s, double z) { return mf.lower(s, z); }
double upper(double s, double z) { return mf.upper(s, z); }
double gstar(double s) { return mf.solution(s); }
double fstar(double s) { return mf.rhs(s); }
double max_err(const FredholmSolution& g) {
  double e = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double s = L * i / 200.0;
    e = std::max(e, std::abs(g(s) - gstar(s)));
  }
  return e;
}
double node_err(const FredholmSolution& g) {
  double e = 0.0;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) e = std::max(e, std::abs(g.values[i] - gstar(g.nodes[i])));
  return e;
}
}  // namespace

TEST(Fredholm, GaussLegendreSplitReachesMachinePrecision) {
  for (int n : {16, 24, 32}) {
    FredholmOperator op(lower, upper, L, {.rule = FredholmRule::gauss_legendre, .nodes = n});
    ASSERT_TRUE(op.ok()) << op.summary().message;
    auto g = op.solve(fstar);
    EXPECT_LE(max_err(g), 1e-12) << n;
    EXPECT_LE(g.residual, 1e-14);
    EXPECT_GT(op.summary().condition_number, 1.0);
  }
}

TEST(Fredholm, ClenshawCurtisSplitIsSpectral) {
  FredholmOperator op(lower, upper, L, {.rule = FredholmRule::clenshaw_curtis, .nodes = 24});
  ASSERT_TRUE(op.ok());
  EXPECT_LE(max_err(op.solve(fstar)), 1e-12);
}

TEST(Fredholm, TrapezoidIsSecondOrder) {
  ConvergenceStudy st("trapezoid");
  for (int n : {16, 32, 64, 128}) {
    FredholmOperator op(lower, upper, L, {.rule = FredholmRule::trapezoid, .nodes = n});
    st.add(L / n, n, node_err(op.solve(fstar)));
  }
  for (double p : st.observed_orders()) EXPECT_GE(p, 1.9) << st.table();
}

TEST(Fredholm, IgnoringTheDiagonalIsFirstOrder) {
  // The reason for the split: a plain Gauss rule over [0, l] sees the jump and converges at order 1.
  ConvergenceStudy st("naive");
  for (int n : {16, 32, 64, 128}) {
    FredholmOperator op(lower, upper, L, {.rule = FredholmRule::naive, .nodes = n});
    st.add(L / n, n, node_err(op.solve(fstar)));
  }
  EXPECT_GE(st.fitted_order(), 0.9) << st.table();
  EXPECT_LE(st.fitted_order(), 1.3) << st.table();
  EXPECT_GT(st.rows().back().error, 1e-5) << st.table();
}

TEST(Fredholm, OneFactorisationManyUses) {
  FredholmOperator op(lower, upper, L, {.nodes = 20});
  ASSERT_TRUE(op.ok());
  // Forward and inverse transform are inverse to each other at the nodes.
  std::vector<double> w(op.nodes().size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = std::sin(3.0 * op.nodes()[i]) + 0.2;
  auto q = op.solve_values(w);
  auto back = op.apply(q.values);
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(back[i], w[i], 1e-14);
  // Resolvent kernel: R - K R = K column by column, i.e. (I - K) R(., z_j) = K(., z_j).
  const auto R = op.resolvent_kernel();
  const int n = static_cast<int>(op.nodes().size());
  for (int j : {0, 7, n - 1}) {
    std::vector<double> col(n), kcol(n);
    for (int i = 0; i < n; ++i) {
      col[i] = R[i * n + j];
      const double s = op.nodes()[i], z = op.nodes()[j];
      kcol[i] = s > z ? lower(s, z) : upper(s, z);
    }
    auto ap = op.apply(col);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(ap[i], kcol[i], 1e-13);
  }
}

// The adjoint equation g(z) - int K(s,z) g(s) ds = h(z), manufactured: h from a smooth g* by
// Gauss–Legendre split at s = z; the solve recovers g* at the nodes to near machine precision, and
// it is the transpose in the nodes' inner product (sum w g f = sum w h (I - K)^{-1} f for every f).
TEST(Fredholm, AdjointSolveRecoversTheAdjointEquationsSolution) {
  auto gs = [](double z) { return std::cos(1.3 * z) + z * z; };
  const QuadratureRule unit = gauss_legendre(64, 0.0, 1.0);
  auto h = [&](double z) {
    double v = gs(z);
    for (std::size_t k = 0; k < unit.size(); ++k) {
      const double s1 = z * unit.nodes[k], s2 = z + (L - z) * unit.nodes[k];
      v -= z * unit.weights[k] * upper(s1, z) * gs(s1);         // s < z: K(s, z) is above the diagonal
      v -= (L - z) * unit.weights[k] * lower(s2, z) * gs(s2);   // s > z: below it
    }
    return v;
  };
  for (FredholmRule rule : {FredholmRule::gauss_legendre})
    for (LinearBackend backend : {LinearBackend::dense_lu, LinearBackend::umfpack}) {
      const FredholmOperator op(lower, upper, L, {.rule = rule, .nodes = 24, .backend = backend});
      ASSERT_TRUE(op.ok());
      std::vector<double> hv, f;
      for (double z : op.nodes()) {
        hv.push_back(h(z));
        f.push_back(std::sin(3 * z) + 0.5);
      }
      const std::vector<double> g = op.solve_adjoint_values(hv);
      double err = 0;
      for (std::size_t i = 0; i < g.size(); ++i) err = std::max(err, std::abs(g[i] - gs(op.nodes()[i])));
      EXPECT_LT(err, 1e-11) << to_string(rule) << " " << to_string(backend);
      const FredholmSolution u = op.solve_values(f);
      double lhs = 0, rhs = 0;
      for (std::size_t i = 0; i < g.size(); ++i) {
        lhs += op.weights()[i] * g[i] * f[i];
        rhs += op.weights()[i] * hv[i] * u.values[i];
      }
      EXPECT_NEAR(lhs, rhs, 1e-13 * std::abs(rhs)) << to_string(rule);
    }
  const FredholmOperator op(lower, upper, L, {.nodes = 8});
  EXPECT_THROW((void)op.solve_adjoint_values(std::vector<double>(7, 0.0)), std::invalid_argument);
  // Clenshaw–Curtis integrates only degree n exactly: its transpose is not the adjoint (0.17 off here).
  const FredholmOperator cc(lower, upper, L, {.rule = FredholmRule::clenshaw_curtis, .nodes = 8});
  EXPECT_THROW((void)cc.solve_adjoint_values(std::vector<double>(9, 0.0)), std::invalid_argument);
}

TEST(Fredholm, DenseAndUmfpackAgree) {
  FredholmOperator d(lower, upper, L, {.nodes = 24, .backend = LinearBackend::dense_lu});
  FredholmOperator u(lower, upper, L, {.nodes = 24, .backend = LinearBackend::umfpack});
  ASSERT_TRUE(d.ok() && u.ok());
  EXPECT_EQ(u.summary().backend, LinearBackend::umfpack);
  auto gd = d.solve(fstar), gu = u.solve(fstar);
  for (std::size_t i = 0; i < gd.values.size(); ++i) EXPECT_NEAR(gd.values[i], gu.values[i], 1e-13);
  EXPECT_NEAR(std::log10(d.summary().condition_number), std::log10(u.summary().condition_number), 1.0);
}

TEST(Fredholm, SingularOperatorIsRefused) {
  // K = 1/l: (I - K) 1 = 0.
  auto one = [](double, double) { return 1.0 / L; };
  FredholmOperator op(one, one, L, {.nodes = 12});
  EXPECT_FALSE(op.ok());
  EXPECT_TRUE(op.summary().status == Status::singular ||
              op.summary().status == Status::ill_conditioned);
  EXPECT_FALSE(op.summary().message.empty());
  EXPECT_THROW((void)op.solve(fstar), std::logic_error);
  // A nearly singular one is refused by the condition limit.
  auto near = [](double, double) { return (1.0 - 1e-12) / L; };
  FredholmOperator op2(near, near, L, {.nodes = 12});
  EXPECT_EQ(op2.summary().status, Status::ill_conditioned) << op2.summary().message;
}

TEST(Fredholm, InvalidArguments) {
  EXPECT_THROW(FredholmOperator(lower, upper, -1.0), std::invalid_argument);
  EXPECT_THROW(FredholmOperator(lower, upper, L, {.nodes = 1}), std::invalid_argument);
  EXPECT_THROW(FredholmOperator(nullptr, upper, L), std::invalid_argument);
  EXPECT_THROW(parse_enum<FredholmRule>("simpson", "rule"), std::invalid_argument);
  auto bad = [](double s, double) { return s > 0.5 ? NAN : 0.0; };
  FredholmOperator op(bad, bad, L);
  EXPECT_EQ(op.summary().status, Status::not_finite);
}
