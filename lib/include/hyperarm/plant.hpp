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
  double EI = 1.0;     ///< bending stiffness, > 0
  double I_rho = 1.0;  ///< rotational inertia density, > 0
  double b1 = 0.0;     ///< distributed damping, >= 0
  double c1 = 0.0;     ///< elastic foundation term (c1 < 0 destabilises), finite
  double l = 1.0;      ///< segment length, > 0

  ///@{
  /// The field table (fields.hpp): each field's rule, the table of names, units, rules and help,
  /// and the type's name.
  static constexpr Range EI_rule = Range::positive(), I_rho_rule = Range::positive(),
                         b1_rule = Range::nonnegative(), c1_rule = Range::finite();
  static const FieldTable<PhysicalParameters>& fields();
  static constexpr const char* type_name = "PhysicalParameters";
  ///@}
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "plant") const;
};

/// Coefficients of the normalised plant q_tt = a q_ss + b q_t + c q, q_s(l) = d tau.
/// The defaults are the default segment's (an unstable, damped segment: MATH.md's running example),
/// the same for the library, the command line and Python.
struct PlantCoefficients {
  double a = 1.0;   ///< wave speed squared, > 0
  double b = -0.5;  ///< damping (b <= 0 is dissipative), finite
  double c = 3.0;   ///< reaction term (c > 0 makes the open loop unstable), finite
  double d = 1.0;  ///< input gain 1/EI, > 0
  double l = 1.0;  ///< segment length, > 0

  ///@{
  /// The field table (fields.hpp): each field's rule, the table of names, units, rules and help,
  /// and the type's name.
  static constexpr Range a_rule = Range::positive(), b_rule = Range::finite(), c_rule = Range::finite(),
                         d_rule = Range::positive(), l_rule = Range::positive();
  static const FieldTable<PlantCoefficients>& fields();
  static constexpr const char* type_name = "PlantCoefficients";
  ///@}
  /// a = EI/I_rho, b = -b1/I_rho, c = -c1/I_rho, d = 1/EI, same l (validates p first).
  static PlantCoefficients from_physical(const PhysicalParameters& p);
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
struct ReachableReference {
  Status status = Status::not_computed;  ///< no_solution when phi(l) = 0 to working precision
  std::string message;                   ///< why not, when !ok()
  [[nodiscard]] bool ok() const { return status == Status::success; }  ///< status == success
  double amplitude = 0.0;  ///< A in q^r = A phi
  double tip_angle = 0.0;  ///< q^r(l) = q^d(l)
  double torque = 0.0;     ///< tau_r
};
/// The reachable reference through `tip_angle`, or no_solution.
ReachableReference reachable_reference(const PlantCoefficients& p, double tip_angle);

}  // namespace hyperarm
