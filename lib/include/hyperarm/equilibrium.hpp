/// @file
/// hyperarm/equilibrium.hpp — the nonlinear equilibrium of a set point (MATH.md §14).
///
/// The design model's c q is the linearisation of a load moment c sin q. At rest with the tip at a
/// set point the segment solves
///
///   a (e q')' + c r sin q + G(s) sin(phi - q) = 0 on [0, l],   q'(0) = 0,   q(l) = tip_angle,
///   tau_r = e(l) q'(l) / d
///
/// (e, r the taper's stiffness and foundation profiles, 1 for a uniform segment; G(s) sin(phi - q)
/// gravity's moment, SegmentWeight, zero without it): a pendulum in s.
/// It is solved by shooting on the base angle q(0): the initial-value problem by the classical
/// fourth-order Runge–Kutta rule, its steps doubled until the tip's Richardson estimate is below the
/// tolerance; every base angle in [-max_base_angle, max_base_angle] whose tip is the set point is a
/// branch. The branch used is the principal one — reached from the straight segment by moving the
/// set point continuously (between the folds of q(l) as a function of q(0) nearest q(0) = 0) —
/// and, when the set point is beyond its folds, the branch of least holding torque, said so; with
/// options.near_base, the branch whose base angle is nearest that one (Newton's rule from it adds
/// the branch the scan may not resolve, as near a fold, where two branches lie within one cell).
///
/// Example (examples/headers/equilibrium.cpp, compiled and run by the tests):
/// @code
///   const hyperarm::PlantCoefficients p{};  // a = 1, c = 3: the default segment
///   const hyperarm::NonlinearEquilibrium e = hyperarm::nonlinear_equilibrium(p, 0.1);
///   if (!e.ok()) throw std::runtime_error(e.message);
///   double base = e.base_angle, torque = e.torque;  // q_r(0) and tau_r
///   double middle = e.shape(0.5);                  // q_r(l / 2)
/// @endcode
#pragma once

#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/members.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/status.hpp"
#include "hyperarm/taper.hpp"

namespace hyperarm {

/// How nonlinear_equilibrium searches and solves.
struct EquilibriumOptions {
  double max_base_angle = 3.14159;
  int scan = 256;
  double tolerance = 1e-11;
  int samples = 129;
  std::optional<double> near_base;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<EquilibriumOptions>& fields() {
    using S = EquilibriumOptions;
    static const FieldTable<S> table = {
        field("max_base_angle", &S::max_base_angle, Range::open(0.0, 10.0), "rad",
              "the branches are searched for base angles in [-max, max]"),
        field("scan", &S::scan, Range::count(8, 100000), "", "base angles scanned for branches and folds"),
        field("tolerance", &S::tolerance, Range::closed(1e-14, 1e-3), "rad",
              "the tip's error estimate the integration must reach"),
        field("samples", &S::samples, Range::count(3, 100000), "",
              "points of the tabulated shape, s = 0 .. l"),
        field("near_base", &S::near_base, Range::open(-10.0, 10.0), "rad",
              "the branch used is the one whose base angle is nearest this (absent = the principal branch; "
              "the configuration's controller.branch)")
            .library(),
    };
    return table;
  }
  static constexpr const char* type_name = "EquilibriumOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "equilibrium") const;
};

/// Gravity on the segment as the rod carries it (MATH.md §14): its weight per length over its rotary
/// inertia per length, rho_A g / I_rho at the reference section (1/(m s^2); the taper's i(s) scales
/// both, as a tapered rod's mass does), pointing at `angle` from the straight segment's axis. At
/// rest the weight beyond s, with the dead loads' force transmitted unchanged whatever the shape,
/// puts the moment G(s) sin(angle - q) on the section at s, G(s) = per_inertia * integral_s^l i.
struct SegmentWeight {
  double per_inertia = 0.0;                ///< rho_A g / I_rho (0: no gravity)
  double angle = -0.5 * std::numbers::pi;  ///< gravity's direction (-pi/2: down, the segment horizontal)
  /// G(s) over the reference rotary inertia (1/s^2), by 32-point Gauss–Legendre (exact for the
  /// taper laws' polynomial profiles of degree <= 63).
  [[nodiscard]] double beyond(double s, double l, const Taper& taper) const;
  /// Whether there is any.
  [[nodiscard]] bool active() const { return per_inertia != 0.0; }
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = SegmentWeight;
    return std::tuple{
        member("per_inertia", &R::per_inertia, "1/(m s^2)", "rho_A g / I_rho (0: no gravity)"),
        member("angle", &R::angle, "rad", "gravity's direction from the straight segment's axis")};
  }
};

/// One equilibrium through the set point: its base angle and holding torque.
struct EquilibriumBranch {
  double base_angle = 0.0;
  double torque = 0.0;
  double tip_slope = 0.0;
  bool principal = false;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = EquilibriumBranch;
    return std::tuple{member("base_angle", &R::base_angle, "rad", "q_r(0)"),
                      member("torque", &R::torque, "N m", "tau_r = e(l) q_r'(l) / d"),
                      member("tip_slope", &R::tip_slope, "",
                             "d q(l) / d q(0) along the shooting family (0 at a fold)"),
                      member("principal", &R::principal, "",
                             "reached from the straight segment by moving the set point continuously")};
  }
};

/// The equilibrium of a set point (nonlinear_equilibrium). Its outcome (status.hpp): success;
/// no_solution when no base angle in the searched range holds the tip there (the message says the
/// range of tips the principal branch reaches); inaccurate when the integration cannot reach the
/// tolerance.
struct NonlinearEquilibrium : Outcome {
  double tip_angle = 0.0;
  double base_angle = 0.0;
  double torque = 0.0;
  double error = 0.0;
  bool principal = false;
  double reachable_low = 0.0;
  double reachable_high = 0.0;
  int steps = 0;
  std::vector<EquilibriumBranch> branches;
  std::vector<double> s;
  std::vector<double> q;
  std::vector<double> q_s;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = NonlinearEquilibrium;
    return std::tuple{
        member("tip_angle", &R::tip_angle, "rad", "the set point q_r(l)"),
        member("base_angle", &R::base_angle, "rad", "q_r(0) on the branch used"),
        member("torque", &R::torque, "N m", "the holding torque tau_r"),
        member("error", &R::error, "rad", "the tip's Richardson error estimate (<= tolerance when ok())"),
        member("principal", &R::principal, "",
               "the branch used is the principal one (else: the least-torque branch beyond its folds, or "
               "the one nearest near_base)"),
        member("reachable_low", &R::reachable_low, "rad",
               "the lowest tip angle on the principal branch (its fold, or the searched range's end)"),
        member("reachable_high", &R::reachable_high, "rad", "the highest tip angle on the principal branch"),
        member("steps", &R::steps, "", "Runge–Kutta steps over [0, l]"),
        member("branches", &R::branches, "", "every equilibrium through the set point in the searched range"),
        member("s", &R::s, "m", "the tabulated shape's points"),
        member("q", &R::q, "rad", "q_r at s"),
        member("q_s", &R::q_s, "rad/m", "q_r' at s")};
  }
  /// q_r(s) by cubic Hermite interpolation of the tabulation (fourth order in its spacing).
  [[nodiscard]] double shape(double s) const;
};

/// The equilibrium of `plant` (with `taper`'s profiles and `weight`'s gravity) holding its tip at
/// `tip_angle`, as the file describes. Throws FieldError for invalid plant, taper or options (naming
/// the field), a non-finite tip angle ("reference.tip_angle") and a negative or non-finite weight
/// ("rod.gravity").
NonlinearEquilibrium nonlinear_equilibrium(const PlantCoefficients& plant, double tip_angle,
                                           const Taper& taper = {}, const EquilibriumOptions& options = {},
                                           const SegmentWeight& weight = {});

/// The equilibrium whose base angle is `base_angle`: the shooting's own parameter, which moves
/// along the family of equilibria through its folds, where the tip turns back. Its set point is
/// where the shot from it ends (to the tolerance), and it is that set point's equilibrium on the
/// branch nearest `base_angle` (options.near_base is set to it). Throws as nonlinear_equilibrium,
/// and FieldError "equilibrium.base_angle" for a base angle that is not finite or not in (-10, 10)
/// (the search's range, EquilibriumOptions::max_base_angle).
NonlinearEquilibrium equilibrium_at_base(const PlantCoefficients& plant, double base_angle,
                                         const Taper& taper = {}, EquilibriumOptions options = {},
                                         const SegmentWeight& weight = {});

}  // namespace hyperarm
