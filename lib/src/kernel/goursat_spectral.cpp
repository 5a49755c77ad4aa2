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
// d/dtau G(tau,tau) = 2 G_xi - g for Neumann). The double integrals are Gauss–Legendre rules
// applied to the interpolant of F, so the discrete problem is G = G0 + (L^2/4) W (lambda G + f)
// with a matrix W that depends only on n and the rule (cached per (n, m), scaled by L^2).
// The integral operator is of Volterra type, so Picard iteration converges; a dense LU of
// I - (L^2/4) W diag(lambda) is the fallback. The strip int_eta^xi is split into panels
// [eta 2^k, eta 2^{k+1}] so that the rule resolves the scale eta near the edge y = 0.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include "goursat_detail.hpp"
#include "hyperarm/quadrature.hpp"

namespace hyperarm::detail {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SpectralPlan {
  int n = 0, m = 0;
  std::vector<double> xn, xw, tn, tw;  // nodes and barycentric weights on [0,1]
  RowMat W_dirichlet, W_neumann;       // for L = 1: strip only; strip + triangle
  std::vector<double> Dx, Dt;          // differentiation matrices on [0,1]
  RowMat cheb;                         // values -> Chebyshev coefficients, (n+1) x (n+1)
  // For L = 1: E(k, a) = int_0^{eta_k} l_a(x) dx, the integral along the edge up to node k's eta of
  // the x-interpolant through the edge values U(x_a, 0) (a Robin edge's beta int_0^eta K(s, 0) ds).
  RowMat E_edge;
};

void accumulate(const SpectralPlan& P, const std::vector<double>& sx, const std::vector<double>& st,
                const std::vector<double>& sw, double* row) {
  // row(a, b) += sum_s sw[s] l_a(sx[s]) l_b(st[s]), done as one product Lx^T diag(w) Lt.
  const int N = P.n + 1;
  const Eigen::Index S = static_cast<Eigen::Index>(sx.size());
  if (S == 0) return;
  RowMat Lx(S, N), Lt(S, N);
  for (Eigen::Index s = 0; s < S; ++s) {
    barycentric_basis(P.xn, P.xw, sx[s], Lx.row(s).data());
    barycentric_basis(P.tn, P.tw, st[s], Lt.row(s).data());
    Lx.row(s) *= sw[s];
  }
  Eigen::Map<RowMat> R(row, N, N);
  R.noalias() += Lx.transpose() * Lt;
}

std::shared_ptr<const SpectralPlan> build_plan(int n, int m) {
  auto P = std::make_shared<SpectralPlan>();
  P->n = n;
  P->m = m;
  P->xn = chebyshev_lobatto_nodes(n, 0.0, 1.0);
  P->tn = P->xn;
  P->xw = chebyshev_lobatto_weights(n);
  P->tw = P->xw;
  const int N = n + 1, NN = N * N;
  RowMat W_strip = RowMat::Zero(NN, NN), W_tri = RowMat::Zero(NN, NN);
  const QuadratureRule gl = gauss_legendre(m, 0.0, 1.0);
  std::vector<double> sx, st, sw;
  for (int a = 1; a < N; ++a) {  // a = 0 is the collapsed vertex: no area, no integral
    for (int b = 0; b < N; ++b) {
      const double x = P->xn[a], t = P->tn[b];
      const double xi = x * (1.0 + t), eta = x * (1.0 - t);
      const int k = a * N + b;
      if (eta <= 0.0) continue;  // on the diagonal: G = h, nothing to integrate
      // Strip [eta, xi] x [0, eta], in panels [lo, min(2 lo, xi)].
      sx.clear();
      st.clear();
      sw.clear();
      for (double lo = eta; lo < xi; lo *= 2.0) {
        const double hi = std::min(2.0 * lo, xi);
        if (hi - lo <= 1e-15 * xi) break;
        for (int i = 0; i < m; ++i) {
          const double tau = lo + (hi - lo) * gl.nodes[i], wt = (hi - lo) * gl.weights[i];
          for (int j = 0; j < m; ++j) {
            const double s = eta * gl.nodes[j], ws = eta * gl.weights[j];
            const double px = 0.5 * (tau + s), py = 0.5 * (tau - s);
            sx.push_back(px);
            st.push_back(py / px);
            sw.push_back(wt * ws);
          }
        }
      }
      accumulate(*P, sx, st, sw, W_strip.row(k).data());
      // Triangle {0 <= s <= tau <= eta}: s = tau v, weight 2 tau.
      sx.clear();
      st.clear();
      sw.clear();
      for (int i = 0; i < m; ++i) {
        const double tau = eta * gl.nodes[i], wt = eta * gl.weights[i];
        for (int j = 0; j < m; ++j) {
          const double v = gl.nodes[j], wv = gl.weights[j];
          sx.push_back(0.5 * tau * (1.0 + v));
          st.push_back((1.0 - v) / (1.0 + v));
          sw.push_back(2.0 * tau * wt * wv);
        }
      }
      accumulate(*P, sx, st, sw, W_tri.row(k).data());
    }
  }
  P->E_edge = RowMat::Zero(NN, N);
  std::vector<double> basis(N);
  for (int a = 1; a < N; ++a)
    for (int b = 0; b < N; ++b) {
      const double eta = P->xn[a] * (1.0 - P->tn[b]);
      if (eta <= 0.0) continue;
      for (int i = 0; i < m; ++i) {
        barycentric_basis(P->xn, P->xw, eta * gl.nodes[i], basis.data());
        for (int c = 0; c < N; ++c) P->E_edge(a * N + b, c) += eta * gl.weights[i] * basis[c];
      }
    }
  P->W_neumann = W_strip + W_tri;
  P->W_dirichlet = std::move(W_strip);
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

std::shared_ptr<const SpectralPlan> plan_for(int n, int m) {
  static std::mutex mu;
  static std::map<std::pair<int, int>, std::shared_ptr<const SpectralPlan>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[{n, m}];
  if (!slot) slot = build_plan(n, m);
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
  auto plan = plan_for(o.degree, m);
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
  const RowMat& W = p.edge == EdgeCondition::neumann ? plan->W_neumann : plan->W_dirichlet;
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
