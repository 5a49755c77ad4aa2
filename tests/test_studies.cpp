// The analyses of studies.hpp against what defines them: a point's metrics are the single calls'
// results, the largest sample period brackets the stability (or decay) boundary, and the export
// margins are the robustness analyses of the controller and its variants.
#include <gtest/gtest.h>

#include <cmath>

#include "hyperarm/studies.hpp"

namespace hyperarm {
namespace {

SegmentSpec small_design() {
  SegmentSpec s;
  s.N = 24;
  s.reference = {.active = true, .tip_angle = 0.2, .curve = {}};
  return s;
}

TEST(Studies, PointMetricsAreTheSingleCalls) {
  const SegmentSpec spec = small_design();
  PointOptions o;
  o.simulation.t_end = 4.0;
  o.spectrum.N = 64;
  o.tuning.N = 16;
  o.radius = RobustnessOptions{.N = 12};
  const PointMetrics m = point_metrics(spec, o);
  ASSERT_TRUE(m.ok()) << m.message;
  const ClosedLoop loop(spec);
  EXPECT_EQ(m.abscissa, closed_loop_spectrum(loop).spectral_abscissa);
  EXPECT_EQ(m.observer_abscissa, error_system_spectrum(loop.observer(), o.spectrum).spectral_abscissa);
  const Evaluation e = evaluate_design(o.tuning, spec);
  EXPECT_EQ(m.objective, e.objective);
  const SimulationResult sim = simulate(loop, o.simulation);
  EXPECT_EQ(m.final_error, sim.final_error);
  EXPECT_EQ(m.max_abs_tau, sim.max_abs_tau);
  EXPECT_EQ(m.radius, RobustnessAnalysis(spec, *o.radius).radius().radius);
  const auto names = PointMetrics::names(true);
  const auto values = m.values(true);
  ASSERT_EQ(names.size(), values.size());
  EXPECT_EQ(names.back(), "radius");
  EXPECT_EQ(PointMetrics::names(false).size() + 1, names.size());
  // The tuning terms add up to the objective with the weights (tuning.hpp).
  const TuningWeights& w = o.tuning.weights;
  EXPECT_NEAR(m.objective,
              w.tracking * m.tracking_ise + w.effort * m.effort + w.observer * m.observer_ise + w.noise * m.gain_norms,
              1e-12 * std::abs(m.objective));
}

TEST(Studies, AFailedLoopIsAStatusWithNoMetrics) {
  SegmentSpec spec = small_design();
  spec.observer_options.fredholm.max_condition = 1.0 + 1e-12;  // every design refused as ill-conditioned
  const PointMetrics m = point_metrics(spec, PointOptions{});
  EXPECT_FALSE(m.ok());
  EXPECT_FALSE(m.message.empty());
  for (double v : m.values(true)) EXPECT_TRUE(std::isnan(v));
}

// The first period of an independent geometric scan (ratio 1.004, from below the library's
// start) where `fails` holds; +inf when none up to `up`.
template <class Fails>
double first_failure(double from, double up, const Fails& fails) {
  for (double T = from; T <= up; T *= 1.004)
    if (fails(T)) return T;
  return INFINITY;
}

TEST(Studies, TheLargestSamplePeriodIsTheEndOfTheFirstStableIntervalOfAnIndependentScan) {
  const ClosedLoop loop(small_design());
  ExportOptions o;
  o.sample_period = 1e-3;
  const PeriodScan s = scan_sample_periods(loop, o);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.plant, "finite_difference N = 24");
  const double T = s.largest_stable_period;
  ASSERT_GT(T, s.start);
  ASSERT_LT(T, 1.0);
  EXPECT_EQ(largest_sample_period(loop, o), T);
  const double lost =
      first_failure(0.5 * s.start, 1.1 * T, [&](double t) { return !(sampled_radius_at(loop, o, t) < 1.0); });
  EXPECT_GT(lost, T);          // stable all the way up to T
  EXPECT_LT(lost, 1.015 * T);  // and lost within the bisection's 1 % (and a step of this scan) above it
  // The answer does not depend on the period the options start from.
  o.sample_period = 0.5 * T;
  EXPECT_EQ(scan_sample_periods(loop, o).largest_stable_period, T);
  // A required decay: the end of its first interval, at or before the stable one's.
  const double decay = 0.1;
  const double Td = largest_sample_period(loop, o, decay);
  ASSERT_GT(Td, 0.0);
  EXPECT_LE(Td, T);
  const double slow = first_failure(0.5 * s.start, 1.1 * Td, [&](double t) {
    return !(std::log(sampled_radius_at(loop, o, t)) / t <= -decay);
  });
  EXPECT_GT(slow, Td);
  EXPECT_LT(slow, 1.015 * Td);
  EXPECT_THROW((void)largest_sample_period(loop, o, -1.0), std::invalid_argument);
}

// A period at which the plant grows past double's range over one sample has no radius (NaN, not
// a tiny number read off overflowed matrices), and the command refuses it.
TEST(Studies, APeriodWhoseExponentialOverflowsHasNoRadius) {
  const ClosedLoop loop(small_design());
  for (double T : {1e3, 1e6, 1e300}) {
    ExportOptions o;
    o.sample_period = T;
    const DiscreteController c = export_controller(loop, o);
    if (c.ok()) EXPECT_TRUE(std::isnan(sampled_radius(loop, c))) << T;
    EXPECT_FALSE(sampled_radius_at(loop, o, T) < 1.0) << T;
  }
}

TEST(Studies, ExportMarginsAreTheRobustnessOfEachVariant) {
  const SegmentSpec spec = small_design();
  const ClosedLoop loop(spec);
  const RobustnessOptions r{.N = 12};
  const DiscreteController c = export_controller(loop, ExportOptions{});
  ASSERT_TRUE(c.ok()) << c.message;
  const ExportMargins m = export_margins(spec, loop, c, r);
  ASSERT_TRUE(m.ok()) << m.message;
  EXPECT_EQ(m.robust_radius, sampled_robustness(spec, c, r).radius().radius);
  EXPECT_EQ(m.continuous_robust_radius, RobustnessAnalysis(spec, r).radius().radius);
  EXPECT_DOUBLE_EQ(m.robust_radius_ratio, m.robust_radius / m.continuous_robust_radius);
  EXPECT_EQ(m.other_delay.delay_samples, 1 - c.options.delay_samples);
  ExportOptions delayed = c.options;
  delayed.delay_samples = 1 - delayed.delay_samples;
  EXPECT_EQ(m.other_delay.spectral_radius, sampled_radius(loop, export_controller(loop, delayed)));
  EXPECT_EQ(m.other_delay.largest_stable_period, largest_sample_period(loop, delayed));
  EXPECT_EQ(m.other_precision.spectral_radius, sampled_radius(loop, rounded_to_float(c)));
  EXPECT_EQ(m.other_precision.largest_stable_period, 0.0);  // not searched (it would export again in double)
}

// The robustness study is its single analyses: the radius on N and on 2N, the comparisons, the
// margins and the map, and the reported radius the smaller of the two grids' or their Richardson
// extrapolation, never above either.
TEST(Studies, TheRobustnessStudyIsItsAnalysesAndReportsTheSaferRadius) {
  const SegmentSpec spec = small_design();
  const RobustnessOptions r{.N = 12};
  const MapOptions map{.span = 0.2, .points = 3};
  const RobustnessStudy st = robustness_study(spec, r, map);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(st.radius.radius, RobustnessAnalysis(spec, r).radius().radius);
  RobustnessOptions fine = r;
  fine.N = 24;
  EXPECT_EQ(st.fine_N, 24);
  EXPECT_EQ(st.fine.radius, RobustnessAnalysis(spec, fine).radius().radius);
  SegmentSpec state = spec;
  state.controller.type = ControllerType::state_feedback;
  EXPECT_EQ(st.state.radius, RobustnessAnalysis(state, r).radius().radius);
  EXPECT_EQ(st.damping, std::max(spec.controller.damping, 2.0));
  EXPECT_EQ(st.map.x_scales.size(), 3u);
  EXPECT_EQ(st.map.abscissa, RobustnessAnalysis(spec, r).map(map).abscissa);
  EXPECT_EQ(st.margins.margins.size(), r.parameters.size());
  EXPECT_LE(st.reported.radius, std::min(st.radius.radius, st.fine.radius));
  const double richardson = st.fine.radius + (st.fine.radius - st.radius.radius) / 3.0;
  EXPECT_EQ(st.reported.radius, st.method == "Richardson extrapolation of N and 2N"
                                    ? std::max(richardson, 0.0)
                                    : std::min(st.radius.radius, st.fine.radius));
  EXPECT_DOUBLE_EQ(st.error_estimate, std::abs(st.fine.radius - st.radius.radius) / 3.0);  // second order
  EXPECT_EQ(st.resolved, st.error_estimate <= r.tolerance);
  EXPECT_EQ(st.evaluations, st.radius.evaluations + st.margins.evaluations + st.map.evaluations +
                                st.state.evaluations + st.damper.evaluations + st.fine.evaluations);
  const RobustnessStudy coarse = robustness_study(spec, r, map, false);
  EXPECT_FALSE(coarse.refined);
  EXPECT_TRUE(coarse.resolved);
  EXPECT_EQ(coarse.reported.radius, st.radius.radius);
  EXPECT_THROW((void)robustness_study(spec, r, MapOptions{.x = Uncertain::c, .y = Uncertain::c}), FieldError);
}

}  // namespace
}  // namespace hyperarm
