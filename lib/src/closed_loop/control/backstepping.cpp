// Backstepping (MATH.md §6): d tau = kappa(l,l) q(l) + int_0^l kappa_s(l,z) q(z) dz, plus the
// boundary damper -c_d (q_t(l) - int_0^l kappa(l,z) q_t(z) dz), as the loop's BoundaryFunctional
// (a tapered segment's mapped back from its travel-time coordinate, MATH.md §12); on the true state
// (state feedback) or on the observer state (output feedback); tracking through tau = tau_r + K (x - x^r).
#include "hyperarm/control.hpp"

namespace hyperarm {
namespace {

Feedback backstepping(const LawContext& c, int q_block, int v_block) {
  Feedback f;
  f.Kx = Eigen::RowVectorXd::Zero(c.layout.size());
  const BoundaryFunctional& F = c.functional;
  const int N = c.layout.n - 1;
  for (int j = 0; j <= N; ++j) {
    f.Kx(q_block + j) += c.w[j] * F.density(c.s[j]);
    if (F.rate_density) f.Kx(v_block + j) += c.w[j] * F.rate_density(c.s[j]);
  }
  f.Kx(q_block + N) += F.tip;
  f.Kx(v_block + N) += F.rate_tip;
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
