/// @file
/// hyperarm/tuning.hpp — design-parameter tuning with NLopt.
///
/// Two layers: `optimize` is a thin, deterministic wrapper of NLopt (names, bounds, a free subset,
/// inequality constraints, a record of every evaluation, NLopt's return codes mapped to one status);
/// `tune` builds the closed-loop objective over the design parameters of MATH.md §4 and §6
/// (observer.cbar, observer.theta, observer.C0, observer.C1, controller.cbar, controller.damping).
///
/// Example (examples/headers/tuning.cpp, compiled and run by the tests):
/// @code
///   hyperarm::TuningSpec spec;  // base segment, run, parameters, weights, constraints
///   spec.parameters = {{"observer.cbar", -6, -0.5, -2}, {"observer.theta", 0, 1, 0.5}};
///   auto r = hyperarm::tune(spec, {.algorithm = "LN_COBYLA", .max_evaluations = 20});
///   bool better = r.best.objective <= r.start.objective;
/// @endcode
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/parallel.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm {

/// One design parameter of an optimisation: its name, its bounds, its start, free or fixed.
struct Parameter {
  std::string name;   ///< a tunable parameter's name (tunable_parameters()) or any name for optimize()
  double lower = 0.0;  ///< lower bound, finite
  double upper = 0.0;  ///< upper bound, finite, >= lower
  double start = 0.0;  ///< lower <= start <= upper
  bool free = true;                              ///< fixed parameters keep `start`
};

/// One evaluation: objective, constraint values (feasible when all <= 0), and why not.
struct Evaluation {
  std::vector<double> x;
  double objective = 0.0;
  std::vector<double> constraints;
  bool feasible = false;
  std::string reason;
  std::vector<std::pair<std::string, double>> terms;
  double time_s = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = Evaluation;
    return std::tuple{
      member("x", &R::x, "", "all parameters, free and fixed"),
      member("objective", &R::objective, "", "NaN when the design was refused"),
      member("constraints", &R::constraints, "", "g_i(x) <= 0"),
      member("feasible", &R::feasible, "", "every constraint <= 0 and the design accepted"),
      member("reason", &R::reason, "", "why infeasible (refused design, violated constraint)"),
      member("terms", &R::terms, "", "objective components, for the record"),
      member("time_s", &R::time_s, "s", "wall-clock time of the evaluation")};
  }
};

/// The algorithms OptimizerOptions::algorithm accepts: LN_BOBYQA, LN_COBYLA, LN_SBPLX,
/// LN_NELDERMEAD, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, G_MLSL_LDS.
std::vector<std::string> supported_algorithms();

/// NLopt's settings: the algorithm, the stopping rules, the seed, the penalty.
struct OptimizerOptions {
  std::string algorithm = "LN_COBYLA";  ///< one of supported_algorithms()
  std::string local_algorithm = "LN_BOBYQA";
  int max_evaluations = 100;
  double ftol_rel = 1e-6;  ///< NLopt's, on the objective (0 = off)
  double xtol_rel = 1e-6;  ///< NLopt's, on x (0 = off)
  double max_time_s = 0.0;
  /// When the objective is collective over processes (tune() sets TuningSpec::processes here):
  /// the time limit is then process 0's clock, so that every process stops at the same evaluation.
  ProcessGroup processes;
  unsigned seed = 42;  ///< for the stochastic algorithms
  /// Algorithms without native constraints (all but LN_COBYLA, GN_ISRES) minimise
  /// objective + penalty * sum(max(0, g_i)); a refused design scores penalty * 10.
  double penalty = 1e3;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<OptimizerOptions>& fields() {
    using S = OptimizerOptions;
    static const FieldTable<S> table = [] {
      FieldTable<S> t = {
          field("algorithm", &S::algorithm, "", "NLopt algorithm"),
          field("local_algorithm", &S::local_algorithm, "", "local optimiser of G_MLSL_LDS"),
          field("max_evaluations", &S::max_evaluations, Range::count(1, 1e9), "", "evaluation budget"),
          field("ftol_rel", &S::ftol_rel, Range::nonnegative(), "", "relative objective tolerance"),
          field("xtol_rel", &S::xtol_rel, Range::nonnegative(), "", "relative parameter tolerance"),
          field("max_time_s", &S::max_time_s, Range::nonnegative(), "s", "time limit in s (0 = none)"),
          field("seed", &S::seed, Range::count(0, 4294967295.0), "", "NLopt seed and the seed of the sampled plants"),
          field("penalty", &S::penalty, Range::positive(), "",
                "weight of the constraint violations for algorithms without constraints")
              .library(),
      };
      t[0].choices = t[1].choices = supported_algorithms();
      return t;
    }();
    return table;
  }
  static constexpr const char* type_name = "OptimizerOptions";  ///< as messages name the type
  /// Throws std::invalid_argument (FieldError for a field's rule) naming "<prefix>.<field>".
  void validate(const std::string& prefix = "options") const;
};
/// True for the algorithms with native inequality constraints (LN_COBYLA, GN_ISRES).
bool supports_constraints(const std::string& algorithm);

/// How an optimisation ended (NLopt's return codes, mapped in one place in tuning.cpp).
enum class OptimizerStatus {
  success,
  stopval_reached,
  ftol_reached,
  xtol_reached,
  maxeval_reached,
  maxtime_reached,  ///< NLopt successes
  failure,
  invalid_args,
  out_of_memory,
  roundoff_limited,
  forced_stop,        ///< NLopt failures
  no_feasible_point,  ///< NLopt stopped but no evaluation was feasible
};
/// The names of OptimizerStatus's values.
template <>
struct EnumNames<OptimizerStatus> {
  /// (value, name) pairs.
  static constexpr std::array table{
      std::pair{OptimizerStatus::success, "success"},
      std::pair{OptimizerStatus::stopval_reached, "stopval_reached"},
      std::pair{OptimizerStatus::ftol_reached, "ftol_reached"},
      std::pair{OptimizerStatus::xtol_reached, "xtol_reached"},
      std::pair{OptimizerStatus::maxeval_reached, "maxeval_reached"},
      std::pair{OptimizerStatus::maxtime_reached, "maxtime_reached"},
      std::pair{OptimizerStatus::failure, "failure"},
      std::pair{OptimizerStatus::invalid_args, "invalid_args"},
      std::pair{OptimizerStatus::out_of_memory, "out_of_memory"},
      std::pair{OptimizerStatus::roundoff_limited, "roundoff_limited"},
      std::pair{OptimizerStatus::forced_stop, "forced_stop"},
      std::pair{OptimizerStatus::no_feasible_point, "no_feasible_point"},
  };
};
/// True for NLopt's successes (success … maxtime_reached).
bool is_success(OptimizerStatus s);

/// What optimize() returns: the outcome, every evaluation, the best one.
struct OptimizationResult {
  OptimizerStatus status = OptimizerStatus::failure;  ///< NLopt's outcome (is_success: one of its successes)
  std::string message;                                ///< the outcome in words
  [[nodiscard]] bool ok() const { return is_success(status); }  ///< is_success(status)
  std::vector<Evaluation> history;  ///< every evaluation, in order
  int best_index = -1;              ///< best feasible evaluation in history
  double wall_time_s = 0.0;         ///< the optimisation's wall-clock time [s]
};

/// An objective: the evaluation (objective, constraints g_i(x) <= 0, terms) at the parameters x.
using Objective = std::function<Evaluation(const std::vector<double>& x)>;
/// Called after each evaluation: (evaluations done, best feasible objective so far, elapsed s).
using Progress = std::function<void(int, double, double)>;

/// Minimises objective over the free parameters. Throws std::invalid_argument on bad parameters or
/// options (empty or inconsistent bounds, unknown algorithm); NLopt outcomes are a status.
OptimizationResult optimize(const std::vector<Parameter>& params, const Objective& objective,
                            int n_constraints, const OptimizerOptions& options,
                            const Progress& progress = {});

// ---- the closed-loop tuning problem ----
/// The constraints of a tuning: g_i(x) <= 0 for the torque, the conditioning and the abscissa.
struct TuningConstraints {
  double tau_max = std::numeric_limits<double>::infinity();  ///< over the run (inf = off)
  double max_condition = 1e6;
  double sigma_min = 0.05;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<TuningConstraints>& fields() {
    using S = TuningConstraints;
    static const FieldTable<S> table = {
        limit_field("tau_max", &S::tau_max, Range::positive(), "N m",
                    "constraint max |tau| <= tau_max (absent = none)"),
        field("max_condition", &S::max_condition, Range::above(1.0), "", "constraint cond(I - K) <= limit"),
        field("sigma_min", &S::sigma_min, Range::finite(), "1/s", "constraint spectral abscissa <= -sigma_min"),
    };
    return table;
  }
  static constexpr const char* type_name = "TuningConstraints";  ///< as messages name the type
};
/// The cost over the perturbed plants: the model's alone (nominal), their mean, or the worst.
enum class RobustMode { nominal, mean, worst };
/// The names of RobustMode's values.
template <>
struct EnumNames<RobustMode> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{RobustMode::nominal, "nominal"},
                                    std::pair{RobustMode::mean, "mean"},
                                    std::pair{RobustMode::worst, "worst"}};
};

/// What `tune` minimises. cost: the closed-loop cost of the weights (nominal, or mean / worst over
/// the listed perturbations); radius: minus the robust radius (robustness.hpp), so that the radius
/// is maximised, subject to the constraints (sigma_min on the model's abscissa); box_abscissa: the
/// worst closed-loop abscissa found over the box of half-width `box` (every a, b, c, d of
/// robustness.parameters in [1 - box, 1 + box] x the model's).
enum class TuningObjective { cost, radius, box_abscissa };
/// The names of TuningObjective's values.
template <>
struct EnumNames<TuningObjective> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{TuningObjective::cost, "cost"},
                                    std::pair{TuningObjective::radius, "radius"},
                                    std::pair{TuningObjective::box_abscissa, "box_abscissa"}};
};

/// A tuning problem: the base design, its run, the parameters, the cost and its constraints.
struct TuningSpec {
  SegmentSpec base;  ///< the parameters below override it
  SimulationOptions simulation{.t_end = 10.0,
                               .dt = 0.02,
                               .scheme = TimeScheme::automatic,
                               .output_interval = 0.05,
                               .shape_times = {},
                               .max_steps = SimulationOptions{}.max_steps,
                               .stop = {},
                               .law = {}};
  std::vector<Parameter> parameters;  ///< the design parameters (tunable_parameters()) and their bounds
  TuningWeights weights;
  TuningConstraints constraints;
  RobustMode robust = RobustMode::nominal;
  std::vector<std::array<double, 3>> perturbations;  ///< scale factors (> 0) of (a, b, c) of the true plant
  int N = 32;  ///< replaces base.N
  /// The modal evaluation (simulation.scheme = auto or modal, when it applies: modal.hpp); its
  /// tau_interval is simulation.output_interval.
  ModalOptions modal{};
  int spectrum_N = 12;  ///< finite differences
  /// Also the threads of tune_multistart's starts; the results do not depend on it.
  int threads = 0;
  /// The perturbed plants of a robust cost also over these processes (parallel.hpp); every process
  /// gets the same evaluation. Not used by tune_multistart, whose starts are the parallel part.
  ProcessGroup processes;
  TuningObjective objective = TuningObjective::cost;
  RobustnessOptions robustness{};
  double box = 0.1;

  /// Its own fields (fields.hpp); the members with tables (simulation, weights, constraints,
  /// modal, robustness) have their own.
  static const FieldTable<TuningSpec>& fields() {
    using S = TuningSpec;
    static const FieldTable<S> table = {
        field("robust", &S::robust, "", "robust objective over the perturbed plants"),
        field("objective", &S::objective, "",
              "cost (closed-loop cost), radius (maximise the robust radius), box_abscissa (worst abscissa over "
              "the box)"),
        field("box", &S::box, Range::open(0, 1), "", "box_abscissa: half-width of the box of plants"),
        field("N", &S::N, Range::count(4, 4096), "", "grid of the tuning simulations"),
        field("spectrum_N", &S::spectrum_N, Range::count(4, 400), "", "grid of the abscissa constraint"),
        field("threads", &S::threads, Range::count(0, 4096), "",
              "threads for the perturbed plants of a robust cost (0 = all cores)"),
    };
    return table;
  }
  /// The members with tables of their own (fields.hpp).
  static constexpr auto parts() {
    using S = TuningSpec;
    return std::tuple{part("base", &S::base, "the start design"),
                      part("simulation", &S::simulation, "the run each evaluation simulates"),
                      part("weights", &S::weights, "the cost's weights"),
                      part("constraints", &S::constraints, "the constraints"),
                      part("modal", &S::modal, "the modal evaluation"),
                      part("robustness", &S::robustness, "radius and box_abscissa: the search and its grid")};
  }
  static constexpr const char* type_name = "TuningSpec";  ///< as messages name the type
  /// Throws std::invalid_argument (FieldError for a field's rule) naming the field by its path
  /// under `prefix` ("tuning.N", "tuning.simulation.t_end", "tuning.weights.effort").
  void validate(const std::string& prefix = "tuning") const;
  /// This spec with its work on this process alone (no process group, here or in `robustness`)
  /// and `threads` threads.
  [[nodiscard]] TuningSpec on_this_process(int threads) const;
};

/// The design parameters `tune` can free: the rows of ObserverTarget's and ControllerSpec's tables
/// marked tunable (fields.hpp), named by the segment's member ("observer.cbar", "controller.damping").
struct TunableParameter {
  std::string name;                               ///< "observer.cbar", ...
  std::function<double(const SegmentSpec&)> get;  ///< its value in a segment
  std::function<void(SegmentSpec&, double)> set;  ///< sets it in a segment
};
/// Every tunable parameter, in table order.
const std::vector<TunableParameter>& tunable_parameter_table();
/// Their names, in table order.
std::vector<std::string> tunable_parameters();
/// The value of a tunable parameter in a segment; throws std::invalid_argument for an unknown name.
double parameter_value(const SegmentSpec& spec, const std::string& name);
/// `base` with each params[i] set to x[i] (x holds one value per parameter, free or fixed). Throws
/// std::invalid_argument for an unknown name.
SegmentSpec apply_parameters(const SegmentSpec& base, const std::vector<Parameter>& params,
                             const std::vector<double>& x);
/// The objective + 3 constraints (tau, condition number, abscissa) of a TuningSpec.
Objective tuning_objective(const TuningSpec& spec);
/// The same evaluation of one design (spec.parameters are ignored; the design is `design`, its grid
/// replaced by spec.N): the objective, its terms and the constraints, as tuning_objective gives them.
Evaluation evaluate_design(const TuningSpec& spec, const SegmentSpec& design);

/// What tune() returns: the optimisation, the start and best evaluations, the best design.
struct TuningResult {
  OptimizationResult optimization;  ///< its status and message are the outcome
  [[nodiscard]] bool ok() const { return optimization.ok(); }  ///< optimization.ok()
  Evaluation start;
  Evaluation best;
  SegmentSpec best_spec;
  std::vector<double> best_x;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = TuningResult;
    return std::tuple{
      member("start", &R::start, "", "re-simulated at the start point"),
      member("best", &R::best, "", "re-simulated at the best point"),
      member("best_spec", &R::best_spec, "", "the base design with the best parameters"),
      member("best_x", &R::best_x, "", "the best parameters, in spec.parameters' order")};
  }
};
/// Minimises spec's objective over its free parameters with NLopt (options.algorithm), subject to
/// the constraints; the start and the best point re-simulated. The outcome is
/// result.optimization.status (success, maxeval_reached, maxtime_reached, ...).
TuningResult tune(const TuningSpec& spec, const OptimizerOptions& options, const Progress& progress = {});

/// Multistart: start 0 is the parameters' configured start; start k > 0 draws each free parameter
/// uniformly in its bounds from (seed, k) alone, so that any subset of the starts can run anywhere
/// (threads, MPI ranks, a resumed run) and give the same points.
std::vector<double> multistart_point(const std::vector<Parameter>& params, unsigned long long seed, int k);
/// tune() from start k, the optimizer's seed options.seed + k.
TuningResult tune_from(const TuningSpec& spec, const OptimizerOptions& options, int k);
/// What tune_multistart() returns: every start's result and the best start.
struct MultistartResult {
  std::vector<TuningResult> starts;
  int best = -1;
  [[nodiscard]] bool ok() const { return best >= 0; }  ///< a feasible start exists
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = MultistartResult;
    return std::tuple{
      member("starts", &R::starts, "", "start k's result at index k"),
      member("best", &R::best, "", "the feasible start with the lowest objective (-1: none); ties: the first")};
  }
};
/// Index of the best of several results, as MultistartResult::best.
int best_start(const std::vector<double>& objectives, const std::vector<bool>& feasible);
/// `starts` runs of tune_from on spec.threads threads (each run's own evaluations serial); the
/// result does not depend on the thread count.
MultistartResult tune_multistart(const TuningSpec& spec, const OptimizerOptions& options, int starts);

}  // namespace hyperarm
