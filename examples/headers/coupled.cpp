// The opening example of hyperarm/coupled.hpp, compiled and run by the tests.
#include <cmath>
#include <numbers>

#include "hyperarm/coupled.hpp"

int main() {
  // example begin
  std::vector<hyperarm::PlantCoefficients> arm(3);  // three default segments
  const hyperarm::CoupledPlant p = hyperarm::coupled_plant(arm, hyperarm::SpaceScheme::spectral, 16);
  const Eigen::VectorXcd s = hyperarm::coupled_spectrum(p);  // those of one rod of length 3 l
  // example end
  // The rod's first bending mode, mu = c - a (pi / 3)^2 > 0: a real pair, sigma^2 - b sigma - mu = 0.
  const hyperarm::PlantCoefficients c;
  const double mu = c.c - c.a * std::pow(std::numbers::pi / 3.0, 2);
  const double sigma = 0.5 * c.b + std::sqrt(0.25 * c.b * c.b + mu);
  double nearest = INFINITY;
  for (Eigen::Index i = 0; i < s.size(); ++i) nearest = std::min(nearest, std::abs(s(i) - sigma));
  return nearest < 1e-10 ? 0 : 1;
}
