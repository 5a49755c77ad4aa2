// Tapered segments (MATH.md §12): the travel-time map against closed forms, the designs' spectra
// against their targets, the tapered plant on a manufactured solution, and the refusals.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/convergence.hpp"
#include "hyperarm/manufactured.hpp"
#include "hyperarm/tapered.hpp"
#include "spectrum_testing.hpp"

using namespace hyperarm;
using hyperarm::testing::error_spectrum;
using hyperarm::testing::slow_mode_error;

namespace {
// EI = (1 + alpha s)^2, I_rho constant, as a polynomial in x = s / l.
Taper quadratic_stiffness(double alpha, double l) {
  Taper t;
  t.law = TaperLaw::polynomial;
  t.stiffness = {1.0, 2.0 * alpha * l, alpha * alpha * l * l};
  return t;
}
Taper cone(double ratio) { return Taper{.law = TaperLaw::cone, .radius_ratio = ratio}; }
Taper three_profiles() {
  Taper t;
  t.law = TaperLaw::polynomial;
  t.stiffness = {1.2, -0.6, 0.2};
  t.inertia = {0.8, 0.4};
  t.foundation = {1.0, 0.5, -0.3};
  return t;
}

SegmentSpec tapered_spec(const Taper& t, SpaceScheme space, int N) {
  SegmentSpec s = default_scenario();
  s.taper = t;
  s.space = space;
  s.N = N;
  return s;
}
}  // namespace

// EI = (1 + alpha s)^2, I_rho = 1: sigma = ln(1 + alpha s) / (alpha sqrt(a)), m = sqrt(1 + alpha s),
// m_sigma / m = alpha sqrt(a) / 2 everywhere and m_sigma_sigma / m = alpha^2 a / 4: the reaction is the
// constant c - alpha^2 a / 4.
TEST(Taper, MapOfAQuadraticStiffnessIsItsClosedForm) {
  const PlantCoefficients p{.a = 1.7, .b = -0.4, .c = 2.5, .d = 0.8, .l = 1.3};
  const double alpha = 0.8, ra = std::sqrt(p.a);
  const LiouvilleMap m = liouville_map(p, quadratic_stiffness(alpha, p.l));
  ASSERT_TRUE(m.ok()) << m.message;
  // The reaction holds a second derivative: accurate to the map's tolerance (1e-10) of its scale.
  const double reaction_tol =
      1e-10 * (std::abs(p.c - alpha * alpha * p.a / 4) + std::pow(std::numbers::pi / m.L, 2));
  EXPECT_NEAR(m.L, std::log(1 + alpha * p.l) / (alpha * ra), 1e-14);
  EXPECT_NEAR(m.alpha0, alpha * ra / 2, 1e-12);
  EXPECT_NEAR(m.alphaL, alpha * ra / 2, 1e-12);
  EXPECT_NEAR(m.transformed.d, ra * p.d / std::sqrt(1 + alpha * p.l), 1e-14);
  for (double s : {0.0, 0.31, 0.77, 1.3}) {
    const double sigma = std::log(1 + alpha * s) / (alpha * ra);
    EXPECT_NEAR(m.sigma(s), sigma, 1e-13) << s;
    EXPECT_NEAR(m.s_of(sigma), s, 1e-13) << s;
    EXPECT_NEAR(m.gauge(s), std::sqrt(1 + alpha * s), 1e-14) << s;
    EXPECT_NEAR(m.reaction(sigma), p.c - alpha * alpha * p.a / 4, reaction_tol) << s;
    EXPECT_NEAR(m.reaction_integral(sigma), (p.c - alpha * alpha * p.a / 4) * sigma, reaction_tol) << s;
    // The steady shape: u = m phi solves u'' + k^2 u = 0, u(0) = 1, u'(0) = alpha_0 in sigma.
    const double k = std::sqrt(p.c - alpha * alpha * p.a / 4);
    const double u = std::cos(k * sigma) + m.alpha0 / k * std::sin(k * sigma);
    EXPECT_NEAR(m.steady_shape(s), u / std::sqrt(1 + alpha * s), 1e-11) << s;
  }
}

// A cone of radius r = 1 - (1 - rho) s / l: e = i = r^4 / <r^4>, so sigma = s / sqrt(a), m ~ r^2,
// m_sigma_sigma / m = 2 a r'^2 / r^2 and c r_1 / i = c (<r^4> / <r^2>) / r^2.
TEST(Taper, MapOfAConeIsItsClosedForm) {
  const PlantCoefficients p{.a = 2.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.5};
  const double rho = 0.5, ra = std::sqrt(p.a);
  const LiouvilleMap m = liouville_map(p, cone(rho));
  ASSERT_TRUE(m.ok()) << m.message;
  const double mean2 = (1 - std::pow(rho, 3)) / (3 * (1 - rho)),
               mean4 = (1 - std::pow(rho, 5)) / (5 * (1 - rho));
  const double dr = -(1 - rho) / p.l;
  EXPECT_NEAR(m.L, p.l / ra, 1e-14);
  EXPECT_NEAR(m.alpha0, 2 * ra * dr, 1e-12);
  EXPECT_NEAR(m.alphaL, 2 * ra * dr / rho, 1e-11);
  for (double s : {0.0, 0.4, 1.1, 1.5}) {
    const double r = 1 + dr * s;
    const double exact = p.c * (mean4 / mean2) / (r * r) - 2 * p.a * dr * dr / (r * r);
    EXPECT_NEAR(m.reaction(s / ra), exact, 1e-10 * (std::abs(exact) + std::pow(std::numbers::pi / m.L, 2)))
        << s;
  }
}

// Constant profiles given as functions take the tapered path (map, design in sigma, profile
// operators) and reproduce the uniform segment's loop: the same spectrum and feedback.
TEST(Taper, ConstantProfilesReproduceTheUniformSegment) {
  for (SpaceScheme space : {SpaceScheme::spectral, SpaceScheme::finite_difference}) {
    const int N = space == SpaceScheme::spectral ? 16 : 48;
    SegmentSpec u = tapered_spec(Taper{}, space, N);
    Taper ones;
    ones.stiffness_fn = ones.inertia_fn = ones.foundation_fn = [](double) { return 1.0; };
    ASSERT_FALSE(ones.is_uniform());
    const ClosedLoop a(u), b(tapered_spec(ones, space, N));
    ASSERT_TRUE(a.ok() && b.ok()) << b.message();
    ASSERT_NE(b.tapered(), nullptr);
    const double scale = Eigen::MatrixXd(a.matrix()).cwiseAbs().maxCoeff();
    EXPECT_LE((Eigen::MatrixXd(a.matrix()) - Eigen::MatrixXd(b.matrix())).cwiseAbs().maxCoeff(),
              1e-11 * scale);
    EXPECT_NEAR(a.reference_torque(), b.reference_torque(), 1e-12);
    EXPECT_LE((a.reference() - b.reference()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(a.law_offset(), b.law_offset(), 1e-10 * std::abs(a.law_offset()));
  }
}

// An additive reaction w (Taper::reaction_fn) is the reaction c r it adds to: with c = 0 and w
// constant, the plant, the design and the reference are those of the plant with c = w (the split
// c / 2 + w / 2 as well), and the steady shape is the closed form cos(sqrt(w / a) s).
TEST(Taper, AnAdditiveReactionIsTheReactionItAdds) {
  const double w = 1.7;
  SegmentSpec u = tapered_spec(Taper{}, SpaceScheme::spectral, 16);
  Taper ones;
  ones.stiffness_fn = ones.inertia_fn = ones.foundation_fn = [](double) { return 1.0; };
  u.taper = ones;
  u.plant.c = w;
  const ClosedLoop reference(u);
  ASSERT_TRUE(reference.ok()) << reference.message();
  const double scale = Eigen::MatrixXd(reference.matrix()).cwiseAbs().maxCoeff();
  for (double share : {0.0, 0.5}) {
    SegmentSpec v = u;
    v.plant.c = share * w;
    v.taper.reaction_fn = [w, share](double) { return (1.0 - share) * w; };
    ASSERT_FALSE(v.taper.is_uniform());
    EXPECT_DOUBLE_EQ(v.taper.reaction(v.plant.c, 0.3, v.plant.l), w);
    const ClosedLoop b(v);
    ASSERT_TRUE(b.ok()) << b.message();
    EXPECT_LE((Eigen::MatrixXd(reference.matrix()) - Eigen::MatrixXd(b.matrix())).cwiseAbs().maxCoeff(),
              1e-11 * scale)
        << share;
    EXPECT_NEAR(reference.reference_torque(), b.reference_torque(), 1e-12 * std::abs(b.reference_torque()));
    const LiouvilleMap map = liouville_map(v.plant, v.taper);
    ASSERT_TRUE(map.ok()) << map.message;
    const double k = std::sqrt(w / v.plant.a);
    for (double s : {0.0, 0.25 * v.plant.l, 0.7 * v.plant.l, v.plant.l}) {
      EXPECT_NEAR(map.steady_shape(s), std::cos(k * s), 1e-12) << s;
      EXPECT_NEAR(map.reaction(map.sigma(s)), w, 1e-9) << s;
    }
  }
  Taper bad = ones;
  bad.reaction_fn = [](double s) { return s > 0.5 ? std::nan("") : 0.0; };
  try {
    (void)liouville_map(u.plant, bad);
    FAIL() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "taper.reaction_fn");
  }
}

// The proof of a tapered design: on the spectral loop with the profiles in the weak form, the
// error system's spectrum is the observer target's and the closed loop's the union of both targets
// (in the travel-time coordinate: a = 1, length sigma(l)), to 1e-10 on the slow modes; finite
// differences converge to them at second order.
TEST(Taper, TaperedDesignsHaveTheTargetsSpectra) {
  const PlantCoefficients p{};
  for (const Taper& t : {cone(0.5), quadratic_stiffness(0.8, p.l), three_profiles()}) {
    const SegmentSpec s = tapered_spec(t, SpaceScheme::spectral, 24);
    const ClosedLoop loop(s);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const double L = loop.tapered()->map.L;
    const auto observer_target = target_spectrum(1.0, p.b, s.observer.cbar, L, 8);
    EXPECT_LE(slow_mode_error(error_spectrum(loop), observer_target, 10.0), 1e-10);
    const auto loop_target = closed_loop_target(s, 8);
    EXPECT_LE(slow_mode_error(closed_loop_spectrum(loop, {.modes = 0}).eigenvalues, loop_target, 10.0),
              1e-10);
    ConvergenceStudy fd("closed loop, finite differences");
    for (int N : {32, 64, 128}) {
      const ClosedLoop f(tapered_spec(t, SpaceScheme::finite_difference, N));
      ASSERT_TRUE(f.ok()) << f.message();
      fd.add(1.0 / N, N,
             slow_mode_error(closed_loop_spectrum(f, {.modes = 0}).eigenvalues, loop_target, 10.0));
    }
    for (double o : fd.observed_orders()) EXPECT_NEAR(o, 2.0, 0.15) << fd.table();
  }
}

// The tapered plant on a manufactured solution: second order in space and in time.
TEST(Taper, TaperedPlantConvergesAtSecondOrder) {
  const ManufacturedTaperedPlant m;
  const PlantCoefficients& p = m.base.plant;
  const auto error = [&m](int N, double dt) { return m.error(N, dt); };
  ConvergenceStudy space("tapered plant: space (dt = 1e-4)"), time("tapered plant: time (N = 256)");
  for (int N : {16, 32, 64}) space.add(p.l / N, N, error(N, 1e-4));
  for (double o : space.observed_orders()) EXPECT_GE(o, 1.9) << space.table();
  const double floor = error(256, 1e-4);
  for (double dt : {0.04, 0.02, 0.01}) time.add(dt, 0, error(256, dt));
  EXPECT_LT(floor, time.rows().back().error / 10) << "the spatial error must not mask the temporal one";
  for (double o : time.observed_orders()) EXPECT_GE(o, 1.9) << time.table();
}

// Without damping the conservative scheme conserves its discrete energy (the profiles weight the
// kinetic and the reaction terms, e_{j+1/2} the strain): Crank-Nicolson keeps it to rounding.
TEST(Taper, ConservativeSchemeConservesTheTaperedEnergy) {
  const PlantCoefficients p{.a = 2.0, .b = 0.0, .c = -1.5, .d = 1.0, .l = 1.0};
  const PlantRun run = simulate_plant(
      p, 64, 2.0, 0.01, [](double s) { return std::cos(std::numbers::pi * s) + 0.3 * s * s * (1.5 - s); },
      nullptr, nullptr, nullptr, true, Stepper::crank_nicolson, three_profiles());
  const double e0 = run.energy.front();
  for (std::size_t k = 1; k < run.energy.size(); ++k)
    EXPECT_LE(std::abs(run.energy[k] - e0), 1e-11 * e0) << k;
}

TEST(Taper, BadProfilesAreRefusedNamingTheProfile) {
  const PlantCoefficients p{};
  Taper negative;
  negative.law = TaperLaw::polynomial;
  negative.stiffness = {1.0, -1.5};  // EI < 0 beyond s = 2/3
  try {
    (void)liouville_map(p, negative);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "taper.stiffness");
    EXPECT_NE(std::string(e.what()).find("at s = "), std::string::npos) << e.what();
  }
  Taper nan_inertia;
  nan_inertia.inertia_fn = [](double s) { return s > 0.5 ? std::nan("") : 1.0; };
  EXPECT_THROW((void)liouville_map(p, nan_inertia), FieldError);
  EXPECT_THROW((void)liouville_map(p, Taper{.law = TaperLaw::cone, .radius_ratio = 0.0}), FieldError);
  // A kink in the stiffness puts a delta into m_sigma_sigma / m: too rough for the design.
  Taper kink;
  kink.stiffness_fn = [](double s) { return 1.0 + 0.5 * std::abs(s - 0.5); };
  const LiouvilleMap m = liouville_map(p, kink);
  EXPECT_EQ(m.status, Status::inaccurate);
  EXPECT_NE(m.message.find("too rough"), std::string::npos) << m.message;
  const ClosedLoop loop(tapered_spec(kink, SpaceScheme::spectral, 16));
  EXPECT_FALSE(loop.ok());
  EXPECT_NE(loop.message().find("too rough"), std::string::npos) << loop.message();
}

// Samples of polynomials of degree <= the fit's are fitted exactly: the table's map is the
// polynomial law's (equispaced and uneven positions).
TEST(Taper, TableOfSamplesOfPolynomialsIsThosePolynomials) {
  const PlantCoefficients p{};
  const Taper poly = three_profiles();
  Taper table;
  table.law = TaperLaw::table;
  table.positions = {0.0, 0.1, 0.25, 0.5, 0.6, 0.85, 1.0};
  for (double x : table.positions) {
    table.stiffness.push_back(poly.e(x, 1.0));
    table.inertia.push_back(poly.i(x, 1.0));
    table.foundation.push_back(poly.r(x, 1.0));
  }
  EXPECT_EQ(table.table_fit().degree, 5);  // min(n - 1, 2 sqrt 7)
  EXPECT_LE(table.table_fit().residual, 1e-14);
  const LiouvilleMap a = liouville_map(p, poly), b = liouville_map(p, table);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
  EXPECT_NEAR(b.L, a.L, 1e-13);
  EXPECT_NEAR(b.alpha0, a.alpha0, 1e-12);
  EXPECT_NEAR(b.alphaL, a.alphaL, 1e-12);
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(b.reaction(a.L * k / 10), a.reaction(a.L * k / 10), 1e-10) << k;
}

// Samples of smooth, non-polynomial profiles: the fit, and with it the travel time, converges
// spectrally in the number of samples; the design made from 17 samples has the targets' spectra.
TEST(Taper, TableOfASmoothProfileConvergesSpectrally) {
  const PlantCoefficients p{};
  const auto e = [](double x) { return std::exp(0.7 * x); };
  const auto i = [](double x) { return 1.0 / (1.0 + 0.3 * x); };
  Taper exact;
  exact.stiffness_fn = e;
  exact.inertia_fn = i;
  const double L = liouville_map(p, exact).L;
  std::vector<double> errors;
  for (int n : {5, 9, 17}) {
    const Taper t = sampled_taper(n, e, i);
    const LiouvilleMap m = liouville_map(p, t);
    ASSERT_TRUE(m.ok()) << m.message;
    errors.push_back(std::abs(m.L - L));
  }
  EXPECT_LT(errors[1], 1e-3 * errors[0]);
  EXPECT_LT(errors[2], 1e-10);
  const SegmentSpec s = tapered_spec(sampled_taper(17, e, i), SpaceScheme::spectral, 24);
  const ClosedLoop loop(s);
  ASSERT_TRUE(loop.ok()) << loop.message();
  EXPECT_LE(
      slow_mode_error(closed_loop_spectrum(loop, {.modes = 0}).eigenvalues, closed_loop_target(s, 8), 10.0),
      1e-10);
}

TEST(Taper, BadTablesAreRefusedNamingTheField) {
  const auto one = [](double) { return 1.0; };
  auto field_of = [](const Taper& t) {
    try {
      t.validate("segment[1].taper");
    } catch (const FieldError& e) {
      return e.field + ": " + e.rest;
    }
    return std::string("accepted");
  };
  auto expect = [&](const Taper& t, const std::string& field, const std::string& words) {
    const std::string got = field_of(t);
    EXPECT_EQ(got.substr(0, got.find(':')), field) << got;
    EXPECT_NE(got.find(words), std::string::npos) << got;
  };
  Taper t = sampled_taper(
      6, [](double x) { return 1.0 + x; }, one);
  EXPECT_EQ(field_of(t), "accepted");
  Taper short_inertia = t;
  short_inertia.inertia.pop_back();
  expect(short_inertia, "segment[1].taper.inertia", "has 5 samples");
  Taper unordered = t;
  std::swap(unordered.positions[2], unordered.positions[3]);
  expect(unordered, "segment[1].taper.positions", "must increase");
  Taper partial = t;
  partial.positions.back() = 0.9;
  expect(partial, "segment[1].taper.positions", "from 0 to 1");
  Taper negative = t;
  negative.stiffness[4] = -0.2;
  expect(negative, "segment[1].taper.stiffness", "s/l = 0.8");
  Taper high = t;
  high.fit_degree = 6;
  expect(high, "segment[1].taper.fit_degree", "at least 7 samples");
  // A step in the stiffness: no smooth fit of degree 2 sqrt(n) follows it.
  Taper step = sampled_taper(
      25, [](double x) { return x < 0.5 ? 1.0 : 2.0; }, one);
  expect(step, "segment[1].taper.stiffness", "too rough");
  EXPECT_THROW((void)liouville_map(PlantCoefficients{}, step), FieldError);
}

// The kernels of the transformed problem (the cone's k0, k1 with their reaction profile, kappa with
// its Robin edge) meet their error estimates: the spectral solver's Chebyshev tail bounds its error
// against a degree-32 solution, and the marching solver's estimate is its error to within a factor 2.
TEST(Taper, TransformedKernelsMeetTheirErrorEstimates) {
  const SegmentSpec spec = default_scenario();
  const LiouvilleMap map = liouville_map(spec.plant, cone(0.5));
  ASSERT_TRUE(map.ok()) << map.message;
  const ReactionProfile reaction = [&map](double sigma) { return map.reaction(sigma); };
  const GoursatProblem problems[] = {observer_k0_problem(map.transformed, spec.observer, reaction),
                                     observer_k1_problem(map.transformed, spec.observer, reaction),
                                     tapered_kappa_problem(map, spec.controller.cbar)};
  for (const GoursatProblem& p : problems) {
    const GoursatSolution ref = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = 32});
    ASSERT_TRUE(ref.ok()) << ref.summary().message;
    auto error = [&](const GoursatSolution& s) {
      double e = 0.0;
      for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= i; ++j) {
          const double x = p.L * i / 20, y = p.L * j / 20;
          e = std::max(e, std::abs(s(x, y) - ref(x, y)));
        }
      return e;
    };
    for (int degree : {8, 10, 12}) {
      const GoursatSolution s = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = degree});
      ASSERT_TRUE(s.ok()) << s.summary().message;
      EXPECT_LE(error(s), s.summary().error_estimate) << "degree " << degree;
    }
    for (int M : {32, 64}) {
      const GoursatSolution s = solve_goursat(p, {.method = GoursatMethod::marching, .grid = M});
      ASSERT_TRUE(s.ok()) << s.summary().message;
      const double ratio = s.summary().error_estimate / error(s);
      EXPECT_GE(ratio, 0.5) << "M = " << M;
      EXPECT_LE(ratio, 2.0) << "M = " << M;
    }
  }
}
