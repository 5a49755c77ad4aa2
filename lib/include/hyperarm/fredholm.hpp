/// @file
/// hyperarm/fredholm.hpp — Fredholm equations of the second kind with a kernel that jumps across
/// the diagonal:   g(s) - int_0^l K(s,z) g(z) dz = f(s),   K = k_lower (z < s), k_upper (z > s).
///
/// Nystrom discretisation with product integration: each row's integral is split at z = s_i and
/// each piece [0, s_i], [s_i, l] gets its own rule; the unknown is interpolated from the nodes at
/// the pieces' points. The operator I - K is assembled and factored once, then reused for any
/// number of right-hand sides, the inverse transform and the resolvent kernel.
///
/// Example (examples/headers/fredholm.cpp, compiled and run by the tests):
/// @code
///   auto k0 = [](double s, double z) { return 0.5 * s * z; };    // K(s, z) below the diagonal (z < s)
///   auto k1 = [](double s, double z) { return 0.2 * (s - z); };  // above it (z > s)
///   double l = 1.0;
///   hyperarm::FredholmOperator op(k0, k1, l, {.rule = hyperarm::FredholmRule::gauss_legendre, .nodes = 24});
///   if (!op.ok()) throw std::runtime_error(op.summary().message);
///   hyperarm::FredholmSolution g = op.solve([](double s) { return std::exp(s); });
///   double v = g(0.3), res = g.residual;
/// @endcode
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/quadrature.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// The quadrature of the Nyström discretisation (each integral split at z = s into two pieces).
enum class FredholmRule {
  gauss_legendre,   ///< Gauss–Legendre nodes on [0,l]; Gauss rules on each piece (default; spectral)
  clenshaw_curtis,  ///< Chebyshev extreme points on [0,l]; Clenshaw–Curtis rules on each piece (spectral)
  trapezoid,        ///< uniform nodes; composite trapezoid on each piece (second order)
  naive,            ///< Gauss–Legendre over [0,l] ignoring the diagonal (first order; kept as a test)
};
/// The names of FredholmRule's values.
template <>
struct EnumNames<FredholmRule> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{FredholmRule::gauss_legendre, "gauss_legendre"},
                                    std::pair{FredholmRule::clenshaw_curtis, "clenshaw_curtis"},
                                    std::pair{FredholmRule::trapezoid, "trapezoid"},
                                    std::pair{FredholmRule::naive, "naive"}};
};

/// How I - K is factored: dense LU (Eigen), sparse LU (UMFPACK), or chosen (automatic: dense).
enum class LinearBackend { automatic, dense_lu, umfpack };
/// The names of LinearBackend's values.
template <>
struct EnumNames<LinearBackend> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{LinearBackend::automatic, "automatic"},
                                    std::pair{LinearBackend::dense_lu, "dense_lu"},
                                    std::pair{LinearBackend::umfpack, "umfpack"}};
};

/// The discretisation of a Fredholm operator: rule, nodes, backend, conditioning limit.
struct FredholmOptions {
  FredholmRule rule = FredholmRule::gauss_legendre;
  /// Gauss–Legendre / naive: n nodes; Clenshaw–Curtis: n + 1 points; trapezoid: n panels.
  /// Default 16: the observer gains' error in their equations far below the design's
  /// gains_tolerance (tests/test_observer.cpp, verification/).
  int nodes = 16;
  int piece_points = 0;  ///< of Gauss–Legendre and Clenshaw–Curtis
  /// automatic is dense LU (I - K is dense; bench_observer's BM_FredholmBackend compares the two).
  LinearBackend backend = LinearBackend::automatic;
  double max_condition = 1e10;  ///< of the 1-norm condition estimate

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<FredholmOptions>& fields() {
    using S = FredholmOptions;
    static const FieldTable<S> table = {
        field("rule", &S::rule, "", "Fredholm quadrature rule"),
        field("nodes", &S::nodes, Range::count(2, 2000), "", "Fredholm nodes n"),
        field("piece_points", &S::piece_points, Range::count(0, 1000), "",
              "points of each piece's rule (0 = nodes / 2 + 4)")
            .library(),
        field("backend", &S::backend, "", "linear solver of I - K").library(),
        field("max_condition", &S::max_condition, Range::above(1.0), "",
              "refuse (ill_conditioned) above this condition estimate of I - K")
            .library(),
    };
    return table;
  }
  static constexpr const char* type_name = "FredholmOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "options") const;
};

/// Status of the factorisation (status.hpp): success (I - K factored; solves are available),
/// singular (to working precision), ill_conditioned (estimate above options.max_condition),
/// not_finite (a kernel value was NaN/Inf); no solves unless success.
/// Its outcome (status.hpp): success, or why not (FredholmOperator's status).
struct FredholmSummary : Outcome {
  FredholmRule rule = FredholmRule::gauss_legendre;
  LinearBackend backend = LinearBackend::dense_lu;
  int unknowns = 0;
  double condition_number = -1.0;
  double assemble_time_s = 0.0;
  double factor_time_s = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = FredholmSummary;
    return std::tuple{
      member("rule", &R::rule, "", "the rule used"),
      member("backend", &R::backend, "", "the one used"),
      member("unknowns", &R::unknowns, "", "size of the discrete system"),
      member("condition_number", &R::condition_number, "", "1-norm estimate of cond(I - K); < 0 = not computed"),
      member("assemble_time_s", &R::assemble_time_s, "s", "assembling I - K"),
      member("factor_time_s", &R::factor_time_s, "s", "factoring it")};
  }
};

/// The solution of one solve: node values, interpolant, and the relative residual
/// ||(I - K) g - f||_inf / ||f||_inf of the discrete system.
struct FredholmSolution {
  std::vector<double> nodes;
  std::vector<double> values;
  double residual = -1.0;
  [[nodiscard]] double operator()(double s) const;   ///< g(s) by the interpolant, s in [0, l]
  [[nodiscard]] double derivative(double s) const;   ///< g'(s) by the interpolant
  bool piecewise_linear = false;
  BarycentricInterpolant interpolant;  ///< through the nodes (the spectral rules)
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = FredholmSolution;
    return std::tuple{member("nodes", &R::nodes, "", "the operator's nodes"),
                      member("values", &R::values, "", "g at the nodes"),
                      member("residual", &R::residual, "", "the discrete system's relative residual (< 0 = not computed)"),
                      member("piecewise_linear", &R::piecewise_linear, "", "trapezoid rule: linear between uniform nodes")};
  }
};

/// The operator I - K of a Fredholm equation of the second kind on [0, l],
///   g(s) - int_0^l K(s, z) g(z) dz = f(s),
/// with a kernel that may jump on the diagonal z = s (given by its two sides), discretised by a
/// Nyström rule (FredholmRule) and factored once; every solve reuses the factorisation.
class FredholmOperator {
 public:
  using Kernel = std::function<double(double s, double z)>;  ///< K(s, z) on one side of the diagonal
  FredholmOperator() = default;  ///< not computed
  /// lower: K(s,z) for z <= s; upper: K(s,z) for z >= s. Throws std::invalid_argument on misuse
  /// (l <= 0, nodes < 2, empty kernels); numerical failure is a status.
  FredholmOperator(Kernel lower, Kernel upper, double l, const FredholmOptions& options = {});

  ///@{
  /// The outcome, as on every class of results (ClosedLoop, GoursatSolution): status(), message(), ok().
  [[nodiscard]] Status status() const { return summary_.status; }
  [[nodiscard]] const std::string& message() const { return summary_.message; }
  [[nodiscard]] bool ok() const { return summary_.status == Status::success; }
  ///@}
  [[nodiscard]] const FredholmSummary& summary() const { return summary_; }  ///< the factorisation's summary
  [[nodiscard]] const std::vector<double>& nodes() const { return nodes_; }  ///< the Nyström nodes on [0, l]
  [[nodiscard]] double l() const { return l_; }  ///< the interval's length

  /// (I - K)^{-1} f; throws std::logic_error when !ok().
  [[nodiscard]] FredholmSolution solve(const std::function<double(double)>& f) const;
  /// The same with f given by its values at nodes().
  [[nodiscard]] FredholmSolution solve_values(const std::vector<double>& f) const;
  /// The error of g as a solution of the integral equation itself (not of its discrete system):
  /// max |g(s) - int_0^l K(s,z) g(z) dz - f(s)| over the midpoints between the nodes, each integral
  /// split at z = s and taken by Gauss-Legendre on n + 8 points a side (2n + 8 for the trapezoid and
  /// naive rules), relative to max(1, max|g|).
  [[nodiscard]] double equation_residual(const FredholmSolution& g, const std::function<double(double)>& f) const;
  /// The same for several solutions (of this operator) with their right-hand sides at once: the
  /// kernel values and the interpolation at the check points are shared.
  [[nodiscard]] std::vector<double> equation_residuals(const std::vector<const FredholmSolution*>& gs,
                                                       const std::vector<std::function<double(double)>>& fs) const;
  /// The adjoint equation g(z) - int_0^l K(s,z) g(s) ds = h(z) at the nodes, h given there: the
  /// transpose of the factored system in the nodes' inner product (weights()), so that
  /// sum w_i g_i f_i = sum w_i h_i ((I - K)^{-1} f)_i for every f. For a functional of the solution,
  /// <h, (I - K)^{-1} f>, one solve for all f; g is as smooth as h is. Rule gauss_legendre only
  /// (others throw std::invalid_argument).
  [[nodiscard]] std::vector<double> solve_adjoint_values(const std::vector<double>& h) const;
  /// The nodes' own quadrature weights on [0, l] (Gauss–Legendre, Clenshaw–Curtis or trapezoid).
  [[nodiscard]] const std::vector<double>& weights() const { return weights_; }
  /// (I - K) g at the nodes (the forward transform w = q - K q).
  [[nodiscard]] std::vector<double> apply(const std::vector<double>& g) const;
  /// Resolvent kernel R with (I - K)^{-1} = I + R: R(s_i, z_j) at the nodes (row-major n x n),
  /// from R(., z) - K R(., z) = K(., z) with the same factorisation.
  [[nodiscard]] std::vector<double> resolvent_kernel() const;
  /// The assembled matrix I - K (row-major), for inspection and tests.
  [[nodiscard]] const std::vector<double>& matrix() const { return matrix_; }

 private:
  struct Factor;
  Kernel lower_, upper_;
  double l_ = 1.0;
  FredholmOptions options_;
  FredholmSummary summary_;
  std::vector<double> nodes_, bary_, weights_;
  std::vector<double> matrix_;
  std::shared_ptr<const Factor> factor_;
  [[nodiscard]] std::vector<double> solve_raw(const std::vector<double>& f) const;
  [[nodiscard]] FredholmSolution make_solution(std::vector<double> values,
                                               const std::vector<double>& f) const;
};

}  // namespace hyperarm
