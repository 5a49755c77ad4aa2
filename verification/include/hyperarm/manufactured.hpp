/// @file
/// hyperarm/manufactured.hpp — manufactured solutions for verifying the solvers.
///
/// A smooth, non-symmetric exact kernel with variable lambda and the forcing that makes it a
/// solution; used by the tests, the convergence studies in verification/ and the benchmarks.
///
/// Example (examples/headers/manufactured.cpp, compiled and run by the tests):
/// @code
///   auto m = hyperarm::manufactured_goursat(hyperarm::EdgeCondition::neumann, 1.3);
///   hyperarm::GoursatOptions opts{.method = hyperarm::GoursatMethod::marching, .grid = 64};
///   auto sol = hyperarm::solve_goursat(m.problem, opts);
///   double err = std::abs(sol(0.4, 0.1) - m.exact(0.4, 0.1).K);
/// @endcode
#pragma once

#include <functional>

#include "hyperarm/goursat.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/taper.hpp"

namespace hyperarm {

/// A Goursat problem whose exact solution is known, and that solution.
struct ManufacturedGoursat {
  GoursatProblem problem;                            ///< lambda, f, h, g set from the exact solution
  std::function<KernelValue(double, double)> exact;  ///< K, K_x, K_y
};

/// K*(x,y) = exp(0.3x - 0.2y) cos(0.7x + 0.4y + 0.3) + 0.5 x y^2,
/// lambda(x,y) = 1 + 0.5 sin(x + 2y) - 2x (scaled by lambda_scale), f = K*_xx - K*_yy - lambda K*.
/// `robin` (Neumann edge only): the Robin edge K_y(x,0) = g(x) + robin K(x,0), g from K*.
ManufacturedGoursat manufactured_goursat(EdgeCondition edge, double L = 1.3, double lambda_scale = 1.0,
                                         double robin = 0.0);

/// Max |K - K*| (and of the first derivatives, when derivative_error != nullptr) over a
/// (n + 1)(n + 2)/2-point lattice of T.
double max_error(const GoursatSolution& sol, const std::function<KernelValue(double, double)>& exact,
                 double L, int n = 40, double* derivative_error = nullptr);

/// Manufactured Fredholm problem with a jump across the diagonal, in closed form:
/// K = 0.6 e^{-0.4 (s - z)} below (z < s), 0.35 e^{0.5 (s + z)} above, on [0, 1.3];
/// g*(s) = e^{0.7 s} and f = g* - K g* (both integrals exact).
struct ManufacturedFredholm {
  double l = 1.3;                                      ///< the interval's length
  [[nodiscard]] double lower(double s, double z) const;  ///< K(s, z) for z < s
  [[nodiscard]] double upper(double s, double z) const;  ///< K(s, z) for z > s
  [[nodiscard]] double solution(double s) const;         ///< g*(s)
  [[nodiscard]] double rhs(double s) const;              ///< f(s)
};

/// Manufactured plant solution for the time integrators, compatible with q_s(t,0) = 0:
/// q*(t,s) = e^{-0.3t} cos(2t) (1 + 0.5 cos(1.3 s)) + sin(t) s^2 / (2l), with the source
/// S = q*_tt - a q*_ss - b q*_t - c q* and the torque tau(t) = q*_s(t,l) / d.
struct ManufacturedPlant {
  PlantCoefficients plant{.a = 1.3, .b = -0.4, .c = 0.7, .d = 0.8, .l = 1.2};  ///< the plant
  [[nodiscard]] double q(double t, double s) const;       ///< q*(t, s)
  [[nodiscard]] double qt(double t, double s) const;      ///< q*_t(t, s)
  [[nodiscard]] double source(double t, double s) const;  ///< S(t, s)
  [[nodiscard]] double torque(double t) const;            ///< tau(t)
};

/// The same q* on a tapered segment (MATH.md §12): the polynomial profiles e = 1 + 0.5 x + 0.2 x^2,
/// i = 1 - 0.3 x, r = 1 + x (x = s / l), the source S = q*_tt - (a/i)(e q*_s)_s - b q*_t - c (r/i) q*
/// and the torque tau(t) = e(l) q*_s(t,l) / d.
struct ManufacturedTaperedPlant {
  ManufacturedTaperedPlant();                             ///< the profiles above on ManufacturedPlant's plant
  ManufacturedPlant base;                                 ///< q*, q*_t and the plant
  Taper taper;                                            ///< the profiles
  [[nodiscard]] double qs(double t, double s) const;      ///< q*_s(t, s)
  [[nodiscard]] double source(double t, double s) const;  ///< S(t, s)
  [[nodiscard]] double torque(double t) const;            ///< tau(t)
  /// Max over the nodes of |q - q*| at t = 1 of simulate_plant (Crank-Nicolson) on N intervals, step dt.
  [[nodiscard]] double error(int N, double dt) const;
};

/// A table of samples (TaperLaw::table) of the stiffness e(x) and the inertia i(x) at n >= 2
/// equispaced positions x = s / l.
Taper sampled_taper(int n, const std::function<double(double)>& e, const std::function<double(double)>& i);

}  // namespace hyperarm
