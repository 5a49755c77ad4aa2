// The planar Cosserat rod (rod.hpp) against closed forms: the circular arc of a pure couple, the
// elastica of a tip load (its quadrature here and Bisshopp and Drucker's table), the clamped-free
// column's buckling load and post-buckled tip angle, the design model's modes in the limit of no
// translational inertia, the cables' shortened arc; the scheme's energy identities (with the
// couple's and the cables' work); the cables' allocation; the refusals.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "hyperarm/equilibrium.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/quadrature.hpp"
#include "hyperarm/rod.hpp"
#include "rod_testing.hpp"

using namespace hyperarm;
using namespace hyperarm::rod_testing;

namespace {

constexpr double pi = std::numbers::pi;

// The cantilever's elastica under a dead tip load P normal to its axis (EI theta'' = P cos theta,
// theta(0) = 0, theta'(l) = 0), l = EI = 1: with A = sin(phi_l) and u = sqrt(A - sin phi), the arc
// length and the deflection are integrals of smooth functions of u (Gauss-Legendre), and A solves
// l sqrt(2 P) = int_0^sqrt(A) 2 du / sqrt(1 - (A - u^2)^2) (bisection). Returns (tip angle, x, y).
Eigen::Vector3d elastica(double P) {
  const QuadratureRule g = gauss_legendre(60, 0.0, 1.0);
  const auto integral = [&](double A, bool deflection) {
    const double r = std::sqrt(A);
    double s = 0.0;
    for (std::size_t q = 0; q < g.size(); ++q) {
      const double u = r * g.nodes[q], w = A - u * u;
      s += r * g.weights[q] * 2.0 * (deflection ? w : 1.0) / std::sqrt(1.0 - w * w);
    }
    return s;
  };
  double lo = 0.0, hi = 1.0 - 1e-15;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (integral(mid, false) < std::sqrt(2.0 * P) ? lo : hi) = mid;
  }
  return {-std::asin(lo), std::sqrt(2.0 * lo / P), -integral(lo, true) / std::sqrt(2.0 * P)};
}

}  // namespace

TEST(Rod, PureCoupleBendsACircularArc) {
  const double tau = 2.0;  // theta(l) = tau l / EI = 2 rad
  std::vector<double> tip_error;
  for (int N : {10, 20, 40}) {
    const Rod rod(kirchhoff(N));
    RodState x = rod.straight();
    const RodStepResult r = rod.equilibrium(x, tau, 4);
    ASSERT_TRUE(r.ok()) << r.message;
    for (int e = 0; e < N; ++e) EXPECT_NEAR(x.u(Rod::angle_index(e)), tau * (e + 0.5) * rod.h(), 1e-12);
    EXPECT_NEAR(rod.tip_angle(x, tau), tau, 1e-12);
    const Eigen::Vector2d arc(std::sin(tau) / tau, (1.0 - std::cos(tau)) / tau);  // EI = l = 1
    tip_error.push_back((rod.node(x, N) - arc).norm());
  }
  for (int k = 0; k + 1 < 3; ++k) EXPECT_NEAR(std::log2(tip_error[k] / tip_error[k + 1]), 2.0, 0.05);
}

TEST(Rod, TipLoadMatchesTheElastica) {
  // Bisshopp and Drucker (1945): P l^2 / EI = 1, 2, 5 deflect the tip by 0.3017, 0.4935, 0.7138 l
  // and draw it in by 0.0564, 0.1606, 0.3876 l.
  const double table[3][3] = {{1.0, 0.3017, 0.0564}, {2.0, 0.4935, 0.1606}, {5.0, 0.7138, 0.3876}};
  for (const auto& row : table) {
    const Eigen::Vector3d exact = elastica(row[0]);
    EXPECT_NEAR(-exact(2), row[1], 1e-4);
    EXPECT_NEAR(1.0 - exact(1), row[2], 1e-4);
    std::vector<double> error;
    for (int N : {20, 40, 80}) {
      RodParameters p = kirchhoff(N);
      p.tip_force_y = -row[0];
      const Rod rod(p);
      RodState x = rod.straight();
      const RodStepResult r = rod.equilibrium(x, 0.0, 5);
      ASSERT_TRUE(r.ok()) << r.message;
      error.push_back((rod.node(x, N) - exact.tail<2>()).norm());
    }
    EXPECT_LT(error[2], 1e-4) << row[0];
    EXPECT_NEAR(std::log2(error[1] / error[2]), 2.0, 0.1) << row[0];
  }
}

TEST(Rod, StiffShearAndExtensionApproachTheKirchhoffRod) {
  // The elastica of P l^2 / EI = 2 on 80 elements with GA = EA = S: the tip's distance from the
  // Kirchhoff rod's (S = 1e9) falls as 1 / S, the first order of the strains P / S.
  const auto tip = [](double S) {
    RodParameters p = kirchhoff(80);
    p.EA = p.GA = S;
    p.tip_force_y = -2.0;
    const Rod rod(p);
    RodState x = rod.straight();
    EXPECT_TRUE(rod.equilibrium(x, 0.0, 5).ok());
    return Eigen::Vector2d(rod.node(x, 80));
  };
  const Eigen::Vector2d limit = tip(1e9);
  std::vector<double> gap;
  for (double S : {1e2, 1e3, 1e4}) gap.push_back((tip(S) - limit).norm());
  EXPECT_NEAR(std::log10(gap[0] / gap[1]), 1.0, 0.05);
  EXPECT_NEAR(std::log10(gap[1] / gap[2]), 1.0, 0.05);
}

TEST(Rod, ShearableCantileverMatchesTimoshenko) {
  // PyElastica's Timoshenko-beam case: 100 elements, l = 3 m, r = 0.25 m, rho = 5000 kg/m^3,
  // E = 1 MPa, G = 10 kPa (shear stiffness G A here), 15 N at the tip, normal to the axis. The
  // linear Timoshenko tip deflection F l^3 / (3 EI) + F l / (G A) (bending 0.044 m, shear 0.023 m)
  // holds to the rotation's second order (the deflection is 2 % of l).
  const double r = 0.25, A = pi * r * r, I = 0.25 * pi * std::pow(r, 4), F = 15.0, l = 3.0;
  RodParameters p;
  p.l = l;
  p.elements = 100;
  p.base = RodBase::clamped;
  p.rho_A = 5000.0 * A;
  p.I_rho = 5000.0 * I;
  p.EI = 1e6 * I;
  p.EA = 1e6 * A;
  p.GA = 1e4 * A;
  p.tip_force_y = -F;
  const Rod rod(p);
  RodState x = rod.straight();
  ASSERT_TRUE(rod.equilibrium(x, 0.0).ok());
  const double timoshenko = F * l * l * l / (3.0 * p.EI) + F * l / p.GA;
  EXPECT_NEAR(-rod.node(x, p.elements).y() / timoshenko, 1.0, 1e-2);
  // without shear the deflection would be a third smaller: the test sees the shear
  EXPECT_GT(-rod.node(x, p.elements).y(), 1.2 * F * l * l * l / (3.0 * p.EI));
}

TEST(Rod, ClampedFreeColumnBucklesAtEulersLoad) {
  // Below pi^2 EI / (4 l^2) the straight column is stable, above it is not; the discrete load
  // where the stiffness turns indefinite converges to it at second order. EA = GA = 1e6 keep the
  // differences' error in the stiffness (of order EA times their step squared) below the
  // discretisation's, and shear and shortening (P / GA, P / EA: 2.5e-6) below both.
  std::vector<double> error;
  for (int N : {10, 20, 40}) {
    const auto lowest = [&](double P) {
      RodParameters p = kirchhoff(N);
      p.EA = p.GA = 1e6;
      p.tip_force_x = -P;
      const Rod rod(p);
      RodState x = rod.straight();
      EXPECT_TRUE(rod.equilibrium(x, 0.0).ok());
      return lowest_stiffness(rod, x);
    };
    double lo = 2.0, hi = 3.0;  // pi^2 / 4 = 2.467
    ASSERT_GT(lowest(lo), 0.0);
    ASSERT_LT(lowest(hi), 0.0);
    for (int k = 0; k < 30; ++k) (lowest(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
    error.push_back(std::abs(0.5 * (lo + hi) - pi * pi / 4.0));
  }
  EXPECT_LT(error[2], 2e-3);
  EXPECT_NEAR(std::log2(error[1] / error[2]), 2.0, 0.1) << error[0] << " " << error[1] << " " << error[2];
}

TEST(Rod, PostBuckledColumnMatchesTheEllipticIntegral) {
  // l sqrt(P / EI) = K(k), k = sin(alpha / 2): the tip's rotation alpha of the buckled column.
  const double alpha = 1.0, k = std::sin(0.5 * alpha), P = std::pow(std::comp_ellint_1(k), 2);
  RodParameters p = kirchhoff(80);
  p.tip_force_x = -P;
  const Rod rod(p);
  // From the first buckling mode's shape, off the straight branch (unstable at this load).
  RodState x = rod.from_angles([&](double s) { return alpha * std::sin(0.5 * pi * s); });
  const RodStepResult r = rod.equilibrium(x, 0.0);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(rod.tip_angle(x, 0.0), alpha, 2e-3);
}

TEST(Rod, ModesApproachTheDesignModelsWithoutTranslationalInertia) {
  // With rho_A -> 0 the force is constant along the rod, and with a dead compressive tip load P
  // the angle obeys I_rho q_tt = EI q_ss + P q (pinned base, free tip): the design model's
  // q_tt = a q_ss + c q, a = EI / I_rho, c = P / I_rho, whose modes are cos(j pi s / l) with
  // omega_j^2 = a (j pi / l)^2 - c. The rod's first bending mode tends to it in the mass ratio
  // mu = rho_A l^2 / I_rho at first order.
  const double P = 0.5;
  RodParameters derived;
  derived.tip_force_x = -P;
  const PlantCoefficients model = design_coefficients(derived);  // a = EI / I_rho, c = P / I_rho
  const double a = model.a, c = model.c;
  const double omega1 = std::sqrt(a * pi * pi - c);
  std::vector<double> error;
  for (double mu : {4e-2, 2e-2, 1e-2}) {
    RodParameters p = kirchhoff(80, RodBase::pinned);
    p.EA = p.GA = 1e6;
    p.rho_A = mu;
    p.tip_force_x = -P;
    const Rod rod(p);
    RodState x = rod.straight();
    ASSERT_TRUE(rod.equilibrium(x, 0.0).ok());
    const Eigen::Index m = rod.size() - 2;
    const Eigen::VectorXd mass = rod.masses().tail(m);
    const Eigen::VectorXd w = mass.cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd S = w.asDiagonal() * tangent_stiffness(rod, x) * w.asDiagonal();
    const Eigen::VectorXd omega2 =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
    EXPECT_NEAR(omega2(0), -c, 0.05 * c);  // the rigid rotation about the pin, unstable under the load
    error.push_back(std::abs(std::sqrt(omega2(1)) - omega1) / omega1);
  }
  EXPECT_LT(error[2], 0.02);
  EXPECT_NEAR(std::log2(error[0] / error[1]), 1.0, 0.15);
  EXPECT_NEAR(std::log2(error[1] / error[2]), 1.0, 0.15);
}

TEST(Rod, EnergyIsConservedWithoutDampingOrInput) {
  RodParameters p;  // shear and extension soft enough to take part
  p.EA = p.GA = 200.0;
  p.I_rho = 0.1;
  p.gravity = 9.81;
  p.tip_force_x = -0.3;
  const Rod rod(p);
  RodState x = rod.from_angles([](double s) { return 0.8 * s * s; });
  const double E0 = rod.energy(x);
  double drift = 0.0;
  for (int k = 0; k < 400; ++k) {
    const RodStepResult r = rod.step(x, 5e-3, 0.0);
    ASSERT_TRUE(r.ok()) << r.message;
    drift = std::max(drift, std::abs(rod.energy(x) - E0));
  }
  EXPECT_LT(drift, 1e-9 * std::abs(E0) + 1e-12);
  EXPECT_GT(
      (rod.node(x, p.elements) - rod.node(rod.from_angles([](double s) { return 0.8 * s * s; }), p.elements))
          .norm(),
      0.1);  // it moved
}

TEST(Rod, EnergyBalanceClosesWithDampingAndTheCouple) {
  RodParameters p;
  p.EA = p.GA = 500.0;
  p.c_t = 0.4;
  p.b1 = 0.3;
  p.gravity = 2.0;
  const Rod rod(p);
  RodState x = rod.straight(0.2);
  const double dt = 1e-2;
  for (int k = 0; k < 200; ++k) {
    const double tau = std::sin(0.05 * k), E0 = rod.energy(x);
    const Eigen::VectorXd u0 = x.u;
    ASSERT_TRUE(rod.step(x, dt, tau).ok());
    const double lost = dissipated(p, rod, (x.u - u0) / dt, dt);
    const int tip = Rod::angle_index(p.elements - 1);
    const double work = tau * (x.u(tip) - u0(tip));
    EXPECT_NEAR(rod.energy(x) - E0, work - lost, 1e-10) << k;
  }
}

TEST(Rod, BadParametersNameTheField) {
  RodParameters p;
  p.EI = -1.0;
  try {
    const Rod rod(p);
    FAIL() << "accepted EI = -1";
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("rod.EI"), std::string::npos) << e.what();
  }
  p = RodParameters{};
  p.elements = 1;
  EXPECT_THROW(Rod{p}, FieldError);
  const Rod rod(RodParameters{});
  RodState x = rod.straight();
  EXPECT_THROW((void)rod.step(x, 0.0, 0.0), std::invalid_argument);
}

// A pinned rod under a dead compression P and a small couple tau: the moment about the pin,
// tau + P y(l) = 0, fixes the tip's height; the statics from the straight rod find it, with the
// angles near the straight rod's (not whole turns away: the residual is the same under a turn).
TEST(Rod, PinnedRodsStaticsBalanceTheMomentAboutThePin) {
  RodParameters p;  // the design model's default segment as a rod: pinned, P = 3
  p.elements = 40;
  p.tip_force_x = -3.0;
  const Rod rod(p);
  for (const double tau : {0.01, -0.02}) {
    RodState x = rod.straight();
    const RodStepResult r = rod.equilibrium(x, tau);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(rod.node(x, p.elements).y(), -tau / 3.0, 1e-5 * std::abs(tau / 3.0)) << tau;  // Newton's 1e-10
    for (int e = 0; e < p.elements; ++e) EXPECT_LT(std::abs(x.u(Rod::angle_index(e))), 0.05) << tau;
  }
}

// The pinned, compressed rod (P = 3, past its buckling: the straight rod is unstable) under the
// holding torque of a set point on the principal branch (shooting, equilibrium.hpp), its statics
// solved from the straight rod: the rod reaches that set point to O(h^2), not the flipped rod
// (tip near -pi) an unstrained first guess led Newton's iteration to.
TEST(Rod, StaticsFromTheStraightRodReachThePrincipalBranch) {
  const PlantCoefficients design{};
  for (const double target : {0.01, 0.05, -0.07}) {
    const NonlinearEquilibrium e = nonlinear_equilibrium(design, target);
    ASSERT_TRUE(e.ok() && e.principal) << e.message;
    for (int N : {40, 80}) {
      RodModel m;
      m.elements = N;
      m.stiffness = 1e6;
      const Rod rod(rod_parameters(design, m));
      RodState x = rod.straight();
      const RodStepResult r = rod.equilibrium(x, e.torque);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_NEAR(rod.tip_angle(x, e.torque), target, 4e-3 * std::abs(target) * (40.0 / N) * (40.0 / N))
          << target << ", " << N;
      EXPECT_NEAR(rod.base_angle(x), e.base_angle, 0.01 * std::abs(e.base_angle)) << target << ", " << N;
    }
  }
}

TEST(Rod, NewtonFailureIsAStatusAndLeavesTheState) {
  const Rod rod(RodParameters{});
  RodState x = rod.straight();
  const RodState before = x;
  const RodStepResult r = rod.step(x, 10.0, 1e4, {.tolerance = 1e-14, .max_iterations = 1});
  EXPECT_EQ(r.status, Status::failed);
  EXPECT_NE(r.message.find("t = 0"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("residual"), std::string::npos) << r.message;
  EXPECT_EQ(x.u, before.u);
  EXPECT_EQ(x.t, before.t);
}

TEST(Rod, CablesBendAClampedRodIntoAShortenedArc) {
  // Cut the rod with its cables at s: the part beyond carries no load but theirs, so the backbone
  // is compressed by a + b along its own director and bent by the constant moment r_c (a - b).
  // With nu_1 = 1 - (a + b) / EA and no shear, theta_e = r_c (a - b) (e + 1/2) h / EI exactly and the
  // backbone is the shortened chord polygon, second order to the arc of length l (1 - (a + b) / EA).
  const double a = 30.0, b = 10.0;
  std::vector<double> error;
  for (int N : {10, 20, 40}) {
    RodParameters p = kirchhoff(N);
    p.EA = 1e3;  // a visible shortening: 4 %
    p.cable_offset = 0.02;
    const Rod rod(p);
    RodState x = rod.straight();
    ASSERT_TRUE(rod.equilibrium(x, RodInput(0.0, a, b), 4).ok());
    const double kappa = p.cable_offset * (a - b) / p.EI, stretch = 1.0 - (a + b) / p.EA;
    Eigen::Vector2d polygon = Eigen::Vector2d::Zero();
    for (int e = 0; e < N; ++e) {
      const double theta = kappa * (e + 0.5) * rod.h();
      EXPECT_NEAR(x.u(Rod::angle_index(e)), theta, 1e-12);
      polygon += rod.h() * stretch * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    }
    EXPECT_LT((rod.node(x, N) - polygon).norm(), 1e-12);
    EXPECT_NEAR(rod.tip_angle(x, RodInput(0.0, a, b)), kappa, 1e-12);
    const Eigen::Vector2d arc = stretch * Eigen::Vector2d(std::sin(kappa), 1.0 - std::cos(kappa)) / kappa;
    error.push_back((rod.node(x, N) - arc).norm());
    const Eigen::Vector2d L = rod.cable_lengths(x);  // a shortened by r_c kappa l, b lengthened
    EXPECT_NEAR(L(0), stretch - p.cable_offset * x.u(Rod::angle_index(N - 1)), 1e-12);
    EXPECT_NEAR(L(1) - L(0), 2.0 * p.cable_offset * x.u(Rod::angle_index(N - 1)), 1e-12);
  }
  EXPECT_NEAR(std::log2(error[1] / error[2]), 2.0, 0.05);
}

TEST(Rod, EnergyBalanceClosesWithTheCablesWork) {
  RodParameters p;
  p.EA = p.GA = 500.0;
  p.c_t = 0.2;
  p.b1 = 0.1;
  p.base = RodBase::clamped;
  p.cable_offset = 0.05;
  const Rod rod(p);
  RodStepper stepper(rod);
  RodState x = rod.straight();
  const double dt = 1e-2;
  for (int k = 0; k < 150; ++k) {
    const RodInput in(0.0, 20.0 + 10.0 * std::sin(0.1 * k), 5.0);
    const double E0 = rod.energy(x);
    const Eigen::VectorXd u0 = x.u;
    const Eigen::Vector2d L0 = rod.cable_lengths(x);
    ASSERT_TRUE(stepper.step(x, dt, in).ok());
    const double lost = dissipated(p, rod, (x.u - u0) / dt, dt);
    const Eigen::Vector2d dL = rod.cable_lengths(x) - L0;
    EXPECT_NEAR(rod.energy(x) - E0, -in.cable_a * dL(0) - in.cable_b * dL(1) - lost, 1e-10) << k;
  }
  EXPECT_GT(rod.tip_angle(x, RodInput(0.0, 20.0, 5.0)), 0.1);  // cable a pulled it over
}

TEST(Rod, CableAllocationSaysWhenACableIsSlackOrSaturated) {
  RodParameters p;
  p.cable_offset = 0.01;
  p.cable_pretension = 5.0;
  p.cable_max_tension = 20.0;
  const CableTensions small = allocate_cables(p, 0.05);  // 5 +- 2.5
  EXPECT_DOUBLE_EQ(small.a, 7.5);
  EXPECT_DOUBLE_EQ(small.b, 2.5);
  EXPECT_DOUBLE_EQ(small.couple, 0.05);
  EXPECT_FALSE(small.slack || small.saturated);
  const CableTensions slack = allocate_cables(p, -0.2);  // b = 15, a = -5 -> 0
  EXPECT_DOUBLE_EQ(slack.a, 0.0);
  EXPECT_DOUBLE_EQ(slack.b, 15.0);
  EXPECT_DOUBLE_EQ(slack.couple, -0.15);
  EXPECT_TRUE(slack.slack);
  EXPECT_FALSE(slack.saturated);
  const CableTensions both = allocate_cables(p, 0.4);  // a = 25 -> 20, b = -15 -> 0
  EXPECT_DOUBLE_EQ(both.a, 20.0);
  EXPECT_DOUBLE_EQ(both.b, 0.0);
  EXPECT_DOUBLE_EQ(both.couple, 0.2);
  EXPECT_TRUE(both.slack && both.saturated);
  p.cable_max_tension = 4.0;
  try {
    (void)allocate_cables(p, 0.0);
    FAIL() << "accepted a maximum below the pretension";
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("rod.cable_max_tension"), std::string::npos) << e.what();
  }
  const Rod rod(RodParameters{});
  RodState x = rod.straight();
  EXPECT_THROW((void)rod.step(x, 1e-2, RodInput(0.0, -1.0, 0.0)), std::invalid_argument);  // cables only pull
}

TEST(Rod, IdentifiedCoefficientsApproachTheDerivedOnes) {
  // The default segment's design model (a = 1, b = -0.5, c = 3, d = 1) as a rod: EI = I_rho = 1,
  // b1 = 0.5, a dead compressive tip load of 3, pinned. Fitted to its small motion, a, b, c tend to
  // design_coefficients' as the mass ratio goes to 0, at first order; d (the tip's slope over the
  // couple) at second order in h.
  RodParameters p;
  p.b1 = 0.5;
  p.tip_force_x = -3.0;
  p.EA = p.GA = 1e6;
  const PlantCoefficients model = design_coefficients(p);
  EXPECT_DOUBLE_EQ(model.a, 1.0);
  EXPECT_DOUBLE_EQ(model.b, -0.5);
  EXPECT_DOUBLE_EQ(model.c, 3.0);
  EXPECT_DOUBLE_EQ(model.d, 1.0);
  std::vector<double> a_error, c_error, d_error;
  for (double mu : {0.1, 0.03, 0.01}) {
    p.rho_A = mu;
    const IdentifiedCoefficients id = identify_coefficients(p);
    ASSERT_TRUE(id.ok()) << id.message;
    a_error.push_back(std::abs(id.plant.a - model.a));
    c_error.push_back(std::abs(id.plant.c - model.c) / model.c);
    EXPECT_NEAR(id.plant.b, model.b, 0.01);
  }
  for (int k = 0; k < 2; ++k) {
    const double order = std::log(0.1 / 0.03) * (k == 0) + std::log(3.0) * (k == 1);
    EXPECT_NEAR(std::log(a_error[k] / a_error[k + 1]) / order, 1.0, 0.15) << k;
    EXPECT_NEAR(std::log(c_error[k] / c_error[k + 1]) / order, 1.0, 0.15) << k;
  }
  p.rho_A = 1e-6;
  for (int N : {20, 40, 80}) {
    p.elements = N;
    const IdentifiedCoefficients id = identify_coefficients(p);
    ASSERT_TRUE(id.ok()) << id.message;
    EXPECT_NEAR(id.plant.a, model.a, 1e-4);
    EXPECT_NEAR(id.plant.c, model.c, 1e-4 * model.c);
    d_error.push_back(std::abs(id.plant.d - model.d));
  }
  EXPECT_NEAR(std::log2(d_error[0] / d_error[1]), 2.0, 0.2);
  EXPECT_NEAR(std::log2(d_error[1] / d_error[2]), 2.0, 0.2);
}

namespace {

// The default design scaled down to small angles (set point and initial shape times `scale`).
SegmentSpec small_default(double scale) {
  SegmentSpec spec = default_scenario();
  spec.reference.tip_angle *= scale;
  const auto shape = spec.initial_shape;
  spec.initial_shape = [shape, scale](double s) { return scale * shape(s); };
  return spec;
}

// The default segment's design model as a rod (design_coefficients: a = 1, b = -0.5, c = 3, d = 1).
RodParameters default_rod(int elements) {
  RodParameters p;
  p.b1 = 0.5;
  p.tip_force_x = -3.0;
  p.rho_A = 1e-6;
  p.EA = p.GA = 1e6;
  p.elements = elements;
  return p;
}

}  // namespace

TEST(Rod, ExportedControllerOnTheRodFollowsTheLinearPlantAtSmallAngles) {
  // At 1/100 of the default set point the rod is the design model but for its discretisation: the
  // exported controller's tip on it against run_controller's on the finite-difference plant.
  const SegmentSpec spec = small_default(0.01);
  const ClosedLoop loop(spec);
  const DiscreteController c = export_controller(loop, {});
  ASSERT_TRUE(c.ok()) << c.message;
  SegmentSpec fine = spec;
  fine.N = 256;
  const ControllerRun linear = run_controller(loop, c, ClosedLoop(fine), 30.0);
  ASSERT_TRUE(linear.ok()) << linear.message;
  double peak = 0.0;
  for (double v : linear.tip) peak = std::max(peak, std::abs(v));
  std::vector<double> gap;
  for (int N : {20, 80}) {
    const Rod rod(default_rod(N));
    const RodControllerRun r = run_controller_on_rod(c, rod, rod.from_angles(spec.initial_shape), 30.0);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.tip.size(), linear.tip.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < r.tip.size(); ++k)
      worst = std::max(worst, std::abs(r.tip[k] - linear.tip[k]));
    gap.push_back(worst / peak);
    EXPECT_NEAR(r.tip.back(), c.u_ref(1), 0.02 * std::abs(c.u_ref(1)));  // 1.1 % at 20, 0.5 % at 80
  }
  // The largest difference over the transient, relative to its peak, falls with the elements (0.12
  // at 20, 0.055 at 80 measured): the transient is not smooth and both discretisations converge to
  // it slowly (the finite-difference plant itself moves by 2.2 % of the peak from N = 256 to 512;
  // MATH.md §13), and the set point is held to 2 %.
  EXPECT_LT(gap[1], 0.1);
  EXPECT_LT(gap[1], 0.6 * gap[0]);
}

TEST(Rod, ARunThatLosesTheRodSaysWhen) {
  const SegmentSpec spec = small_default(1.0);
  const ClosedLoop loop(spec);
  const DiscreteController c = export_controller(loop, {});
  const Rod rod(default_rod(20));
  const RodControllerRun r = run_controller_on_rod(c, rod, rod.from_angles(spec.initial_shape), 5.0, 1, 0.5);
  EXPECT_EQ(r.status, Status::diverged);
  EXPECT_NE(r.message.find("passed 0.5 rad at t = "), std::string::npos) << r.message;
  EXPECT_GT(r.largest_angle, 0.5);
  EXPECT_EQ(r.t.size(), r.tip.size());
  EXPECT_THROW((void)run_controller_on_rod(c, rod, RodState{}, 1.0), std::invalid_argument);
}
