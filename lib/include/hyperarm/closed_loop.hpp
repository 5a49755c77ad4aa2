/// @file
/// hyperarm/closed_loop.hpp — plant + observer + control law of one segment as one linear operator,
/// its spectrum, and its simulation in time (MATH.md §1, §2, §6).
///
/// Semi-discretisation: second-order finite differences on s_j = j h, h = l/N, ghost nodes for the
/// boundary conditions. State x = [q, q^, q_t, q^_t] (4(N+1) values). The sensors y = (q(0), q(l))
/// are the only link from plant to observer and controller (unless the law is full-state):
///
///   x' = M_open x + B_y y + B_tau tau,     y = C x + noise,     tau = K_x x + K_y y + tau_0
///
/// With continuous sensing and no saturation the loop is linear, x' = M x + f, and the implicit
/// scheme factors I - dt/2 M once (SuiteSparse KLU). The dense parts (injection gains: two dense
/// columns; the control functional: a dense row) are kept inside the sparse matrix rather than
/// applied as a low-rank update: they add only O(N) nonzeros, the fill-reducing ordering keeps the
/// factors O(N), and one factorisation then serves every step with no extra solves
/// (bench_closed_loop), so a step costs O(N).
/// With a sampling period or saturation the inputs are held over each step (zero-order hold) and
/// only plant + observer are implicit.
///
/// Example (examples/headers/closed_loop.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec spec;       // plant, observer target, controller, reference, ...
///   spec.true_plant = spec.plant;     // the plant simulated (here: the model itself)
///   spec.N = 48;                      // grid intervals
///   hyperarm::ClosedLoop loop(spec);  // designs, the law's feedback, the operator
///   if (!loop.ok()) throw std::runtime_error(loop.message());
///   auto sim = hyperarm::simulate(loop, {.t_end = 10.0, .dt = 0.01});
///   auto eig = hyperarm::closed_loop_spectrum(loop);  // eig.spectral_abscissa = b/2 = -0.25
/// @endcode
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hyperarm/control.hpp"
#include "hyperarm/equilibrium.hpp"
#include "hyperarm/grid.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/rod.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/tapered.hpp"

namespace hyperarm {

/// What the segment regulates to: 0, a tip angle, or the reachable shape nearest a desired curve.
struct ReferenceSpec {
  bool active = false;                  ///< regulate to 0 when false
  double tip_angle = 0.0;               ///< desired q^d(l)
  std::function<double(double)> curve;  ///< optional desired curve q^d(s): projected through its tip
};

/// The two curvature sensors y0 = q(t, 0), yl = q(t, l): their noise and sampling.
struct SensorSpec {
  double noise = 0.0;          ///< Gaussian, on y0 and yl
  double sample_period = 0.0;  ///< zero-order hold of y and tau
  unsigned seed = 1;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<SensorSpec>& fields() {
    using S = SensorSpec;
    static const FieldTable<S> table = {
        field("noise", &S::noise, Range::nonnegative(), "rad/m", "std of additive sensor noise"),
        field("sample_period", &S::sample_period, Range::nonnegative(), "s",
              "sampling period (0 = continuous)"),
        field("seed", &S::seed, Range::count(0, 4294967295.0), "", "noise seed"),
    };
    return table;
  }
  static constexpr const char* type_name = "SensorSpec";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "sensors") const;
};

/// Everything that defines one segment's closed loop: the model, the design (observer target and
/// options, the law), the reference, the sensors, the actuator, the initial state, the discretisation.
struct SegmentSpec {
  PlantCoefficients plant{};  ///< of a tapered segment, the reference values
  /// The profiles along the segment (taper.hpp, MATH.md §12): uniform by default. A tapered segment
  /// is designed in its travel-time coordinate (tapered.hpp) and discretised with the profiles
  /// (conservative finite differences; the spectral loop with them inside the weak form); the true
  /// plant, when given, has the same profiles with its own reference values.
  Taper taper{};
  std::optional<PlantCoefficients> true_plant;  ///< for robustness studies; the same l
  ObserverTarget observer{};                    ///< kernels.hpp
  ObserverDesignOptions observer_options{};     ///< observer.hpp
  ControllerSpec controller{};                  ///< control.hpp
  ReferenceSpec reference{};                    ///< what the loop regulates to
  SensorSpec sensors{};
  double tau_max = std::numeric_limits<double>::infinity();  ///< the actuator's saturation
  std::function<double(double)> initial_shape;               ///< q(0, s); empty = 0
  std::function<double(double)> initial_guess;               ///< q^(0, s); empty = 0
  int N = 128;                                         ///< the spectral degree in SpaceGrid::degree_range
  SpaceScheme space = SpaceScheme::finite_difference;  ///< grid.hpp
  double viscosity = 0.0;  ///< of the vanishing viscosity eta sqrt(a) h^2 Delta_h q_t
  /// The plant simulated as a planar rod (rod.hpp; model = rod), the design unchanged: simulate()
  /// then steps the rod whose design model is the simulated plant (rod_parameters).
  RodModel rod{};

  /// Its own fields (fields.hpp: N, space, viscosity, tau_max); the members with tables have their
  /// own.
  static const FieldTable<SegmentSpec>& fields() {
    using S = SegmentSpec;
    static const FieldTable<S> table = {
        field("N", &S::N, Range::count(4, 100000), "",
              "spatial intervals (finite_difference) or degree (spectral)"),
        field("space", &S::space, "",
              "space: finite_difference (second order) or spectral (Legendre-Gauss-Lobatto)"),
        field("viscosity", &S::viscosity, Range::nonnegative(), "", "numerical viscosity eta"),
        limit_field("tau_max", &S::tau_max, Range::positive(), "N m",
                    "torque limit |tau| <= tau_max (absent = none)"),
    };
    return table;
  }
  /// The members with tables of their own (fields.hpp).
  static constexpr auto parts() {
    using S = SegmentSpec;
    return std::tuple{
        part("plant", &S::plant, "the model the design uses"),
        part("taper", &S::taper, "the profiles along the segment"),
        part("true_plant", &S::true_plant, "the plant simulated, when it differs from the model"),
        part("observer", &S::observer, "the observer's target system"),
        part("observer_options", &S::observer_options, "how the observer is designed"),
        part("controller", &S::controller, "the control law and its target"),
        part("sensors", &S::sensors, "the sensors' noise and sampling"),
        part("rod", &S::rod, "the plant simulated as a rod (model = rod)")};
  }
  static constexpr const char* type_name = "SegmentSpec";  ///< as messages name the type
  /// Throws std::invalid_argument (FieldError for a field's rule) naming the field by its path in
  /// SegmentSpec under `prefix` ("plant.a", "observer_options.kernel.grid", "N", "tau_max"): an
  /// unstable target (b >= 0, observer.cbar >= 0 or controller.cbar >= 0 with a feedback law),
  /// tau_max <= 0, negative noise, ...
  void validate(const std::string& prefix = "") const;
};

/// The default scenario: the command line's (examples/default.toml), the tuning objective's default
/// and MATH.md's running example. The default segment tracks the tip angle 0.2 from the shape
/// q(0, s) = 0.1 + 0.2 (s/l)^2, its observer starting from 0. The numbers, which the configuration's
/// defaults also read:
struct DefaultScenario {
  static constexpr double tip_angle = 0.2;  ///< reference.tip_angle
  static constexpr double offset = 0.1;     ///< initial.offset: q(0, s) = offset + bend (s/l)^2
  static constexpr double bend = 0.2;       ///< initial.bend
  static constexpr double guess = 0.0;      ///< initial.guess: q^(0, s) = guess
};
/// The default segment's specification: DefaultScenario's reference and initial shape on the default
/// plant, observer and law.
SegmentSpec default_scenario();

/// What a controller on the real arm reads from one segment at a sample.
struct SegmentReading {
  double y0 = 0.0;       ///< the base sensor, q(t, 0) + noise
  double yl = 0.0;       ///< the tip sensor, q(t, l) + noise
  double yl_rate = 0.0;  ///< the tip sensor's rate q_t(t, l) (what observer.damping injects)
};

/// What a law of one's own receives at a sample: what a controller on the real arm has (the time,
/// the sensors, the observer's state), and the true state for full-state laws (state feedback,
/// diagnosis; a real arm has no such reading). Each array holds one value per node of the grid.
struct LawReading {
  double t = 0.0;                         ///< the sample's time [s]
  SegmentReading y;                       ///< the sensors
  const double* estimate = nullptr;       ///< the observer's q^(t, s_j)
  int nodes = 0;                          ///< how many values each array holds (N + 1)
  const double* estimate_rate = nullptr;  ///< the observer's q^_t(t, s_j)
  const double* state = nullptr;          ///< the true q(t, s_j)
  const double* rate = nullptr;           ///< the true q_t(t, s_j)
  /// The reading of the state x = (q, q^, q_t, q^_t) (StateLayout) at time t with the sensors y.
  static LawReading of(double t, const SegmentReading& y, const Eigen::VectorXd& x, int nodes);
};
/// A law of one's own: the torque from a reading (saturated at SegmentSpec::tau_max afterwards).
using UserLaw = std::function<double(const LawReading&)>;

/// The gravity spec's nonlinear plants carry (MATH.md §14): rod.gravity at rod.gravity_angle when
/// rod.model is sine_gordon or rod (rho_A / I_rho = rod.mass_ratio / l^2, rod_parameters), none for
/// the linear plant. A linearised design's equilibrium is held against it.
SegmentWeight segment_weight(const SegmentSpec& spec);
/// The profiles a segment's design uses (MATH.md §12, §15): spec.taper, and for a design linearised
/// about the set point's equilibrium (controller.linearise = equilibrium with a reference) the
/// foundation r(s) cos q_r(s) and, with gravity (segment_weight), the additive reaction
/// -G(s) cos(phi - q_r(s)) (Taper::reaction_fn; c may be 0), with that equilibrium. Its outcome (status.hpp): success, or the
/// equilibrium's failure (no_solution, inaccurate), the message naming controller.linearise.
struct DesignProfiles : Outcome {
  Taper taper;                                              ///< the profiles designed for
  std::shared_ptr<const NonlinearEquilibrium> equilibrium;  ///< a linearised design's (else null)
};
/// The profiles of spec's design, as DesignProfiles says.
DesignProfiles design_profiles(const SegmentSpec& spec);
/// True when spec's design takes the tapered path (travel-time coordinate, tapered.hpp): a tapered
/// segment, or a design linearised about an equilibrium.
bool designed_with_profiles(const SegmentSpec& spec);

/// The design of a tapered segment (tapered.hpp, MATH.md §12) from its spec: spec.observer with
/// spec.observer_options in the travel-time coordinate, and with `with_controller` the kernel of
/// spec.controller's target (cbar, damping), for design_profiles(spec) (a failure of those is the
/// design's status). What ClosedLoop builds for a tapered or linearised segment.
TaperedDesign design_tapered(const SegmentSpec& spec, bool with_controller = true);

/// Plant + observer + control law of one segment, semi-discrete in s: x' = M x + f with the state
/// x = (q, q^, q_t, q^_t) at the grid's nodes (StateLayout). Builds the design (observer, the law's
/// kernel) and the matrices; a failure is status() and message().
class ClosedLoop {
 public:
  /// Designs and assembles; a design failure or an invalid spec is status() and message(), not a throw.
  explicit ClosedLoop(const SegmentSpec& spec);

  ///@{
  /// The outcome of the construction: success, or the failure's status and its message.
  [[nodiscard]] Status status() const { return status_; }
  [[nodiscard]] bool ok() const { return status_ == Status::success; }
  [[nodiscard]] const std::string& message() const { return message_; }
  ///@}
  [[nodiscard]] const SegmentSpec& spec() const { return spec_; }  ///< the specification it was built from
  /// The law's description (its name and what it feeds back).
  [[nodiscard]] const ControlLaw& law() const { return control_law(spec_.controller.type); }
  /// The observer's design (a tapered segment's: in its travel-time coordinate, tapered()).
  [[nodiscard]] const ObserverDesign& observer() const { return observer_; }
  /// A tapered segment's design (map, designs in sigma, gains and law in s); null when uniform.
  [[nodiscard]] const TaperedDesign* tapered() const { return tapered_.get(); }
  /// A linearised design's equilibrium (controller.linearise = equilibrium, MATH.md §15): q_r, tau_r
  /// and its branch; null otherwise.
  [[nodiscard]] const NonlinearEquilibrium* equilibrium() const { return equilibrium_.get(); }
  /// The profiles the design and the observer use: spec().taper, with a linearised design's
  /// foundation r(s) cos q_r(s) and gravity's reaction -G(s) cos(phi - q_r(s)).
  [[nodiscard]] const Taper& design_taper() const { return design_taper_; }
  /// The backstepping law in s (empty when the law uses no kernel).
  [[nodiscard]] const BoundaryFunctional& functional() const { return functional_; }
  /// The controller's kernel kappa (empty when the law uses none).
  [[nodiscard]] const TriangleKernel& controller_kernel() const { return kappa_; }
  [[nodiscard]] int nodes() const { return spec_.N + 1; }       ///< nodes of the space grid, N + 1
  [[nodiscard]] int size() const { return 4 * (spec_.N + 1); }  ///< state variables, 4 (N + 1)
  [[nodiscard]] const std::vector<double>& grid() const { return grid_.s; }     ///< the nodes s_j
  [[nodiscard]] const std::vector<double>& weights() const { return grid_.w; }  ///< the quadrature weights
  [[nodiscard]] const SpaceGrid& space_grid() const { return grid_; }           ///< nodes, weights, scheme
  [[nodiscard]] StateLayout layout() const { return {nodes()}; }  ///< where q, q^, q_t, q^_t sit in x

  /// Linear closed loop M (continuous sensing, no saturation) and its constant forcing.
  [[nodiscard]] const SparseMatrix& matrix() const { return M_; }
  [[nodiscard]] const Eigen::VectorXd& forcing() const { return f_; }  ///< f in x' = M x + f
  /// The part of the forcing no input carries: a linearised design's observer load
  /// [c r (sin q_r - q_r cos q_r) + G (sin(phi - q_r) + q_r cos(phi - q_r))] / i on its rate rows
  /// (MATH.md §15, G gravity's, segment_weight); zero otherwise. forcing() holds it.
  [[nodiscard]] const Eigen::VectorXd& bias() const { return bias_; }
  /// True when the plant simulated is the sine-Gordon plant (plant.model = sine_gordon): its load
  /// [c_t r sin q + G sin(phi - q)] / i (G gravity's, segment_weight), of which matrix() carries the
  /// linearisation about the reference q^r and load() the rest, so that x' = M x + f + load(x)
  /// (MATH.md §15).
  [[nodiscard]] bool nonlinear() const { return load_weight_.size() > 0; }
  /// The sine-Gordon plant's load beyond matrix(): [c_t r (sin q - q cos q^r) + G (sin(phi - q) +
  /// q cos(phi - q^r))] / i on the plant's rate rows (size(); zero elsewhere, and everywhere for a
  /// linear plant).
  [[nodiscard]] Eigen::VectorXd load(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// d load / d q at the nodes: [c_t r (cos q - cos q^r) - G (cos(phi - q) - cos(phi - q^r))] / i
  /// (nodes(); empty for a linear plant).
  [[nodiscard]] Eigen::VectorXd load_slope(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// M when another plant is simulated (same design, law and grid; same l): what the robustness
  /// analysis (robustness.hpp) evaluates without designing again. Throws std::logic_error when
  /// !ok(), std::invalid_argument naming "truth.<field>" for an invalid plant.
  [[nodiscard]] SparseMatrix matrix_for(const PlantCoefficients& truth) const;
  /// This loop with another plant simulated (same design, law, grid and l; the matrices assembled
  /// again, nothing designed again): a true plant per episode for domain randomisation. Throws as
  /// matrix_for.
  [[nodiscard]] ClosedLoop with_truth(const PlantCoefficients& truth) const;
  /// Plant + observer with y and tau as inputs.
  [[nodiscard]] const SparseMatrix& open_matrix() const { return Mopen_; }
  [[nodiscard]] const Eigen::MatrixXd& input_y() const { return By_; }      ///< B_y, size() x 2
  [[nodiscard]] const Eigen::VectorXd& input_tau() const { return Btau_; }  ///< B_tau, size()
  /// The law: tau = K_x x + K_y y + tau_0.
  ///@{
  /// The law: tau = K_x x + K_y y + tau_0 (law_x() = K_x, law_y() = K_y, law_offset() = tau_0).
  [[nodiscard]] const Eigen::RowVectorXd& law_x() const { return feedback_.Kx; }
  [[nodiscard]] const Eigen::RowVector2d& law_y() const { return feedback_.Ky; }
  [[nodiscard]] double law_offset() const { return feedback_.tau0; }
  ///@}
  /// The law's torque on the state x and the readings y0, yl, saturated at SegmentSpec::tau_max.
  [[nodiscard]] double law_torque(const Eigen::Ref<const Eigen::VectorXd>& x, double y0, double yl) const;
  /// The built-in law as a law of one's own, law(reading) = K_x x + K_y y + tau_0 on the reading's
  /// arrays (not saturated), to be wrapped by one's own rules (a saturation, a dead zone, a gain
  /// schedule); it holds a copy of the feedback, so it outlives the loop. The state feedback law
  /// reads the reading's true state, the output feedback law its estimate.
  [[nodiscard]] UserLaw builtin_law() const;

  /// Reference: q^r at the nodes, the steady torque, and ||q^d - q^r|| when a curve was asked for.
  ///@{
  /// The reference: q^r at the nodes (reference()), the steady torque tau_r (reference_torque()),
  /// and ||q^d - q^r|| when a curve was asked for (projection_error(); 0 otherwise).
  [[nodiscard]] const Eigen::VectorXd& reference() const { return qr_; }
  [[nodiscard]] double reference_torque() const { return tau_r_; }
  [[nodiscard]] double projection_error() const { return projection_error_; }
  ///@}
  /// x(0): the plant's initial shape at rest and the observer's initial guess.
  [[nodiscard]] Eigen::VectorXd initial_state() const;
  /// Trapezoid L2 norm of a nodal vector.
  [[nodiscard]] double norm(const Eigen::Ref<const Eigen::VectorXd>& v) const;

 private:
  bool design();                                  ///< observer and (when the law uses it) controller kernel
  bool design_tapered_segment(bool uses_kernel);  ///< the same for a tapered segment (tapered.hpp)
  bool linearise();                               ///< a linearised design's equilibrium and profiles
  bool build_reference();                         ///< q^r, tau_r, projection error
  void build_load(const PlantCoefficients& truth);  ///< the sine-Gordon plant's truth profiles and load
  /// Plant (coefficients `truth`) + observer (the model), inputs y and tau.
  void assemble_open(std::vector<Eigen::Triplet<double>>& t, const PlantCoefficients& truth,
                     SparseMatrix& Mopen, Eigen::MatrixXd& By, Eigen::VectorXd& Btau) const;
  /// M = M_open + B_y C + B_tau (K_x + K_y C).
  void assemble_closed(std::vector<Eigen::Triplet<double>> t, const Eigen::MatrixXd& By,
                       const Eigen::VectorXd& Btau, SparseMatrix& M) const;
  void fail(Status s, const std::string& message);
  /// Throws unless the loop is built and `truth` is a valid plant of the model's length.
  void check_truth(const PlantCoefficients& truth, const char* caller) const;

  SegmentSpec spec_;
  Status status_ = Status::not_computed;
  std::string message_;
  ObserverDesign observer_;
  TriangleKernel kappa_;
  std::shared_ptr<const TaperedDesign> tapered_;  // the tapered design (null for a uniform segment)
  std::shared_ptr<const NonlinearEquilibrium> equilibrium_;  // a linearised design's (else null)
  Taper design_taper_, truth_taper_;        // the design's and the simulated plant's profiles
  std::function<double(double)> shape_;     // q^r(s) (empty when regulating to 0)
  Eigen::VectorXd bias_, load_weight_, load_cos_;  // load_: c_t r / i and cos q^r at the nodes
  Eigen::VectorXd weight_, weight_cos_;            // gravity's G / i and cos(phi - q^r) there
  double weight_angle_ = 0.0;                      // phi
  BoundaryFunctional functional_;
  double k00_ = 0.0, k01_ = 0.0;             // the observer's boundary gains on the arm, in s
  std::function<double(double)> k10_, k11_;  // its gain densities on the arm, in s
  SpaceGrid grid_;
  SparseMatrix M_, Mopen_;
  Eigen::VectorXd f_, Btau_, qr_;
  Eigen::MatrixXd By_;
  Feedback feedback_;
  double tau_r_ = 0.0, projection_error_ = 0.0;
};

/// Eigenvalues of the linear closed loop M (dense, Eigen), slowest first. With check.modes > 0 the
/// same loop at N/2 gives the error estimate (spectrum.hpp; "raise simulation.N").
SpectrumResult closed_loop_spectrum(const ClosedLoop& loop, const SpectrumCheck& check = {});
/// Target of the closed loop: observer target (b, observer.cbar) united with the controller target
/// (b, controller.cbar) for the backstepping laws without damper, 2*modes values each.
std::vector<std::complex<double>> closed_loop_target(const SegmentSpec& spec, int modes);

/// How a closed loop is simulated in time: horizon, step, scheme, outputs, limits.
struct SimulationOptions {
  double t_end = 30.0;
  double dt = 0.01;                           ///< <= t_end
  TimeScheme scheme = TimeScheme::automatic;  ///< integrate.hpp
  double output_interval = 0.05;              ///< rounded to whole steps
  std::vector<double> shape_times;            ///< in [0, t_end]
  long long max_steps = 100000000;            ///< refused before any work
  /// Polled every 64 steps (and before the exact scheme's decomposition): true stops the run,
  /// status failed with "stopped" in the message (a time limit, e.g. OptimizerOptions::max_time_s).
  std::function<bool()> stop;
  /// A law of one's own instead of the loop's built-in law: evaluated once per sample period
  /// (SensorSpec::sample_period, or every step when that is 0) on the readings of that sample, its
  /// torque held over the period (the loop is then stepped, never exact). An exception it throws
  /// leaves simulate() as it is. Empty: the built-in law.
  UserLaw law;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<SimulationOptions>& fields() {
    using S = SimulationOptions;
    static const FieldTable<S> table = {
        field("t_end", &S::t_end, Range::positive(), "s", "simulated time"),
        field("dt", &S::dt, Range::positive(), "s", "time step"),
        field("scheme", &S::scheme, "",
              "time integrator (auto: exact when the loop is linear and small; for tuning costs first modal, "
              "the nominal loop's modal solution without step or grid)"),
        field("output_interval", &S::output_interval, Range::positive(), "s", "time-series spacing"),
        field("shape_times", &S::shape_times, "s",
              "times at which shapes.csv records the backbone (absent: 0, t_end/2, t_end)"),
        field("max_steps", &S::max_steps, Range::count(1, 1e15), "",
              "limit on t_end / dt, checked before a run"),
    };
    return table;
  }
  static constexpr const char* type_name = "SimulationOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "simulation") const;
};

/// One row of a simulation's time series.
struct TimeSample {
  double t = 0;
  double q0 = 0;
  double ql = 0;
  double qh0 = 0;
  double qhl = 0;
  double tau = 0;
  double observer_error = 0;
  double tracking_error = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = TimeSample;
    return std::tuple{member("t", &R::t, "s", "time"),
                      member("q0", &R::q0, "", "q(t, 0), the base sensor's noise-free value"),
                      member("ql", &R::ql, "", "q(t, l), the tip angle"),
                      member("qh0", &R::qh0, "", "q^(t, 0), the observer's estimate at the base"),
                      member("qhl", &R::qhl, "", "q^(t, l)"),
                      member("tau", &R::tau, "", "the applied torque (after saturation)"),
                      member("observer_error", &R::observer_error, "", "||q - q^|| (quadrature L2 norm)"),
                      member("tracking_error", &R::tracking_error, "", "||q - q^r||")};
  }
};

/// What simulate() returns: the status, the series, the shapes and the metrics.
/// Its outcome (status.hpp): success, diverged (a non-finite state) or singular (the stepper); its time is the run's.
struct SimulationResult : Outcome {
  TimeScheme scheme = TimeScheme::crank_nicolson;
  std::string scheme_reason;
  std::vector<TimeSample> series;
  std::vector<std::pair<double, std::vector<double>>> shapes;
  /// From the recorded series (metrics.hpp):
  double settling_time = 0;  ///< NaN when not settled
  bool settled = false;
  double overshoot = 0;
  double final_error = 0;
  /// Integrated over every step (trapezoid in time):
  double ise = 0;
  double effort = 0;
  double observer_ise = 0;
  double max_abs_tau = 0;
  double observer_decay_rate = 0;
  double predicted_decay_rate = 0;
  long long steps = 0;
  RodRecord rod;  ///< with SegmentSpec::rod.model = rod; empty otherwise
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = SimulationResult;
    return std::tuple{
        member("scheme", &R::scheme, "", "the scheme that ran (never automatic)"),
        member("scheme_reason", &R::scheme_reason, "", "why, when simulation.scheme = auto chose it"),
        member("series", &R::series, "", "every output_interval, from t = 0"),
        member("shapes", &R::shapes, "", "(t, q(t, s_j))"),
        member("settling_time", &R::settling_time, "s",
               "last recorded time |q(l) - q^r(l)| exceeds 2 % of its largest value (NaN when not settled)"),
        member("settled", &R::settled, "", "|q(l) - q^r(l)| is within that 2 % at t_end"),
        member("overshoot", &R::overshoot, "%",
               "max excursion beyond the reference, in per cent of the initial tip error (python-control's "
               "step_info)"),
        member("final_error", &R::final_error, "", "||q - q^r|| at t_end"),
        member("ise", &R::ise, "", "int ||q - q^r||^2 dt"),
        member("effort", &R::effort, "", "int tau^2 dt"),
        member("observer_ise", &R::observer_ise, "", "int ||q~||^2 dt"),
        member("max_abs_tau", &R::max_abs_tau, "", "max |tau| over every step"),
        member("observer_decay_rate", &R::observer_decay_rate, "1/s",
               "-slope of a least-squares fit of log ||q~|| over [t_end/4, t_end]"),
        member("predicted_decay_rate", &R::predicted_decay_rate, "1/s", "of the observer target"),
        member("steps", &R::steps, "", "time steps taken"),
        member("rod", &R::rod, "", "the rod's record (SegmentSpec::rod.model = rod; empty otherwise)")};
  }
};

/// The closed loop in time from loop.initial_state() over [0, options.t_end]: the time series every
/// output_interval, the shapes at shape_times, the metrics. options.scheme = automatic takes the
/// exact scheme for a linear loop of at most exact_state_limit states, Crank-Nicolson otherwise (the
/// result says which, and why). A non-finite state is status diverged.
SimulationResult simulate(const ClosedLoop& loop, const SimulationOptions& options);

/// SimulationOptions::scheme = automatic takes the exact scheme up to this many state variables (the dense
/// eigen-decomposition costs O(n^3); bench_tuning's BM_Simulation times it), stepping above.
inline constexpr int exact_state_limit = 400;
/// Why the loop is not linear ("" when it is): the exact scheme needs continuous, noise-free
/// sensing and no saturation.
std::string nonlinearity(const SegmentSpec& spec);
/// Refuses before any work what `o` cannot do for `spec`: the exact scheme for a loop that is not
/// linear (nonlinearity). Throws FieldError naming SimulationOptions::scheme.
void check_scheme(const SegmentSpec& spec, const SimulationOptions& o);
/// The scheme simulate() runs for `requested` on this loop, and why (requested = automatic).
/// (Should the exact scheme then fail on ill-conditioned eigenvectors, simulate() steps instead
/// and says so in SimulationResult::scheme_reason.)
struct SchemeChoice {
  TimeScheme scheme = TimeScheme::crank_nicolson;  ///< never automatic
  std::string reason;                              ///< why (empty when the scheme was requested)
};
/// The choice described above, for this loop.
SchemeChoice choose_scheme(const ClosedLoop& loop, TimeScheme requested);

/// The plant alone on the same discretisation (finite differences; a tapered segment's in conservative
/// form), under a prescribed torque tau(t) and a distributed source S(t, s)
/// (q_tt = (a/i)(e q_s)_s + b q_t + c (r/i) q + S, e = i = r = 1 for the uniform segment): the path the
/// manufactured-solution studies and the energy tests take. Returns q and q_t at t_end at the nodes
/// s_j = j l / N (and, when asked, the discrete energy 1/2 v'WIv - 1/2 q'W c R q +
/// 1/2 a sum e_{j+1/2} (q_{j+1} - q_j)^2 / h after every step, W trapezoid weights).
struct PlantRun {
  std::vector<double> q;       ///< q(t_end, s_j)
  std::vector<double> v;       ///< q_t(t_end, s_j)
  std::vector<double> energy;  ///< the discrete energy after every step (when asked for)
  double dt = 0.0;             ///< the step taken (t_end / steps)
  long long steps = 0;         ///< steps taken
};
/// Runs the plant alone as described above with the stepper `kind` (integrate.hpp).
PlantRun simulate_plant(const PlantCoefficients& plant, int N, double t_end, double dt,
                        const std::function<double(double)>& q0, const std::function<double(double)>& v0,
                        const std::function<double(double)>& torque,
                        const std::function<double(double, double)>& source, bool record_energy = false,
                        Stepper kind = Stepper::crank_nicolson, const Taper& taper = {});

/// Backbone of an arm of segments in series (MATH.md §1): theta_i(s) = sum_{j<i} q_j(l) + q_i(s),
/// r(S) = int (cos theta, sin theta) dS (trapezoid). profiles[i] = q_i at nodes s_j = j l_i / N_i.
std::vector<std::pair<double, double>> backbone(const std::vector<std::vector<double>>& profiles,
                                                const std::vector<double>& lengths);

}  // namespace hyperarm
