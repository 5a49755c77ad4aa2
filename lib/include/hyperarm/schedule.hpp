/// @file
/// hyperarm/schedule.hpp — a design scheduled along a path of set points (MATH.md §15): designs
/// about the nonlinear equilibria at the path's points (controller.linearise = equilibrium), the
/// loop between two of them interpolated linearly in the set point, and the set point ramped along
/// the path at a rate the slow-variation rule bounds.
///
/// Example (examples/headers/schedule.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec spec = hyperarm::default_scenario();
///   spec.plant.c = 1.0;  // a segment whose principal branch reaches 1 rad
///   spec.space = hyperarm::SpaceScheme::spectral;
///   spec.N = 16;
///   spec.rod.model = hyperarm::PlantModel::sine_gordon;
///   spec.initial_shape = {};  // straight, at rest
///   hyperarm::ScheduleSpec path{.tips = {0.0, 0.25, 0.5}, .rate = 0.02};
///   const hyperarm::ScheduledRun run = hyperarm::run_schedule(spec, path, {.t_end = 40.0, .dt = 0.01});
///   // run.max_lag: the tip's largest distance behind the moving set point
/// @endcode
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/members.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// A path of set points and how fast the set point moves along it.
struct ScheduleSpec {
  std::vector<double> tips{0.0, 0.025, 0.05, 0.075};
  std::vector<double> base_angles;
  double rate = 2e-4;
  double lag = 0.01;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<ScheduleSpec>& fields() {
    using S = ScheduleSpec;
    static const FieldTable<S> table = {
        field("tips", &S::tips, "rad",
              "the path's set points, monotone, each on the principal branch: a design at each"),
        field("base_angles", &S::base_angles, "rad",
              "in place of tips when given: the path's base angles q_r(0), monotone, a design at the "
              "equilibrium "
              "of each; the path follows the equilibria through the folds, where the tip turns back"),
        field("rate", &S::rate, Range::positive(), "rad/s",
              "how fast the path's parameter (the set point, or the base angle) moves from the first to the "
              "last"),
        field("lag", &S::lag, Range::positive(), "rad",
              "the tip lag the slow-variation rule allows: rate <= decay rate x lag / sensitivity"),
    };
    return table;
  }
  static constexpr const char* type_name = "ScheduleSpec";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule (fewer than two set
  /// points, a path that is not monotone, a tip that is not finite), of base_angles when given
  /// (and a base angle outside (-10, 10) rad, named with its index).
  void validate(const std::string& prefix = "schedule") const;
  /// The path's parameter at the designs: base_angles when given, else tips.
  [[nodiscard]] const std::vector<double>& points() const { return base_angles.empty() ? tips : base_angles; }
  /// True when the path is by the base angle.
  [[nodiscard]] bool by_base_angle() const { return !base_angles.empty(); }
};

/// A scheduled run (run_schedule). Its outcome (status.hpp): success; unverified when the rate
/// exceeds the slow-variation rule (the run is kept, not vouched for; the message names
/// schedule.rate and the rule's rate); no_solution when a set point of the path has no equilibrium
/// on the principal branch (the message names it; a path by the base angle has one at each point);
/// diverged when the state is lost.
struct ScheduledRun : Outcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();  ///< not computed
  double rule_rate = nan;
  double sensitivity = nan;
  double interpolation_error = nan;
  double max_lag = nan;
  double final_tip_error = nan;
  double ramp_time = nan;
  std::vector<double> t;
  std::vector<double> parameter;
  std::vector<double> set_point;
  std::vector<double> tip;
  std::vector<double> tau;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ScheduledRun;
    return std::tuple{
        member("rule_rate", &R::rule_rate, "rad/s",
               "the slow-variation rule's largest rate: decay rate x lag / sensitivity"),
        member(
            "sensitivity", &R::sensitivity, "",
            "max over the path and s of |d q_r(s) / d parameter| (differences between neighbouring designs; "
            "the parameter is the set point or the base angle)"),
        member("interpolation_error", &R::interpolation_error, "",
               "max over the path's intervals of |K_mid - (K_left + K_right) / 2| / |K_mid|: the law's gains "
               "interpolated at each interval's middle against the design there"),
        member("max_lag", &R::max_lag, "rad", "max |q(t, l) - set point(t)| from the first set point on"),
        member("final_tip_error", &R::final_tip_error, "rad", "q(t_end, l) - the last set point"),
        member("ramp_time", &R::ramp_time, "s", "the time the parameter takes along the path"),
        member("t", &R::t, "s", "the recorded times (every output_interval)"),
        member("parameter", &R::parameter, "rad",
               "the path's parameter at t (the set point, or the base angle)"),
        member("set_point", &R::set_point, "rad",
               "the tip's set point at t (by the base angle: the designs' tips interpolated linearly)"),
        member("tip", &R::tip, "rad", "q(t, l)"),
        member("tau", &R::tau, "N m", "the torque at t")};
  }
};

/// The spec's segment run along `path`: a design linearised about the equilibrium at each of
/// path.points() (spec.controller.linearise is set to equilibrium; by the base angle, the
/// equilibrium_at_base of each, designed on its branch through controller.branch), the loop's matrix,
/// forcing and load interpolated linearly in the path's parameter between neighbouring designs (the
/// plant's own rows and load then add up to its exact c sin q), the parameter ramped from the first
/// point at path.rate to the last and held there, stepped by Crank–Nicolson with the matrix at each
/// step's middle. Throws FieldError for an invalid spec, path or options (naming the field).
ScheduledRun run_schedule(const SegmentSpec& spec, const ScheduleSpec& path, const SimulationOptions& options);

/// The scheduled design as one discrete-time controller for the arm (MATH.md §15): each design of
/// the path exported at full order in the observer's own states (q^, q^_t at the export grid's
/// nodes; with foh, then the last readings), which every design shares, so that the controller
/// between two designs is their recursions blended linearly in the path's parameter p, which the
/// caller passes at every sample with the readings. Design i's recursion in the shared states
/// w = x + e_i (x its deviation state, e_i its equilibrium's states):
///
///     tau_i = C_i (w - e_i) + D_i (u - u_ref_i) + tau_ref_i
///     w'_i  = A_i (w - e_i) + B_i [u - u_ref_i; applied - tau_ref_i] + e_i
///
/// and the controller's torque and next state are (1 - lambda) of design k's and lambda of k + 1's,
/// p = (1 - lambda) p_k + lambda p_{k+1}, p clamped to the path. Its outcome (status.hpp): success,
/// or the first design's failure (its message names the path's point).
struct ScheduledController : Outcome {
  ExportOptions options;
  std::vector<double> points;
  std::vector<double> tips;
  std::vector<DiscreteController> designs;
  std::vector<Eigen::VectorXd> equilibria;
  std::vector<double> spectral_radii;
  double tau_max = 0.0;
  [[nodiscard]] int inputs() const { return designs.empty() ? 0 : designs.front().inputs(); }  ///< 2 or 3
  [[nodiscard]] int order() const { return designs.empty() ? 0 : designs.front().order(); }    ///< w's size
  /// The numbers the generated code stores as constants (every design's A, B, C, D, u_ref, tau_ref,
  /// x0, x0_input and equilibrium; the path's points).
  [[nodiscard]] long long constants() const;
  /// The design interval of p (clamped to the path) and the weight lambda of its right end.
  [[nodiscard]] std::pair<std::size_t, double> locate(double p) const;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ScheduledController;
    return std::tuple{
        member("options", &R::options, "", "what was asked (export.*; order 0: every state)"),
        member("points", &R::points, "rad",
               "the path's parameter at the designs (the set points, or the base angles)"),
        member("tips", &R::tips, "rad", "the designs' tip set points"),
        member("designs", &R::designs, "",
               "each point's design exported in the observer's own states (DiscreteController, deviations "
               "from its equilibrium)"),
        member("equilibria", &R::equilibria, "",
               "e_i: design i's equilibrium in the shared states (its observer_equilibrium; with foh, then "
               "u_ref)"),
        member("spectral_radii", &R::spectral_radii, "",
               "each design's sampled loop with its own plant, frozen at its point (sampled_radius; < 1: "
               "stable)"),
        member("tau_max", &R::tau_max, "N m", "the actuator's saturation (actuator.tau_max)")};
  }
};

/// The spec's design scheduled along `path` (the designs of run_schedule) exported with `options`
/// (a scheduled controller keeps every state: options.order must be 0). Throws FieldError for an
/// invalid spec, path or options (naming the field); a design that fails or cannot be exported is
/// the returned status.
ScheduledController export_schedule(const SegmentSpec& spec, const ScheduleSpec& path,
                                    const ExportOptions& options);

/// The scheduled controller's recursion, sample by sample, as the generated C's step runs it (see
/// ScheduledController; the readings and p not finite: not taken, the torque held, as ControllerState).
class ScheduledControllerState {
 public:
  /// Throws std::invalid_argument for a controller that was not exported.
  explicit ScheduledControllerState(const ScheduledController& controller);
  /// Back to the initial state (the observer's initial guess, taken at the first sample's p).
  void reset();
  /// One sample: the readings u[inputs()] and the path's parameter p in, the torque out.
  double step(const double* u, double p);
  [[nodiscard]] const Eigen::VectorXd& state() const { return w_; }           ///< w after the last step
  [[nodiscard]] long long rejected() const { return rejected_; }              ///< samples not taken
  [[nodiscard]] const ScheduledController& controller() const { return c_; }  ///< the controller stepped

 private:
  ScheduledController c_;
  Eigen::VectorXd w_;
  double pending_ = 0.0, last_ = 0.0;
  bool started_ = false;
  long long rejected_ = 0;
};

/// The scheduled controller as C99 (as generate_c): `<name>_step(c, u, p, &tau)` takes the path's
/// parameter p with the readings; the macros add `<NAME>_POINTS`. Throws std::invalid_argument as
/// generate_c.
GeneratedCode generate_c(const ScheduledController& controller, const std::string& provenance = "",
                         const std::string& name = "hyperarm_scheduled");

/// One sample of a scheduled controller on the arm (the generated code's step, for instance).
using ScheduledStep = std::function<double(const double* u, double p)>;

/// The verdict of check_schedule(): the scheduled controller at its period on the spec's plant,
/// the path's parameter ramped as run_schedule ramps it, beside run_schedule's continuous loop.
struct ScheduleCheck : Outcome {
  bool passed = false;
  std::string shortfall;
  double tolerance = 0.0;
  int samples = 0;
  double tip_travel = 0.0;
  double tip_error = 0.0;
  double relative_tip_error = 0.0;
  double max_lag = 0.0;
  double continuous_max_lag = 0.0;
  double final_tip_error = 0.0;
  double code_error = 0.0;
  std::vector<double> t;
  std::vector<double> tip;
  std::vector<double> continuous_tip;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ScheduleCheck;
    return std::tuple{
        member("passed", &R::passed, "", "every agreement within its tolerance"),
        member("shortfall", &R::shortfall, "", "what missed, '; '-separated (empty when passed)"),
        member("tolerance", &R::tolerance, "", "on relative_tip_error, and on final_tip_error / tip_travel"),
        member("samples", &R::samples, "", "the controller's samples in the run"),
        member("tip_travel", &R::tip_travel, "rad", "|the last design's tip - the first's|: the path's span"),
        member("tip_error", &R::tip_error, "rad", "max over the run of |tip - continuous_tip|"),
        member("relative_tip_error", &R::relative_tip_error, "", "tip_error / tip_travel"),
        member("max_lag", &R::max_lag, "rad", "the sampled loop's largest |tip - set point|"),
        member("continuous_max_lag", &R::continuous_max_lag, "rad", "run_schedule's max_lag"),
        member("final_tip_error", &R::final_tip_error, "rad",
               "the sampled loop's tip at the end - the last tip"),
        member("code_error", &R::code_error, "N m",
               "max |the step's torque - ScheduledControllerState's| (0 without a step)"),
        member("t", &R::t, "s", "run_schedule's recorded times"),
        member("tip", &R::tip, "rad", "the sampled loop's tip at t"),
        member("continuous_tip", &R::continuous_tip, "rad", "run_schedule's tip at t")};
  }
};

/// The scheduled controller `c` (run by `step` when given, the generated code, beside
/// ScheduledControllerState) at its period on the spec's plant (its grid and model: the sine-Gordon
/// plant is stepped as ArmSimulation steps it, the torque held over each period), from the spec's
/// initial state, the path's parameter at each sample where run_schedule's ramp has it, beside
/// run_schedule(spec, path, options). Passes when the tip stays within tolerance x tip_travel of
/// the continuous loop's, ends within that of the last set point, and the step's torque is within
/// 1e-9 (1e-3 in float32) of the recursion's, relative to the torque's excursion. Throws FieldError
/// as run_schedule; a failed or diverged run is the status.
ScheduleCheck check_schedule(const SegmentSpec& spec, const ScheduleSpec& path, const ScheduledController& c,
                             const SimulationOptions& options, const ScheduledStep& step = {},
                             double tolerance = check_tolerance);

}  // namespace hyperarm
