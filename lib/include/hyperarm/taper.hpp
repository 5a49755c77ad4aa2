/// @file
/// hyperarm/taper.hpp — a tapered segment: stiffness, inertia and foundation that vary along the arm,
/// and the change of variables that brings it to the uniform machinery (MATH.md §12).
///
///   I_rho(s) q_tt + b1(s) q_t = (EI(s) q_s)_s - c1(s) q,   q_s(t,0) = 0,   EI(l) q_s(t,l) = tau
///
/// with EI = EI_ref e(s), I_rho = I_ref i(s), c1 = c1_ref r(s) and proportional damping
/// b1 / I_rho = -b. In the plant's normalised form (plant.hpp, the reference values a, b, c, d):
///
///   q_tt = (a / i) (e q_s)_s + b q_t + c (r / i) q,   q_s(t,0) = 0,   q_s(t,l) = d tau / e(l)
///
/// (with an additive reaction w, Taper::reaction_fn, c r is c r + w throughout).
///
/// The travel time sigma = int_0^s sqrt(i / (a e)) and the gauge u = m q, m = (e i)^(1/4) give
///
///   u_tt = u_sigma_sigma + b u_t + c~(sigma) u,   c~ = (c r + w) / i - m_sigma_sigma / m
///   u_sigma(0) = alpha_0 u(0),   u_sigma(L) = alpha_L u(L) + (sqrt(a) d / m(l)) tau,   alpha = m_sigma / m
///
/// a uniform segment (a = 1, length L = sigma(l)) with a reaction profile and Robin ends.
///
/// Example (examples/headers/taper.cpp, compiled and run by the tests):
/// @code
///   hyperarm::Taper cone{.law = hyperarm::TaperLaw::cone, .radius_ratio = 0.5};
///   hyperarm::LiouvilleMap map = hyperarm::liouville_map(hyperarm::PlantCoefficients{}, cone);
///   if (!map.ok()) throw std::runtime_error(map.message);
///   double travel = map.L;                         // sigma(l)
///   double reaction = map.reaction(0.5 * travel);  // c~ at the middle
/// @endcode
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/quadrature.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// How a tapered segment's profiles are given.
enum class TaperLaw {
  uniform,     ///< e = i = r = 1: today's segment
  cone,        ///< radius r(s) = 1 - (1 - radius_ratio) s / l: e, i ~ r^4 and r ~ r^2, each of mean 1
  polynomial,  ///< e, i, r as polynomials in x = s / l (coefficients, constant first; empty = 1)
  table,       ///< e, i, r as least-squares Chebyshev fits to samples at `positions` (MATH.md §12)
};
/// The names of TaperLaw's values.
template <>
struct EnumNames<TaperLaw> {
  /// (value, name) pairs.
  static constexpr std::array table{
      std::pair{TaperLaw::uniform, "uniform"}, std::pair{TaperLaw::cone, "cone"},
      std::pair{TaperLaw::polynomial, "polynomial"}, std::pair{TaperLaw::table, "table"}};
};

/// The relative profiles e(s) = EI / EI_ref, i(s) = I_rho / I_ref, r(s) = c1 / c1_ref of a segment.
struct Taper {
  TaperLaw law = TaperLaw::uniform;
  double radius_ratio = 0.5;  ///< a ratio of 1000 would make EI vary by 1e12
  std::vector<double> stiffness;
  std::vector<double> inertia;
  std::vector<double> foundation;
  std::vector<double> positions;
  int fit_degree = 0;
  double fit_tolerance = 1e-2;  ///< a fit cannot miss by less than rounding
  ///@{
  /// Library: the profiles as functions of s on [0, l], in place of `law` where set.
  std::function<double(double)> stiffness_fn, inertia_fn, foundation_fn;
  ///@}
  /// Library: an additive reaction w(s) in the normalised plant's units (those of c), so that the
  /// reaction is c r(s) + w(s) (reaction()): a load that is not a multiple of c, such as a weight's
  /// linearised moment (MATH.md §14, §15). Empty = 0.
  std::function<double(double)> reaction_fn;

  /// The fields (fields.hpp) and the type's name; the functions are the library's alone.
  static const FieldTable<Taper>& fields() {
    using S = Taper;
    static const FieldTable<S> table = {
        field("law", &S::law, "", "how the profiles are given: uniform, cone, polynomial or table"),
        field("radius_ratio", &S::radius_ratio, Range::open(0.0, 1e3), "",
              "cone: tip radius / base radius (EI, I_rho ~ r^4, c1 ~ r^2, each of mean 1)"),
        field("stiffness", &S::stiffness, "",
              "EI / EI_ref: polynomial, in powers of s/l, constant first; table, at positions (empty = 1)"),
        field("inertia", &S::inertia, "",
              "I_rho / I_ref: polynomial, in powers of s/l, constant first; table, at positions (empty = 1)"),
        field("foundation", &S::foundation, "",
              "c1 / c1_ref: polynomial, in powers of s/l, constant first; table, at positions (empty = 1)"),
        field("positions", &S::positions, "", "table: the samples' s/l, increasing from 0 to 1"),
        field("fit_degree", &S::fit_degree, Range::count(0, 48), "",
              "table: the least-squares Chebyshev fits' degree (0 = min(n - 1, 2 sqrt(n)) for n samples)"),
        field("fit_tolerance", &S::fit_tolerance, Range::closed(1e-12, 1.0), "",
              "table: the largest miss of a sample allowed, relative to the largest sample"),
    };
    return table;
  }
  static constexpr const char* type_name = "Taper";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule; for a table, also for
  /// positions that do not increase from 0 to 1, a profile whose number of samples differs from the
  /// positions', and a fit that misses a sample by more than fit_tolerance (naming the sample).
  void validate(const std::string& prefix = "taper") const;
  /// A table's least-squares fits: their degree and largest miss of a sample, relative to the
  /// largest sample (the worst of the three profiles; degree 0 and miss 0 for the other laws).
  struct Fit {
    int degree = 0;         ///< the fits' Chebyshev degree in s / l
    double residual = 0.0;  ///< max |fit - sample| / max |sample| over the three profiles
  };
  [[nodiscard]] Fit table_fit() const;  ///< the table's fits (a table's structure checked first)
  /// True when every profile is the constant 1 and there is no additive reaction (the uniform
  /// segment, designed as before).
  [[nodiscard]] bool is_uniform() const;
  ///@{
  /// The relative profiles at s in [0, l].
  [[nodiscard]] double e(double s, double l) const;
  [[nodiscard]] double i(double s, double l) const;
  [[nodiscard]] double r(double s, double l) const;
  ///@}
  /// The normalised plant's reaction c1 / I_ref at s for the reference value c: c r(s) + w(s).
  [[nodiscard]] double reaction(double c, double s, double l) const;
};

/// The change of variables of a tapered segment (the file's description), tabulated on Chebyshev
/// points of [0, l] and read back by barycentric interpolation: spectrally accurate for smooth
/// profiles. A profile that is not positive or not finite at a point is a FieldError naming it and
/// the point; profiles too rough for a reaction accurate to `tolerance` at degree 256 are
/// status inaccurate.
/// Its outcome (status.hpp): success, or inaccurate (profiles too rough).
struct LiouvilleMap : Outcome {
  double l = 1.0;
  double L = 1.0;
  double alpha0 = 0.0;
  double alphaL = 0.0;
  int degree = 0;
  double roughness = 0.0;
  PlantCoefficients transformed;
  [[nodiscard]] double sigma(double s) const;                  ///< sigma(s)
  [[nodiscard]] double sigma_rate(double s) const;             ///< d sigma / ds = sqrt(i / (a e))
  [[nodiscard]] double s_of(double sigma) const;               ///< the inverse map s(sigma)
  [[nodiscard]] double gauge(double s) const;                  ///< m(s) = (e i)^(1/4)
  [[nodiscard]] double reaction(double sigma) const;           ///< c~(sigma)
  [[nodiscard]] double reaction_integral(double sigma) const;  ///< int_0^sigma c~
  /// The steady shape phi(s): (a e phi')' + (c r + w) phi = 0, phi(0) = 1, phi'(0) = 0 (and phi'(s)).
  [[nodiscard]] double steady_shape(double s) const;
  [[nodiscard]] double steady_shape_derivative(double s) const;  ///< phi'(s)

  ///@{
  /// The tabulations: in s (sigma, its rate, the gauge, the reaction, the steady shape) and in sigma
  /// (the reaction and its antiderivative).
  BarycentricInterpolant sigma_, rate_, gauge_, reaction_s_, phi_, reaction_, reaction_integral_;
  ///@}
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = LiouvilleMap;
    return std::tuple{
      member("l", &R::l, "", "the segment's length"),
      member("L", &R::L, "s", "its travel time sigma(l)"),
      member("alpha0", &R::alpha0, "", "m_sigma / m at s = 0 (the transformed plant's Robin coefficient there)"),
      member("alphaL", &R::alphaL, "", "m_sigma / m at s = l"),
      member("degree", &R::degree, "", "Chebyshev degree of the tabulation"),
      member("roughness", &R::roughness, "", "the reaction's Chebyshev tail, relative (<= tolerance when ok())"),
      member("transformed", &R::transformed, "", "the transformed plant: a = 1, the same b, c = 0 (the reaction is c~), d = sqrt(a) d / m(l), l = L")};
  }
};

/// The map of `plant` with `taper` (validated), degree 0 = chosen by the reaction's Chebyshev tail
/// (16, 32, ... up to 256, until <= tolerance relative to max |c~| + (pi / L)^2; the second
/// derivative in c~ costs about degree^4 x 1e-16 of rounding, so the smallest degree that passes is kept).
LiouvilleMap liouville_map(const PlantCoefficients& plant, const Taper& taper, int degree = 0,
                           double tolerance = 1e-10);

/// The reachable reference of a tapered segment through `tip_angle` (MATH.md §6, §12): amplitude
/// A = tip / phi(l), steady torque tau_r = A e(l) phi'(l) / d; no_solution when phi(l) vanishes.
ReachableReference reachable_reference(const PlantCoefficients& p, const LiouvilleMap& map,
                                       const Taper& taper, double tip_angle);

}  // namespace hyperarm
