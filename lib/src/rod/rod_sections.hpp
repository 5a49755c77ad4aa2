// The rod's tabulated sections and dead loads, shared by the rod's sources (rod.hpp, MATH.md §13).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "hyperarm/rod.hpp"

namespace hyperarm::detail {

// The profiles' values where the scheme uses them, and the dead loads.
struct RodSections {
  Eigen::VectorXd EA, GA;   // at the elements' middles
  Eigen::VectorXd EI;       // at the nodes: 0 the clamped base's half element (at h/4), N the tip's (l - h/4)
  Eigen::VectorXd damping;  // of each entry of u
  Eigen::VectorXd dead;  // the dead loads' generalised forces (gravity, the distributed load, the tip load)
  bool loaded = false;   // any dead load at all
  std::vector<int> anchors;  // each segment's last element, from the base
  double stiffest = 0.0, softest_axial = 0.0, softest_bending = 0.0;
};

// u with its nodes rebuilt from its base node and angles so that every element carries the force
// statics gives it (MATH.md §13): n_e, the sum of the loads beyond it (the dead loads times
// `lambda`, input.load's forces at the nodes, the cables' compression below their anchors), as the
// strains nu_1 = 1 + t.n / EA, nu_2 = d_2.n / GA. The statics' first guess: Newton's iteration from an
// unstrained backbone starts without the compression's geometric stiffness, and a pinned rod's turn
// about its pin is then nearly free (its first step can take the rod to another branch).
Eigen::VectorXd prestressed(const RodParameters& p, const RodSections& sec, const Eigen::VectorXd& u,
                            const RodInput& input, double lambda);

}  // namespace hyperarm::detail
