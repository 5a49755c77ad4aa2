// Segments in series (coupled.hpp, MATH.md §16): one segment is the seed's plant to rounding,
// identical segments are one rod of their whole length (its closed-form spectrum, free or clamped
// base), and segments that differ hold the closed-form steady shape under their couples, with the
// joint conditions, at each method's order.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "export/internal.hpp"
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/convergence.hpp"
#include "hyperarm/coupled.hpp"

using namespace hyperarm;

namespace {

// The smallest distance from z to an eigenvalue of `s`.
double nearest(const Eigen::VectorXcd& s, std::complex<double> z) {
  double best = INFINITY;
  for (Eigen::Index i = 0; i < s.size(); ++i) best = std::min(best, std::abs(s(i) - z));
  return best;
}

// One rod of length L: mu_n = c - a k_n^2 (k_n = n pi / L free, (n + 1/2) pi / L clamped), and the
// roots of sigma^2 - b sigma - mu_n = 0.
std::array<std::complex<double>, 2> rod_pair(const PlantCoefficients& p, double L, int n, ArmBase base) {
  const double k = (n + (base == ArmBase::clamped ? 0.5 : 0.0)) * std::numbers::pi / L;
  const std::complex<double> mu = p.c - p.a * k * k,
                             root = std::sqrt(std::complex<double>(0.25 * p.b * p.b) + mu);
  return {0.5 * p.b + root, 0.5 * p.b - root};
}

// The steady shape of segments in series under couples tau (a theta'' + c theta = 0 in each), from
// its closed form theta_i = alpha_i C_i(s) + beta_i S_i(s) with the joint and end conditions.
struct Steady {
  std::vector<PlantCoefficients> seg;
  ArmBase base;
  Eigen::VectorXd coef;
  static double C(double kappa, double s) {
    return kappa > 0 ? std::cos(std::sqrt(kappa) * s) : std::cosh(std::sqrt(-kappa) * s);
  }
  static double S(double kappa, double s) {
    return kappa > 0 ? std::sin(std::sqrt(kappa) * s) / std::sqrt(kappa)
                     : std::sinh(std::sqrt(-kappa) * s) / std::sqrt(-kappa);
  }
  static double dC(double kappa, double s) { return -kappa * S(kappa, s); }
  static double dS(double kappa, double s) { return C(kappa, s); }
  Steady(std::vector<PlantCoefficients> segments, ArmBase b, const Eigen::VectorXd& tau)
      : seg(std::move(segments)), base(b) {
    const int m = static_cast<int>(seg.size());
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(2 * m, 2 * m);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(2 * m);
    E(0, base == ArmBase::free ? 1 : 0) = 1.0;  // theta_S(0) = beta_1 = 0, or theta(0) = alpha_1 = 0
    for (int i = 0; i < m; ++i) {
      const double k = seg[i].c / seg[i].a, l = seg[i].l, EI = 1.0 / seg[i].d;
      const int row = 2 * i + 1;
      E(row, 2 * i) = EI * dC(k, l), E(row, 2 * i + 1) = EI * dS(k, l);  // the moment's jump: the couple
      if (i + 1 < m) {
        E(row, 2 * i + 3) = -1.0 / seg[i + 1].d;
        E(row + 1, 2 * i) = C(k, l), E(row + 1, 2 * i + 1) = S(k, l), E(row + 1, 2 * i + 2) = -1.0;
      }
      r(row) = tau(i);
    }
    coef = E.partialPivLu().solve(r);
  }
  [[nodiscard]] double at(int i, double s) const {
    const double k = seg[i].c / seg[i].a;
    return coef(2 * i) * C(k, s) + coef(2 * i + 1) * S(k, s);
  }
};

// max over the nodes of |theta - the closed form| / max |closed form|.
double steady_error(const CoupledPlant& p, const Steady& exact, const Eigen::VectorXd& tau) {
  const Eigen::VectorXd theta = coupled_steady_shape(p, tau);
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < p.segments(); ++i)
    for (int J = p.first[i]; J <= p.first[i + 1]; ++J) {
      const double e = exact.at(i, p.S[J] - p.S[p.first[i]]);
      worst = std::max(worst, std::abs(theta(J) - e));
      scale = std::max(scale, std::abs(e));
    }
  return worst / scale;
}

std::vector<PlantCoefficients> mixed() {
  return {PlantCoefficients{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0},
          PlantCoefficients{.a = 2.5, .b = -0.2, .c = -1.0, .d = 0.4, .l = 0.7},
          PlantCoefficients{.a = 0.6, .b = -1.0, .c = 1.5, .d = 2.0, .l = 1.3}};
}

}  // namespace

// N = 1: the seed's plant of one segment, its matrix and its torque's column to rounding.
TEST(CoupledPlant, OneSegmentIsTheSeedsPlant) {
  for (SpaceScheme scheme : {SpaceScheme::finite_difference, SpaceScheme::spectral}) {
    SegmentSpec s = default_scenario();
    s.space = scheme;
    s.N = scheme == SpaceScheme::spectral ? 16 : 32;
    s.viscosity = 0.0;  // the seed's plant, no numerical damping
    const ClosedLoop loop(s);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const export_detail::PlantBlock block = export_detail::plant_block(loop);
    const CoupledPlant p = coupled_plant({s.plant}, scheme, s.N);
    const Eigen::MatrixXd A(p.A);
    EXPECT_LE((A - block.M).cwiseAbs().maxCoeff(), 1e-12 * block.M.cwiseAbs().maxCoeff())
        << to_string(scheme);
    EXPECT_LE((p.B.col(0) - block.b).cwiseAbs().maxCoeff(), 1e-12 * block.b.cwiseAbs().maxCoeff());
  }
}

// Identical segments are one rod of length N l: on the spectral grids its slow modes to 1e-11, with
// the seed's base and clamped, for 1, 2, 4 and 8 segments.
TEST(CoupledPlant, IdenticalSegmentsHaveTheSpectrumOfOneRodOfTheirLength) {
  const PlantCoefficients p = PlantCoefficients{};
  for (ArmBase base : {ArmBase::free, ArmBase::clamped})
    for (int m : {1, 2, 4, 8}) {
      const CoupledPlant arm =
          coupled_plant(std::vector<PlantCoefficients>(m, p), SpaceScheme::spectral, 16, base);
      const Eigen::VectorXcd s = coupled_spectrum(arm);
      double worst = 0.0;
      for (int n = 0; n <= 2 * m; ++n)
        for (std::complex<double> z : rod_pair(p, m * p.l, n, base))
          worst = std::max(worst, nearest(s, z) / std::max(1.0, std::abs(z)));
      EXPECT_LE(worst, 1e-11) << m << " segments, " << to_string(base);
    }
}

// On finite differences the rod's modes converge at second order across the joints.
TEST(CoupledPlant, FiniteDifferencesConvergeAtSecondOrderAcrossTheJoints) {
  const PlantCoefficients p = PlantCoefficients{};
  ConvergenceStudy study("the slowest oscillating mode of two segments as one rod, finite differences");
  for (int N : {16, 32, 64, 128}) {
    const CoupledPlant arm = coupled_plant({p, p}, SpaceScheme::finite_difference, N);
    study.add(1.0 / N, N, nearest(coupled_spectrum(arm), rod_pair(p, 2.0, 3, ArmBase::free)[0]));
  }
  for (double o : study.observed_orders()) EXPECT_NEAR(o, 2.0, 0.1) << study.table();
}

// Segments that differ in every coefficient and length hold the closed-form steady shape under their
// couples (the angle continuous and the moment's jump the couple at every joint): spectral to 1e-12,
// finite differences at second order, with the seed's base and clamped.
TEST(CoupledPlant, DifferentSegmentsHoldTheClosedFormSteadyShape) {
  const Eigen::Vector3d tau(0.3, -0.2, 0.5);
  for (ArmBase base : {ArmBase::free, ArmBase::clamped}) {
    const Steady exact(mixed(), base, tau);
    EXPECT_LE(steady_error(coupled_plant(mixed(), SpaceScheme::spectral, 24, base), exact, tau), 1e-12)
        << to_string(base);
    ConvergenceStudy study("the steady shape of three different segments, finite differences");
    for (int N : {16, 32, 64, 128})
      study.add(1.0 / N, N,
                steady_error(coupled_plant(mixed(), SpaceScheme::finite_difference, N, base), exact, tau));
    for (double o : study.observed_orders()) EXPECT_NEAR(o, 2.0, 0.15) << study.table() << to_string(base);
  }
}

TEST(CoupledPlant, BadInputIsRefusedNamingTheSegment) {
  std::vector<PlantCoefficients> arm(3);
  arm[1].a = -1.0;
  try {
    (void)coupled_plant(arm, SpaceScheme::finite_difference, 16);
    FAIL() << "a negative a was accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "segment[2].plant.a");
  }
  EXPECT_THROW((void)coupled_plant({}, SpaceScheme::finite_difference, 16), FieldError);
  EXPECT_THROW((void)coupled_plant(std::vector<PlantCoefficients>(2), SpaceScheme::spectral, 2), FieldError);
}

// One segment's design on the coupled plant of one segment is its own loop: the same spectrum.
TEST(CoupledLoop, OneSegmentsDesignIsItsOwnLoop) {
  for (SpaceScheme scheme : {SpaceScheme::finite_difference, SpaceScheme::spectral}) {
    SegmentSpec s = default_scenario();
    s.space = scheme;
    s.N = scheme == SpaceScheme::spectral ? 16 : 32;
    s.viscosity = 0.0;
    const CoupledLoopSpectrum r = coupled_loop_spectrum({s}, ArmBase::free, ArmDesign::independent);
    ASSERT_TRUE(r.ok()) << r.message;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(ClosedLoop(s).matrix()), false);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
      worst = std::max(
          worst, nearest(r.eigenvalues, es.eigenvalues()(i)) / std::max(1.0, std::abs(es.eigenvalues()(i))));
    EXPECT_LE(worst, 1e-8) << to_string(scheme);
    EXPECT_NEAR(r.abscissa, r.design_abscissa[0], 1e-9);
  }
}

// The coupled loop's slowest modes are the PDE's, not a grid's: for 2 and 4 default segments the
// spectral loops of degree 16 and 24 and finite differences N = 64 agree on the rightmost
// eigenvalue (what MATH.md §16 reports: the independent designs lose the decay, or stability).
TEST(CoupledLoop, ItsSlowestModesConvergeAcrossGrids) {
  for (int m : {2, 4}) {
    std::vector<std::complex<double>> slowest;
    for (auto [scheme, N] : {std::pair{SpaceScheme::spectral, 16}, std::pair{SpaceScheme::spectral, 24},
                             std::pair{SpaceScheme::finite_difference, 64}}) {
      SegmentSpec s = default_scenario();
      s.space = scheme;
      s.N = N;
      s.viscosity = 0.0;
      const CoupledLoopSpectrum r =
          coupled_loop_spectrum(std::vector<SegmentSpec>(m, s), ArmBase::free, ArmDesign::independent);
      ASSERT_TRUE(r.ok()) << r.message;
      slowest.push_back(r.eigenvalues(0));
    }
    EXPECT_LE(std::abs(slowest[0] - slowest[1]), 1e-8 * std::abs(slowest[1])) << m;
    EXPECT_LE(std::abs(slowest[2] - slowest[1]), 1e-3 * std::abs(slowest[1])) << m;  // second order, N = 64
  }
}
