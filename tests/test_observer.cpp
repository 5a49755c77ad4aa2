#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "hyperarm/convergence.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/quadrature.hpp"
#include "hyperarm/spectrum.hpp"

using namespace hyperarm;

namespace {
struct Case {
  PlantCoefficients plant;
  ObserverTarget target;
};
std::vector<Case> cases() {
  return {
      {{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0},
       {.cbar = -2.0, .theta = 0.5, .C0 = 0.0, .C1 = 0.0}},
      {{.a = 2.5, .b = -0.3, .c = -1.0, .d = 0.7, .l = 1.7},
       {.cbar = -1.5, .theta = 0.2, .C0 = 0.4, .C1 = -0.3}},
      {{.a = 0.6, .b = -1.0, .c = 6.0, .d = 2.0, .l = 0.8},
       {.cbar = -3.0, .theta = 1.0, .C0 = -1.1, .C1 = 0.9}},
  };
}
// Relative errors of the five slowest modes against the target.
double five_mode_error(const ObserverDesign& d, const SpectrumResult& s) {
  const auto target = slowest_modes(target_spectrum(d.plant.a, d.plant.b, d.target.cbar, d.plant.l, 60), 5);
  const auto got = slowest_modes(s.eigenvalues, 5);
  double e = 0;
  for (int k = 0; k < 5; ++k) e = std::max(e, std::abs(got[k] - target[k]) / std::abs(target[k]));
  return e;
}
}  // namespace

TEST(Observer, GainsSatisfyTheirIntegralEquations) {
  // Residual of (4.23)-(4.24), corrected, at points off the nodes, with an independent
  // 60-point Gauss rule on each side of the diagonal and the kernels' closed forms.
  for (const auto& [plant, t] : cases()) {
    auto d = design_observer(plant, t);
    ASSERT_TRUE(d.ok()) << d.message;
    const double a = plant.a, l = plant.l;
    const auto gl = gauss_legendre(60, 0.0, 1.0);
    for (double r : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const double s = r * l;
      double i10 = 0, i11 = 0;
      for (std::size_t q = 0; q < gl.size(); ++q) {
        const double zl = s * gl.nodes[q], wl = s * gl.weights[q];
        const double zu = s + (l - s) * gl.nodes[q], wu = (l - s) * gl.weights[q];
        i10 += wl * d.kernels.k0.exact(s, zl).k * d.k10(zl) + wu * d.kernels.k1.exact(s, zu).k * d.k10(zu);
        i11 += wl * d.kernels.k0.exact(s, zl).k * d.k11(zl) + wu * d.kernels.k1.exact(s, zu).k * d.k11(zu);
      }
      const auto k0s = d.kernels.k0.exact(s, 0.0), k1s = d.kernels.k1.exact(s, l);
      EXPECT_NEAR(d.k10(s) - i10, -a * k0s.kz - a * d.k00 * k0s.k, 1e-11) << s;
      EXPECT_NEAR(d.k11(s) - i11, a * k1s.kz + a * d.k01 * k1s.k, 1e-11) << s;
    }
    EXPECT_LE(d.residual, 1e-13);
    EXPECT_LE(d.equation_residual, 1e-10);  // the design's own check agrees with the one above
    EXPECT_TRUE(d.warnings.empty());
    EXPECT_NEAR(d.predicted_decay_rate, -plant.b / 2, 1e-15);
  }
}

// The gains' error in their integral equations is a status: the trapezoid rule's falls at order 2
// with the nodes, the naive rule's at order 1, and a design above gains_tolerance is inaccurate.
TEST(Observer, GainsAccuracyIsAStatus) {
  const PlantCoefficients plant;
  const ObserverTarget t;
  auto res = [&](FredholmRule rule, int n) {
    ObserverDesignOptions o;
    o.fredholm.rule = rule;
    o.fredholm.nodes = n;
    o.gains_tolerance = 1e300;  // computed, never above
    const ObserverDesign d = design_observer(plant, t, o);
    EXPECT_TRUE(d.ok()) << d.message;
    return d.equation_residual;
  };
  // gains_tolerance = 0 is no check: the residual is not computed (it costs about half a design).
  ObserverDesignOptions unchecked;
  unchecked.gains_tolerance = 0;
  const ObserverDesign bare = design_observer(plant, t, unchecked);
  EXPECT_TRUE(bare.ok()) << bare.message;
  EXPECT_LT(bare.equation_residual, 0.0);
  EXPECT_NEAR(std::log2(res(FredholmRule::trapezoid, 16) / res(FredholmRule::trapezoid, 32)), 2.0, 0.1);
  EXPECT_NEAR(std::log2(res(FredholmRule::naive, 32) / res(FredholmRule::naive, 64)), 1.0, 0.1);
  ObserverDesignOptions o;
  o.fredholm.rule = FredholmRule::naive;
  o.fredholm.nodes = 16;
  const ObserverDesign d = design_observer(plant, t, o);
  EXPECT_EQ(d.status, Status::inaccurate);
  EXPECT_NE(d.message.find("raise FredholmOptions::nodes"), std::string::npos) << d.message;
}

TEST(Observer, SpectrumEqualsTargetFiniteDifferences) {
  for (const auto& [plant, t] : cases()) {
    auto d = design_observer(plant, t);
    ASSERT_TRUE(d.ok());
    ConvergenceStudy st("fd spectrum");
    for (int N : {100, 200, 400}) {
      auto s = error_system_spectrum(d, {.discretisation = Discretisation::finite_difference, .N = N});
      ASSERT_TRUE(s.ok()) << s.message;
      st.add(plant.l / N, N, five_mode_error(d, s));
      if (N == 400) {
        EXPECT_LE(five_mode_error(d, s), 1e-4);
        EXPECT_NEAR(s.spectral_abscissa, plant.b / 2, 1e-8);
      }
    }
    for (double p : st.observed_orders()) EXPECT_GE(p, 1.9) << st.table();
  }
}

// The relative error of the m slowest eigenvalues against the exact target, measured as
// SpectrumCheck estimates it (nearest target value, relative to max(1, |lambda|)).
double measured_spectrum_error(const SpectrumResult& s, const std::vector<std::complex<double>>& target, int m) {
  return spectrum_difference(s.eigenvalues, target, m);
}

TEST(Observer, SpectrumErrorEstimateTracksTheTrueError) {
  for (const auto& [plant, t] : cases()) {
    const auto d = design_observer(plant, t);
    ASSERT_TRUE(d.ok());
    const auto target = observer_target(d, 40);
    for (int N : {50, 100, 200, 400}) {
      const auto s = error_system_spectrum(
          d, {.discretisation = Discretisation::finite_difference, .N = N, .check = {.modes = 10}});
      ASSERT_TRUE(s.ok()) << s.message;
      const double truth = measured_spectrum_error(s, target, 10);
      EXPECT_GT(s.error_estimate, 0.7 * truth) << "N = " << N;
      EXPECT_LT(s.error_estimate, 1.5 * truth) << "N = " << N;
    }
    // Collocation: the estimate is the coarser spectrum's error, an upper bound.
    for (int N : {8, 12, 16}) {
      const auto s = error_system_spectrum(
          d, {.discretisation = Discretisation::collocation, .N = N, .check = {.modes = 6}});
      ASSERT_TRUE(s.ok()) << s.message;
      EXPECT_GE(s.error_estimate, measured_spectrum_error(s, target, 6)) << "N = " << N;
    }
  }
}

TEST(Observer, SpectrumAccuracyIsAStatus) {
  const auto d = design_observer(PlantCoefficients{}, ObserverTarget{});
  ASSERT_TRUE(d.ok());
  const auto s = error_system_spectrum(
      d, {.discretisation = Discretisation::finite_difference, .N = 16, .check = {.modes = 10, .tolerance = 1e-3}});
  EXPECT_EQ(s.status, Status::inaccurate);
  EXPECT_GT(s.error_estimate, 1e-3);
  EXPECT_NE(s.message.find("raise SpectrumOptions::N"), std::string::npos) << s.message;
  const auto fine = error_system_spectrum(
      d, {.discretisation = Discretisation::finite_difference, .N = 400, .check = {.modes = 10, .tolerance = 1e-3}});
  EXPECT_TRUE(fine.ok()) << fine.message;
  // Without modes there is no estimate.
  EXPECT_LT(error_system_spectrum(d, {.N = 100}).error_estimate, 0.0);
  // A tolerance that no coarser grid can check is not a success (N / 2 below the smallest N).
  for (int N : {4, 5, 6, 7}) {
    const auto small = error_system_spectrum(d, {.discretisation = Discretisation::finite_difference,
                                                 .N = N,
                                                 .check = {.modes = 2, .tolerance = 1e-3}});
    EXPECT_EQ(small.status, Status::unverified) << N << ": " << small.message;
    EXPECT_NE(small.message.find("raise SpectrumOptions::N"), std::string::npos) << small.message;
    const auto unchecked = error_system_spectrum(
        d,
        {.discretisation = Discretisation::finite_difference, .N = N, .check = {.modes = 2, .tolerance = 0}});
    EXPECT_TRUE(unchecked.ok()) << unchecked.message;  // no tolerance asked: nothing to verify
  }
}

// Gains that overflow are a status, never a success with values that are not numbers.
TEST(Observer, GainsOutOfDoubleRangeAreNotASuccess) {
  const auto d = design_observer(PlantCoefficients{.c = 1e308}, ObserverTarget{});
  EXPECT_EQ(d.status, Status::not_finite) << d.message;
  EXPECT_FALSE(d.ok());
}

TEST(Observer, SpectrumEqualsTargetCollocation) {
  for (const auto& [plant, t] : cases()) {
    auto d = design_observer(plant, t);
    auto s = error_system_spectrum(d, {.discretisation = Discretisation::collocation, .N = 32});
    ASSERT_TRUE(s.ok());
    EXPECT_LE(five_mode_error(d, s), 1e-10);
  }
}

TEST(Observer, VariableReactionProfileKeepsTheTargetSpectrum) {
  // The target does not depend on c(s): kernels by the high-order method with variable lambda,
  // gains, and the error system with c(s) verified end to end by its spectrum.
  PlantCoefficients plant{.a = 1.2, .b = -0.4, .c = 0.0, .d = 1.0, .l = 1.1};
  ObserverTarget t{.cbar = -2.0, .theta = 0.3, .C0 = 0.2, .C1 = -0.1};
  ReactionProfile c = [](double s) { return 2.0 + std::sin(2.0 * s) - s * s; };
  ObserverDesignOptions o;
  o.kernel = {.method = GoursatMethod::high_order, .degree = 20};
  o.fredholm.nodes = 24;
  auto d = design_observer(plant, t, o, c);
  ASSERT_TRUE(d.ok()) << d.message;
  EXPECT_LE(d.residual, 1e-12);
  auto s = error_system_spectrum(d, {.discretisation = Discretisation::collocation, .N = 32});
  EXPECT_LE(five_mode_error(d, s), 1e-9);
  auto f = error_system_spectrum(d, {.discretisation = Discretisation::finite_difference, .N = 400});
  EXPECT_LE(five_mode_error(d, f), 1e-4);
  // Without the observer's correction for c(s) (constant-c kernels), the spectrum is off.
  PlantCoefficients mean = plant;
  mean.c = 2.0;
  auto wrong = design_observer(mean, t);
  wrong.reaction = c;
  EXPECT_GT(five_mode_error(wrong, error_system_spectrum(
                                       wrong, {.discretisation = Discretisation::collocation, .N = 32})),
            1e-3);
}

TEST(Observer, PaperVariantIsUnstable) {
  // Erratum E3: a = 1, b = -0.5, c = 3, l = 1, cbar = -2: an eigenvalue at +1.39.
  PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  ObserverTarget t{.cbar = -2.0, .theta = 0.5};
  auto d = design_observer(plant, t, {.variant = ObserverVariant::paper});
  ASSERT_TRUE(d.ok());
  for (auto disc : {Discretisation::finite_difference, Discretisation::collocation}) {
    auto s = error_system_spectrum(
        d, {.discretisation = disc, .N = disc == Discretisation::collocation ? 32 : 400});
    EXPECT_GT(s.spectral_abscissa, 1.3);
    EXPECT_LT(s.spectral_abscissa, 1.5);
  }
}

TEST(Observer, TargetChecksAndDecayRate) {
  PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  auto d0 = design_observer(plant, {.cbar = 0.0});  // the paper's choice: must run, with a warning
  ASSERT_TRUE(d0.ok());
  ASSERT_FALSE(d0.warnings.empty());
  EXPECT_NE(d0.warnings[0].find("ObserverTarget::cbar >= 0"), std::string::npos);
  EXPECT_LE(d0.predicted_decay_rate, 0.0);
  PlantCoefficients undamped = plant;
  undamped.b = 0.0;
  EXPECT_FALSE(design_observer(undamped, {}).warnings.empty());
  // Overdamped slow mode: the rate is min over modes of -Re lambda.
  PlantCoefficients heavy{.a = 1.0, .b = -4.0, .c = 1.0, .d = 1.0, .l = 1.0};
  const double rate = predicted_decay_rate(heavy.a, heavy.b, -1.0, heavy.l);
  double brute = INFINITY;
  for (auto l : target_spectrum(heavy.a, heavy.b, -1.0, heavy.l, 200)) brute = std::min(brute, -l.real());
  EXPECT_NEAR(rate, brute, 1e-14);
  EXPECT_NEAR(rate, 2.0 - std::sqrt(3.0), 1e-14);
}

TEST(Observer, IllConditionedTransformGivesNoGains) {
  PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  ObserverDesignOptions o;
  o.fredholm.max_condition = 1.5;  // every transform here has cond > 1.5
  auto d = design_observer(plant, {.cbar = -2.0, .theta = 0.5}, o);
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.status, Status::transform_failed);
  EXPECT_NE(d.message.find("the observer target cbar = -2"), std::string::npos) << d.message;
  EXPECT_TRUE(d.k10.values.empty());
  EXPECT_THROW((void)error_system_spectrum(d), std::invalid_argument);
}

namespace hyperarm {
namespace {
// The target spectrum and the decay rate at the ends of the ranges: finite, and still the roots of
// lambda^2 - b lambda + omega_n^2 = 0 (their sum b, their product omega_n^2, to rounding).
TEST(Observer, TargetSpectrumHasNoOverflow) {
  for (double b : {-1e300, -1e200, -1e160, -0.5, 1e300}) {
    for (double cbar : {-2.0, -1e300, 1e300}) {
      const auto t = target_spectrum(1.0, b, cbar, 1.0, 3);
      for (std::size_t k = 0; k + 1 < t.size(); k += 2) {
        const double w2 = std::pow(static_cast<double>(k / 2) * std::numbers::pi, 2) - cbar;
        ASSERT_TRUE(std::isfinite(t[k].real()) && std::isfinite(t[k].imag()) &&
                    std::isfinite(t[k + 1].real()) && std::isfinite(t[k + 1].imag()))
            << b << " " << cbar;
        const double scale = std::max(std::abs(b), std::sqrt(std::abs(w2)));
        EXPECT_LE(std::abs(t[k] + t[k + 1] - b), 1e-14 * scale) << b << " " << cbar;
        EXPECT_LE(std::abs(t[k] * t[k + 1] - w2),
                  1e-13 * std::max(std::abs(w2), 1e-300 + std::abs(t[k] * t[k + 1])))
            << b << " " << cbar;
      }
      EXPECT_TRUE(std::isfinite(predicted_decay_rate(1.0, b, cbar, 1.0))) << b << " " << cbar;
    }
  }
  // In the ordinary range the result is the plain formula's, bit for bit.
  const auto t = target_spectrum(1.0, -0.5, -2.0, 1.0, 2);
  EXPECT_EQ(t[0], -0.25 + std::sqrt(std::complex<double>(0.0625 - 2.0, 0.0)));
}
}  // namespace
}  // namespace hyperarm
