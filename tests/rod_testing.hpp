// Helpers of the rod's tests (rod.hpp): the Kirchhoff limit's parameters, the statics' tangent
// stiffness and its lowest eigenvalue, the damping's dissipation over a step.
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>

#include "hyperarm/rod.hpp"

namespace hyperarm::rod_testing {

// Nearly inextensible and unshearable: the Kirchhoff rod the closed forms describe.
inline RodParameters kirchhoff(int elements, RodBase base = RodBase::clamped) {
  RodParameters p;
  p.elements = elements;
  p.base = base;
  p.EA = p.GA = 1e9;
  return p;
}

// The statics' tangent stiffness: the residual's Jacobian by central differences, without the
// base node's fixed position (symmetric: the Hessian of the potential).
inline Eigen::MatrixXd tangent_stiffness(const Rod& rod, const RodState& x) {
  const Eigen::Index n = rod.size(), m = n - 2;
  Eigen::MatrixXd K(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    Eigen::VectorXd up = x.u, dn = x.u;
    up(j + 2) += 1e-6, dn(j + 2) -= 1e-6;
    K.col(j) =
        (rod.step_residual(up, x.v, up, 0.0, 0.0) - rod.step_residual(dn, x.v, dn, 0.0, 0.0)).tail(m) / 2e-6;
  }
  return 0.5 * (K + K.transpose());
}

// Its lowest eigenvalue, which changes sign where the rod buckles.
inline double lowest_stiffness(const Rod& rod, const RodState& x) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(tangent_stiffness(rod, x), Eigen::EigenvaluesOnly)
      .eigenvalues()(0);
}

// The energy the damping takes over a step at the midpoint velocity vmid, from its definition:
// dt (sum_i c_t h_i |v_i|^2 + sum_e b1 h omega_e^2), h_i = h (h / 2 at the ends).
inline double dissipated(const RodParameters& p, const Rod& rod, const Eigen::VectorXd& vmid, double dt) {
  const double h = rod.h();
  double d = 0.0;
  for (int i = 0; i <= p.elements; ++i)
    d += p.c_t * ((i == 0 || i == p.elements) ? 0.5 * h : h) * vmid.segment<2>(Rod::x_index(i)).squaredNorm();
  for (int e = 0; e < p.elements; ++e) d += p.b1 * h * std::pow(vmid(Rod::angle_index(e)), 2);
  return dt * d;
}

}  // namespace hyperarm::rod_testing
