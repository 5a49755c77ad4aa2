// The closed loop stepped from outside (hyperarm/arm.hpp): through step(), each built-in law's
// torque reproduces simulate() with the same sample period and step; a law of one's own acts; the
// noise is the seed's; bad input is refused naming what is wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>

#include "hyperarm/arm.hpp"

using namespace hyperarm;

namespace {

SegmentSpec sampled_segment(ControllerType law, double period) {
  SegmentSpec s = default_scenario();
  s.N = 48;
  s.controller.type = law;
  s.observer_options.variant = control_law(law).compared_with;
  s.sensors.sample_period = period;
  return s;
}

// Every built-in law applied from outside: the same tip angle and torque as simulate() at every
// sample (relative to the largest value, 1e-12), over 100 periods of 5 steps.
TEST(Arm, BuiltinLawsThroughStepReproduceSimulate) {
  const double T = 0.05, dt = 0.01;
  for (const ControlLaw& law : control_laws()) {
    const SegmentSpec spec = sampled_segment(law.type, T);
    const ClosedLoop loop(spec);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const SimulationResult sim =
        simulate(loop, {.t_end = 5.0, .dt = dt, .scheme = TimeScheme::crank_nicolson, .output_interval = T});
    ASSERT_TRUE(sim.ok() || sim.status == Status::diverged) << sim.message;
    ArmSimulation arm({spec}, {.sample_period = T, .dt = dt});
    ASSERT_TRUE(arm.ok()) << arm.message();
    arm.reset();
    double scale = 0, worst = 0;
    for (std::size_t k = 0; k + 1 < sim.series.size() && arm.ok(); ++k) {
      const double tau = arm.builtin_torques()[0];
      arm.step({tau});
      // simulate() records at the end of a period the torque held over it
      EXPECT_NEAR(arm.applied_torques()[0], sim.series[k + 1].tau, 1e-12 * std::max(1.0, std::abs(tau)))
          << law.label << " k = " << k;
      ASSERT_NEAR(arm.time(), sim.series[k + 1].t, 1e-12);
      scale = std::max(scale, std::abs(sim.series[k + 1].ql));
      worst = std::max(worst, std::abs(arm.state(0).back() - sim.series[k + 1].ql));
      EXPECT_NEAR(arm.estimate(0).back(), sim.series[k + 1].qhl, 1e-12 * std::max(1.0, scale)) << law.label;
    }
    EXPECT_LE(worst, 1e-12 * std::max(1.0, scale)) << law.label;
  }
}

// The sine-Gordon plant under the design linearised about its equilibrium, stepped from outside (the
// load iterated in each step, the observer's constant load in the forcing): simulate()'s run sample
// by sample, to 1e-12 (over 800 samples: the sample clock counts samples, it does not add periods),
// and the tip near the set point.
TEST(Arm, TheSineGordonPlantThroughStepReproducesSimulate) {
  const double T = 0.05, dt = 0.01;
  SegmentSpec spec = sampled_segment(ControllerType::output_feedback, T);
  spec.rod.model = PlantModel::sine_gordon;
  spec.controller.linearise = Linearisation::equilibrium;
  spec.reference.tip_angle = 0.05;
  const ClosedLoop loop(spec);
  ASSERT_TRUE(loop.ok() && loop.nonlinear()) << loop.message();
  const SimulationResult sim = simulate(loop, {.t_end = 40.0, .dt = dt, .output_interval = T});
  ASSERT_TRUE(sim.ok()) << sim.message;
  ArmSimulation arm({spec}, {.sample_period = T, .dt = dt});
  ASSERT_TRUE(arm.ok()) << arm.message();
  arm.reset();
  double worst = 0;
  for (std::size_t k = 0; k + 1 < sim.series.size() && arm.ok(); ++k) {
    arm.step({arm.builtin_torques()[0]});
    worst = std::max(worst, std::abs(arm.state(0).back() - sim.series[k + 1].ql));
  }
  ASSERT_TRUE(arm.ok()) << arm.message();
  EXPECT_LE(worst, 1e-12);
  EXPECT_NEAR(arm.state(0).back(), 0.05, 1e-3);  // sampled at 20 Hz, still settling at 40 s
}

// A law of one's own: a saturated backstepping law (the steady torque is 2.1) keeps |tau| within
// its limit and still regulates.
TEST(Arm, ALawOfOnesOwn) {
  ArmSimulation arm({sampled_segment(ControllerType::output_feedback, 0.01)}, {.sample_period = 0.01});
  arm.reset();
  double largest = 0;
  for (int k = 0; k < 2000; ++k) {
    const double tau = std::clamp(arm.builtin_torques()[0], -4.0, 4.0);
    arm.step({tau});
    largest = std::max(largest, std::abs(arm.applied_torques()[0]));
  }
  EXPECT_LE(largest, 4.0);
  EXPECT_EQ(largest, 4.0);  // the limit was reached: the law is not the built-in one
  EXPECT_NEAR(arm.state(0).back(), arm.reference(0).back(), 0.02);  // near the reference after 20 s
  // The readings are the state at the sample (no noise): y0 = q(t, 0), yl = q(t, l).
  EXPECT_EQ(arm.sensors()[0].y0, arm.state(0).front());
  EXPECT_EQ(arm.sensors()[0].yl, arm.state(0).back());
  EXPECT_EQ(arm.sensors()[0].yl_rate, arm.velocity(0).back());
}

// The noise is the seed's: the same seed, the same readings; another seed, others; an arm of two
// segments steps each as its own.
TEST(Arm, SeedsAndSegments) {
  SegmentSpec noisy = sampled_segment(ControllerType::output_feedback, 0.02);
  noisy.sensors.noise = 1e-3;
  auto run = [&](unsigned long long seed) {
    ArmSimulation arm({noisy, noisy}, {.sample_period = 0.02});
    arm.reset(seed);
    std::vector<double> y;
    for (int k = 0; k < 50; ++k) {
      arm.step(arm.builtin_torques());
      y.push_back(arm.sensors()[0].yl);
      y.push_back(arm.sensors()[1].yl);
    }
    return y;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
  // Two segments (different lengths) step like two arms of one segment each.
  SegmentSpec shorter = sampled_segment(ControllerType::state_feedback, 0.02);
  shorter.plant.l = 0.8;
  shorter.observer_options.variant = ObserverVariant::corrected;
  ArmSimulation both({sampled_segment(ControllerType::output_feedback, 0.02), shorter},
                     {.sample_period = 0.02});
  ArmSimulation one({shorter}, {.sample_period = 0.02});
  both.reset();
  one.reset();
  for (int k = 0; k < 100; ++k) {
    const auto tau = both.builtin_torques();
    both.step(tau);
    one.step({one.builtin_torques()[0]});
  }
  EXPECT_EQ(both.state(1), one.state(0));
}

TEST(Arm, BadInput) {
  const SegmentSpec spec = sampled_segment(ControllerType::output_feedback, 0.01);
  ArmSimulation arm({spec}, {.sample_period = 0.01});
  EXPECT_THROW(arm.step({0.0}), std::logic_error);  // before reset()
  arm.reset();
  EXPECT_THROW(arm.step(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(arm.step({0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(arm.step({std::nan("")}), std::invalid_argument);
  EXPECT_THROW(arm.step({INFINITY}), std::invalid_argument);
  EXPECT_THROW(arm.reset(1, {{1.0, 2.0}}), std::invalid_argument);  // not one value per node
  try {
    ArmSimulation bad({spec}, {.sample_period = 0.01, .dt = 0.003});
    ADD_FAILURE() << "a period of 3.33 steps accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "options.sample_period");
  }
  EXPECT_THROW(ArmSimulation({spec}, {.sample_period = 0.0}), FieldError);
  EXPECT_THROW(ArmSimulation({}, {}), std::invalid_argument);
  // A state that becomes non-finite is status diverged, and the arm refuses to go on.
  ArmSimulation wild({spec}, {.sample_period = 0.01});
  wild.reset();
  for (int k = 0; k < 400 && wild.ok(); ++k) wild.step({1e306});
  EXPECT_EQ(wild.status(), Status::diverged);
  EXPECT_THROW(wild.step({0.0}), std::logic_error);
  wild.reset();  // and starts again
  EXPECT_TRUE(wild.ok());
}

}  // namespace

namespace {

// A law of one's own inside simulate(): the same law through ArmSimulation (its readings and
// estimate) gives the same run to 1e-12; it is held over each period; its exception leaves
// simulate(); the exact scheme is refused and auto steps.
TEST(Arm, ALawOfOnesOwnInsideSimulate) {
  const double T = 0.02, dt = 0.01;
  const SegmentSpec spec = sampled_segment(ControllerType::output_feedback, T);
  auto law = [](const LawReading& r) {
    return 2.0 + 3.0 * (0.2 - r.y.yl) - 0.5 * r.y.yl_rate + 0.1 * r.estimate[r.nodes / 2] + 0.01 * r.t;
  };
  const ClosedLoop loop(spec);
  const SimulationResult sim = simulate(
      loop, {.t_end = 4.0, .dt = dt, .scheme = TimeScheme::automatic, .output_interval = T, .law = law});
  ASSERT_TRUE(sim.ok()) << sim.message;
  EXPECT_EQ(sim.scheme, TimeScheme::crank_nicolson);
  // On a loop that is otherwise linear, auto steps because of the law, and says so.
  SegmentSpec continuous = spec;
  continuous.sensors.sample_period = 0.0;
  const SimulationResult c = simulate(ClosedLoop(continuous), {.t_end = 0.1, .dt = dt, .law = law});
  EXPECT_EQ(c.scheme, TimeScheme::crank_nicolson);
  EXPECT_NE(c.scheme_reason.find("law of one's own"), std::string::npos) << c.scheme_reason;
  ArmSimulation arm({spec}, {.sample_period = T, .dt = dt});
  arm.reset();
  double worst = 0;
  for (std::size_t k = 0; k + 1 < sim.series.size(); ++k) {
    arm.step({law(arm.reading(0))});
    worst = std::max(worst, std::abs(arm.state(0).back() - sim.series[k + 1].ql));
    EXPECT_NEAR(arm.applied_torques()[0], sim.series[k + 1].tau, 1e-12) << k;
  }
  EXPECT_LE(worst, 1e-12);
  // Saturation applies to it; its exception and a non-finite torque leave simulate().
  SegmentSpec limited = spec;
  limited.tau_max = 1.0;
  const SimulationResult sat =
      simulate(ClosedLoop(limited), {.t_end = 1.0, .dt = dt, .law = [](const LawReading&) { return 5.0; }});
  EXPECT_EQ(sat.max_abs_tau, 1.0);
  EXPECT_THROW(simulate(loop, {.t_end = 1.0,
                               .dt = dt,
                               .law = [](const LawReading& r) -> double {
                                 if (r.t > 0.5) throw std::runtime_error("the law's own failure");
                                 return 0.0;
                               }}),
               std::runtime_error);
  EXPECT_THROW(
      simulate(loop, {.t_end = 1.0, .dt = dt, .law = [](const LawReading&) { return std::nan(""); }}),
      std::invalid_argument);
  EXPECT_THROW(simulate(loop, {.t_end = 1.0, .dt = dt, .scheme = TimeScheme::exact, .law = law}), FieldError);
}

// Each built-in law as a law of one's own (ClosedLoop::builtin_law) inside simulate() gives the
// built-in run (same sample period and step) to 1e-12; wrapped in a saturation it is the built-in
// law on an actuator with that limit; a reading without the arrays a law needs is refused.
TEST(Arm, BuiltinLawsAsLawsOfOnesOwn) {
  const double T = 0.02, dt = 0.01;
  for (const ControlLaw& law : control_laws()) {
    SegmentSpec spec = sampled_segment(law.type, T);
    spec.controller.damping = 0.5;  // the laws read the rates too
    const ClosedLoop loop(spec);
    ASSERT_TRUE(loop.ok()) << loop.message();
    const SimulationOptions o{
        .t_end = 3.0, .dt = dt, .scheme = TimeScheme::crank_nicolson, .output_interval = T};
    const SimulationResult built_in = simulate(loop, o);
    SimulationOptions with_law = o;
    with_law.law = loop.builtin_law();
    const SimulationResult own = simulate(loop, with_law);
    ASSERT_EQ(built_in.series.size(), own.series.size());
    double scale = 1.0, worst = 0.0;
    for (std::size_t k = 0; k < own.series.size(); ++k) {
      scale = std::max(scale, std::abs(built_in.series[k].tau));
      worst = std::max({worst, std::abs(own.series[k].ql - built_in.series[k].ql),
                        std::abs(own.series[k].tau - built_in.series[k].tau)});
    }
    EXPECT_LE(worst, 1e-12 * scale) << law.label;
  }
  SegmentSpec spec = sampled_segment(ControllerType::output_feedback, T);
  SegmentSpec limited = spec;
  limited.tau_max = 1.5;
  const SimulationOptions o{
      .t_end = 3.0, .dt = dt, .scheme = TimeScheme::crank_nicolson, .output_interval = T};
  const SimulationResult saturated = simulate(ClosedLoop(limited), o);
  const ClosedLoop loop(spec);
  SimulationOptions wrapped = o;
  wrapped.law = [base = loop.builtin_law()](const LawReading& r) { return std::clamp(base(r), -1.5, 1.5); };
  const SimulationResult own = simulate(loop, wrapped);
  EXPECT_EQ(saturated.max_abs_tau, 1.5);  // the limit is reached
  EXPECT_LE(std::abs(own.series.back().ql - saturated.series.back().ql), 1e-12);
  const LawReading sensors_only{.t = 0.0, .y = {0.1, 0.2, 0.0}, .estimate = nullptr, .nodes = loop.nodes()};
  EXPECT_THROW(loop.builtin_law()(sensors_only), std::invalid_argument);
}

// A copy of an arm is independent and steps like the original; another true plant through
// set_truth is the arm built with that plant (same run to rounding).
TEST(Arm, CopiesAndAnotherTruth) {
  const SegmentSpec spec = sampled_segment(ControllerType::output_feedback, 0.01);
  ArmSimulation a({spec}, {.sample_period = 0.01});
  a.reset(3);
  for (int k = 0; k < 10; ++k) a.step(a.builtin_torques());
  ArmSimulation b(a);
  for (int k = 0; k < 50; ++k) a.step(a.builtin_torques());
  for (int k = 0; k < 50; ++k) b.step(b.builtin_torques());
  EXPECT_EQ(a.state(0), b.state(0));
  PlantCoefficients truth = spec.plant;
  truth.a *= 1.1;
  truth.c *= 0.9;
  SegmentSpec perturbed = spec;
  perturbed.true_plant = truth;
  ArmSimulation built({perturbed}, {.sample_period = 0.01});
  a.set_truth(0, truth);
  EXPECT_THROW(a.step(a.builtin_torques()), std::logic_error);  // reset first
  a.reset(4);
  built.reset(4);
  for (int k = 0; k < 100; ++k) {
    a.step(a.builtin_torques());
    built.step(built.builtin_torques());
  }
  double worst = 0.0;
  for (std::size_t j = 0; j < a.state(0).size(); ++j)
    worst = std::max(worst, std::abs(a.state(0)[j] - built.state(0)[j]));
  EXPECT_LE(worst, 1e-13);
  PlantCoefficients other = truth;
  other.l = 2.0;
  EXPECT_THROW(a.set_truth(0, other), FieldError);
}

// Arms stepped together (copies sharing a factorisation, one on another plant, an arm of two
// segments) step as each alone, bit for bit; a bad torque of one arm steps none.
TEST(Arm, ArmsSteppedTogetherStepAsEachAlone) {
  const SegmentSpec spec = sampled_segment(ControllerType::output_feedback, 0.01);
  ArmSimulation first({spec}, {.sample_period = 0.01});
  ArmSimulation two({spec, spec}, {.sample_period = 0.01});
  std::vector<std::unique_ptr<ArmSimulation>> group, alone;
  for (int k = 0; k < 40; ++k) group.push_back(std::make_unique<ArmSimulation>(k == 37 ? two : first));
  PlantCoefficients truth = spec.plant;
  truth.c *= 1.2;
  group[5]->set_truth(0, truth);
  for (int k = 0; k < 40; ++k) group[k]->reset(static_cast<unsigned long long>(k));
  for (const auto& a : group) alone.push_back(std::make_unique<ArmSimulation>(*a));
  std::vector<ArmSimulation*> arms;
  for (const auto& a : group) arms.push_back(a.get());
  for (int step = 0; step < 30; ++step) {
    std::vector<std::vector<double>> taus;
    for (const auto& a : group) taus.push_back(a->builtin_torques());
    std::vector<std::span<const double>> spans(taus.begin(), taus.end());
    ArmSimulation::step(arms, spans);
    for (std::size_t k = 0; k < alone.size(); ++k) alone[k]->step(alone[k]->builtin_torques());
  }
  for (std::size_t k = 0; k < group.size(); ++k)
    for (int i = 0; i < group[k]->segments(); ++i)
      EXPECT_EQ(group[k]->full_state(i), alone[k]->full_state(i)) << k;
  const Eigen::VectorXd before = group[0]->full_state(0);
  std::vector<std::vector<double>> taus(group.size(), std::vector<double>{0.1});
  taus[37] = {0.1, 0.2};
  taus[20][0] = std::nan("");
  std::vector<std::span<const double>> spans(taus.begin(), taus.end());
  EXPECT_THROW(ArmSimulation::step(arms, spans), std::invalid_argument);
  EXPECT_EQ(group[0]->full_state(0), before);
  spans.pop_back();
  EXPECT_THROW(ArmSimulation::step(arms, spans), std::invalid_argument);
}

}  // namespace
