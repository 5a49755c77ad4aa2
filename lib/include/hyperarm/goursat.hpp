/// @file
/// hyperarm/goursat.hpp — the canonical Goursat problem on a triangle and its four solvers.
///
///     K_xx - K_yy = lambda(x,y) K + f(x,y)   on  T = {0 <= y <= x <= L}
///     K(x,x) = h(x)                           (data on the characteristic diagonal)
///     K_y(x,0) = g(x) + beta K(x,0)  (Neumann, Robin when beta != 0)   or   K(x,0) = g(x)  (Dirichlet)
///
/// Every backstepping kernel of hyperarm (observer k0, k1; controller kappa) is this problem
/// under a change of variables (kernels.hpp, MATH.md §4). Four methods behind one interface:
///
///   exact       Bessel closed forms for constant lambda, f = 0, g = 0, affine h (MATH.md §4)
///   marching    O(N^2) second-order scheme on the characteristic lattice
///   high_order  spectral: Chebyshev interpolant on the collapsed square (x, t = y/x),
///               values from the characteristic integral equation (Picard, or dense LU)
///   sparse      the marching discretisation assembled as one sparse system, UMFPACK
///
/// Example (examples/headers/goursat.cpp, compiled and run by the tests):
/// @code
///   hyperarm::GoursatProblem p;
///   p.L = 1.0;
///   p.lambda = hyperarm::Field2::constant(-5.0);
///   p.h = hyperarm::Field1::affine(0.0, 2.5);  // h(x) = -lambda x / 2
///   auto sol = hyperarm::solve_goursat(p, {.method = hyperarm::GoursatMethod::high_order});
///   hyperarm::KernelValue v = sol.evaluate(0.7, 0.2);  // K, K_x, K_y
/// @endcode
///
/// Characteristic coordinates used throughout: xi = x + y, eta = x - y, so that
/// K_xx - K_yy = 4 K_{xi eta}; T becomes {0 <= eta <= xi, xi + eta <= 2L}.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// Samples v_0 .. v_{n-1} of a function on the uniform grid t_i = lo + i (hi - lo) / (n - 1), read
/// back by local cubic Lagrange interpolation through the four nearest samples: exact for cubics,
/// fourth order in the spacing, continuous but not smooth at the samples. n >= 4, all finite,
/// lo < hi; evaluation outside [lo, hi] (beyond 1e-12 of its length) throws std::invalid_argument.
class UniformSamples {
 public:
  /// Takes the samples v_i at t_i; throws std::invalid_argument naming what is wrong.
  UniformSamples(std::vector<double> values, double lo, double hi);
  [[nodiscard]] double operator()(double t) const;  ///< the interpolant at t in [lo, hi]
  [[nodiscard]] const std::vector<double>& values() const { return v_; }  ///< the samples v_i
  [[nodiscard]] double lo() const { return lo_; }  ///< the first abscissa
  [[nodiscard]] double hi() const { return hi_; }  ///< the last abscissa

 private:
  std::vector<double> v_;
  double lo_ = 0.0, hi_ = 1.0, step_ = 1.0;
};

/// A coefficient on the triangle: a constant, a function of (x, y), or a function of one of them.
/// A one-variable field is evaluated once per lattice line (marching, sparse) instead of once per
/// node: of_y(beta) for PDEControlGym's lambda = beta(y), of_x for c(x) in the arm's kernels.
class Field2 {
 public:
  using Fn = std::function<double(double, double)>;  ///< a function of (x, y)
  using Fn1 = std::function<double(double)>;        ///< a function of one variable
  /// Values at n points in one call (out[i] = f(x[i], y[i]) or f(t[i])): for functions that are
  /// cheaper by the array (numpy's, a GPU's). The solvers gather their points and call it once
  /// per set of points; the pointwise function is kept for single evaluations.
  using Batch = std::function<void(const double* x, const double* y, double* out, std::size_t n)>;
  /// The one-variable batch evaluator (out[i] = f(t[i])).
  using Batch1 = std::function<void(const double* t, double* out, std::size_t n)>;
  /// What the field is: a constant, a function of (x, y), of x alone or of y alone.
  enum class Kind { constant, function, of_x, of_y };
  Field2() = default;  ///< zero
  static Field2 constant(double v);  ///< (x, y) -> v
  static Field2 function(Fn fn);     ///< (x, y) -> fn(x, y)
  static Field2 of_x(Fn1 fn);  ///< (x, y) -> fn(x)
  static Field2 of_y(Fn1 fn);  ///< (x, y) -> fn(y)
  ///@{
  /// A function of x (or of y) given by its samples on a uniform grid (UniformSamples).
  static Field2 of_x(UniformSamples samples) { return of_x(Fn1(std::move(samples))); }
  static Field2 of_y(UniformSamples samples) { return of_y(Fn1(std::move(samples))); }
  ///@}
  ///@{
  /// The same with a batch evaluator beside the pointwise one (both must give the same values).
  static Field2 function(Fn fn, Batch batch);
  static Field2 of_x(Fn1 fn, Batch1 batch);
  static Field2 of_y(Fn1 fn, Batch1 batch);
  ///@}
  /// out[i] = (*this)(x[i], y[i]), i < n, by the batch evaluator when there is one.
  void evaluate(const double* x, const double* y, double* out, std::size_t n) const;
  /// out[i] = one_variable()(t[i]) for an of_x / of_y field.
  void evaluate_one_variable(const double* t, double* out, std::size_t n) const;
  [[nodiscard]] Kind kind() const { return kind_; }                           ///< what the field is
  [[nodiscard]] bool is_constant() const { return kind_ == Kind::constant; }  ///< kind() == constant
  [[nodiscard]] double constant_value() const { return c_; }  ///< the constant (0 unless is_constant())
  [[nodiscard]] bool is_zero() const { return kind_ == Kind::constant && c_ == 0.0; }  ///< the constant 0
  /// The one-variable function of an of_x or of_y field (empty otherwise).
  [[nodiscard]] const Fn1& one_variable() const { return fn1_; }
  /// The value at (x, y).
  [[nodiscard]] double operator()(double x, double y) const {
    switch (kind_) {
      case Kind::constant: return c_;
      case Kind::function: return fn_(x, y);
      case Kind::of_x: return fn1_(x);
      case Kind::of_y: return fn1_(y);
    }
    return c_;
  }

 private:
  static Field2 one_variable(Kind kind, Fn1 fn, Batch1 batch, const char* name);
  Kind kind_ = Kind::constant;
  double c_ = 0.0;
  Fn fn_;
  Fn1 fn1_;
  Batch batch_;
  Batch1 batch1_;
};

/// The names of Field2::Kind's values (names.hpp).
template <>
struct EnumNames<Field2::Kind> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Field2::Kind::constant, "constant"},
                                    std::pair{Field2::Kind::function, "function"},
                                    std::pair{Field2::Kind::of_x, "of_x"}, std::pair{Field2::Kind::of_y, "of_y"}};
};

/// Data on a line: an affine function alpha + beta x, or a function of x.
class Field1 {
 public:
  using Fn = std::function<double(double)>;  ///< a function of x
  Field1() = default;  ///< zero
  static Field1 affine(double alpha, double beta);  ///< x -> alpha + beta x
  static Field1 constant(double alpha) { return affine(alpha, 0.0); }  ///< x -> alpha
  static Field1 function(Fn fn);                                       ///< x -> fn(x)
  /// A function given by its samples on a uniform grid (UniformSamples).
  static Field1 samples(UniformSamples samples) { return function(Fn(std::move(samples))); }
  /// With a batch evaluator beside the pointwise one (see Field2::Batch1).
  static Field1 function(Fn fn, Field2::Batch1 batch);
  /// out[i] = (*this)(x[i]), i < n, by the batch evaluator when there is one.
  void evaluate(const double* x, double* out, std::size_t n) const;
  [[nodiscard]] bool is_affine() const { return !fn_; }  ///< alpha + beta x, not a function
  [[nodiscard]] bool is_zero() const { return !fn_ && alpha_ == 0.0 && beta_ == 0.0; }  ///< the constant 0
  [[nodiscard]] double alpha() const { return alpha_; }  ///< alpha of an affine field (0 otherwise)
  [[nodiscard]] double beta() const { return beta_; }    ///< beta of an affine field (0 otherwise)
  /// The value at x.
  [[nodiscard]] double operator()(double x) const { return fn_ ? fn_(x) : alpha_ + beta_ * x; }

 private:
  double alpha_ = 0.0, beta_ = 0.0;
  Fn fn_;
  Field2::Batch1 batch_;
};

/// The condition on the edge y = 0: K_y(x, 0) = g(x) (Neumann) or K(x, 0) = g(x) (Dirichlet).
enum class EdgeCondition { neumann, dirichlet };
/// The four solvers (see the file's description).
enum class GoursatMethod { exact, marching, high_order, sparse };

/// The names of EdgeCondition's values.
template <>
struct EnumNames<EdgeCondition> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{EdgeCondition::neumann, "neumann"},
                                    std::pair{EdgeCondition::dirichlet, "dirichlet"}};
};
/// The names of GoursatMethod's values ("high-order" is accepted for high_order).
template <>
struct EnumNames<GoursatMethod> {
  /// (value, name) pairs.
  static constexpr std::array table{
      std::pair{GoursatMethod::exact, "exact"}, std::pair{GoursatMethod::marching, "marching"},
      std::pair{GoursatMethod::high_order, "high_order"}, std::pair{GoursatMethod::sparse, "sparse"},
      std::pair{GoursatMethod::high_order, "high-order"}};  ///< alias
};

/// The problem above: the triangle's side, the edge condition, lambda, f and the data h, g.
struct GoursatProblem {
  double L = 1.0;  ///< side of the triangle, > 0
  EdgeCondition edge = EdgeCondition::neumann;  ///< which condition g imposes on y = 0
  Field2 lambda;  ///< reaction coefficient lambda(x, y)
  Field2 f;       ///< forcing f(x, y)
  Field1 h;       ///< diagonal data K(x, x)
  Field1 g;       ///< edge data: K_y(x, 0) or K(x, 0)
  /// Neumann edge only: beta in K_y(x, 0) = g(x) + beta K(x, 0), a Robin edge (the controller kernel
  /// of a tapered segment, MATH.md §12). 0 = the Neumann edge. Finite; the exact method needs 0.
  double robin = 0.0;

  /// Throws std::invalid_argument: L must be > 0 and finite; constants finite; for the
  /// Dirichlet edge, h(0) = g(0) (corner compatibility) and robin = 0.
  void validate(const std::string& prefix = "goursat") const;
};

/// True when the exact method applies: constant lambda, f = 0, g = 0, robin = 0, affine h, and for
/// the Dirichlet edge h(0) = 0.
bool has_closed_form(const GoursatProblem& p);

/// How solve_goursat() solves: the method, its resolution, its accuracy check.
struct GoursatOptions {
  GoursatMethod method = GoursatMethod::high_order;
  /// marching / sparse: M intervals along the edge y = 0; the characteristic lattice has
  /// (M + 1)^2 nodes with spacing H = L / M in xi and eta. exact: the tabulation lattice.
  int grid = 128;
  /// high_order: (n + 1)^2 nodes, degree n in x and in t = y/x.
  int degree = 16;
  int quadrature_points = 0;  ///< per direction
  /// high_order: Picard iteration stops when the max-norm update <= picard_tolerance * max|K|;
  /// after picard_max_iterations without that, the dense system is solved by LU instead.
  double picard_tolerance = 1e-15;
  int picard_max_iterations = 60;
  /// marching: solve on the lattice M/2 too and report |K_M - K_{M/2}|/3 (Richardson) as the
  /// error estimate (cost +25 %). high_order always reports its Chebyshev tail.
  bool estimate_error = true;
  /// marching / sparse: Richardson extrapolation over this many halvings of the lattice (M/2, M/4,
  /// ..., each marched; M divisible by 2^extrapolation, M / 2^extrapolation >= 4). The lattice
  /// scheme's error expansion is in even powers of H, so each level raises the order by two (order
  /// 2 + 2 extrapolation) for at most a third more work. Nodes of the coarsest lattice get the
  /// Romberg table's value; the others their level's best value plus the coarser levels'
  /// corrections, interpolated along the lattice lines by 6-point Lagrange (order 6). The error
  /// estimate is then Richardson's for the result (the same table one lattice coarser, M/2^(k+1)
  /// marched too) plus the corrections' interpolation error (about +10 % of the time); where M/2^k
  /// is odd, or with estimate_error = false, the last column's change, a pessimistic bound. 0 = none.
  int extrapolation = 0;
  /// > 0: the error estimate must be <= tolerance * max(1, max |K|) (relative for large kernels).
  /// high_order doubles its degree (up to 32, while its estimate falls tenfold a doubling) until it
  /// is; a solve that still exceeds it has status inaccurate, with the estimate in the message.
  /// 0 = no check.
  double tolerance = 0.0;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<GoursatOptions>& fields() {
    using S = GoursatOptions;
    static const FieldTable<S> table = {
        field("method", &S::method, "", "kernel solver"),
        field("grid", &S::grid, Range::count(2, 32768), "", "lattice intervals M (marching, sparse)"),
        field("degree", &S::degree, Range::count(4, 60), "", "Chebyshev degree n (high_order)"),
        field("quadrature_points", &S::quadrature_points, Range::count(0, 200), "",
              "Gauss points per panel of the integral equation (high_order; 0 = n/2 + 6)")
            .library(),
        field("picard_tolerance", &S::picard_tolerance, Range::positive(), "",
              "Picard iteration stops at this relative update (high_order)")
            .library(),
        field("picard_max_iterations", &S::picard_max_iterations, Range::count(0, 100000), "",
              "Picard iterations before the dense solve (high_order)")
            .library(),
        field("estimate_error", &S::estimate_error, "", "marching: also solve on M/2 for the error estimate")
            .library(),
        field("extrapolation", &S::extrapolation, Range::count(0, 4), "",
              "Richardson extrapolation over k halvings of the lattice: order 2 + 2k (Dirichlet edge), 2 + k "
              "(Neumann) (marching, sparse)"),
        field("tolerance", &S::tolerance, Range::nonnegative(), "",
              "error estimate allowed, times max(1, max|K|) (high_order raises its degree; 0 = no check)"),
    };
    return table;
  }
  static constexpr const char* type_name = "GoursatOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "options") const;
};

/// How a solve went: status, method, grid, error estimate, times.
/// Its outcome (status.hpp): success, singular (the discrete system could not be solved, e.g. 1 - H^2 lambda / 16 = 0), not_finite (NaN/Inf in data or result) or inaccurate (above the tolerance), no outputs unless success; its time is the solve's, setup included.
struct GoursatSummary : Outcome {
  GoursatMethod method = GoursatMethod::high_order;
  int grid = 0;
  long long nodes = 0;
  double error_estimate = -1.0;
  double residual = -1.0;
  int iterations = 0;
  double setup_time_s = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = GoursatSummary;
    return std::tuple{
      member("method", &R::method, "", "the method that ran"),
      member("grid", &R::grid, "", "M (lattice methods) or n (high_order)"),
      member("nodes", &R::nodes, "", "number of grid values computed"),
      member("error_estimate", &R::error_estimate, "", "max-norm estimate of |K - K_exact|; < 0 = not computed"),
      member("residual", &R::residual, "", "sparse: ||A u - b|| / ||b||; < 0 = not computed"),
      member("iterations", &R::iterations, "", "high_order: Picard iterations (0 = dense LU used)"),
      member("setup_time_s", &R::setup_time_s, "s", "high_order: building (first use) or fetching the cached plan")};
  }
};

/// A kernel's value and first derivatives at a point.
struct KernelValue {
  double K = 0.0;   ///< K(x, y)
  double Kx = 0.0;  ///< K_x(x, y)
  double Ky = 0.0;  ///< K_y(x, y)
};

/// A node of a solver's grid and the kernel's value there.
struct GridPoint {
  double x = 0.0;  ///< abscissa
  double y = 0.0;  ///< ordinate, 0 <= y <= x
  double K = 0.0;  ///< K(x, y)
};

namespace detail {
class KernelRepresentation;  ///< implementation detail of each method
}

/// The computed kernel: values and first derivatives anywhere in T, and the solver's own grid.
class GoursatSolution {
 public:
  GoursatSolution() = default;  ///< not computed
  /// A method's representation of the kernel with its summary (what the solvers return).
  GoursatSolution(std::shared_ptr<const detail::KernelRepresentation> rep, GoursatSummary summary);

  ///@{
  /// The outcome, as on every class of results (ClosedLoop, FredholmOperator): status(), message(), ok().
  [[nodiscard]] Status status() const { return summary_.status; }
  [[nodiscard]] const std::string& message() const { return summary_.message; }
  [[nodiscard]] bool ok() const { return summary_.status == Status::success; }
  ///@}
  [[nodiscard]] const GoursatSummary& summary() const { return summary_; }  ///< how the solve went
  /// The same solution with another status and message (e.g. inaccurate after a tolerance check).
  [[nodiscard]] GoursatSolution with_status(Status status, std::string message) const;
  [[nodiscard]] double L() const;  ///< the triangle's side
  /// K at (x, y) in T (points within 1e-12 L outside T are clamped onto it). Throws
  /// std::invalid_argument outside T and std::logic_error when !ok().
  [[nodiscard]] double operator()(double x, double y) const;
  /// K, K_x and K_y at (x, y), under the same rules as operator().
  [[nodiscard]] KernelValue evaluate(double x, double y) const;
  /// The nodes the method computed (lattice or Chebyshev nodes) with their values.
  [[nodiscard]] std::vector<GridPoint> grid() const;

 private:
  std::shared_ptr<const detail::KernelRepresentation> rep_;
  GoursatSummary summary_;
};

/// Solves `problem` by options.method (exact, marching, high_order, sparse). Throws
/// std::invalid_argument for an invalid problem or options (naming the field); a numerical failure
/// (singular step, non-finite values, an estimate above options.tolerance) is the summary's status.
GoursatSolution solve_goursat(const GoursatProblem& problem, const GoursatOptions& options = {});

// ---- Closed forms (MATH.md §4), with w = lambda (x^2 - y^2) / 4 ----
/// S_m(w) = sum_k w^k / (k! (k+m)!), entire in w: I_m(rho) (2/rho)^m for w > 0, J_m(rho) (2/rho)^m
/// for w < 0 (rho = 2 sqrt|w|), 1/m! at w = 0. No loss of digits as rho -> 0.
double bessel_series(int m, double w);
///@{
/// P_lambda = I0/J0(rho): h = 1, Neumann g = 0.   Q_lambda = x S_1(w): h = x, Neumann g = 0.
/// D_lambda = y S_1(w): h = x, Dirichlet g = 0. K_lambda = -lambda/2 Q_lambda (h = -lambda x/2).
KernelValue closed_form_P(double lambda, double x, double y);
KernelValue closed_form_Q(double lambda, double x, double y);
KernelValue closed_form_D(double lambda, double x, double y);
///@}
/// The exact solution of a problem with has_closed_form(p): alpha P + beta Q (Neumann) or
/// beta D (Dirichlet). Throws std::invalid_argument when !has_closed_form(p).
KernelValue closed_form(const GoursatProblem& p, double x, double y);
/// K alone (one or two series instead of up to four): the fast path of the exact method.
double closed_form_value(const GoursatProblem& p, double x, double y);

// ---- Least-squares kernel systems (the sparse method, over-determined) ----
/// Conditions that can be imposed together on the lattice discretisation; with more than a
/// well-posed set, the system is over-determined and solved in least squares by SPQR.
struct KernelConditions {
  bool edge_neumann = true;       ///< K_y(x,0) = g_neumann(x) + robin K(x,0)
  bool edge_dirichlet = false;    ///< K(x,0) = g_dirichlet(x)
  bool diagonal_values = true;    ///< K(x,x) = h(x); when false only d/dx K(x,x) = h'(x) is imposed
  Field1 g_neumann;               ///< Neumann edge data
  double robin = 0.0;             ///< the Robin coefficient beta of the Neumann edge (0 = Neumann)
  Field1 g_dirichlet;             ///< Dirichlet edge data
  Field1 h;                       ///< diagonal data (values, or its derivative is used when !diagonal_values)
  Field1 h_derivative;            ///< d/dx h, used when !diagonal_values
};
/// The outcome of solve_kernel_least_squares().
struct LeastSquaresReport {
  int grid = 0;                  ///< M
  long long rows = 0;            ///< rows of the assembled system
  long long cols = 0;            ///< columns of the assembled system
  /// Discrete L2 residual of the equations, each scaled to approximate its continuous norm
  /// (PDE over T, boundary conditions over their edges): -> 0 under refinement iff consistent.
  double residual = 0.0;
  double wall_time_s = 0.0;              ///< assembly and solve [s]
  Status status = Status::not_computed;  ///< failed (SPQR factor or solve), success
  std::string message;                   ///< why, when !ok()
  [[nodiscard]] bool ok() const { return status == Status::success; }  ///< status == success
};
/// Solves the lattice equations with `conditions` on the lattice of `grid` intervals in least squares.
/// Lambda and f are taken from `problem`; its h, g and edge are ignored in favour of `conditions`.
LeastSquaresReport solve_kernel_least_squares(const GoursatProblem& problem,
                                              const KernelConditions& conditions, int grid);

}  // namespace hyperarm
