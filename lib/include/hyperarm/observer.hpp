/// @file
/// hyperarm/observer.hpp — boundary observer design (MATH.md §2–5).
///
///   q^_tt = a q^_ss + b q^_t + c q^ + k10(s)(y0 - q^(t,0)) + k11(s)(yl - q^(t,l))
///   q^_s(t,0) = k00 (y0 - q^(t,0)),   q^_s(t,l) = k01 (yl - q^(t,l)) + d tau
///
/// The gains come from the kernels k0, k1 (kernels.hpp) and the Fredholm equations
///   k10 - K k10 = -a k0_z(s,0) - a k00 k0(s,0)        (4.23), corrected
///   k11 - K k11 =  a k1_z(s,l) + a k01 k1(s,l)        (4.24), corrected
/// solved with one factorisation of I - K (fredholm.hpp). Variant "paper" keeps the printed
/// (4.23)-(4.24), without the k00 and k01 terms (erratum E3).
///
/// Example (examples/headers/observer.cpp, compiled and run by the tests):
/// @code
///   auto design = hyperarm::design_observer(plant, {.cbar = -2, .theta = 0.5});
///   if (!design.ok()) std::cerr << design.message;
///   double g = design.k10(0.4);
/// @endcode
#pragma once

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "hyperarm/fredholm.hpp"
#include "hyperarm/kernels.hpp"

namespace hyperarm {

/// Which observer: the corrected design (MATH.md §2-5) or the paper's as printed (errata).
enum class ObserverVariant { corrected, paper };
/// The names of ObserverVariant's values.
template <>
struct EnumNames<ObserverVariant> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{ObserverVariant::corrected, "corrected"},
                                    std::pair{ObserverVariant::paper, "paper"}};
};

/// How an observer is designed: the variant, the kernels' and the gains' solvers and checks.
struct ObserverDesignOptions {
  ObserverVariant variant = ObserverVariant::corrected;
  bool closed_form_kernels = true;  ///< otherwise `kernel` decides
  /// A design's kernels must meet their own error estimate to 1e-3 x max(1, max|K|) (solve_goursat
  /// alone checks nothing unless asked): a design on an unresolved kernel is kernel_failed.
  GoursatOptions kernel{.tolerance = 1e-3};
  FredholmOptions fredholm{};
  /// The residual is equation_residual; above the tolerance the design is refused as inaccurate
  /// (raise fredholm.nodes); with 0 the residual is not computed.
  double gains_tolerance = 1e-3;

  /// Its own fields (fields.hpp); `kernel` and `fredholm` have their tables (GoursatOptions,
  /// FredholmOptions).
  static const FieldTable<ObserverDesignOptions>& fields() {
    using S = ObserverDesignOptions;
    static const FieldTable<S> table = {
        field("variant", &S::variant, "", "corrected (MATH.md) or paper (printed (4.23)-(4.24))"),
        field("closed_form_kernels", &S::closed_form_kernels, "",
              "use the exact kernels whenever they exist (constant c)")
            .library(),
        field("gains_tolerance", &S::gains_tolerance, Range::nonnegative(), "",
              "error allowed of the gains in their integral equations (0 = no check)"),
    };
    return table;
  }
  /// The members with tables of their own (fields.hpp).
  static constexpr auto parts() {
    using S = ObserverDesignOptions;
    return std::tuple{part("kernel", &S::kernel, "the kernels' solver"),
                      part("fredholm", &S::fredholm, "the gains' Fredholm equations")};
  }
  static constexpr const char* type_name = "ObserverDesignOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" ("<prefix>.kernel.grid", ...).
  void validate(const std::string& prefix = "options") const;
};

/// Status of a design (status.hpp): success (gains computed; warnings may still say the target
/// does not decay), kernel_failed (message says why; no gains), transform_failed (I - K singular,
/// ill-conditioned or not finite; no gains, ever).
/// Its outcome (status.hpp): as described above; its time is the whole design's.
struct ObserverDesign : Outcome {
  std::vector<std::string> warnings;
  ObserverVariant variant = ObserverVariant::corrected;
  PlantCoefficients plant;
  ObserverTarget target;
  ReactionProfile reaction;  ///< c(s) when the design used a profile; empty = plant.c
  ObserverKernels kernels;   ///< k0, k1 and their boundary gains
  double k00 = 0.0;
  double k01 = 0.0;
  FredholmSolution k10;
  FredholmSolution k11;
  double condition_number = -1.0;
  double residual = -1.0;
  double equation_residual = -1.0;
  double predicted_decay_rate = 0.0;
  double kernel_time_s = 0.0;
  double gains_time_s = 0.0;
  std::shared_ptr<const FredholmOperator> transform;  ///< I - K, factored (inverse transform, resolvent)
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ObserverDesign;
    return std::tuple{
      member("warnings", &R::warnings, "", "e.g. target does not decay (b >= 0 or cbar >= 0)"),
      member("variant", &R::variant, "", "the variant designed"),
      member("plant", &R::plant, "", "the model designed for"),
      member("target", &R::target, "", "the target designed for"),
      member("k00", &R::k00, "", "the boundary gain at s = 0 (kernels.k00)"),
      member("k01", &R::k01, "", "the boundary gain at s = l (kernels.k01)"),
      member("k10", &R::k10, "", "the gain k10(s) (callable, with its nodes and values)"),
      member("k11", &R::k11, "", "the gain k11(s)"),
      member("condition_number", &R::condition_number, "", "of I - K (1-norm estimate)"),
      member("residual", &R::residual, "", "max relative residual of the two gain solves (discrete)"),
      member("equation_residual", &R::equation_residual, "", "max error of the two gains in the integral equations themselves (FredholmOperator::equation_residual); -1 when not computed (options.gains_tolerance = 0)"),
      member("predicted_decay_rate", &R::predicted_decay_rate, "1/s", "min over target modes of -Re lambda_n (<= |b|/2)"),
      member("kernel_time_s", &R::kernel_time_s, "s", "the kernels' solve"),
      member("gains_time_s", &R::gains_time_s, "s", "the gains' factorisation, solves and check")};
  }
};

/// The observer of MATH.md §2-5 for `plant` and `target`: kernels k0, k1 (closed forms when c is
/// constant and options.closed_form_kernels, else options.kernel), k00, k01, and the gains k10, k11
/// from their Fredholm equations (options.fredholm), factored once. `c`: a reaction profile c(s)
/// instead of plant.c. Failures (a kernel, the transform, the gains above gains_tolerance) are the
/// status, with a message.
ObserverDesign design_observer(const PlantCoefficients& plant, const ObserverTarget& target,
                               const ObserverDesignOptions& options = {}, const ReactionProfile& c = {});

/// Target spectrum (MATH.md §5): lambda_n± = b/2 ± sqrt(b^2/4 - omega_n^2), omega_n^2 = a (n pi/l)^2 - cbar,
/// for n = 0 .. modes-1, both roots each (2 * modes values, '+' root first).
std::vector<std::complex<double>> target_spectrum(double a, double b, double cbar, double l, int modes);
/// min over all modes of -Re lambda_n (the slowest decay rate of the target; <= |b|/2; <= 0 means no decay).
double predicted_decay_rate(double a, double b, double cbar, double l);

}  // namespace hyperarm
