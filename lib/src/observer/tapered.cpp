// A tapered segment's observer and controller, designed in the travel-time coordinate (MATH.md §12).
#include "hyperarm/tapered.hpp"

#include <cmath>

#include "core/timer.hpp"

namespace hyperarm {

GoursatProblem tapered_kappa_problem(const LiouvilleMap& map, double cbar) {
  require_finite("controller.cbar", cbar);
  GoursatProblem p;
  p.L = map.L;
  p.edge = EdgeCondition::neumann;
  p.robin = map.alpha0;
  p.lambda = Field2::of_y([map, cbar](double z) { return map.reaction(z) - cbar; });
  const double a0 = map.alpha0;
  p.h = Field1::function(
      [map, cbar, a0](double x) { return a0 - 0.5 * (map.reaction_integral(x) - cbar * x); });
  return p;
}

double TaperedDesign::k10(double s) const {
  return observer.k10(map.sigma(s)) * map.gauge(0.0) / map.gauge(s);
}
double TaperedDesign::k11(double s) const {
  return observer.k11(map.sigma(s)) * map.gauge(map.l) / map.gauge(s);
}

namespace {
// The law of the file's description, from kappa in sigma.
BoundaryFunctional tapered_law(const LiouvilleMap& map, const TriangleKernel& kappa,
                               const PlantCoefficients& p, double damping) {
  BoundaryFunctional f;
  const double L = map.L, mL = map.gauge(map.l), scale = mL / (std::sqrt(p.a) * p.d);
  f.tip = scale * (kappa(L, L) - map.alphaL) * mL;
  f.density = [map, kappa, L, scale](double s) {
    return scale * kappa.at(L, map.sigma(s)).ks * map.gauge(s) * map.sigma_rate(s);
  };
  if (damping > 0.0) {
    const double cd = damping / map.sigma_rate(map.l);
    f.rate_tip = -scale * cd * mL;
    f.rate_density = [map, kappa, L, scale, cd](double s) {
      return scale * cd * kappa(L, map.sigma(s)) * map.gauge(s) * map.sigma_rate(s);
    };
  }
  return f;
}

TaperedDesign failed(TaperedDesign& d, Status s, std::string message, detail::Clock::time_point t0) {
  d.status = s;
  d.message = std::move(message);
  d.wall_time_s = detail::seconds_since(t0);
  return std::move(d);
}
}  // namespace

TaperedDesign design_tapered(const PlantCoefficients& plant, const Taper& taper, const ObserverTarget& target,
                             const ObserverDesignOptions& options,
                             const std::optional<ControllerSpec>& controller) {
  const auto t0 = detail::Clock::now();
  TaperedDesign d;
  d.map = liouville_map(plant, taper);
  if (!d.map.ok()) return failed(d, d.map.status, d.map.message, t0);
  const LiouvilleMap& m = d.map;
  const ReactionProfile reaction = [m](double sigma) { return m.reaction(sigma); };
  d.observer = design_observer(m.transformed, target, options, reaction);
  if (!d.observer.ok())
    return failed(d, d.observer.status, "observer design failed: " + d.observer.message, t0);
  const bool corrected = options.variant == ObserverVariant::corrected;
  // The Robin ends shift the boundary gains (the paper's variant keeps its printed, unshifted ones).
  d.k00 = m.sigma_rate(0.0) * (d.observer.k00 + (corrected ? m.alpha0 : 0.0));
  d.k01 = m.sigma_rate(m.l) * (d.observer.k01 + (corrected ? m.alphaL : 0.0));
  if (controller) {
    require_finite("controller.damping", controller->damping);
    GoursatProblem p = tapered_kappa_problem(m, controller->cbar);
    GoursatSolution s = solve_goursat(p, options.kernel);
    d.kappa = TriangleKernel(KernelKind::controller_kappa, m.L, std::move(p), std::move(s));
    if (!d.kappa.ok())
      return failed(d, Status::kernel_failed, "controller kernel failed: " + d.kappa.solution().message(),
                    t0);
    d.law = tapered_law(m, d.kappa, plant, controller->damping);
  }
  d.status = Status::success;
  d.wall_time_s = detail::seconds_since(t0);
  return d;
}

}  // namespace hyperarm
