// hyperarm/tuning.hpp — design-parameter tuning with NLopt.
//
// Two layers: `optimize` is a thin, deterministic wrapper of NLopt (names, bounds, a free subset,
// inequality constraints, a record of every evaluation, NLopt's return codes mapped to one status);
// `tune` builds the closed-loop objective over the design parameters of MATH.md §4 and §6
// (observer.cbar, observer.theta, observer.C0, observer.C1, controller.cbar, controller.damping).
//
//   hyperarm::TuningSpec spec;            // base segment, run, parameters, weights, constraints
//   spec.parameters = {{"observer.cbar", -6, -0.5, -1}, {"observer.theta", 0, 1, 0.5}};
//   auto r = hyperarm::tune(spec, {.algorithm = "LN_COBYLA", .max_evaluations = 100});
//   r.best.objective < r.start.objective;
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"

namespace hyperarm {

struct Parameter {
  std::string name;
  double lower = 0.0, upper = 0.0, start = 0.0;  // lower <= start <= upper, finite
  bool free = true;                              // fixed parameters keep `start`
};

// One evaluation: objective, constraint values (feasible when all <= 0), and why not.
struct Evaluation {
  std::vector<double> x;            // all parameters, free and fixed
  double objective = 0.0;           // NaN when the design was refused
  std::vector<double> constraints;  // g_i(x) <= 0
  bool feasible = false;
  std::string reason;               // why infeasible (refused design, violated constraint)
  std::vector<std::pair<std::string, double>> terms;  // objective components, for the record
  double time_s = 0.0;
};

struct OptimizerOptions {
  // LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, G_MLSL_LDS.
  std::string algorithm = "LN_COBYLA";
  std::string local_algorithm = "LN_BOBYQA";  // for G_MLSL_LDS
  int max_evaluations = 200;                  // > 0
  double ftol_rel = 1e-6, xtol_rel = 1e-6;    // NLopt's relative tolerances (0 = off)
  double max_time_s = 0.0;                    // 0 = no limit
  unsigned seed = 42;                         // NLopt's random seed (stochastic algorithms)
  // Algorithms without native constraints (all but LN_COBYLA, GN_ISRES) minimise
  // objective + penalty * sum(max(0, g_i)); a refused design scores penalty * 10.
  double penalty = 1e3;
  void validate() const;
};
std::vector<std::string> supported_algorithms();
bool supports_constraints(const std::string& algorithm);

enum class OptimizerStatus {
  success, stopval_reached, ftol_reached, xtol_reached, maxeval_reached, maxtime_reached,  // NLopt successes
  failure, invalid_args, out_of_memory, roundoff_limited, forced_stop,                     // NLopt failures
  no_feasible_point,  // NLopt stopped but no evaluation was feasible
};
std::string to_string(OptimizerStatus s);
bool is_success(OptimizerStatus s);

struct OptimizationResult {
  OptimizerStatus status = OptimizerStatus::failure;
  std::string message;
  std::vector<Evaluation> history;  // every evaluation, in order
  int best_index = -1;              // best feasible evaluation in history
  double wall_time_s = 0.0;
};

using Objective = std::function<Evaluation(const std::vector<double>& x)>;
// Called after each evaluation: (evaluations done, best feasible objective so far, elapsed s).
using Progress = std::function<void(int, double, double)>;

// Minimises objective over the free parameters. Throws std::invalid_argument on bad parameters or
// options (empty or inconsistent bounds, unknown algorithm); NLopt outcomes are a status.
OptimizationResult optimize(const std::vector<Parameter>& params, const Objective& objective, int n_constraints,
                            const OptimizerOptions& options, const Progress& progress = {});

// ---- the closed-loop tuning problem ----
struct TuningWeights {
  double tracking = 1.0;   // int ||q - q^r||^2 dt
  double effort = 0.01;    // r int tau^2 dt
  double observer = 0.1;   // int ||q~||^2 dt
  double noise = 0.0;      // ||k10||_2 + ||k11||_2 + |kappa(l,l)| + ||kappa_s(l,.)||_2
};
struct TuningConstraints {
  double tau_max = std::numeric_limits<double>::infinity();  // max |tau| over the run (inf = off)
  double max_condition = 1e6;                                // cond(I - K)
  double sigma_min = 0.05;                                   // spectral abscissa <= -sigma_min
};
enum class RobustMode { nominal, mean, worst };
std::string to_string(RobustMode m);
RobustMode parse_robust_mode(const std::string& s);

struct TuningSpec {
  SegmentSpec base;                 // start design; the parameters below override it
  SimulationOptions simulation{
      .t_end = 10.0, .dt = 0.02, .scheme = TimeScheme::crank_nicolson, .output_interval = 0.05, .shape_times = {}};
  std::vector<Parameter> parameters;
  TuningWeights weights;
  TuningConstraints constraints;
  RobustMode robust = RobustMode::nominal;
  std::vector<std::array<double, 3>> perturbations;  // scale factors of (a, b, c) of the true plant
  int spectrum_N = 12;                               // grid of the spectral-abscissa constraint (FD)
  void validate() const;
};

// Names `tune` understands.
std::vector<std::string> tunable_parameters();
SegmentSpec apply_parameters(const SegmentSpec& base, const std::vector<Parameter>& params, const std::vector<double>& x);
// The objective + 3 constraints (tau, condition number, abscissa) of a TuningSpec.
Objective tuning_objective(const TuningSpec& spec);

struct TuningResult {
  OptimizationResult optimization;
  Evaluation start, best;           // re-simulated at the start point and at the best point
  SegmentSpec best_spec;
  std::vector<double> best_x;
};
TuningResult tune(const TuningSpec& spec, const OptimizerOptions& options, const Progress& progress = {});

}  // namespace hyperarm
