// The opening example of hyperarm/spectrum.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/spectrum.hpp"

int main() {
  hyperarm::PlantCoefficients plant{.a = 1, .b = -0.5, .c = 3, .d = 1, .l = 1};
  hyperarm::ObserverTarget target{.cbar = -2, .theta = 0.5};
  // example begin
  auto design = hyperarm::design_observer(plant, target);
  hyperarm::SpectrumOptions options{.discretisation = hyperarm::Discretisation::collocation, .N = 32};
  auto spec = hyperarm::error_system_spectrum(design, options);
  double abscissa = spec.spectral_abscissa;  // b/2 for a decaying target
  double err = hyperarm::max_mode_error(spec.eigenvalues, hyperarm::observer_target(design, 5), 5);
  // example end
  return spec.ok() && std::abs(abscissa + 0.25) < 1e-8 && err < 1e-6 ? 0 : 1;
}
