/// @file
/// hyperarm/rod_validity.hpp — where a design's promise holds on the rod (MATH.md §13): the design's
/// loop on the planar rod against the same loop on its linear model, swept over the amplitude
/// (set point and initial state together), the mass ratio rho_A l^2 / I_rho and gravity.
///
/// Each point is one run of the scenario scaled to the amplitude A (the set point q^d(l) = A, the
/// initial shape and the observer's initial guess scaled by A over the scenario's set point) on the
/// rod. What a run keeps of the design is its decay rate: -slope of the least-squares line through
/// log E(t), E(t) = max over t' >= t of |q(t', l) - q(t_end, l)| (the envelope of the tip's distance
/// from where it settles), over [t_end/4, 3 t_end/4]; the same measure on the linear loop, sampled
/// at the same step (the sensors and the torque held over dt), is the design's own. The linear loop
/// is the same at every amplitude but for scale, so one run gives it.
///
/// Example (examples/headers/rod_validity.cpp, compiled and run by the tests):
/// @code
///   hyperarm::RodValidityOptions o;
///   o.amplitudes = {0.01, 0.05};
///   o.mass_ratios = {1e-3};
///   o.gravities = {0.0};
///   const hyperarm::RodValidity v = hyperarm::rod_validity(hyperarm::default_scenario(), o);
///   double kept = v.amplitude[1].keeps;  // the decay rate kept at a set point of 0.05 rad
/// @endcode
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/members.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// The sweeps of rod_validity and how each run is made.
struct RodValidityOptions {
  std::vector<double> amplitudes = {0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2};
  std::vector<double> mass_ratios = {1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0};
  std::vector<double> gravities = {0.0, 0.1, 0.3, 1.0, 3.0};
  double sweep_amplitude = 0.01;
  double t_end = 30.0;
  double dt = 0.002;
  int elements = 80;
  double keep = 0.9;
  int threads = 0;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<RodValidityOptions>& fields() {
    using S = RodValidityOptions;
    static const FieldTable<S> table = {
        field("amplitudes", &S::amplitudes, "rad",
              "set points q^d(l) of the amplitude sweep (the initial state scaled alike)"),
        field("mass_ratios", &S::mass_ratios, "", "rho_A l^2 / I_rho of the mass-ratio sweep"),
        field("gravities", &S::gravities, "",
              "rho_A g l^3 / EI of the gravity sweep (gravity at rod.gravity_angle)"),
        field("sweep_amplitude", &S::sweep_amplitude, Range::positive(), "rad",
              "the set point of the mass-ratio and gravity sweeps"),
        field("t_end", &S::t_end, Range::positive(), "s", "each run's length"),
        field("dt", &S::dt, Range::positive(), "s",
              "the step: the rod's, and the sensors' and torque's hold"),
        field("elements", &S::elements, Range::count(2, 100000), "", "the rod's elements"),
        field("keep", &S::keep, Range::closed(0, 1), "",
              "the share of the linear decay rate a design must keep"),
        field("threads", &S::threads, Range::count(0, 4096), "", "threads for the runs (0 = all cores)"),
    };
    return table;
  }
  static constexpr const char* type_name = "RodValidityOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for a violated rule, an empty or non-positive
  /// amplitude or mass ratio list, or a negative gravity.
  void validate(const std::string& prefix = "validity") const;
};

/// One run of the study.
struct RodValidityPoint : Outcome {
  double value = 0.0;
  double decay_rate = 0.0;
  double keeps = 0.0;
  double tip_error = 0.0;
  double largest_angle = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RodValidityPoint;
    return std::tuple{
        member("value", &R::value, "",
               "the swept quantity: the amplitude [rad], the mass ratio, or rho_A g l^3 / EI"),
        member("decay_rate", &R::decay_rate, "1/s", "the run's decay rate (the tip's envelope; 0 when lost)"),
        member("keeps", &R::keeps, "", "decay_rate over the linear loop's (0 when lost)"),
        member("tip_error", &R::tip_error, "rad", "|q(t_end, l) - q^d(l)| on the rod (NaN when lost)"),
        member("largest_angle", &R::largest_angle, "rad", "the largest |angle| of the rod over the run")};
  }
};

/// What rod_validity finds (see the file's comment). Its outcome: success, or failed when the
/// design or its linear run fails (a lost rod is a point's status, not the study's).
struct RodValidity : Outcome {
  double linear_decay_rate = 0.0;
  std::vector<RodValidityPoint> amplitude;
  std::vector<RodValidityPoint> mass_ratio;
  std::vector<RodValidityPoint> gravity;
  double amplitude_kept = std::numeric_limits<double>::quiet_NaN();
  double amplitude_lost = std::numeric_limits<double>::quiet_NaN();
  double mass_ratio_kept = std::numeric_limits<double>::quiet_NaN();
  double gravity_kept = std::numeric_limits<double>::quiet_NaN();
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RodValidity;
    return std::tuple{
        member("linear_decay_rate", &R::linear_decay_rate, "1/s",
               "the design's own decay rate (the linear loop)"),
        member("amplitude", &R::amplitude, "",
               "the amplitude sweep, at the design's rod.mass_ratio, without gravity"),
        member("mass_ratio", &R::mass_ratio, "", "the mass-ratio sweep, at sweep_amplitude, without gravity"),
        member("gravity", &R::gravity, "", "the gravity sweep, at sweep_amplitude and rod.mass_ratio"),
        member("amplitude_kept", &R::amplitude_kept, "rad",
               "the largest amplitude up to which every run keeps `keep` of the decay rate (NaN: not the "
               "first)"),
        member("amplitude_lost", &R::amplitude_lost, "rad",
               "the smallest amplitude whose run is lost (NaN: none)"),
        member("mass_ratio_kept", &R::mass_ratio_kept, "", "the same as amplitude_kept for the mass ratio"),
        member("gravity_kept", &R::gravity_kept, "", "the same for rho_A g l^3 / EI")};
  }
};

/// The study of the file's comment for `design` (with controller.linearise = equilibrium, each
/// amplitude's design is linearised about the equilibrium at that set point; its rod.* keys give
/// the rod's stiffness, actuator, cables, gravity's angle and, outside its own sweep, the mass
/// ratio; rod.elements is options.elements; rod.gravity is replaced: 0 outside the gravity sweep).
/// Throws std::invalid_argument (FieldError naming "validity.<field>" or the design's field) for
/// invalid options or an invalid design.
RodValidity rod_validity(const SegmentSpec& design, const RodValidityOptions& options = {});

}  // namespace hyperarm
