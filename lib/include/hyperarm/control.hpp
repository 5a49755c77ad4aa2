/// @file
/// hyperarm/control.hpp — the boundary control laws (MATH.md §6), each a module of its own.
///
/// A law builds its feedback on the closed loop's grid: the torque is
///
///   tau = K_x x + K_y y + tau_0,     x = [q, q^, q_t, q^_t] at the nodes s_j,  y = (q(0), q(l)),
///
/// from what it is given (the model, the observer design, the controller kernel kappa, the grid
/// and the reference). ClosedLoop (closed_loop.hpp) asks the law's row in control_laws() for its
/// feedback and never branches on the law. Adding a law: a value in ControllerType and its name
/// below, a file `lib/src/closed_loop/control/<law>.cpp` with its build function, and its row in
/// lib/src/closed_loop/control/laws.cpp.
///
/// Example (examples/headers/control.cpp, compiled and run by the tests):
/// @code
///   const hyperarm::ControlLaw& law = hyperarm::control_law(hyperarm::ControllerType::output_feedback);
///   bool solves_kappa = law.uses_kernel;  // true: the closed loop solves kappa for it
///   std::string label = law.label;        // "backstepping output feedback (corrected observer)"
/// @endcode
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "hyperarm/kernels.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm {

/// Offsets of the four blocks of the closed-loop state, each of n = N + 1 nodal values.
struct StateLayout {
  int n = 0;                                        ///< nodes per block
  [[nodiscard]] int q() const { return 0; }          ///< offset of q
  [[nodiscard]] int q_hat() const { return n; }      ///< offset of q^
  [[nodiscard]] int v() const { return 2 * n; }      ///< offset of q_t
  [[nodiscard]] int v_hat() const { return 3 * n; }  ///< offset of q^_t
  [[nodiscard]] int size() const { return 4 * n; }   ///< the state's length
};

/// What a law is given to build its feedback.
struct LawContext {
  const PlantCoefficients& model;  ///< the plant the design uses
  const ControllerSpec& controller;  ///< the law and its target
  const ObserverDesign& observer;    ///< the observer's design
  const TriangleKernel& kappa;       ///< solved when the law's uses_kernel, else empty
  const BoundaryFunctional& functional;  ///< the backstepping law in s (when the law's uses_kernel)
  const std::vector<double>& s;      ///< nodes s_j = j l / N
  const std::vector<double>& w;      ///< trapezoid weights on them
  const Eigen::VectorXd& reference;  ///< q^r at the nodes (0 when regulating)
  double reference_torque;           ///< the steady torque tau_r holding q^r
  bool tracking;                     ///< a reference was asked for
  StateLayout layout;                ///< where the blocks sit in x
};

/// tau = K_x x + K_y y + tau_0.
struct Feedback {
  Eigen::RowVectorXd Kx;            ///< K_x, on the state x (StateLayout)
  Eigen::RowVector2d Ky{0.0, 0.0};  ///< K_y, on the sensors (y0, yl)
  double tau0 = 0.0;                ///< tau_0, the constant part
};

/// A built-in law: its type, its description and the builder of its feedback.
struct ControlLaw {
  ControllerType type;            ///< which law
  const char* label;              ///< for reports: what the law is
  bool uses_kernel;               ///< needs the controller kernel kappa (and controller.cbar < 0)
  bool uses_observer_state;       ///< feeds back q^ (its spectrum is then the union of both targets)
  ObserverVariant compared_with;  ///< the observer it is shown with when laws are compared
  Feedback (*build)(const LawContext&);  ///< builds K_x, K_y, tau_0 for a design
};

/// Every law, in the order reports list them (the realistic law first).
const std::vector<ControlLaw>& control_laws();
/// The law of that type.
const ControlLaw& control_law(ControllerType type);

///@{
/// The builders, one per file in lib/src/closed_loop/control/.
Feedback build_no_control(const LawContext& c);
Feedback build_paper_law(const LawContext& c);
Feedback build_state_feedback(const LawContext& c);
Feedback build_output_feedback(const LawContext& c);
///@}

}  // namespace hyperarm
