// Set points off the model (MATH.md §15): the sine-Gordon plant against its breather, the design
// linearised about the nonlinear equilibrium proven by its spectra and reduced to today's design at
// small set points, the closed loop's steady state on the nonlinear plant, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/convergence.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/schedule.hpp"
#include "schedule_testing.hpp"
#include "hyperarm/set_point.hpp"
#include "spectrum_testing.hpp"

using namespace hyperarm;
using hyperarm::testing::error_spectrum;
using hyperarm::testing::ramp;
using hyperarm::testing::slow_mode_error;
using hyperarm::testing::soft_segment;

namespace {

// q_tt = q_ss - sin q on a segment long enough that the breather's tails do not reach its ends:
// q(t, s) = 4 atan(k / w sin(w t) / cosh(k (s - l/2))), k = sqrt(1 - w^2), started at t = pi/(2w),
// where it is at rest (its largest amplitude).
struct Breather {
  double w = 0.5, l = 40.0;
  [[nodiscard]] double k() const { return std::sqrt(1.0 - w * w); }
  [[nodiscard]] double at(double t, double s) const {
    return 4.0 * std::atan(k() / w * std::sin(w * t) / std::cosh(k() * (s - 0.5 * l)));
  }
  [[nodiscard]] double start() const { return 0.5 * std::numbers::pi / w; }
  // The plant alone (no law) on the sine-Gordon model: a = 1, c = -1, b nearly 0 (the observer's
  // target needs b < 0; over the run b q_t changes q by below 1e-10).
  [[nodiscard]] SegmentSpec spec(int N) const {
    SegmentSpec s;
    s.plant = {.a = 1.0, .b = -1e-12, .c = -1.0, .d = 1.0, .l = l};
    s.observer.cbar = -1.0;
    s.controller.type = ControllerType::none;
    s.rod.model = PlantModel::sine_gordon;
    s.N = N;
    s.initial_shape = [this](double x) { return at(start(), x); };
    return s;
  }
};

SegmentSpec linearised(double tip, SpaceScheme space, int N, PlantCoefficients plant = {}) {
  SegmentSpec s = default_scenario();
  s.plant = plant;
  s.reference.tip_angle = tip;
  s.controller.linearise = Linearisation::equilibrium;
  s.rod.model = PlantModel::sine_gordon;
  s.space = space;
  s.N = N;
  return s;
}

// The default segment hanging across gravity with rho_A g l^3 / EI = G (rod.gravity from the rod's
// rho_A and EI, rod_parameters).
SegmentSpec weighted(SegmentSpec s, double G) {
  const RodParameters p = rod_parameters(s.plant, s.rod);
  s.rod.gravity = G * p.EI / (p.rho_A * std::pow(p.l, 3));
  return s;
}

}  // namespace

// The breather, a closed-form solution of the sine-Gordon equation, followed over half its period
// at second order in h (dt = h / 2).
TEST(SinGordonPlant, FollowsTheBreatherAtSecondOrder) {
  const Breather b;
  const double T = std::numbers::pi / b.w;
  ConvergenceStudy study("sine-Gordon breather, max error at t = pi / w");
  for (int N : {100, 200, 400, 800}) {
    const ClosedLoop loop(b.spec(N));
    ASSERT_TRUE(loop.ok()) << loop.message();
    ASSERT_TRUE(loop.nonlinear());
    const double h = b.l / N;
    const SimulationResult r =
        simulate(loop, {.t_end = T, .dt = 0.5 * h, .output_interval = T, .shape_times = {T}});
    ASSERT_TRUE(r.ok()) << r.message;
    const std::vector<double>& q = r.shapes.back().second;
    double err = 0.0;
    for (int j = 0; j <= N; ++j) err = std::max(err, std::abs(q[j] - b.at(b.start() + T, j * h)));
    study.add(h, N, err);
  }
  for (double o : study.observed_orders()) EXPECT_NEAR(o, 2.0, 0.1) << study.table();
}

// The proof of the linearised design: on the spectral loop (the plant linearised about the same
// equilibrium) the error system's slow modes are the observer target's and the closed loop's the
// union of both targets, to 1e-10, at three set points of the default segment's principal branch
// and at two of a softer segment (c = 1), which reaches 1 rad.
TEST(LinearisedDesign, HasTheTargetsSpectraAtSetPoints) {
  const PlantCoefficients soft{.c = 1.0};
  const std::pair<double, PlantCoefficients> cases[] = {
      {0.03, {}}, {0.06, {}}, {0.075, {}}, {0.5, soft}, {1.0, soft}};
  for (const auto& [tip, plant] : cases) {
    const SegmentSpec s = linearised(tip, SpaceScheme::spectral, 24, plant);
    const ClosedLoop loop(s);
    ASSERT_TRUE(loop.ok()) << tip << ": " << loop.message();
    ASSERT_NE(loop.equilibrium(), nullptr);
    EXPECT_TRUE(loop.equilibrium()->principal) << tip;
    const auto observer_target = target_spectrum(plant.a, plant.b, s.observer.cbar, plant.l, 8);
    EXPECT_LE(slow_mode_error(error_spectrum(loop), observer_target, 10.0), 1e-10) << tip;
    EXPECT_LE(slow_mode_error(closed_loop_spectrum(loop).eigenvalues, closed_loop_target(s, 8), 10.0), 1e-10)
        << tip;
  }
}

// At a small set point cos q_r = 1 - O(A^2): the linearised design is today's design (its gains and
// its loop's matrix) to rounding, and its equilibrium the linear reference to the equilibrium's own
// tolerance (1e-11 rad).
TEST(LinearisedDesign, ReproducesTodaysDesignAtSmallSetPoints) {
  for (SpaceScheme space : {SpaceScheme::spectral, SpaceScheme::finite_difference}) {
    SegmentSpec s = linearised(1e-7, space, space == SpaceScheme::spectral ? 16 : 48);
    s.rod.model = PlantModel::linear;
    const ClosedLoop lin(s);
    s.controller.linearise = Linearisation::none;
    const ClosedLoop today(s);
    ASSERT_TRUE(lin.ok() && today.ok()) << lin.message();
    const double scale = today.law_x().cwiseAbs().maxCoeff();
    EXPECT_LE((lin.law_x() - today.law_x()).cwiseAbs().maxCoeff(), 1e-10 * scale);
    EXPECT_LE((lin.reference() - today.reference()).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_NEAR(lin.reference_torque(), today.reference_torque(), 1e-11);
    const double Mscale = Eigen::MatrixXd(today.matrix()).cwiseAbs().maxCoeff();
    EXPECT_LE((Eigen::MatrixXd(lin.matrix()) - Eigen::MatrixXd(today.matrix())).cwiseAbs().maxCoeff(),
              1e-10 * Mscale);
  }
}

// A linear loop's steady state is M^-1 f, found in one Newton step; its decay is the loop's abscissa.
TEST(LoopEquilibrium, OfALinearLoopIsItsSteadyState) {
  SegmentSpec s = default_scenario();
  s.space = SpaceScheme::spectral;
  s.N = 24;
  const ClosedLoop loop(s);
  ASSERT_TRUE(loop.ok());
  const LoopEquilibrium e = loop_equilibrium(loop);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LE(e.iterations, 1);
  const Eigen::VectorXd x = Eigen::MatrixXd(loop.matrix()).partialPivLu().solve(-loop.forcing());
  EXPECT_NEAR(e.tip_angle, x(loop.nodes() - 1), 1e-12);
  EXPECT_NEAR(e.decay_rate, -closed_loop_spectrum(loop).spectral_abscissa, 1e-10);
}

// On the sine-Gordon plant, the linearised design's steady tip misses its set point by the
// discretisation's error only (second order in h on finite differences) and keeps the target decay.
TEST(LoopEquilibrium, LinearisedDesignHoldsItsSetPointOnTheSineGordonPlant) {
  ConvergenceStudy study("linearised design at 0.07 rad: steady tip error");
  for (int N : {32, 64, 128}) {
    const ClosedLoop loop(linearised(0.07, SpaceScheme::finite_difference, N));
    ASSERT_TRUE(loop.ok()) << loop.message();
    const LoopEquilibrium e = loop_equilibrium(loop);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_NEAR(e.decay_rate, 0.25, 0.01 * 0.25) << N;
    study.add(1.0 / N, N, std::abs(e.tip_error));
  }
  for (double o : study.observed_orders()) EXPECT_NEAR(o, 2.0, 0.2) << study.table();
  const ClosedLoop spectral(linearised(0.07, SpaceScheme::spectral, 24));
  const LoopEquilibrium e = loop_equilibrium(spectral);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LE(std::abs(e.tip_error), 1e-9);
  EXPECT_NEAR(e.decay_rate, 0.25, 1e-9);
}

// Against gravity (the sine-Gordon plant carries the weight's moment G(s) sin(phi - q), §14): the
// design linearised about the weighted equilibrium is proven by its spectra as without it, and its
// loop's steady state on the nonlinear plant is the set point (spectral loop: the grid's error below
// 1e-9) with the target decay kept; the fixed design, which knows nothing of the weight, misses it by
// more than 1e-2 rad.
TEST(LinearisedDesign, HoldsItsSetPointAgainstGravity) {
  for (double G : {0.3, 1.0}) {
    for (double tip : {0.03, 0.05}) {
      SegmentSpec s = weighted(linearised(tip, SpaceScheme::spectral, 24), G);
      s.observer_options.kernel.degree = 24;  // the weight's foundation varies more: at 16, 3.5e-10 for G = 1
      ASSERT_TRUE(segment_weight(s).active());
      const ClosedLoop loop(s);
      ASSERT_TRUE(loop.ok()) << loop.message();
      const auto observer_target = target_spectrum(s.plant.a, s.plant.b, s.observer.cbar, s.plant.l, 8);
      EXPECT_LE(slow_mode_error(error_spectrum(loop), observer_target, 10.0), 1e-10) << G << ", " << tip;
      EXPECT_LE(slow_mode_error(closed_loop_spectrum(loop).eigenvalues, closed_loop_target(s, 8), 10.0),
                1e-10)
          << G << ", " << tip;
      const LoopEquilibrium e = loop_equilibrium(loop);
      ASSERT_TRUE(e.ok()) << e.message;
      EXPECT_LE(std::abs(e.tip_error), 1e-9) << G << ", " << tip;
      EXPECT_NEAR(e.decay_rate, 0.25, 1e-9) << G << ", " << tip;
      SegmentSpec fixed = s;
      fixed.controller.linearise = Linearisation::none;
      const LoopEquilibrium f = loop_equilibrium(ClosedLoop(fixed));
      EXPECT_TRUE(!f.ok() || std::abs(f.tip_error) > 1e-2) << G << ", " << tip << ": " << f.tip_error;
    }
  }
}

// A segment with its weight alone (c = 0, no axial load): gravity's linearised moment is the design's
// whole reaction (Taper::reaction_fn), so the design about the weighted equilibrium is proven and
// holds its set point on the weighted sine-Gordon plant, where the fixed design misses it.
TEST(LinearisedDesign, HoldsTheWeightOfASegmentWithoutAxialLoad) {
  for (double G : {0.3, 1.0}) {
    SegmentSpec s = weighted(linearised(0.05, SpaceScheme::spectral, 24), G);
    s.plant.c = 0.0;
    s.observer_options.kernel.degree = 24;
    const ClosedLoop loop(s);
    ASSERT_TRUE(loop.ok()) << loop.message();
    ASSERT_NE(loop.equilibrium(), nullptr);
    const double s0 = 0.0, l = s.plant.l;
    EXPECT_NEAR(loop.design_taper().reaction(0.0, s0, l),
                -segment_weight(s).beyond(s0, l, s.taper) *
                    std::cos(segment_weight(s).angle - loop.equilibrium()->shape(s0)),
                1e-14);
    const auto observer_target = target_spectrum(s.plant.a, s.plant.b, s.observer.cbar, s.plant.l, 8);
    EXPECT_LE(slow_mode_error(error_spectrum(loop), observer_target, 10.0), 1e-10) << G;
    EXPECT_LE(slow_mode_error(closed_loop_spectrum(loop).eigenvalues, closed_loop_target(s, 8), 10.0), 1e-10)
        << G;
    const LoopEquilibrium e = loop_equilibrium(loop);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_LE(std::abs(e.tip_error), 1e-9) << G;
    EXPECT_NEAR(e.decay_rate, 0.25, 1e-9) << G;
    SegmentSpec fixed = s;
    fixed.controller.linearise = Linearisation::none;
    const LoopEquilibrium f = loop_equilibrium(ClosedLoop(fixed));
    EXPECT_TRUE(!f.ok() || std::abs(f.tip_error) > 1e-2) << G << ": " << f.tip_error;
  }
}

// controller.branch designs about the branch it names: each equilibrium through the default
// segment's 0.05 rad set point, the principal one and those beyond its folds, proven as every design
// is and held on the sine-Gordon plant. Without linearise = equilibrium the key is refused.
TEST(LinearisedDesign, OnTheBranchItNames) {
  SegmentSpec s = linearised(0.05, SpaceScheme::spectral, 24);
  const NonlinearEquilibrium all = nonlinear_equilibrium(s.plant, 0.05);
  ASSERT_TRUE(all.ok()) << all.message;
  ASSERT_GE(all.branches.size(), 2U);
  for (const EquilibriumBranch& b : all.branches) {
    s.controller.branch = b.base_angle;
    const ClosedLoop loop(s);
    ASSERT_TRUE(loop.ok()) << loop.message();
    ASSERT_NE(loop.equilibrium(), nullptr);
    EXPECT_NEAR(loop.equilibrium()->base_angle, b.base_angle, 1e-9);
    const auto observer_target = target_spectrum(s.plant.a, s.plant.b, s.observer.cbar, s.plant.l, 8);
    EXPECT_LE(slow_mode_error(error_spectrum(loop), observer_target, 10.0), 1e-10) << b.base_angle;
    EXPECT_LE(slow_mode_error(closed_loop_spectrum(loop).eigenvalues, closed_loop_target(s, 8), 10.0), 1e-10)
        << b.base_angle;
    const LoopEquilibrium e = loop_equilibrium(loop);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_LE(std::abs(e.tip_error), 1e-9) << b.base_angle;
  }
  SegmentSpec fixed = s;
  fixed.controller.linearise = Linearisation::none;
  try {
    fixed.validate();
    FAIL() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "controller.branch");
  }
}

// The exported controller's check on the sine-Gordon plant: on the plant linearised about the
// reference (affine: its constant load(x_r)) the loop ends at that linearisation's steady state, the
// set point for the linearised design; on the nonlinear plant each design ends at the loop's steady
// state found by Newton's method (loop_equilibrium, the same plant's grid), which the fixed design
// misses by millirad: its check fails naming the set point.
TEST(ExportCheck, OnTheSineGordonPlantEndsAtTheLoopsSteadyState) {
  for (const Linearisation how : {Linearisation::equilibrium, Linearisation::none}) {
    SegmentSpec spec = linearised(0.05, SpaceScheme::finite_difference, 32);
    spec.controller.linearise = how;
    const ClosedLoop loop(spec);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const DiscreteController c = export_controller(loop, {.sample_period = 1e-3});
    ASSERT_TRUE(c.ok()) << c.message;
    const ControllerCheck k = check_controller(loop, c, 60.0);
    ASSERT_TRUE(k.ok()) << k.message;
    EXPECT_EQ(k.nonlinear_plant, "sine_gordon finite_difference N = 256");
    spec.N = 256;
    const LoopEquilibrium steady = loop_equilibrium(ClosedLoop(spec));
    ASSERT_TRUE(steady.ok()) << steady.message;
    EXPECT_NEAR(k.nonlinear_tip_error, steady.tip_error, 2e-5);
    EXPECT_LT(k.nonlinear_departure, 0.2);  // a transient through 0.8 rad stays near the linearisation's
    if (how == Linearisation::equilibrium) {
      EXPECT_NEAR(k.linear_final_tip, 0.05, 1e-5);
      EXPECT_TRUE(k.passed) << k.shortfall;
    } else {
      EXPECT_GT(std::abs(steady.tip_error), 4e-3);
      EXPECT_FALSE(k.passed);
      EXPECT_NE(k.shortfall.find("off the set point 0.05"), std::string::npos) << k.shortfall;
    }
  }
}

TEST(LinearisedDesign, RefusesWhatItCannotHold) {
  SegmentSpec s = linearised(0.2, SpaceScheme::spectral, 16);
  s.reference.curve = [](double x) { return 0.2 * x; };
  try {
    s.validate();
    FAIL() << "a curve with a linearised design was accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "reference.curve");
  }
  SegmentSpec far = linearised(5.0, SpaceScheme::spectral, 16);  // no equilibrium with |q(0)| <= pi
  const ClosedLoop loop(far);
  EXPECT_EQ(loop.status(), Status::no_solution);
  EXPECT_NE(loop.message().find(member_name<ControllerSpec>("linearise")), std::string::npos)
      << loop.message();
  EXPECT_NE(loop.message().find("reference.tip_angle"), std::string::npos) << loop.message();
  const ClosedLoop sg(linearised(0.05, SpaceScheme::spectral, 16));
  EXPECT_THROW((void)simulate(sg, {.t_end = 1.0, .scheme = TimeScheme::rk4}), FieldError);
  EXPECT_THROW((void)simulate(sg, {.t_end = 1.0, .scheme = TimeScheme::exact}), FieldError);
}

// The law's gains interpolated between designs miss the design at each interval's middle by O(h^2).
TEST(Schedule, InterpolatedGainsAreSecondOrderInTheSpacing) {
  ConvergenceStudy study("the law's gains interpolated along 0 .. 1 rad");
  for (int n : {4, 8, 16}) {
    const ScheduledRun r = run_schedule(soft_segment(16), ramp(n, 0.1, 1.0), {.t_end = 0.1, .dt = 0.05});
    ASSERT_TRUE(r.ok()) << r.message;
    study.add(1.0 / n, n, r.interpolation_error);
  }
  for (double o : study.observed_orders()) EXPECT_NEAR(o, 2.0, 0.15) << study.table();
}

// At the slow-variation rule's rate the scheduled design takes the tip from 0 to 1 rad within the lag
// allowed and holds it there; faster, the run is unverified and the lag grows with the rate.
TEST(Schedule, FollowsARampAtTheRulesRateAndLagsInProportionFaster) {
  const SegmentSpec s = soft_segment(16);
  const ScheduledRun probe = run_schedule(s, ramp(8, 1.0, 0.05), {.t_end = 0.1, .dt = 0.05});
  const double rule = probe.rule_rate;
  ASSERT_GT(rule, 0.0);
  const auto at = [&](double rate) {
    const ScheduleSpec p = ramp(8, rate, 0.05);
    return run_schedule(s, p, {.t_end = 1.0 / rate + 40.0, .dt = 0.05, .output_interval = 1.0});
  };
  const ScheduledRun slow = at(rule);
  ASSERT_TRUE(slow.ok()) << slow.message;
  EXPECT_LE(slow.max_lag, 0.05);
  EXPECT_LE(std::abs(slow.final_tip_error), 1e-3);
  const ScheduledRun fast = at(16.0 * rule), faster = at(64.0 * rule);
  EXPECT_EQ(fast.status, Status::unverified);
  EXPECT_NE(fast.message.find("schedule.rate"), std::string::npos) << fast.message;
  EXPECT_NEAR(faster.max_lag / fast.max_lag, 4.0, 0.6);
  EXPECT_GT(fast.max_lag, slow.max_lag);
}

// By the base angle the path passes the principal branch's fold: the default segment (c = 3), whose
// set points by the tip end at 0.0765 rad, goes from the straight segment to the 1 rad set point
// along the family of equilibria (the base angle from 0 to that equilibrium's; the tip dips to the
// fold's -0.0765 rad and rises through the folds beyond), at the rule's rate within the lag allowed.
TEST(Schedule, ByTheBaseAngleCrossesTheFoldsToOneRadian) {
  SegmentSpec s = soft_segment(16);
  s.plant.c = 3.0;
  const NonlinearEquilibrium target = nonlinear_equilibrium(s.plant, 1.0);
  ASSERT_TRUE(target.ok()) << target.message;
  ASSERT_FALSE(target.principal);
  ScheduleSpec path{.lag = 0.05};
  const int designs = 24;
  for (int i = 0; i <= designs; ++i) path.base_angles.push_back(target.base_angle * i / designs);
  path.rate = run_schedule(s, path, {.t_end = 0.1, .dt = 0.05}).rule_rate;
  ASSERT_GT(path.rate, 0.0);
  const ScheduledRun r = run_schedule(s, path, {.t_end = target.base_angle / path.rate + 60.0, .dt = 0.05});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(r.max_lag, path.lag);
  EXPECT_LE(std::abs(r.final_tip_error), 1e-3);
  EXPECT_NEAR(r.set_point.back(), 1.0, 1e-9);
  EXPECT_LT(*std::min_element(r.set_point.begin(), r.set_point.end()), -0.07);  // through the fold
  EXPECT_NEAR(r.parameter.back(), target.base_angle, 1e-12);
}

TEST(Schedule, RefusesAPathItCannotFollow) {
  SegmentSpec s = soft_segment(12);
  s.plant.c = 3.0;  // the default segment: its principal branch folds at 0.0765 rad
  const ScheduledRun past = run_schedule(s, ScheduleSpec{.tips = {0.0, 0.05, 0.1}}, {.t_end = 1.0});
  EXPECT_EQ(past.status, Status::no_solution);
  EXPECT_NE(past.message.find("schedule.tips[2] = 0.1"), std::string::npos) << past.message;
  try {
    (void)run_schedule(s, ScheduleSpec{.tips = {0.0, 0.05, 0.02}}, {.t_end = 1.0});
    FAIL() << "a path that turns back was accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "schedule.tips");
  }
  ScheduleSpec far;
  far.base_angles = {0.0, 20.0};
  try {
    (void)run_schedule(s, far, {.t_end = 1.0});
    FAIL() << "a base angle past the search range was accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "schedule.base_angles[1]");
  }
}
