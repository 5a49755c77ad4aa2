/// @file
/// hyperarm/integrate.hpp — time integrators for linear systems x' = M x + f(t), kept apart from
/// the operators that define M and f (closed_loop.hpp) so that they are interchangeable: every
/// stepper has the same step(), and callers never branch on the scheme.
///
/// Example (examples/headers/integrate.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SparseMatrix M(2, 2);  // the operator: x' = M x + f, here an oscillator with x1' = x2 - 1
///   M.insert(0, 1) = 1.0;
///   M.insert(1, 0) = -1.0;
///   Eigen::VectorXd x = Eigen::VectorXd::Zero(2), f = Eigen::VectorXd::Zero(2);
///   f(0) = -1.0;
///   auto stepper = hyperarm::make_stepper(hyperarm::Stepper::crank_nicolson, M, 0.01);
///   if (!stepper->ok()) throw std::runtime_error(stepper->message());
///   for (int k = 0; k < 100; ++k)
///     stepper->step(0.01 * k, x, [&](double) -> const Eigen::VectorXd& { return f; });  // x <- x(t + 0.01)
/// @endcode
///
/// Crank–Nicolson factors I - dt/2 M once (SuiteSparse KLU): second order, A-stable, and for
/// undamped conservative systems it conserves the quadratic energy exactly. RK4 is explicit and
/// refuses (std::invalid_argument) a step above 0.9 * 2 sqrt(2) / rho(M).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hyperarm/names.hpp"
#include "hyperarm/status.hpp"

namespace hyperarm {

/// The sparse matrix type of the semi-discrete systems (column-major, double).
using SparseMatrix = Eigen::SparseMatrix<double>;

/// The time steppers: the integrators that advance a semi-discrete linear system by dt.
enum class Stepper {
  crank_nicolson,  ///< implicit trapezoid on the first-order form; unconditionally stable, second order;
                   /// for undamped conservative systems it conserves the quadratic energy exactly
  rk4,             ///< explicit Runge–Kutta 4; stable for dt <= rk4_step_limit(M)
};
/// The names of Stepper's values.
template <>
struct EnumNames<Stepper> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Stepper::crank_nicolson, "crank_nicolson"},
                                    std::pair{Stepper::rk4, "rk4"}};
};

/// How a run (simulate()) or a tuning cost is computed: by one of the steppers, or without
/// stepping (exact, modal), or chosen (automatic). simulation.scheme takes these names.
enum class TimeScheme {
  crank_nicolson,  ///< stepped by Stepper::crank_nicolson
  rk4,             ///< stepped by Stepper::rk4
  exact,           ///< no stepping: the linear loop x' = M x + f solved through the eigen-decomposition of
                   /// M, the costs integrated in closed form (simulate(); not a TimeStepper)
  automatic,       ///< simulate() chooses: exact when the loop is linear (continuous noise-free sensing,
                   /// no saturation) and small enough (exact_state_limit), Crank–Nicolson otherwise;
                   /// SimulationResult::scheme says which ran and why. The tuning costs first take
                   /// modal when it applies (choose_cost_scheme, modal.hpp)
  modal,           ///< no time step and no grid: the nominal loop's costs from its targets' modes
                   // (modal.hpp); for the tuning costs only (simulate() refuses it)
};
/// The names of TimeScheme's values ("implicit" and "explicit" are accepted for crank_nicolson and rk4).
template <>
struct EnumNames<TimeScheme> {
  /// (value, name) pairs.
  static constexpr std::array table{
      std::pair{TimeScheme::crank_nicolson, "crank_nicolson"}, std::pair{TimeScheme::rk4, "rk4"},
      std::pair{TimeScheme::exact, "exact"},             std::pair{TimeScheme::automatic, "auto"},
      std::pair{TimeScheme::modal, "modal"},
      std::pair{TimeScheme::crank_nicolson, "implicit"}, std::pair{TimeScheme::rk4, "explicit"}};  ///< aliases
};
/// The stepper a stepped scheme runs (crank_nicolson, rk4); throws std::invalid_argument for exact,
/// modal and automatic, which do not step.
Stepper stepper_of(TimeScheme scheme);

/// The forcing f(t) of x' = M x + f(t). The reference it returns is read before the next call.
using Forcing = std::function<const Eigen::VectorXd&(double t)>;

/// One step of a linear system: x(t) -> x(t + dt).
class TimeStepper {
 public:
  virtual ~TimeStepper() = default;
  ///@{
  /// The outcome of the construction (a factorisation that failed is singular, with a message).
  [[nodiscard]] Status status() const { return status_; }
  [[nodiscard]] bool ok() const { return status_ == Status::success; }
  [[nodiscard]] const std::string& message() const { return message_; }
  ///@}
  [[nodiscard]] double dt() const { return dt_; }           ///< the step
  [[nodiscard]] virtual Stepper kind() const = 0;           ///< which integrator
  /// Advances x from t to t + dt. Evaluates forcing at the times the scheme needs.
  virtual void step(double t, Eigen::VectorXd& x, const Forcing& forcing) = 0;
  /// A stepper of its own (its work space) sharing this one's matrices and factorisation, which
  /// are only read: copies step on different threads at once.
  [[nodiscard]] virtual std::unique_ptr<TimeStepper> clone() const = 0;
  /// Whether `other` steps the same system with the same step (a clone of this stepper, of its
  /// original or of another clone): then either may step the other's states.
  [[nodiscard]] virtual bool same_system(const TimeStepper& other) const { return &other == this; }
  /// Advances several states of this system by one step, each under its own forcing held over the
  /// step (f(t) = f(t + dt) = *fs[k]): the same as step() on each state, bit for bit. Crank–Nicolson
  /// solves a block of states in one pass over its factors. Uses this stepper's work space, as step()
  /// does. Throws std::invalid_argument unless xs and fs have the same length.
  virtual void step_held(std::span<Eigen::VectorXd* const> xs, std::span<const Eigen::VectorXd* const> fs);

 protected:
  explicit TimeStepper(double dt);  ///< throws std::invalid_argument unless dt > 0 and finite
  double dt_;                                 ///< the step
  Status status_ = Status::not_computed;     ///< set by the derived constructor
  std::string message_;                       ///< why, when status_ is not success
};

/// The implicit trapezoid (Crank–Nicolson) stepper.
class CrankNicolson final : public TimeStepper {
 public:
  /// Factors I - dt/2 M with SuiteSparse's KLU and checks one solve's residual. Throws
  /// std::invalid_argument for dt <= 0; a failed or inaccurate factorisation is the status
  /// singular with a message. (UMFPACK 5.7.9 with its default row scaling returned solves with
  /// relative residual ~1e82 on the closed-loop matrices for N >= 128 — accurate with
  /// UMFPACK_SCALE_NONE — while KLU and Eigen's SparseLU are accurate.)
  CrankNicolson(const SparseMatrix& M, double dt);
  [[nodiscard]] Stepper kind() const override { return Stepper::crank_nicolson; }  ///< crank_nicolson
  /// x <- (I - dt/2 M)^{-1} [(I + dt/2 M) x + dt/2 (f(t) + f(t + dt))], computed as
  /// 2 (I - dt/2 M)^{-1} [x + dt/4 (f(t) + f(t + dt))] - x (one solve, no product with M).
  void step(double t, Eigen::VectorXd& x, const Forcing& forcing) override;
  [[nodiscard]] std::unique_ptr<TimeStepper> clone() const override;  ///< shares the factorisation
  /// True for the clones of one stepper (they share the factorisation).
  [[nodiscard]] bool same_system(const TimeStepper& other) const override;
  /// Solves the states in blocks of 32, each entry of the factors read once per block.
  void step_held(std::span<Eigen::VectorXd* const> xs, std::span<const Eigen::VectorXd* const> fs) override;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;  // the matrices and the factors, shared by the clones
  Eigen::VectorXd rhs_, z_, work_;    // this stepper's own work space
  std::vector<double> batch_;         // step_held's right-hand sides, interleaved
};

/// Largest stable RK4 step for x' = M x: 2 sqrt(2) / rho, rho the spectral radius of M estimated
/// by power iteration (times a 0.9 safety factor). Eigenvalues near the imaginary axis set it.
double rk4_step_limit(const SparseMatrix& M);

/// The classical explicit Runge–Kutta 4 stepper.
class Rk4 final : public TimeStepper {
 public:
  /// Throws std::invalid_argument("dt = ... exceeds the explicit (RK4) stability limit ...").
  Rk4(const SparseMatrix& M, double dt);
  [[nodiscard]] Stepper kind() const override { return Stepper::rk4; }  ///< rk4
  [[nodiscard]] double limit() const { return limit_; }  ///< rk4_step_limit(M), which dt does not exceed
  /// Classical RK4 with the forcing at t, t + dt/2 and t + dt.
  void step(double t, Eigen::VectorXd& x, const Forcing& forcing) override;
  [[nodiscard]] std::unique_ptr<TimeStepper> clone() const override;  ///< a copy (M is copied)

 private:
  SparseMatrix M_;
  double limit_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, y_;
};

/// The stepper `kind` for x' = M x + f with step dt (M is copied or factored; it need not outlive
/// the stepper).
std::unique_ptr<TimeStepper> make_stepper(Stepper kind, const SparseMatrix& M, double dt);

}  // namespace hyperarm
