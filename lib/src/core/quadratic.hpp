// The roots of lambda^2 - b lambda - mu = 0, lambda = b/2 +- sqrt(b^2/4 + mu), without overflow: the
// target spectra (observer.cpp) and the error system's (spectrum.cpp) for any finite b and mu.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <utility>

namespace hyperarm::detail {

// (b/2 + root, b/2 - root), root the principal square root of b^2/4 + mu. In the ordinary range the
// plain formula; where b^2/4 or mu would overflow, scaled by s = max(|b/2|, sqrt|mu|), and the root
// that cancels taken from the product of the two, -mu.
inline std::pair<std::complex<double>, std::complex<double>> quadratic_roots(double b,
                                                                             std::complex<double> mu) {
  const double h = b / 2.0;
  if (std::abs(h) < 1e150 && std::abs(mu) < 1e300) {
    const std::complex<double> root = std::sqrt(h * h + mu);
    return {h + root, h - root};
  }
  const double s = std::max(std::abs(h), std::sqrt(std::abs(mu)));
  const std::complex<double> root = s * std::sqrt((h / s) * (h / s) + mu / (s * s));
  std::complex<double> plus = h + root, minus = h - root;
  if (std::abs(plus) >= std::abs(minus)) {
    if (plus != 0.0) minus = -mu / plus;
  } else {
    plus = -mu / minus;
  }
  return {plus, minus};
}

}  // namespace hyperarm::detail
