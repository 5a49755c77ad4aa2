// Subcommands of the hyperarm command line.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config.hpp"

namespace hyperarm::cli {

// Exit codes: 0 success, 2 invalid input (config, arguments), 3 numerical failure.
constexpr int kExitOk = 0;
constexpr int kExitInvalidInput = 2;
constexpr int kExitNumericalFailure = 3;
constexpr int kExitInterrupted = 130;  // SIGINT/SIGTERM: what was finished is kept

// The first per-segment key the scenario resolved ("segment[2].plant.c"), "" when it has none.
std::string first_segment_key(const Scenario& sc);

// The closed loop of the arm's segment i (0-based) designed as `spec`: on an arm, a rule the
// segment breaks names it as the user wrote it ("segment[2].taper.stiffness must be ...").
ClosedLoop segment_loop(const Scenario& sc, int i, const SegmentSpec& spec);

struct CommandResult {
  nlohmann::json json;  // the machine-readable result
  std::string text;     // the human-readable summary
  int exit_code = kExitOk;
};

// `hyperarm kernel`: k0, k1 and kappa of the scenario, the observer constants k00, k01.
CommandResult run_kernel(const Scenario& sc);

}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm kernel-system`: least-squares residual of the k1 system under refinement, for the
// paper's printed conditions (erratum E2) or the corrected ones.
CommandResult run_kernel_system(const Scenario& sc, const std::string& variant,
                                const std::vector<int>& grids);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm gains`: observer design, gains sampled at M uniform points.
CommandResult run_gains(const Scenario& sc, int samples);
// `hyperarm spectrum --system error`: eigenvalues of the semi-discrete error system vs the target.
CommandResult run_spectrum(const Scenario& sc, const std::string& system, int modes);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm simulate --out DIR`: closed-loop run; DIR/timeseries.csv, shapes.csv, summary.json.
CommandResult run_simulate(const Scenario& sc, const std::string& out_dir);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm tune --out DIR`: NLopt over the tuning.bounds.* parameters; history.csv, best.toml, summary.json.
CommandResult run_tune(const Scenario& sc, const std::string& out_dir, bool quiet, bool resume = false);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm robustness --out DIR`: robust radius, margins, stability map; summary.json, map.csv, map.png.
CommandResult run_robustness(const Scenario& sc, const std::string& out_dir);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm export --out DIR`: the design as a discrete-time controller in C99 (export.*);
// hyperarm_controller.h/.c, controller.json, summary.json.
CommandResult run_export(const Scenario& sc, const std::string& out_dir, bool check = false);
/// `export --schedule`: the design scheduled along schedule.* as one controller (export_schedule.cpp).
CommandResult run_export_schedule(const Scenario& sc, const std::string& out_dir, bool check);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm run [--out DIR]`: the main job (designs, closed loops beside the paper's, report, figures).
CommandResult run_main(const Scenario& sc, const std::string& out_dir);
}  // namespace hyperarm::cli

namespace hyperarm::cli {
// `hyperarm verify [--quick] [--out DIR]`: the verification report; exit 3 if a study fails.
CommandResult run_verify(bool quick, const std::string& out_dir);
// `hyperarm sweep`: the options of the command line.
struct SweepOptions {
  std::string config_path;
  std::vector<std::string> sets;         // the --set overrides, applied before each point's values
  std::vector<std::string> over;         // KEY=lo:hi:n (grid) or KEY=lo:hi (with samples)
  int samples = 0;                       // > 0: sampled points instead of the grid
  unsigned long long seed = 1;           // of the samples
  std::string distribution = "uniform";  // or normal: mean (lo + hi)/2, std (hi - lo)/4
  bool radius = false;                   // the robust radius at every point (robustness.*)
  std::string metric = "abscissa";       // drawn in the heat map (two keys on a grid)
  int threads = 0;                       // per rank; 0 = all cores
  bool resume = false;
  bool progress = false;
  std::string out_dir;
};
// `hyperarm sweep`: one row of metrics per point in DIR/points.csv, summary.json, a heat map.
CommandResult run_sweep(const Scenario& sc, const SweepOptions& options);

}  // namespace hyperarm::cli
