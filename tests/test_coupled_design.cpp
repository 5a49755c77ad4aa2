// The coupled design (coupled.hpp, MATH.md §16): its loop's spectrum is the union of the segments'
// target spectra (the seed's free base for the first, a held base for the joints'), on 2, 4 and 8
// segments; the independent designs on the same arms lose the decay; refusals name the field.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "hyperarm/closed_loop.hpp"
#include "export/internal.hpp"
#include "hyperarm/coupled.hpp"

using namespace hyperarm;

namespace {

double nearest(const Eigen::VectorXcd& s, std::complex<double> z) {
  double best = INFINITY;
  for (Eigen::Index i = 0; i < s.size(); ++i) best = std::min(best, std::abs(s(i) - z));
  return best;
}

// The target w_tt = a w_ss + b w_t + cbar w on [0, l], w_s(l) = 0 and w_s(0) = 0 (free) or
// w(0) = 0 (held): kappa_n = n pi / l or (n + 1/2) pi / l, sigma^2 - b sigma - (cbar - a kappa^2) = 0.
std::vector<std::complex<double>> target(const PlantCoefficients& p, double cbar, bool held, int modes) {
  std::vector<std::complex<double>> z;
  for (int n = 0; n < modes; ++n) {
    const double k = (n + (held ? 0.5 : 0.0)) * std::numbers::pi / p.l;
    const std::complex<double> root = std::sqrt(std::complex<double>(0.25 * p.b * p.b + cbar - p.a * k * k));
    z.push_back(0.5 * p.b + root), z.push_back(0.5 * p.b - root);
  }
  return z;
}

SegmentSpec segment(double cbar_o, double cbar_c, int N = 24) {
  SegmentSpec s = default_scenario();
  s.space = SpaceScheme::spectral;
  s.N = N;
  s.viscosity = 0.0;
  s.observer.cbar = cbar_o;
  s.controller.cbar = cbar_c;
  return s;
}

// The coupled design's loop is the cascade (its coupling against it at rounding), and its slowest
// modes are the targets' in closed form: the seed's free base for the first segment, a held base for
// every other (and for a clamped arm's first), on 2, 4 and 8 segments with either base.
TEST(CoupledDesign, ItsSpectrumIsTheUnionOfTheTargets) {
  for (int m : {2, 4, 8}) {
    std::vector<SegmentSpec> arm;
    for (int i = 0; i < m; ++i) arm.push_back(segment(-2.0 - 0.37 * i, -4.0 - 0.53 * i));
    for (ArmBase base : {ArmBase::free, ArmBase::clamped}) {
      const CoupledLoopSpectrum r = coupled_loop_spectrum(arm, base, ArmDesign::coupled);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_LE(r.cascade_residual, 1e-13) << m;
      double worst = 0.0;
      for (int i = 0; i < m; ++i)
        for (double cbar : {arm[i].observer.cbar, arm[i].controller.cbar})
          for (auto z : target(arm[i].plant, cbar, i > 0 || base == ArmBase::clamped, 3))
            worst = std::max(worst, nearest(r.eigenvalues, z) / std::abs(z));
      EXPECT_LE(worst, 1e-8) << m << " segments, " << to_string(base);
      EXPECT_NEAR(r.abscissa, 0.5 * arm[0].plant.b, 1e-9);
      EXPECT_EQ(r.design_abscissa.size(), static_cast<std::size_t>(m));
      // Every mode of the loop is one of its segments' own loops' (the designs alone).
      EXPECT_NEAR(r.abscissa, -r.design_decay, 1e-9);
    }
  }
}

// One segment with the seed's base: the coupled design is the seed's own loop, eigenvalue for
// eigenvalue.
TEST(CoupledDesign, OneSegmentIsTheSeedsLoop) {
  const SegmentSpec s = segment(-2.0, -4.0, 16);
  const CoupledLoopSpectrum r = coupled_loop_spectrum({s}, ArmBase::free, ArmDesign::coupled);
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(ClosedLoop(s).matrix()), false);
  ASSERT_EQ(es.eigenvalues().size(), r.eigenvalues.size());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    worst = std::max(
        worst, nearest(r.eigenvalues, es.eigenvalues()(i)) / std::max(1.0, std::abs(es.eigenvalues()(i))));
  EXPECT_LE(worst, 1e-9);
}

// On finite differences the cascade is exact as well (the joint's node shared in the weak form),
// and the slow modes converge to the targets at second order.
TEST(CoupledDesign, OnFiniteDifferencesItConvergesAtSecondOrder) {
  std::vector<double> error;
  for (int N : {32, 64, 128}) {
    std::vector<SegmentSpec> arm;
    for (int i = 0; i < 3; ++i) {
      arm.push_back(segment(-2.0 - 0.37 * i, -4.0 - 0.53 * i, N));
      arm.back().space = SpaceScheme::finite_difference;
    }
    const CoupledLoopSpectrum r = coupled_loop_spectrum(arm, ArmBase::free, ArmDesign::coupled);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LE(r.cascade_residual, 1e-13);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i)
      for (double cbar : {arm[i].observer.cbar, arm[i].controller.cbar})
        for (auto z : target(arm[i].plant, cbar, i > 0, 2))
          worst = std::max(worst, nearest(r.eigenvalues, z));
    error.push_back(worst);
  }
  for (std::size_t k = 1; k < error.size(); ++k) {
    const double order = std::log2(error[k - 1] / error[k]);
    EXPECT_GT(order, 1.8) << error[k - 1] << " -> " << error[k];
    EXPECT_LT(order, 2.2) << error[k - 1] << " -> " << error[k];
  }
}

// Identical default segments: the independent designs are unstable on the arm (MATH.md §16), the
// coupled design keeps the designed decay.
TEST(CoupledDesign, KeepsTheDecayTheIndependentDesignsLose) {
  for (int m : {2, 4, 8}) {
    const std::vector<SegmentSpec> arm(m, segment(-2.0, -4.0, 16));
    const CoupledLoopSpectrum independent = coupled_loop_spectrum(arm, ArmBase::free, ArmDesign::independent);
    const CoupledLoopSpectrum coupled = coupled_loop_spectrum(arm, ArmBase::free, ArmDesign::coupled);
    ASSERT_TRUE(independent.ok() && coupled.ok()) << independent.message << coupled.message;
    EXPECT_GT(independent.abscissa, 0.0) << m;
    EXPECT_NEAR(coupled.abscissa, -0.25, 1e-9) << m;
  }
}

// What the coupled design does not take is refused naming the field; a design that misses its
// target is a status, never a success.
TEST(CoupledDesign, RefusesWhatItDoesNotTake) {
  std::vector<SegmentSpec> arm(2, segment(-2.0, -4.0, 12));
  auto field_of = [](const std::vector<SegmentSpec>& a, ArmDesign d) {
    try {
      (void)coupled_loop_spectrum(a, ArmBase::free, d);
    } catch (const FieldError& e) {
      return e.field;
    }
    return std::string("accepted");
  };
  std::vector<SegmentSpec> a = arm;
  a[1].observer.damping = 0.5;
  EXPECT_EQ(field_of(a, ArmDesign::coupled), "segment[2].observer.damping");
  a = arm;
  a[0].controller.type = ControllerType::state_feedback;
  EXPECT_EQ(field_of(a, ArmDesign::coupled), "segment[1].controller.type");
  a = arm;
  a[1].taper.law = TaperLaw::cone;
  EXPECT_EQ(field_of(a, ArmDesign::independent), "segment[2].taper.law");
  EXPECT_EQ(field_of(arm, ArmDesign::coupled), "accepted");
  // The first segment's observer with the printed gains (unstable for c > 0, MATH.md §5): the loop
  // holds that segment's own unstable modes, a failed status with the measured abscissa.
  a = arm;
  a[0].observer_options.variant = ObserverVariant::paper;
  const CoupledLoopSpectrum r = coupled_loop_spectrum(a, ArmBase::free, ArmDesign::coupled);
  EXPECT_EQ(r.status, Status::failed) << r.message;
  EXPECT_GT(r.abscissa, 0.0);
  EXPECT_NE(r.message.find(export_detail::three_digits(r.abscissa)), std::string::npos) << r.message;
}

}  // namespace

namespace {

// The coupled design simulated: the loop's norm decays at the proof's rate |b|/2 on 2 and 4
// default segments (from a smooth shape, the observers from zero), where the independent designs'
// grows at the rate of their unstable modes. Identical segments repeat their targets' eigenvalues
// along the cascade (chains of up to m), so the norm is ~ t^(m-1) e^(-t/4): over [T/2, T] the fitted
// rate is 1/4 less at most (m - 1) / (T/2).
TEST(CoupledDesign, ItsResponseDecaysAtTheProofsRate) {
  for (int m : {2, 4}) {
    const std::vector<SegmentSpec> arm(m, segment(-2.0, -4.0, 16));
    const CoupledLoopResponse c = coupled_loop_response(arm, ArmBase::free, ArmDesign::coupled, 160.0, 1600);
    const CoupledLoopResponse i =
        coupled_loop_response(arm, ArmBase::free, ArmDesign::independent, 60.0, 600);
    const CoupledLoopSpectrum si = coupled_loop_spectrum(arm, ArmBase::free, ArmDesign::independent);
    ASSERT_TRUE(c.ok() && i.ok()) << c.message << i.message;
    const double T = c.t.back();
    EXPECT_LE(c.decay_rate, 0.25 + 0.01) << m;
    EXPECT_GE(c.decay_rate, 0.25 - (m - 1) / (0.5 * T)) << m;
    EXPECT_NEAR(i.decay_rate, -si.abscissa, 2e-3) << m;
    EXPECT_LT(i.decay_rate, 0.0) << m;
  }
}

}  // namespace

#include "hyperarm/robustness.hpp"

namespace {

// The arm's radius for a shared model error is what it says: every corner of the box at the
// radius keeps the loop stable, and the corner it reports at the radius plus the tolerance does not
// (each plant's loop solved again by coupled_loop_spectrum with the segments' true plants). Segments
// with c = -1 (stable alone), where both designs hold the arm.
TEST(CoupledDesign, ItsRadiusIsTheEdgeOfStability) {
  std::vector<SegmentSpec> arm(2, segment(-2.0, -4.0, 12));
  for (auto& s : arm) s.plant.c = -1.0;
  for (ArmDesign d : {ArmDesign::independent, ArmDesign::coupled}) {
    const CoupledLoopRadius r = coupled_loop_radius(arm, ArmBase::free, d, 0.5, 1e-3);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_GT(r.radius, 0.0);
    auto abscissa = [&](const PlantScale& scale) {
      std::vector<SegmentSpec> truth = arm;
      for (auto& s : truth) s.true_plant = scaled_plant(s.plant, scale);
      const CoupledLoopSpectrum q = coupled_loop_spectrum(truth, ArmBase::free, d);
      EXPECT_TRUE(q.ok()) << q.message;
      return q.abscissa;
    };
    for (int corner = 0; corner < 16; ++corner) {
      PlantScale scale;
      for (int p = 0; p < 4; ++p) scale[p] = (corner >> p & 1) ? 1.0 + r.radius : 1.0 - r.radius;
      EXPECT_LT(abscissa(scale), 0.0) << to_string(d) << " corner " << corner;
    }
    PlantScale beyond;
    for (int p = 0; p < 4; ++p) beyond[p] = 1.0 + (r.worst_scale[p] > 1.0 ? 1.0 : -1.0) * (r.radius + 1e-3);
    EXPECT_GE(abscissa(beyond), 0.0) << to_string(d);
  }
  // The independent designs' unstable arm has no radius, said so.
  const CoupledLoopRadius none = coupled_loop_radius(std::vector<SegmentSpec>(2, segment(-2.0, -4.0, 12)),
                                                     ArmBase::free, ArmDesign::independent);
  EXPECT_TRUE(none.ok());
  EXPECT_EQ(none.radius, 0.0);
  EXPECT_GT(none.nominal_abscissa, 0.0);
  EXPECT_NE(none.message.find("unstable"), std::string::npos);
}

}  // namespace
