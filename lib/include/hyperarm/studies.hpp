/// @file
/// hyperarm/studies.hpp — the analyses the command line reports, as library calls on the
/// library's structs: the metrics of one design (one point of `hyperarm sweep`), the largest
/// sample period at which the exported controller keeps the loop stable (or decaying), the
/// exported controller's margins beside the continuous design's (`hyperarm export`'s margins),
/// the robustness study of one design (`hyperarm robustness`) and every control law on one design
/// (`hyperarm run`'s comparison).
///
/// Example (examples/headers/studies.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec spec;                          // the default segment
///   spec.N = 24;
///   hyperarm::PointOptions o;
///   o.simulation.t_end = 5.0;
///   const hyperarm::PointMetrics m = hyperarm::point_metrics(spec, o);
///   // m.abscissa < 0: the closed loop is stable; m.objective: the tuning cost of the design
///   const hyperarm::ClosedLoop loop(spec);
///   const double T = hyperarm::largest_sample_period(loop, hyperarm::ExportOptions{});
///   // the exported controller keeps the loop stable at every period up to about T
/// @endcode
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/control.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/status.hpp"
#include "hyperarm/tuning.hpp"

namespace hyperarm {

/// What point_metrics() computes besides the closed loop: the error-system spectrum, the tuning
/// objective, the simulation, and (when set) the robust radius.
struct PointOptions {
  SpectrumOptions spectrum{};  ///< the observer error system's spectrum
  TuningSpec tuning{};         ///< the objective evaluated (its base and parameters are not used)
  SimulationOptions simulation{};  ///< the run whose final error and largest torque are reported
  std::optional<RobustnessOptions> radius;  ///< the robust radius too, with these settings
};

/// The metrics of one design, in the order names() lists them; NaN where a part failed (its
/// message says which). status is success when the loop was built and simulated.
/// Its outcome (status.hpp): success, or failed (the loop or its simulation); on success the message holds the tuning evaluation's note (Evaluation::reason) or the radius's failure.
struct PointMetrics : Outcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();  ///< a metric not computed
  double abscissa = nan;
  double observer_abscissa = nan;
  double objective = nan;
  double tracking_ise = nan;
  double effort = nan;
  double observer_ise = nan;
  double gain_norms = nan;
  double final_error = nan;
  double max_abs_tau = nan;
  double radius = nan;
  /// The metrics' names: abscissa, observer_abscissa, objective, tracking_ise, effort,
  /// observer_ise, gain_norms, final_error, max_abs_tau, and radius when `radius`.
  static std::vector<std::string> names(bool radius);
  /// The values in the order of names(radius).
  [[nodiscard]] std::vector<double> values(bool radius) const;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = PointMetrics;
    return std::tuple{
      member("abscissa", &R::abscissa, "1/s", "the closed loop's spectral abscissa (closed_loop_spectrum)"),
      member("observer_abscissa", &R::observer_abscissa, "1/s", "the observer error system's (error_system_spectrum)"),
      member("objective", &R::objective, "", "the tuning objective (evaluate_design)"),
      member("tracking_ise", &R::tracking_ise, "", "the objective's tracking term: the tracking error's integral of squares"),
      member("effort", &R::effort, "", "the objective's effort term"),
      member("observer_ise", &R::observer_ise, "", "the objective's observer term: the observer error's integral of squares"),
      member("gain_norms", &R::gain_norms, "", "the objective's gain term: the gains' norms"),
      member("final_error", &R::final_error, "", "the simulation's final tracking error"),
      member("max_abs_tau", &R::max_abs_tau, "", "the simulation's largest torque"),
      member("radius", &R::radius, "", "the robust radius (PointOptions::radius), else NaN")};
  }
};

/// The metrics of the design `spec` (see PointMetrics). Throws std::invalid_argument for an
/// invalid spec or options; a numerical failure is the status.
PointMetrics point_metrics(const SegmentSpec& spec, const PointOptions& options);

/// The sampled loop's spectral radius with `loop`'s design exported by `options` at period T
/// (+inf when it cannot be exported).
double sampled_radius_at(const ClosedLoop& loop, ExportOptions options, double T);

/// Where the sampled loop keeps stable as the sample period grows from 0: a scan up from `start`
/// by `ratio` until the loop is first lost, bisected to 1 % against the last period that held.
/// The loop closes on `plant` (the loop's own plant, its grid), which must resolve the
/// controller's band: a finer plant has faster modes that the sampling can alias into it, and may
/// lose the loop at a shorter period. Unstable windows narrower than one step of the scan can
/// go unseen. Its outcome (status.hpp): success, or the design's failure.
struct PeriodScan : Outcome {
  static constexpr double start_fraction = 0.05;  ///< start = start_fraction / the observer's fastest |lambda|
  static constexpr double ratio = 1.0218971486541166;  ///< 2^(1/32): the scan's step
  static constexpr int refinements = 8;  ///< golden-section steps into a peak of the radius between two steps
  static constexpr int halvings = 20;  ///< at most this many halvings below start for a first stable period
  std::string plant;
  double start = 0;
  double largest_stable_period = 0;
  double largest_decaying_period = 0;
  int evaluations = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = PeriodScan;
    return std::tuple{
      member("plant", &R::plant, "", "the plant the sampled loops close on: the loop's space and N"),
      member("start", &R::start, "s", "the scan's first period (start_fraction / the exported observer's fastest |lambda|, "
                                      "lower where the loop fails there)"),
      member("largest_stable_period", &R::largest_stable_period, "s",
             "the end of the first interval from start where the spectral radius is < 1 (hi when it holds up to hi; "
             "0 when no period is stable)"),
      member("largest_decaying_period", &R::largest_decaying_period, "s",
             "the end of the first interval where log(rho) / T <= -decay (0 when none)"),
      member("evaluations", &R::evaluations, "", "the exports and sampled radii computed")};
  }
};

/// The scan of sample periods (PeriodScan) for `loop`'s design exported by `options` (its
/// sample_period is not read), up to `hi`, with the decay `decay` >= 0 (1/s). Throws
/// std::invalid_argument for invalid options, decay or hi.
PeriodScan scan_sample_periods(const ClosedLoop& loop, const ExportOptions& options, double decay = 0.0,
                               double hi = 1.0);

/// The end of the first stable interval of sample periods (decay = 0: spectral radius < 1), or of
/// the first meeting `decay` (log(rho) / T <= -decay): scan_sample_periods' answer. Throws
/// std::invalid_argument for invalid arguments or a failed design.
double largest_sample_period(const ClosedLoop& loop, const ExportOptions& options, double decay = 0.0,
                             double hi = 1.0);

/// The exported controller of one variant (the other delay, the other precision) in the margins.
/// Its outcome (status.hpp): its export's; the numbers are 0 unless success.
struct ExportVariant : Outcome {
  int delay_samples = 0;
  double spectral_radius = 0;
  double largest_stable_period = 0;
  double robust_radius = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ExportVariant;
    return std::tuple{
      member("delay_samples", &R::delay_samples, "", "its delay"),
      member("spectral_radius", &R::spectral_radius, "", "of its sampled loop at the period"),
      member("largest_stable_period", &R::largest_stable_period, "s", "largest_sample_period() (the delay variant only; else 0)"),
      member("robust_radius", &R::robust_radius, "", "its sampled loop's robust radius (0 when unstable)")};
  }
};

/// The margins of an exported controller beside the continuous design's: the robust radius of the
/// sampled loop and of the continuous loop, and the same controller with the other delay and in the
/// other precision (float's coefficients rounded; the period search, exporting again, is in double).
/// Its outcome (status.hpp): success, or the controller's own failure.
struct ExportMargins : Outcome {
  double continuous_robust_radius = 0;
  double robust_radius = 0;
  double robust_radius_ratio = 0;
  ExportVariant other_delay;
  ExportVariant other_precision;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ExportMargins;
    return std::tuple{
      member("continuous_robust_radius", &R::continuous_robust_radius, "", "RobustnessAnalysis(spec).radius()"),
      member("robust_radius", &R::robust_radius, "", "sampled_robustness(spec, controller).radius()"),
      member("robust_radius_ratio", &R::robust_radius_ratio, "", "their ratio (0 when the continuous radius is)"),
      member("other_delay", &R::other_delay, "", "delay_samples = 1 - the controller's"),
      member("other_precision", &R::other_precision, "", "float where the controller is double, and back")};
  }
};

/// The margins of `controller`, exported from `loop` (the closed loop of `spec`), with `robustness`.
ExportMargins export_margins(const SegmentSpec& spec, const ClosedLoop& loop, const DiscreteController& controller,
                             const RobustnessOptions& robustness);

/// `c` with its coefficients rounded to single precision (what the float code computes with).
DiscreteController rounded_to_float(DiscreteController c);

/// One control law of control_laws() on a design, with the observer it is compared with: its
/// simulation and its closed-loop spectrum.
/// Its outcome (status.hpp): the simulation's, or failed (the loop could not be built, or refused the design: the message says why); its time is the law's.
struct LawRun : Outcome {
  ControllerType law = ControllerType::output_feedback;
  ObserverVariant observer = ObserverVariant::corrected;
  SimulationResult simulation;
  SpectrumResult spectrum;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = LawRun;
    return std::tuple{member("law", &R::law, "", "the law (control.hpp)"),
                      member("observer", &R::observer, "", "the observer it is shown with (ControlLaw::compared_with)"),
                      member("simulation", &R::simulation, "", "the closed loop in time"),
                      member("spectrum", &R::spectrum, "", "the closed loop's spectrum on min(N, spectrum_N)")};
  }
};
/// The law `law` on `design`, with the observer it is compared with, simulated with `options`, its
/// spectrum on a grid of min(design.N, spectrum_N); a design the law refuses is status failed.
LawRun run_law(const SegmentSpec& design, ControllerType law, const SimulationOptions& options, int spectrum_N = 64);
/// run_law for every law of control_laws(), in their order (the realistic law first): one law
/// failing leaves the others.
std::vector<LawRun> compare_laws(const SegmentSpec& design, const SimulationOptions& options, int spectrum_N = 64);

/// The robustness study of one design (`hyperarm robustness`): its radius, margins and map; the
/// radius of the same design with state feedback (no observer) and with a boundary damper, so that
/// the part limiting the radius shows; and, when refined, the radius on twice the grid, from which
/// the reported radius and its error estimate come. An over-estimated radius is the unsafe
/// direction: the reported radius is the smaller of the two grids', or for finite differences
/// (second order in N) their Richardson extrapolation r_2N + (r_2N - r_N) / 3 when that is smaller;
/// its worst plant is the one found on 2N.
/// Its outcome (status.hpp): success, or failed (the design could not be built, or its radius failed: the message says why); its time is the study's.
struct RobustnessStudy : Outcome {
  RobustRadius radius;
  RobustRadius state;
  RobustRadius damper;
  double damping = 0;
  RobustRadius fine;
  int fine_N = 0;
  bool refined = false;
  RobustRadius reported;
  std::string method = "N";
  double error_estimate = 0;
  bool resolved = true;
  Margins margins;
  StabilityMap map;
  long long evaluations = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RobustnessStudy;
    return std::tuple{
        member("radius", &R::radius, "", "the design's radius on the grid of options.N"),
        member("state", &R::state, "", "the same design with state feedback (no observer)"),
        member("damper", &R::damper, "", "the same design with a boundary damper of gain damping"),
        member("damping", &R::damping, "", "the damper's c_d: max(the design's, 2)"),
        member("fine", &R::fine, "", "the radius on 2N (when refined)"),
        member("fine_N", &R::fine_N, "", "2 options.N"),
        member("refined", &R::refined, "", "whether the radius was computed on 2N too"),
        member("reported", &R::reported, "", "the radius reported (see method)"),
        member("method", &R::method, "", "N, the smaller of N and 2N, or Richardson extrapolation of N and 2N"),
        member("error_estimate", &R::error_estimate, "",
               "|r_2N - r_N| / 3 for finite differences (Richardson), |r_2N - r_N| for the spectral loop"),
        member("resolved", &R::resolved, "", "not refined, or error_estimate <= options.tolerance"),
        member("margins", &R::margins, "", "the design's margins"),
        member("map", &R::map, "", "the design's stability map"),
        member("evaluations", &R::evaluations, "", "closed-loop spectra computed in all")};
  }
};
/// The study described above of `design` with `options` (the radius on 2N when `refine`).
RobustnessStudy robustness_study(const SegmentSpec& design, const RobustnessOptions& options, const MapOptions& map,
                                 bool refine = true);

}  // namespace hyperarm
