#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/convergence.hpp"
#include "hyperarm/manufactured.hpp"

using namespace hyperarm;

namespace {
using Manufactured = ManufacturedPlant;

double run_error(const Manufactured& m, int N, double dt, double T) {
  auto run = simulate_plant(
      m.plant, N, T, dt, [&](double s) { return m.q(0, s); }, [&](double s) { return m.qt(0, s); },
      [&](double t) { return m.torque(t); }, [&](double t, double s) { return m.source(t, s); });
  double e = 0;
  for (int j = 0; j <= N; ++j) e = std::max(e, std::abs(run.q[j] - m.q(T, j * m.plant.l / N)));
  return e;
}

SegmentSpec base() {
  SegmentSpec sp;
  sp.N = 64;
  sp.initial_shape = [](double s) { return 0.2 * std::cos(1.3 * s) + 0.1; };
  return sp;
}
}  // namespace

TEST(ClosedLoop, PlantSecondOrderInSpace) {
  Manufactured m;
  ConvergenceStudy st("space");
  for (int N : {16, 32, 64}) st.add(m.plant.l / N, N, run_error(m, N, 1e-4, 1.0));
  for (double o : st.observed_orders()) EXPECT_GE(o, 1.9) << st.table();
}

TEST(ClosedLoop, PlantSecondOrderInTime) {
  Manufactured m;
  ConvergenceStudy st("time");
  const double ref_space = run_error(m, 256, 1e-4, 1.0);  // spatial error floor at N = 256
  for (double dt : {0.04, 0.02, 0.01}) st.add(dt, 0, run_error(m, 256, dt, 1.0));
  EXPECT_LT(ref_space, st.rows().back().error / 10) << "spatial error must not mask the temporal one";
  for (double o : st.observed_orders()) EXPECT_GE(o, 1.9) << st.table();
}

TEST(ClosedLoop, CrankNicolsonConservesDiscreteEnergy) {
  PlantCoefficients p{.a = 2.0, .b = 0.0, .c = -1.5, .d = 1.0, .l = 1.0};
  auto run = simulate_plant(
      p, 64, 2.0, 0.01, [](double s) { return std::cos(std::numbers::pi * s) + 0.3 * s * s * (1.5 - s); },
      nullptr, nullptr, nullptr, true);
  const double e0 = run.energy.front();
  double worst = 0.0;
  for (std::size_t k = 1; k < run.energy.size(); ++k)
    worst = std::max(worst, std::abs(run.energy[k] - run.energy[k - 1]) / e0);
  EXPECT_LE(worst, 1e-13);
  EXPECT_LE(std::abs(run.energy.back() - e0) / e0, 1e-11);
}

// One Crank-Nicolson step solves (I - dt/2 M) x1 = (I + dt/2 M) x0 + dt f: residual at rounding, on
// a block upper triangular M (its factorisation has two diagonal blocks and entries above them)
// and on a closed loop's plant + observer; a clone steps alike and does not share the work space.
TEST(ClosedLoop, CrankNicolsonStepSolvesItsSystem) {
  const int n = 40;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, -2.0 - 0.1 * i);
    if (i + 1 < n && i + 1 != n / 2) t.emplace_back(i, i + 1, 1.0 + 0.01 * i);
    if (i > 0 && i != n / 2) t.emplace_back(i, i - 1, 0.7);
    if (i < n / 2) t.emplace_back(i, n / 2 + (i % (n / 2)), 0.3);  // coupling to the second block only
  }
  SparseMatrix block(n, n);
  block.setFromTriplets(t.begin(), t.end());
  const SegmentSpec spec = default_scenario();
  const ClosedLoop loop(spec);
  for (const SparseMatrix& M : {block, loop.open_matrix()}) {
    const double dt = 0.05;
    CrankNicolson cn(M, dt);
    ASSERT_TRUE(cn.ok()) << cn.message();
    Eigen::VectorXd x0(M.rows()), f(M.rows());
    for (Eigen::Index i = 0; i < x0.size(); ++i) {
      x0(i) = std::sin(0.3 * double(i)) + 0.1;
      f(i) = std::cos(0.7 * double(i));
    }
    Eigen::VectorXd x1 = x0, x2 = x0;
    const Forcing forcing = [&f](double) -> const Eigen::VectorXd& { return f; };
    cn.step(0.0, x1, forcing);
    SparseMatrix I(M.rows(), M.cols());
    I.setIdentity();
    const Eigen::VectorXd rhs = (I + 0.5 * dt * M) * x0 + dt * f;
    EXPECT_LE(((I - 0.5 * dt * M) * x1 - rhs).norm(), 1e-14 * rhs.norm());
    auto copy = cn.clone();
    copy->step(0.0, x2, forcing);
    EXPECT_EQ(x1, x2);
    EXPECT_TRUE(copy->same_system(cn));
    EXPECT_FALSE(CrankNicolson(M, dt).same_system(cn));  // the same matrix factored again: another system
    // Many states at once (more than one block of 32), each under its own held forcing: step() on
    // each, bit for bit.
    std::vector<Eigen::VectorXd> xs(45), fs(45);
    std::vector<Eigen::VectorXd*> px;
    std::vector<const Eigen::VectorXd*> pf;
    for (int k = 0; k < 45; ++k) {
      xs[k] = x0 * (1.0 + 0.1 * k);
      fs[k] = f * std::cos(double(k));
      px.push_back(&xs[k]);
      pf.push_back(&fs[k]);
    }
    std::vector<Eigen::VectorXd> one = xs;
    copy->step_held(px, pf);
    for (int k = 0; k < 45; ++k) {
      cn.step(0.0, one[k], [&](double) -> const Eigen::VectorXd& { return fs[k]; });
      EXPECT_EQ(xs[k], one[k]) << k;
    }
    pf.pop_back();
    EXPECT_THROW(cn.step_held(px, pf), std::invalid_argument);
  }
}

TEST(ClosedLoop, OutputFeedbackSpectrumIsTheUnionOfTargets) {
  struct P {
    PlantCoefficients plant;
    ObserverTarget obs;
    double cbar_c;
  };
  for (const P& c : std::vector<P>{
           {{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0}, {.cbar = -2.0}, -4.0},
           {{.a = 1.7, .b = -0.3, .c = 1.0, .d = 0.5, .l = 1.4},
            {.cbar = -1.0, .theta = 0.3, .C0 = 0.2, .C1 = -0.1},
            -2.5},
           {{.a = 0.8, .b = -0.8, .c = -0.5, .d = 2.0, .l = 0.9}, {.cbar = -3.0, .theta = 0.8}, -1.5}}) {
    for (auto type : {ControllerType::output_feedback, ControllerType::state_feedback}) {
      SegmentSpec sp = base();
      sp.plant = c.plant;
      sp.observer = c.obs;
      sp.controller = {.type = type, .cbar = c.cbar_c};
      sp.N = 100;
      ClosedLoop loop(sp);
      ASSERT_TRUE(loop.ok()) << loop.message();
      auto s = closed_loop_spectrum(loop);
      const auto got = slowest_modes(s.eigenvalues, 8);
      const auto want = slowest_modes(closed_loop_target(sp, 30), 8);
      for (int k = 0; k < 8; ++k) EXPECT_LE(std::abs(got[k] - want[k]) / std::abs(want[k]), 1e-3) << k;
      EXPECT_NEAR(s.spectral_abscissa, c.plant.b / 2, 1e-8);
    }
  }
}

TEST(ClosedLoop, PaperLawDoesNotStabilise) {
  // Erratum E5: a = 1, b = -0.5, l = 1, c = 2, cbar = -4: closed-loop abscissa +0.79.
  SegmentSpec sp = base();
  sp.plant = {.a = 1.0, .b = -0.5, .c = 2.0, .d = 1.0, .l = 1.0};
  sp.observer = {.cbar = -4.0};
  sp.controller.type = ControllerType::paper;
  sp.N = 100;
  auto s = closed_loop_spectrum(ClosedLoop(sp));
  EXPECT_GT(s.spectral_abscissa, 0.7);
  EXPECT_LT(s.spectral_abscissa, 0.9);
  sp.controller.type = ControllerType::output_feedback;
  EXPECT_LT(closed_loop_spectrum(ClosedLoop(sp)).spectral_abscissa, 0.0);
}

TEST(ClosedLoop, ObserverErrorDecaysAtTheTargetRate) {
  SegmentSpec sp = base();
  auto sim = simulate(ClosedLoop(sp), {.t_end = 40.0, .dt = 0.01});
  ASSERT_TRUE(sim.ok()) << sim.message;
  EXPECT_NEAR(sim.observer_decay_rate, sim.predicted_decay_rate, 0.05 * sim.predicted_decay_rate);
  EXPECT_NEAR(sim.predicted_decay_rate, 0.25, 1e-15);
  EXPECT_LT(sim.final_error, 1e-3 * sim.series.front().tracking_error);
}

TEST(ClosedLoop, TracksAReachableReference) {
  SegmentSpec sp = base();
  sp.initial_shape = nullptr;
  sp.reference.active = true;
  sp.reference.curve = [](double s) { return 0.3 * s; };  // not reachable: projected through q^d(l) = 0.3
  ClosedLoop loop(sp);
  ASSERT_TRUE(loop.ok()) << loop.message();
  EXPECT_GT(loop.projection_error(), 0.01);
  EXPECT_NEAR(loop.reference()(sp.N), 0.3, 1e-14);
  auto sim = simulate(loop, {.t_end = 40.0, .dt = 0.01});
  EXPECT_LT(std::abs(sim.series.back().ql - 0.3), 2e-3);
  EXPECT_LT(sim.final_error, 2e-3);
  EXPECT_GT(sim.settling_time, 0.0);
  EXPECT_LT(sim.settling_time, 40.0);
}

TEST(ClosedLoop, NoiseSamplingAndSaturation) {
  SegmentSpec sp = base();
  sp.initial_shape = [](double s) { return 0.1 * std::cos(1.3 * s) + 0.05; };
  sp.sensors = {.noise = 1e-3, .sample_period = 0.02, .seed = 7};
  sp.tau_max = 0.8;  // the unsaturated law asks for 0.89 at the start
  auto a = simulate(ClosedLoop(sp), {.t_end = 20.0, .dt = 0.01});
  auto b = simulate(ClosedLoop(sp), {.t_end = 20.0, .dt = 0.01});
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_LE(a.max_abs_tau, 0.8 + 1e-15);
  EXPECT_GE(a.max_abs_tau, 0.8 - 1e-15);              // saturation was active
  EXPECT_EQ(a.series.back().ql, b.series.back().ql);  // same seed, same run
  EXPECT_LT(a.final_error, 0.1 * a.series.front().tracking_error);
  sp.sensors.seed = 8;
  EXPECT_NE(simulate(ClosedLoop(sp), {.t_end = 20.0, .dt = 0.01}).series.back().ql, a.series.back().ql);
  // The physics of saturation: with |tau| <= 0.6 this unstable segment (c = 3) cannot be held.
  sp.tau_max = 0.6;
  EXPECT_GT(simulate(ClosedLoop(sp), {.t_end = 20.0, .dt = 0.01}).final_error, 1.0);
}

TEST(ClosedLoop, ImplicitSchemeTakesPhysicalStepsExplicitRefuses) {
  // Physical coefficients: a = EI / I_rho ~ 1e6 (wave speed 1 km/s on a 1 m segment).
  SegmentSpec sp = base();
  sp.plant =
      PlantCoefficients::from_physical({.EI = 50.0, .I_rho = 5e-5, .b1 = 5e-5, .c1 = -1.0e-4, .l = 1.0});
  sp.observer.cbar = -2e6;
  sp.controller.cbar = -4e6;
  ClosedLoop loop(sp);
  ASSERT_TRUE(loop.ok()) << loop.message();
  auto sim = simulate(loop, {.t_end = 0.05, .dt = 1e-4, .scheme = TimeScheme::crank_nicolson});
  ASSERT_TRUE(sim.ok()) << sim.message;
  EXPECT_TRUE(std::isfinite(sim.final_error));
  EXPECT_LT(sim.final_error, sim.series.front().tracking_error);
  try {
    (void)simulate(loop, {.t_end = 0.05, .dt = 1e-4, .scheme = TimeScheme::rk4});
    FAIL() << "RK4 must refuse a step above its limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the explicit (RK4) stability limit"), std::string::npos)
        << e.what();
  }
  // Below the limit RK4 agrees with Crank–Nicolson.
  SegmentSpec slow = base();
  ClosedLoop l2(slow);
  const double lim = rk4_step_limit(l2.matrix());
  auto r = simulate(l2, {.t_end = 1.0, .dt = 0.5 * lim, .scheme = TimeScheme::rk4});
  auto c = simulate(l2, {.t_end = 1.0, .dt = 1e-4});  // fine-step Crank–Nicolson reference
  EXPECT_NEAR(r.series.back().ql, c.series.back().ql, 1e-4);
}

TEST(ClosedLoop, BackboneOfAStraightAndABentArm) {
  auto straight = backbone({std::vector<double>(11, 0.0), std::vector<double>(11, 0.0)}, {1.0, 0.5});
  EXPECT_NEAR(straight.back().first, 1.5, 1e-15);
  EXPECT_NEAR(straight.back().second, 0.0, 1e-15);
  // Constant curvature: q(s) = k s -> a circular arc of radius 1/k.
  const int N = 400;
  const double k = 1.0;
  std::vector<double> q(N + 1);
  for (int j = 0; j <= N; ++j) q[j] = k * j / double(N);
  auto arc = backbone({q}, {1.0});
  EXPECT_NEAR(arc.back().first, std::sin(1.0), 1e-5);
  EXPECT_NEAR(arc.back().second, 1.0 - std::cos(1.0), 1e-5);
}

TEST(ClosedLoop, BadInputNamesTheField) {
  auto expect_msg = [](SegmentSpec sp, const std::string& needle) {
    try {
      ClosedLoop l(sp);
      FAIL() << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  SegmentSpec sp = base();
  sp.tau_max = 0.0;
  expect_msg(sp, "tau_max must be > 0");  // the library names its field; the command line its key
  sp = base();
  sp.sensors.noise = -1.0;
  expect_msg(sp, "sensors.noise must be >= 0");
  sp = base();
  sp.observer.cbar = 0.5;
  expect_msg(sp, "observer.cbar must be < 0");
  sp = base();
  sp.plant.b = 0.0;
  expect_msg(sp, "plant.b must be < 0");
  EXPECT_THROW(parse_enum<ControllerType>("pid", "type"), std::invalid_argument);
  ClosedLoop ok(base());
  EXPECT_THROW((void)simulate(ok, {.t_end = 0.0}), std::invalid_argument);
}

TEST(ClosedLoop, BoundaryDamperMovesTheControllerModes) {
  // MATH.md §6: a = 1, b = -0.5, cbar_c = -4, l = 1, c_d = 1: the slow controller modes move from
  // -0.25 (undamped target, -0.25 ± 1.984i) to about -0.66.
  SegmentSpec sp = base();
  sp.plant = {.a = 1.0, .b = -0.5, .c = 2.0, .d = 1.0, .l = 1.0};
  sp.controller = {.type = ControllerType::state_feedback, .cbar = -4.0, .damping = 1.0};
  sp.N = 100;
  auto s = closed_loop_spectrum(ClosedLoop(sp));
  double best = INFINITY, undamped = INFINITY;
  for (const auto& e : s.eigenvalues) {
    best = std::min(best, std::abs(e - std::complex<double>(-0.661, 2.35)));
    undamped = std::min(undamped, std::abs(e - std::complex<double>(-0.25, 1.984313)));
  }
  EXPECT_LT(best, 0.01);
  EXPECT_GT(undamped, 0.1);
}

// The Legendre–Gauss–Lobatto grid: its quadrature is exact for polynomials of degree 2N - 1, and
// its Neumann Laplacian is spectrally accurate on a field that satisfies u_s(0) = u_s(l) = 0.
TEST(SpectralGrid, QuadratureAndLaplacian) {
  const double l = 1.3;
  for (int N : {4, 7, 12}) {
    const SpaceGrid g = space_grid(SpaceScheme::spectral, l, N);
    ASSERT_EQ(g.nodes(), N + 1);
    EXPECT_EQ(g.s.front(), 0.0);
    EXPECT_EQ(g.s.back(), l);
    for (int p = 0; p <= 2 * N - 1; ++p) {
      double q = 0;
      for (int j = 0; j <= N; ++j) q += g.w[j] * std::pow(g.s[j], p);
      EXPECT_NEAR(q, std::pow(l, p + 1) / (p + 1), 1e-13 * std::pow(l, p + 1)) << N << " " << p;
    }
  }
  const double k = 2 * std::numbers::pi / l;  // cos(k s): Neumann at both ends
  double previous = INFINITY;
  for (int N : {8, 12, 16, 20}) {
    const SpaceGrid g = space_grid(SpaceScheme::spectral, l, N);
    Eigen::VectorXd u(N + 1);
    for (int j = 0; j <= N; ++j) u(j) = std::cos(k * g.s[j]);
    const Eigen::VectorXd Lu = g.laplacian * u;
    double e = 0;
    for (int j = 0; j <= N; ++j) e = std::max(e, std::abs(Lu(j) + k * k * u(j)) / (k * k));
    EXPECT_LT(e, previous);
    previous = e;
  }
  EXPECT_LT(previous, 1e-8);
}

// The spectral closed loop: the output-feedback spectrum is the union of the two targets, to
// round-off already at degree 12 (finite differences: 1e-3 at N = 100).
TEST(SpectralGrid, ClosedLoopSpectrumIsTheUnionOfTargets) {
  for (int N : {12, 16}) {
    SegmentSpec sp = base();
    sp.space = SpaceScheme::spectral;
    sp.N = N;
    ClosedLoop loop(sp);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const auto s = closed_loop_spectrum(loop);
    const auto got = slowest_modes(s.eigenvalues, 8);
    const auto want = slowest_modes(closed_loop_target(sp, 30), 8);
    for (int m = 0; m < 8; ++m)
      EXPECT_LE(std::abs(got[m] - want[m]) / std::abs(want[m]), 1e-9) << N << " " << m;
    EXPECT_NEAR(s.spectral_abscissa, sp.plant.b / 2, 1e-8);
  }
}

// simulation.scheme = exact: no time stepping; Crank–Nicolson converges to it at order 2, and it
// refuses a loop that is not linear.
TEST(ExactScheme, CrankNicolsonConvergesToItAtOrderTwo) {
  SegmentSpec sp = base();
  sp.space = SpaceScheme::spectral;
  sp.N = 12;
  const ClosedLoop loop(sp);
  ASSERT_TRUE(loop.ok());
  const SimulationResult ex = simulate(loop, {.t_end = 5.0, .dt = 0.01, .scheme = TimeScheme::exact});
  ASSERT_TRUE(ex.ok()) << ex.message;
  std::vector<double> ise, oise, effort;
  for (double dt : {0.01, 0.005, 0.0025, 0.00125}) {
    const SimulationResult cn = simulate(loop, {.t_end = 5.0, .dt = dt, .scheme = TimeScheme::crank_nicolson});
    ASSERT_TRUE(cn.ok());
    ise.push_back(std::abs(cn.ise - ex.ise));
    oise.push_back(std::abs(cn.observer_ise - ex.observer_ise));
    effort.push_back(std::abs(cn.effort - ex.effort));
  }
  for (const auto* e : {&ise, &oise})
    for (int k = 1; k + 1 < 4; ++k) EXPECT_NEAR(std::log2((*e)[k] / (*e)[k + 1]), 2.0, 0.1) << k;
  // The effort sees the torque's stiff content, which Crank–Nicolson barely damps: it converges,
  // but not at a clean order.
  EXPECT_LT(effort[3], 0.1 * effort[0]);
  // The recorded state is the exact one: the final error and the observer error agree with CN's to
  // its accuracy at dt = 0.005.
  const SimulationResult fine = simulate(loop, {.t_end = 5.0, .dt = 0.0025});
  EXPECT_NEAR(ex.final_error, fine.final_error, 1e-4 * std::max(1.0, fine.final_error));
  EXPECT_NEAR(ex.max_abs_tau, fine.max_abs_tau, 1e-3 * fine.max_abs_tau);
  SegmentSpec noisy = sp;
  noisy.sensors.noise = 1e-3;
  // Known before the run: a refusal naming the field, not a numerical failure.
  try {
    (void)simulate(ClosedLoop(noisy), {.t_end = 1.0, .scheme = TimeScheme::exact});
    FAIL() << "the exact scheme accepted a noisy loop";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "SimulationOptions::scheme");
    EXPECT_NE(std::string(e.what()).find("needs a linear loop"), std::string::npos) << e.what();
  }
}

// A closed loop too small for the check's coarser grid is unverified under a tolerance.
TEST(ClosedLoop, SpectrumCheckWithoutACoarserGridIsUnverified) {
  SegmentSpec sp;
  sp.N = 4;  // N / 2 = 2 is below the smallest grid
  const auto s = closed_loop_spectrum(ClosedLoop(sp), {.modes = 2, .tolerance = 1e-3});
  EXPECT_EQ(s.status, Status::unverified) << s.message;
  EXPECT_NE(s.message.find("raise SegmentSpec::N"), std::string::npos) << s.message;
  EXPECT_TRUE(closed_loop_spectrum(ClosedLoop(sp), {.modes = 2, .tolerance = 0}).ok());
}

TEST(ClosedLoop, SpectrumErrorEstimateAndStatus) {
  SegmentSpec sp;
  const auto target = closed_loop_target(sp, 40);
  for (int N : {32, 64, 128}) {
    sp.N = N;
    const auto s = closed_loop_spectrum(ClosedLoop(sp), {.modes = 10});
    ASSERT_TRUE(s.ok()) << s.message;
    const double truth = spectrum_difference(s.eigenvalues, target, 10);
    EXPECT_GT(s.error_estimate, 0.7 * truth) << "N = " << N;
    EXPECT_LT(s.error_estimate, 1.5 * truth) << "N = " << N;
  }
  sp.N = 16;
  const auto coarse = closed_loop_spectrum(ClosedLoop(sp), {.modes = 10, .tolerance = 1e-3});
  EXPECT_EQ(coarse.status, Status::inaccurate);
  EXPECT_NE(coarse.message.find("raise SegmentSpec::N"), std::string::npos) << coarse.message;
}

