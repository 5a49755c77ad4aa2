// The sampled loop's eigenvalues from its structure (export_detail::loop_eigenvalues) against a
// dense eigensolver of the loop's matrix assembled here from the plant's exact discretisation and
// the controller's recursion (x' = A x + B (du, tau), tau = C x + D du, applied now or a sample
// later), on the plant's own nodal coordinates (no modal form).
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>

#include "export/internal.hpp"
#include "hyperarm/arm.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/taper.hpp"

using namespace hyperarm;

namespace {

using Eigen::MatrixXd;

Eigen::VectorXcd dense_spectrum(const ClosedLoop& plant, const DiscreteController& c) {
  const auto [M, b] = export_detail::plant_block(plant);
  MatrixXd Phi, Gamma;
  EXPECT_TRUE(export_detail::discretise(M, b, c.options.sample_period, Discretization::zoh, Phi, Gamma));
  const MatrixXd Cp = export_detail::sensor_rows(plant.layout(), c.inputs());
  const int np = static_cast<int>(Phi.rows()), nc = c.order(), m = c.inputs(), d = c.options.delay_samples;
  // The state (plant, controller[, the torque computed at the last sample]); tau_k = D Cp x + C x_c.
  MatrixXd F = MatrixXd::Zero(np + nc + d, np + nc + d), tau_row = MatrixXd::Zero(1, np + nc + d);
  tau_row.leftCols(np) = c.D * Cp;
  tau_row.block(0, np, 1, nc) = c.C;
  MatrixXd applied = tau_row;  // the torque the plant and the controller receive
  if (d == 1) {
    applied.setZero();
    applied(0, np + nc) = 1.0;
  }
  F.topLeftCorner(np, np) = Phi;
  F.topRows(np) += Gamma * applied;
  F.block(np, 0, nc, np) = c.B.leftCols(m) * Cp;
  F.block(np, np, nc, nc) = c.A;
  F.middleRows(np, nc) += c.B.col(m) * applied;
  if (d == 1) F.bottomRows(1) = tau_row;
  return Eigen::EigenSolver<MatrixXd>(F, false).eigenvalues();
}

// Each eigenvalue of `a` has one of `b` within tol (and the counts agree): a greedy matching.
double unmatched(Eigen::VectorXcd a, Eigen::VectorXcd b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0.0;
  std::vector<bool> used(static_cast<std::size_t>(b.size()), false);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < b.size(); ++j)
      if (!used[j] && (best < 0 || std::abs(a(i) - b(j)) < std::abs(a(i) - b(best)))) best = j;
    used[best] = true;
    worst = std::max(worst, std::abs(a(i) - b(best)));
  }
  return worst;
}

void expect_spectrum(const SegmentSpec& spec, ExportOptions o, const std::string& what) {
  const ClosedLoop loop(spec);
  ASSERT_TRUE(loop.ok()) << loop.message();
  const auto modal = export_detail::modal_plant(loop);
  ASSERT_TRUE(modal.has_value()) << what;
  for (double T : {2e-4, 1e-3, 0.0133176, 0.03}) {
    o.sample_period = T;
    const DiscreteController c = export_controller(loop, o);
    ASSERT_TRUE(c.ok()) << c.message;
    const auto z = export_detail::loop_eigenvalues(*modal, c);
    ASSERT_TRUE(z.has_value()) << what << " T = " << T;
    const Eigen::VectorXcd dense = dense_spectrum(loop, c);
    EXPECT_LE(unmatched(*z, dense), 1e-9) << what << " T = " << T;
    EXPECT_NEAR(z->cwiseAbs().maxCoeff(), dense.cwiseAbs().maxCoeff(), 1e-11) << what << " T = " << T;
  }
}

SegmentSpec segment(int N) {
  SegmentSpec s = default_scenario();
  s.N = N;
  return s;
}

}  // namespace

TEST(LoopRoots, AgreeWithTheDenseSpectrum) {
  expect_spectrum(segment(48), {}, "default");
  expect_spectrum(segment(48), {.delay_samples = 1}, "one sample of delay");
  expect_spectrum(segment(48), {.method = Discretization::zoh}, "zoh");
  expect_spectrum(segment(48), {.degree = 20}, "degree 20");
  SegmentSpec rate = segment(48);
  rate.observer.damping = 1.0;  // the tip rate is the third reading
  expect_spectrum(rate, {}, "three readings");
}

TEST(LoopRoots, AgreeOnATaperedSegment) {
  SegmentSpec s = segment(40);
  s.taper = Taper{.law = TaperLaw::cone, .radius_ratio = 0.6};
  expect_spectrum(s, {}, "tapered");
}
