// The rod's profiles and its segments in series (rod.hpp, MATH.md §13) against closed forms: a
// couple on a rod of varying stiffness (theta = M int ds / EI), Greenhill's column under its own
// weight (q l^3 / EI = 7.8373), the tapered rod against the tapered design model at small
// amplitude; joints without drives change nothing, the segments' couples and cables bend
// piecewise circular arcs with the joint's kink exact, and the energy balance closes with every
// segment's work; the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/rod.hpp"
#include "rod_testing.hpp"

using namespace hyperarm;
using namespace hyperarm::rod_testing;

namespace {

constexpr double pi = std::numbers::pi;

// The observed order from errors at h, h/2, h/4 (the last two).
double order(const std::vector<double>& e) { return std::log2(e[e.size() - 2] / e.back()); }

}  // namespace

TEST(RodProfiles, CoupleOnAVaryingStiffnessFollowsItsIntegral) {
  // A clamped Kirchhoff rod with EI(s) = (1 - s/2)^4 under a tip couple M carries the moment M all
  // along: theta(s) = M int_0^s ds / EI = (2 M / 3) ((1 - s/2)^-3 - 1).
  const double M = 0.5;
  const auto exact = [&](double s) { return 2.0 * M / 3.0 * (std::pow(1.0 - 0.5 * s, -3.0) - 1.0); };
  std::vector<double> error, tip;
  for (int N : {10, 20, 40}) {
    RodParameters p = kirchhoff(N);
    p.stiffness_profile = [](double s) { return std::pow(1.0 - 0.5 * s, 4.0); };
    const Rod rod(p);
    RodState x = rod.straight();
    ASSERT_TRUE(rod.equilibrium(x, M, 4).ok());
    double worst = 0.0;
    for (int e = 0; e < N; ++e)
      worst = std::max(worst, std::abs(x.u(Rod::angle_index(e)) - exact((e + 0.5) * rod.h())));
    error.push_back(worst);
    tip.push_back(std::abs(rod.tip_angle(x, M) - exact(1.0)));
  }
  EXPECT_LT(error.back(), 1e-3);
  EXPECT_NEAR(order(error), 2.0, 0.1);
  EXPECT_NEAR(order(tip), 2.0, 0.1);
}

TEST(RodProfiles, ColumnBucklesUnderItsOwnWeightAtGreenhillsLoad) {
  // A clamped vertical column under its own weight q per length buckles at q l^3 / EI =
  // (3 j / 2)^2 = 7.8373, j = 1.86635 the first zero of J_{-1/3} (Greenhill). Gravity along the
  // rod toward the base; then the same load as a distributed dead load, on a rod with a mass
  // profile beside it (which the statics do not see).
  const double greenhill = std::pow(1.5 * 1.866350858873895, 2);
  for (const bool as_gravity : {true, false}) {
    std::vector<double> error;
    for (int N : {10, 20, 40}) {
      const auto lowest = [&](double q) {
        RodParameters p = kirchhoff(N);
        p.EA = p.GA = 1e6;
        if (as_gravity) {
          p.gravity = q;  // rho_A = 1
          p.gravity_angle = pi;
        } else {
          p.mass_profile = [](double s) { return 1.0 + s; };
          p.distributed_load = [q](double) { return Eigen::Vector2d(-q, 0.0); };
        }
        const Rod rod(p);
        RodState x = rod.straight();
        EXPECT_TRUE(rod.equilibrium(x, 0.0).ok());
        return lowest_stiffness(rod, x);
      };
      double lo = 7.0, hi = 9.0;
      ASSERT_GT(lowest(lo), 0.0);
      ASSERT_LT(lowest(hi), 0.0);
      for (int k = 0; k < 30; ++k) (lowest(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
      error.push_back(std::abs(0.5 * (lo + hi) - greenhill));
    }
    EXPECT_LT(error.back(), 1e-2) << as_gravity;
    EXPECT_NEAR(order(error), 2.0, 0.15) << as_gravity << " " << error[0] << " " << error[1] << " " << error[2];
  }
}

TEST(RodProfiles, TaperedRodFollowsTheTaperedDesignModelAtSmallAmplitude) {
  // The rod of a tapered segment (a cone of radius ratio 1/2, EI and I_rho varying 16-fold, the
  // foundation c r(s) carried as a compression that grows toward the base) released from a small
  // bend follows the tapered design model's own equation (simulate_plant on a fine grid) to the
  // rod's h^2 and its mass ratio's O(mu): the profiles and the load reach the rod as the model has
  // them. Without the distributed load (the tip load alone) it does not.
  const PlantCoefficients plant{};
  ASSERT_NE(plant.c, 0.0);
  const Taper cone{.law = TaperLaw::cone, .radius_ratio = 0.5};
  const double A = 1e-4, t_end = 1.0, dt = 1e-3, l = plant.l;
  const auto q0 = [&](double s) { return A * std::cos(pi * s / l); };
  const int fine = 800;
  const PlantRun linear = simulate_plant(
      plant, fine, t_end, dt, q0, [](double) { return 0.0; }, [](double) { return 0.0; },
      [](double, double) { return 0.0; }, false, Stepper::crank_nicolson, cone);
  const auto model_at = [&](double s) {  // linear between the fine grid's nodes
    const double j = s / l * fine;
    const int lo = std::min(static_cast<int>(j), fine - 1);
    return linear.q[lo] + (j - lo) * (linear.q[lo + 1] - linear.q[lo]);
  };
  const double peak = *std::max_element(linear.q.begin(), linear.q.end(),
                                        [](double a, double b) { return std::abs(a) < std::abs(b); });
  ASSERT_GT(std::abs(peak), 0.1 * A);
  RodModel m;
  m.model = PlantModel::rod;
  m.mass_ratio = 1e-6;
  m.stiffness = 1e6;
  std::vector<double> error;
  double without_load = 0.0;
  for (int N : {20, 40, 80}) {
    m.elements = N;
    for (const bool load : {true, false}) {
      RodParameters p = rod_parameters(plant, m, cone);
      if (!load) {
        if (N != 80) continue;
        p.distributed_load = nullptr;
      }
      const Rod rod(p);
      RodStepper stepper(rod);
      RodState x = rod.from_angles(q0);
      for (int k = 0; k < static_cast<int>(std::lround(t_end / dt)); ++k) ASSERT_TRUE(stepper.step(x, dt, 0.0).ok());
      double worst = 0.0;
      for (int e = 0; e < N; ++e)
        worst = std::max(worst, std::abs(x.u(Rod::angle_index(e)) - model_at((e + 0.5) * rod.h())));
      (load ? error.emplace_back() : without_load) = worst / std::abs(peak);
    }
  }
  EXPECT_LT(error.back(), 2e-4) << error[0] << " " << error[1] << " " << error[2];  // 8.1e-5 measured
  EXPECT_GT(order(error), 1.7) << error[0] << " " << error[1] << " " << error[2];
  EXPECT_GT(without_load, 10.0 * error.back());
}

TEST(RodProfiles, ANonPositiveProfileNamesIt) {
  RodParameters p;
  p.stiffness_profile = [](double s) { return 0.5 - s; };
  try {
    (void)Rod(p);
    FAIL() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "rod.stiffness_profile");
  }
  p.stiffness_profile = nullptr;
  p.distributed_load = [](double) { return Eigen::Vector2d(std::nan(""), 0.0); };
  EXPECT_THROW((void)Rod(p), FieldError);
}

TEST(RodSeries, JointsWithoutDrivesChangeNothing) {
  RodParameters p;
  p.EA = p.GA = 500.0;
  p.b1 = 0.1;
  const Rod one(p);
  p.joints = {0.25, 0.5};
  const Rod three(p);
  EXPECT_EQ(three.segments(), 3);
  EXPECT_EQ(three.joint_node(1), 20);
  RodState a = one.straight(0.1), b = three.straight(0.1);
  for (int k = 0; k < 50; ++k) {
    const double tau = std::sin(0.1 * k);
    ASSERT_TRUE(one.step(a, 1e-2, tau).ok());
    ASSERT_TRUE(three.step(b, 1e-2, tau).ok());
  }
  EXPECT_LT((a.u - b.u).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(RodSeries, SegmentsDrivesBendPiecewiseArcsWithAnExactKink) {
  // Clamped at 0, a joint at s1 = l / 2: segment 0's cables give M0 = r_c (a - b) at s1, the tip
  // couple M1 at l. Beyond s1 the moment is M1, before it M0 + M1: theta is linear in s with slope
  // (M0 + M1) / EI, then M1 / EI, exactly at the elements' middles (the joint's moment shared by the
  // two elements beside it; the cables only shorten the backbone along its director), and
  // joint_angle is theta(s1) exactly.
  const double a = 30.0, b = 10.0, M1 = 0.3, s1 = 0.5;
  RodParameters p = kirchhoff(40);
  p.EA = 1e3;
  p.cable_offset = 0.02;
  p.joints = {s1};
  const Rod rod(p);
  RodState x = rod.straight();
  RodInput in(M1);
  in.joints = {{0.0, a, b}};
  const RodStepResult solved = rod.equilibrium(x, in, 4);
  ASSERT_TRUE(solved.ok()) << solved.message << " " << solved.iterations;
  const double M0 = p.cable_offset * (a - b), kink = (M0 + M1) * s1 / p.EI;
  const auto exact = [&](double s) { return s < s1 ? (M0 + M1) * s / p.EI : kink + M1 * (s - s1) / p.EI; };
  for (int e = 0; e < 40; ++e) EXPECT_NEAR(x.u(Rod::angle_index(e)), exact((e + 0.5) * rod.h()), 1e-12) << e;
  EXPECT_NEAR(rod.joint_angle(x, 0, in), kink, 1e-12);
  EXPECT_NEAR(rod.tip_angle(x, in), exact(1.0), 1e-12);
  const auto [base, tip] = rod.segment_angles(x, 1, in);
  EXPECT_NEAR(base, kink, 1e-12);
  EXPECT_NEAR(tip, exact(1.0), 1e-12);
  // Segment 0's cables run to s1: turned by the angle there (the mean of the elements beside the
  // joint: theta(s1) - M0 h / 4 EI); compressed by a + b below s1 only.
  const Eigen::Vector2d L = rod.cable_lengths(x, 0);
  EXPECT_NEAR(L(1) - L(0), 2.0 * p.cable_offset * (kink - 0.25 * M0 * rod.h() / p.EI), 1e-12);
  EXPECT_NEAR(0.5 * (L(0) + L(1)), s1 * (1.0 - (a + b) / p.EA), 1e-12);
}

TEST(RodSeries, EnergyBalanceClosesWithEverySegmentsWork) {
  RodParameters p;
  p.EA = p.GA = 500.0;
  p.c_t = 0.2;
  p.b1 = 0.1;
  p.base = RodBase::clamped;
  p.cable_offset = 0.05;
  p.joints = {0.3, 0.6};
  const Rod rod(p);
  RodStepper stepper(rod);
  RodState x = rod.straight();
  const double dt = 1e-2;
  for (int k = 0; k < 150; ++k) {
    RodInput in(0.1 * std::cos(0.2 * k), 8.0, 5.0 + 3.0 * std::sin(0.3 * k));
    in.joints = {{0.2 * std::sin(0.1 * k), 20.0 + 10.0 * std::sin(0.1 * k), 5.0},
                 {0.0, 2.0, 12.0 + 4.0 * std::cos(0.15 * k)}};
    const double E0 = rod.energy(x);
    const RodState before = x;
    ASSERT_TRUE(stepper.step(x, dt, in).ok());
    double work = 0.0;
    for (int s = 0; s < 3; ++s) {
      const Eigen::Vector2d dL = rod.cable_lengths(x, s) - rod.cable_lengths(before, s);
      const double ca = s < 2 ? in.joints[s].cable_a : in.cable_a, cb = s < 2 ? in.joints[s].cable_b : in.cable_b;
      const double tau = s < 2 ? in.joints[s].couple : in.tip_couple;
      // the couple turns the angle at its joint (the mean of the elements beside it) or the last element
      const auto angle = [&](const RodState& y) {
        if (s == 2) return y.u(Rod::angle_index(p.elements - 1));
        const int n = rod.joint_node(s);
        return 0.5 * (y.u(Rod::angle_index(n - 1)) + y.u(Rod::angle_index(n)));
      };
      work += -ca * dL(0) - cb * dL(1) + tau * (angle(x) - angle(before));
    }
    const double lost = dissipated(p, rod, (x.u - before.u) / dt, dt);
    EXPECT_NEAR(rod.energy(x) - E0, work - lost, 1e-10) << k;
  }
}

TEST(RodSeries, BadJointsNameTheField) {
  RodParameters p;  // 40 elements on l = 1: nodes at multiples of 0.025
  const auto field_of = [&](std::vector<double> joints) {
    p.joints = std::move(joints);
    try {
      p.validate();
    } catch (const FieldError& e) {
      return e.field;
    }
    return std::string("accepted");
  };
  EXPECT_EQ(field_of({0.26}), "rod.joints[0]");       // off the nodes
  EXPECT_EQ(field_of({0.5, 0.25}), "rod.joints[1]");  // not increasing
  EXPECT_EQ(field_of({1.0}), "rod.joints[0]");        // at the tip
  EXPECT_EQ(field_of({0.0}), "rod.joints[0]");        // at the base
  EXPECT_EQ(field_of({0.25, 0.5}), "accepted");
  const Rod rod(p);
  RodState x = rod.straight();
  RodInput in;
  in.joints = {{0.0, 1.0, 1.0}};  // one drive for two joints
  EXPECT_THROW((void)rod.step(x, 1e-2, in), std::invalid_argument);
  in.joints = {{0.0, 1.0, 1.0}, {0.0, -1.0, 0.0}};  // a cable that pushes
  EXPECT_THROW((void)rod.step(x, 1e-2, in), std::invalid_argument);
  EXPECT_THROW((void)rod.segment_angles(x, 3, in), std::invalid_argument);
}
