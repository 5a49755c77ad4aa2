/// @file
/// hyperarm/set_point.hpp — what a design keeps at a set point off its model (MATH.md §15): the
/// closed loop's steady state on the plant it simulates (the sine-Gordon plant's load c sin q
/// included), the loop linearised there, and the study of both over a range of set points for the
/// fixed design (controller.linearise = none) and the design linearised about each set point's
/// nonlinear equilibrium (controller.linearise = equilibrium).
///
/// Example (examples/headers/set_point.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec spec = hyperarm::default_scenario();
///   spec.space = hyperarm::SpaceScheme::spectral;
///   spec.N = 24;
///   spec.rod.model = hyperarm::PlantModel::sine_gordon;  // the plant: q_tt = a q_ss + b q_t + c sin q
///   spec.reference.tip_angle = 0.05;
///   spec.controller.linearise = hyperarm::Linearisation::equilibrium;
///   const hyperarm::ClosedLoop loop(spec);
///   if (!loop.ok()) throw std::runtime_error(loop.message());
///   const hyperarm::LoopEquilibrium e = hyperarm::loop_equilibrium(loop);
///   // e.tip_error: the steady tip's miss; e.decay_rate: the loop's decay linearised there
/// @endcode
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/members.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// The closed loop's steady state x* on the plant it simulates, M x* + f + load(x*) = 0, and the
/// loop linearised there. Its outcome (status.hpp): success; failed when Newton's iteration does not
/// converge (no steady state near the reference); not_finite when the linearised loop's eigenvalues
/// cannot be computed.
struct LoopEquilibrium : Outcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();  ///< not computed
  double tip_angle = nan;
  double tip_error = nan;
  double torque = nan;
  double decay_rate = nan;
  double residual = nan;
  int iterations = 0;
  std::vector<double> q;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = LoopEquilibrium;
    return std::tuple{member("tip_angle", &R::tip_angle, "rad", "q*(l), the plant's steady tip"),
                      member("tip_error", &R::tip_error, "rad", "q*(l) - reference.tip_angle"),
                      member("torque", &R::torque, "N m", "the law's steady torque"),
                      member("decay_rate", &R::decay_rate, "1/s",
                             "-max Re lambda of the loop linearised at x* (< 0: unstable there)"),
                      member("residual", &R::residual, "", "max |M x* + f + load(x*)|, relative to max |f|"),
                      member("iterations", &R::iterations, "", "Newton's iterations"),
                      member("q", &R::q, "rad", "the plant's steady shape at the loop's nodes")};
  }
};

/// The steady state of `loop` by Newton's method from the reference (q = q^ = q^r, at rest), with
/// the sparse Jacobian M + d load / dx; then the dense eigenvalues of the Jacobian there. A linear
/// loop takes one iteration. Throws std::invalid_argument when the loop was not built.
LoopEquilibrium loop_equilibrium(const ClosedLoop& loop);

/// One set point of set_point_study: a design's steady state there. Its outcome (status.hpp): the
/// loop's (a design that fails, such as no equilibrium through the set point) or its steady state's
/// (loop_equilibrium).
struct SetPointRow : Outcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();  ///< not computed
  double tip_angle = 0.0;
  Linearisation design = Linearisation::none;
  double base_angle = nan;
  double decay_rate = nan;
  double decay_kept = nan;
  double tip_error = nan;
  double torque = nan;
  double run_tip_error = nan;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = SetPointRow;
    return std::tuple{member("tip_angle", &R::tip_angle, "rad", "the set point reference.tip_angle"),
                      member("design", &R::design, "", "controller.linearise: none or equilibrium"),
                      member("base_angle", &R::base_angle, "rad", "the plant's steady base angle q*(0)"),
                      member("decay_rate", &R::decay_rate, "1/s", "the loop's decay linearised at its steady state"),
                      member("decay_kept", &R::decay_kept, "", "decay_rate / the design's target decay"),
                      member("tip_error", &R::tip_error, "rad", "the steady tip's miss q*(l) - q^d"),
                      member("torque", &R::torque, "N m", "the steady torque"),
                      member("run_tip_error", &R::run_tip_error, "rad",
                             "with a run: q(t_end, l) - q^d from the spec's initial state (NaN: no run, or it "
                             "failed)")};
  }
};

/// What the set-point study computes at each set point: the loop's steady state, or also a run.
enum class SetPointCheck {
  steady_state,  ///< the steady state and the loop linearised there (loop_equilibrium)
  run,           ///< and each loop simulated from the initial state (simulation.*)
};
/// The names of SetPointCheck's values.
template <>
struct EnumNames<SetPointCheck> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{SetPointCheck::steady_state, "steady_state"},
                                    std::pair{SetPointCheck::run, "run"}};
};

/// Which set points the study visits, and whether it runs each loop (set_point_study; the command
/// line's `hyperarm set-points`).
struct SetPointOptions {
  std::vector<double> tips{0.0, 0.01, 0.02, 0.03, 0.05, 0.075, 0.1, 0.2, 0.5, 1.0};
  SetPointCheck check = SetPointCheck::run;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<SetPointOptions>& fields() {
    using S = SetPointOptions;
    static const FieldTable<S> table = {
        field("tips", &S::tips, "rad", "the set points reference.tip_angle visited"),
        field("check", &S::check, "",
              "steady_state (each loop's steady state) or run (also simulated from the initial state, "
              "simulation.*)"),
    };
    return table;
  }
  static constexpr const char* type_name = "SetPointOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule (an empty list, a tip
  /// that is not finite).
  void validate(const std::string& prefix = "set_points") const;
};

/// The fixed design against the linearised one over set points, on the spec's plant (set
/// plant.model = sine_gordon for the load c sin q).
/// Its outcome (status.hpp): success once every row is computed (a row's own status says whether
/// its design holds that set point).
struct SetPointStudy : Outcome {
  double target_decay = 0.0;
  std::vector<SetPointRow> rows;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = SetPointStudy;
    return std::tuple{
        member("target_decay", &R::target_decay, "1/s", "the design's decay rate, -max Re of its targets"),
        member("rows", &R::rows, "", "for each set point, the fixed design's row, then the linearised one's")};
  }
};

/// For each tip angle, the spec with reference.tip_angle there, designed with controller.linearise =
/// none and = equilibrium, each loop's steady state (loop_equilibrium); with `run`, each loop also
/// simulated from the spec's initial state (whether the steady state is reached from there). Throws
/// FieldError for an invalid spec or run (naming the field) and "tips" when a tip is not finite.
SetPointStudy set_point_study(const SegmentSpec& spec, const std::vector<double>& tips,
                              const std::optional<SimulationOptions>& run = std::nullopt);

}  // namespace hyperarm
