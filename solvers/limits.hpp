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
  bool campaign = false;  // seconds is a campaign's total over its workers, not one solve's
};

// The command's own settings beside the scenario (kernel-system's grids, spectrum's system, the
// workers of a campaign: threads per rank times ranks).
struct CommandSizes {
  std::string command;
  std::vector<int> grids;
  std::string system = "error";
  int workers = 1;
};

// Every estimate of the command. A campaign's (tune, robustness) is the whole campaign: its
// solves times their cost, over the workers that share them.
std::vector<WorkEstimate> estimate_work(const Scenario& sc, const CommandSizes& c);
// Throws ConfigError naming the estimate, the limit and the key that raises it.
void check_work(const Scenario& sc, const CommandSizes& c);

// One point of a sweep on the scenario `sc` (its closed-loop and error-system spectra, the tuning
// evaluation, the simulation, and with `radius` the robust radius).
WorkEstimate sweep_point_estimate(const Scenario& sc, bool radius);
// A sweep of `points` points like `per_point` over `workers` workers, against the limits: throws
// ConfigError with the numbers (points, the cost of one, the workers, the total).
void check_campaign(const Scenario& sc, const std::string& what, double points, const WorkEstimate& per_point,
                    int workers);

}  // namespace hyperarm::cli
