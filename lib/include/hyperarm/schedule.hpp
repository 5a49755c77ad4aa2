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

#include <limits>
#include <vector>

#include "hyperarm/closed_loop.hpp"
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

}  // namespace hyperarm
