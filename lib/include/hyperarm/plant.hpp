/// @file
/// hyperarm/plant.hpp — one continuum arm segment: coefficients, validation, steady states.
///
///   I_rho q_tt + b1 q_t - EI q_ss + c1 q = 0,  q_s(t,0) = 0,  EI q_s(t,l) = tau      (MATH.md §1)
///   q_tt = a q_ss + b q_t + c q,  a = EI/I_rho, b = -b1/I_rho, c = -c1/I_rho, d = 1/EI
///
/// Example (examples/headers/plant.cpp, compiled and run by the tests):
/// @code
///   auto p =
///       hyperarm::PlantCoefficients::from_physical({.EI = 2.0, .I_rho = 0.5, .b1 = 0.2, .c1 = -1.0, .l = 1.0});
///   auto ref = hyperarm::reachable_reference(p, /*tip angle*/ 0.3);  // MATH.md §6
/// @endcode
///
/// Invalid values throw std::invalid_argument naming the field ("plant.a must be > 0, got -1").
#pragma once

#include <string>

#include "hyperarm/fields.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// Physical parameters of a segment (SI units or any consistent set).
struct PhysicalParameters {
  double EI = 1.0;
  double I_rho = 1.0;
  double b1 = 0.0;
  double c1 = 0.0;
  double l = 1.0;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<PhysicalParameters>& fields() {
    using S = PhysicalParameters;
    static const FieldTable<S> table = {
        field("EI", &S::EI, Range::positive(), "N m^2", "bending stiffness"),
        field("I_rho", &S::I_rho, Range::positive(), "kg m", "rotational inertia density"),
        field("b1", &S::b1, Range::nonnegative(), "N m s", "distributed damping"),
        field("c1", &S::c1, Range::finite(), "N m", "elastic foundation term"),
        field("l", &S::l, Range::positive(), "m", "segment length"),
    };
    return table;
  }
  static constexpr const char* type_name = "PhysicalParameters";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "plant") const;
};

/// Coefficients of the normalised plant q_tt = a q_ss + b q_t + c q, q_s(l) = d tau.
/// The defaults are the default segment's (an unstable, damped segment: MATH.md's running example),
/// the same for the library, the command line and Python.
struct PlantCoefficients {
  double a = 1.0;
  double b = -0.5;
  double c = 3.0;
  double d = 1.0;
  double l = 1.0;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<PlantCoefficients>& fields() {
    using S = PlantCoefficients;
    static const FieldTable<S> table = {
        field("a", &S::a, Range::positive(), "m^2/s^2", "wave speed squared EI/I_rho"),
        field("b", &S::b, Range::finite(), "1/s", "damping -b1/I_rho (< 0 dissipative)"),
        field("c", &S::c, Range::finite(), "1/s^2", "reaction -c1/I_rho (> 0 unstable)"),
        field("d", &S::d, Range::positive(), "1/(N m^2)", "input gain 1/EI"),
        field("l", &S::l, Range::positive(), "m", "segment length"),
    };
    return table;
  }
  static constexpr const char* type_name = "PlantCoefficients";  ///< as messages name the type
  /// a = EI/I_rho, b = -b1/I_rho, c = -c1/I_rho, d = 1/EI, same l (validates p first).
  static PlantCoefficients from_physical(const PhysicalParameters& p);
  /// The inverse of from_physical: EI = 1/d, I_rho = EI/a, b1 = -b I_rho, c1 = -c I_rho, same l.
  [[nodiscard]] PhysicalParameters physical() const;
  /// Throws std::invalid_argument naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "plant") const;
};

/// Steady states of the plant: q^r(s) = A phi(s) with a phi'' + c phi = 0, phi'(0) = 0, phi(0) = 1,
/// i.e. phi = cos(sqrt(c/a) s) (c > 0), cosh(sqrt(-c/a) s) (c < 0), 1 (c = 0).
///@{
/// phi(s) and phi'(s) as above.
double steady_shape(const PlantCoefficients& p, double s);
double steady_shape_derivative(const PlantCoefficients& p, double s);
///@}

/// The reachable reference through a desired tip angle q^d(l) (MATH.md §6): amplitude, and the
/// steady torque tau_r = q^r_s(l) / d that holds it.
/// Its outcome (status.hpp): success, or no_solution when phi(l) = 0 to working precision.
struct ReachableReference : Outcome {
  double amplitude = 0.0;
  double tip_angle = 0.0;
  double torque = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ReachableReference;
    return std::tuple{
      member("amplitude", &R::amplitude, "", "A in q^r = A phi"),
      member("tip_angle", &R::tip_angle, "", "q^r(l) = q^d(l)"),
      member("torque", &R::torque, "", "tau_r")};
  }
};
/// The reachable reference through `tip_angle`, or no_solution.
ReachableReference reachable_reference(const PlantCoefficients& p, double tip_angle);

}  // namespace hyperarm
