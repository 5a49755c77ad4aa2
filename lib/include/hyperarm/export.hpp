/// @file
/// hyperarm/export.hpp — a segment's observer and law as a discrete-time controller for the real
/// arm: what a fixed-step program that reads the sensors every T seconds and writes one torque runs.
///
/// The continuous design's observer (the loop's space grid: finite differences or the spectral
/// Galerkin loop) with the law's feedback, discretised at the sample period T for inputs held over
/// a period (zero-order hold, exactly by the matrix exponential, or Tustin), optionally reduced to
/// its slowest modes, in deviations from the reference:
///
///     x_{k+1} = A x_k + B [u_k - u_r; tau_k - tau_r],   tau_k = sat(C x_k + D (u_k - u_r) + tau_r)
///
/// u = (y0, yl) or (y0, yl, dyl/dt) where the observer injects the tip rate (observer.damping > 0);
/// the last column of B is the torque the actuator applied (after saturation), so that the observer
/// sees what the arm received. Without saturation and delay, x_{k+1} = (A + b_tau C) x_k + ...
/// With a one-sample computation delay the torque computed at sample k is applied at k + 1.
///
/// Example (examples/headers/export.cpp, compiled and run by the tests):
/// @code
///   const hyperarm::ClosedLoop loop(hyperarm::default_scenario());
///   const hyperarm::DiscreteController c = hyperarm::export_controller(loop, {.sample_period = 1e-3});
///   if (!c.ok()) throw std::runtime_error(c.message);
///   const double rho = hyperarm::sampled_radius(loop, c);          // < 1: the sampled loop is stable
///   const hyperarm::GeneratedCode code = hyperarm::generate_c(c);  // hyperarm_controller.h and .c
/// @endcode
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <vector>
#include <string>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/rod.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// How the observer is discretised for inputs held over a period.
enum class Discretization {
  zoh,     ///< exact for held inputs: A = e^{M T}, B = int_0^T e^{M s} ds B_c (matrix exponential)
  tustin,  ///< the trapezoid (Crank–Nicolson with one step per period, as ArmSimulation steps)
  foh,     ///< exact for sensors linear between samples (first-order hold) and the torque held
};
/// The names of Discretization's values.
template <>
struct EnumNames<Discretization> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Discretization::zoh, "zoh"},
                                    std::pair{Discretization::tustin, "tustin"},
                                    std::pair{Discretization::foh, "foh"}};
};

/// The arithmetic of the generated code.
enum class Precision { float64, float32 };
/// The names of Precision's values.
template <>
struct EnumNames<Precision> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Precision::float64, "double"},
                                    std::pair{Precision::float32, "float"}};
};

/// What is exported: the sample period, the controller's order, the discretisation, the delay and
/// the arithmetic of the generated code.
struct ExportOptions {
  double sample_period = 1e-3;
  /// The observer of degree d has 2 (d + 1) states; 0 puts it on the loop's own grid
  /// (simulation.space, simulation.N).
  int degree = 12;
  int order = 0;  ///< the slowest modes, |s| smallest
  Discretization method = Discretization::foh;
  int delay_samples = 0;
  Precision precision = Precision::float64;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<ExportOptions>& fields() {
    using S = ExportOptions;
    static const FieldTable<S> table = {
        field("sample_period", &S::sample_period, Range::positive(), "s",
              "T: the controller's sample period"),
        field("degree", &S::degree, Range::count(0, 400), "",
              "the observer exported: on the spectral Galerkin grid of this degree (>= 4); 0 = "
              "simulation.space "
              "and N"),
        field("order", &S::order, Range::count(0, 100000), "",
              "observer states kept (its slowest modes); 0 = all of them"),
        field("method", &S::method, "",
              "foh (the sensors linear between samples, the torque the design's over the period; second "
              "order in "
              "T), zoh (held readings) or tustin"),
        field("delay_samples", &S::delay_samples, Range::count(0, 1), "",
              "1: the torque computed at a sample is applied at the next"),
        field("precision", &S::precision, "", "the generated code's arithmetic: double or float"),
    };
    return table;
  }
  static constexpr const char* type_name = "ExportOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for a violated rule.
  void validate(const std::string& prefix = "export") const;
};

/// A discrete-time controller (see the file's comment). Its status is not success, with a message,
/// when the law reads the true state (state feedback: no controller on the arm has it), when the
/// order exceeds the observer's states, or when the discretisation fails.
/// Its outcome (status.hpp): success, or why not (see above).
struct DiscreteController : Outcome {
  ExportOptions options;
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  Eigen::RowVectorXd C;
  Eigen::RowVectorXd D;
  Eigen::VectorXd u_ref;
  double tau_ref = 0.0;
  double tau_max = 0.0;
  Eigen::VectorXd x0;
  int full_order = 0;
  double dropped = 0.0;
  Eigen::MatrixXd observer_map;
  Eigen::VectorXd observer_equilibrium;
  Eigen::MatrixXd observer_input;
  Eigen::MatrixXd x0_input;
  [[nodiscard]] int inputs() const { return static_cast<int>(D.size()); }  ///< 2 or 3 sensors
  [[nodiscard]] int order() const { return static_cast<int>(A.rows()); }   ///< the state's size
  /// A is block diagonal in 1 x 1 and 2 x 2 blocks (the modes' real form): the generated code
  /// stores and multiplies its three diagonals only.
  [[nodiscard]] bool banded() const;
  /// The numbers the generated code stores as constants (A, or its diagonals; B, C, D, x0, the first
  /// sample's x0_input where it is not zero, u_ref, tau_ref, tau_max).
  [[nodiscard]] long long constants() const;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = DiscreteController;
    return std::tuple{
        member("options", &R::options, "", "what was asked"),
        member("A", &R::A, "", "order x order"),
        member("B", &R::B, "", "order x (inputs + 1): the sensors' deviations, then the applied torque's"),
        member("C", &R::C, "", "1 x order"),
        member("D", &R::D, "", "1 x inputs"),
        member("u_ref", &R::u_ref, "", "the sensors at the reference (y0, yl[, 0])"),
        member("tau_ref", &R::tau_ref, "",
               "the torque at the controller's equilibrium (the reference's, discretised)"),
        member("tau_max", &R::tau_max, "", "the actuator's saturation (actuator.tau_max)"),
        member("x0", &R::x0, "", "the state at reset: the observer's initial guess, reduced"),
        member("full_order", &R::full_order, "", "the observer's states before the reduction"),
        member("dropped", &R::dropped, "1/s",
               "the slowest mode left out: its |s| = |log z| / T (0 when none)"),
        member("observer_map", &R::observer_map, "",
               "the observer's states (q^, q^_t at the design's nodes) from the controller's: observer_map x "
               "+ observer_equilibrium (the identity at full order; the kept modes' vectors)"),
        member("observer_equilibrium", &R::observer_equilibrium, "",
               "the observer's states at the controller's equilibrium"),
        member("observer_input", &R::observer_input, "",
               "foh: the observer's states are observer_map x + observer_input (u - u_ref) + "
               "observer_equilibrium (zero otherwise)"),
        member("x0_input", &R::x0_input, "",
               "foh: the state at the first sample is x0 - x0_input (u_0 - u_ref) (zero otherwise)")};
  }
};

/// The exported controller's recursion, sample by sample, as the generated C's step runs it:
/// du = u - u_ref; at the first sample x -= x0_input du (foh); tau = sat(C x + D du + tau_ref);
/// the torque applied is tau, or with one sample of delay the previous sample's; x = A x + B (du,
/// applied - tau_ref). A reading that is not finite (NaN or +-inf) is not taken: the torque of the
/// previous sample is held (sat(tau_ref) before the first), the state is kept, and rejected()
/// counts it, as the generated code's step does (returning 1, counting in its `rejected`).
class ControllerState {
 public:
  /// Throws std::invalid_argument for a controller that was not exported. At its reset state.
  explicit ControllerState(const DiscreteController& controller);
  /// Back to the initial state x0 (the pending and the held torque sat(tau_ref)).
  void reset();
  /// One sample: the readings u[inputs()] in, the torque to apply until the next sample out.
  double step(const double* u);
  [[nodiscard]] const Eigen::VectorXd& state() const { return x_; }  ///< x, after the last step
  /// The torque the law computed at the last step taken (saturated; before the delay).
  [[nodiscard]] double computed() const { return computed_; }
  [[nodiscard]] long long rejected() const { return rejected_; }  ///< samples whose readings were not finite
  [[nodiscard]] const DiscreteController& controller() const { return c_; }  ///< the controller stepped

 private:
  [[nodiscard]] double saturate(double tau) const;
  DiscreteController c_;
  Eigen::VectorXd x_;
  double pending_ = 0.0, last_ = 0.0, computed_ = 0.0;
  bool started_ = false;
  long long rejected_ = 0;
};

/// The design of `loop` as a discrete-time controller at options.sample_period. Throws
/// std::invalid_argument (FieldError) for invalid options; a design that cannot be exported is the
/// returned status.
DiscreteController export_controller(const ClosedLoop& loop, const ExportOptions& options);

/// The spectral radius of the sampled closed loop: `plant`'s finite-difference (or spectral) plant
/// discretised exactly at the controller's period (sampler and zero-order hold), in feedback with
/// the controller (linear, no saturation; with its delay). Below 1: the sampled loop is stable.
/// `plant` defaults to the design's own loop (its grid and true plant). NaN when the sampled
/// loop's matrices are not finite (the plant grows past double's range over one period) or their
/// eigenvalues fail: no radius, and no comparison with 1 holds.
double sampled_radius(const ClosedLoop& loop, const DiscreteController& controller,
                      const ClosedLoop* plant = nullptr);

/// log(rho) / T of the sampled loop with `plant`'s plant (sampled_radius): the discrete
/// counterpart of the closed loop's spectral abscissa (negative: the sampled loop decays at that rate).
double sampled_abscissa(const DiscreteController& controller, const ClosedLoop& plant);

/// The robustness of the exported controller: `design`'s analysis (robustness.hpp: the radius, the
/// margins, the map) with each scaled plant's sampled loop under `controller` (sampled_abscissa)
/// in place of the continuous closed loop's spectrum. The plants live on the options' grid.
RobustnessAnalysis sampled_robustness(const SegmentSpec& design, const DiscreteController& controller,
                                      const RobustnessOptions& options);

/// One sample of a controller on the arm: the readings u = (y0, yl[, dyl/dt]) in, the torque
/// applied until the next sample out (the generated code's step, for instance).
using ControllerStep = std::function<double(const double* u)>;

/// The exported controller in closed loop with a plant, beside the continuous design on the same
/// plant, at every sample t_k = k T (see run_controller).
/// Its outcome (status.hpp): success, or why not.
struct ControllerRun : Outcome {
  std::vector<double> t;
  /// The exported controller's loop: ||q - q^|| at the design's nodes, the plant's q interpolated there.
  std::vector<double> tip;
  std::vector<double> tau;
  std::vector<double> observer_error;
  /// The continuous design's loop: its observer and law, sensing continuously, on the same plant.
  std::vector<double> design_tip;
  std::vector<double> design_tau;
  std::vector<double> design_observer_error;
  double tip_error = 0.0;
  double tip_scale = 0.0;
  double tau_error = 0.0;
  double tau_rms_error = 0.0;
  double tau_scale = 0.0;
  double observer_error_gap = 0.0;
  double observer_error_rms_gap = 0.0;
  double observer_error_scale = 0.0;
  double code_error = 0.0;
  bool saturated = false;
  /// tip_error / tip_scale: the tip angle's agreement relative to the step.
  [[nodiscard]] double relative_tip_error() const {
    return tip_scale > 0.0 ? tip_error / tip_scale : tip_error;
  }
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ControllerRun;
    return std::tuple{
        member("t", &R::t, "s", "the samples k T"),
        member("tip", &R::tip, "", "the exported controller's loop: the tip angle q(t_k, l)"),
        member("tau", &R::tau, "", "the exported controller's loop: the applied torque"),
        member("observer_error", &R::observer_error, "", "the exported controller's loop: ||q - q^||"),
        member("design_tip", &R::design_tip, "", "the continuous design's loop: the tip angle"),
        member("design_tau", &R::design_tau, "", "the continuous design's loop: the torque"),
        member("design_observer_error", &R::design_observer_error, "",
               "the continuous design's loop: ||q - q^||"),
        member("tip_error", &R::tip_error, "", "max_k |tip - design_tip|"),
        member("tip_scale", &R::tip_scale, "",
               "max_k |design_tip - q^r(l)|: the design's largest tip error (the step)"),
        member("tau_error", &R::tau_error, "",
               "max_k |tau_k - (design_tau_k + design_tau_{k+1}) / 2|: held against the design's mean"),
        member("tau_rms_error", &R::tau_rms_error, "", "the same differences' root mean square over the run"),
        member("tau_scale", &R::tau_scale, "", "max_k |design_tau - tau_r|"),
        member("observer_error_gap", &R::observer_error_gap, "",
               "max_k of the difference of the two ||q - q^||"),
        member("observer_error_rms_gap", &R::observer_error_rms_gap, "",
               "the same differences' root mean square over the run"),
        member("observer_error_scale", &R::observer_error_scale, "", "max_k of the design's ||q - q^||"),
        member("code_error", &R::code_error, "",
               "max_k |the step's torque - the exported matrices' recursion's| (0 without a step)"),
        member("saturated", &R::saturated, "", "the exported controller's torque reached actuator.tau_max")};
  }
};

/// The exported controller `c` at its period in closed loop with `plant`'s plant (its grid,
/// discretised exactly for the held torque: a sampler and a zero-order hold; its initial shape) over
/// [0, t_end], beside `loop`'s continuous design (its observer on its grid and its law, sensing
/// continuously, linear) on the same plant, discretised exactly too, so that the two differ only by
/// the sampling, the delay, the reduction and the arithmetic. `step` is the controller that runs (the
/// generated code); without it the exported matrices' recursion runs (always evaluated, with the
/// torque the arm receives: code_error compares the two). Throws std::invalid_argument for a
/// controller that was not exported, a failed plant, a different length or t_end <= 0; `stop`
/// returning true ends the run (status failed).
ControllerRun run_controller(const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop& plant,
                             double t_end, const ControllerStep& step = {},
                             const std::function<bool()>& stop = {});

/// The verdict of check_controller(): the exported controller beside the continuous design on a
/// plant finer than the design's grid. Its outcome (status.hpp): success when the run completed
/// (then `passed` says whether every agreement is within the tolerance, `shortfall` why not), or
/// the run's failure; its time is the run's.
struct ControllerCheck : Outcome {
  bool passed = false;
  std::string shortfall;
  std::string plant;
  double t_end = 0.0;
  int samples = 0;
  double tolerance = 0.0;
  double tip_error = 0.0;
  double tip_step = 0.0;
  double relative_tip_error = 0.0;
  double torque_error = 0.0;
  double torque_rms_error = 0.0;
  double torque_excursion = 0.0;
  double relative_torque_error = 0.0;
  double observer_error_gap = 0.0;
  double observer_error_rms_gap = 0.0;
  double relative_observer_error_gap = 0.0;
  double code_error = 0.0;
  bool saturated = false;
  std::string nonlinear_plant;
  double nonlinear_final_tip = 0.0;
  double linear_final_tip = 0.0;
  double nonlinear_tip_error = 0.0;
  double relative_nonlinear_end_gap = 0.0;
  double nonlinear_departure = 0.0;
  double nonlinear_largest_angle = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ControllerCheck;
    return std::tuple{
        member("passed", &R::passed, "", "every agreement within its tolerance, and no saturation"),
        member("shortfall", &R::shortfall, "",
               "what missed, one clause each, '; '-separated (empty when passed)"),
        member("plant", &R::plant, "", "the plant the check ran on"),
        member("t_end", &R::t_end, "s", "the run's length"),
        member("samples", &R::samples, "", "the controller's samples in the run"),
        member("tolerance", &R::tolerance, "", "on the relative tip, torque and observer-error agreements"),
        member("tip_error", &R::tip_error, "rad", "ControllerRun::tip_error"),
        member("tip_step", &R::tip_step, "rad", "ControllerRun::tip_scale"),
        member("relative_tip_error", &R::relative_tip_error, "", "tip_error / tip_step"),
        member("torque_error", &R::torque_error, "N m", "ControllerRun::tau_error"),
        member("torque_rms_error", &R::torque_rms_error, "N m", "ControllerRun::tau_rms_error"),
        member("torque_excursion", &R::torque_excursion, "N m", "ControllerRun::tau_scale"),
        member("relative_torque_error", &R::relative_torque_error, "", "torque_rms_error / torque_excursion"),
        member("observer_error_gap", &R::observer_error_gap, "", "ControllerRun::observer_error_gap"),
        member("observer_error_rms_gap", &R::observer_error_rms_gap, "",
               "ControllerRun::observer_error_rms_gap"),
        member("relative_observer_error_gap", &R::relative_observer_error_gap, "",
               "observer_error_rms_gap / the design's largest observer error"),
        member("code_error", &R::code_error, "N m", "ControllerRun::code_error"),
        member("saturated", &R::saturated, "", "the exported controller's torque reached actuator.tau_max"),
        member("nonlinear_plant", &R::nonlinear_plant, "",
               "the nonlinear plant the controller also ran on (empty for a linear plant)"),
        member("nonlinear_final_tip", &R::nonlinear_final_tip, "rad", "q(t_end, l) on the nonlinear plant"),
        member("linear_final_tip", &R::linear_final_tip, "rad",
               "q(t_end, l) on the plant linearised about the reference (the check's plant)"),
        member("nonlinear_tip_error", &R::nonlinear_tip_error, "rad",
               "nonlinear_final_tip - q^r(l), the set point"),
        member("relative_nonlinear_end_gap", &R::relative_nonlinear_end_gap, "",
               "|nonlinear_final_tip - linear_final_tip| / tip_step"),
        member("nonlinear_departure", &R::nonlinear_departure, "",
               "the largest |q(t_k, l)| difference of the two plants' runs / tip_step"),
        member("nonlinear_largest_angle", &R::nonlinear_largest_angle, "rad",
               "the largest |q(t_k, 0)|, |q(t_k, l)| on the nonlinear plant")};
  }
};

/// The check's default tolerance: on the tip angle's largest difference (relative to the step); on
/// the torque's and the observer error's root-mean-square differences over the run (relative to
/// the torque's excursion, to the observer error's largest value). Their largest differences,
/// reported too, sit in the first periods, where from an initial guess the design's torque moves
/// by tens of per cent within a few periods.
inline constexpr double check_tolerance = 1e-3;

/// The exported controller `c` (run by `step`, the generated code, when given) at its period in
/// closed loop with a finite-difference plant of max(256, 2 N) intervals (256 for a spectral
/// design) over [0, t_end], beside `loop`'s continuous design on that plant (run_controller). It
/// passes when the tip, torque and observer-error agreements are within `tolerance` (relative),
/// the step's torque within 1e-9 of the exported matrices' (1e-3 in float32), and the torque never
/// saturated. On a nonlinear plant (PlantModel::sine_gordon) the plant of that comparison is the
/// one linearised about the reference, and the controller runs on the nonlinear plant too (on the
/// same grid, Crank–Nicolson in steps of at most 10 ms with the torque held over each period,
/// ArmSimulation): the check then also requires it to end within `tolerance` of the step where it
/// ends on the linearised plant and of the set point. Throws std::invalid_argument as run_controller,
/// std::runtime_error when the fine plant's loop fails; a stopped or failed run is the status.
ControllerCheck check_controller(const ClosedLoop& loop, const DiscreteController& c, double t_end,
                                 const ControllerStep& step = {}, const std::function<bool()>& stop = {},
                                 double tolerance = check_tolerance);

/// The exported controller on the planar rod (rod.hpp): run_controller_on_rod's series and verdict.
struct RodControllerRun : Outcome {
  std::vector<double> t;
  std::vector<double> tip;
  std::vector<double> base;
  std::vector<double> tau;
  double tip_reference = 0.0;
  double final_tip_error = 0.0;
  double largest_angle = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RodControllerRun;
    return std::tuple{
        member("t", &R::t, "s", "the samples"),
        member("tip", &R::tip, "rad", "the rod's tip angle"),
        member("base", &R::base, "rad", "the rod's base angle"),
        member("tau", &R::tau, "N m", "the couple applied from the sample on"),
        member("tip_reference", &R::tip_reference, "rad", "the controller's set point for the tip, u_ref(1)"),
        member("final_tip_error", &R::final_tip_error, "rad", "|tip - tip_reference| at the last sample"),
        member("largest_angle", &R::largest_angle, "rad", "the largest |angle| at either end over the run")};
  }
};
/// The exported controller at its sample period on the rod: at every sample the rod's end angles
/// (Rod::base_angle, Rod::tip_angle with the couple held; with three inputs the tip's rate, its
/// difference over the last period) are the readings, and the couple the recursion returns
/// (ControllerState: saturated, delayed as exported) drives the rod's tip until the next sample,
/// the period stepped in `substeps` steps (RodStepper). `x` is the rod's start. Its outcome:
/// success; diverged when an end angle passes `angle_limit` (rad) or the rod's step fails (the
/// message says when, and why); the series up to there are kept.
RodControllerRun run_controller_on_rod(const DiscreteController& c, const Rod& rod, RodState x, double t_end,
                                       int substeps = 1, double angle_limit = 6.283185307179586);

/// The exported controller as C99 source: no allocation, no library (not even libm).
struct GeneratedCode {
  std::string header;  ///< `<name>.h`
  std::string source;  ///< `<name>.c` (it includes `<name>.h`)
};
/// The controller's code in its options' precision: the type `<name>` (the state), the functions
/// `<name>_init`, `<name>_reset`, `<name>_step` and the macros `<NAME>_ORDER`, `_INPUTS`,
/// `_SAMPLE_PERIOD`, `_DELAY_SAMPLES`; `provenance` goes into the files' comments. Throws
/// std::invalid_argument for a controller that was not exported or a name that is not a C identifier.
GeneratedCode generate_c(const DiscreteController& controller, const std::string& provenance = "",
                         const std::string& name = "hyperarm_controller");

}  // namespace hyperarm
