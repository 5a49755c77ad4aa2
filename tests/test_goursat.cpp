#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "hyperarm/convergence.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/manufactured.hpp"

using namespace hyperarm;
constexpr double eps = std::numeric_limits<double>::epsilon();

namespace {
GoursatProblem bessel_problem(double lambda, EdgeCondition edge, double alpha, double beta, double L = 1.0) {
  GoursatProblem p;
  p.L = L;
  p.edge = edge;
  p.lambda = Field2::constant(lambda);
  p.h = Field1::affine(alpha, beta);
  return p;
}
double exact_error(const GoursatSolution& s, const GoursatProblem& p, double* derr = nullptr) {
  return max_error(
      s, [&p](double x, double y) { return closed_form(p, x, y); }, p.L, 40, derr);
}
}  // namespace

// ---- closed forms: their defining equations ----
TEST(ClosedForm, SeriesMatchesBesselFunctions) {
  for (double w : {0.3, 2.0, 9.0, 15.5}) {
    const double rho = 2 * std::sqrt(w);
    EXPECT_NEAR(bessel_series(0, w), std::cyl_bessel_i(0.0, rho), 8 * eps * std::cyl_bessel_i(0.0, rho));
    EXPECT_NEAR(bessel_series(1, w), 2 * std::cyl_bessel_i(1.0, rho) / rho, 8 * eps * bessel_series(1, w));
    EXPECT_NEAR(bessel_series(0, -w), std::cyl_bessel_j(0.0, rho), 64 * eps);
    EXPECT_NEAR(bessel_series(1, -w), 2 * std::cyl_bessel_j(1.0, rho) / rho, 64 * eps);
    EXPECT_NEAR(bessel_series(2, -w), 4 * std::cyl_bessel_j(2.0, rho) / (rho * rho), 64 * eps);
  }
  // Either side of the switch from the series to the library Bessel functions at |w| = 16.
  for (double w : {16.0, 16.5, 40.0}) {
    const double rho = 2 * std::sqrt(w);
    EXPECT_NEAR(bessel_series(1, w), 2 * std::cyl_bessel_i(1.0, rho) / rho, 16 * eps * bessel_series(1, w));
    EXPECT_NEAR(bessel_series(1, -w), 2 * std::cyl_bessel_j(1.0, rho) / rho, 64 * eps);
  }
}

TEST(ClosedForm, RemovableSingularityWithoutLossOfDigits) {
  // I1(rho)/rho -> 1/2 as rho -> 0: S_1(w) = 1 + w/2 + ..., exact to the last digit.
  for (double w : {1e-300, 1e-20, 1e-10, -1e-10}) {
    EXPECT_EQ(bessel_series(0, w), 1.0 + w);
    EXPECT_NEAR(bessel_series(1, w), 1.0 + w / 2, eps);
  }
  // K_lambda on the diagonal (rho = 0) equals h(x) = -lambda x / 2 exactly.
  for (double lam : {-7.0, 4.0}) {
    const double x = 0.37;
    EXPECT_EQ(-0.5 * lam * closed_form_Q(lam, x, x).K, -0.5 * lam * x);
  }
}

TEST(ClosedForm, SatisfiesPdeAndBoundaryConditions) {
  // Fourth-order central differences of the closed forms: residual of K_xx - K_yy - lambda K.
  for (double lam : {-6.0, 0.0, 5.0}) {
    for (int which = 0; which < 3; ++which) {
      auto K = [&](double x, double y) {
        return which == 0   ? closed_form_P(lam, x, y).K
               : which == 1 ? closed_form_Q(lam, x, y).K
                            : closed_form_D(lam, x, y).K;
      };
      const double d = 1e-3;
      for (auto [x, y] : {std::pair{0.6, 0.2}, std::pair{0.9, 0.5}, std::pair{0.35, 0.1}}) {
        auto d2 = [&](double dx, double dy) {
          return (-K(x + 2 * dx, y + 2 * dy) + 16 * K(x + dx, y + dy) - 30 * K(x, y) +
                  16 * K(x - dx, y - dy) - K(x - 2 * dx, y - 2 * dy)) /
                 (12 * d * d);
        };
        EXPECT_NEAR(d2(d, 0) - d2(0, d), lam * K(x, y), 1e-6) << lam << " " << which;
      }
      for (double x : {0.2, 0.8}) {
        if (which == 0)
          EXPECT_NEAR(K(x, x), 1.0, 4 * eps);
        else
          EXPECT_NEAR(K(x, x), x, 4 * eps);
        if (which == 2)
          EXPECT_EQ(K(x, 0.0), 0.0);
        else
          EXPECT_EQ(which == 0 ? closed_form_P(lam, x, 0.0).Ky : closed_form_Q(lam, x, 0.0).Ky, 0.0);
      }
    }
  }
}

// ---- the four methods against the closed forms ----
TEST(Goursat, HighOrderReachesClosedFormsTo1e12) {
  for (double lam : {-10.0, -3.0, 0.0, 4.0, 12.0})
    for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
      auto p = bessel_problem(lam, edge, edge == EdgeCondition::neumann ? 0.7 : 0.0, -0.5 * lam + 0.3, 1.2);
      auto s = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = 18});
      ASSERT_TRUE(s.ok()) << s.summary().message;
      double derr = 0.0;
      EXPECT_LE(exact_error(s, p, &derr), 1e-12) << "lambda " << lam << " " << to_string(edge);
      EXPECT_LE(derr, 1e-10) << "derivatives, lambda " << lam << " " << to_string(edge);
      EXPECT_LE(s.summary().error_estimate, 1e-12);
    }
}

TEST(Goursat, ExactMethodIsTheClosedForm) {
  auto p = bessel_problem(-5.0, EdgeCondition::neumann, 0.0, 2.5);
  auto s = solve_goursat(p, {.method = GoursatMethod::exact, .grid = 8});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s(0.5, 0.25), closed_form(p, 0.5, 0.25).K);
  EXPECT_EQ(closed_form_value(p, 0.5, 0.25), closed_form(p, 0.5, 0.25).K);
  EXPECT_EQ(s.grid().size(), 81u);
}

TEST(Goursat, MarchingIsSecondOrderOnClosedForms) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    auto p = bessel_problem(-8.0, edge, edge == EdgeCondition::neumann ? 0.4 : 0.0, 4.0);
    ConvergenceStudy study, dstudy;
    for (int M : {32, 64, 128}) {
      auto s = solve_goursat(p, {.method = GoursatMethod::marching, .grid = M});
      ASSERT_TRUE(s.ok());
      double derr = 0;
      study.add(1.0 / M, M, exact_error(s, p, &derr));
      dstudy.add(1.0 / M, M, derr);
    }
    for (double o : study.observed_orders()) EXPECT_GE(o, 1.9) << to_string(edge) << "\n" << study.table();
    for (double o : dstudy.observed_orders()) EXPECT_GE(o, 1.9) << to_string(edge) << "\n" << dstudy.table();
  }
}

TEST(Goursat, MarchingTextbookDirichletAccuracy) {
  // lambda = 10, L = 1, K(x,0) = 0, K(x,x) = -5x: the textbook kernel, at a 201 x 201 lattice.
  auto p = bessel_problem(10.0, EdgeCondition::dirichlet, 0.0, -5.0);
  auto s = solve_goursat(p, {.method = GoursatMethod::marching, .grid = 200});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.summary().nodes, 201 * 201);
  const double err = exact_error(s, p);
  EXPECT_LE(err, 1e-4);
  // The Richardson estimate is within a factor 2 of the true error.
  EXPECT_GT(s.summary().error_estimate, 0.5 * err);
  EXPECT_LT(s.summary().error_estimate, 2.0 * err);
}

// ---- manufactured solutions: forcing, variable lambda, nonzero edge data ----
TEST(Goursat, MarchingSecondOrderOnManufactured) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    auto m = manufactured_goursat(edge);
    ConvergenceStudy study, dstudy;
    for (int M : {16, 32, 64}) {
      auto s = solve_goursat(m.problem, {.method = GoursatMethod::marching, .grid = M});
      ASSERT_TRUE(s.ok());
      double derr = 0;
      study.add(1.0 / M, M, max_error(s, m.exact, m.problem.L, 40, &derr));
      dstudy.add(1.0 / M, M, derr);
    }
    for (double o : study.observed_orders()) EXPECT_GE(o, 1.9) << study.table();
    for (double o : dstudy.observed_orders()) EXPECT_GE(o, 1.9) << dstudy.table();
  }
}

TEST(Goursat, HighOrderConvergesSpectrallyOnManufactured) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    auto m = manufactured_goursat(edge, 1.3, 3.0);
    std::vector<double> errs;
    for (int n : {6, 8, 10, 12, 14}) {
      auto s = solve_goursat(m.problem, {.method = GoursatMethod::high_order, .degree = n});
      ASSERT_TRUE(s.ok());
      errs.push_back(max_error(s, m.exact, m.problem.L));
    }
    // Geometric decrease: at least a factor 20 per two degrees until round-off.
    for (std::size_t i = 1; i < errs.size(); ++i)
      if (errs[i - 1] > 1e-12) EXPECT_LT(errs[i], errs[i - 1] / 20.0) << i;
    EXPECT_LE(errs.back(), 1e-12);
  }
}

TEST(Goursat, SparseReproducesMarchingDiscretisation) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    auto m = manufactured_goursat(edge);
    auto a = solve_goursat(m.problem, {.method = GoursatMethod::marching, .grid = 48});
    auto b = solve_goursat(m.problem, {.method = GoursatMethod::sparse, .grid = 48});
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_LE(b.summary().residual, 1e-13);
    auto ga = a.grid(), gb = b.grid();
    ASSERT_EQ(ga.size(), gb.size());
    for (std::size_t i = 0; i < ga.size(); ++i) EXPECT_NEAR(ga[i].K, gb[i].K, 1e-12);
  }
}

TEST(Goursat, LeastSquaresDetectsInconsistentConditions) {
  // Neumann and Dirichlet together on y = 0 with nonzero diagonal slope: no solution.
  auto p = bessel_problem(-5.0, EdgeCondition::neumann, 0.0, 2.5);
  KernelConditions both;
  both.edge_neumann = true;
  both.edge_dirichlet = true;
  both.diagonal_values = false;
  both.h_derivative = Field1::constant(2.5);
  KernelConditions well;  // Neumann + diagonal values: consistent
  well.h = p.h;
  std::vector<double> bad, good;
  for (int M : {16, 32, 64}) {
    auto r = solve_kernel_least_squares(p, both, M);
    auto g = solve_kernel_least_squares(p, well, M);
    ASSERT_TRUE(r.ok() && g.ok());
    EXPECT_GT(r.rows, r.cols);
    bad.push_back(r.residual);
    good.push_back(g.residual);
  }
  EXPECT_GT(bad.back(), 0.1);
  EXPECT_GT(bad.back(), 0.8 * bad.front());  // does not go to zero under refinement
  for (double g : good) EXPECT_LE(g, 1e-12);
}

// ---- bad input ----
// Richardson extrapolation: with k levels order 2 + 2k on the Dirichlet edge (even powers of H),
// 2 + k on the Neumann edge (all powers from H^2), for values anywhere in T (the errors are taken
// on a 40 x 40 grid of points, mostly between the nodes); the estimate is the Richardson estimate
// of the result itself.
TEST(Goursat, ExtrapolationRaisesTheOrderByTwoPerLevel) {
  struct Case {
    const char* name;
    GoursatProblem problem;
    std::function<KernelValue(double, double)> exact;
  };
  std::vector<Case> cases;
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    auto p = bessel_problem(-8.0, edge, edge == EdgeCondition::neumann ? 0.4 : 0.0, 4.0);
    cases.push_back({edge == EdgeCondition::neumann ? "closed form, neumann" : "closed form, dirichlet", p,
                     [p](double x, double y) { return closed_form(p, x, y); }});
    auto m = manufactured_goursat(edge);
    cases.push_back({edge == EdgeCondition::neumann ? "manufactured, neumann" : "manufactured, dirichlet",
                     m.problem, m.exact});
  }
  for (const Case& c : cases)
    for (int k : {1, 2}) {
      ConvergenceStudy study, dstudy;
      std::vector<double> errors, derrors;
      for (int M : {32, 64, 128}) {
        GoursatOptions o{.method = GoursatMethod::marching, .grid = M};
        o.extrapolation = k;
        auto s = solve_goursat(c.problem, o);
        ASSERT_TRUE(s.ok()) << s.summary().message;
        double derr = 0;
        const double err = max_error(s, c.exact, c.problem.L, 40, &derr);
        study.add(1.0 / M, M, err);
        dstudy.add(1.0 / M, M, derr);
        errors.push_back(err);
        derrors.push_back(derr);
        // The estimate is asymptotically the error (0.99-1.5 of it in these cases); near round-off
        // (errors of 1e-14) it may fall to half of it.
        const double ratio = s.summary().error_estimate / err;
        EXPECT_GE(ratio, err > 1e-12 ? 0.9 : 0.5) << c.name << ", k = " << k << ", M = " << M;
        if (err > 1e-12) EXPECT_LE(ratio, 2.0) << c.name << ", k = " << k << ", M = " << M;
        EXPECT_EQ(s.summary().nodes, [&] {
          long long n = 0;
          for (int j = 0; j <= k; ++j) n += static_cast<long long>((M >> j) + 1) * ((M >> j) + 1);
          return n;
        }());
      }
      const double order = c.problem.edge == EdgeCondition::dirichlet ? 2.0 + 2.0 * k : 2.0 + k;
      // Orders between errors above round-off: 1e-12 for values of kernels of size 1-10, 1e-10 for
      // derivatives (differentiating the interpolant multiplies round-off by about 1/H).
      const auto check = [&](const ConvergenceStudy& st, const std::vector<double>& e, double floor, double least,
                             const char* what) {
        const auto orders = st.observed_orders();
        for (std::size_t i = 0; i < orders.size(); ++i)
          if (e[i + 1] > floor) EXPECT_GE(orders[i], least) << c.name << ", k = " << k << what << "\n" << st.table();
      };
      check(study, errors, 1e-12, order - 0.3, "");
      // Derivatives: the table's order less one, but at least order 3 (near the vertex the windows
      // sit at their corner; observed 3.2-4 there for k = 2).
      check(dstudy, derrors, 1e-10, std::min(order - 1.3, 3.0), " (derivatives)");
    }
}

// The sparse solve extrapolates the same way (its coarse levels marched: the same equations).
TEST(Goursat, SparseExtrapolatesLikeTheMarching) {
  auto m = manufactured_goursat(EdgeCondition::neumann);
  GoursatOptions o{.method = GoursatMethod::marching, .grid = 32};
  o.extrapolation = 2;
  const auto a = solve_goursat(m.problem, o);
  o.method = GoursatMethod::sparse;
  const auto b = solve_goursat(m.problem, o);
  ASSERT_TRUE(a.ok() && b.ok());
  double d = 0.0;
  for (double x : {0.1, 0.37, 0.8, 1.0})
    for (double t : {0.0, 0.3, 0.71, 1.0}) d = std::max(d, std::abs(a(x, t * x) - b(x, t * x)));
  EXPECT_LE(d, 1e-11);
}

TEST(Goursat, ExtrapolationNeedsAGridItCanHalve) {
  auto p = bessel_problem(1.0, EdgeCondition::neumann, 0.0, 1.0);
  for (auto [grid, levels] : {std::pair{30, 2}, std::pair{12, 2}, std::pair{64, 5}, std::pair{64, -1}}) {
    GoursatOptions o{.method = GoursatMethod::marching, .grid = grid};
    o.extrapolation = levels;
    try {
      (void)solve_goursat(p, o);
      ADD_FAILURE() << "grid " << grid << ", extrapolation " << levels << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("options.extrapolation"), std::string::npos) << e.what();
    }
  }
}

TEST(Goursat, InvalidInputThrowsWithFieldName) {
  auto p = bessel_problem(1.0, EdgeCondition::neumann, 0.0, 1.0);
  p.L = -1.0;
  try {
    (void)solve_goursat(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goursat.L must be > 0"), std::string::npos) << e.what();
  }
  p.L = 1.0;
  p.lambda = Field2::constant(NAN);
  EXPECT_THROW((void)solve_goursat(p), std::invalid_argument);
  p.lambda = Field2::constant(1.0);
  EXPECT_THROW((void)solve_goursat(p, {.method = GoursatMethod::marching, .grid = 1}), std::invalid_argument);
  EXPECT_THROW((void)solve_goursat(p, {.method = GoursatMethod::high_order, .degree = 2}),
               std::invalid_argument);
  EXPECT_THROW(parse_enum<GoursatMethod>("spectral", "method"), std::invalid_argument);
  auto m = manufactured_goursat(EdgeCondition::neumann);
  EXPECT_THROW((void)solve_goursat(m.problem, {.method = GoursatMethod::exact}), std::invalid_argument);
  GoursatProblem d = bessel_problem(1.0, EdgeCondition::dirichlet, 1.0, 0.0);  // h(0) = 1 != g(0) = 0
  EXPECT_THROW((void)solve_goursat(d), std::invalid_argument);
  auto s = solve_goursat(bessel_problem(1.0, EdgeCondition::neumann, 0.0, 1.0));
  EXPECT_THROW((void)s(0.5, 0.6), std::invalid_argument);  // y > x
  EXPECT_THROW((void)s(1.5, 0.1), std::invalid_argument);  // x > L
  EXPECT_NO_THROW((void)s(1.0 + 1e-14, 0.0));              // clamped
}

TEST(Goursat, NonFiniteDataIsAStatusNotACrash) {
  GoursatProblem p = bessel_problem(1.0, EdgeCondition::neumann, 0.0, 1.0);
  p.f = Field2::function([](double x, double) { return x > 0.5 ? NAN : 0.0; });
  for (auto m : {GoursatMethod::marching, GoursatMethod::high_order}) {
    auto s = solve_goursat(p, {.method = m, .grid = 16});
    EXPECT_FALSE(s.ok());
    EXPECT_EQ(s.summary().status, Status::not_finite);
    EXPECT_FALSE(s.summary().message.empty());
    EXPECT_THROW((void)s(0.1, 0.0), std::logic_error);
  }
}

// ---- coefficients of one variable and sampled data ----

namespace {
// lambda of one variable with forcing and nonzero edge data, as a one-variable field and as the
// general function of (x, y) it equals.
GoursatProblem one_variable_problem(EdgeCondition edge, bool of_y, bool general) {
  GoursatProblem p;
  p.L = 1.3;
  p.edge = edge;
  const auto lam = [](double t) { return 1.0 + 3.0 * std::cos(2.0 * t); };
  if (general)
    p.lambda = of_y ? Field2::function([lam](double, double y) { return lam(y); })
                    : Field2::function([lam](double x, double) { return lam(x); });
  else
    p.lambda = of_y ? Field2::of_y(lam) : Field2::of_x(lam);
  p.f = Field2::function([](double x, double y) { return std::sin(x + 2.0 * y); });
  p.h = Field1::function([](double x) { return 0.5 + x * x; });
  p.g = edge == EdgeCondition::neumann ? Field1::affine(0.0, 0.2) : Field1::affine(0.5, -0.3);
  return p;
}
}  // namespace

TEST(Goursat, OneVariableFieldsEqualTheGeneralFunction) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet})
    for (bool of_y : {false, true})
      for (auto method : {GoursatMethod::marching, GoursatMethod::sparse, GoursatMethod::high_order}) {
        const GoursatOptions o{.method = method, .grid = 64, .degree = 14};
        const auto a = solve_goursat(one_variable_problem(edge, of_y, true), o);
        const auto b = solve_goursat(one_variable_problem(edge, of_y, false), o);
        ASSERT_TRUE(a.ok() && b.ok()) << to_string(method);
        const auto ga = a.grid(), gb = b.grid();
        ASSERT_EQ(ga.size(), gb.size());
        double scale = 1.0, diff = 0.0;
        for (std::size_t i = 0; i < ga.size(); ++i) {
          scale = std::max(scale, std::abs(ga[i].K));
          diff = std::max(diff, std::abs(ga[i].K - gb[i].K));
        }
        EXPECT_LE(diff, 1e-14 * scale) << to_string(method) << (of_y ? " of_y " : " of_x ") << to_string(edge);
        EXPECT_NEAR(a.summary().error_estimate, b.summary().error_estimate, 1e-14);
        // And the field itself reads its variable.
        const auto p = one_variable_problem(edge, of_y, false);
        EXPECT_EQ(p.lambda(0.3, 0.7), 1.0 + 3.0 * std::cos(2.0 * (of_y ? 0.7 : 0.3)));
      }
}

TEST(Goursat, OneVariableMarchingIsSecondOrder) {
  // The one-variable path is a different loop: its own convergence against a fine high-order
  // solution of the same problem.
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet})
    for (bool of_y : {false, true}) {
      const auto p = one_variable_problem(edge, of_y, false);
      const auto ref = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = 24});
      ASSERT_TRUE(ref.ok());
      ConvergenceStudy st;
      for (int M : {32, 64, 128, 256}) {
        const auto s = solve_goursat(p, {.method = GoursatMethod::marching, .grid = M});
        ASSERT_TRUE(s.ok());
        st.add(1.0 / M, M, max_error(s, [&](double x, double y) { return ref.evaluate(x, y); }, p.L, 40));
      }
      // Pre-asymptotic on the coarsest levels (1.77, 1.87, 1.94, 1.97 for of_x, Neumann).
      const auto orders = st.observed_orders();
      EXPECT_GE(orders[orders.size() - 2], 1.85) << st.table();
      EXPECT_NEAR(orders.back(), 2.0, 0.05) << st.table();
    }
}

TEST(Goursat, UniformSamplesInterpolateToFourthOrder) {
  // Exact for cubics, at the samples, between them and at the ends.
  const auto cubic = [](double t) { return 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t * t * t; };
  std::vector<double> v;
  for (int i = 0; i <= 10; ++i) v.push_back(cubic(-1.0 + 0.3 * i));
  const UniformSamples s(v, -1.0, 2.0);
  for (double t : {-1.0, -0.95, 0.0, 0.4142, 1.7, 1.99, 2.0}) EXPECT_NEAR(s(t), cubic(t), 1e-13) << t;
  // Fourth order on a smooth function.
  ConvergenceStudy st;
  for (int n : {10, 20, 40, 80}) {
    std::vector<double> w;
    for (int i = 0; i <= n; ++i) w.push_back(std::sin(3.0 * i / n));
    const UniformSamples u(w, 0.0, 1.0);
    double e = 0;
    for (int k = 0; k <= 997; ++k) e = std::max(e, std::abs(u(k / 997.0) - std::sin(3.0 * k / 997.0)));
    st.add(1.0 / n, n, e);
  }
  for (double o : st.observed_orders()) EXPECT_NEAR(o, 4.0, 0.25) << st.table();
  // Bad samples and evaluation outside the interval are refused, naming the rule.
  EXPECT_THROW(UniformSamples({1, 2, 3}, 0, 1), std::invalid_argument);
  EXPECT_THROW(UniformSamples({1, 2, 3, NAN}, 0, 1), std::invalid_argument);
  EXPECT_THROW(UniformSamples({1, 2, 3, 4}, 1, 1), std::invalid_argument);
  try {
    (void)s(2.5);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside [-1, 2]"), std::string::npos) << e.what();
  }
}

TEST(Goursat, SampledCoefficientConvergesAtTheSamplesOrder) {
  // PDEControlGym's reaction-diffusion kernel: K_xx - K_yy = beta(y) K, K(x, 0) = 0,
  // K(x, x) = -1/2 int_0^x beta, beta(y) = 50 T_8(y). From samples of beta on a uniform grid (the
  // way a gym hands it over) the marching kernel converges to the kernel of beta itself.
  const auto T = [](int n, double y) { return std::cos(n * std::acos(std::clamp(y, -1.0, 1.0))); };
  GoursatProblem p;
  p.edge = EdgeCondition::dirichlet;
  p.lambda = Field2::of_y([&](double y) { return 50.0 * T(8, y); });
  p.h = Field1::function([&](double x) { return -25.0 * (T(9, x) / 9.0 - T(7, x) / 7.0); });
  const auto ref = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = 32});
  ASSERT_TRUE(ref.ok());
  EXPECT_LE(ref.summary().error_estimate, 1e-8);
  ConvergenceStudy st;
  for (int M : {50, 100, 200}) {
    std::vector<double> beta;
    for (int i = 0; i <= M; ++i) beta.push_back(50.0 * T(8, double(i) / M));
    GoursatProblem q = p;
    q.lambda = Field2::of_y(UniformSamples(beta, 0.0, 1.0));
    const auto s = solve_goursat(q, {.method = GoursatMethod::marching, .grid = M});
    ASSERT_TRUE(s.ok());
    st.add(1.0 / M, M, max_error(s, [&](double x, double y) { return ref.evaluate(x, y); }, 1.0, 40));
  }
  for (double o : st.observed_orders()) EXPECT_NEAR(o, 2.0, 0.15) << st.table();
}

namespace {
double node_error(const GoursatSolution& s, const GoursatProblem& p, int M) {
  double e = 0.0;
  for (int i = 0; i <= M; ++i)
    for (int j = 0; j <= i; ++j) {
      const double x = p.L * i / M, y = p.L * j / M;
      e = std::max(e, std::abs(s(x, y) - closed_form_value(p, x, y)));
    }
  return e;
}
}  // namespace

// A lattice with no half (odd or tiny) is estimated on the doubled lattice: the estimate is there
// and tracks the error at the nodes, so a tolerance is held against it (never success without it).
TEST(Goursat, OddAndTinyLatticesHaveAnErrorEstimate) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    const auto p = bessel_problem(5.0, edge, edge == EdgeCondition::neumann ? 0.5 : 0.0, -2.5, 1.0);
    for (int M : {2, 3, 5, 7, 9, 15, 31, 63}) {
      for (auto method : {GoursatMethod::marching, GoursatMethod::sparse}) {
        const auto s = solve_goursat(p, {.method = method, .grid = M});
        ASSERT_TRUE(s.ok()) << s.summary().message;
        const double e = node_error(s, p, M), est = s.summary().error_estimate;
        EXPECT_GE(est, 0.0) << M;
        EXPECT_GE(est, 0.5 * e) << to_string(method) << " M = " << M << " " << to_string(edge);
        EXPECT_LE(est, 2.0 * e) << to_string(method) << " M = " << M << " " << to_string(edge);
      }
    }
    const auto coarse = solve_goursat(p, {.method = GoursatMethod::marching, .grid = 3, .tolerance = 1e-4});
    EXPECT_EQ(coarse.summary().status, Status::inaccurate) << coarse.summary().message;
    const auto blind = solve_goursat(
        p, {.method = GoursatMethod::marching, .grid = 64, .estimate_error = false, .tolerance = 1e-3});
    EXPECT_EQ(blind.summary().status, Status::unverified) << blind.summary().message;
    EXPECT_NE(blind.summary().message.find("estimate_error"), std::string::npos) << blind.summary().message;
  }
}

// ---- the Robin edge K_y(x,0) = g(x) + beta K(x,0) (tapered segments' controller kernel) ----
TEST(Goursat, RobinEdgeConvergesAtEachMethodsOrder) {
  for (double beta : {-1.7, 0.9}) {
    const auto m = manufactured_goursat(EdgeCondition::neumann, 1.3, 1.0, beta);
    ConvergenceStudy march_study, sparse_study;
    for (int M : {16, 32, 64}) {
      auto a = solve_goursat(m.problem, {.method = GoursatMethod::marching, .grid = M});
      auto b = solve_goursat(m.problem, {.method = GoursatMethod::sparse, .grid = M});
      ASSERT_TRUE(a.ok() && b.ok()) << a.message() << b.message();
      march_study.add(1.0 / M, M, max_error(a, m.exact, m.problem.L));
      sparse_study.add(1.0 / M, M, max_error(b, m.exact, m.problem.L));
    }
    for (double o : march_study.observed_orders()) EXPECT_GE(o, 1.9) << march_study.table();
    for (double o : sparse_study.observed_orders()) EXPECT_GE(o, 1.9) << sparse_study.table();
    std::vector<double> errs;
    for (int n : {6, 10, 14, 18}) {
      auto s = solve_goursat(m.problem, {.method = GoursatMethod::high_order, .degree = n});
      ASSERT_TRUE(s.ok()) << s.message();
      errs.push_back(max_error(s, m.exact, m.problem.L));
    }
    for (std::size_t i = 1; i < errs.size(); ++i)
      if (errs[i - 1] > 1e-12) EXPECT_LT(errs[i], errs[i - 1] / 20.0) << i;
    EXPECT_LE(errs.back(), 1e-12);
    // Without the Robin term in the solve, the same data misses the solution by O(beta).
    GoursatProblem neumann = m.problem;
    neumann.robin = 0.0;
    EXPECT_GT(max_error(solve_goursat(neumann, {.degree = 18}), m.exact, m.problem.L), 1e-2);
  }
}

TEST(Goursat, RobinEdgeIsRefusedWhereItCannotApply) {
  GoursatProblem p = bessel_problem(-2.0, EdgeCondition::neumann, 0.0, 1.0);
  p.robin = 0.5;
  EXPECT_FALSE(has_closed_form(p));
  try {
    (void)solve_goursat(p, {.method = GoursatMethod::exact});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robin = 0"), std::string::npos) << e.what();
  }
  p.edge = EdgeCondition::dirichlet;
  p.h = Field1::affine(0.0, 1.0);
  try {
    p.validate("kernel");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kernel.robin"), std::string::npos) << e.what();
  }
  p.edge = EdgeCondition::neumann;
  p.robin = std::nan("");
  EXPECT_THROW(p.validate("kernel"), std::invalid_argument);
}
