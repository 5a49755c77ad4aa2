// The validity study (rod_validity.hpp): its measure of decay against the design's closed form, the
// rod's small-amplitude limit, the study's own bookkeeping, and its refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "hyperarm/rod_validity.hpp"
#include "hyperarm/set_point.hpp"

namespace hyperarm {
namespace {

RodValidityOptions small_study() {
  RodValidityOptions o;
  o.amplitudes = {0.2, 0.01, 0.05};  // not in order: the study sorts where it needs to
  o.mass_ratios = {1e-3, 0.1};
  o.gravities = {0.0, 0.3};
  o.dt = 0.004;
  o.elements = 40;
  o.threads = 2;
  return o;
}

TEST(RodValidity, MeasuresWhatTheDesignKeepsOnTheRod) {
  const SegmentSpec design = default_scenario();
  const RodValidity v = rod_validity(design, small_study());
  ASSERT_TRUE(v.ok()) << v.message;
  // The linear loop's decay is the design's: the closed loop's abscissa b/2 = -0.25 (0.245 measured
  // by the envelope's fit at dt = 0.002 s).
  EXPECT_NEAR(v.linear_decay_rate, 0.25, 0.02);
  ASSERT_EQ(v.amplitude.size(), 3u);
  // At 0.01 rad the rod is the design model: it keeps the decay (1.02 measured at dt = 0.002 s, 80 elements) and
  // the set point.
  const RodValidityPoint& small = v.amplitude[1];
  ASSERT_TRUE(small.ok()) << small.message;
  EXPECT_NEAR(small.keeps, 1.0, 0.1);
  EXPECT_LT(small.tip_error, 0.01 * 0.01);
  // At the default set point the default design loses the rod (MATH.md §13): the first lost one.
  EXPECT_FALSE(v.amplitude[0].ok());
  EXPECT_EQ(v.amplitude[0].keeps, 0.0);
  EXPECT_TRUE(std::isnan(v.amplitude[0].tip_error));
  EXPECT_GT(v.amplitude[0].largest_angle, design.rod.angle_limit);
  EXPECT_EQ(v.amplitude_lost, v.amplitude[2].ok() ? 0.2 : 0.05);
  EXPECT_EQ(v.amplitude_kept, v.amplitude[2].ok() && v.amplitude[2].keeps >= 0.9 ? 0.05 : 0.01);
  // The gravity sweep's first point and the mass-ratio sweep's first are the same run.
  EXPECT_EQ(v.gravity[0].decay_rate, v.mass_ratio[0].decay_rate);
  EXPECT_EQ(v.gravity[0].tip_error, v.mass_ratio[0].tip_error);
  // Gravity the design does not know of: the rod sags off its set point.
  ASSERT_TRUE(v.gravity[1].ok()) << v.gravity[1].message;
  EXPECT_GT(v.gravity[1].tip_error, 100.0 * v.gravity[0].tip_error);
}

// The design linearised about each set point's equilibrium on the rod (MATH.md §15): on the
// principal branch (to 0.075 of its 0.0765 rad) it keeps the decay and holds the tip within 1e-3
// rad, where the fixed design misses by its steady error on the sine-Gordon plant (Newton's steady
// state of that loop: the rod's dead load is the model's c sin q).
TEST(RodValidity, TheLinearisedDesignHoldsThePrincipalBranchsSetPoints) {
  RodValidityOptions o = small_study();
  o.amplitudes = {0.05, 0.075};
  o.mass_ratios = {1e-3};
  o.gravities = {0.0};
  SegmentSpec design = default_scenario();
  design.controller.linearise = Linearisation::equilibrium;
  const RodValidity lin = rod_validity(design, o);
  ASSERT_TRUE(lin.ok()) << lin.message;
  for (const RodValidityPoint& p : lin.amplitude) {
    ASSERT_TRUE(p.ok()) << p.message;
    EXPECT_GE(p.keeps, 0.9) << p.value;
    EXPECT_LE(p.tip_error, 1e-3) << p.value;
  }
  design.controller.linearise = Linearisation::none;
  const RodValidity fixed = rod_validity(design, o);
  ASSERT_TRUE(fixed.ok()) << fixed.message;
  EXPECT_EQ(fixed.linear_decay_rate, lin.linear_decay_rate);  // the same targets, one baseline
  SegmentSpec sg = default_scenario();
  sg.rod.model = PlantModel::sine_gordon;
  sg.reference.tip_angle = 0.05;
  const LoopEquilibrium steady = loop_equilibrium(ClosedLoop(sg));
  ASSERT_TRUE(steady.ok()) << steady.message;
  ASSERT_TRUE(fixed.amplitude[0].ok()) << fixed.amplitude[0].message;
  EXPECT_NEAR(fixed.amplitude[0].tip_error, std::abs(steady.tip_error), 0.05 * std::abs(steady.tip_error));
  EXPECT_GT(fixed.amplitude[0].tip_error, 10.0 * lin.amplitude[0].tip_error);
}

// Hanging across gravity (rod.gravity_angle = -pi/2): the design linearised about the weighted
// equilibrium (MATH.md §14, the weight's moment in the statics) keeps the decay and holds the
// 0.05 rad set point within 1e-3 rad on the rod up to rho_A g l^3 / EI = 1; the fixed design misses by
// its steady error on the sine-Gordon plant with the same weight (Newton's steady state of that loop,
// within 5 %: the rod's weight is the model's G(s) sin(phi - q)).
TEST(RodValidity, TheLinearisedDesignHoldsItsSetPointInGravity) {
  RodValidityOptions o = small_study();
  o.amplitudes = {0.05};
  o.mass_ratios = {1e-3};
  o.gravities = {0.1, 0.3, 1.0};
  o.sweep_amplitude = 0.05;
  SegmentSpec design = default_scenario();
  design.controller.linearise = Linearisation::equilibrium;
  const RodValidity lin = rod_validity(design, o);
  ASSERT_TRUE(lin.ok()) << lin.message;
  for (const RodValidityPoint& p : lin.gravity) {
    ASSERT_TRUE(p.ok()) << p.message;
    EXPECT_GE(p.keeps, 0.9) << p.value;
    EXPECT_LE(p.tip_error, 1e-3) << p.value;
  }
  design.controller.linearise = Linearisation::none;
  o.gravities = {0.1};
  const RodValidity fixed = rod_validity(design, o);
  ASSERT_TRUE(fixed.ok() && fixed.gravity[0].ok()) << fixed.message;
  SegmentSpec sg = default_scenario();
  sg.rod.model = PlantModel::sine_gordon;
  sg.reference.tip_angle = 0.05;
  const RodParameters rp = rod_parameters(sg.plant, sg.rod);
  sg.rod.gravity = 0.1 * rp.EI / (rp.rho_A * std::pow(rp.l, 3));
  const LoopEquilibrium steady = loop_equilibrium(ClosedLoop(sg));
  ASSERT_TRUE(steady.ok()) << steady.message;
  EXPECT_NEAR(fixed.gravity[0].tip_error, std::abs(steady.tip_error), 0.05 * std::abs(steady.tip_error));
  EXPECT_GT(fixed.gravity[0].tip_error, 100.0 * lin.gravity[0].tip_error);
}

TEST(RodValidity, BadOptionsNameTheField) {
  RodValidityOptions o = small_study();
  o.amplitudes.clear();
  try {
    (void)rod_validity(default_scenario(), o);
    FAIL() << "accepted no amplitude";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "validity.amplitudes");
  }
  o = small_study();
  o.gravities = {-1.0};
  EXPECT_THROW((void)rod_validity(default_scenario(), o), FieldError);
  o = small_study();
  o.keep = 1.5;
  EXPECT_THROW((void)rod_validity(default_scenario(), o), FieldError);
  SegmentSpec no_set_point = default_scenario();
  no_set_point.reference.active = false;
  EXPECT_THROW((void)rod_validity(no_set_point, small_study()), FieldError);
}

}  // namespace
}  // namespace hyperarm
