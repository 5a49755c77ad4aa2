/// @file
/// hyperarm/arm.hpp — the closed loop stepped from outside: an arm of segments advanced one sample
/// period at a time under torques that the caller computes (a law of one's own, a learned policy,
/// or the built-in law through builtin_torques()).
///
/// Each segment is the plant and the observer of its ClosedLoop (ClosedLoop::open_matrix: the plant
/// simulated, SegmentSpec::true_plant, and the observer of the model, with the sensors and the
/// torque as inputs), advanced implicitly by Crank–Nicolson on `dt` over the sample period T with
/// the torque and the sensor readings held (zero-order hold). The sensors are read at the start of
/// each period, with SensorSpec::noise drawn from the seed of reset(); the torque is saturated at
/// SegmentSpec::tau_max. Stepping with builtin_torques() gives the trajectory of simulate() with
/// SensorSpec::sample_period = T and the same dt (tests/test_arm.cpp: to 1e-12).
///
/// Example (examples/headers/arm.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec spec = hyperarm::default_scenario();
///   hyperarm::ArmSimulation arm({spec}, {.sample_period = 0.01});
///   arm.reset(1);
///   for (int k = 0; k < 2000; ++k) {                 // 20 s
///     const auto& y = arm.sensors()[0];             // y0, yl (and the tip rate) at this sample
///     double tau = arm.builtin_torques()[0];         // the backstepping law, or one's own
///     if (std::abs(y.yl) > 1.0) tau = std::clamp(tau, -2.0, 2.0);  // a rule of one's own
///     arm.step({tau});
///   }
///   double tip = arm.state(0).back();                // q(t, l) of the first segment
/// @endcode
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// How an ArmSimulation advances: the sample period and the integration step.
struct ArmOptions {
  double sample_period = 0.01;
  double dt = 0.0;  ///< T / dt must be a whole number

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<ArmOptions>& fields() {
    using S = ArmOptions;
    static const FieldTable<S> table = {
        field("sample_period", &S::sample_period, Range::positive(), "s",
              "sample period T: each torque is held for T")
            .library(),
        field("dt", &S::dt, Range::nonnegative(), "s", "integration step inside a period (0 = T)").library(),
    };
    return table;
  }
  static constexpr const char* type_name = "ArmOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for a violated rule or a period that is not a
  /// whole number of steps.
  void validate(const std::string& prefix = "arm") const;
};

/// An arm of segments in series (ClosedLoop each), stepped one sample period at a time.
class ArmSimulation {
 public:
  /// Designs every segment (its observer and the law's kernel) and factors its stepper; a segment
  /// that cannot be built is status() and message() naming it. Throws std::invalid_argument for
  /// invalid options or segments (FieldError naming the field), or no segment.
  ArmSimulation(std::vector<SegmentSpec> segments, const ArmOptions& options = {});
  /// An independent copy (its own state, noise and stepper; the designs are copied, not redone).
  ArmSimulation(const ArmSimulation& other);
  ArmSimulation& operator=(const ArmSimulation& other) = delete;  ///< (copy-construct instead)
  /// Segment i simulated on another plant from the next reset() on (same design; its matrices
  /// assembled and factored again, ClosedLoop::with_truth). Throws as ClosedLoop::matrix_for, and
  /// std::runtime_error when the new stepper cannot be factored.
  void set_truth(int i, const PlantCoefficients& truth);

  ///@{
  /// The outcome of the construction (the first segment that failed, or success).
  [[nodiscard]] Status status() const { return status_; }
  [[nodiscard]] bool ok() const { return status_ == Status::success; }
  [[nodiscard]] const std::string& message() const { return message_; }
  ///@}
  [[nodiscard]] int segments() const { return static_cast<int>(parts_.size()); }  ///< the arm's segments
  [[nodiscard]] const ArmOptions& options() const { return options_; }            ///< T and dt
  [[nodiscard]] double time() const;               ///< t: periods taken times T [s]
  [[nodiscard]] long long periods() const { return periods_; }  ///< periods taken since reset()
  [[nodiscard]] const ClosedLoop& loop(int i) const;  ///< segment i's closed loop (design, grid, law)

  /// Back to t = 0: every segment at its initial state (its spec's initial shape, at rest, and the
  /// observer's initial guess), the sensor noise drawn from `seed` (also after a divergence).
  /// Throws std::logic_error when the arm could not be built.
  void reset(unsigned long long seed = 1);
  /// The same with segment i's plant at the profile q0[i] (nodal values, one per grid node) at rest.
  void reset(unsigned long long seed, const std::vector<std::vector<double>>& q0);
  /// One sample period with tau[i] held on segment i (saturated at its tau_max); then the sensors
  /// are read for the next period. Throws std::invalid_argument for a size other than segments()
  /// or a non-finite torque, std::logic_error before reset(). A state that becomes non-finite
  /// is status diverged (the arm then refuses to step until reset()).
  void step(std::span<const double> tau);
  /// The same, for a vector of torques (`arm.step({tau})`).
  void step(const std::vector<double>& tau) { step(std::span<const double>(tau)); }
  /// Steps arms[k] by one period under taus[k], for every k: the same as arms[k]->step(taus[k]),
  /// bit for bit, with the same errors (checked for every arm before any is stepped). The segments
  /// of copies of one arm share a factorisation and are solved together, in one pass over the
  /// factors for a block of arms (TimeStepper::step_held), which is several times faster than arm
  /// by arm. Arms must be distinct; an arm is stepped by one thread at a time.
  static void step(std::span<ArmSimulation* const> arms, std::span<const std::span<const double>> taus);

  /// The readings of every segment at the start of the current period.
  [[nodiscard]] const std::vector<SegmentReading>& sensors() const { return readings_; }
  /// The built-in law's torque of every segment at this sample (its feedback on the state as the
  /// law sees it and on the readings), saturated: what simulate() holds over the period.
  [[nodiscard]] std::vector<double> builtin_torques() const;
  /// What a law of one's own receives from segment i at this sample (the time, its readings, the
  /// observer's state and the true state; the arrays point into the arm's state until the next
  /// step or reset).
  [[nodiscard]] LawReading reading(int i) const;
  ///@{
  /// Segment i at the nodes of its grid: the true angle q(t, s_j), its rate q_t, the observer's
  /// estimate q^(t, s_j), and the reference q^r(s_j).
  [[nodiscard]] std::vector<double> state(int i) const;
  [[nodiscard]] std::vector<double> velocity(int i) const;
  [[nodiscard]] std::vector<double> estimate(int i) const;
  [[nodiscard]] std::vector<double> reference(int i) const;
  ///@}
  /// Segment i's whole state x = (q, q^, q_t, q^_t) (StateLayout).
  [[nodiscard]] const Eigen::VectorXd& full_state(int i) const;
  /// The torques held over the last period (after saturation).
  [[nodiscard]] const std::vector<double>& applied_torques() const { return applied_; }

 private:
  struct Segment;
  void read_sensors();
  void require_ready() const;
  void check_torques(std::span<const double> tau) const;  // ready, one finite torque per segment
  void hold(std::span<const double> tau);                 // saturated, held over the period
  void end_period();                                      // the divergence check, the next readings

  [[nodiscard]] double step_size() const { return options_.dt > 0.0 ? options_.dt : options_.sample_period; }
  // Segment i; std::out_of_range naming i outside [0, segments()) (rules.hpp, index_in).
  [[nodiscard]] const std::shared_ptr<Segment>& part(int i) const;

  ArmOptions options_;
  std::vector<std::shared_ptr<Segment>> parts_;
  std::vector<SegmentReading> readings_;
  std::vector<double> applied_;
  Status status_ = Status::not_computed;
  std::string message_;
  long long periods_ = 0;
  int substeps_ = 1;
  bool started_ = false;
  bool built_ = false;  // every segment designed and its stepper factored
};

}  // namespace hyperarm
