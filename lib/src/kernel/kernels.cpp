#include "hyperarm/kernels.hpp"

#include <cmath>
#include <stdexcept>

#include "hyperarm/quadrature.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm {

void ObserverTarget::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }
void ControllerSpec::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (branch && linearise != Linearisation::equilibrium)
    throw FieldError(field_name(prefix, "branch"), "chooses an equilibrium's branch: it needs " +
                                                       field_name(prefix, "linearise") + " = equilibrium");
}

TriangleKernel::TriangleKernel(KernelKind kind, double l, GoursatProblem problem, GoursatSolution solution)
    : kind_(kind), l_(l), problem_(std::move(problem)), solution_(std::move(solution)) {}

void TriangleKernel::to_canonical(double s, double z, double& x, double& y) const {
  switch (kind_) {
    case KernelKind::observer_k1:
      x = z;
      y = s;
      break;
    case KernelKind::observer_k0:
      x = l_ - z;
      y = l_ - s;
      break;
    case KernelKind::controller_kappa:
      x = s;
      y = z;
      break;
  }
}

bool TriangleKernel::contains(double s, double z) const {
  const double tol = 1e-12 * l_;
  if (s < -tol || z < -tol || s > l_ + tol || z > l_ + tol) return false;
  return kind_ == KernelKind::observer_k1 ? s <= z + tol : z <= s + tol;
}

namespace {
KernelDerivatives to_plant(KernelKind kind, const KernelValue& v) {
  switch (kind) {
    case KernelKind::observer_k1: return {v.K, v.Ky, v.Kx};
    case KernelKind::observer_k0: return {v.K, -v.Ky, -v.Kx};
    case KernelKind::controller_kappa: return {v.K, v.Kx, v.Ky};
  }
  return {};
}
}  // namespace

double TriangleKernel::operator()(double s, double z) const {
  double x, y;
  to_canonical(s, z, x, y);
  return solution_(x, y);
}

KernelDerivatives TriangleKernel::at(double s, double z) const {
  double x, y;
  to_canonical(s, z, x, y);
  return to_plant(kind_, solution_.evaluate(x, y));
}

KernelDerivatives TriangleKernel::exact(double s, double z) const {
  double x, y;
  to_canonical(s, z, x, y);
  return to_plant(kind_, closed_form(problem_, x, y));
}

namespace {

// k1 (mirrored = false) and k0 (mirrored = true) are the same problem in x, with mu read forward
// or backward: lambda(x) = -mu(x^), h(x) = C + (w/2) int_0^x mu(u^) du, x^ = x or l - x, and
// (C, w) = (C1, theta) or (C0, 1 - theta); int_0^x mu(l - u) du = int_{l-x}^l mu (kernels.hpp), each
// antiderivative the exact integral of mu's degree-64 Chebyshev interpolant (chebyshev_antiderivative).
// (c - cbar) / a, refused naming the fields when it is not finite (a tiny a).
double reaction_ratio(const PlantCoefficients& plant, double cbar, const std::string& cbar_name) {
  const double mu = (plant.c - cbar) / plant.a;
  if (!std::isfinite(mu)) {
    const std::string a = member_name<PlantCoefficients>("a"), c = member_name<PlantCoefficients>("c");
    throw std::invalid_argument("(" + c + " - " + cbar_name + ") / " + a + " = " + format_number(mu) +
                                " is not finite: " + a + " = " + format_number(plant.a) +
                                " is too small for " + c + " = " + format_number(plant.c) + " and " +
                                cbar_name + " = " + format_number(cbar));
  }
  return mu;
}

GoursatProblem observer_problem(const PlantCoefficients& plant, const ObserverTarget& t,
                                const ReactionProfile& c, bool mirrored) {
  plant.validate();
  t.validate();
  GoursatProblem p;
  p.L = plant.l;
  p.edge = EdgeCondition::neumann;
  const double C = mirrored ? t.C0 : t.C1, w = mirrored ? 1.0 - t.theta : t.theta;
  if (!c) {
    const double mu = reaction_ratio(plant, t.cbar, member_name<ObserverTarget>("cbar"));
    p.lambda = Field2::constant(-mu);
    p.h = Field1::affine(C, 0.5 * w * mu);
  } else {
    const double a = plant.a, cbar = t.cbar, l = plant.l;
    auto mu = [c, a, cbar, l, mirrored](double x) { return (c(mirrored ? l - x : x) - cbar) / a; };
    p.lambda = Field2::of_x([mu](double x) { return -mu(x); });
    const ChebyshevSeries F = chebyshev_antiderivative(mu, 0.0, l);  // int_0^x mu
    p.h = Field1::function([F, C, w](double x) { return C + 0.5 * w * F(x); });
  }
  return p;
}

}  // namespace

GoursatProblem observer_k1_problem(const PlantCoefficients& plant, const ObserverTarget& t,
                                   const ReactionProfile& c) {
  return observer_problem(plant, t, c, false);
}

GoursatProblem observer_k0_problem(const PlantCoefficients& plant, const ObserverTarget& t,
                                   const ReactionProfile& c) {
  return observer_problem(plant, t, c, true);
}

GoursatProblem controller_kappa_problem(const PlantCoefficients& plant, double cbar_c,
                                        const ReactionProfile& c) {
  plant.validate();
  require_finite("cbar_c", cbar_c);
  GoursatProblem p;
  p.L = plant.l;
  p.edge = EdgeCondition::neumann;
  if (!c) {
    const double lam = reaction_ratio(plant, cbar_c, "the controller target's cbar");
    p.lambda = Field2::constant(lam);
    p.h = Field1::affine(0.0, -0.5 * lam);
  } else {
    const double a = plant.a;
    auto lc = [c, a, cbar_c](double s) { return (c(s) - cbar_c) / a; };
    p.lambda = Field2::of_y(lc);
    const ChebyshevSeries F = chebyshev_antiderivative(lc, 0.0, plant.l);  // int_0^x lambda_c
    p.h = Field1::function([F](double x) { return -0.5 * F(x); });
  }
  return p;
}

ObserverKernels solve_observer_kernels(const PlantCoefficients& plant, const ObserverTarget& target,
                                       const GoursatOptions& options, const ReactionProfile& c) {
  ObserverKernels r;
  GoursatProblem p1 = observer_k1_problem(plant, target, c);
  GoursatProblem p0 = observer_k0_problem(plant, target, c);
  GoursatSolution s1 = solve_goursat(p1, options);
  GoursatSolution s0 = solve_goursat(p0, options);
  r.k1 = TriangleKernel(KernelKind::observer_k1, plant.l, std::move(p1), std::move(s1));
  r.k0 = TriangleKernel(KernelKind::observer_k0, plant.l, std::move(p0), std::move(s0));
  if (r.ok()) {
    const double l = plant.l;
    r.k00 = r.k1(0.0, 0.0) - r.k0(0.0, 0.0);
    r.k01 = r.k1(l, l) - r.k0(l, l);
  }
  return r;
}

TriangleKernel solve_controller_kernel(const PlantCoefficients& plant, double cbar_c,
                                       const GoursatOptions& options, const ReactionProfile& c) {
  GoursatProblem p = controller_kappa_problem(plant, cbar_c, c);
  GoursatSolution s = solve_goursat(p, options);
  return TriangleKernel(KernelKind::controller_kappa, plant.l, std::move(p), std::move(s));
}

BoundaryFunctional backstepping_functional(const TriangleKernel& kappa, const PlantCoefficients& plant,
                                           double damping) {
  BoundaryFunctional f;
  const double l = plant.l, d = plant.d;
  f.tip = kappa(l, l) / d;
  f.density = [kappa, l, d](double s) { return kappa.at(l, s).ks / d; };
  if (damping > 0.0) {
    f.rate_tip = -damping / d;
    f.rate_density = [kappa, l, d, damping](double s) { return damping * kappa(l, s) / d; };
  }
  return f;
}

namespace {
LeastSquaresReport k1_system(const PlantCoefficients& plant, const ObserverTarget& t, int grid, bool paper) {
  GoursatProblem p = observer_k1_problem(plant, t);
  KernelConditions cond;
  cond.edge_neumann = true;  // (4.20) k1_s(0, z) = 0
  cond.g_neumann = Field1{};
  if (paper) {
    cond.edge_dirichlet = true;  // (4.19) k1(0, z) = 0
    cond.g_dirichlet = Field1{};
    cond.diagonal_values = false;  // (4.17) fixes only d/ds k1(s,s)
    cond.h_derivative = Field1::constant(p.h.beta());
  } else {
    cond.diagonal_values = true;  // k1(s,s) = C1 + theta mu s / 2
    cond.h = p.h;
  }
  return solve_kernel_least_squares(p, cond, grid);
}
}  // namespace

LeastSquaresReport paper_k1_system_residual(const PlantCoefficients& plant, const ObserverTarget& t,
                                            int grid) {
  return k1_system(plant, t, grid, true);
}
LeastSquaresReport corrected_k1_system_residual(const PlantCoefficients& plant, const ObserverTarget& t,
                                                int grid) {
  return k1_system(plant, t, grid, false);
}

}  // namespace hyperarm
