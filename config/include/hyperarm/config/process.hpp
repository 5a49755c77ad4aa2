/// @file
/// hyperarm/config/process.hpp — what a program that runs hyperarm's work sets for its process:
/// the command line calls it first thing, the Python module when it is imported.
#pragma once

namespace hyperarm::config {

/// Raises glibc's allocator thresholds for this process (no effect on other C libraries): blocks
/// up to 64 MiB are served from the heap instead of being mapped and unmapped at each call, and
/// the heap is trimmed only above 256 MiB free. The exports' scans and checks, the tuning
/// evaluations and the robustness maps free blocks of hundreds of KiB (dense loop matrices) at
/// every step; with the default thresholds (128 KiB, adjusted up to the largest block freed) each
/// one is faulted in again at the next (benchmarks/python_calls.py and the benchmarks page measure
/// the difference). Idempotent; the library itself never changes the process's allocator.
void use_allocator_thresholds();

}  // namespace hyperarm::config
