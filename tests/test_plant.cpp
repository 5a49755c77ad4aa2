#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hyperarm/convergence.hpp"
#include "hyperarm/plant.hpp"

using namespace hyperarm;

TEST(Plant, PhysicalToCoefficients) {
  auto p = PlantCoefficients::from_physical({.EI = 2.0, .I_rho = 0.5, .b1 = 0.2, .c1 = -1.5, .l = 0.8});
  EXPECT_DOUBLE_EQ(p.a, 4.0);
  EXPECT_DOUBLE_EQ(p.b, -0.4);
  EXPECT_DOUBLE_EQ(p.c, 3.0);
  EXPECT_DOUBLE_EQ(p.d, 0.5);
  EXPECT_DOUBLE_EQ(p.l, 0.8);
  // And back: the physical form of a = 4, b = -0.4, c = 3, d = 0.5 is the one it came from.
  const PhysicalParameters q = p.physical();
  EXPECT_DOUBLE_EQ(q.EI, 2.0);
  EXPECT_DOUBLE_EQ(q.I_rho, 0.5);
  EXPECT_DOUBLE_EQ(q.b1, 0.2);
  EXPECT_DOUBLE_EQ(q.c1, -1.5);
  EXPECT_DOUBLE_EQ(q.l, 0.8);
}

TEST(Plant, ValidationNamesFieldAndRule) {
  auto msg = [](PlantCoefficients p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(msg({.a = -1}), "plant.a must be > 0, got -1");
  EXPECT_EQ(msg({.l = 0}), "plant.l must be > 0, got 0");
  EXPECT_NE(msg({.c = std::nan("")}).find("plant.c must be finite"), std::string::npos);
  EXPECT_NE(msg({.b = INFINITY}).find("plant.b must be finite"), std::string::npos);
  EXPECT_THROW(PlantCoefficients::from_physical({.EI = 0.0}), std::invalid_argument);
  EXPECT_THROW(PlantCoefficients::from_physical({.b1 = -1.0}), std::invalid_argument);
}

TEST(Plant, SteadyStatesSolveTheSteadyEquation) {
  // a phi'' + c phi = 0, phi'(0) = 0: checked by central differences (second order).
  for (double c : {3.0, -2.0, 0.0}) {
    PlantCoefficients p{.a = 1.7, .b = -0.5, .c = c, .d = 1.0, .l = 1.2};
    EXPECT_DOUBLE_EQ(steady_shape_derivative(p, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(steady_shape(p, 0.0), 1.0);
    ConvergenceStudy study;
    for (double h : {1e-2, 5e-3, 2.5e-3}) {
      double r = 0.0;
      for (double s : {0.1, 0.5, 1.1}) {
        const double d2 =
            (steady_shape(p, s + h) - 2 * steady_shape(p, s) + steady_shape(p, s - h)) / (h * h);
        r = std::max(r, std::abs(p.a * d2 + p.c * steady_shape(p, s)));
        const double d1 = (steady_shape(p, s + h) - steady_shape(p, s - h)) / (2 * h);
        EXPECT_NEAR(d1, steady_shape_derivative(p, s), 10 * h * h);
      }
      if (c == 0.0)
        EXPECT_LE(r, 1e-9);
      else
        study.add(h, 0, r);
    }
    if (c != 0.0)
      for (double o : study.observed_orders()) EXPECT_GE(o, 1.9);
  }
}

TEST(Plant, ReachableReference) {
  PlantCoefficients p{.a = 1.0, .b = -0.5, .c = 2.0, .d = 0.5, .l = 1.0};
  auto r = reachable_reference(p, 0.3);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.amplitude * steady_shape(p, p.l), 0.3, 1e-15);
  EXPECT_NEAR(r.torque * p.d, r.amplitude * steady_shape_derivative(p, p.l), 1e-15);
  // phi(l) = cos(pi/2) = 0: no steady state through a nonzero tip angle.
  PlantCoefficients q{.a = 1.0, .c = std::numbers::pi * std::numbers::pi / 4.0, .l = 1.0};
  auto bad = reachable_reference(q, 0.3);
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(bad.message.empty());
}
