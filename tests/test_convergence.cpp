#include <gtest/gtest.h>

#include <cmath>

#include "hyperarm/convergence.hpp"

using hyperarm::ConvergenceStudy;

TEST(ConvergenceStudy, RecoversKnownRates) {
  ConvergenceStudy s("synthetic");
  for (int N : {10, 20, 40, 80}) s.add(1.0 / N, N, 3.0 * std::pow(1.0 / N, 2.5));
  for (double p : s.observed_orders()) EXPECT_NEAR(p, 2.5, 1e-12);
  EXPECT_NEAR(s.fitted_order(), 2.5, 1e-12);
  auto rows = s.rows();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_TRUE(std::isnan(rows[0].order));
  EXPECT_NEAR(rows[3].order, 2.5, 1e-12);
  EXPECT_NE(s.table().find("order"), std::string::npos);
}

TEST(ConvergenceStudy, RejectsInvalidRows) {
  ConvergenceStudy s;
  EXPECT_THROW(s.add(0.0, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(s.add(0.1, 1, -1.0), std::invalid_argument);
  EXPECT_THROW(s.add(0.1, 1, NAN), std::invalid_argument);
}
