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

TEST(Studies, TheLargestSamplePeriodBracketsTheBoundary) {
  const ClosedLoop loop(small_design());
  ExportOptions o;
  o.sample_period = 1e-3;
  const double T = largest_sample_period(loop, o);
  ASSERT_GT(T, o.sample_period);
  ASSERT_LT(T, 1.0);
  EXPECT_LT(sampled_radius_at(loop, o, T), 1.0);
  EXPECT_GE(sampled_radius_at(loop, o, 1.02 * T), 1.0);  // bisected to 1 %
  // A required decay: the period found meets it, 2 % more does not.
  const double decay = 0.1;
  const double Td = largest_sample_period(loop, o, decay);
  ASSERT_GT(Td, 0.0);
  EXPECT_LE(std::log(sampled_radius_at(loop, o, Td)) / Td, -decay);
  EXPECT_GT(std::log(sampled_radius_at(loop, o, 1.02 * Td)) / (1.02 * Td), -decay);
  EXPECT_LE(Td, T * 1.02);
  EXPECT_THROW((void)largest_sample_period(loop, o, -1.0), std::invalid_argument);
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
