// Observed orders of the nonlinear rod on a manufactured solution: smooth fields r(s, t), theta(s, t)
// through large angles, with shear and extension, whose residual in the rod's equations (rod.hpp)
// is applied as the load (RodInput::load, lumped at the nodes and elements), the tip's force and
// couple as the fields' n(l, t) and m(l, t). The discrete solution converges to the fields at second
// order in h and in dt.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <type_traits>

#include "hyperarm/rod.hpp"

namespace hyperarm {
namespace {

using V2 = Eigen::Vector2d;

// The fields (l = 1): theta_s(0, t) = 0 and r(0, t) = 0, the pinned base's conditions.
double theta(double s, double t) { return 0.4 + 0.6 * s * s * std::sin(1.3 * t + 0.2); }
V2 backbone(double s, double t) {
  return {s + 0.1 * s * s * std::sin(t), 0.2 * s + 0.15 * s * s * std::cos(0.8 * t)};
}

// Fourth-order central differences of a smooth function of one variable (first and second).
constexpr double kD = 1e-3;
template <class F>
auto d1(const F& f, double x) -> std::decay_t<decltype(f(x))> {  // evaluated, not an expression
  return (f(x - 2 * kD) - 8.0 * f(x - kD) + 8.0 * f(x + kD) - f(x + 2 * kD)) / (12.0 * kD);
}
template <class F>
auto d2(const F& f, double x) -> std::decay_t<decltype(f(x))> {
  return (-f(x - 2 * kD) + 16.0 * f(x - kD) - 30.0 * f(x) + 16.0 * f(x + kD) - f(x + 2 * kD)) / (12.0 * kD * kD);
}

RodParameters parameters(int elements) {
  RodParameters p;
  p.I_rho = 0.5;
  p.EA = 20.0;
  p.GA = 20.0;
  p.c_t = 0.1;
  p.b1 = 0.2;
  p.elements = elements;
  return p;
}

// n(s, t) = R(theta) (EA (nu_1 - 1), GA nu_2), nu = R(theta)^T r_s.
V2 force(const RodParameters& p, double s, double t) {
  const V2 rs = d1([t](double x) { return backbone(x, t); }, s);
  const double th = theta(s, t), c = std::cos(th), sn = std::sin(th);
  const double n1 = p.EA * (c * rs.x() + sn * rs.y() - 1.0), n2 = p.GA * (-sn * rs.x() + c * rs.y());
  return {c * n1 - sn * n2, sn * n1 + c * n2};
}

// The residuals of the fields in rho_A r_tt = n_s - c_t r_t + f and
// I_rho theta_tt = m_s + r_s x n - b1 theta_t + g: (f, g) at (s, t).
std::pair<V2, double> sources(const RodParameters& p, double s, double t) {
  const V2 r_tt = d2([s](double y) { return backbone(s, y); }, t), r_t = d1([s](double y) { return backbone(s, y); }, t);
  const V2 n_s = d1([&](double x) { return force(p, x, t); }, s);
  const V2 f = p.rho_A * r_tt - n_s + p.c_t * r_t;
  const double th_tt = d2([s](double y) { return theta(s, y); }, t), th_t = d1([s](double y) { return theta(s, y); }, t);
  const double m_s = p.EI * d2([t](double x) { return theta(x, t); }, s);
  const V2 rs = d1([t](double x) { return backbone(x, t); }, s), n = force(p, s, t);
  const double g = p.I_rho * th_tt - m_s - (rs.x() * n.y() - rs.y() * n.x()) + p.b1 * th_t;
  return {f, g};
}

// The input over the step from t: the lumped sources at t + dt / 2, the tip's force and couple.
RodInput input(const Rod& rod, double t) {
  const RodParameters& p = rod.parameters();
  const int N = rod.elements();
  const double h = rod.h();
  RodInput in(p.EI * d1([t](double x) { return theta(x, t); }, p.l));
  in.load = Eigen::VectorXd::Zero(rod.size());
  for (int i = 1; i <= N; ++i)
    in.load.segment<2>(Rod::x_index(i)) = (i == N ? 0.5 * h : h) * sources(p, i * h, t).first;
  in.load.segment<2>(Rod::x_index(N)) += force(p, p.l, t);
  for (int e = 0; e < N; ++e) in.load(Rod::angle_index(e)) = h * sources(p, (e + 0.5) * h, t).second;
  return in;
}

// The largest error in the angles and in the positions at t_end after steps of dt.
double error(int elements, double dt, double t_end) {
  const Rod rod(parameters(elements));
  const double h = rod.h();
  RodState x = rod.straight();
  for (int i = 0; i <= elements; ++i) {
    x.u.segment<2>(Rod::x_index(i)) = backbone(i * h, 0.0);
    x.v.segment<2>(Rod::x_index(i)) = d1([&](double y) { return backbone(i * h, y); }, 0.0);
  }
  for (int e = 0; e < elements; ++e) {
    x.u(Rod::angle_index(e)) = theta((e + 0.5) * h, 0.0);
    x.v(Rod::angle_index(e)) = d1([&](double y) { return theta((e + 0.5) * h, y); }, 0.0);
  }
  RodStepper stepper(rod);
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k < steps; ++k) {
    const RodStepResult r = stepper.step(x, dt, input(rod, x.t + 0.5 * dt));
    if (!r.ok()) return NAN;
  }
  double worst = 0.0;
  for (int i = 0; i <= elements; ++i)
    worst = std::max(worst, (x.u.segment<2>(Rod::x_index(i)) - backbone(i * h, x.t)).cwiseAbs().maxCoeff());
  for (int e = 0; e < elements; ++e)
    worst = std::max(worst, std::abs(x.u(Rod::angle_index(e)) - theta((e + 0.5) * h, x.t)));
  return worst;
}

TEST(RodManufactured, SecondOrderInSpaceAndTimeTogether) {
  // dt = h / 2: the error falls by 4 per halving (the angles reach 1 rad, the strains 20 %): 8.29e-3,
  // 2.08e-3, 5.20e-4, 1.30e-4 measured at N = 10 ... 80.
  std::vector<double> e;
  for (int N : {10, 20, 40, 80}) e.push_back(error(N, 0.5 / N, 1.0));
  for (std::size_t k = 0; k + 1 < e.size(); ++k) {
    ASSERT_TRUE(std::isfinite(e[k + 1]));
    EXPECT_NEAR(std::log2(e[k] / e[k + 1]), 2.0, 0.25) << "N = " << (10 << k) << ": " << e[k] << " -> " << e[k + 1];
  }
  EXPECT_LT(e.back(), 1e-3);
}

TEST(RodManufactured, SecondOrderInTime) {
  // A fine rod (its error in space far below) and the step halved: 8.92e-4, 2.12e-4, 4.96e-5 measured.
  std::vector<double> e;
  for (double dt : {0.1, 0.05, 0.025}) e.push_back(error(320, dt, 1.0));
  for (std::size_t k = 0; k + 1 < e.size(); ++k)
    EXPECT_NEAR(std::log2(e[k] / e[k + 1]), 2.0, 0.25) << e[k] << " -> " << e[k + 1];
}

TEST(RodManufactured, ALoadOfTheWrongSizeIsRefused) {
  const Rod rod(parameters(10));
  RodState x = rod.straight();
  RodInput in;
  in.load = Eigen::VectorXd::Zero(3);
  EXPECT_THROW((void)rod.step(x, 0.01, in), std::invalid_argument);
}

}  // namespace
}  // namespace hyperarm
