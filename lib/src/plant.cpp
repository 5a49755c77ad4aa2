#include "hyperarm/plant.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hyperarm {
namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

void require_finite(const std::string& field, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument(field + " must be finite, got " + fmt(v));
}
void require_positive(const std::string& field, double v) {
  require_finite(field, v);
  if (!(v > 0.0)) throw std::invalid_argument(field + " must be > 0, got " + fmt(v));
}
void require_nonnegative(const std::string& field, double v) {
  require_finite(field, v);
  if (!(v >= 0.0)) throw std::invalid_argument(field + " must be >= 0, got " + fmt(v));
}
void require_in_range(const std::string& field, double v, double lo, double hi) {
  require_finite(field, v);
  if (!(v >= lo && v <= hi)) {
    throw std::invalid_argument(field + " must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
  }
}

PlantCoefficients PlantCoefficients::from_physical(const PhysicalParameters& p) {
  require_positive("plant.EI", p.EI);
  require_positive("plant.I_rho", p.I_rho);
  require_nonnegative("plant.b1", p.b1);
  require_finite("plant.c1", p.c1);
  require_positive("plant.l", p.l);
  PlantCoefficients c;
  c.a = p.EI / p.I_rho;
  c.b = -p.b1 / p.I_rho;
  c.c = -p.c1 / p.I_rho;
  c.d = 1.0 / p.EI;
  c.l = p.l;
  c.validate();
  return c;
}

void PlantCoefficients::validate(const std::string& prefix) const {
  require_positive(prefix + ".a", a);
  require_finite(prefix + ".b", b);
  require_finite(prefix + ".c", c);
  require_positive(prefix + ".d", d);
  require_positive(prefix + ".l", l);
}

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
    r.ok = false;
    r.message = "no steady state through the tip angle: phi(l) = cos(sqrt(c/a) l) vanishes (sqrt(c/a) l = " +
                fmt(std::sqrt(p.c / p.a) * p.l) + " is an odd multiple of pi/2)";
    return r;
  }
  r.ok = true;
  r.amplitude = tip_angle / phil;
  r.tip_angle = tip_angle;
  r.torque = r.amplitude * steady_shape_derivative(p, p.l) / p.d;
  return r;
}

}  // namespace hyperarm
