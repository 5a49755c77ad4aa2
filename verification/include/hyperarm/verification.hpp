/// @file
/// hyperarm/verification.hpp — the manufactured-solution studies and spectral proofs, as data.
///
/// Each study is a ConvergenceStudy (grid, error, observed order) with what it must show: an
/// expected algebraic order (observed order of the finest pair >= expected - 0.1), or, for spectral
/// methods, an error threshold reached at the finest level. `hyperarm verify` and
/// verification/run_verification print and plot them; the unit tests assert a few levels of each.
///
/// Example (examples/headers/verification.cpp, compiled and run by the tests):
/// @code
///   for (const auto& s : hyperarm::run_verification(/*quick=*/true))
///     if (!s.pass) std::cerr << s.id << ": " << s.criterion << '\n', ++failed;
/// @endcode
#pragma once

#include <string>
#include <vector>

#include "hyperarm/convergence.hpp"

namespace hyperarm {

/// One study of `hyperarm verify`: a convergence study and what it must show.
struct VerificationStudy {
  std::string id;             ///< file-friendly name, e.g. "marching_manufactured_neumann"
  ConvergenceStudy study;     ///< rows: grid (or degree), h, error, observed order
  double expected_order = 0;  ///< > 0: algebraic order expected
  double threshold = 0;       ///< > 0: spectral, the finest error must be <= threshold
  bool pass = false;          ///< the study met its criterion
  std::string criterion;  ///< what was checked, in words
};

/// quick: fewer and coarser levels (the CI subset); otherwise the full sweeps.
std::vector<VerificationStudy> run_verification(bool quick);

}  // namespace hyperarm
