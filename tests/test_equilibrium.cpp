// The nonlinear equilibrium of a set point (equilibrium.hpp) against closed forms: the sine-Gordon
// statics a q'' + c sin q = 0 is the pendulum in s, q(s) = 2 asin(k sn(K(k) - w s, k)) with
// k = sin(q(0) / 2), w = sqrt(c / a) (elliptic integrals, std::ellint_1); at small set points the
// linear model's reference; a tapered segment's shape satisfies its own equation; the branches and
// the principal branch's folds; gravity's moment against its small-weight closed form and against
// the rod's own statics; the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>

#include "hyperarm/convergence.hpp"
#include "hyperarm/equilibrium.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/rod.hpp"

using namespace hyperarm;

namespace {

// am(u, k): F(phi, k) = u for phi, by bisection (F odd and increasing in phi).
double amplitude(double u, double k) {
  double lo = -4.0 * std::numbers::pi, hi = 4.0 * std::numbers::pi;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::ellint_1(std::abs(k), mid) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The pendulum's closed form from the base angle q0: (q(s), q'(s)).
std::pair<double, double> pendulum(double q0, double w, double s) {
  const double k = std::sin(0.5 * q0), phi = amplitude(std::comp_ellint_1(std::abs(k)) - w * s, k);
  return {2.0 * std::asin(k * std::sin(phi)), -2.0 * k * w * std::cos(phi)};
}

}  // namespace

TEST(Equilibrium, MatchesThePendulumsEllipticSolution) {
  const PlantCoefficients p{};  // a = 1, c = 3, d = 1, l = 1
  const double w = std::sqrt(p.c / p.a);
  for (double target : {0.02, 0.1, 0.2, -0.15}) {
    const NonlinearEquilibrium e = nonlinear_equilibrium(p, target);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_EQ(e.principal, target >= e.reachable_low && target <= e.reachable_high) << target;
    const auto [tip, slope] = pendulum(e.base_angle, w, p.l);
    EXPECT_NEAR(tip, target, 1e-9) << target;
    EXPECT_NEAR(e.torque, slope / p.d, 1e-9) << target;
    for (double s : {0.0, 0.3, 0.7, 1.0}) EXPECT_NEAR(e.shape(s), pendulum(e.base_angle, w, s).first, 1e-9) << s;
    EXPECT_LE(e.error, 1e-11);
  }
}

TEST(Equilibrium, SmallSetPointsAreTheLinearReference) {
  // q_r = A phi + O(A^3): the base angle and the torque against reachable_reference's, relative
  // difference of the order of the amplitude squared.
  const PlantCoefficients p{};
  for (double target : {1e-2, 1e-3}) {
    const NonlinearEquilibrium e = nonlinear_equilibrium(p, target);
    const ReachableReference linear = reachable_reference(p, target);
    ASSERT_TRUE(e.ok() && linear.ok());
    const double A = linear.amplitude;
    EXPECT_NEAR(e.base_angle / A, 1.0, 2.0 * A * A) << target;
    EXPECT_NEAR(e.torque / linear.torque, 1.0, 2.0 * A * A) << target;
    EXPECT_GT(std::abs(e.base_angle / A - 1.0), 1e-3 * A * A);  // the nonlinearity is seen
  }
}

TEST(Equilibrium, ATaperedShapeSatisfiesItsOwnEquation) {
  // a (e q')' + c r sin q = 0 with the cone's e and r: the tabulated shape's flux e q' differenced
  // at second order, q'(0) = 0 and q(l) the set point.
  const PlantCoefficients p{};
  const Taper cone{.law = TaperLaw::cone, .radius_ratio = 0.5};
  EquilibriumOptions o;
  o.samples = 401;
  const NonlinearEquilibrium e = nonlinear_equilibrium(p, 0.1, cone, o);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_NEAR(e.q.back(), 0.1, o.tolerance);  // the tabulation's steps differ from the solve's
  EXPECT_EQ(e.q_s.front(), 0.0);
  double worst = 0.0, scale = 0.0;
  for (std::size_t j = 1; j + 1 < e.s.size(); ++j) {
    const double h = e.s[j + 1] - e.s[j];
    const double flux = (cone.e(e.s[j + 1], p.l) * e.q_s[j + 1] - cone.e(e.s[j - 1], p.l) * e.q_s[j - 1]) / (2 * h);
    const double load = p.c / p.a * cone.r(e.s[j], p.l) * std::sin(e.q[j]);
    worst = std::max(worst, std::abs(flux + load));
    scale = std::max(scale, std::abs(load));
  }
  EXPECT_LT(worst, 1e-4 * scale);
  EXPECT_NEAR(e.torque, cone.e(p.l, p.l) * e.q_s.back() / p.d, 1e-12);
}

TEST(Equilibrium, BranchesAndThePrincipalBranchsFolds) {
  // The default segment (c = 3, w l = 1.73 > pi / 2: past the linear shape's first zero): the tip
  // as a function of the base angle falls from q(0) = 0 (slope cos w l < 0) to a fold where the
  // pendulum's quarter period K(k) / w reaches l, so the principal branch reaches a bounded range,
  // symmetric (q -> -q); each branch through a set point is an equilibrium, one of them principal.
  const PlantCoefficients p{};
  const NonlinearEquilibrium e = nonlinear_equilibrium(p, 0.05);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_NEAR(e.reachable_low, -e.reachable_high, 1e-9);
  EXPECT_GT(e.reachable_high, 0.05);
  const double w = std::sqrt(p.c / p.a);
  int principal = 0;
  for (const EquilibriumBranch& b : e.branches) {
    EXPECT_NEAR(pendulum(b.base_angle, w, p.l).first, 0.05, 1e-9) << b.base_angle;
    principal += b.principal;
  }
  EXPECT_EQ(principal, 1);
  EXPECT_GE(e.branches.size(), 2U);
  // The fold: the largest tip on the principal branch, against the closed form maximised over the
  // base angle (golden sections on the elliptic solution, in the fold's neighbourhood).
  double lo = -1.0, hi = -0.4;
  for (int i = 0; i < 100; ++i) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    (pendulum(a, w, p.l).first < pendulum(b, w, p.l).first ? lo : hi) = (pendulum(a, w, p.l).first < pendulum(b, w, p.l).first ? a : b);
  }
  EXPECT_NEAR(e.reachable_high, pendulum(0.5 * (lo + hi), w, p.l).first, 1e-9);
  // At the fold the tip's slope vanishes: a set point just beyond the principal range is held on
  // another branch (said so) or not at all.
  const NonlinearEquilibrium beyond = nonlinear_equilibrium(p, e.reachable_high + 0.05);
  if (beyond.ok()) {
    EXPECT_FALSE(beyond.principal);
    EXPECT_NE(beyond.message.find("beyond the principal branch"), std::string::npos);
  } else {
    EXPECT_EQ(beyond.status, Status::no_solution);
  }
}

// The base angle parametrises the family of equilibria through the principal branch's folds, where
// the tip turns back: equilibrium_at_base keeps the base angle it is given, its tip and torque are the
// pendulum's closed form from it, its shape satisfies the first integral
// (a / 2) q'(l)^2 = c (cos q(l) - cos q(0)), and it is principal exactly between the folds' base
// angles (within a scan cell of a fold too). options.near_base picks each branch through a set point.
TEST(Equilibrium, AtABaseAngleFollowsTheFamilyThroughTheFold) {
  const PlantCoefficients p{};  // the default segment: c = 3, its folds at base angles -+0.6 or so
  const double w = std::sqrt(p.c / p.a);
  double lo = -1.0, hi = -0.4;  // the fold's base angle: the tip's largest value on q(0) < 0
  for (int i = 0; i < 100; ++i) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    (pendulum(a, w, p.l).first < pendulum(b, w, p.l).first ? lo : hi) =
        (pendulum(a, w, p.l).first < pendulum(b, w, p.l).first ? a : b);
  }
  const double fold = 0.5 * (lo + hi);
  for (double base : {-0.3, fold + 0.02, fold + 0.004, fold - 0.004, fold - 0.02, -1.5, 1.0, 2.27}) {
    const NonlinearEquilibrium e = equilibrium_at_base(p, base);
    ASSERT_TRUE(e.ok()) << base << ": " << e.message;
    EXPECT_NEAR(e.base_angle, base, 1e-9);
    const auto [tip, slope] = pendulum(base, w, p.l);
    EXPECT_NEAR(e.tip_angle, tip, 1e-9) << base;
    EXPECT_NEAR(e.torque, slope / p.d, 1e-9) << base;
    EXPECT_NEAR(0.5 * p.a * std::pow(e.q_s.back(), 2), p.c * (std::cos(e.q.back()) - std::cos(e.q.front())),
                1e-9)
        << base;
    EXPECT_EQ(e.principal, std::abs(base) < std::abs(fold)) << base;
  }
  const NonlinearEquilibrium all = nonlinear_equilibrium(p, 0.05);
  ASSERT_TRUE(all.ok()) << all.message;
  for (const EquilibriumBranch& b : all.branches) {
    const NonlinearEquilibrium e = nonlinear_equilibrium(p, 0.05, {}, {.near_base = b.base_angle + 0.01});
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_NEAR(e.base_angle, b.base_angle, 1e-9);
    EXPECT_EQ(e.principal, b.principal);
    if (!e.principal)
      EXPECT_NE(e.message.find("the branch nearest the base angle"), std::string::npos) << e.message;
  }
  EXPECT_THROW((void)equilibrium_at_base(p, std::nan("")), FieldError);
}

// Without the foundation (c = 0) the weight alone bends the segment: a q'' = -G(s) sin(phi - q), G =
// w (l - s). To first order in w about the constant q0, q(l) = q0 - (w l^3 / 3a) sin(phi - q0) and
// tau = -(w l^2 / 2 a d) sin(phi - q0) (the weight w l at the arm l / 2 about the pin): the shooting's
// base angle and torque miss them by O(w^2), order 2 as w halves, for three directions of gravity.
TEST(Equilibrium, GravitysMomentAtSmallWeightIsTheClosedForm) {
  PlantCoefficients p{};
  p.c = 0.0;
  p.a = 2.0;
  for (double phi : {-0.5 * std::numbers::pi, 1.2, 2.5}) {  // none along the segment (q = 0.3 exactly)
    ConvergenceStudy tip("tip, gravity at " + std::to_string(phi)), torque("torque");
    for (double w : {0.2, 0.1, 0.05, 0.025}) {
      const NonlinearEquilibrium e = nonlinear_equilibrium(p, 0.3, {}, {}, SegmentWeight{w, phi});
      ASSERT_TRUE(e.ok()) << e.message;
      EXPECT_TRUE(e.principal);
      const double q0 = e.base_angle, sine = std::sin(phi - q0);
      tip.add(w, 0, std::abs(q0 - w * std::pow(p.l, 3) / (3.0 * p.a) * sine - 0.3));
      torque.add(w, 0, std::abs(e.torque + w * p.l * p.l / (2.0 * p.a * p.d) * sine));
    }
    for (const ConvergenceStudy* st : {&tip, &torque})
      for (double o : st->observed_orders()) EXPECT_NEAR(o, 2.0, 0.15) << st->table();
  }
}

// The rod's own statics (rod.hpp: a geometrically exact rod, its weight a dead load per length, its
// compression the tip's dead load P = c I_rho) under the equilibrium's holding torque, from the
// equilibrium's shape: the rod's tip is the set point to O(h^2) (order 2 in the elements), on the
// same branch, for the default segment hanging across gravity at two weights and two set points, and
// for a cone (radius ratio 1/2: EI, I_rho and the mass per length varying 16-fold, the compression
// 4-fold; the weight beyond s is then w * integral_s^l i).
TEST(Equilibrium, WithGravityIsTheRodsStaticsAtSecondOrder) {
  const PlantCoefficients p{};
  const Taper cone{.law = TaperLaw::cone, .radius_ratio = 0.5};
  for (const auto& [G, target, taper] : {std::tuple{0.1, 0.02, Taper{}}, std::tuple{0.1, 0.05, Taper{}},
                                         std::tuple{0.3, 0.02, Taper{}}, std::tuple{0.3, 0.05, Taper{}},
                                         std::tuple{0.3, 0.05, cone}}) {  // G = rho_A g l^3 / EI
    {
      ConvergenceStudy study("rod's tip against the equilibrium's, G = " + std::to_string(G));
      for (int N : {40, 80, 160}) {
        RodModel m;
        m.elements = N;
        m.stiffness = 1e6;  // shear and extension at 1e-6 of the bending's compliance: below the h^2 studied
        const RodParameters unweighted = rod_parameters(p, m);
        m.gravity = G * unweighted.EI / (unweighted.rho_A * std::pow(p.l, 3));
        const RodParameters rp = rod_parameters(p, m, taper);
        const SegmentWeight weight{rp.rho_A * rp.gravity / rp.I_rho, m.gravity_angle};
        const NonlinearEquilibrium e = nonlinear_equilibrium(p, target, taper, {}, weight);
        ASSERT_TRUE(e.ok() && e.principal) << e.message;
        const Rod rod(rp);
        RodState x = rod.from_angles([&e](double s) { return e.shape(s); });
        const RodStepResult r = rod.equilibrium(x, e.torque);
        ASSERT_TRUE(r.ok()) << r.message;
        EXPECT_NEAR(rod.base_angle(x), e.base_angle, 1e-3) << N;
        study.add(1.0 / N, N, std::abs(rod.tip_angle(x, e.torque) - target));
      }
      for (double o : study.observed_orders()) EXPECT_NEAR(o, 2.0, 0.1) << study.table();
    }
  }
}

TEST(Equilibrium, BadInputNamesTheField) {
  const PlantCoefficients p{};
  try {
    (void)nonlinear_equilibrium(p, std::nan(""));
    FAIL() << "accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "reference.tip_angle");
  }
  EquilibriumOptions o;
  o.scan = 2;
  EXPECT_THROW((void)nonlinear_equilibrium(p, 0.1, {}, o), FieldError);
  try {
    (void)nonlinear_equilibrium(p, 0.1, {}, {}, SegmentWeight{-1.0, 0.0});
    FAIL() << "a negative weight accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "rod.gravity");
  }
  // No foundation: q_r is the constant tip angle, and none is beyond the searched base angles.
  PlantCoefficients free = p;
  free.c = 0.0;
  const NonlinearEquilibrium flat = nonlinear_equilibrium(free, 0.5);
  ASSERT_TRUE(flat.ok()) << flat.message;
  EXPECT_NEAR(flat.base_angle, 0.5, 1e-14);
  const NonlinearEquilibrium far = nonlinear_equilibrium(free, 4.0);
  EXPECT_EQ(far.status, Status::no_solution);
  EXPECT_NE(far.message.find("reference.tip_angle = 4"), std::string::npos) << far.message;
}
