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

// Each command's estimates (command.hpp's Command::work reads them). A campaign's (tune,
// robustness) is the whole campaign: its solves times their cost, over the workers that share them.
WorkEstimate kernel_work(const Scenario& sc);                                // the three kernels
std::vector<WorkEstimate> kernel_system_work(const std::vector<int>& grids);  // kernel-system --grids
WorkEstimate gains_work(const Scenario& sc);                                 // the Fredholm operator
WorkEstimate spectrum_work(const Scenario& sc, const std::string& system);   // error or closed_loop
// The simulation of every segment, `laws` times (run simulates four), and its recorded rows;
// `command` names the command that refuses the modal scheme.
std::vector<WorkEstimate> simulation_work(const Scenario& sc, const std::string& command, int laws);
// Each segment's export (its design at export.degree, the period scans, the margins), and the
// controller's run over t_end: export --check's (check) or run's (run_t_end > 0).
std::vector<WorkEstimate> export_work(const Scenario& sc, bool check, double run_t_end = 0.0);
WorkEstimate tune_work(const Scenario& sc, int workers);      // every evaluation of every start
WorkEstimate robustness_work(const Scenario& sc, int workers);  // radius, margins, map

// Throws ConfigError naming the first estimate over a limit, the limit and the key that raises it.
void check_work(const Scenario& sc, const std::vector<WorkEstimate>& work);

// One point of a sweep on the scenario `sc` (its closed-loop and error-system spectra, the tuning
// evaluation, the simulation, and with `radius` the robust radius).
WorkEstimate sweep_point_estimate(const Scenario& sc, bool radius);
// A sweep of `points` points like `per_point` over `workers` workers, against the limits: throws
// ConfigError with the numbers (points, the cost of one, the workers, the total).
void check_campaign(const Scenario& sc, const std::string& what, double points, const WorkEstimate& per_point,
                    int workers);

}  // namespace hyperarm::cli
