// The opening example of hyperarm/tapered.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>

#include "hyperarm/tapered.hpp"

int main() {
  // example begin
  hyperarm::Taper cone{.law = hyperarm::TaperLaw::cone, .radius_ratio = 0.5};
  hyperarm::TaperedDesign d = hyperarm::design_tapered(hyperarm::PlantCoefficients{}, cone, {.cbar = -2});
  if (!d.ok()) throw std::runtime_error(d.message);
  double g = d.k10(0.4);  // the gain on the arm, at s = 0.4
  // example end
  // The boundary gains on the arm carry the Robin ends: k00 = sigma'(0) (k00~ + alpha_0) with
  // sigma' = 1 for this cone; the gain density is the design's, rescaled by the gauge m(0) / m(s).
  const bool shifted = std::abs(d.k00 - (d.observer.k00 + d.map.alpha0)) < 1e-12;
  const bool gauged =
      std::abs(g - d.observer.k10(d.map.sigma(0.4)) * d.map.gauge(0.0) / d.map.gauge(0.4)) < 1e-12;
  return shifted && gauged && std::isfinite(g) ? 0 : 1;
}
