// The one wall-clock helper of the library's sources (not a public header).
#pragma once

#include <chrono>

namespace hyperarm::detail {

using Clock = std::chrono::steady_clock;

// Seconds of wall time since t0.
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace hyperarm::detail
