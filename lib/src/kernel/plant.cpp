#include "hyperarm/plant.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hyperarm {

const FieldTable<PhysicalParameters>& PhysicalParameters::fields() {
  using S = PhysicalParameters;
  static const FieldTable<S> table = {
      field("EI", &S::EI, EI_rule, "N m^2", "bending stiffness"),
      field("I_rho", &S::I_rho, I_rho_rule, "kg m", "rotational inertia density"),
      field("b1", &S::b1, b1_rule, "N m s", "distributed damping"),
      field("c1", &S::c1, c1_rule, "N m", "elastic foundation term"),
      field("l", &S::l, PlantCoefficients::l_rule, "m", "segment length"),
  };
  return table;
}

void PhysicalParameters::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

const FieldTable<PlantCoefficients>& PlantCoefficients::fields() {
  using S = PlantCoefficients;
  static const FieldTable<S> table = {
      field("a", &S::a, a_rule, "m^2/s^2", "wave speed squared EI/I_rho"),
      field("b", &S::b, b_rule, "1/s", "damping -b1/I_rho (< 0 dissipative)"),
      field("c", &S::c, c_rule, "1/s^2", "reaction -c1/I_rho (> 0 unstable)"),
      field("d", &S::d, d_rule, "1/(N m^2)", "input gain 1/EI"),
      field("l", &S::l, l_rule, "m", "segment length"),
  };
  return table;
}

PlantCoefficients PlantCoefficients::from_physical(const PhysicalParameters& p) {
  p.validate("plant");
  PlantCoefficients c;
  c.a = p.EI / p.I_rho;
  c.b = -p.b1 / p.I_rho;
  c.c = -p.c1 / p.I_rho;
  c.d = 1.0 / p.EI;
  c.l = p.l;
  c.validate();
  return c;
}

void PlantCoefficients::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

double steady_shape(const PlantCoefficients& p, double s) {
  if (p.c > 0) return std::cos(std::sqrt(p.c / p.a) * s);
  if (p.c < 0) return std::cosh(std::sqrt(-p.c / p.a) * s);
  return 1.0;
}

double steady_shape_derivative(const PlantCoefficients& p, double s) {
  if (p.c > 0) {
    const double k = std::sqrt(p.c / p.a);
    return -k * std::sin(k * s);
  }
  if (p.c < 0) {
    const double k = std::sqrt(-p.c / p.a);
    return k * std::sinh(k * s);
  }
  return 0.0;
}

ReachableReference reachable_reference(const PlantCoefficients& p, double tip_angle) {
  p.validate();
  require_finite("reference.tip_angle", tip_angle);
  ReachableReference r;
  const double phil = steady_shape(p, p.l);
  if (std::abs(phil) <= 64.0 * std::numeric_limits<double>::epsilon()) {
    r.status = Status::no_solution;
    r.message = "no steady state through the tip angle: phi(l) = cos(sqrt(c/a) l) vanishes (sqrt(c/a) l = " +
                format_number(std::sqrt(p.c / p.a) * p.l) + " is an odd multiple of pi/2)";
    return r;
  }
  r.status = Status::success;
  r.amplitude = tip_angle / phil;
  r.tip_angle = tip_angle;
  r.torque = r.amplitude * steady_shape_derivative(p, p.l) / p.d;
  return r;
}

}  // namespace hyperarm
