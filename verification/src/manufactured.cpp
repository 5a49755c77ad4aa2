#include "hyperarm/manufactured.hpp"

#include "hyperarm/closed_loop.hpp"

#include <algorithm>
#include <cmath>

namespace hyperarm {
namespace {
constexpr double al = 0.3, be = -0.2, w1 = 0.7, w2 = 0.4, ph = 0.3;

struct Exact {
  KernelValue operator()(double x, double y) const {
    const double E = std::exp(al * x + be * y), C = std::cos(w1 * x + w2 * y + ph),
                 S = std::sin(w1 * x + w2 * y + ph);
    return {E * C + 0.5 * x * y * y, E * (al * C - w1 * S) + 0.5 * y * y, E * (be * C - w2 * S) + x * y};
  }
  // K_xx - K_yy
  static double wave(double x, double y) {
    const double E = std::exp(al * x + be * y), C = std::cos(w1 * x + w2 * y + ph),
                 S = std::sin(w1 * x + w2 * y + ph);
    const double kxx = E * ((al * al - w1 * w1) * C - 2 * al * w1 * S);
    const double kyy = E * ((be * be - w2 * w2) * C - 2 * be * w2 * S) + x;
    return kxx - kyy;
  }
};
}  // namespace

ManufacturedGoursat manufactured_goursat(EdgeCondition edge, double L, double lambda_scale, double robin) {
  ManufacturedGoursat m;
  const Exact ex;
  m.exact = ex;
  auto lam = [lambda_scale](double x, double y) {
    return lambda_scale * (1.0 + 0.5 * std::sin(x + 2.0 * y) - 2.0 * x);
  };
  m.problem.L = L;
  m.problem.edge = edge;
  m.problem.lambda = Field2::function(lam);
  m.problem.f =
      Field2::function([lam, ex](double x, double y) { return Exact::wave(x, y) - lam(x, y) * ex(x, y).K; });
  m.problem.h = Field1::function([ex](double x) { return ex(x, x).K; });
  m.problem.robin = edge == EdgeCondition::neumann ? robin : 0.0;
  if (edge == EdgeCondition::neumann)
    m.problem.g = Field1::function([ex, robin](double x) { return ex(x, 0.0).Ky - robin * ex(x, 0.0).K; });
  else
    m.problem.g = Field1::function([ex](double x) { return ex(x, 0.0).K; });
  return m;
}

double max_error(const GoursatSolution& sol, const std::function<KernelValue(double, double)>& exact,
                 double L, int n, double* derivative_error) {
  double e = 0.0, ed = 0.0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= i; ++j) {
      const double x = L * i / n, y = L * j / n;
      const KernelValue a = sol.evaluate(x, y), b = exact(x, y);
      e = std::max(e, std::abs(a.K - b.K));
      ed = std::max({ed, std::abs(a.Kx - b.Kx), std::abs(a.Ky - b.Ky)});
    }
  if (derivative_error) *derivative_error = ed;
  return e;
}

namespace {
constexpr double fal = 0.6, fbe = -0.4, fga = 0.35, fde = 0.5, fka = 0.7;
}
double ManufacturedFredholm::lower(double s, double z) const { return fal * std::exp(fbe * (s - z)); }
double ManufacturedFredholm::upper(double s, double z) const { return fga * std::exp(fde * (s + z)); }
double ManufacturedFredholm::solution(double s) const { return std::exp(fka * s); }
double ManufacturedFredholm::rhs(double s) const {
  const double Kl = fal * std::exp(fbe * s) * (std::exp((fka - fbe) * s) - 1.0) / (fka - fbe);
  const double Ku =
      fga * std::exp(fde * s) * (std::exp((fde + fka) * l) - std::exp((fde + fka) * s)) / (fde + fka);
  return solution(s) - Kl - Ku;
}

double ManufacturedPlant::q(double t, double s) const {
  return std::exp(-0.3 * t) * std::cos(2 * t) * (1 + 0.5 * std::cos(1.3 * s)) +
         std::sin(t) * s * s / (2 * plant.l);
}
double ManufacturedPlant::qt(double t, double s) const {
  const double e = std::exp(-0.3 * t);
  return e * (-0.3 * std::cos(2 * t) - 2 * std::sin(2 * t)) * (1 + 0.5 * std::cos(1.3 * s)) +
         std::cos(t) * s * s / (2 * plant.l);
}
double ManufacturedPlant::source(double t, double s) const {
  const double e = std::exp(-0.3 * t), C = 1 + 0.5 * std::cos(1.3 * s);
  const double qtt =
      e * ((0.09 - 4) * std::cos(2 * t) + 1.2 * std::sin(2 * t)) * C - std::sin(t) * s * s / (2 * plant.l);
  const double qss = e * std::cos(2 * t) * (-0.5 * 1.69 * std::cos(1.3 * s)) + std::sin(t) / plant.l;
  return qtt - plant.a * qss - plant.b * qt(t, s) - plant.c * q(t, s);
}
double ManufacturedPlant::torque(double t) const {
  const double qs = std::exp(-0.3 * t) * std::cos(2 * t) * (-0.65 * std::sin(1.3 * plant.l)) + std::sin(t);
  return qs / plant.d;
}

ManufacturedTaperedPlant::ManufacturedTaperedPlant() {
  taper.law = TaperLaw::polynomial;
  taper.stiffness = {1.0, 0.5, 0.2};
  taper.inertia = {1.0, -0.3};
  taper.foundation = {1.0, 1.0};
}
double ManufacturedTaperedPlant::qs(double t, double s) const {
  return std::exp(-0.3 * t) * std::cos(2 * t) * (-0.65 * std::sin(1.3 * s)) + std::sin(t) * s / base.plant.l;
}
double ManufacturedTaperedPlant::source(double t, double s) const {
  const PlantCoefficients& p = base.plant;
  const double l = p.l, x = s / l;
  const double e = taper.e(s, l), de = (0.5 + 0.4 * x) / l, i = taper.i(s, l), r = taper.r(s, l);
  const double ex = std::exp(-0.3 * t), C = 1 + 0.5 * std::cos(1.3 * s);
  const double qtt =
      ex * ((0.09 - 4) * std::cos(2 * t) + 1.2 * std::sin(2 * t)) * C - std::sin(t) * s * s / (2 * l);
  const double qss = ex * std::cos(2 * t) * (-0.5 * 1.69 * std::cos(1.3 * s)) + std::sin(t) / l;
  return qtt - p.a / i * (de * qs(t, s) + e * qss) - p.b * base.qt(t, s) - p.c * r / i * base.q(t, s);
}
double ManufacturedTaperedPlant::torque(double t) const {
  const PlantCoefficients& p = base.plant;
  return taper.e(p.l, p.l) * qs(t, p.l) / p.d;
}

double ManufacturedTaperedPlant::error(int N, double dt) const {
  const PlantCoefficients& p = base.plant;
  const PlantRun run = simulate_plant(
      p, N, 1.0, dt, [this](double s) { return base.q(0, s); }, [this](double s) { return base.qt(0, s); },
      [this](double t) { return torque(t); }, [this](double t, double s) { return source(t, s); }, false,
      Stepper::crank_nicolson, taper);
  double e = 0;
  for (int j = 0; j <= N; ++j) e = std::max(e, std::abs(run.q[j] - base.q(1.0, j * p.l / N)));
  return e;
}

Taper sampled_taper(int n, const std::function<double(double)>& e, const std::function<double(double)>& i) {
  Taper t;
  t.law = TaperLaw::table;
  for (int k = 0; k < n; ++k) {
    const double x = static_cast<double>(k) / (n - 1);
    t.positions.push_back(x);
    t.stiffness.push_back(e(x));
    t.inertia.push_back(i(x));
  }
  return t;
}

}  // namespace hyperarm
