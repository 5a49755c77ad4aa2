// The sampled loop's eigenvalues from its structure (export_detail::loop_eigenvalues): the plant
// diagonal in its complex modal coordinates, coupled to the controller through one torque column
// and the sensors' rows, so that det(zI - F) factors into the plant's and the controller's poles
// times a scalar function that costs O(np + nz) at a point; its roots by the Ehrlich-Aberth
// iteration, checked against trace(F) and trace(F^2). The derivation is in docs/MATH.md
// ("The sampled loop's spectrum from its structure").
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>

#include "internal.hpp"

namespace hyperarm::export_detail {

namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;

// psi(z) = 1 - (Dd + k(z)) h(z), with h(z) = sum_i w_i / (z - mu_i) (the plant read by the
// sensors, w_i = C_i g_i) and k(z) = sum_j r_j / (z - nu_j) (the controller, its poles nu); the
// characteristic function is prod (z - mu_i) prod (z - nu_j) psi(z). Poles and weights are kept
// as separate real arrays (the inner loop vectorises).
class CharacteristicFunction {
 public:
  CharacteristicFunction(const VectorXcd& poles_mu, const MatrixXcd& w, const VectorXcd& poles_nu,
                         const MatrixXcd& r, const Eigen::RowVectorXd& Dd)
      : m_(static_cast<int>(w.rows())), Dd_(Dd) {
    split(poles_mu, w, mu_re_, mu_im_, w_re_, w_im_);
    split(poles_nu, r, nu_re_, nu_im_, r_re_, r_im_);
  }
  // f'(z) / f(z).
  [[nodiscard]] cd log_derivative(cd z) const {
    cd sum = 0.0, h[3] = {}, hp[3] = {}, k[3] = {}, kp[3] = {};
    accumulate(z, mu_re_, mu_im_, w_re_, w_im_, sum, h, hp);
    accumulate(z, nu_re_, nu_im_, r_re_, r_im_, sum, k, kp);
    cd psi = 1.0, dpsi = 0.0;
    for (int q = 0; q < m_; ++q) {
      const cd gain = Dd_(q) + k[q];
      psi -= gain * h[q];
      dpsi -= kp[q] * h[q] + gain * hp[q];
    }
    return sum + dpsi / psi;
  }

 private:
  static void split(const VectorXcd& p, const MatrixXcd& w, std::vector<double>& pr, std::vector<double>& pi,
                    std::vector<std::vector<double>>& wr, std::vector<std::vector<double>>& wi) {
    pr.resize(static_cast<std::size_t>(p.size()));
    pi.resize(pr.size());
    for (Eigen::Index i = 0; i < p.size(); ++i) pr[i] = p(i).real(), pi[i] = p(i).imag();
    wr.assign(static_cast<std::size_t>(w.rows()), std::vector<double>(pr.size()));
    wi = wr;
    for (Eigen::Index q = 0; q < w.rows(); ++q)
      for (Eigen::Index i = 0; i < w.cols(); ++i) wr[q][i] = w(q, i).real(), wi[q][i] = w(q, i).imag();
  }
  // sum += sum_i 1/(z - p_i); s[q] += sum_i w_qi/(z - p_i); ds[q] -= sum_i w_qi/(z - p_i)^2.
  void accumulate(cd z, const std::vector<double>& pr, const std::vector<double>& pi,
                  const std::vector<std::vector<double>>& wr, const std::vector<std::vector<double>>& wi,
                  cd& sum, cd* s, cd* ds) const {
    if (m_ == 2) return accumulate_rows<2>(z, pr, pi, wr, wi, sum, s, ds);
    accumulate_rows<3>(z, pr, pi, wr, wi, sum, s, ds);
  }
  template <int M>
  static void accumulate_rows(cd z, const std::vector<double>& pr, const std::vector<double>& pi,
                              const std::vector<std::vector<double>>& wr,
                              const std::vector<std::vector<double>>& wi, cd& sum, cd* s, cd* ds) {
    const std::size_t n = pr.size();
    const double* xr[M];
    const double* xi[M];
    for (int c = 0; c < M; ++c) xr[c] = wr[c].data(), xi[c] = wi[c].data();
    double a_re = 0.0, a_im = 0.0, s_re[M] = {}, s_im[M] = {}, d_re[M] = {}, d_im[M] = {};
    for (std::size_t i = 0; i < n; ++i) {
      const double dr = z.real() - pr[i], di = z.imag() - pi[i], q = 1.0 / (dr * dr + di * di);
      const double rr = dr * q, ri = -di * q;  // 1 / (z - p)
      a_re += rr, a_im += ri;
      for (int c = 0; c < M; ++c) {
        const double tr = xr[c][i] * rr - xi[c][i] * ri, ti = xr[c][i] * ri + xi[c][i] * rr;  // w / (z - p)
        s_re[c] += tr, s_im[c] += ti;
        d_re[c] += tr * rr - ti * ri, d_im[c] += tr * ri + ti * rr;  // w / (z - p)^2
      }
    }
    sum += cd(a_re, a_im);
    for (int c = 0; c < M; ++c) s[c] += cd(s_re[c], s_im[c]), ds[c] -= cd(d_re[c], d_im[c]);
  }

  int m_;
  Eigen::RowVectorXd Dd_;
  std::vector<double> mu_re_, mu_im_, nu_re_, nu_im_;
  std::vector<std::vector<double>> w_re_, w_im_, r_re_, r_im_;
};

// The roots of f from starting points near its poles: Ehrlich-Aberth, Gauss-Seidel sweeps; false
// when some root has not converged in `sweeps` (a step of at most 1e-14 of max(1, |z|)).
bool aberth(const CharacteristicFunction& f, VectorXcd& z, int sweeps) {
  const Eigen::Index n = z.size();
  std::vector<bool> done(static_cast<std::size_t>(n), false);
  Eigen::Index open = n;
  for (int s = 0; s < sweeps && open > 0; ++s) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (done[i]) continue;
      const cd newton = 1.0 / f.log_derivative(z(i));
      cd repulsion = 0.0;
      for (Eigen::Index l = 0; l < n; ++l)
        if (l != i) repulsion += 1.0 / (z(i) - z(l));
      const cd step = newton / (1.0 - newton * repulsion);
      if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) {
        // z(i) is on a pole (where a root of f can be: an uncoupled mode): off it by a hair.
        z(i) += 1e-13 * std::max(1.0, std::abs(z(i))) * cd(std::numbers::sqrt2, 1.0);
        continue;
      }
      z(i) -= step;
      if (std::abs(step) <= 1e-14 * std::max(1.0, std::abs(z(i)))) done[i] = true, --open;
    }
  }
  return open == 0;
}

}  // namespace

std::optional<VectorXcd> loop_eigenvalues(const ModalPlant& plant, const DiscreteController& c) {
  const double T = c.options.sample_period;
  const int m = c.inputs(), nc = c.order(), d = c.options.delay_samples, nz = nc + d;
  const Eigen::Index np = plant.lambda.size();
  // The plant at T in complex modal coordinates: xi' = diag(mu) xi + g tau, y = C xi.
  VectorXcd mu(np), g(np);
  for (Eigen::Index i = 0; i < np; ++i) {
    mu(i) = std::exp(plant.lambda(i) * T);
    g(i) = T * phi1(plant.lambda(i) * T) * plant.b(i);
  }
  const MatrixXcd C = plant.C.topRows(m);
  // The controller's block Z, the sensors' gain L into it (Y = L C) and the row c through which it
  // drives the plant; Dd = D where the torque is applied at once (tau = D y + C x).
  const MatrixXd Bu = c.B.leftCols(m), btau = c.B.col(m);
  MatrixXd Z(nz, nz), L(nz, m);
  Eigen::RowVectorXd row(nz), Dd = Eigen::RowVectorXd::Zero(m);
  if (d == 0) {
    Z = c.A + btau * c.C;
    L = Bu + btau * c.D;
    row = c.C;
    Dd = c.D;
  } else {
    Z << c.A, btau, c.C, 0.0;
    L << Bu, c.D;
    row.setZero();
    row(nz - 1) = 1.0;
  }
  const Eigen::EigenSolver<MatrixXd> es(Z, true);
  if (es.info() != Eigen::Success) return std::nullopt;
  const MatrixXcd W = es.eigenvectors();
  const Eigen::PartialPivLU<MatrixXcd> lu(W);
  if (!(lu.rcond() > 1e-10)) return std::nullopt;  // a controller block near defective: the dense solve
  const VectorXcd nu = es.eigenvalues();
  const MatrixXcd r = (row.cast<cd>() * W).transpose().asDiagonal() * lu.solve(L.cast<cd>());  // nz x m
  const MatrixXcd w = C * g.asDiagonal();
  const CharacteristicFunction f(mu, w, nu, r.transpose(), Dd);
  // Starting points beside the poles, turned by an irrational angle so that no two coincide and
  // the set is not symmetric about the real axis.
  VectorXcd z(np + nz);
  const double scale = std::max(mu.cwiseAbs().maxCoeff(), nu.size() ? nu.cwiseAbs().maxCoeff() : 0.0);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const cd p = i < np ? mu(i) : nu(i - np);
    z(i) = p + 1e-3 * scale *
                   std::polar(1.0, 2.0 * std::numbers::pi * std::numbers::phi * static_cast<double>(i + 1));
  }
  if (!aberth(f, z, 80)) return std::nullopt;
  // trace(F) and trace(F^2) from the blocks: a root lost or found twice shows in them.
  const cd ag = (Dd.cast<cd>() * C * g)(0), crg = (row.cast<cd>() * L * C * g)(0);
  const cd t1 = mu.sum() + ag + Z.trace();
  const cd t2 = mu.array().square().sum() + 2.0 * (Dd.cast<cd>() * C * (mu.asDiagonal() * g))(0) + ag * ag +
                2.0 * crg + (Z * Z).trace();
  const double s1 = z.cwiseAbs().sum(), s2 = z.cwiseAbs2().sum();
  if (!(std::abs(z.sum() - t1) <= 1e-10 * s1) || !(std::abs(z.array().square().sum() - t2) <= 1e-10 * s2))
    return std::nullopt;
  return z;
}

}  // namespace hyperarm::export_detail
