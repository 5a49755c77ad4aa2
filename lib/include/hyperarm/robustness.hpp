/// @file
/// hyperarm/robustness.hpp — how far the simulated plant may be from the model (MATH.md §9).
///
/// A design (SegmentSpec: the model, the observer target, the law) is built once; a plant
/// (a', b', c', d') = (s_a a, s_b b, s_c c, s_d d) is judged by the spectral abscissa of the closed
/// loop M(plant) (ClosedLoop::matrix_for: the plant's coefficients, the observer and the law of the
/// model), on the finite-difference grid of `N` intervals. A plant *fails* when its abscissa is above
/// -required_decay (0: when it is unstable).
///
/// The robust radius r* is the largest r such that no plant of the box
/// s_p in [1 - r, 1 + r] (for each varied parameter p) was found to fail. Each box is searched
/// for its worst plant (its corners, then a local NLopt search from the worst corner, and, when
/// asked, a global one); r is bracketed on the corners' abscissa and narrowed by regula falsi
/// (Illinois), and the box at the final r is searched in full; a failing plant found there shrinks
/// the bracket and the search goes on. A radius is therefore an upper bound in general (a search,
/// not a proof), exact when the worst plant of each box is where the search looks; the worst plant
/// it reports fails, and is a `spectrum --system closed_loop` with the truth.* keys away from being
/// checked.
///
/// Example (examples/headers/robustness.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec design;  // the default segment, output feedback
///   hyperarm::RobustnessAnalysis analysis(design, {.N = 16});
///   hyperarm::RobustRadius r = analysis.radius();
///   // r.radius ~ 0.025: a, b, c, d may each be 2.5 % off; r.worst_scale is a failing plant
///   hyperarm::Margins m = analysis.margins();  // one parameter at a time: how far up, how far down
/// @endcode
#pragma once

#include <functional>

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/parallel.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// The model coefficients that may be off.
enum class Uncertain { a, b, c, d };
/// The names of Uncertain's values.
template <>
struct EnumNames<Uncertain> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Uncertain::a, "a"}, std::pair{Uncertain::b, "b"},
                                    std::pair{Uncertain::c, "c"}, std::pair{Uncertain::d, "d"}};
};

/// Scale factors (s_a, s_b, s_c, s_d) of the model's coefficients: the plant simulated.
using PlantScale = std::array<double, 4>;
/// The model scaled: (s_a a, s_b b, s_c c, s_d d), same l.
PlantCoefficients scaled_plant(const PlantCoefficients& model, const PlantScale& scale);

/// The robustness searches' settings: what is varied, the spectra's grid, the failure criterion,
/// the search's extent and effort.
struct RobustnessOptions {
  std::vector<Uncertain> parameters{Uncertain::a, Uncertain::b, Uncertain::c, Uncertain::d};
  int N = 24;  ///< or the degree, with space = spectral
  SpaceScheme space = SpaceScheme::finite_difference;
  double required_decay = 0;
  double r_max = 0.9;
  double tolerance = 1e-4;  ///< absolute
  int local_evaluations = 40;  ///< from the worst corner (0 = corners only)
  int global_evaluations = 0;  ///< before the local search (0 = off)
  double margin_rise = 4.0;    ///< s_p up to 1 + margin_rise
  int threads = 0;             ///< the results do not depend on it
  ProcessGroup processes;      ///< and over these processes (parallel.hpp); the same results on each

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<RobustnessOptions>& fields() {
    using S = RobustnessOptions;
    static const FieldTable<S> table = {
        field("parameters", &S::parameters, "", "the coefficients that may be off, comma-separated (of a, b, c, d)"),
        field("N", &S::N, Range::count(4, 400), "", "finite-difference intervals of the closed-loop spectra"),
        field("space", &S::space, "", "closed-loop spectra: finite_difference or spectral"),
        field("required_decay", &S::required_decay, Range::nonnegative(), "1/s",
              "a plant fails when its abscissa > -required_decay"),
        field("r_max", &S::r_max, Range::open(0, 1), "", "largest radius searched"),
        field("tolerance", &S::tolerance, Range{0.0, 0.1, true, false}, "", "accuracy of the radius"),
        field("local_evaluations", &S::local_evaluations, Range::count(0, 100000), "",
              "local search (LN_BOBYQA) per box"),
        field("global_evaluations", &S::global_evaluations, Range::count(0, 100000), "",
              "global search (GN_DIRECT_L) per final box"),
        field("margin_rise", &S::margin_rise, Range::positive(), "",
              "margins: a factor is searched up to 1 + margin_rise"),
        field("threads", &S::threads, Range::count(0, 4096), "",
              "threads for the corners of a box and the map (0 = all cores)"),
    };
    return table;
  }
  static constexpr const char* type_name = "RobustnessOptions";  ///< as messages name the type
  /// Throws std::invalid_argument (FieldError for a field's rule) naming "<prefix>.<field>".
  void validate(const std::string& prefix = "robustness") const;
};

/// The worst plant found in one box.
struct WorstPlant {
  PlantScale scale{1, 1, 1, 1};
  double abscissa = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    return std::tuple{member("scale", &WorstPlant::scale, "", "its scale factors of the model's a, b, c, d"),
                      member("abscissa", &WorstPlant::abscissa, "1/s", "of the closed loop on that plant")};
  }
};

/// The robust radius: the largest box of relative model errors with no failing plant found.
/// Its outcome (status.hpp): success, or failed (design refused, eigen-solver failure); its time is the search's.
struct RobustRadius : Outcome {
  double radius = 0;
  bool at_least = false;
  double nominal_abscissa = 0;
  WorstPlant worst;
  PlantCoefficients worst_plant;
  long long evaluations = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RobustRadius;
    return std::tuple{
        member("radius", &R::radius, "", "r*: no failing plant was found in the box of half-width r*"),
        member("at_least", &R::at_least, "", "no failing plant up to r_max: r* >= r_max"),
        member("nominal_abscissa", &R::nominal_abscissa, "1/s", "the model itself (radius 0 when it fails)"),
        member("worst", &R::worst, "", "a failing plant at half-width <= r* + tolerance (when !at_least)"),
        member("worst_plant", &R::worst_plant, "", "worst.scale applied to the model"),
        member("evaluations", &R::evaluations, "", "closed-loop spectra computed")};
  }
};

/// One parameter alone (the others at the model's value): the largest rise and fall of its scale
/// factor with no failing plant on the way (searched on a grid of 40 steps, then bisected).
struct Margin {
  Uncertain parameter = Uncertain::a;
  double rise = 0;
  double fall = 0;
  bool rise_at_least = false;
  bool fall_at_least = false;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    return std::tuple{member("parameter", &Margin::parameter, "", "the parameter varied"),
                      member("rise", &Margin::rise, "", "s_p may go up to 1 + rise"),
                      member("fall", &Margin::fall, "", "s_p may go down to 1 - fall"),
                      member("rise_at_least", &Margin::rise_at_least, "",
                             "no failure up to 1 + margin_rise: rise is a lower bound"),
                      member("fall_at_least", &Margin::fall_at_least, "", "no failure down to 0.01: fall is a lower bound")};
  }
};
/// Every varied parameter's margin.
/// Its outcome (status.hpp): success, or failed (design refused, eigen-solver failure); its time is the searches'.
struct Margins : Outcome {
  std::vector<Margin> margins;
  long long evaluations = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    return std::tuple{member("margins", &Margins::margins, "", "in the order of options.parameters"),
                      member("evaluations", &Margins::evaluations, "", "closed-loop spectra computed")};
  }
};

/// The closed-loop abscissa on a grid of scale factors of two parameters.
/// Its outcome (status.hpp): success, or failed (design refused, eigen-solver failure); its time is the map's.
struct StabilityMap : Outcome {
  Uncertain x = Uncertain::a;
  Uncertain y = Uncertain::c;
  std::vector<double> x_scales;
  std::vector<double> y_scales;
  std::vector<double> abscissa;
  long long evaluations = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = StabilityMap;
    return std::tuple{member("x", &R::x, "", "the parameter along the first axis"),
                      member("y", &R::y, "", "the parameter along the second axis"),
                      member("x_scales", &R::x_scales, "", "x's scale factors"),
                      member("y_scales", &R::y_scales, "", "y's scale factors"),
                      member("abscissa", &R::abscissa, "1/s",
                             "abscissa[i * y_scales.size() + j] at (x_scales[i], y_scales[j])"),
                      member("evaluations", &R::evaluations, "", "closed-loop spectra computed")};
  }
};

/// A plant's stability measure in place of the closed loop's spectral abscissa (the sampled loop's
/// log(rho) / T, export.hpp): of the design's loop with that plant (ClosedLoop::with_truth). Called
/// from several threads at once.
using PlantMeasure = std::function<double(const ClosedLoop& with_plant)>;

/// A square stability map: the two parameters along its axes, its span and its points per axis.
struct MapOptions {
  Uncertain x = Uncertain::a;
  Uncertain y = Uncertain::c;
  double span = 0.3;
  int points = 31;
  /// The rows of the map's options.
  static const FieldTable<MapOptions>& fields() {
    using S = MapOptions;
    static const FieldTable<S> table = {
        field("x", &S::x, "", "stability map: the parameter along x"),
        field("y", &S::y, "", "stability map: the parameter along y"),
        field("span", &S::span, Range::open(0, 1), "", "stability map: scale factors in [1 - span, 1 + span]"),
        field("points", &S::points, Range::count(2, 1000), "", "stability map: points per axis"),
    };
    return table;
  }
  static constexpr const char* type_name = "MapOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule, or y equal to x.
  void validate(const std::string& prefix = "map") const;
};

/// The robustness of one design to errors in the model's coefficients: the closed-loop spectral
/// abscissa on scaled plants, the robust radius, the margins and the stability map.
class RobustnessAnalysis {
 public:
  /// Builds the design once on the grid of options.N (the design's own N is replaced). Throws
  /// std::invalid_argument for invalid options or an invalid design; a design that cannot be
  /// built is !ok() with the loop's message.
  explicit RobustnessAnalysis(const SegmentSpec& design, const RobustnessOptions& options = {});
  /// The same with `measure` in place of the closed loop's spectral abscissa (every search,
  /// the radius, the margins and the map read it; a plant fails when it exceeds -required_decay).
  RobustnessAnalysis(const SegmentSpec& design, const RobustnessOptions& options, PlantMeasure measure);

  ///@{
  /// Whether the design was built, and why not.
  [[nodiscard]] bool ok() const { return loop_.ok(); }
  [[nodiscard]] const std::string& message() const { return loop_.message(); }
  ///@}
  [[nodiscard]] const RobustnessOptions& options() const { return options_; }  ///< the options
  [[nodiscard]] const ClosedLoop& loop() const { return loop_; }  ///< the design's closed loop on the model

  /// The closed-loop spectral abscissa on the plant `scale` (+inf when the eigen-solver fails).
  [[nodiscard]] double abscissa(const PlantScale& scale) const;
  /// The worst plant found in the box of half-width r over the varied parameters; `full` adds the
  /// local (and global) NLopt search to the corners.
  [[nodiscard]] WorstPlant worst_plant(double r, bool full = true) const;

  /// The robust radius over options.parameters, searched as this file's description says.
  [[nodiscard]] RobustRadius radius() const;
  /// Each varied parameter's margin (Margin).
  [[nodiscard]] Margins margins() const;
  /// nx x ny scale factors in [1 - span, 1 + span] for each of x and y (span in (0, 1), n >= 2).
  [[nodiscard]] StabilityMap map(Uncertain x, Uncertain y, double span, int nx, int ny) const;
  /// The square map of `o` (o.points along each axis).
  [[nodiscard]] StabilityMap map(const MapOptions& o) const {
    o.validate("options");
    return map(o.x, o.y, o.span, o.points, o.points);
  }

  /// Closed-loop spectra computed so far by this analysis.
  [[nodiscard]] long long evaluations() const { return evaluations_; }

 private:
  [[nodiscard]] bool fails(double abscissa) const { return !(abscissa <= -options_.required_decay); }
  [[nodiscard]] double first_failure(int index, double direction, double t_max) const;
  /// abscissa() without the count (safe to call from several threads); abscissae() counts them all.
  [[nodiscard]] double uncounted_abscissa(const PlantScale& scale) const;
  [[nodiscard]] std::vector<double> abscissae(const std::vector<PlantScale>& scales) const;

  RobustnessOptions options_;
  ClosedLoop loop_;
  PlantMeasure measure_;
  mutable long long evaluations_ = 0;
};

}  // namespace hyperarm
