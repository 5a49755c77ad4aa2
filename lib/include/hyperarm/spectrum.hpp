/// @file
/// hyperarm/spectrum.hpp — the spectral proof of an observer design.
///
/// The observer error q~ = q - q^ obeys (MATH.md §2)
///   q~_tt = a q~_ss + b q~_t + c q~ - k10(s) q~(t,0) - k11(s) q~(t,l),
///   q~_s(t,0) = -k00 q~(t,0),   q~_s(t,l) = -k01 q~(t,l).
/// Semi-discretised in s it reads q'' = A q + b q' with A the discrete spatial operator; since the
/// damping is the scalar b, every eigenvalue mu of A gives the pair lambda = b/2 ± sqrt(b^2/4 + mu).
/// The design is proven when the slowest lambdas equal the target spectrum (observer.hpp).
///
/// Example (examples/headers/spectrum.cpp, compiled and run by the tests):
/// @code
///   auto design = hyperarm::design_observer(plant, target);
///   hyperarm::SpectrumOptions options{.discretisation = hyperarm::Discretisation::collocation, .N = 32};
///   auto spec = hyperarm::error_system_spectrum(design, options);
///   double abscissa = spec.spectral_abscissa;  // b/2 for a decaying target
///   double err = hyperarm::max_mode_error(spec.eigenvalues, hyperarm::observer_target(design, 5), 5);
/// @endcode
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "hyperarm/names.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// How a spectrum's operator is discretised in s.
enum class Discretisation {
  finite_difference,  ///< second-order central differences, ghost nodes for the Robin conditions
  collocation,        ///< Chebyshev collocation, boundary values eliminated through the Robin conditions
};
/// The names of Discretisation's values ("fd" is accepted for finite_difference).
template <>
struct EnumNames<Discretisation> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Discretisation::finite_difference, "finite_difference"},
                                    std::pair{Discretisation::collocation, "collocation"},
                                    std::pair{Discretisation::finite_difference, "fd"}};  ///< alias
};

/// A spectrum's own error estimate: the `modes` eigenvalues of smallest modulus (the resolved end of
/// the spectrum; a discretisation's far modes, such as the real ones a boundary damping puts at
/// -O(N), are excluded even when they are printed first) against the nearest ones of the
/// same system at N/2, relative to max(1, |lambda|); for second-order finite differences divided by
/// 2^2 - 1 (Richardson), for collocation taken as it is (it bounds the coarser spectrum's error, so
/// it overestimates the finer one's). Needs N/2 >= 4.
struct SpectrumCheck {
  int modes = 0;
  double tolerance = 0.0;  ///< an estimate above it makes the result inaccurate

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<SpectrumCheck>& fields() {
    using S = SpectrumCheck;
    static const FieldTable<S> table = {
        field("modes", &S::modes, Range::count(0, 10000), "",
              "slowest eigenvalues checked against N/2 (0 = no estimate)")
            .library(),
        field("tolerance", &S::tolerance, Range::nonnegative(), "",
              "relative error allowed of the printed eigenvalues, estimated against N/2 (0 = no check)"),
    };
    return table;
  }
  static constexpr const char* type_name = "SpectrumCheck";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "check") const;
};

/// How the observer error system's spectrum is computed: discretisation, size, accuracy check.
struct SpectrumOptions {
  Discretisation discretisation = Discretisation::finite_difference;
  int N = 400;
  SpectrumCheck check{};

  /// Its own fields (fields.hpp); `check` has its table (SpectrumCheck).
  static const FieldTable<SpectrumOptions>& fields() {
    using S = SpectrumOptions;
    static const FieldTable<S> table = {
        field("discretisation", &S::discretisation, "", "error-system discretisation"),
        field("N", &S::N, Range::count(4, 4000), "", "intervals (finite_difference) or degree (collocation)"),
    };
    return table;
  }
  /// The members with tables of their own (fields.hpp).
  static constexpr auto parts() {
    return std::tuple{part("check", &SpectrumOptions::check, "the error estimate and its tolerance")};
  }
  static constexpr const char* type_name = "SpectrumOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "options") const;
};

/// A computed spectrum: the eigenvalues, the abscissa, the error estimate.
/// Its outcome (status.hpp): success, failed (no convergence), not_finite (matrix), inaccurate (estimate above the tolerance) or unverified (no estimate could be made for a tolerance); its time is the computation's.
struct SpectrumResult : Outcome {
  Discretisation discretisation = Discretisation::finite_difference;
  int N = 0;
  std::vector<std::complex<double>> spatial;
  std::vector<std::complex<double>> eigenvalues;
  double spectral_abscissa = 0.0;
  double error_estimate = -1.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = SpectrumResult;
    return std::tuple{
      member("discretisation", &R::discretisation, "", "the discretisation used"),
      member("N", &R::N, "", "its size"),
      member("spatial", &R::spatial, "", "eigenvalues mu of A, largest real part first"),
      member("eigenvalues", &R::eigenvalues, "", "lambda pairs, slowest first (see slowest_modes)"),
      member("spectral_abscissa", &R::spectral_abscissa, "1/s", "max Re lambda"),
      member("error_estimate", &R::error_estimate, "", "SpectrumCheck's estimate; < 0: not estimated")};
  }
};

/// The observer error system of a successful design.
SpectrumResult error_system_spectrum(const ObserverDesign& design, const SpectrumOptions& options = {});

/// max Re over `values` (-inf when empty).
double spectral_abscissa(const std::vector<std::complex<double>>& values);

/// The m slowest of `values`: ordered by |Im| ascending, then Re descending (the CLI's order).
std::vector<std::complex<double>> slowest_modes(std::vector<std::complex<double>> values, int m);

/// The relative distance of each of the m `fine` values of smallest modulus to the nearest `coarse` value,
/// maximised: max_k min_j |fine_k - coarse_j| / max(1, |fine_k|) (0 when either is empty).
double spectrum_difference(const std::vector<std::complex<double>>& fine,
                           const std::vector<std::complex<double>>& coarse, int m);

/// Applies `check` to `fine`, given the spectrum of the same system at N/2 (`coarse`) and whether
/// the discretisation is second order: sets error_estimate, and status inaccurate with a message
/// naming `raise` when the estimate exceeds the tolerance. A failed `coarse` makes a successful
/// `fine` unverified when the check has a tolerance (mark_unverified).
void apply_spectrum_check(SpectrumResult& fine, const SpectrumResult& coarse, const SpectrumCheck& check,
                          bool second_order, const std::string& raise);
/// When `check` asks for a tolerance and the spectrum at N = `coarse_N` cannot be computed: a
/// successful `fine` becomes Status::unverified, its message naming `raise`.
void mark_unverified(SpectrumResult& fine, const SpectrumCheck& check, const std::string& raise, int coarse_N);

/// max_k |lambda_k - target_k| / |target_k| over the m slowest of each (the spectral proof's measure).
double max_mode_error(const std::vector<std::complex<double>>& eigenvalues,
                      const std::vector<std::complex<double>>& target, int m);
/// The target spectrum of a design's observer error system (observer.hpp), enough modes for m values.
std::vector<std::complex<double>> observer_target(const ObserverDesign& design, int m);

}  // namespace hyperarm
