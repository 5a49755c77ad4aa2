#include "hyperarm/spectrum.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "hyperarm/grid.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/quadrature.hpp"
#include "core/timer.hpp"
#include "spectrum_detail.hpp"
#include "core/quadratic.hpp"

namespace hyperarm {

double spectral_abscissa(const std::vector<std::complex<double>>& values) {
  double a = -INFINITY;
  for (const auto& l : values) a = std::max(a, l.real());
  return a;
}

std::vector<std::complex<double>> slowest_modes(std::vector<std::complex<double>> v, int m) {
  std::sort(v.begin(), v.end(), [](const std::complex<double>& x, const std::complex<double>& y) {
    const double ax = std::abs(x.imag()), ay = std::abs(y.imag());
    const double tol = 1e-9 * std::max({1.0, ax, ay});
    if (std::abs(ax - ay) > tol) return ax < ay;
    if (x.real() != y.real()) return x.real() > y.real();
    return x.imag() > y.imag();
  });
  if (m >= 0 && static_cast<std::size_t>(m) < v.size()) v.resize(m);
  return v;
}

double max_mode_error(const std::vector<std::complex<double>>& eigenvalues,
                      const std::vector<std::complex<double>>& target, int m) {
  const auto got = slowest_modes(eigenvalues, m), want = slowest_modes(target, m);
  if (static_cast<int>(got.size()) < m || static_cast<int>(want.size()) < m) return INFINITY;
  double e = 0.0;
  for (int k = 0; k < m; ++k) e = std::max(e, std::abs(got[k] - want[k]) / std::abs(want[k]));
  return e;
}

std::vector<std::complex<double>> observer_target(const ObserverDesign& d, int m) {
  return target_spectrum(d.plant.a, d.plant.b, d.target.cbar, d.plant.l, m + 4);
}

namespace {

// Spatial operator A of the error system.
Eigen::MatrixXd finite_difference_operator(const ObserverDesign& d, int N) {
  const PlantCoefficients& p = d.plant;
  const UniformGrid g = uniform_grid(p.l, N);
  const double h = g.h, r = p.a / (h * h);
  std::vector<Eigen::Triplet<double>> t;
  add_neumann_laplacian(t, g, p.a);
  SparseMatrix L(N + 1, N + 1);
  L.setFromTriplets(t.begin(), t.end());
  Eigen::MatrixXd A = Eigen::MatrixXd(L);
  for (int j = 0; j <= N; ++j) A(j, j) += d.reaction ? d.reaction(g.s[j]) : p.c;
  // Robin ghost nodes: q_{-1} = q_1 + 2h k00 q_0,  q_{N+1} = q_{N-1} - 2h k01 q_N.
  A(0, 0) += r * 2.0 * h * d.k00;
  A(N, N) -= r * 2.0 * h * d.k01;
  // Output injection -k10(s) q(0) - k11(s) q(l).
  for (int j = 0; j <= N; ++j) {
    A(j, 0) -= d.k10(g.s[j]);
    A(j, N) -= d.k11(g.s[j]);
  }
  return A;
}

Eigen::MatrixXd collocation_operator(const ObserverDesign& d, int N) {
  const PlantCoefficients& p = d.plant;
  const std::vector<double> x = chebyshev_lobatto_nodes(N, 0.0, p.l);
  const std::vector<double> w = chebyshev_lobatto_weights(N);
  const std::vector<double> Dv = differentiation_matrix(x, w);
  Eigen::MatrixXd D(N + 1, N + 1);
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j) D(i, j) = Dv[i * (N + 1) + j];
  const Eigen::MatrixXd D2 = D * D;
  // Full operator on all nodes, then eliminate q_0, q_N via the Robin rows
  // (D q)_0 + k00 q_0 = 0, (D q)_N + k01 q_N = 0.
  Eigen::MatrixXd Afull = p.a * D2;
  for (int i = 0; i <= N; ++i) {
    Afull(i, i) += d.reaction ? d.reaction(x[i]) : p.c;
    Afull(i, 0) -= d.k10(x[i]);
    Afull(i, N) -= d.k11(x[i]);
  }
  const int n = N - 1;
  Eigen::Matrix2d B;
  B << D(0, 0) + d.k00, D(0, N), D(N, 0), D(N, N) + d.k01;
  Eigen::MatrixXd C(2, n);
  C.row(0) = D.block(0, 1, 1, n);
  C.row(1) = D.block(N, 1, 1, n);
  const Eigen::MatrixXd E = -B.partialPivLu().solve(C);  // [q_0; q_N] = E q_I
  Eigen::MatrixXd AB(n, 2);
  AB.col(0) = Afull.block(1, 0, n, 1);
  AB.col(1) = Afull.block(1, N, n, 1);
  return Afull.block(1, 1, n, n) + AB * E;
}

}  // namespace

namespace detail {

bool dense_eigenvalues(const Eigen::MatrixXd& F, SpectrumResult& r, Eigen::VectorXcd& values) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(F, false);
  if (es.info() != Eigen::Success) {
    r.status = Status::failed;
    r.message = "eigenvalue iteration did not converge";
    return false;
  }
  values = es.eigenvalues();
  return true;
}

void finish_spectrum(SpectrumResult& r, Clock::time_point t0) {
  r.eigenvalues = slowest_modes(r.eigenvalues, -1);
  r.spectral_abscissa = spectral_abscissa(r.eigenvalues);
  r.status = Status::success;
  r.wall_time_s = seconds_since(t0);
}

}  // namespace detail

void SpectrumCheck::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

void SpectrumOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  check.validate(field_name(prefix, "check"));
}

namespace {
SpectrumResult error_system_spectrum_at(const ObserverDesign& d, const SpectrumOptions& o) {
  if (!d.ok()) throw std::invalid_argument("error_system_spectrum: the design failed: " + d.message);
  if (d.target.damping > 0.0 && o.discretisation != Discretisation::finite_difference)
    throw std::invalid_argument(member_name<ObserverTarget>("damping") +
                                " > 0: the error-system spectrum is computed on finite differences (" +
                                member_name<SpectrumOptions>("discretisation") + " = finite_difference)");
  const auto t0 = detail::Clock::now();
  SpectrumResult r;
  r.discretisation = o.discretisation;
  r.N = o.N;
  const Eigen::MatrixXd A = o.discretisation == Discretisation::finite_difference
                                ? finite_difference_operator(d, o.N)
                                : collocation_operator(d, o.N);
  if (!A.allFinite()) {
    r.status = Status::not_finite;
    r.message = "error system matrix is not finite";
    return r;
  }
  const double b = d.plant.b;
  if (d.target.damping > 0.0) {
    // The tip-rate injection makes the damping non-scalar: q'' = A q + D q' with
    // D = b I - (2 a c_o / h) e_N e_N' (the Robin ghost node carries -c_o q_t(l)); eigenvalues of
    // the first-order form [[0, I], [A, D]].
    const int n = o.N + 1;
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    F.topRightCorner(n, n).setIdentity();
    F.bottomLeftCorner(n, n) = A;
    F.bottomRightCorner(n, n).diagonal().setConstant(b);
    F(2 * n - 1, 2 * n - 1) -= 2.0 * d.plant.a * d.target.damping * o.N / d.plant.l;
    Eigen::VectorXcd values;
    if (!detail::dense_eigenvalues(F, r, values)) return r;
    r.eigenvalues.assign(values.data(), values.data() + values.size());
    detail::finish_spectrum(r, t0);
    return r;
  }
  Eigen::VectorXcd spatial;
  if (!detail::dense_eigenvalues(A, r, spatial)) return r;
  for (Eigen::Index i = 0; i < spatial.size(); ++i) {
    const std::complex<double> mu = spatial(i);
    r.spatial.push_back(mu);
    const auto [plus, minus] = detail::quadratic_roots(b, mu);
    r.eigenvalues.push_back(plus);
    r.eigenvalues.push_back(minus);
  }
  std::sort(r.spatial.begin(), r.spatial.end(),
            [](const auto& x, const auto& y) { return x.real() > y.real(); });
  detail::finish_spectrum(r, t0);
  return r;
}

}  // namespace

SpectrumResult error_system_spectrum(const ObserverDesign& d, const SpectrumOptions& o) {
  o.validate("options");
  SpectrumResult r = error_system_spectrum_at(d, o);
  if (!r.ok() || o.check.modes == 0) return r;
  if (o.N / 2 < rule_of<SpectrumOptions>("N").lo) {
    mark_unverified(r, o.check, member_name<SpectrumOptions>("N"), o.N / 2);
    return r;
  }
  SpectrumOptions coarse = o;
  coarse.N = o.N / 2;
  const SpectrumResult c = error_system_spectrum_at(d, coarse);
  apply_spectrum_check(r, c, o.check, o.discretisation == Discretisation::finite_difference,
                       member_name<SpectrumOptions>("N"));
  r.wall_time_s += c.wall_time_s;
  return r;
}

double spectrum_difference(const std::vector<std::complex<double>>& fine,
                           const std::vector<std::complex<double>>& coarse, int m) {
  if (coarse.empty()) return 0.0;
  std::vector<std::complex<double>> low = fine;
  const auto by_modulus = [](const auto& x, const auto& y) { return std::abs(x) < std::abs(y); };
  const std::size_t k = std::min<std::size_t>(std::max(m, 0), low.size());
  std::partial_sort(low.begin(), low.begin() + k, low.end(), by_modulus);
  low.resize(k);
  double worst = 0.0;
  for (const auto& z : low) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& w : coarse) nearest = std::min(nearest, std::abs(z - w));
    worst = std::max(worst, nearest / std::max(1.0, std::abs(z)));
  }
  return worst;
}

void mark_unverified(SpectrumResult& fine, const SpectrumCheck& check, const std::string& raise,
                     int coarse_N) {
  if (!fine.ok() || check.modes == 0 || !(check.tolerance > 0.0)) return;
  fine.status = Status::unverified;
  fine.message =
      "the spectrum's error cannot be estimated: its check compares with N = " + std::to_string(coarse_N) +
      ", which cannot be computed; raise " + raise + " (or set " + member_name<SpectrumCheck>("tolerance") +
      " = 0 for no check)";
}

void apply_spectrum_check(SpectrumResult& fine, const SpectrumResult& coarse, const SpectrumCheck& check,
                          bool second_order, const std::string& raise) {
  if (check.modes == 0 || !fine.ok()) return;
  if (!coarse.ok()) return mark_unverified(fine, check, raise, coarse.N);
  const double d = spectrum_difference(fine.eigenvalues, coarse.eigenvalues, check.modes);
  fine.error_estimate = second_order ? d / 3.0 : d;
  if (!std::isfinite(fine.error_estimate)) {
    fine.status = Status::not_finite;
    fine.message = "the spectrum's error estimate is not finite";
  } else if (check.tolerance > 0.0 && fine.error_estimate > check.tolerance) {
    char buf[240];
    std::snprintf(
        buf, sizeof buf,
        "the %d eigenvalues of smallest modulus: estimated relative error %.3g (against N = %d) exceeds "
        "%s = %.3g: raise %s",
        check.modes, fine.error_estimate, coarse.N, member_name<SpectrumCheck>("tolerance").c_str(),
        check.tolerance, raise.c_str());
    fine.status = Status::inaccurate;
    fine.message = buf;
  }
}

}  // namespace hyperarm
