/// @file
/// hyperarm/kernels.hpp — the backstepping kernels as maps onto the canonical Goursat problem.
///
/// Observer (MATH.md §3-4), mu(s) = (c(s) - cbar) / a:
///   k1 on T1 = {0 <= s <= z <= l}: k1(s,z) = K(x = z, y = s), lambda = -mu(x),
///        h(x) = C1 + (theta/2) int_0^x mu,            Neumann g = 0
///   k0 on T0 = {0 <= z <= s <= l}: k0(s,z) = K(x = l - z, y = l - s), lambda = -mu(l - x),
///        h(x) = C0 + ((1-theta)/2) int_{l-x}^l mu,    Neumann g = 0
///   k00 = k1(0,0) - k0(0,0),  k01 = k1(l,l) - k0(l,l)
/// Controller (MATH.md §6), lambda_c(z) = (c(z) - cbar_c) / a:
///   kappa on {0 <= z <= s <= l}: kappa(s,z) = K(x = s, y = z), lambda = lambda_c(y),
///        h(x) = -(1/2) int_0^x lambda_c,              Neumann g = 0
///
/// Example (examples/headers/kernels.cpp, compiled and run by the tests):
/// @code
///   hyperarm::PlantCoefficients plant{.a = 1, .b = -0.5, .c = 3, .d = 1, .l = 1};
///   hyperarm::ObserverTarget target{.cbar = -2, .theta = 0.5};
///   auto ker = hyperarm::solve_observer_kernels(plant, target);
///   double gain = ker.k01;                                // k1(l, l) - k0(l, l)
///   hyperarm::KernelDerivatives d = ker.k1.at(0.2, 0.9);  // k1 and its derivatives at (s, z)
/// @endcode
#pragma once

#include <functional>
#include <optional>

#include "hyperarm/goursat.hpp"
#include "hyperarm/plant.hpp"

namespace hyperarm {

/// Free parameters of the observer target w_tt = a w_ss + b w_t + cbar w (MATH.md §3-4).
struct ObserverTarget {
  double cbar = -2.0;
  double theta = 0.5;
  double C0 = 0.0;
  double C1 = 0.0;
  /// The injection of the tip rate, q^_s(t,l) += c_o (dy_l/dt - q^_t(t,l)) (MATH.md §9), is not
  /// part of the kernel problem; 0 is the design of §2-5.
  double damping = 0.0;

  /// The fields (fields.hpp); each is a design parameter `tune` may free.
  static const FieldTable<ObserverTarget>& fields() {
    using S = ObserverTarget;
    static const FieldTable<S> table = {
        field("cbar", &S::cbar, Range::finite(), "1/s^2", "observer target reaction cbar (< 0 decays)")
            .tunable_parameter(),
        field("theta", &S::theta, Range::closed(0, 1), "", "split of the diagonal jump").tunable_parameter(),
        field("C0", &S::C0, Range::finite(), "1/m", "k0(l, l)").tunable_parameter(),
        field("C1", &S::C1, Range::finite(), "1/m", "k1(0, 0)").tunable_parameter(),
        field("damping", &S::damping, Range::nonnegative(), "s/m",
              "c_o: tip-rate injection, a boundary damper on the observer error (needs dy_l/dt)")
            .tunable_parameter(),
    };
    return table;
  }
  static constexpr const char* type_name = "ObserverTarget";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "observer") const;
};

/// The built-in control laws.
enum class ControllerType {
  none,             ///< tau = 0
  paper,            ///< (4.14): tau = -(1/d) k01 (y_l - q^d(l))  (static feedback of the measured tip)
  state_feedback,   ///< backstepping with kernel kappa on the true state (the ideal reference)
  output_feedback,  ///< the same law on the observer state (the realistic one)
};
/// The names of ControllerType's values.
template <>
struct EnumNames<ControllerType> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{ControllerType::none, "none"},
                                    std::pair{ControllerType::paper, "paper"},
                                    std::pair{ControllerType::state_feedback, "state_feedback"},
                                    std::pair{ControllerType::output_feedback, "output_feedback"}};
};

/// What a segment's design linearises about (MATH.md §15).
enum class Linearisation {
  none,         ///< the design model as it is (its c q the load linearised about the straight segment)
  equilibrium,  ///< the model linearised about the set point's nonlinear equilibrium (equilibrium.hpp)
};
/// The names of Linearisation's values.
template <>
struct EnumNames<Linearisation> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Linearisation::none, "none"},
                                    std::pair{Linearisation::equilibrium, "equilibrium"}};
};

/// The control law of a segment and its target (MATH.md §6): the law (control.hpp) and the
/// controller kernel's target, which the uniform (solve_controller_kernel) and tapered
/// (design_tapered) designs read.
struct ControllerSpec {
  ControllerType type = ControllerType::output_feedback;
  double cbar = -4.0;  ///< < 0 for the backstepping laws (validate)
  /// The target's boundary condition is w_s(l) = -c_d w_t(l) (MATH.md §6).
  double damping = 0.0;
  /// equilibrium: the observer and the law are designed for the plant linearised about the set
  /// point's nonlinear equilibrium q_r (reaction c r(s) cos q_r(s)), the law acting on deviations from
  /// (q_r, tau_r) (MATH.md §15).
  Linearisation linearise = Linearisation::none;
  /// With linearise = equilibrium: the equilibrium branch through the set point whose base angle
  /// q_r(0) is nearest this one (absent: the principal branch, else the least-torque one, MATH.md §14).
  std::optional<double> branch;

  /// The fields (fields.hpp); cbar and damping are design parameters `tune` may free.
  static const FieldTable<ControllerSpec>& fields() {
    using S = ControllerSpec;
    static const FieldTable<S> table = {
        field("type", &S::type, "", "the control law (control.hpp)"),
        field("cbar", &S::cbar, Range::finite(), "1/s^2", "controller target reaction cbar_c (< 0 decays)")
            .tunable_parameter(),
        field("damping", &S::damping, Range::nonnegative(), "s/m",
              "boundary damper c_d of the controller target")
            .tunable_parameter(),
        field("linearise", &S::linearise, "",
              "what the design linearises about: none (the model as it is) or equilibrium (the set point's "
              "nonlinear equilibrium, c sin q)"),
        field("branch", &S::branch, Range::open(-10.0, 10.0), "rad",
              "linearise = equilibrium: the branch whose base angle q_r(0) is nearest this (absent = the "
              "principal branch)"),
    };
    return table;
  }
  static constexpr const char* type_name = "ControllerSpec";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "controller") const;
};

/// A spatially varying reaction coefficient c(s) on [0, l]; empty = the plant's constant c.
using ReactionProfile = std::function<double(double)>;

/// Which backstepping kernel: the observer's k0 or k1, or the controller's kappa.
enum class KernelKind { observer_k0, observer_k1, controller_kappa };
/// The names of KernelKind's values ("k0", "k1", "kappa").
template <>
struct EnumNames<KernelKind> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{KernelKind::observer_k0, "k0"},
                                    std::pair{KernelKind::observer_k1, "k1"},
                                    std::pair{KernelKind::controller_kappa, "kappa"}};
};

/// A kernel's value and first derivatives in the plant's variables.
struct KernelDerivatives {
  double k = 0.0;   ///< k(s, z)
  double ks = 0.0;  ///< dk/ds
  double kz = 0.0;  ///< dk/dz
};

/// One kernel on its triangle in the plant's (s, z) variables, backed by a Goursat solution.
class TriangleKernel {
 public:
  TriangleKernel() = default;  ///< not computed
  /// The kernel `kind` on [0, l] from the canonical problem and its solution.
  TriangleKernel(KernelKind kind, double l, GoursatProblem problem, GoursatSolution solution);

  [[nodiscard]] KernelKind kind() const { return kind_; }  ///< which kernel
  [[nodiscard]] double l() const { return l_; }            ///< the segment's length
  [[nodiscard]] const GoursatProblem& problem() const { return problem_; }  ///< the canonical problem
  /// The canonical problem's solution (its summary: method, grid, error estimate).
  [[nodiscard]] const GoursatSolution& solution() const { return solution_; }
  [[nodiscard]] bool ok() const { return solution_.ok(); }  ///< solution().ok()
  /// Whether (s, z) lies in this kernel's triangle (to 1e-12 l).
  [[nodiscard]] bool contains(double s, double z) const;
  [[nodiscard]] double operator()(double s, double z) const;  ///< value only (cheaper than at())
  /// k and its derivatives at (s, z) in the triangle.
  [[nodiscard]] KernelDerivatives at(double s, double z) const;
  /// The closed form at (s, z) when has_closed_form(problem()); throws std::invalid_argument otherwise.
  [[nodiscard]] KernelDerivatives exact(double s, double z) const;
  /// Canonical coordinates of (s, z).
  void to_canonical(double s, double z, double& x, double& y) const;

 private:
  KernelKind kind_ = KernelKind::observer_k1;
  double l_ = 1.0;
  GoursatProblem problem_;
  GoursatSolution solution_;
};

///@{
/// The canonical Goursat problem of each kernel, as this file's description maps it (c: the
/// plant's reaction profile; empty = the constant plant.c).
GoursatProblem observer_k1_problem(const PlantCoefficients& plant, const ObserverTarget& target,
                                   const ReactionProfile& c = {});
GoursatProblem observer_k0_problem(const PlantCoefficients& plant, const ObserverTarget& target,
                                   const ReactionProfile& c = {});
GoursatProblem controller_kappa_problem(const PlantCoefficients& plant, double cbar_c,
                                        const ReactionProfile& c = {});
///@}

/// The observer's two kernels and its boundary gains.
struct ObserverKernels {
  TriangleKernel k0;  ///< on T0 = {0 <= z <= s <= l}
  TriangleKernel k1;  ///< on T1 = {0 <= s <= z <= l}
  double k00 = 0.0;   ///< k1(0, 0) - k0(0, 0), a boundary gain (4.21)
  double k01 = 0.0;   ///< k1(l, l) - k0(l, l), a boundary gain (4.22)
  [[nodiscard]] bool ok() const { return k0.ok() && k1.ok(); }  ///< both kernels solved
};

/// k0 and k1 solved by solve_goursat() with `options`; a failure is the kernel's status.
ObserverKernels solve_observer_kernels(const PlantCoefficients& plant, const ObserverTarget& target,
                                       const GoursatOptions& options = {}, const ReactionProfile& c = {});
/// kappa for the controller target cbar_c, solved by solve_goursat() with `options`.
TriangleKernel solve_controller_kernel(const PlantCoefficients& plant, double cbar_c,
                                       const GoursatOptions& options = {}, const ReactionProfile& c = {});

/// A backstepping law as a functional of the state in the plant's variable s:
///   tau = tip q(l) + int_0^l density(s) q(s) ds + rate_tip q_t(l) + int_0^l rate_density(s) q_t(s) ds
/// (deviations from the reference). The uniform segment's (MATH.md §6): tip = kappa(l,l) / d,
/// density = kappa_s(l, s) / d, rate_tip = -c_d / d, rate_density = c_d kappa(l, s) / d; a tapered
/// segment's maps its transformed kernel back to s (taper.hpp, MATH.md §12).
struct BoundaryFunctional {
  double tip = 0.0;                            ///< the gain on q(l)
  std::function<double(double)> density;       ///< the gain density on q(s)
  double rate_tip = 0.0;                       ///< the gain on q_t(l)
  std::function<double(double)> rate_density;  ///< the gain density on q_t(s) (empty = 0)
};
/// The uniform segment's functional from kappa, the plant's d and the target's damper c_d.
BoundaryFunctional backstepping_functional(const TriangleKernel& kappa, const PlantCoefficients& plant,
                                           double damping);

/// The paper's printed kernel system for k1 ((4.15), (4.17), (4.19), (4.20)), generalised to a
/// target cbar: PDE, d/ds k1(s,s) = theta mu / 2 (the paper: theta = 1/2, cbar = 0), and BOTH
/// k1(0,z) = 0 and k1_s(0,z) = 0. Over-determined; solved in least squares by SPQR. The
/// residual tends to zero under refinement only when c = cbar (erratum E2).
LeastSquaresReport paper_k1_system_residual(const PlantCoefficients& plant, const ObserverTarget& target,
                                            int grid);
/// The corrected system ((4.20) only, k1(0,0) = C1) through the same least-squares path.
LeastSquaresReport corrected_k1_system_residual(const PlantCoefficients& plant, const ObserverTarget& target,
                                                int grid);

}  // namespace hyperarm
