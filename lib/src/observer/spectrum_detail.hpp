// Internal: the steps every spectrum shares (the error system's, the closed loop's).
#pragma once

#include <Eigen/Dense>

#include "core/timer.hpp"
#include "hyperarm/spectrum.hpp"

namespace hyperarm::detail {

// The eigenvalues of the dense matrix F into `values`; false, with r's status failed and its
// message, when Eigen's iteration does not converge.
bool dense_eigenvalues(const Eigen::MatrixXd& F, SpectrumResult& r, Eigen::VectorXcd& values);
// r's eigenvalues sorted slowest first (slowest_modes), its abscissa, success, the time since t0.
void finish_spectrum(SpectrumResult& r, Clock::time_point t0);

}  // namespace hyperarm::detail
