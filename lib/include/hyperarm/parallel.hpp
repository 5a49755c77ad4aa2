// hyperarm/parallel.hpp — the thread pool of campaigns (sweeps, sampled plants, multistarts).
//
// Each index is one independent task; results are stored by index, so any number of threads gives
// the same results bit for bit (every solver in hyperarm is deterministic and single-threaded).
//
// Example (examples/headers/parallel.cpp, compiled and run by the tests):
//   std::vector<double> out(1000);
//   hyperarm::parallel_for(out.size(), 0, [&](std::size_t i) { out[i] = std::sqrt(double(i)); });
//   // out[i] == sqrt(i) for every i, whatever the number of threads (0 = all cores).
#pragma once

#include <cstddef>
#include <functional>

namespace hyperarm {

// The number of cores this process may use (at least 1).
int hardware_threads();

// Calls task(i) for every i in [0, n), on `threads` threads (0 = hardware_threads(); never more
// than n). Indices are handed out in increasing order. When `stop` is given and returns true, no
// further index is started (those started finish). The first exception a task throws stops the
// others from starting and is rethrown here after every thread has joined. Returns the number of
// tasks that ran.
std::size_t parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& task,
                         const std::function<bool()>& stop = {});

}  // namespace hyperarm
