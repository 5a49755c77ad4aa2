// The high-order (spectral) Goursat solver.
//
// Representation: U(x, t) = K(x, x t) on the square [0, L] x [0, 1] (the triangle with its vertex
// at the origin collapsed), interpolated by a tensor Chebyshev polynomial of degree n. Because
// (x, t) -> (x, x t) is polynomial, analytic K gives analytic U and spectral convergence.
//
// Values at the nodes come from the characteristic form of the problem (xi = x + y,
// eta = x - y, F = (lambda K + f) / 4, G_{xi eta} = F):
//
//   Neumann:   G(xi,eta) = h(xi/2) + h(eta/2) - h(0) - int_0^eta (g + beta K(., 0))
//                          + 2 int_0^eta int_0^tau F(tau,s) ds dtau + int_eta^xi int_0^eta F(tau,s) ds dtau
//   Dirichlet: G(xi,eta) = g(eta) + h(xi/2) - h(eta/2) + int_eta^xi int_0^eta F(tau,s) ds dtau
//
// (integrate G_{xi eta} = F from the diagonal eta = 0, and along the edge xi = eta use
// d/dtau G(tau,tau) = 2 G_xi - g for Neumann). The double integrals are those of the interpolant
// of F, in the collapsed coordinates: exact in x, Gauss–Legendre in t (plan_rows), so that the
// discrete problem is G = G0 + (L^2/4) W (lambda G + f)
// with a matrix W that depends only on n, the rule and the edge (built on first use per (n, m,
// edge), scaled by L^2).
// The integral operator is of Volterra type, so Picard iteration converges; a dense LU of
// I - (L^2/4) W diag(lambda) is the fallback.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <tuple>

#include "goursat_detail.hpp"
#include "hyperarm/quadrature.hpp"

namespace hyperarm::detail {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SpectralPlan {
  int n = 0, m = 0;
  std::vector<double> xn, xw, tn, tw;  // nodes and barycentric weights on [0,1]
  EdgeCondition edge = EdgeCondition::neumann;
  RowMat W;                            // for L = 1: Dirichlet, the strip only; Neumann, strip + triangle
  std::vector<double> Dx, Dt;          // differentiation matrices on [0,1]
  RowMat cheb;                         // values -> Chebyshev coefficients, (n+1) x (n+1)
  // For L = 1: E(k, a) = int_0^{eta_k} l_a(x) dx, the integral along the edge up to node k's eta of
  // the x-interpolant through the edge values U(x_a, 0) (a Robin edge's beta int_0^eta K(s, 0) ds).
  RowMat E_edge;
};

// P_c(X) = int_0^X 2 x l_c(x) dx = X^2 Q_c(X), Q_c(X) = int_0^1 2 s l_c(X s) ds, for each x basis
// function l_c on [0, 1]: row c of the result holds the Chebyshev coefficients on [0, 1] of Q_c, a
// polynomial of degree n (the factor X^2 kept apart keeps P_c's relative accuracy near X = 0, where
// the rows of the vertex's nodes are small and K_y divides by x). Its values at the n + 1 Lobatto
// points come from Gauss–Legendre rules of n / 2 + 2 points (exact: the integrand has degree n + 1).
RowMat antiderivative_series(const SpectralPlan& P) {
  const int N = P.n + 1;
  const QuadratureRule g = gauss_legendre(P.n / 2 + 2, 0.0, 1.0);
  RowMat values = RowMat::Zero(N, N);  // values(i, c) = Q_c(X_i), X_i = P.xn[i]
  std::vector<double> l(N);
  for (int i = 0; i < N; ++i)
    for (std::size_t j = 0; j < g.nodes.size(); ++j) {
      barycentric_basis(P.xn, P.xw, P.xn[i] * g.nodes[j], l.data());
      const double w = g.weights[j] * 2.0 * g.nodes[j];
      for (int c = 0; c < N; ++c) values(i, c) += w * l[c];
    }
  RowMat A(N, N);
  std::vector<double> column(N);
  for (int c = 0; c < N; ++c) {
    for (int i = 0; i < N; ++i) column[i] = values(i, c);
    const std::vector<double> coefficients = chebyshev_coefficients(column);
    for (int j = 0; j < N; ++j) A(c, j) = coefficients[j];
  }
  return A;
}

// The rows of W at the nodes (x_a, t_b), a = 1..n, for one b with t_b < 1. In the collapsed
// coordinates (tau = x (1 + t), s = x (1 - t), dtau ds = 2 x dx dt) the strip
// {eta <= tau <= xi, 0 <= s <= eta} of node (xi, eta) = x_a (1 + t_b, 1 - t_b) is
// {eta / (1 + t) <= x <= min(eta / (1 - t), xi / (1 + t))}, the minimum switching at t = t_b, and
// the triangle {0 <= s <= tau <= eta} is {x <= eta / (1 + t)}. The x integral of l_c is P_c at the
// bounds (exact), so that with X = x_a r(t)
//   I1 = int_0^{t_b} l_d(t) P_c(eta / (1 - t)) dt,  I2 = int_{t_b}^1 l_d(t) P_c(xi / (1 + t)) dt,
//   I3 = int_0^1 l_d(t) P_c(eta / (1 + t)) dt,
// W_strip = I1 + I2 - I3 (the Dirichlet edge's W) and W_triangle = 2 I3 (the equation's 2 int int
// over it), so that the Neumann edge's W = I1 + I2 + I3. I2 and I3 are smooth (Gauss–Legendre, m points); I1's integrand has a
// pole at t = 1, at a distance 1 - t_b: m points on each of the panels [u0 2^k, u0 2^(k+1)] of
// u = 1 - t from u0 = 1 - t_b, where the pole is as far as the panel is long.
// `work` is kept across the calls (its largest block, Q x N^2, would otherwise be mapped anew per b).
struct PlanWork {
  std::vector<double> t, r, w;
  RowMat B, Tm, S;
};
void plan_rows(SpectralPlan& P, const RowMat& A, int b, const QuadratureRule& gl, PlanWork& work) {
  const int N = P.n + 1, m = P.m;
  const double tb = P.tn[b], u0 = 1.0 - tb;
  auto &t = work.t, &r = work.r, &w = work.w;
  t.clear();
  r.clear();
  w.clear();
  const double i3_sign = P.edge == EdgeCondition::neumann ? 1.0 : -1.0;
  const auto add = [&](double tq, double rq, double wq) {
    t.push_back(tq);
    r.push_back(rq);
    w.push_back(wq);
  };
  for (int i = 0; i < m; ++i) add(gl.nodes[i], u0 / (1.0 + gl.nodes[i]), i3_sign * gl.weights[i]);  // I3
  for (int i = 0; i < m; ++i) {  // I2 on [t_b, 1]
    const double tq = tb + u0 * gl.nodes[i];
    add(tq, (1.0 + tb) / (1.0 + tq), u0 * gl.weights[i]);
  }
  for (double lo = u0; lo < 1.0 && tb > 0.0; lo *= 2.0) {  // I1 on u in [u0, 1]
    const double hi = std::min(2.0 * lo, 1.0);
    for (int i = 0; i < m; ++i) {
      const double u = lo + (hi - lo) * gl.nodes[i];
      add(1.0 - u, u0 / u, (hi - lo) * gl.weights[i]);
    }
  }
  const Eigen::Index Q = static_cast<Eigen::Index>(t.size());
  // The work blocks are allocated once for the largest Q (the b nearest the diagonal) and used in part.
  if (work.B.rows() < Q) {
    work.B.resize(Q, N);
    work.Tm.resize(Q, N);
  }
  auto B = work.B.topRows(Q);
  auto Tm = work.Tm.topRows(Q);
  for (Eigen::Index q = 0; q < Q; ++q) {  // the t basis at the points, weighted
    barycentric_basis(P.tn, P.tw, t[q], B.row(q).data());
    B.row(q) *= w[q];
  }
  // With P_c(x_a r_q) = sum_j A(c, j) Tm_a(q, j), Tm_a(q, j) = X^2 T_j(2 X - 1) at X = x_a r_q, the
  // block of row (a, b) is W(c, d) = sum_j A(c, j) S_a(j, d), S_a = Tm_a^T B.
  for (int a = 1; a < N; ++a) {
    for (Eigen::Index q = 0; q < Q; ++q) {
      double* T = &Tm(q, 0);
      const double X = P.xn[a] * r[q], u = 2.0 * X - 1.0;
      T[0] = X * X;
      T[1] = X * X * u;
      for (int j = 2; j < N; ++j) T[j] = 2.0 * u * T[j - 1] - T[j - 2];
    }
    work.S.noalias() = Tm.transpose() * B;
    Eigen::Map<RowMat> row(P.W.row(a * N + b).data(), N, N);
    row.noalias() = A * work.S;
  }
}

std::shared_ptr<const SpectralPlan> build_plan(int n, int m, EdgeCondition edge) {
  auto P = std::make_shared<SpectralPlan>();
  P->n = n;
  P->m = m;
  P->edge = edge;
  P->xn = chebyshev_lobatto_nodes(n, 0.0, 1.0);
  P->tn = P->xn;
  P->xw = chebyshev_lobatto_weights(n);
  P->tw = P->xw;
  const int N = n + 1, NN = N * N;
  P->W = RowMat::Zero(NN, NN);
  const QuadratureRule gl = gauss_legendre(m, 0.0, 1.0);
  const RowMat A = antiderivative_series(*P);
  PlanWork work;
  for (int b = n; b >= 0; --b)  // from the most points down
    if (P->tn[b] < 1.0) plan_rows(*P, A, b, gl, work);  // t = 1 is the diagonal: G = h, nothing to integrate
  P->E_edge = RowMat::Zero(edge == EdgeCondition::neumann ? NN : 0, N);
  std::vector<double> basis(N);
  for (int a = 1; a < N && edge == EdgeCondition::neumann; ++a)
    for (int b = 0; b < N; ++b) {
      const double eta = P->xn[a] * (1.0 - P->tn[b]);
      if (eta <= 0.0) continue;
      for (int i = 0; i < m; ++i) {
        barycentric_basis(P->xn, P->xw, eta * gl.nodes[i], basis.data());
        for (int c = 0; c < N; ++c) P->E_edge(a * N + b, c) += eta * gl.weights[i] * basis[c];
      }
    }
  P->Dx = differentiation_matrix(P->xn, P->xw);
  P->Dt = P->Dx;
  // Chebyshev coefficients from values at x_k = -cos(k pi / n): c_j = (2/n) sum'' (-1)^j cos(jk pi/n) f_k.
  P->cheb = RowMat::Zero(N, N);
  for (int j = 0; j <= n; ++j)
    for (int kk = 0; kk <= n; ++kk) {
      double v = (2.0 / n) * ((j % 2) ? -1.0 : 1.0) * std::cos(std::numbers::pi * j * kk / n);
      if (kk == 0 || kk == n) v *= 0.5;
      if (j == 0 || j == n) v *= 0.5;
      P->cheb(j, kk) = v;
    }
  return P;
}

// Built on first use, per degree, rule and edge (a design's kernels all have the Neumann edge).
std::shared_ptr<const SpectralPlan> plan_for(int n, int m, EdgeCondition edge) {
  static std::mutex mu;
  static std::map<std::tuple<int, int, EdgeCondition>, std::shared_ptr<const SpectralPlan>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[{n, m, edge}];
  if (!slot) slot = build_plan(n, m, edge);
  return slot;
}

class SpectralRepresentation final : public KernelRepresentation {
 public:
  SpectralRepresentation(std::shared_ptr<const SpectralPlan> plan, double L, std::vector<double> U)
      : P_(std::move(plan)), L_(L), U_(std::move(U)) {
    const int N = P_->n + 1;
    Ux_.assign(N * N, 0.0);
    V_.assign(N * N, 0.0);
    std::vector<double> Ut(N * N, 0.0);
    for (int a = 0; a < N; ++a)
      for (int b = 0; b < N; ++b) {
        double sx = 0.0, st = 0.0;
        for (int c = 0; c < N; ++c) {
          sx += P_->Dx[a * N + c] * U_[c * N + b];
          st += P_->Dt[b * N + c] * U_[a * N + c];
        }
        Ux_[a * N + b] = sx / L_;
        Ut[a * N + b] = st;
      }
    for (int a = 1; a < N; ++a)
      for (int b = 0; b < N; ++b) V_[a * N + b] = Ut[a * N + b] / (L_ * P_->xn[a]);
    for (int b = 0; b < N; ++b) {  // K_y at the vertex: lim U_t / x = d/dx U_t at x = 0
      double s = 0.0;
      for (int c = 0; c < N; ++c) s += P_->Dx[c] * Ut[c * N + b];
      V_[b] = s / L_;
    }
  }
  [[nodiscard]] double L() const override { return L_; }

  [[nodiscard]] KernelValue evaluate(double x, double y) const override {
    const int N = P_->n + 1;
    double lx[64], lt[64];
    const double t = bases(x, y, lx, lt);
    double K = 0.0, Kux = 0.0, Ky = 0.0;
    for (int a = 0; a < N; ++a) {
      double su = 0.0, sux = 0.0, sv = 0.0;
      const double* u = &U_[a * N];
      const double* ux = &Ux_[a * N];
      const double* v = &V_[a * N];
      for (int b = 0; b < N; ++b) {
        su += lt[b] * u[b];
        sux += lt[b] * ux[b];
        sv += lt[b] * v[b];
      }
      K += lx[a] * su;
      Kux += lx[a] * sux;
      Ky += lx[a] * sv;
    }
    return {K, Kux - t * Ky, Ky};
  }

  // K alone: one contraction instead of three (the Fredholm assembly and its check need no more).
  [[nodiscard]] double value(double x, double y) const override {
    const int N = P_->n + 1;
    double lx[64], lt[64];
    (void)bases(x, y, lx, lt);
    double K = 0.0;
    for (int a = 0; a < N; ++a) {
      const double* u = &U_[a * N];
      double su = 0.0;
      for (int b = 0; b < N; ++b) su += lt[b] * u[b];
      K += lx[a] * su;
    }
    return K;
  }

  [[nodiscard]] std::vector<GridPoint> grid() const override {
    const int N = P_->n + 1;
    std::vector<GridPoint> pts;
    pts.push_back({0.0, 0.0, U_[0]});
    for (int a = 1; a < N; ++a)
      for (int b = 0; b < N; ++b) {
        const double x = L_ * P_->xn[a];
        pts.push_back({x, x * P_->tn[b], U_[a * N + b]});
      }
    return pts;
  }

 private:
  // The Lagrange bases at (x / L, y / x) of the collapsed square; returns t = y / x.
  double bases(double x, double y, double* lx, double* lt) const {
    const double t = x > 0.0 ? std::clamp(y / x, 0.0, 1.0) : 0.0;
    barycentric_basis(P_->xn, P_->xw, x / L_, lx);
    barycentric_basis(P_->tn, P_->tw, t, lt);
    return t;
  }

  std::shared_ptr<const SpectralPlan> P_;
  double L_;
  std::vector<double> U_, Ux_, V_;
};

// The problem's data at the nodes (x_a, x_a t_b) of the collapsed square: the boundary part G0 of the
// integral equation, lambda and the forcing f.
struct NodalData {
  Eigen::VectorXd G0, lam, f;
  [[nodiscard]] bool finite() const { return G0.allFinite() && lam.allFinite() && f.allFinite(); }
};

NodalData nodal_data(const GoursatProblem& p, const SpectralPlan& plan, int m) {
  const int N = plan.n + 1, NN = N * N;
  const double L = p.L;
  const bool neumann = p.edge == EdgeCondition::neumann;
  NodalData d{Eigen::VectorXd(NN), Eigen::VectorXd(NN), Eigen::VectorXd(NN)};
  const QuadratureRule gl = gauss_legendre(m, 0.0, 1.0);
  const double h0 = p.h(0.0);
  // Every point first, then one (batch) evaluation per field and set of points.
  std::vector<double> x(NN), y(NN), half_xi(NN), half_eta(NN), eta(NN);
  for (int a = 0; a < N; ++a)
    for (int b = 0; b < N; ++b) {
      const int k = a * N + b;
      x[k] = L * plan.xn[a];
      y[k] = x[k] * plan.tn[b];
      half_xi[k] = 0.5 * (x[k] + y[k]);
      eta[k] = x[k] - y[k];
      half_eta[k] = 0.5 * eta[k];
    }
  p.lambda.evaluate(x.data(), y.data(), d.lam.data(), NN);
  p.f.evaluate(x.data(), y.data(), d.f.data(), NN);
  std::vector<double> hx(NN), he(NN);
  p.h.evaluate(half_xi.data(), hx.data(), NN);
  p.h.evaluate(half_eta.data(), he.data(), NN);
  if (neumann) {
    std::vector<double> gint(NN, 0.0);
    if (!p.g.is_zero()) {
      std::vector<double> pts(static_cast<std::size_t>(NN) * m), gv(pts.size());
      for (int k = 0; k < NN; ++k)
        for (int i = 0; i < m; ++i) pts[static_cast<std::size_t>(k) * m + i] = eta[k] * gl.nodes[i];
      p.g.evaluate(pts.data(), gv.data(), pts.size());
      for (int k = 0; k < NN; ++k)
        if (eta[k] > 0.0)
          for (int i = 0; i < m; ++i) gint[k] += eta[k] * gl.weights[i] * gv[static_cast<std::size_t>(k) * m + i];
    }
    for (int k = 0; k < NN; ++k) d.G0(k) = hx[k] + he[k] - h0 - gint[k];
  } else {
    std::vector<double> ge(NN);
    p.g.evaluate(eta.data(), ge.data(), NN);
    for (int k = 0; k < NN; ++k) d.G0(k) = ge[k] + hx[k] - he[k];
  }
  return d;
}

// The Robin edge's term -beta L E G(x_a, 0) of the integral equation (zero without one).
Eigen::VectorXd robin_term(const SpectralPlan& P, double beta_L, const Eigen::VectorXd& G) {
  const int N = P.n + 1;
  Eigen::VectorXd edge(N);
  for (int a = 0; a < N; ++a) edge(a) = G(a * N);
  return -beta_L * (P.E_edge * edge);
}

// Picard iteration G <- base + scale W (lambda G) [- beta L E G_edge]; returns the iterations taken,
// or -1 when it did not converge (or stagnate at round-off) within the limit.
int picard(Eigen::VectorXd& G, const Eigen::VectorXd& base, const RowMat& W, double scale,
           const Eigen::VectorXd& lam, const SpectralPlan& P, double beta_L, const GoursatOptions& o) {
  double prev = std::numeric_limits<double>::infinity();
  for (int it = 0; it < o.picard_max_iterations; ++it) {
    Eigen::VectorXd Gn = base + scale * (W * lam.cwiseProduct(G));
    if (beta_L != 0.0) Gn += robin_term(P, beta_L, G);
    const double diff = (Gn - G).lpNorm<Eigen::Infinity>();
    const double mag = std::max(Gn.lpNorm<Eigen::Infinity>(), 1e-300);
    G.swap(Gn);
    if (!G.allFinite()) return -1;
    if (diff <= o.picard_tolerance * mag || diff == 0.0) return it + 1;
    // Stagnation at round-off: accept when the update no longer shrinks and is tiny.
    if (it > 4 && diff >= prev && diff <= 1e3 * o.picard_tolerance * mag) return it + 1;
    prev = diff;
  }
  return -1;
}

// The error estimate: the last two Chebyshev coefficients of U in each direction.
double chebyshev_tail(const SpectralPlan& plan, const Eigen::VectorXd& G) {
  const int n = plan.n, N = n + 1;
  Eigen::Map<const RowMat> U(G.data(), N, N);
  const RowMat C = plan.cheb * U * plan.cheb.transpose();
  double tail = 0.0;
  for (int i = 0; i < N; ++i) {
    tail = std::max(tail, std::abs(C(n, i)) + std::abs(C(n - 1, i)));
    tail = std::max(tail, std::abs(C(i, n)) + std::abs(C(i, n - 1)));
  }
  return tail;
}

}  // namespace

GoursatSolution solve_high_order(const GoursatProblem& p, const GoursatOptions& o) {
  o.validate();
  const int m = o.quadrature_points == 0 ? o.degree / 2 + 6 : o.quadrature_points;
  const auto t0 = std::chrono::steady_clock::now();
  auto plan = plan_for(o.degree, m, p.edge);
  const int n = plan->n, N = n + 1, NN = N * N;
  GoursatSummary s;
  s.method = GoursatMethod::high_order;
  s.grid = n;
  s.setup_time_s = seconds_since(t0);
  const NodalData d = nodal_data(p, *plan, m);
  if (!d.finite()) {
    s.status = Status::not_finite;
    s.message = "high_order: lambda, f, h or g is not finite at a node of the triangle";
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  const double scale = 0.25 * p.L * p.L;
  const RowMat& W = plan->W;
  Eigen::VectorXd base = d.G0;
  if (!p.f.is_zero()) base += scale * (W * d.f);
  Eigen::VectorXd G = base;
  const double beta_L = p.edge == EdgeCondition::neumann ? p.robin * p.L : 0.0;
  const int iterations = picard(G, base, W, scale, d.lam, *plan, beta_L, o);
  if (iterations >= 0) {
    s.iterations = iterations;
  } else {  // a direct solve of (I - scale W diag(lambda)) G = base
    RowMat A = RowMat::Identity(NN, NN);
    A.noalias() -= scale * W * d.lam.asDiagonal();
    if (beta_L != 0.0)
      for (int a = 0; a < N; ++a) A.col(a * N) += beta_L * plan->E_edge.col(a);
    Eigen::PartialPivLU<RowMat> lu(A);
    G = lu.solve(base);
    s.iterations = 0;
    const double rc = lu.rcond();
    if (!(rc > 1e-14) || !G.allFinite()) {
      s.status = Status::singular;
      s.message = "high_order: the discrete integral equation is singular to working precision (rcond " +
                  std::to_string(rc) + ")";
      s.wall_time_s = seconds_since(t0);
      return {nullptr, s};
    }
  }
  s.error_estimate = chebyshev_tail(*plan, G);
  s.nodes = static_cast<long long>(n) * N + 1;
  s.status = Status::success;
  auto rep =
      std::make_shared<SpectralRepresentation>(plan, p.L, std::vector<double>(G.data(), G.data() + NN));
  s.wall_time_s = seconds_since(t0);
  return {rep, s};
}

}  // namespace hyperarm::detail
