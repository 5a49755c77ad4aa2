// The closed loop with the rod as its plant (SegmentSpec::rod, simulate()): the bridge's inverse,
// the loop against the rod stepped by hand and against the linear loop at small angles, the cables'
// record, the losses and the bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hyperarm/arm.hpp"
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/environment.hpp"
#include "hyperarm/rod.hpp"

namespace hyperarm {
namespace {

// The default segment at `scale` times its set point and initial shape, on the rod.
SegmentSpec on_rod(double scale, int elements = 40) {
  SegmentSpec spec = default_scenario();
  spec.reference.tip_angle *= scale;
  const auto shape = spec.initial_shape;
  spec.initial_shape = [shape, scale](double s) { return scale * shape(s); };
  spec.N = 48;
  spec.rod.model = PlantModel::rod;
  spec.rod.mass_ratio = 1e-4;
  spec.rod.elements = elements;
  return spec;
}

SimulationOptions run(double t_end, double dt = 0.01) {
  SimulationOptions o;
  o.t_end = t_end;
  o.dt = dt;
  return o;
}

// The largest difference of two runs' tip angles over the first's largest |tip angle|.
double tip_gap(const SimulationResult& a, const SimulationResult& b) {
  double worst = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    worst = std::max(worst, std::abs(a.series[k].ql - b.series[k].ql));
    peak = std::max(peak, std::abs(a.series[k].ql));
  }
  return worst / peak;
}

TEST(RodLoop, RodParametersInvertTheDesignCoefficients) {
  const PlantCoefficients plant{.a = 2.5, .b = -0.3, .c = 1.7, .d = 0.4, .l = 0.8};
  RodModel m;
  m.mass_ratio = 0.02;
  m.stiffness = 500.0;
  const RodParameters p = rod_parameters(plant, m);
  const PlantCoefficients back = design_coefficients(p);
  EXPECT_NEAR(back.a, plant.a, 1e-14);
  EXPECT_NEAR(back.b, plant.b, 1e-14);
  EXPECT_NEAR(back.c, plant.c, 1e-14);
  EXPECT_NEAR(back.d, plant.d, 1e-14);
  EXPECT_EQ(back.l, plant.l);
  EXPECT_NEAR(p.rho_A * p.l * p.l / p.I_rho, m.mass_ratio, 1e-15);
  EXPECT_NEAR(p.GA * p.l * p.l / p.EI, m.stiffness, 1e-10);
  EXPECT_NEAR(p.c_t / p.rho_A, p.b1 / p.I_rho, 1e-14);  // both at the rate -b
  EXPECT_EQ(p.base, RodBase::pinned);
}

TEST(RodLoop, WithoutALawTheLoopIsTheRodSteppedAlone) {
  // A law of one's own that returns a fixed couple: the loop's tip is the rod's, stepped by hand.
  SegmentSpec spec = on_rod(0.01, 20);
  SimulationOptions o = run(2.0);
  o.law = [](const LawReading&) { return 1e-3; };
  const SimulationResult r = simulate(ClosedLoop(spec), o);
  ASSERT_TRUE(r.ok()) << r.message;
  const Rod rod(rod_parameters(spec.plant, spec.rod));
  RodState x = rod.from_angles(spec.initial_shape);
  RodStepper stepper(rod);
  double worst = 0.0;
  std::size_t k = 0;
  for (int step = 1; step <= 200; ++step) {
    ASSERT_TRUE(stepper.step(x, 0.01, 1e-3).ok());
    if (step % 5 == 0) {
      ++k;
      ASSERT_NEAR(r.series[k].t, x.t, 1e-12);
      worst = std::max(worst, std::abs(r.series[k].ql - rod.tip_angle(x, 1e-3)));
      worst = std::max(worst, std::abs(r.series[k].q0 - rod.base_angle(x)));
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(r.rod.energy.back(), rod.energy(x), 1e-12);
}

TEST(RodLoop, AtSmallAnglesTheRodLoopApproachesTheLinearLoop) {
  // At 1/100 of the default set point, mass ratio 1e-4: the built-in law on the rod against the
  // same law on the finite-difference plant. The transient's largest difference falls as the rod's
  // elements grow (6.4 % of the peak at 40, measured); the set point and the observer's decay rate
  // (b/2 = 0.25 predicted) are kept at 40.
  SegmentSpec spec = on_rod(0.01);
  SegmentSpec linear = spec;
  linear.rod.model = PlantModel::linear;
  const SimulationResult a = simulate(ClosedLoop(linear), run(20.0));
  ASSERT_TRUE(a.ok()) << a.message;
  std::vector<double> gap, decay;
  for (int elements : {10, 40}) {
    spec.rod.elements = elements;
    const SimulationResult b = simulate(ClosedLoop(spec), run(20.0));
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_EQ(a.series.size(), b.series.size());
    gap.push_back(tip_gap(a, b));
    decay.push_back(b.observer_decay_rate);
    EXPECT_NEAR(b.series.back().ql, a.series.back().ql, 0.05 * std::abs(a.series.back().ql));
  }
  // The observer's decay on the rod: 0.192 at 10 elements, 0.240 at 40 (measured).
  EXPECT_NEAR(decay[1], a.observer_decay_rate, 0.05 * a.observer_decay_rate);
  EXPECT_LT(std::abs(decay[1] - a.observer_decay_rate), std::abs(decay[0] - a.observer_decay_rate));
  EXPECT_LT(gap[1], 0.1);
  EXPECT_LT(gap[1], gap[0]);
}

TEST(RodLoop, ATaperedSegmentOnTheRodApproachesItsLinearLoop) {
  // The tapered segment's design (a cone, radius ratio 1/2) on the tapered rod (its EI, I_rho and
  // the foundation's compression along it, rod_parameters) at 1/100 of the set point, against the
  // same design on its finite-difference plant with the law sampled at the same dt (on the rod the
  // law is sampled at every step; the continuous law's transient differs from the sampled one by
  // 14 % of its peak for this design): the transient's gap falls as the rod's elements grow (10 % at
  // 10, 1.1 % at 40, measured) and the set point is kept (0.6 % at 40).
  SegmentSpec spec = on_rod(0.01);
  spec.taper.law = TaperLaw::cone;
  spec.taper.radius_ratio = 0.5;
  SegmentSpec linear = spec;
  linear.rod.model = PlantModel::linear;
  linear.sensors.sample_period = 0.01;
  const SimulationResult a = simulate(ClosedLoop(linear), run(30.0));
  ASSERT_TRUE(a.ok()) << a.message;
  std::vector<double> gap;
  for (int elements : {10, 40}) {
    spec.rod.elements = elements;
    const SimulationResult b = simulate(ClosedLoop(spec), run(30.0));
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_EQ(a.series.size(), b.series.size());
    gap.push_back(tip_gap(a, b));
    double held = 0.0;  // the tip's mean over the last 5 s (the transient's decaying ripple averaged out)
    int n = 0;
    for (const auto& x : b.series)
      if (x.t >= 25.0) held += x.ql, ++n;
    if (elements == 40) EXPECT_NEAR(held / n, spec.reference.tip_angle, 0.01 * spec.reference.tip_angle);
  }
  EXPECT_LT(gap[1], 0.02) << gap[0] << " " << gap[1];
  EXPECT_LT(gap[1], gap[0]);
}

TEST(RodLoop, CablesCarryTheCoupleAndTheRecordSaysWhenOneWentSlackOrSaturated) {
  SegmentSpec spec = on_rod(0.01, 20);
  spec.rod.actuator = RodActuator::cables;
  spec.rod.cable_offset = 0.02;
  spec.rod.cable_pretension = 50.0;
  const SimulationResult r = simulate(ClosedLoop(spec), run(5.0));
  ASSERT_TRUE(r.ok()) << r.message;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    EXPECT_NEAR(spec.rod.cable_offset * (r.rod.tension_a[k] - r.rod.tension_b[k]), r.series[k].tau, 1e-12);
    EXPECT_NEAR(r.rod.tension_a[k] + r.rod.tension_b[k], 2.0 * spec.rod.cable_pretension, 1e-9);
  }
  EXPECT_EQ(r.rod.slack_samples, 0);
  EXPECT_TRUE(std::isnan(r.rod.first_slack));
  // No pretension: one cable is slack whenever the couple is not zero; a low maximum saturates.
  spec.rod.cable_pretension = 0.0;
  spec.rod.cable_max_tension = 0.01;
  const SimulationResult s = simulate(ClosedLoop(spec), run(5.0));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.rod.slack_samples, s.steps);  // a sample at the start of every step
  EXPECT_EQ(s.rod.first_slack, 0.0);
  EXPECT_GT(s.rod.saturated_samples, 0);
  EXPECT_GE(s.rod.first_saturated, 0.0);
  for (std::size_t k = 0; k < s.series.size(); ++k)
    EXPECT_LE(std::max(s.rod.tension_a[k], s.rod.tension_b[k]), 0.01);
}

TEST(RodLoop, ALostRodIsAStatusNamingTheLimitAndTheTime) {
  // The default set point is beyond what the default design holds on the rod (MATH.md §13).
  SegmentSpec spec = on_rod(1.0, 20);
  spec.rod.angle_limit = 1.5;
  const SimulationResult r = simulate(ClosedLoop(spec), run(30.0));
  EXPECT_EQ(r.status, Status::diverged);
  EXPECT_NE(r.message.find("rod.angle_limit = 1.5 rad at t = "), std::string::npos) << r.message;
  EXPECT_GT(r.rod.largest_angle, 1.5);
  EXPECT_FALSE(r.series.empty());
}

TEST(RodLoop, SelfIntersectionIsTheBackbonesOwnGeometry) {
  RodParameters p;
  p.elements = 64;
  const Rod rod(p);
  // theta = k s: an arc of angle k; it closes on itself at k = 2 pi and overlaps beyond.
  EXPECT_FALSE(rod.self_intersects(rod.from_angles([](double s) { return std::numbers::pi * s; })));
  EXPECT_FALSE(rod.self_intersects(rod.from_angles([](double s) { return 1.9 * std::numbers::pi * s; })));
  EXPECT_TRUE(rod.self_intersects(rod.from_angles([](double s) { return 2.2 * std::numbers::pi * s; })));
  EXPECT_FALSE(rod.self_intersects(rod.straight(0.3)));
}

TEST(RodLoop, BadInputNamesTheKey) {
  SegmentSpec spec = on_rod(0.01);
  spec.rod.mass_ratio = -1.0;
  try {
    spec.validate();
    FAIL() << "accepted a negative mass ratio";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "rod.mass_ratio");
  }
  spec = on_rod(0.01);
  spec.rod.cable_pretension = 5.0;
  spec.rod.cable_max_tension = 1.0;
  EXPECT_THROW(spec.validate(), FieldError);
  SimulationOptions o = run(1.0);
  o.scheme = TimeScheme::exact;
  EXPECT_THROW((void)simulate(ClosedLoop(on_rod(0.01)), o), FieldError);
}

TEST(RodLoop, TheArmSteppedFromOutsideIsSimulateOnTheRod) {
  // The built-in law stepped through ArmSimulation at T = dt gives simulate()'s run with the
  // sensors sampled at T, to rounding; copies step alike, alone or together.
  SegmentSpec spec = on_rod(0.1, 20);
  spec.sensors.sample_period = 0.01;
  const SimulationResult sim = simulate(ClosedLoop(spec), run(3.0));
  ASSERT_TRUE(sim.ok()) << sim.message;
  ArmSimulation arm({spec}, {.sample_period = 0.01});
  ASSERT_TRUE(arm.ok()) << arm.message();
  arm.reset();
  ArmSimulation a(arm), b(arm);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    arm.step(arm.builtin_torques());
    if ((k + 1) % 5 == 0) {
      const TimeSample& s = sim.series[static_cast<std::size_t>((k + 1) / 5)];
      ASSERT_NEAR(arm.time(), s.t, 1e-12);
      worst = std::max({worst, std::abs(arm.state(0).back() - s.ql), std::abs(arm.estimate(0).back() - s.qhl),
                        std::abs(arm.applied_torques()[0] - s.tau)});
    }
    const std::vector<double> ta = a.builtin_torques(), tb = b.builtin_torques();
    std::vector<ArmSimulation*> arms{&a, &b};
    std::vector<std::span<const double>> taus{ta, tb};
    ArmSimulation::step(arms, taus);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(a.state(0), arm.state(0));
  EXPECT_EQ(b.estimate(0), arm.estimate(0));
  // The readings are the rod's end angles at the sample.
  EXPECT_NEAR(arm.sensors()[0].y0, arm.state(0).front(), 1e-15);
  EXPECT_NEAR(arm.sensors()[0].yl, arm.state(0).back(), 1e-15);
}

TEST(RodLoop, AnArmLostOnTheRodSaysWhichSegmentAndWhen) {
  SegmentSpec spec = on_rod(1.0, 20);
  spec.rod.angle_limit = 1.5;
  ArmSimulation arm({spec}, {.sample_period = 0.01});
  arm.reset();
  for (int k = 0; k < 3000 && arm.ok(); ++k) arm.step(arm.builtin_torques());
  EXPECT_EQ(arm.status(), Status::diverged);
  EXPECT_NE(arm.message().find("segment 1: the rod's angle passed rod.angle_limit = 1.5 rad at t = "),
            std::string::npos)
      << arm.message();
  EXPECT_THROW(arm.step(arm.applied_torques()), std::logic_error);
  arm.reset();  // and it starts again
  EXPECT_TRUE(arm.ok());
}

TEST(RodLoop, TheEnvironmentOnTheRodEpisodesAndRandomises) {
  EnvOptions o;
  o.episode_steps = 200;
  o.randomize_a = 0.2;
  ArmEnv env({on_rod(0.1, 20)}, o);
  std::vector<double> obs(static_cast<std::size_t>(env.observation_size()));
  env.reset(3, obs.data());
  const double tip0 = env.arm().state(0).back();
  EXPECT_NEAR(obs[1], tip0, 1e-15);  // the tip sensor, noise-free
  double total = 0.0;
  int steps = 0;
  for (bool done = false; !done; ++steps) {
    const double tau = env.arm().builtin_torques()[0];
    const EnvStep r = env.step(&tau, obs.data());
    total += r.reward;
    done = r.terminated || r.truncated;
  }
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(std::isfinite(total));
  EXPECT_NE(env.truth(0).a, on_rod(0.1).plant.a);  // a drawn for the episode: the rod built from it
}

TEST(RodLoop, EveryBuiltInLawOnTheRod) {
  // At 1/20 of the default set point: output and state feedback (the latter through the rod's own
  // angles at the grid's nodes), with and without the controller's damper, hold the set point on
  // the rod as on the linear model (0.00998 - 0.01002 measured against 0.01).
  for (ControllerType type : {ControllerType::output_feedback, ControllerType::state_feedback})
    for (double damping : {0.0, 0.5}) {
      SegmentSpec spec = on_rod(0.05);
      spec.controller.type = type;
      spec.controller.damping = damping;
      const SimulationResult r = simulate(ClosedLoop(spec), run(30.0));
      ASSERT_TRUE(r.ok()) << to_string(type) << ": " << r.message;
      EXPECT_NEAR(r.series.back().ql, 0.01, 0.01 * 0.01) << to_string(type) << " damping " << damping;
    }
  // The paper's static law, whose loop diverges on the linear model (c = 2: `hyperarm run` compares the laws), leaves the
  // rod bent far from the set point: bounded by sin q where the linear model grows without bound.
  SegmentSpec paper = on_rod(0.05);
  paper.controller.type = ControllerType::paper;
  paper.plant.c = 2.0;
  paper.observer.cbar = -4.0;
  SegmentSpec linear = paper;
  linear.rod.model = PlantModel::linear;
  const SimulationResult a = simulate(ClosedLoop(linear), run(30.0)),
                         b = simulate(ClosedLoop(paper), run(30.0));
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_GT(std::abs(a.series.back().ql), 1e3);
  EXPECT_GT(std::abs(b.series.back().ql), 0.5);
  EXPECT_LT(b.rod.largest_angle, paper.rod.angle_limit);
}

}  // namespace
}  // namespace hyperarm
