// The one wall-clock helper of the library's sources (not a public header).
#pragma once

#include <chrono>

namespace hyperarm::detail {

using Clock = std::chrono::steady_clock;

// Seconds of wall time since t0.
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// f()'s result (an Outcome) with its wall time set to f's.
template <class F>
auto timed(F&& f) {
  const auto t0 = Clock::now();
  auto r = f();
  r.wall_time_s = seconds_since(t0);
  return r;
}

}  // namespace hyperarm::detail
