// The plant block in real modal form, for the sampled loop at many periods (studies' period scan).
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>

#include "internal.hpp"

namespace hyperarm::export_detail {

using Eigen::MatrixXd;

namespace {
// The complex modal form from the real one: a block [[s, w], [-w, s]] has the eigenvalues s +- i w
// with the eigenvectors (1, +-i) / sqrt 2 (a unitary P; P^{-1} = P^H).
void complex_form(ModalPlant& m) {
  const Eigen::Index n = m.D.rows();
  m.lambda.resize(n);
  m.b.resize(n);
  m.C.resize(m.Cp_V.rows(), n);
  const double h = std::sqrt(0.5);
  const std::complex<double> i1(0.0, 1.0);
  for (Eigen::Index i = 0; i < n;) {
    if (!(i + 1 < n && m.D(i, i + 1) != 0.0)) {
      m.lambda(i) = m.D(i, i);
      m.b(i) = m.Vinv_b(i, 0);
      m.C.col(i) = m.Cp_V.col(i).cast<std::complex<double>>();
      i += 1;
      continue;
    }
    m.lambda(i) = {m.D(i, i), m.D(i, i + 1)};
    m.lambda(i + 1) = std::conj(m.lambda(i));
    const double b0 = m.Vinv_b(i, 0), b1 = m.Vinv_b(i + 1, 0);
    m.b(i) = h * (b0 - i1 * b1);
    m.b(i + 1) = h * (b0 + i1 * b1);
    m.C.col(i) = h * (m.Cp_V.col(i).cast<std::complex<double>>() + i1 * m.Cp_V.col(i + 1));
    m.C.col(i + 1) = h * (m.Cp_V.col(i).cast<std::complex<double>>() - i1 * m.Cp_V.col(i + 1));
    i += 2;
  }
}
}  // namespace

std::optional<ModalPlant> modal_plant(const ClosedLoop& plant) {
  if (!plant.ok()) return std::nullopt;
  const auto [M, b] = plant_block(plant);
  const Eigen::EigenSolver<MatrixXd> es(M, true);
  if (es.info() != Eigen::Success) return std::nullopt;
  const MatrixXd V = es.pseudoEigenvectors();
  ModalPlant m;
  m.D = es.pseudoEigenvalueMatrix();
  const Eigen::PartialPivLU<MatrixXd> lu(V);
  const double scale = M.cwiseAbs().maxCoeff() * V.cwiseAbs().maxCoeff();
  if (!(lu.rcond() > 1e-9) || !((M * V - V * m.D).cwiseAbs().maxCoeff() <= 1e-10 * scale))
    return std::nullopt;
  m.Vinv_b = lu.solve(b);
  m.Cp_V = sensor_rows(plant.layout(), 3) * V;
  if (!m.D.allFinite() || !m.Vinv_b.allFinite() || !m.Cp_V.allFinite()) return std::nullopt;
  complex_form(m);
  return m;
}

std::complex<double> phi1(std::complex<double> z) {
  if (std::abs(z) > 0.1) return (std::exp(z) - 1.0) / z;
  std::complex<double> term = 1.0, sum = 1.0;
  for (int k = 2; k <= 12; ++k) sum += (term *= z / static_cast<double>(k));
  return sum;
}

double sampled_radius(const ModalPlant& plant, const DiscreteController& c) {
  if (const auto z = loop_eigenvalues(plant, c)) return z->cwiseAbs().maxCoeff();
  const double T = c.options.sample_period;
  const Eigen::Index n = plant.D.rows();
  // e^{D T} and Gamma = T phi1(D T) V^{-1} b, block by block: f(s I + w J) = Re f I + Im f J.
  MatrixXd Phi = MatrixXd::Zero(n, n), Gamma(n, 1);
  for (Eigen::Index i = 0; i < n;) {
    const bool pair = i + 1 < n && plant.D(i, i + 1) != 0.0;
    const std::complex<double> lambda(plant.D(i, i), pair ? plant.D(i, i + 1) : 0.0);
    const std::complex<double> e = std::exp(lambda * T), g = T * phi1(lambda * T);
    if (!pair) {
      Phi(i, i) = e.real();
      Gamma(i, 0) = g.real() * plant.Vinv_b(i, 0);
      i += 1;
      continue;
    }
    Phi(i, i) = Phi(i + 1, i + 1) = e.real();
    Phi(i, i + 1) = e.imag();
    Phi(i + 1, i) = -e.imag();
    const double b0 = plant.Vinv_b(i, 0), b1 = plant.Vinv_b(i + 1, 0);
    Gamma(i, 0) = g.real() * b0 + g.imag() * b1;
    Gamma(i + 1, 0) = -g.imag() * b0 + g.real() * b1;
    i += 2;
  }
  if (!Phi.allFinite() || !Gamma.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  return radius_of(Phi, Gamma, plant.Cp_V.topRows(c.inputs()), c);
}

}  // namespace hyperarm::export_detail
