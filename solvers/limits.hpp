// Work estimates before work: what a command's settings ask for (steps, nodes, unknowns, memory,
// time on one core) against the limits `limits.memory_gb` and `limits.seconds`. A request over
// a limit is refused with exit 2 and the numbers, instead of starting and dying.
#pragma once

#include <string>
#include <vector>

#include "config.hpp"

namespace hyperarm::cli {

struct WorkEstimate {
  std::string what;      // "kernel.grid = 32768: marching lattice of 1.07e+09 nodes"
  double bytes = 0;      // peak memory
  double seconds = 0;    // on one core of the reference machine (AMD EPYC, 2.1 GHz)
};

// The command's own settings beside the scenario (kernel-system's grids, spectrum's system).
struct CommandSizes {
  std::string command;
  std::vector<int> grids;
  std::string system = "error";
};

std::vector<WorkEstimate> estimate_work(const Scenario& sc, const CommandSizes& c);
// Throws ConfigError naming the estimate, the limit and the key that raises it.
void check_work(const Scenario& sc, const CommandSizes& c);

}  // namespace hyperarm::cli
