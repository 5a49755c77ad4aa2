#include <gtest/gtest.h>

#include <cmath>

#include "hyperarm/convergence.hpp"
#include "hyperarm/kernels.hpp"

using namespace hyperarm;

namespace {
// MATH.md section 4, written with the standard library's Bessel functions (independent of the
// library's series): K_lambda(x,y) = -lambda x I1(rho)/rho or -lambda x J1(rho)/rho, P = I0 or J0.
double Klam(double lam, double x, double y) {
  const double rho = std::sqrt(std::abs(lam) * (x * x - y * y));
  if (lam == 0.0) return 0.0;
  if (rho < 1e-8) return -lam * x * 0.5;
  return lam > 0 ? -lam * x * std::cyl_bessel_i(1.0, rho) / rho
                 : -lam * x * std::cyl_bessel_j(1.0, rho) / rho;
}
double Plam(double lam, double x, double y) {
  const double rho = std::sqrt(std::abs(lam) * (x * x - y * y));
  if (lam == 0.0) return 1.0;
  return lam > 0 ? std::cyl_bessel_i(0.0, rho) : std::cyl_bessel_j(0.0, rho);
}

struct Case {
  PlantCoefficients plant;
  ObserverTarget target;
};
std::vector<Case> cases() {
  return {
      {{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0},
       {.cbar = -2.0, .theta = 0.5, .C0 = 0.0, .C1 = 0.0}},
      {{.a = 2.5, .b = -0.2, .c = -1.0, .d = 0.7, .l = 1.7},
       {.cbar = 1.5, .theta = 0.2, .C0 = 0.4, .C1 = -0.3}},
      {{.a = 0.6, .b = -1.0, .c = 6.0, .d = 2.0, .l = 0.8},
       {.cbar = -3.0, .theta = 1.0, .C0 = -1.1, .C1 = 0.9}},
  };
}
}  // namespace

TEST(Kernels, ObserverKernelsEqualMathMdClosedForms) {
  for (const auto& [plant, t] : cases()) {
    auto ker = solve_observer_kernels(plant, t);
    ASSERT_TRUE(ker.ok());
    const double lam = (t.cbar - plant.c) / plant.a, l = plant.l;
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j) {
        const double s = l * i / 10, z = l * j / 10;
        if (s <= z) EXPECT_NEAR(ker.k1(s, z), t.theta * Klam(lam, z, s) + t.C1 * Plam(lam, z, s), 1e-12);
        if (z <= s)
          EXPECT_NEAR(ker.k0(s, z), (1 - t.theta) * Klam(lam, l - z, l - s) + t.C0 * Plam(lam, l - z, l - s),
                      1e-12);
      }
    const double mu = (plant.c - t.cbar) / plant.a;
    EXPECT_NEAR(ker.k00, t.C1 - t.C0 - 0.5 * (1 - t.theta) * mu * l, 1e-13);
    EXPECT_NEAR(ker.k01, t.C1 + 0.5 * t.theta * mu * l - t.C0, 1e-13);
  }
}

TEST(Kernels, ObserverKernelConditionsInPlantVariables) {
  for (const auto& [plant, t] : cases()) {
    auto ker = solve_observer_kernels(plant, t);
    const double mu = (plant.c - t.cbar) / plant.a, l = plant.l;
    for (double r : {0.0, 0.2, 0.55, 0.9, 1.0}) {
      const double s = r * l;
      EXPECT_NEAR(ker.k1.at(0.0, s).ks, 0.0, 1e-10);  // (4.20) k1_s(0, z) = 0
      EXPECT_NEAR(ker.k0.at(l, s).ks, 0.0, 1e-10);    // (4.20) k0_s(l, z) = 0
      auto d1 = ker.k1.at(s, s), d0 = ker.k0.at(s, s);
      EXPECT_NEAR(d1.ks + d1.kz, 0.5 * t.theta * mu, 1e-10);         // d/ds k1(s,s)
      EXPECT_NEAR(d0.ks + d0.kz, -0.5 * (1 - t.theta) * mu, 1e-10);  // d/ds k0(s,s)
    }
  }
}

TEST(Kernels, ControllerKernelClosedFormAndConditions) {
  PlantCoefficients plant{.a = 1.3, .b = -0.5, .c = 2.0, .d = 1.0, .l = 1.4};
  const double cbar = -4.0, lam = (plant.c - cbar) / plant.a;
  auto kap = solve_controller_kernel(plant, cbar);
  ASSERT_TRUE(kap.ok());
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= i; ++j) {
      const double s = plant.l * i / 10, z = plant.l * j / 10;
      EXPECT_NEAR(kap(s, z), Klam(lam, s, z), 1e-12);
    }
  for (double s : {0.1, 0.7, 1.4}) {
    EXPECT_NEAR(kap.at(s, 0.0).kz, 0.0, 1e-10);
    auto d = kap.at(s, s);
    EXPECT_NEAR(d.ks + d.kz, -0.5 * lam, 1e-10);
  }
}

TEST(Kernels, VariableReactionProfile) {
  PlantCoefficients plant{.a = 1.2, .b = -0.5, .c = 0.0, .d = 1.0, .l = 1.1};
  ObserverTarget t{.cbar = -2.0, .theta = 0.3, .C0 = 0.2, .C1 = -0.1};
  ReactionProfile c = [](double s) { return 3.0 + std::sin(2.0 * s) - s * s; };
  auto mu = [&](double s) { return (c(s) - t.cbar) / plant.a; };
  // A constant profile reproduces the constant-coefficient path.
  PlantCoefficients pc = plant;
  pc.c = 2.5;
  auto kc = solve_observer_kernels(pc, t);
  auto kf = solve_observer_kernels(plant, t, {}, [](double) { return 2.5; });
  EXPECT_NEAR(kc.k1(0.3, 0.8), kf.k1(0.3, 0.8), 1e-13);
  EXPECT_NEAR(kc.k0(0.8, 0.3), kf.k0(0.8, 0.3), 1e-13);

  auto ker = solve_observer_kernels(plant, t, {.method = GoursatMethod::high_order, .degree = 20}, c);
  ASSERT_TRUE(ker.ok());
  const double l = plant.l;
  for (double r : {0.1, 0.5, 0.85}) {
    const double s = r * l;
    auto d1 = ker.k1.at(s, s), d0 = ker.k0.at(s, s);
    EXPECT_NEAR(d1.ks + d1.kz, 0.5 * t.theta * mu(s), 1e-9);
    EXPECT_NEAR(d0.ks + d0.kz, -0.5 * (1 - t.theta) * mu(s), 1e-9);
    EXPECT_NEAR(ker.k1.at(0.0, s).ks, 0.0, 1e-9);
    EXPECT_NEAR(ker.k0.at(l, s).ks, 0.0, 1e-9);
  }
  // PDE k_ss - k_zz = mu(z) k by fourth-order differences of the interpolant.
  const double h = 2e-3;
  for (auto [s, z] : {std::pair{0.2, 0.7}, std::pair{0.5, 0.9}}) {
    auto k = [&](double a, double b) { return ker.k1(a, b); };
    auto d2s = (-k(s + 2 * h, z) + 16 * k(s + h, z) - 30 * k(s, z) + 16 * k(s - h, z) - k(s - 2 * h, z)) /
               (12 * h * h);
    auto d2z = (-k(s, z + 2 * h) + 16 * k(s, z + h) - 30 * k(s, z) + 16 * k(s, z - h) - k(s, z - 2 * h)) /
               (12 * h * h);
    EXPECT_NEAR(d2s - d2z, mu(z) * k(s, z), 1e-6);
  }
  // Marching converges to the spectral kernel at second order.
  ConvergenceStudy st;
  for (int M : {16, 32, 64}) {
    auto km = solve_observer_kernels(plant, t, {.method = GoursatMethod::marching, .grid = M}, c);
    double e = 0;
    for (int i = 0; i <= 8; ++i)
      for (int j = i; j <= 8; ++j)
        e = std::max(e, std::abs(km.k1(l * i / 8, l * j / 8) - ker.k1(l * i / 8, l * j / 8)));
    st.add(1.0 / M, M, e);
  }
  for (double o : st.observed_orders()) EXPECT_GE(o, 1.9) << st.table();
}

TEST(Kernels, PaperKernelSystemIsInconsistentForCNotCbar) {
  // Erratum E2: with (4.19) the least-squares residual stays bounded away from zero.
  PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  ObserverTarget t{.cbar = -2.0, .theta = 0.5};
  std::vector<double> res;
  for (int M : {16, 32, 64}) {
    auto r = paper_k1_system_residual(plant, t, M);
    ASSERT_TRUE(r.ok()) << r.message;
    res.push_back(r.residual);
    auto c = corrected_k1_system_residual(plant, t, M);
    ASSERT_TRUE(c.ok());
    EXPECT_LE(c.residual, 1e-12);
  }
  EXPECT_GT(res.back(), 0.1);
  EXPECT_GT(res.back(), 0.8 * res.front());
  // c = cbar: the printed system is consistent (k1 = 0) and the residual vanishes.
  ObserverTarget same{.cbar = 3.0, .theta = 0.5};
  EXPECT_LE(paper_k1_system_residual(plant, same, 32).residual, 1e-12);
}

TEST(Kernels, InvalidTargetNamesTheField) {
  PlantCoefficients plant;
  try {
    (void)solve_observer_kernels(plant, {.cbar = -1.0, .theta = 1.5});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "observer.theta must be in [0, 1], got 1.5");
  }
  EXPECT_THROW((void)solve_controller_kernel(plant, NAN), std::invalid_argument);
  EXPECT_THROW((void)solve_observer_kernels({.a = 0.0}, {}), std::invalid_argument);
}
