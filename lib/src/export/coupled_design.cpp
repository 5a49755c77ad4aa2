// The coupled design's segments above a joint (coupled.hpp, MATH.md §16): a segment whose base
// angle is given, its observer reading y0 as its base's value, the observer's and the law's
// kernels the Dirichlet-edge closed form k = -(mu/2) D_mu, and its estimate of its base's moment.
#include <string>

#include "closed_loop/coupled_detail.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/goursat.hpp"

namespace hyperarm {

coupled_detail::SegmentLaw coupled_detail::joint_law(const SegmentSpec& spec, SpaceScheme scheme, int N,
                                                     const std::string& seg) {
  if (spec.observer.damping != 0.0)
    throw FieldError(seg + ".observer.damping",
                     "a joint's segment takes no tip-rate injection in the coupled design (0), got " +
                         std::to_string(spec.observer.damping));
  const PlantCoefficients& c = spec.plant;
  const SpaceGrid g = space_grid(scheme, c.l, N);
  const auto [Kseg, w] = stiffness(g);
  const double EI = 1.0 / c.d, l = c.l;
  const double mu_o = (c.c - spec.observer.cbar) / c.a, mu_c = (c.c - spec.controller.cbar) / c.a;
  // Observer: q^(0) = y0; q^_tt = a q^_ss + b q^_t + c q^ + p1(s) (yl - q^(l)),
  // EI q^_s(l) = U + EI p10 (yl - q^(l)), p1(s) = (a mu_o / 2) D_x(l, s), p10 = mu_o l / 2.
  SegmentLaw s;
  s.inputs = 2;
  s.M = Eigen::MatrixXd::Zero(2 * N, 2 * N);
  s.G = Eigen::MatrixXd::Zero(2 * N, 2);
  s.g = Eigen::VectorXd::Zero(2 * N);
  const double p10 = 0.5 * mu_o * l;
  for (int j = 1; j <= N; ++j) {
    const int r = N + j - 1;
    const double m = w[j] / (c.a * c.d);  // I_rho w_j
    double inject = 0.5 * c.a * mu_o * closed_form_D(mu_o, l, g.s[j]).Kx;
    if (j == N) inject += EI * p10 / m, s.g(r) = 1.0 / m;
    for (int k = 1; k <= N; ++k) s.M(r, k - 1) = -EI * Kseg(j, k) / m;
    s.M(r, j - 1) += c.c;
    s.M(r, r) += c.b;
    s.M(r, N - 1) -= inject;
    s.M(j - 1, r) = 1.0;
    s.G(r, 0) = -EI * Kseg(j, 0) / m;
    s.G(r, 1) = inject;
  }
  // Law: U = EI (k(l, l) q^(l) + ∫ k_x(l, z) q^ dz) - EI c_d (q^_t(l) - ∫ k(l, z) q^_t dz), k = -(mu_c/2) D.
  const double cd = spec.controller.damping;
  s.K = Eigen::RowVectorXd::Zero(2 * N);
  s.D = Eigen::RowVectorXd::Zero(2);
  for (int j = 0; j <= N; ++j) {
    const KernelValue k = closed_form_D(mu_c, l, g.s[j]);
    const double kx = -0.5 * mu_c * k.Kx * w[j] * EI;
    if (j == 0) {
      s.D(0) = kx;
      continue;
    }
    s.K(j - 1) = kx;
    s.K(N + j - 1) = EI * cd * (-0.5 * mu_c * k.K) * w[j];
  }
  s.K(N - 1) += EI * (-0.5 * mu_c * l);
  s.K(2 * N - 1) -= EI * cd;
  // The base's moment as the weak form has it at the joint's node (MATH.md §16): EI q_s(0) =
  // -EI (K q)_0 + m_0 (b q_t(0) + c q(0) - q_tt(0)), with q = y0 at the node, so that it differs
  // from the plant's by -EI (K e)_0 of the observer's error e alone.
  const double m0 = w[0] / (c.a * c.d);
  s.Kb = Eigen::RowVectorXd::Zero(2 * N);
  s.Db = Eigen::RowVectorXd::Zero(2);
  s.Db(0) = -EI * Kseg(0, 0) + c.c * m0;
  for (int k = 1; k <= N; ++k) s.Kb(k - 1) = -EI * Kseg(0, k);
  s.base_rate = c.b * m0;
  s.base_mass = m0;
  return s;
}

}  // namespace hyperarm
