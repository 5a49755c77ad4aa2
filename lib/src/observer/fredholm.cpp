#include "hyperarm/fredholm.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "hyperarm/plant.hpp"
#include "core/timer.hpp"

namespace hyperarm {

double FredholmSolution::operator()(double s) const {
  if (!piecewise_linear) return interpolant(s);
  const std::size_t n = nodes.size() - 1;
  const double h = (nodes.back() - nodes.front()) / n;
  std::size_t k = static_cast<std::size_t>(std::clamp((s - nodes.front()) / h, 0.0, double(n) - 1e-12));
  k = std::min(k, n - 1);
  const double t = (s - nodes[k]) / h;
  return (1 - t) * values[k] + t * values[k + 1];
}

double FredholmSolution::derivative(double s) const {
  if (!piecewise_linear) return interpolant.derivative(s);
  const std::size_t n = nodes.size() - 1;
  const double h = (nodes.back() - nodes.front()) / n;
  std::size_t k = static_cast<std::size_t>(std::clamp((s - nodes.front()) / h, 0.0, double(n) - 1e-12));
  k = std::min(k, n - 1);
  return (values[k + 1] - values[k]) / h;
}

using DenseMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct FredholmOperator::Factor {
  LinearBackend backend = LinearBackend::dense_lu;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  std::unique_ptr<Eigen::UmfPackLU<Eigen::SparseMatrix<double>>> umf;
  Eigen::SparseMatrix<double> sparse;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    if (backend == LinearBackend::dense_lu) return lu.solve(b);
    return umf->solve(b);
  }
  // (I - K)^T x = b; UMFPACK's factors are of I - K only, so that backend factors the transpose.
  Eigen::VectorXd solve_transposed(const Eigen::VectorXd& b, const std::vector<double>& rowmajor, int n) const {
    if (backend == LinearBackend::dense_lu) return lu.transpose().solve(b);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> A(rowmajor.data(), n, n);
    return Eigen::PartialPivLU<Eigen::MatrixXd>(A.transpose()).solve(b);
  }
  // Factors A and returns its 1-norm condition number (an estimate; +inf when singular).
  double factorise(const Eigen::MatrixXd& A);
};

double FredholmOperator::Factor::factorise(const Eigen::MatrixXd& A) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (backend == LinearBackend::dense_lu) {
    lu.compute(A);
    const double rc = lu.rcond();
    if (!(rc > 0) || !std::isfinite(rc) || lu.determinant() == 0.0) return inf;
    return 1.0 / rc;
  }
  const Eigen::Index N = A.rows();
  sparse = A.sparseView();
  sparse.makeCompressed();
  umf = std::make_unique<Eigen::UmfPackLU<Eigen::SparseMatrix<double>>>();
  umf->compute(sparse);
  if (umf->info() != Eigen::Success) return inf;
  // 1-norm estimate: ||A||_1 times the largest ||A^{-1} v||_1 / ||v||_1 over a few probes.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double inv = 0.0;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd v(N);
    for (Eigen::Index i = 0; i < N; ++i) v(i) = (k == 0) ? 1.0 : u(rng);
    inv = std::max(inv, umf->solve(v).lpNorm<1>() / v.lpNorm<1>());
  }
  const double cond = A.cwiseAbs().colwise().sum().maxCoeff() * inv;
  // UMFPACK's row scaling can return inaccurate factors on some matrices (README): check a solve.
  const Eigen::VectorXd probe = Eigen::VectorXd::Ones(N);
  const Eigen::VectorXd z = umf->solve(probe);
  if (!((sparse * z - probe).norm() <= 1e-8 * probe.norm() * std::max(1.0, cond * 1e-8))) return inf;
  return cond;
}

void FredholmOptions::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

namespace {

using Kernel = FredholmOperator::Kernel;

void check_options(double l, const FredholmOptions& o) {
  require_positive("l", l);
  o.validate();
}

// The collocation nodes on [0, l], their barycentric weights (empty for the trapezoid rule) and the
// rule on [0, 1] that integrates each piece [0, s_i] and [s_i, l] (for the naive rule: the rule on
// the nodes themselves, on [0, l]).
struct Discretisation {
  std::vector<double> nodes, bary, weights;  // weights: the nodes' own rule on [0, l]
  QuadratureRule piece;
};

Discretisation discretise(double l, const FredholmOptions& o) {
  const int n = o.nodes;
  const int m = o.piece_points == 0 ? n / 2 + 4 : o.piece_points;
  Discretisation d;
  switch (o.rule) {
    case FredholmRule::gauss_legendre:
    case FredholmRule::naive: {
      auto g = gauss_legendre(n, 0.0, l);
      d.nodes = g.nodes;
      d.weights = g.weights;
      d.piece = o.rule == FredholmRule::naive ? g : gauss_legendre(m, 0.0, 1.0);
      d.bary = barycentric_weights(d.nodes);
      break;
    }
    case FredholmRule::clenshaw_curtis:
      d.nodes = chebyshev_lobatto_nodes(n, 0.0, l);
      d.weights = clenshaw_curtis(n, 0.0, l).weights;
      d.bary = chebyshev_lobatto_weights(n);
      d.piece = clenshaw_curtis(m, 0.0, 1.0);
      break;
    case FredholmRule::trapezoid: {
      const QuadratureRule t = composite_trapezoid(n, 0.0, l);
      d.nodes = t.nodes;
      d.weights = t.weights;
      break;
    }
  }
  return d;
}

// Row i of I - K: the kernel is lower(s, z) for z < s and upper(s, z) for z > s. Returns false when a
// kernel value is not finite.
bool assemble_row(int i, const Discretisation& d, double l, FredholmRule rule, const Kernel& lower,
                  const Kernel& upper, DenseMat& A, std::vector<double>& basis) {
  const int N = static_cast<int>(d.nodes.size());
  const double s = d.nodes[i];
  bool finite = true;
  auto subtract = [&](int j, double w, double kv) {
    if (!std::isfinite(kv)) finite = false;
    A(i, j) -= w * kv;
  };
  // A piece [a, b] by the mapped rule, the integrand interpolated through the nodes.
  auto add_piece = [&](double a, double b, const Kernel& k) {
    if (!(b > a)) return;
    std::vector<double> row(N, 0.0);  // contiguous, then into A's (column-major) row once
    for (std::size_t q = 0; q < d.piece.size(); ++q) {
      const double z = a + (b - a) * d.piece.nodes[q], w = (b - a) * d.piece.weights[q];
      const double kv = k(s, z);
      if (!std::isfinite(kv)) finite = false;
      barycentric_basis(d.nodes, d.bary, z, basis.data());
      const double wk = w * kv;
      for (int j = 0; j < N; ++j) row[j] += wk * basis[j];
    }
    for (int j = 0; j < N; ++j) A(i, j) -= row[j];
  };
  switch (rule) {
    case FredholmRule::gauss_legendre:
    case FredholmRule::clenshaw_curtis:
      add_piece(0.0, s, lower);
      add_piece(s, l, upper);
      break;
    case FredholmRule::naive:
      for (int j = 0; j < N; ++j) {
        const double z = d.nodes[j];
        subtract(j, d.piece.weights[j], z < s ? lower(s, z) : upper(s, z));
      }
      break;
    case FredholmRule::trapezoid: {
      const int n = N - 1;
      const double h = l / n;
      for (int j = 0; j <= i && i > 0; ++j)
        subtract(j, (j == 0 || j == i) ? 0.5 * h : h, lower(s, d.nodes[j]));
      for (int j = i; j <= n && i < n; ++j)
        subtract(j, (j == i || j == n) ? 0.5 * h : h, upper(s, d.nodes[j]));
      break;
    }
  }
  return finite;
}

}  // namespace

FredholmOperator::FredholmOperator(Kernel lower, Kernel upper, double l, const FredholmOptions& o)
    : lower_(std::move(lower)), upper_(std::move(upper)), l_(l), options_(o) {
  if (!lower_ || !upper_) throw std::invalid_argument("FredholmOperator: the kernels must not be empty");
  check_options(l, o);
  const auto t0 = detail::Clock::now();
  summary_.rule = o.rule;
  Discretisation d = discretise(l, o);
  const int N = static_cast<int>(d.nodes.size());
  summary_.unknowns = N;
  DenseMat A = DenseMat::Identity(N, N);
  std::vector<double> basis(N);
  bool finite = true;
  for (int i = 0; i < N; ++i) finite = assemble_row(i, d, l, o.rule, lower_, upper_, A, basis) && finite;
  nodes_ = std::move(d.nodes);
  bary_ = std::move(d.bary);
  weights_ = std::move(d.weights);
  matrix_.assign(A.data(), A.data() + static_cast<std::size_t>(N) * N);
  const auto t1 = detail::Clock::now();
  summary_.assemble_time_s = std::chrono::duration<double>(t1 - t0).count();
  summary_.wall_time_s = summary_.assemble_time_s;
  if (!finite) {
    summary_.status = Status::not_finite;
    summary_.message = "Fredholm operator: a kernel value is NaN or infinite";
    return;
  }
  auto f = std::make_shared<Factor>();
  f->backend = o.backend == LinearBackend::automatic ? LinearBackend::dense_lu : o.backend;
  summary_.backend = f->backend;
  const double cond = f->factorise(Eigen::MatrixXd(A));  // column-major copy for the factorisations
  summary_.condition_number = cond;
  summary_.factor_time_s = detail::seconds_since(t1);
  summary_.wall_time_s = detail::seconds_since(t0);
  if (!std::isfinite(cond) || cond * std::numeric_limits<double>::epsilon() >= 1.0) {
    summary_.status = Status::singular;
    summary_.message = "Fredholm operator: I - K is singular to working precision";
    return;
  }
  if (cond > o.max_condition) {
    std::ostringstream os;
    os.precision(3);
    os << "Fredholm operator: condition number of I - K is " << cond << ", above the limit "
       << o.max_condition;
    summary_.status = Status::ill_conditioned;
    summary_.message = os.str();
    return;
  }
  factor_ = std::move(f);
  summary_.status = Status::success;
}

std::vector<double> FredholmOperator::solve_raw(const std::vector<double>& f) const {
  if (!ok())
    throw std::logic_error("FredholmOperator: no factorisation (status " + to_string(summary_.status) + ")");
  if (f.size() != nodes_.size())
    throw std::invalid_argument("FredholmOperator::solve_values: f must have one value per node");
  Eigen::Map<const Eigen::VectorXd> b(f.data(), static_cast<Eigen::Index>(f.size()));
  const Eigen::VectorXd x = factor_->solve(b);
  return {x.data(), x.data() + x.size()};
}

std::vector<double> FredholmOperator::apply(const std::vector<double>& g) const {
  const int N = static_cast<int>(nodes_.size());
  if (static_cast<int>(g.size()) != N)
    throw std::invalid_argument("FredholmOperator::apply: one value per node");
  std::vector<double> r(N, 0.0);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) r[i] += matrix_[static_cast<std::size_t>(i) * N + j] * g[j];
  return r;
}

FredholmSolution FredholmOperator::make_solution(std::vector<double> values,
                                                 const std::vector<double>& f) const {
  FredholmSolution s;
  s.nodes = nodes_;
  const auto r = apply(values);
  double rn = 0.0, fn = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    rn = std::max(rn, std::abs(r[i] - f[i]));
    fn = std::max(fn, std::abs(f[i]));
  }
  s.residual = rn / (fn > 0 ? fn : 1.0);
  s.values = std::move(values);
  if (options_.rule == FredholmRule::trapezoid)
    s.piecewise_linear = true;
  else
    s.interpolant = BarycentricInterpolant(nodes_, s.values, bary_);
  return s;
}

std::vector<double> FredholmOperator::solve_adjoint_values(const std::vector<double>& h) const {
  if (!ok())
    throw std::logic_error("FredholmOperator: no factorisation (status " + to_string(summary_.status) + ")");
  if (options_.rule != FredholmRule::gauss_legendre)
    throw std::invalid_argument(
        "FredholmOperator::solve_adjoint_values needs rule gauss_legendre (only its nodes' rule integrates "
        "the products of two interpolants exactly, which makes the transpose the adjoint), got " +
        to_string(options_.rule));
  const int N = static_cast<int>(nodes_.size());
  if (static_cast<int>(h.size()) != N)
    throw std::invalid_argument("FredholmOperator::solve_adjoint_values: h must have one value per node");
  // The adjoint in the nodes' inner product <u, v> = sum w_i u_i v_i: W^{-1} (I - K)^T W.
  Eigen::VectorXd b(N);
  for (int i = 0; i < N; ++i) b(i) = weights_[i] * h[i];
  const Eigen::VectorXd x = factor_->solve_transposed(b, matrix_, N);
  std::vector<double> g(N);
  for (int i = 0; i < N; ++i) g[i] = x(i) / weights_[i];
  return g;
}

FredholmSolution FredholmOperator::solve_values(const std::vector<double>& f) const {
  return make_solution(solve_raw(f), f);
}

FredholmSolution FredholmOperator::solve(const std::function<double(double)>& fn) const {
  std::vector<double> f(nodes_.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = fn(nodes_[i]);
  return solve_values(f);
}

double FredholmOperator::equation_residual(const FredholmSolution& g, const std::function<double(double)>& f) const {
  return equation_residuals({&g}, {f})[0];
}

std::vector<double> FredholmOperator::equation_residuals(const std::vector<const FredholmSolution*>& gs,
                                                         const std::vector<std::function<double(double)>>& fs) const {
  if (gs.size() != fs.size())
    throw std::invalid_argument("FredholmOperator::equation_residuals: one right-hand side per solution");
  const std::size_t G = gs.size();
  // Spectral rules: n + 8 points, exact for the interpolant (degree n - 1) times a polynomial of
  // degree n + 16 and independent of the discretisation's own piece rule (n / 2 + 4 points). The
  // piecewise-linear and naive solutions have kinks: 2n + 8, so that the check's own error stays
  // well below theirs.
  const bool spectral_rule =
      options_.rule == FredholmRule::gauss_legendre || options_.rule == FredholmRule::clenshaw_curtis;
  const int n = static_cast<int>(nodes_.size());
  const int m = spectral_rule ? n + 8 : 2 * n + 8;
  const QuadratureRule unit = gauss_legendre(m, 0.0, 1.0);  // mapped onto each piece
  std::vector<double> worst(G, 0.0), scale(G, 1.0), integral(G);
  for (std::size_t k = 0; k < G; ++k)
    for (double v : gs[k]->values) scale[k] = std::max(scale[k], std::abs(v));
  // A solution of this operator's own interpolation (not piecewise linear) is a polynomial of degree
  // n - 1: written once as its Chebyshev coefficients on [0, l] (its interpolant at the n Lobatto
  // points), it is evaluated at each check point from T_0(u) .. T_{n-1}(u), computed once for all
  // the solutions (ChebyshevSeries' Clenshaw recurrence would repeat them per solution), with no
  // division; any other solution through its own interpolant.
  auto own = [&](const FredholmSolution& g) { return !g.piecewise_linear && g.values.size() == nodes_.size(); };
  std::vector<std::vector<double>> series(G);
  const std::vector<double> lobatto = chebyshev_lobatto_nodes(std::max(n - 1, 1), 0.0, l_);
  for (std::size_t k = 0; k < G; ++k) {
    if (!own(*gs[k])) continue;
    std::vector<double> at(lobatto.size());
    for (std::size_t i = 0; i < lobatto.size(); ++i) at[i] = (*gs[k])(lobatto[i]);
    series[k] = chebyshev_coefficients(at);
  }
  // On each side of a check point s, the rule's weighted kernel values wk_q = w_q K(s, z_q) give
  // the moments mu_j = sum_q wk_q T_j(u_q), and a series' integral is sum_j c_j mu_j: the
  // recurrence runs across the rule's points at once (independent, not a chain per point).
  const std::size_t J = std::max<std::size_t>(lobatto.size(), 2), Q = unit.size();
  std::vector<double> wk(Q), u(Q), t0(Q), t1(Q), mu(J);
  const auto side = [&](double s, double a, double b, const Kernel& kernel) {
    for (std::size_t q = 0; q < Q; ++q) {
      const double z = a + (b - a) * unit.nodes[q];
      wk[q] = (b - a) * unit.weights[q] * kernel(s, z);
      u[q] = 2.0 * z / l_ - 1.0;
      t0[q] = 1.0, t1[q] = u[q];
    }
    for (std::size_t j = 0; j < J; ++j) {
      double m = 0.0;
      for (std::size_t q = 0; q < Q; ++q) m += wk[q] * t0[q];
      mu[j] = m;
      for (std::size_t q = 0; q < Q; ++q) {
        const double next = 2.0 * u[q] * t1[q] - t0[q];
        t0[q] = t1[q], t1[q] = next;
      }
    }
    for (std::size_t k = 0; k < G; ++k) {
      double v = 0.0;
      if (series[k].empty()) {
        for (std::size_t q = 0; q < Q; ++q) v += wk[q] * (*gs[k])(a + (b - a) * unit.nodes[q]);
      } else {
        for (std::size_t j = 0; j < series[k].size(); ++j) v += series[k][j] * mu[j];
      }
      integral[k] += v;
    }
  };
  for (std::size_t i = 0; i + 1 < nodes_.size(); ++i) {
    const double s = 0.5 * (nodes_[i] + nodes_[i + 1]);
    std::fill(integral.begin(), integral.end(), 0.0);
    if (s > 0.0) side(s, 0.0, s, lower_);
    if (s < l_) side(s, s, l_, upper_);
    for (std::size_t k = 0; k < G; ++k) worst[k] = std::max(worst[k], std::abs((*gs[k])(s) - integral[k] - fs[k](s)));
  }
  for (std::size_t k = 0; k < G; ++k)
    worst[k] = std::isfinite(worst[k]) ? worst[k] / scale[k] : std::numeric_limits<double>::infinity();
  return worst;
}

std::vector<double> FredholmOperator::resolvent_kernel() const {
  const int N = static_cast<int>(nodes_.size());
  std::vector<double> R(static_cast<std::size_t>(N) * N);
  std::vector<double> col(N);
  for (int j = 0; j < N; ++j) {
    const double z = nodes_[j];
    for (int i = 0; i < N; ++i) col[i] = nodes_[i] > z ? lower_(nodes_[i], z) : upper_(nodes_[i], z);
    const auto x = solve_raw(col);
    for (int i = 0; i < N; ++i) R[static_cast<std::size_t>(i) * N + j] = x[i];
  }
  return R;
}

}  // namespace hyperarm
