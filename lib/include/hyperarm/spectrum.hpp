// hyperarm/spectrum.hpp — the spectral proof of an observer design.
//
// The observer error q~ = q - q^ obeys (MATH.md §2)
//   q~_tt = a q~_ss + b q~_t + c q~ - k10(s) q~(t,0) - k11(s) q~(t,l),
//   q~_s(t,0) = -k00 q~(t,0),   q~_s(t,l) = -k01 q~(t,l).
// Semi-discretised in s it reads q'' = A q + b q' with A the discrete spatial operator; since the
// damping is the scalar b, every eigenvalue mu of A gives the pair lambda = b/2 ± sqrt(b^2/4 + mu).
// The design is proven when the slowest lambdas equal the target spectrum (observer.hpp).
//
//   auto spec = hyperarm::error_system_spectrum(design, {.discretisation = hyperarm::Discretisation::finite_difference, .N = 400});
//   double abscissa = spec.spectral_abscissa;
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "hyperarm/observer.hpp"

namespace hyperarm {

enum class Discretisation {
  finite_difference,  // second-order central differences, ghost nodes for the Robin conditions
  collocation,        // Chebyshev collocation, boundary values eliminated through the Robin conditions
};
std::string to_string(Discretisation d);
Discretisation parse_discretisation(const std::string& s);  // throws std::invalid_argument

struct SpectrumOptions {
  Discretisation discretisation = Discretisation::finite_difference;
  int N = 400;  // intervals (finite differences, >= 4) or polynomial degree (collocation, >= 4)
};

struct SpectrumResult {
  bool ok = false;
  std::string message;
  Discretisation discretisation = Discretisation::finite_difference;
  int N = 0;
  std::vector<std::complex<double>> spatial;      // eigenvalues mu of A, largest real part first
  std::vector<std::complex<double>> eigenvalues;  // lambda pairs, slowest first (see slowest_modes)
  double spectral_abscissa = 0.0;                  // max Re lambda
  double wall_time_s = 0.0;
};

// The observer error system of a successful design.
SpectrumResult error_system_spectrum(const ObserverDesign& design, const SpectrumOptions& options = {});

// max Re over `values` (-inf when empty).
double spectral_abscissa(const std::vector<std::complex<double>>& values);

// The m slowest of `values`: ordered by |Im| ascending, then Re descending (the CLI's order).
std::vector<std::complex<double>> slowest_modes(std::vector<std::complex<double>> values, int m);

}  // namespace hyperarm
