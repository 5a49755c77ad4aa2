// Test helpers shared by the spectral proofs: a computed spectrum against its target's slow modes,
// and the observer-error block of a loop's plant + observer.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "hyperarm/closed_loop.hpp"

namespace hyperarm::testing {

// The largest distance from each target eigenvalue with |lambda| <= radius to the nearest computed one.
inline double slow_mode_error(const std::vector<std::complex<double>>& computed,
                       const std::vector<std::complex<double>>& target, double radius) {
  double worst = 0.0;
  for (const auto& t : target) {
    if (std::abs(t) > radius) continue;
    double best = INFINITY;
    for (const auto& c : computed) best = std::min(best, std::abs(c - t));
    worst = std::max(worst, best);
  }
  return worst;
}

// The observer-error system: the observer's block of plant + observer (the model simulated).
inline std::vector<std::complex<double>> error_spectrum(const ClosedLoop& loop) {
  const StateLayout L = loop.layout();
  const Eigen::MatrixXd M(loop.open_matrix());
  Eigen::MatrixXd E(2 * L.n, 2 * L.n);
  const int blocks[] = {L.q_hat(), L.v_hat()};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) E.block(a * L.n, b * L.n, L.n, L.n) = M.block(blocks[a], blocks[b], L.n, L.n);
  const Eigen::VectorXcd v = Eigen::EigenSolver<Eigen::MatrixXd>(E, false).eigenvalues();
  return {v.data(), v.data() + v.size()};
}

}  // namespace hyperarm::testing
