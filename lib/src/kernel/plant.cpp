#include "hyperarm/plant.hpp"
#include "core/timer.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hyperarm {

void PhysicalParameters::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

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

PhysicalParameters PlantCoefficients::physical() const {
  PhysicalParameters p{.EI = 1.0 / d, .I_rho = 1.0 / (d * a), .b1 = 0.0, .c1 = 0.0, .l = l};
  p.b1 = -b * p.I_rho;
  p.c1 = -c * p.I_rho;
  return p;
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

namespace {

ReachableReference reference_through(const PlantCoefficients& p, double tip_angle) {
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

}  // namespace

ReachableReference reachable_reference(const PlantCoefficients& p, double tip_angle) {
  p.validate();
  require_finite("reference.tip_angle", tip_angle);
  return detail::timed([&] { return reference_through(p, tip_angle); });
}

}  // namespace hyperarm
