/// @file
/// hyperarm/rod.hpp — a segment as a planar geometrically exact rod (Cosserat/Reissner), stepped by
/// an energy-conserving implicit scheme (MATH.md §13).
///
///   rho_A r_tt = n_s + rho_A g - c_t r_t,      I_rho theta_tt = m_s + (r_s x n) - b1 theta_t,
///   n = R(theta) (EA (nu_1 - 1), GA nu_2),    m = EI theta_s,     (nu_1, nu_2) = R(theta)^T r_s
///
/// r(s) is the backbone, theta(s) the cross-section's angle (the design model's q), n and m the
/// force and the moment that the part beyond s exerts on the part before it. Large GA and EA give
/// the inextensible, unshearable (Kirchhoff) rod the design model describes.
///
/// Example (examples/headers/rod.cpp, compiled and run by the tests):
/// @code
///   hyperarm::RodParameters p;  // l = EI = I_rho = rho_A = 1, 40 elements, pinned base
///   p.base = hyperarm::RodBase::clamped;
///   const hyperarm::Rod rod(p);
///   hyperarm::RodState x = rod.straight();
///   const auto statics = rod.equilibrium(x, /*tip couple*/ 1.0);          // a circular arc: theta = s
///   for (int k = 0; k < 100; ++k) rod.step(x, 1e-2, /*tip couple*/ 0.0);  // released: it swings
/// @endcode
///
/// Invalid parameters throw FieldError naming the field ("rod.EI must be > 0, got -1").
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "hyperarm/fields.hpp"
#include "hyperarm/members.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/status.hpp"
#include "hyperarm/taper.hpp"

namespace hyperarm {

namespace detail {
class BandedLU;
struct RodSections;
}

/// How the rod's base (s = 0) is held.
enum class RodBase {
  pinned,   ///< position fixed, free to turn (no moment): the design model's q_s(t, 0) = 0
  clamped,  ///< position and angle fixed (base_angle)
};
/// The names of RodBase's values.
template <>
struct EnumNames<RodBase> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{RodBase::pinned, "pinned"},
                                    std::pair{RodBase::clamped, "clamped"}};
};

/// A planar rod's parameters (SI units or any consistent set): uniform along it, or the reference
/// values of the profiles below. The rod lies along the x axis when straight at angle 0; gravity
/// points at `gravity_angle` from that axis. With `joints`, the rod is several segments in series
/// sharing one backbone (position, angle, force and, but for a joint's own couple, moment
/// continuous at a joint), each driven by its own couple and cables at its tip (RodInput::joints).
struct RodParameters {
  double l = 1.0;
  double rho_A = 1.0;
  double I_rho = 1.0;
  double EI = 1.0;
  double GA = 1e4;
  double EA = 1e4;
  double c_t = 0.0;
  double b1 = 0.0;
  double gravity = 0.0;
  double gravity_angle = -0.5 * std::numbers::pi;
  double tip_force_x = 0.0;
  double tip_force_y = 0.0;
  RodBase base = RodBase::pinned;
  double base_angle = 0.0;
  int elements = 40;
  double cable_offset = 0.01;
  double cable_pretension = 0.0;
  double cable_max_tension = 100.0;
  std::vector<double> joints;
  ///@{
  /// Library: profiles along the rod, s in [0, l] to a positive factor (empty: 1), evaluated once
  /// at construction (MATH.md §13). `stiffness_profile` multiplies EI, GA and EA; `inertia_profile`
  /// I_rho and the rotational damping b1; `mass_profile` rho_A and the translational damping c_t
  /// (damping proportional to inertia, as a tapered segment's, taper.hpp).
  std::function<double(double)> stiffness_profile, inertia_profile, mass_profile;
  ///@}
  /// Library: a dead load per length (N/m) at s, beside gravity; empty: none.
  std::function<Eigen::Vector2d(double)> distributed_load;

  /// The fields (fields.hpp) and the type's name; the functions are the library's alone.
  static const FieldTable<RodParameters>& fields() {
    using S = RodParameters;
    static const FieldTable<S> table = {
        field("l", &S::l, Range::positive(), "m", "the rod's length"),
        field("rho_A", &S::rho_A, Range::positive(), "kg/m", "mass per length"),
        field("I_rho", &S::I_rho, Range::positive(), "kg m", "rotary inertia per length (the spacer disks')"),
        field("EI", &S::EI, Range::positive(), "N m^2", "bending stiffness"),
        field("GA", &S::GA, Range::positive(), "N", "shear stiffness"),
        field("EA", &S::EA, Range::positive(), "N", "axial stiffness"),
        field("c_t", &S::c_t, Range::nonnegative(), "N s/m^2", "translational damping per length"),
        field("b1", &S::b1, Range::nonnegative(), "N m s", "rotational damping per length"),
        field("gravity", &S::gravity, Range::nonnegative(), "m/s^2", "gravity's magnitude"),
        field("gravity_angle", &S::gravity_angle, Range::finite(), "rad",
              "gravity's direction from the straight rod's axis (-pi/2: down, the rod horizontal)"),
        field("tip_force_x", &S::tip_force_x, Range::finite(), "N", "a dead load at the tip, x component"),
        field("tip_force_y", &S::tip_force_y, Range::finite(), "N", "a dead load at the tip, y component"),
        field("base", &S::base, "", "pinned (free to turn, no moment) or clamped (at base_angle)"),
        field("base_angle", &S::base_angle, Range::finite(), "rad", "the clamped base's angle, and the angle of the cables' eyelets at the base"),
        field("elements", &S::elements, Range::count(2, 100000), "", "elements along the rod"),
        field("cable_offset", &S::cable_offset, Range::positive(), "m",
              "r_c: the two cables' distance from the backbone"),
        field("cable_pretension", &S::cable_pretension, Range::nonnegative(), "N",
              "each cable's tension at zero couple (allocate_cables)"),
        field("cable_max_tension", &S::cable_max_tension, Range::positive(), "N",
              "F_max: a cable's largest tension (>= cable_pretension)"),
        field("joints", &S::joints, "m",
              "segments in series: the joints' s, increasing in (0, l), each at a node (a multiple of l / elements)"),
    };
    return table;
  }
  static constexpr const char* type_name = "RodParameters";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule (joints off the nodes
  /// or out of order included).
  void validate(const std::string& prefix = "rod") const;
  /// The number of segments in series, joints.size() + 1.
  [[nodiscard]] int segments() const { return static_cast<int>(joints.size()) + 1; }
};

/// What drives one segment of a rod in series at its tip (a joint): a couple and its two cables,
/// which run from the eyelets at the rod's base through the segments below to the joint. Their
/// moment acts on the angle at the joint (half on each element beside it: the moment then jumps
/// there by the couple, exactly).
struct JointDrive {
  double couple = 0.0;   ///< N m
  double cable_a = 0.0;  ///< N, >= 0
  double cable_b = 0.0;  ///< N, >= 0
};

/// What drives the rod over a step: a couple at the tip and the tensions of two antagonistic
/// cables at +- cable_offset from the backbone, anchored at the last element (MATH.md §13). Cable a
/// runs on the side of the director d_2 = (-sin theta, cos theta): pulling it bends the rod toward
/// larger theta. A number converts to a couple alone.
struct RodInput {
  double tip_couple = 0.0;  ///< N m
  double cable_a = 0.0;     ///< N, >= 0
  double cable_b = 0.0;     ///< N, >= 0
  /// Generalised forces on the entries of u, held over the step (forces at the nodes' x and y in N,
  /// moments at the elements' angles in N m): distributed loads lumped by the caller (h f at a
  /// node, h / 2 at the ends, h g at an element) and point loads; empty = none. Their work over a
  /// step is load . (u1 - u0), exactly, in the energy balance.
  Eigen::VectorXd load;
  /// The drives of the segments below the tip, one per joint (RodParameters::joints) in order
  /// from the base; empty: none. The couple and cables above drive the last segment.
  std::vector<JointDrive> joints;
  /// Nothing: no couple, slack cables.
  RodInput() = default;
  /// A couple alone (implicit: a number where an input is expected is a couple).
  RodInput(double couple) : tip_couple(couple) {}  // NOLINT(google-explicit-constructor)
  /// A couple and the two cables' tensions.
  RodInput(double couple, double a, double b) : tip_couple(couple), cable_a(a), cable_b(b) {}
};

/// A couple as two cables' tensions (allocate_cables).
struct CableTensions {
  double a = 0.0;
  double b = 0.0;
  double couple = 0.0;
  bool slack = false;
  bool saturated = false;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = CableTensions;
    return std::tuple{
        member("a", &R::a, "N", "cable a's tension"), member("b", &R::b, "N", "cable b's tension"),
        member("couple", &R::couple, "N m", "r_c (a - b): the couple the tensions give"),
        member("slack", &R::slack, "", "a cable would have needed a negative tension and is at 0"),
        member("saturated", &R::saturated, "", "a cable would have needed more than cable_max_tension")};
  }
};
/// The allocation of a commanded couple: a = p + tau / (2 r_c), b = p - tau / (2 r_c) with
/// p = cable_pretension, each clamped to [0, cable_max_tension] (the couple then falls short, and
/// the flags say why). Throws FieldError ("rod.cable_max_tension ...") when the maximum is below
/// the pretension.
CableTensions allocate_cables(const RodParameters& p, double couple);

/// The rod's discrete state: nodes r_0 .. r_N (N = elements) at s_i = i h and element angles
/// theta_0 .. theta_{N-1} at the elements' middles (i + 1/2) h, interleaved in one vector
/// u = (x_0, y_0, theta_0, x_1, y_1, theta_1, ..., theta_{N-1}, x_N, y_N) of size 3 N + 2, and
/// their velocities v in the same order.
struct RodState {
  double t = 0.0;     ///< the time (s)
  Eigen::VectorXd u;  ///< the configuration: positions (m) and angles (rad), interleaved
  Eigen::VectorXd v;  ///< their rates (m/s, rad/s)
};

/// Newton's iteration of an implicit step or a static solve.
struct RodNewtonOptions {
  /// Converged when a correction is below tolerance (1 + |u|) (largest entries): the error left is
  /// of the order of its square.
  double tolerance = 1e-10;
  int max_iterations = 30;  ///< Newton iterations before the step is a failure
};

/// One step's outcome (status.hpp): success, or failed with the step's time and residual.
struct RodStepResult : Outcome {
  int iterations = 0;
  double residual = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RodStepResult;
    return std::tuple{member("iterations", &R::iterations, "", "Newton iterations taken"),
                      member("residual", &R::residual, "",
                             "the last residual's largest entry over the step's force scale")};
  }
};

/// The discrete rod. Its step is the discrete-gradient (energy-momentum) midpoint scheme of
/// MATH.md §13: without damping and with constant loads it conserves energy() to the Newton
/// tolerance; with them the energy changes by exactly the work done (the dissipation at the
/// midpoint velocities, the couple's work on the tip element's angle).
class Rod {
 public:
  /// Validates `p` (FieldError naming "rod.<field>").
  explicit Rod(const RodParameters& p);
  /// The parameters it was built with.
  [[nodiscard]] const RodParameters& parameters() const { return p_; }
  /// N, the number of elements.
  [[nodiscard]] int elements() const { return p_.elements; }
  /// The element length l / N.
  [[nodiscard]] double h() const { return p_.l / p_.elements; }
  /// The size of u and v, 3 N + 2.
  [[nodiscard]] Eigen::Index size() const { return 3 * static_cast<Eigen::Index>(p_.elements) + 2; }
  /// Indices into u: node i's x (y = x + 1).
  [[nodiscard]] static Eigen::Index x_index(int node) { return 3 * static_cast<Eigen::Index>(node); }
  /// Indices into u: element e's angle.
  [[nodiscard]] static Eigen::Index angle_index(int element) {
    return 3 * static_cast<Eigen::Index>(element) + 2;
  }

  /// The straight, unstrained rod at `angle` from the base (at the origin), at rest.
  [[nodiscard]] RodState straight(double angle = 0.0) const;
  /// The rod at rest with the angles theta(s) (at the elements' middles) and an unstrained
  /// backbone built from them (r' = (cos theta, sin theta)) from the origin.
  [[nodiscard]] RodState from_angles(const std::function<double(double)>& theta) const;

  /// One step of dt with `input` held over it: u, v, t advanced, or left as they were when
  /// Newton's iteration fails (the status says at which time, with the residual). Throws
  /// std::invalid_argument for dt <= 0 or a negative cable tension.
  RodStepResult step(RodState& x, double dt, const RodInput& input, const RodNewtonOptions& o = {}) const;
  /// The static equilibrium under `input`, from `x` (its u the first guess; v is zeroed),
  /// by Newton with the loads raised in `load_steps` equal increments. A pinned rod's equilibrium
  /// is the same under a whole turn of every angle: it is reported with the first element's angle
  /// within half a turn of the guess's.
  RodStepResult equilibrium(RodState& x, const RodInput& input, int load_steps = 1,
                            const RodNewtonOptions& o = {}) const;

  /// Kinetic energy plus the strain energy and the potentials of gravity and the dead tip load
  /// (the couple and the cables are inputs: their work is -F_a dL_a - F_b dL_b + tau dtheta).
  [[nodiscard]] double energy(const RodState& x) const;
  /// The angle at the base and at the tip, extrapolated from the end elements with the end
  /// moments the boundary conditions fix (0 at a pinned base; at the tip the couple and the
  /// cables' r_c (a - b)): theta(0) = theta_0 - (h/2) kappa(0), theta(l) = theta_{N-1} + (h/2) m(l) / EI.
  [[nodiscard]] double base_angle(const RodState& x) const;
  /// The angle at the tip (see base_angle), with the input acting there.
  [[nodiscard]] double tip_angle(const RodState& x, const RodInput& input) const;
  /// The angle at joint k (RodParameters::joints) from the elements on either side and the jump of
  /// the moment there (the joint's couple and cables, input.joints[k]): theta = theta_- + (h/2)
  /// theta_s(s_k^-) with theta_s(s_k^-) = (theta_+ - theta_-) / h + m_k / (2 EI).
  [[nodiscard]] double joint_angle(const RodState& x, int k, const RodInput& input) const;
  /// The angles at segment k's two ends (base_angle, joint_angle, tip_angle).
  [[nodiscard]] std::pair<double, double> segment_angles(const RodState& x, int k, const RodInput& input) const;
  /// The node at joint k (its s / h).
  [[nodiscard]] int joint_node(int k) const;
  /// The number of segments in series.
  [[nodiscard]] int segments() const { return p_.segments(); }
  /// The lumped mass of each entry of u: rho_A h at a node (h / 2 at the ends), I_rho h at an angle.
  [[nodiscard]] const Eigen::VectorXd& masses() const { return mass_; }
  /// Whether two elements that do not share a node cross (the backbone's polyline meets itself).
  [[nodiscard]] bool self_intersects(const RodState& x) const;
  /// Node i's position.
  [[nodiscard]] Eigen::Vector2d node(const RodState& x, int i) const { return x.u.segment<2>(x_index(i)); }

  /// Cable a's and b's lengths from the base to their anchor at the tip of `segment` (the last by
  /// default), to first order in the offset: L = sum_{e below the anchor} h nu_{e,1} -+ r_c (theta_a -
  /// base_angle), theta_a the last element's angle at the rod's tip and the mean of the two elements
  /// beside a joint, from their eyelets at the base, fixed in the world at base_angle (pinned or
  /// clamped: the cables' reaction is on the world; the rod sees the couple r_c (a - b) at the anchor,
  /// shared by the two elements beside a joint, and their compression below it).
  [[nodiscard]] Eigen::Vector2d cable_lengths(const RodState& x, int segment = -1) const;
  /// The residual of the step from (u0, v0) to u1 (generalised forces, N and N m), and of the
  /// statics (u0 = u1, no inertia): exposed for the tests of the scheme's identities.
  [[nodiscard]] Eigen::VectorXd step_residual(const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                                              const Eigen::VectorXd& u1, double dt,
                                              const RodInput& input) const;

 private:
  friend class RodStepper;
  // The Jacobian a sequence of Newton solves may share (RodStepper).
  struct Jacobian {
    std::unique_ptr<detail::BandedLU> lu;
    bool valid = false;
    bool keep = true;  // reused from iteration to iteration (false: Newton's method proper)
    int refreshed = 0;
    Jacobian();
    ~Jacobian();
  };
  // The residual's rows over the rod's softest stiffness (EI / h at an angle, EA or GA / h at a position).
  [[nodiscard]] double scaled_residual(const Eigen::VectorXd& R) const;
  using Residual = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
  using ComplexResidual = std::function<Eigen::VectorXcd(const Eigen::VectorXcd&)>;
  // geometric: each correction applied to the angles and the strains, the nodes rebuilt from them
  // (the statics' iteration: the same fixed point, robust when shear and extension are stiff).
  RodStepResult newton(const Residual& residual, const ComplexResidual& complex_residual, Eigen::VectorXd& u,
                       double scale, const RodNewtonOptions& o, Jacobian& J, bool geometric = false) const;
  // u - du with the nodes rebuilt from the corrected angles and the linearised strains.
  [[nodiscard]] Eigen::VectorXd geometric_update(const Eigen::VectorXd& u, const Eigen::VectorXd& du) const;
  RodStepResult step_with(RodState& x, double dt, const RodInput& input, const RodNewtonOptions& o,
                          Jacobian& J) const;

  RodParameters p_;
  Eigen::VectorXd mass_;  // the lumped mass of each entry of u (rho_A at nodes, I_rho at angles)
  std::shared_ptr<const detail::RodSections> sections_;  // the profiles' values, the dead loads
};

/// Steps of one rod that keep Newton's Jacobian between them: factorised once and reused (the
/// chord method) while each correction is at most half the one before, refreshed at the current
/// iterate when it is not and when dt changes. The same scheme and tolerance as Rod::step, which
/// builds a Jacobian at every call. Holds a reference to the rod (which must outlive it); one
/// stepper per thread.
class RodStepper {
 public:
  /// Steps `rod`, which must outlive the stepper.
  explicit RodStepper(const Rod& rod) : rod_(rod) {}
  /// As Rod::step.
  RodStepResult step(RodState& x, double dt, const RodInput& input, const RodNewtonOptions& o = {});
  /// The Jacobians built so far.
  [[nodiscard]] int jacobians() const { return J_.refreshed; }

 private:
  const Rod& rod_;
  Rod::Jacobian J_;
  double dt_ = 0.0;
};

/// The design model's coefficients the rod reduces to (MATH.md §13) without translational inertia,
/// at small angles, about the straight rod: a = EI / I_rho, b = -b1 / I_rho, c = P / I_rho with P
/// the dead tip load's compression along the straight rod (-tip_force_x), d = 1 / EI, and l. What
/// it leaves out, the rod keeps: the mass ratio rho_A l^2 / I_rho, shear and extension, gravity
/// (a load that grows along the rod: no constant c), the transverse tip load, the cables'
/// compression (no c q term: it follows the director), and the angles' size (sin q against q).
/// The design model's base condition q_s(0) = 0 is the pinned base's.
PlantCoefficients design_coefficients(const RodParameters& p);

/// The plant a loop is simulated on: the design model's linear equation (the grid's finite
/// differences or spectral elements), the same with the load's nonlinearity (c sin q in place of
/// c q: the sine-Gordon plant, MATH.md §15) or the planar rod (RodModel).
enum class PlantModel { linear, sine_gordon, rod };
/// The names of PlantModel's values.
template <>
struct EnumNames<PlantModel> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{PlantModel::linear, "linear"},
                                    std::pair{PlantModel::sine_gordon, "sine_gordon"},
                                    std::pair{PlantModel::rod, "rod"}};
};
/// How a law's torque reaches the rod: as a couple at the tip, or as two cables' tensions
/// (allocate_cables: a pretension plus the difference, saturated).
enum class RodActuator { couple, cables };
/// The names of RodActuator's values.
template <>
struct EnumNames<RodActuator> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{RodActuator::couple, "couple"},
                                    std::pair{RodActuator::cables, "cables"}};
};

/// A segment's plant as a rod (MATH.md §13): the rod whose design model is the segment's simulated
/// plant (rod_parameters), with what that model leaves out given here, the mass ratio, the shear
/// and extension stiffness, gravity and the cables.
struct RodModel {
  PlantModel model = PlantModel::linear;
  double mass_ratio = 1e-3;
  double stiffness = 1e4;
  int elements = 40;
  int substeps = 1;
  double gravity = 0.0;
  double gravity_angle = -0.5 * std::numbers::pi;
  RodActuator actuator = RodActuator::couple;
  double cable_offset = 0.01;
  double cable_pretension = 0.0;
  double cable_max_tension = 100.0;
  double angle_limit = 3.0;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<RodModel>& fields() {
    using S = RodModel;
    static const FieldTable<S> table = {
        field("model", &S::model, "",
              "the plant simulated: linear (the design model's equation), sine_gordon (its load c sin q) or rod"),
        field("mass_ratio", &S::mass_ratio, Range::positive(), "",
              "rho_A l^2 / I_rho: translational against rotary inertia (0 in the design model)"),
        field("stiffness", &S::stiffness, Range::positive(), "",
              "GA l^2 / EI = EA l^2 / EI: shear and extension against bending (infinite in the design model)"),
        field("elements", &S::elements, Range::count(2, 100000), "", "the rod's elements"),
        field("substeps", &S::substeps, Range::count(1, 10000), "", "rod steps per time step"),
        field("gravity", &S::gravity, Range::nonnegative(), "m/s^2",
              "gravity's magnitude (on the rod, and on the sine-Gordon plant and a linearised design as its "
              "weight's moment)"),
        field("gravity_angle", &S::gravity_angle, Range::finite(), "rad",
              "gravity's direction from the straight rod's axis (-pi/2: down, the rod horizontal)"),
        field("actuator", &S::actuator, "", "the torque as a tip couple, or as two cables' tensions"),
        field("cable_offset", &S::cable_offset, Range::positive(), "m",
              "r_c: the two cables' distance from the backbone"),
        field("cable_pretension", &S::cable_pretension, Range::nonnegative(), "N",
              "each cable's tension at zero couple"),
        field("cable_max_tension", &S::cable_max_tension, Range::positive(), "N",
              "F_max: a cable's largest tension (>= cable_pretension)"),
        field("angle_limit", &S::angle_limit, Range::positive(), "rad",
              "the run is lost (status diverged) when an angle of the rod passes it"),
    };
    return table;
  }
  static constexpr const char* type_name = "RodModel";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for the first violated rule.
  void validate(const std::string& prefix = "rod") const;
};

/// The rod whose design model (design_coefficients) is `plant`: EI = 1 / d, I_rho = EI / a,
/// b1 = -b I_rho, a dead compression P = c I_rho at the tip (tip_force_x = -P), rho_A = mass_ratio
/// I_rho / l^2, GA = EA = stiffness EI / l^2, translational damping at the rotational rate
/// (c_t = -b rho_A), a pinned base, and the model's gravity and cables. Throws FieldError naming
/// "<prefix>.<field>" for an invalid model, and for a plant the rod cannot be (a <= 0 or d <= 0).
RodParameters rod_parameters(const PlantCoefficients& plant, const RodModel& model,
                             const std::string& prefix = "rod");
/// The rod of a tapered segment (taper.hpp, MATH.md §13): as above at the reference values, with
/// the profiles e(s) on EI, GA and EA, i(s) on I_rho and on rho_A (the mass ratio the same all
/// along), and the foundation c r(s) as the compression it linearises: P(s) = c I_ref r(s), carried
/// by the tip load P(l) and a dead load P'(s) per length along the straight rod's axis (the load
/// of a weight that grows toward the base). A uniform taper gives the rod above.
RodParameters rod_parameters(const PlantCoefficients& plant, const RodModel& model, const Taper& taper,
                             const std::string& prefix = "rod");

/// What a loop simulated on the rod records beside the design model's series (SimulationResult::rod):
/// at every recorded time the rod's energy and the cables' tensions, and when the cables went slack
/// or saturated.
struct RodRecord {
  std::vector<double> energy;
  std::vector<double> tension_a;
  std::vector<double> tension_b;
  long long slack_samples = 0;
  long long saturated_samples = 0;
  double first_slack = std::numeric_limits<double>::quiet_NaN();
  double first_saturated = std::numeric_limits<double>::quiet_NaN();
  double largest_angle = 0.0;
  std::vector<std::pair<double, std::vector<double>>> backbones;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = RodRecord;
    return std::tuple{
        member("energy", &R::energy, "J", "Rod::energy at each recorded time"),
        member("tension_a", &R::tension_a, "N", "cable a's tension at each recorded time (0 with a couple)"),
        member("tension_b", &R::tension_b, "N", "cable b's tension"),
        member("slack_samples", &R::slack_samples, "",
               "samples at which a cable went slack (allocate_cables)"),
        member("saturated_samples", &R::saturated_samples, "", "samples at which a cable saturated"),
        member("first_slack", &R::first_slack, "s", "the first such sample's time (NaN: never)"),
        member("first_saturated", &R::first_saturated, "s", "the first saturated sample's time (NaN: never)"),
        member("largest_angle", &R::largest_angle, "rad", "the largest |angle| of the rod over the run"),
        member("backbones", &R::backbones, "m",
               "(t, x_0, y_0, x_1, y_1, ...): the nodes at the shape times")};
  }
};

/// The design model's coefficients fitted to the rod's own motion (identify_coefficients).
struct IdentifiedCoefficients : Outcome {
  PlantCoefficients plant;
  double residual = 0.0;
  int samples = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = IdentifiedCoefficients;
    return std::tuple{member("plant", &R::plant, "",
                             "a, b, c by least squares on q_tt = a q_ss + b q_t + c q; d on q_s(l) = d tau"),
                      member("residual", &R::residual, "", "the fit's rms misfit over the rms of q_tt"),
                      member("samples", &R::samples, "", "(time, element) samples in the fit")};
  }
};
/// The rod moved at small amplitude (an unstable rod grows: keep amplitude e^{rate duration}
/// small), freely from a bent state (theta = amplitude cos(pi s / l)) and
/// forced by a tip couple (amplitude EI / l sin(omega t), omega the design model's first bending
/// frequency) for `duration` each with steps of dt; the angles at the elements' middles are
/// differenced (second order in dt and h, at the interior elements) and fitted by least squares.
/// Gravity and loads as in p. Its outcome: success, or failed when a step fails.
IdentifiedCoefficients identify_coefficients(const RodParameters& p, double amplitude = 1e-4,
                                             double duration = 2.0, double dt = 1e-3);

}  // namespace hyperarm
