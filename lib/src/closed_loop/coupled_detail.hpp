// What the coupled arm's files share (coupled.cpp, coupled_loop.cpp, coupled_design.cpp): a
// segment's weak stiffness on its grid, and a segment's law in the form the arm's loop closes.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hyperarm/coupled.hpp"

namespace hyperarm::coupled_detail {

/// The segment's stiffness K (∫ φ_j' φ_k' on its grid, the nodal weak Laplacian: -W^{-1} K is the
/// grid's Neumann Laplacian) and its weights w.
std::pair<Eigen::MatrixXd, std::vector<double>> stiffness(const SpaceGrid& g);

/// A segment's observer and law, as the arm's loop closes them: the observer x^' = M x^ + G y + g U
/// reads y (y0, yl[, dyl/dt]) and the couple U it models at the segment's tip, U = K x^ + D y; the
/// segment's estimate of the moment its base carries, m^ = Kb x^ + Db y + base_rate dy0/dt -
/// base_mass d2y0/dt2 (zero when the design does not estimate it; the last two the weak form's share
/// of the joint's node, MATH.md §16). The couple applied at segment i's tip is U_i - m^_{i+1} when
/// the design cancels the joint's moment (coupled), U_i otherwise.
struct SegmentLaw {
  Eigen::MatrixXd M, G;
  Eigen::VectorXd g;
  Eigen::RowVectorXd K, D, Kb, Db;
  double base_rate = 0.0, base_mass = 0.0;
  int inputs = 2;
};

/// The seed's segment design (its ClosedLoop) in that form; throws std::invalid_argument when its
/// law reads the true state.
SegmentLaw seed_law(const ClosedLoop& loop);

/// The design of a segment whose base angle is given (MATH.md §16): the Dirichlet-base observer
/// and law of the joint's segments (and of a clamped arm's first), on the segment's grid of `N`.
/// Throws FieldError naming "<seg>.<field>" for what the design does not take.
SegmentLaw joint_law(const SegmentSpec& spec, SpaceScheme scheme, int N, const std::string& seg);

/// The arm's loop matrix: the coupled plant closed by the segments' laws, with the joints' moments
/// cancelled by the estimates of the segment above when `cancel`.
Eigen::MatrixXd arm_loop_matrix(const CoupledPlant& plant, const std::vector<SegmentLaw>& laws, bool cancel);

/// The arm's loop under `design`: the coupled plant (the true plants where given), the segments'
/// laws and the loop matrix; nullopt with r's status set when a segment's design fails. With
/// `alone`, r.design_abscissa holds each segment's design run alone. Throws FieldError naming the
/// segment's field it does not take.
struct ArmLoop {
  CoupledPlant plant;
  std::vector<SegmentLaw> laws;
  Eigen::MatrixXd F;
};
std::optional<ArmLoop> arm_loop(const std::vector<SegmentSpec>& segments, ArmBase base, ArmDesign design,
                                CoupledLoopSpectrum& r, bool alone = true);

}  // namespace hyperarm::coupled_detail
