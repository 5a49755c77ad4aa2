// The modal costs of the nominal closed loop (modal.hpp): the limit of the semi-discrete loops,
// their own convergence in the number of modes, the error estimate, what they refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "hyperarm/modal.hpp"
#include "hyperarm/tuning.hpp"

using namespace hyperarm;

namespace {

// Three loops: the command line's default (output feedback, tracking), a state-feedback one with
// every observer parameter moved and an initial observer guess, and another plant (a, b, c, d, l)
// with a slow overdamped observer mode (cbar = -0.1).
SegmentSpec loop_case(int k) {
  SegmentSpec sp;
  sp.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
  sp.N = 16;
  if (k == 0) sp.reference = {.active = true, .tip_angle = 0.2, .curve = {}};
  if (k == 1) {
    sp.controller.type = ControllerType::state_feedback;
    sp.controller.cbar = -6;
    sp.observer = {.cbar = -1, .theta = 0.2, .C0 = 0.3, .C1 = -0.2, .damping = 0};
    sp.initial_guess = [](double s) { return 0.05 * s; };
  }
  if (k == 2) {
    sp.plant = {.a = 2.0, .b = -0.8, .c = 1.5, .d = 0.5, .l = 1.3};
    sp.observer.cbar = -0.1;
    sp.reference = {.active = true, .tip_angle = -0.1, .curve = {}};
  }
  return sp;
}

constexpr double T = 6.0;

ModalCosts reference_costs(const ClosedLoop& loop) {
  return modal_costs(loop, T, {.observer_modes = 64, .controller_modes = 128});
}

double cost(const ModalCosts& m, int k) { return k == 0 ? m.ise : k == 1 ? m.effort : m.observer_ise; }
double cost(const SimulationResult& m, int k) { return k == 0 ? m.ise : k == 1 ? m.effort : m.observer_ise; }
double estimate(const ModalCosts& m, int k) {
  return k == 0 ? m.ise_error : k == 1 ? m.effort_error : m.observer_error;
}
const char* name(int k) { return k == 0 ? "ise" : k == 1 ? "effort" : "observer_ise"; }

}  // namespace

// The semi-discrete spectral loop, exact in time, converges to the modal costs: each cost's error
// against them falls at order >= 2.5 from degree 16 to 32 (the data are incompatible with the
// boundary conditions, so no faster than a power), and the tip torque's maximum (at t = 0) agrees.
TEST(Modal, IsTheLimitOfTheSemiDiscreteLoop) {
  for (int c = 0; c < 3; ++c) {
    const ClosedLoop loop(loop_case(c));
    ASSERT_TRUE(loop.ok()) << loop.message();
    const ModalCosts ref = reference_costs(loop);
    ASSERT_TRUE(ref.ok()) << ref.message;
    double err[2][3];
    for (int i = 0; i < 2; ++i) {
      SegmentSpec sp = loop_case(c);
      sp.space = SpaceScheme::spectral;
      sp.N = i == 0 ? 16 : 32;
      const SimulationResult sim = simulate(ClosedLoop(sp), {.t_end = T, .dt = 0.02, .scheme = TimeScheme::exact});
      ASSERT_TRUE(sim.ok()) << sim.message;
      for (int k = 0; k < 3; ++k) err[i][k] = std::abs(cost(sim, k) - cost(ref, k));
      if (i == 1) EXPECT_NEAR(sim.max_abs_tau, ref.max_abs_tau, 1e-4 * ref.max_abs_tau) << "case " << c;
    }
    for (int k = 0; k < 2; ++k)
      EXPECT_GE(std::log2(err[0][k] / err[1][k]), 2.5) << "case " << c << " " << name(k) << ": " << err[0][k]
                                                       << " -> " << err[1][k];
    // The observer's cost converges fast in the spectral loop: at degree 32 it is the modal one.
    EXPECT_LT(err[1][2], 1e-6 * ref.observer_ise) << "case " << c;
    for (int k = 0; k < 3; ++k) EXPECT_LT(estimate(ref, k), 1e-6 * cost(ref, k)) << "case " << c << " " << name(k);
  }
}

// Finite differences, exact in time, converge to the same tracking and observer costs at order 2.
TEST(Modal, FiniteDifferencesConvergeToItAtOrderTwo) {
  const ClosedLoop loop(loop_case(0));
  const ModalCosts ref = reference_costs(loop);
  double err[2][2];
  for (int i = 0; i < 2; ++i) {
    SegmentSpec sp = loop_case(0);
    sp.N = i == 0 ? 16 : 32;
    const SimulationResult sim = simulate(ClosedLoop(sp), {.t_end = T, .dt = 0.02, .scheme = TimeScheme::exact});
    err[i][0] = std::abs(sim.ise - ref.ise);
    err[i][1] = std::abs(sim.observer_ise - ref.observer_ise);
  }
  for (int k = 0; k < 2; ++k) {
    const double order = std::log2(err[0][k] / err[1][k]);
    EXPECT_GT(order, 1.8) << name(2 * k);
    EXPECT_LT(order, 2.3) << name(2 * k);
  }
}

// Without the extrapolation the truncated sums converge like N^-3 (the coefficients of the
// incompatible data fall like n^-2); the extrapolated costs are within their own estimates.
TEST(Modal, TruncationConvergesAtOrderThreeAndTheEstimateBoundsTheError) {
  for (int c = 0; c < 3; ++c) {
    const ClosedLoop loop(loop_case(c));
    const ModalCosts ref = reference_costs(loop);
    double prev[3] = {0, 0, 0};
    for (int n : {8, 16, 32}) {
      const ModalCosts plain =
          modal_costs(loop, T, {.observer_modes = n, .controller_modes = 2 * n, .estimate_error = false});
      ASSERT_TRUE(plain.ok()) << plain.message;
      for (int k = 0; k < 3; ++k) {
        const double e = std::abs(cost(plain, k) - cost(ref, k));
        if (n > 8) EXPECT_GT(std::log2(prev[k] / e), 2.7) << "case " << c << " " << name(k) << " n = " << n;
        prev[k] = e;
      }
      EXPECT_EQ(plain.ise_error, -1.0);
    }
    for (int n : {16, 24, 32}) {
      const ModalCosts m = modal_costs(loop, T, {.observer_modes = n, .controller_modes = 2 * n});
      for (int k = 0; k < 3; ++k) {
        const double e = std::abs(cost(m, k) - cost(ref, k)) - estimate(ref, k);
        EXPECT_LE(e, estimate(m, k)) << "case " << c << " " << name(k) << " n = " << n;
        EXPECT_LT(estimate(m, k), 1e-4 * cost(m, k)) << "case " << c << " " << name(k) << " n = " << n;
      }
    }
  }
}

// Over random designs in the tuning's usual bounds (both laws, every observer parameter), the
// default truncation is within 1e-6 of a four times finer one, and inside its own estimate.
TEST(Modal, EstimateBoundsTheErrorOverRandomDesigns) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 24; ++i) {
    SegmentSpec sp = loop_case(0);
    sp.observer = {.cbar = -6 + 5.5 * u(rng), .theta = u(rng), .C0 = 2 * u(rng) - 1, .C1 = 2 * u(rng) - 1,
                   .damping = 0};
    sp.controller.cbar = -8 + 7 * u(rng);
    if (i % 3 == 1) sp.controller.type = ControllerType::state_feedback;
    const ClosedLoop loop(sp);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const ModalCosts m = modal_costs(loop, 10.0);
    const ModalCosts ref = modal_costs(loop, 10.0, {.observer_modes = 128, .controller_modes = 256});
    ASSERT_TRUE(m.ok() && ref.ok()) << m.message << ref.message;
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(cost(m, k) - cost(ref, k));
      EXPECT_LE(e, estimate(m, k) + estimate(ref, k)) << "design " << i << " " << name(k);
      EXPECT_LT(e, 1e-6 * cost(ref, k)) << "design " << i << " " << name(k);
    }
  }
}

// The command line's default tuning objective (t_end = 10): auto takes the modal costs, which are
// within 1e-6 of the converged value (in fact 7e-10), inside their own, conservative estimate;
// the exact-in-time finite differences are off by 7e-4.
TEST(Modal, DefaultTuningObjectiveToOnePartInAMillion) {
  TuningSpec ts;
  ts.base = loop_case(0);
  ts.parameters = {{"observer.cbar", -6, -0.5, -2}, {"observer.theta", 0, 1, 0.5}};
  const std::vector<double> x{-2.0, 0.5};
  const Evaluation e = tuning_objective(ts)(x);
  ASSERT_TRUE(e.feasible) << e.reason;
  TuningSpec fine = ts;
  fine.modal = {.observer_modes = 96, .controller_modes = 192};
  const double J = tuning_objective(fine)(x).objective;
  EXPECT_LT(std::abs(e.objective - J), 1e-6 * J);
  SegmentSpec s = ts.base;
  s.N = ts.N;
  const ClosedLoop loop(s);
  const ModalCosts m = modal_costs(loop, 10.0, ts.modal);
  const double bound = ts.weights.tracking * m.ise_error + ts.weights.effort * m.effort_error +
                       ts.weights.observer * m.observer_error;
  EXPECT_LE(std::abs(e.objective - J), bound);
  EXPECT_LT(bound, 1e-5 * J);
  EXPECT_EQ(choose_cost_scheme(loop, TimeScheme::automatic).scheme, TimeScheme::modal);
  ts.simulation.scheme = TimeScheme::exact;
  EXPECT_GT(std::abs(tuning_objective(ts)(x).objective - J), 1e-4 * J);
}

// What the modal solution does not describe is a status with the reason, never a wrong number;
// auto then simulates and says why.
TEST(Modal, RefusesLoopsItDoesNotDescribe) {
  struct Case {
    std::function<void(SegmentSpec&)> change;
    std::string needle;
  };
  const double pi = std::numbers::pi;
  for (const Case& k : std::vector<Case>{
           {[](SegmentSpec& s) {
              s.true_plant = PlantCoefficients{.a = 1.05, .b = -0.5, .c = 3, .d = 1, .l = 1};
            },
            "simulated plant (true_plant)"},
           {[](SegmentSpec& s) { s.sensors.noise = 0.01; }, "noisy"},
           {[](SegmentSpec& s) { s.sensors.sample_period = 0.01; }, "sampled"},
           {[](SegmentSpec& s) { s.tau_max = 5; }, "saturates"},
           {[](SegmentSpec& s) { s.controller.type = ControllerType::paper; },
            "ControllerSpec::type = paper"},
           {[](SegmentSpec& s) { s.controller.damping = 1; }, "ControllerSpec::damping > 0"},
           {[](SegmentSpec& s) { s.observer.damping = 1; }, "ObserverTarget::damping > 0"},
           {[](SegmentSpec& s) { s.viscosity = 0.5; }, "SegmentSpec::viscosity > 0"},
           // b^2 / 4 = a (0 pi / l)^2 - cbar: the observer's constant mode is critically damped
           {[](SegmentSpec& s) { s.observer.cbar = -0.0625; }, "observer target mode 0 is critically damped"},
           {[](SegmentSpec& s) { s.controller.cbar = -0.0625; },
            "controller target mode 0 is critically damped"},
           // cbar - cbar_c = a (2^2 - 1^2) (pi / l)^2: observer mode 2 is controller mode 1's eigenvalue
           {[pi](SegmentSpec& s) { s.controller.cbar = -2 - 3 * pi * pi; },
            "resonates with controller target mode 1"},
       }) {
    SegmentSpec sp = loop_case(0);
    k.change(sp);
    const ClosedLoop loop(sp);
    ASSERT_TRUE(loop.ok()) << k.needle << ": " << loop.message();
    const ModalCosts m = modal_costs(loop, T);
    EXPECT_EQ(m.status, Status::not_applicable) << k.needle;
    EXPECT_NE(m.message.find(k.needle), std::string::npos) << m.message;
    const SchemeChoice c = choose_cost_scheme(loop, TimeScheme::automatic);
    if (modal_inapplicability(sp).empty()) continue;  // the two numerical cases are found by modal_costs
    EXPECT_NE(c.scheme, TimeScheme::modal) << k.needle;
    EXPECT_NE(c.reason.find("not modal"), std::string::npos) << c.reason;
  }
  // The design's own Fredholm rule does not matter (the adjoint solve is on Gauss–Legendre nodes).
  {
    SegmentSpec sp = loop_case(0);
    const ModalCosts gl = modal_costs(ClosedLoop(sp), T);
    sp.observer_options.fredholm = {.rule = FredholmRule::clenshaw_curtis, .nodes = 24};
    const ModalCosts cc = modal_costs(ClosedLoop(sp), T);
    ASSERT_TRUE(cc.ok()) << cc.message;
    EXPECT_NEAR(cc.ise, gl.ise, 1e-12 * gl.ise);
    EXPECT_NEAR(cc.effort, gl.effort, 1e-12 * gl.effort);
  }
  // Asked for explicitly, a tuning cost that the modal solution cannot give is refused, with why.
  TuningSpec ts;
  ts.base = loop_case(0);
  ts.base.observer.cbar = -0.0625;
  ts.parameters = {{"observer.theta", 0, 1, 0.5}};
  ts.simulation.scheme = TimeScheme::modal;
  const Evaluation e = tuning_objective(ts)({0.5});
  EXPECT_FALSE(e.feasible);
  EXPECT_NE(e.reason.find("SimulationOptions::scheme = modal: observer target mode 0 is critically damped"),
            std::string::npos)
      << e.reason;
  ts.simulation.scheme = TimeScheme::automatic;  // auto: simulated instead
  EXPECT_TRUE(std::isfinite(tuning_objective(ts)({0.5}).objective));
  EXPECT_THROW(simulate(ClosedLoop(loop_case(0)), {.t_end = 1, .dt = 0.01, .scheme = TimeScheme::modal}),
               std::invalid_argument);
  EXPECT_THROW(modal_costs(ClosedLoop(loop_case(0)), T, {.observer_modes = 1}), std::invalid_argument);
  EXPECT_THROW(modal_costs(ClosedLoop(loop_case(0)), 0.0), std::invalid_argument);
}
