// Segments in series as one backbone (coupled.hpp, MATH.md §16): each segment's lumped mass and
// stiffness on its own grid, assembled with the joints' nodes shared.
#include "hyperarm/coupled.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "closed_loop/coupled_detail.hpp"
#include "export/internal.hpp"
#include "hyperarm/fields.hpp"

namespace hyperarm {

std::pair<Eigen::MatrixXd, std::vector<double>> coupled_detail::stiffness(const SpaceGrid& g) {
  const int n = g.nodes();
  if (g.scheme == SpaceScheme::spectral) {
    const Eigen::Map<const Eigen::VectorXd> w(g.w.data(), n);
    return {g.derivative.transpose() * w.asDiagonal() * g.derivative, g.w};
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j + 1 < n; ++j) {
    K(j, j) += 1.0 / g.h, K(j + 1, j + 1) += 1.0 / g.h;
    K(j, j + 1) -= 1.0 / g.h, K(j + 1, j) -= 1.0 / g.h;
  }
  std::vector<double> w(n, g.h);
  w.front() = w.back() = 0.5 * g.h;
  return {K, w};
}

CoupledPlant coupled_plant(const std::vector<PlantCoefficients>& segments, SpaceScheme scheme, int N,
                           ArmBase base) {
  if (segments.empty()) throw FieldError("segments", "must hold at least one segment");
  for (std::size_t i = 0; i < segments.size(); ++i)
    segments[i].validate("segment[" + std::to_string(i + 1) + "].plant");
  const int m = static_cast<int>(segments.size());
  CoupledPlant p;
  p.scheme = scheme;
  p.base = base;
  const int nodes = m * N + 1;
  p.first.resize(m + 1);
  for (int i = 0; i <= m; ++i) p.first[i] = i * N;
  p.S.assign(nodes, 0.0);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(nodes), damping = mass, reaction = mass;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nodes, nodes);
  double S0 = 0.0;
  for (int i = 0; i < m; ++i) {
    const PlantCoefficients& c = segments[i];
    const SpaceGrid g = space_grid(scheme, c.l, N);
    const auto [Ki, w] = coupled_detail::stiffness(g);
    const double EI = 1.0 / c.d, I_rho = 1.0 / (c.a * c.d);
    for (int j = 0; j <= N; ++j) {
      const int J = p.first[i] + j;
      p.S[J] = S0 + g.s[j];
      mass(J) += I_rho * w[j];
      damping(J) += c.b * I_rho * w[j];
      reaction(J) += c.c * I_rho * w[j];
      for (int k = 0; k <= N; ++k) K(J, p.first[i] + k) += EI * Ki(j, k);
    }
    S0 += c.l;
  }
  const int off = base == ArmBase::clamped ? 1 : 0, n = nodes - off;
  p.unknowns = n;
  std::vector<Eigen::Triplet<double>> t;
  for (int r = 0; r < n; ++r) {
    const int J = r + off;
    t.emplace_back(r, n + r, 1.0);
    for (int k = off; k < nodes; ++k)
      if (K(J, k) != 0.0) t.emplace_back(n + r, k - off, -K(J, k) / mass(J));
    t.emplace_back(n + r, r, reaction(J) / mass(J));
    t.emplace_back(n + r, n + r, damping(J) / mass(J));
  }
  p.A.resize(2 * n, 2 * n);
  p.A.setFromTriplets(t.begin(), t.end());
  p.B = Eigen::MatrixXd::Zero(2 * n, m);
  p.C = Eigen::MatrixXd::Zero(2 * m, 2 * n);
  for (int i = 0; i < m; ++i) {
    const int tip = p.first[i + 1];
    p.B(n + tip - off, i) = 1.0 / mass(tip);
    if (p.first[i] - off >= 0) p.C(2 * i, p.first[i] - off) = 1.0;  // a clamped base reads 0
    p.C(2 * i + 1, tip - off) = 1.0;
  }
  p.mass = mass;
  return p;
}

Eigen::VectorXcd coupled_spectrum(const CoupledPlant& p) {
  return export_detail::eigenvalues_by_real_part(Eigen::MatrixXd(p.A), "coupled_spectrum");
}

Eigen::VectorXd coupled_steady_shape(const CoupledPlant& p, const Eigen::VectorXd& tau) {
  if (tau.size() != p.segments())
    throw std::invalid_argument("coupled_steady_shape: one couple per segment, got " +
                                std::to_string(tau.size()));
  const Eigen::VectorXd x = Eigen::MatrixXd(p.A).partialPivLu().solve(-p.B * tau);
  const int off = p.base == ArmBase::clamped ? 1 : 0;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(p.unknowns + off);
  theta.tail(p.unknowns) = x.head(p.unknowns);
  return theta;
}

}  // namespace hyperarm
