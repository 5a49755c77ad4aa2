/// @file
/// hyperarm/tapered.hpp — the observer and the controller of a tapered segment (MATH.md §12).
///
/// Designed in the travel-time coordinate sigma of the segment's LiouvilleMap (taper.hpp), where it
/// is a uniform segment (a = 1, length L) with the reaction c~(sigma) and Robin ends: the observer by
/// design_observer() with that reaction (the Robin ends shift its boundary gains), the controller
/// kernel by the Goursat problem with the Robin edge kappa_sigma(sigma, 0) = alpha_0 kappa(sigma, 0).
/// Mapped back to s, for the observer and the law that run on the arm:
///
///   k00 = sigma'(0) (k00~ + alpha_0),       k01 = sigma'(l) (k01~ + alpha_L)
///   k10(s) = k10~(sigma(s)) m(0) / m(s),   k11(s) = k11~(sigma(s)) m(l) / m(s)
///   tau = (m(l) / (sqrt(a) d)) [ (kappa(L,L) - alpha_L) m(l) q(l) + int kappa_sigma(L, sigma(s)) m sigma' q ds
///                               - c_d~ (m(l) q_t(l) - int kappa(L, sigma(s)) m sigma' q_t ds) ],  c_d~ = c_d / sigma'(l)
///
/// so that the observer q^_tt = (a/i)(e q^_s)_s + b q^_t + c (r/i) q^ + k10 (y0 - q^(0)) + k11 (yl - q^(l)),
/// q^_s(0) = k00 (y0 - q^(0)), q^_s(l) = k01 (yl - q^(l)) + c_o (y_l' - q^_t(l)) + d tau / e(l), has the
/// error target's spectrum, and the law the controller target's.
///
/// Example (examples/headers/tapered.cpp, compiled and run by the tests):
/// @code
///   hyperarm::Taper cone{.law = hyperarm::TaperLaw::cone, .radius_ratio = 0.5};
///   hyperarm::TaperedDesign d = hyperarm::design_tapered(hyperarm::PlantCoefficients{}, cone, {.cbar = -2});
///   if (!d.ok()) throw std::runtime_error(d.message);
///   double g = d.k10(0.4);  // the gain on the arm, at s = 0.4
/// @endcode
#pragma once

#include <optional>
#include <string>

#include "hyperarm/kernels.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/taper.hpp"

namespace hyperarm {

/// A tapered segment's design: the map, the designs in sigma, and what runs on the arm, in s.
/// Its outcome (status.hpp): success, or the map's, the observer's or the kernel's failure; its time is the map's, the kernels', the gains' and their check's.
struct TaperedDesign : Outcome {
  LiouvilleMap map;
  ObserverDesign observer;
  TriangleKernel kappa;
  double k00 = 0.0;
  double k01 = 0.0;
  [[nodiscard]] double k10(double s) const;  ///< the gain density on y0 - q^(0), at s
  [[nodiscard]] double k11(double s) const;  ///< the gain density on yl - q^(l), at s
  BoundaryFunctional law;  ///< the backstepping law in s (empty without a controller target)
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = TaperedDesign;
    return std::tuple{
      member("map", &R::map, "", "the change of variables"),
      member("observer", &R::observer, "", "the observer designed in sigma (plant = map.transformed)"),
      member("kappa", &R::kappa, "", "the controller kernel in sigma (empty without a controller target)"),
      member("k00", &R::k00, "", "the boundary gain at s = 0, on the arm"),
      member("k01", &R::k01, "", "the boundary gain at s = l, on the arm")};
  }
};

/// Designs the observer for `target` (and, when given, the controller kernel for the target
/// `controller`'s cbar and damping; its law type is the closed loop's) of the segment `plant`
/// with `taper`. The observer's kernels use options.kernel (closed forms never
/// apply); a failure is the status, with the message.
TaperedDesign design_tapered(const PlantCoefficients& plant, const Taper& taper, const ObserverTarget& target,
                             const ObserverDesignOptions& options = {},
                             const std::optional<ControllerSpec>& controller = std::nullopt);

/// The controller kernel of a tapered segment in sigma: kappa_ss - kappa_zz = (c~(z) - cbar) kappa,
/// kappa(s, s) = alpha_0 - (1/2) int_0^s (c~ - cbar), kappa_z(s, 0) = alpha_0 kappa(s, 0).
GoursatProblem tapered_kappa_problem(const LiouvilleMap& map, double cbar);

}  // namespace hyperarm
