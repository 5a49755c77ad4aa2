// Backstepping (MATH.md §6): d tau = kappa(l,l) q(l) + int_0^l kappa_s(l,z) q(z) dz, plus the
// boundary damper -c_d (q_t(l) - int_0^l kappa(l,z) q_t(z) dz); on the true state (state
// feedback) or on the observer state (output feedback); tracking through tau = tau_r + K (x - x^r).
#include "hyperarm/control.hpp"

namespace hyperarm {
namespace {

Feedback backstepping(const LawContext& c, int q_block, int v_block) {
  Feedback f;
  f.Kx = Eigen::RowVectorXd::Zero(c.layout.size());
  const PlantCoefficients& p = c.model;
  const int N = c.layout.n - 1;
  const double cd = c.controller.damping;
  for (int j = 0; j <= N; ++j) {
    const KernelDerivatives kd = c.kappa.at(p.l, c.s[j]);
    f.Kx(q_block + j) += c.w[j] * kd.ks / p.d;
    if (cd > 0) f.Kx(v_block + j) += cd * c.w[j] * kd.k / p.d;
  }
  f.Kx(q_block + N) += c.kappa(p.l, p.l) / p.d;
  if (cd > 0) f.Kx(v_block + N) -= cd / p.d;
  double kxr = 0.0;
  for (int j = 0; j <= N; ++j) kxr += f.Kx(q_block + j) * c.reference(j);
  f.tau0 = c.reference_torque - kxr;
  return f;
}

}  // namespace

Feedback build_state_feedback(const LawContext& c) { return backstepping(c, c.layout.q(), c.layout.v()); }

Feedback build_output_feedback(const LawContext& c) {
  return backstepping(c, c.layout.q_hat(), c.layout.v_hat());
}

}  // namespace hyperarm
