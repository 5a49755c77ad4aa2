/// @file
/// hyperarm/coupled.hpp — segments in series as one backbone (MATH.md §16): the coupled linear
/// plant of an arm whose segment i + 1 starts at segment i's tip, the angle continuous and the
/// moment transmitted across every joint, each segment's couple at its own tip.
///
/// With θ(t, S) the backbone's angle at the arm's arc length S (segment i spans [S_i, S_i + l_i],
/// its own s = S - S_i) and, per segment, I_ρ = 1/(a d), EI = 1/d:
///
///     I_ρ,i θ_tt = (EI_i θ_S)_S + b_i I_ρ,i θ_t + c_i I_ρ,i θ          in each segment
///     θ_S(t, 0) = 0 (ArmBase::free, the seed's base) or θ(t, 0) = 0 (ArmBase::clamped)
///     θ(S_i + l_i^-) = θ(S_{i+1}^+),  EI_i θ_S(S_i + l_i^-) - EI_{i+1} θ_S(S_{i+1}^+) = τ_i
///     EI_N θ_S(t, L) = τ_N
///
/// One segment is the seed's plant (MATH.md §1). Each segment is discretised on its own grid
/// (finite differences of N intervals, or the spectral Galerkin grid of degree N), a joint's node
/// shared by the two segments it joins (its mass the sum of their shares, so the joint conditions
/// hold exactly in the weak form).
///
/// Two designs close the arm (coupled_loop_spectrum, coupled_loop_response, coupled_loop_radius):
/// every segment's own (independent, the seed's) and the cascade that cancels the joints' moments
/// (coupled), whose loop's spectrum is the union of its segments' targets.
///
/// Example (examples/headers/coupled.cpp, compiled and run by the tests):
/// @code
///   std::vector<hyperarm::PlantCoefficients> arm(3);  // three default segments
///   const hyperarm::CoupledPlant p = hyperarm::coupled_plant(arm, hyperarm::SpaceScheme::spectral, 16);
///   const Eigen::VectorXcd s = hyperarm::coupled_spectrum(p);  // those of one rod of length 3 l
/// @endcode
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/grid.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/plant.hpp"

namespace hyperarm {

/// The arm's base: as the seed has it (no moment, θ_S = 0) or clamped (θ = 0).
enum class ArmBase { free, clamped };

/// The names of ArmBase's values.
template <>
struct EnumNames<ArmBase> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{ArmBase::free, "free"}, std::pair{ArmBase::clamped, "clamped"}};
};

/// The coupled plant's semi-discretisation, x = (θ, θ_t) at its unknown nodes: x' = A x + B τ, the
/// sensors y = C x (y0 and yl of every segment, in that order).
struct CoupledPlant {
  SpaceScheme scheme = SpaceScheme::finite_difference;  ///< the segments' discretisation
  ArmBase base = ArmBase::free;                         ///< the arm's base condition
  std::vector<double> S;                                ///< the nodes' arc length along the arm
  std::vector<int>
      first;         ///< node index of segment i's base (first[i + 1] its tip), first.back() the arm's tip
  int unknowns = 0;  ///< the nodes carrying θ: all, or all but the clamped base's
  Eigen::SparseMatrix<double> A;  ///< 2 unknowns x 2 unknowns
  Eigen::MatrixXd B;              ///< 2 unknowns x segments: the couple at each segment's tip
  Eigen::MatrixXd C;              ///< 2 segments x 2 unknowns: y0_i = θ(S_i), yl_i = θ(S_i + l_i)
  Eigen::VectorXd mass;           ///< the lumped mass I_ρ w of every node (the energy's weights)
  [[nodiscard]] int segments() const { return static_cast<int>(first.size()) - 1; }  ///< N
  /// The unknown's index of node j (-1 for the clamped base's node).
  [[nodiscard]] int unknown(int node) const { return base == ArmBase::clamped ? node - 1 : node; }
};

/// The coupled plant of `segments` (from the arm's base), each on `scheme` with N intervals (or
/// degree N). Throws FieldError naming "segment[i].plant.<field>" (i from 1) for a segment's
/// invalid coefficient, "N" for an N outside the scheme's range, and "segments" for none.
CoupledPlant coupled_plant(const std::vector<PlantCoefficients>& segments, SpaceScheme scheme, int N,
                           ArmBase base = ArmBase::free);

/// The eigenvalues of A, by real part, largest first (dense).
Eigen::VectorXcd coupled_spectrum(const CoupledPlant& plant);

/// The steady state under constant couples tau (one per segment): A x = -B tau, θ at every node
/// (the clamped base's 0 included). Throws std::invalid_argument for a tau of another size.
Eigen::VectorXd coupled_steady_shape(const CoupledPlant& plant, const Eigen::VectorXd& tau);

/// Which design closes the arm's loop (MATH.md §16).
enum class ArmDesign {
  /// Every segment's own observer and law, as it is designed alone (the seed's; ClosedLoop of its
  /// spec), reading its own sensors and driving its own couple: the joints' moments left out.
  independent,
  /// The cascade: the first segment keeps its own design (the seed's free base), every segment
  /// above a joint (and a clamped arm's first) the design of a segment whose base angle is given
  /// (its observer reads y0 as its base's value); each couple cancels the moment the segment above
  /// carries at the joint, as that segment's observer estimates it. The loop's spectrum is the
  /// union of the segments' own.
  coupled,
};
/// The names of ArmDesign's values.
template <>
struct EnumNames<ArmDesign> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{ArmDesign::independent, "independent"},
                                    std::pair{ArmDesign::coupled, "coupled"}};
};

/// A design closed around the coupled plant (coupled_loop_spectrum). Its outcome (status.hpp):
/// success; not_applicable when a law reads the true state (state feedback) or the coupled design
/// does not take a segment's spec (the message names the field); the first failed design's status,
/// its message naming the segment; for the coupled design, failed when the loop's abscissa misses
/// the designs' (the message gives both).
struct CoupledLoopSpectrum : Outcome {
  ArmDesign design = ArmDesign::independent;
  double abscissa = 0.0;
  std::vector<double> design_abscissa;
  double design_decay = 0.0;
  Eigen::VectorXcd eigenvalues;
  double cascade_residual = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = CoupledLoopSpectrum;
    return std::tuple{
        member("design", &R::design, "", "the design closed around the arm (independent or coupled)"),
        member("abscissa", &R::abscissa, "1/s", "max Re of the coupled closed loop's eigenvalues"),
        member("design_abscissa", &R::design_abscissa, "1/s",
               "each segment's design run alone on the same grid (a joint's segment with its base held)"),
        member("design_decay", &R::design_decay, "1/s", "min over the segments of -design_abscissa"),
        member("eigenvalues", &R::eigenvalues, "1/s",
               "the coupled closed loop's, by real part, largest first (coupled: its cascade's diagonal "
               "blocks')"),
        member("cascade_residual", &R::cascade_residual, "",
               "coupled: the largest coupling against the cascade, relative to the loop's largest entry")};
  }
};

/// `design` closed around the segments' coupled plant (on segments[0]'s space and N, every
/// segment's design on its own). The coupled design meets its target when the loop's abscissa is
/// within `tolerance` (relative) of the designs' largest. Throws FieldError as coupled_plant, for an
/// invalid spec (naming "segment[i]. ..."), and for a segment the coupled design does not take: a
/// tapered one (segment[i].taper), a law other than output feedback (segment[i].controller.type),
/// a linearised one (segment[i].controller.linearise), a joint's segment with a tip-rate injection
/// (segment[i].observer.damping).
CoupledLoopSpectrum coupled_loop_spectrum(const std::vector<SegmentSpec>& segments,
                                          ArmBase base = ArmBase::free, ArmDesign design = ArmDesign::coupled,
                                          double tolerance = 1e-3);

/// The arm's loop in time (coupled_loop_response): the plant from a shape at rest, every observer
/// from zero, stepped exactly (the loop is linear: x_{k+1} = e^{F dt} x_k). Its outcome: success;
/// diverged when the state stops being finite; not_applicable for a zero response; a design's
/// failure as coupled_loop_spectrum's.
struct CoupledLoopResponse : Outcome {
  ArmDesign design = ArmDesign::independent;
  std::vector<double> t;
  std::vector<std::vector<double>> tip;
  std::vector<double> norm;
  double decay_rate = 0.0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = CoupledLoopResponse;
    return std::tuple{
        member("design", &R::design, "", "the design closed around the arm"),
        member("t", &R::t, "s", "the sample times"),
        member("tip", &R::tip, "rad", "each segment's tip angle theta(S_i + l_i) at the sample times"),
        member("norm", &R::norm, "",
               "the loop's state norm: sqrt of the plant's sum I_rho w (theta^2 + theta_t^2) plus "
               "the observers' states' squares over the node count"),
        member("decay_rate", &R::decay_rate, "1/s",
               "-d ln(norm)/dt fitted over the response's second half (the spectrum's -abscissa when it "
               "decays)")};
  }
};

/// `design` closed around the segments' coupled plant (as coupled_loop_spectrum), the plant starting
/// at rest from theta(0, S) = initial(S) (S along the arm; empty: 0.1 cos(pi S / (2 L)), or sin
/// for a clamped base), the
/// observers from zero, over [0, T] at `samples` + 1 times. Throws FieldError as coupled_loop_spectrum,
/// and naming "T" (> 0, finite) or "samples" (1 to 100000).
CoupledLoopResponse coupled_loop_response(const std::vector<SegmentSpec>& segments, ArmBase base,
                                          ArmDesign design, double T, int samples = 400,
                                          const std::function<double(double)>& initial = {});

/// The arm's robust radius for a model error its segments share (coupled_loop_radius).
struct CoupledLoopRadius : Outcome {
  ArmDesign design = ArmDesign::independent;
  double radius = 0.0;
  std::array<double, 4> worst_scale{1.0, 1.0, 1.0, 1.0};
  double nominal_abscissa = 0.0;
  int plants = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = CoupledLoopRadius;
    return std::tuple{
        member("design", &R::design, "", "the design closed around the arm"),
        member(
            "radius", &R::radius, "",
            "the largest r with every corner of s_p in [1 - r, 1 + r] (p = a, b, c, d, every segment alike) "
            "stable; 0 when the nominal loop is not"),
        member("worst_scale", &R::worst_scale, "",
               "(s_a, s_b, s_c, s_d) of the corner that fails at the radius"),
        member("nominal_abscissa", &R::nominal_abscissa, "1/s", "the loop's abscissa on the model"),
        member("plants", &R::plants, "", "the plants whose loop was solved")};
  }
};

/// How far the arm's plant may be from its segments' models, every segment's (a, b, c, d) scaled
/// by the same factors, before `design`'s loop (as coupled_loop_spectrum's, dense) loses stability:
/// the 16 corners of the box, r bisected in [0, r_max] to `tolerance`. A search of the corners,
/// not a proof (as RobustnessAnalysis::radius). Throws FieldError as coupled_loop_spectrum and
/// naming "r_max" (in (0, 1)) or "tolerance" (in (0, r_max)).
CoupledLoopRadius coupled_loop_radius(const std::vector<SegmentSpec>& segments, ArmBase base,
                                      ArmDesign design, double r_max = 0.5, double tolerance = 1e-3);

}  // namespace hyperarm
