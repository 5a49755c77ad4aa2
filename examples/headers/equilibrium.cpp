// The opening example of hyperarm/equilibrium.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>

#include "hyperarm/equilibrium.hpp"

int main() {
  // example begin
  const hyperarm::PlantCoefficients p{};  // a = 1, c = 3: the default segment
  const hyperarm::NonlinearEquilibrium e = hyperarm::nonlinear_equilibrium(p, 0.1);
  if (!e.ok()) throw std::runtime_error(e.message);
  double base = e.base_angle, torque = e.torque;  // q_r(0) and tau_r
  double middle = e.shape(0.5);                  // q_r(l / 2)
  // example end
  // The pendulum's energy in s is constant: q'^2 / 2 - (c / a) cos q = -(c / a) cos q(0); at the tip
  // q' = d tau_r (e = 1), and the shape reaches the set point.
  const double energy = 0.5 * torque * torque - 3.0 * std::cos(e.shape(1.0)) + 3.0 * std::cos(base);
  return std::abs(energy) < 1e-9 && std::abs(e.shape(1.0) - 0.1) < 1e-12 && std::isfinite(middle) ? 0 : 1;
}
