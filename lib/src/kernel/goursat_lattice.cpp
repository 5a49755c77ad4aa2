// Marching and sparse solvers on the characteristic lattice, and the least-squares systems.
//
// Lattice: nodes (p, q) at xi = p H, eta = q H, H = L / M; G(p, q) = K(x, y) with
// x = (p + q) H / 2, y = (p - q) H / 2. In these coordinates the PDE reads G_{xi eta} = F with
// F = (lambda K + f) / 4. Each cell [p-1, p] x [q-1, q] gives, with the trapezoid rule,
//
//   G(p,q) - G(p-1,q) - G(p,q-1) + G(p-1,q-1) = (H^2/16) sum_corners (lambda G + f)      (C)
//
// The edge y = 0 is the line p = q. Dirichlet: G(q,q) = g(qH). Neumann: a ghost value
// G(q-1, q) at (x_m, -H/2), x_m = (q - 1/2) H, from the central difference
// K_y(x_m, 0) = (G(q, q-1) - G(q-1, q)) / H = g(x_m), and the cell centred at (x_m, 0) with the
// midpoint rule, K(x_m, 0) = (G(q,q) + G(q-1,q-1)) / 2. Every equation is symmetric about its
// centre: second order. With the Dirichlet edge the error expansion is in even powers of H; the
// Neumann edge's ghost step adds odd powers from H^3 on (observed by extrapolation, below).
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SPQRSupport>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "goursat_detail.hpp"
#include "hyperarm/quadrature.hpp"

namespace hyperarm::detail {

LatticeRepresentation::LatticeRepresentation(Lattice lat, std::vector<double> values, int window)
    : lat_(lat), G_(std::move(values)), window_(std::min(window, 8)) {}

std::vector<GridPoint> LatticeRepresentation::grid() const {
  std::vector<GridPoint> pts;
  pts.reserve(G_.size());
  for (int q = 0; q <= lat_.M; ++q)
    for (int p = q; p <= 2 * lat_.M - q; ++p)
      pts.push_back({lat_.x(p, q), lat_.y(p, q), G_[lat_.index(p, q)]});
  return pts;
}

namespace {
// The unit-spaced nodes 0, 1, ..., n - 1 (n = 1..8) and their barycentric weights, built once: the
// windows and lines below interpolate on them with barycentric_basis.
struct UnitNodes {
  std::vector<double> x, w;
};
const UnitNodes& unit_nodes(int n) {
  static const auto table = [] {
    std::array<UnitNodes, 9> t;
    for (int k = 1; k <= 8; ++k) {
      for (int i = 0; i < k; ++i) t[k].x.push_back(i);
      t[k].w = barycentric_weights(t[k].x);
    }
    return t;
  }();
  return table[n];
}
}  // namespace

// Tensor Lagrange interpolation on a w x w window of nodes around (x, y), in one of four frames
// of lattice lines, each holding two of the three sides of T as grid lines (so that each corner
// is a right angle in one of them):
//   0: (x, y)/H on the nodes x = a H, y = b H (p = a + b, q = a - b): sides y = 0 and x = L;
//   1: (xi, eta)/H on the nodes (p, q): the diagonal y = x and (across) y = 0;
//   2: (x, x - y)/H, p = 2a - b, q = b: x = L and the diagonal;
//   3: (y, x - y)/H, p = 2a + b, q = b: y = 0 and the diagonal.
// The window nearest to centred on the point with every node in T, over the frames; false when
// none fits (a lattice too small for the window): the caller fits instead.
bool LatticeRepresentation::tensor(double x, double y, KernelValue& r) const {
  const int w = window_, M = lat_.M;
  const double H = lat_.H;
  int best = -1, best_frame = 0, best_a = 0, best_b = 0;
  double best_u = 0.0, best_v = 0.0;
  for (int frame = 0; frame < 4 && best != 0; ++frame) {
    double u = 0.0, v = x - y;
    switch (frame) {
      case 0: u = x, v = y; break;
      case 1: u = x + y; break;
      case 2: u = x; break;
      case 3: u = y; break;
    }
    u /= H;
    v /= H;
    const auto inside = [&](int a0, int b0) {
      const int e = w - 1;
      switch (frame) {
        case 0: return b0 >= 0 && a0 + e <= M && b0 + e <= a0;
        case 1: return b0 >= 0 && b0 + e <= a0 && a0 + b0 + 2 * e <= 2 * M;
        case 2: return b0 >= 0 && a0 + e <= M && b0 + e <= a0;
        default: return a0 >= 0 && b0 >= 0 && a0 + b0 + 2 * e <= M;
      }
    };
    const int ui = static_cast<int>(std::floor(u)), vi = static_cast<int>(std::floor(v));
    const int ac = ui - (w / 2 - 1), bc = vi - (w / 2 - 1);
    for (int a0 = static_cast<int>(std::ceil(u)) - (w - 1); a0 <= ui; ++a0)
      for (int b0 = static_cast<int>(std::ceil(v)) - (w - 1); b0 <= vi; ++b0)
        if (inside(a0, b0)) {
          const int dist = std::abs(a0 - ac) + std::abs(b0 - bc);
          if (best < 0 || dist < best) best = dist, best_frame = frame, best_a = a0, best_b = b0, best_u = u, best_v = v;
        }
  }
  if (best < 0) return false;
  const int frame = best_frame;
  double lu[8], du[8], lv[8], dv[8];
  barycentric_basis(unit_nodes(w).x, unit_nodes(w).w, best_u - best_a, lu, du);
  barycentric_basis(unit_nodes(w).x, unit_nodes(w).w, best_v - best_b, lv, dv);
  double K = 0.0, Ku = 0.0, Kv = 0.0;
  for (int i = 0; i < w; ++i) {
    double sv = 0.0, sdv = 0.0;
    for (int j = 0; j < w; ++j) {
      const int a = best_a + i, b = best_b + j;
      int p = a, q = b;
      switch (frame) {
        case 0: p = a + b, q = a - b; break;
        case 1: break;
        case 2: p = 2 * a - b; break;
        case 3: p = 2 * a + b; break;
      }
      const double g = G_[lat_.index(p, q)];
      sv += lv[j] * g;
      sdv += dv[j] * g;
    }
    K += lu[i] * sv;
    Ku += du[i] * sv;
    Kv += lu[i] * sdv;
  }
  Ku /= H;
  Kv /= H;
  r.K = K;
  switch (frame) {  // (K_x, K_y) from the frame's (K_u, K_v)
    case 0: r.Kx = Ku, r.Ky = Kv; break;
    case 1: r.Kx = Ku + Kv, r.Ky = Ku - Kv; break;
    case 2: r.Kx = Ku + Kv, r.Ky = -Kv; break;
    case 3: r.Kx = Kv, r.Ky = Ku - Kv; break;
  }
  return true;
}

KernelValue LatticeRepresentation::evaluate(double x, double y) const {
  KernelValue r;
  if (window_ < 2 || !tensor(x, y, r)) r = fit(x, y);
  // At a lattice node the value is the node's own.
  const double pf = (x + y) / lat_.H, qf = (x - y) / lat_.H;
  const double rp = std::round(pf), rq = std::round(qf);
  if (std::abs(pf - rp) < 1e-9 && std::abs(qf - rq) < 1e-9 && lat_.inside(int(rp), int(rq))) {
    r.K = G_[lat_.index(int(rp), int(rq))];
  }
  return r;
}

KernelValue LatticeRepresentation::fit(double x, double y) const {
  // Weighted least-squares fit of a total-degree-3 polynomial in (xi, eta) to the lattice values
  // in a 6 x 6 window clipped to T: values to O(H^4), derivatives to O(H^3), well inside the
  // scheme's O(H^2). A fit near a corner with too few nodes drops to a lower degree. High-order
  // values (window_ > 0; the fit is then used only where no tensor window fits, near the acute
  // corners) get degree window_ - 1 on a window widened until it holds twice the coefficients.
  const int D = window_ >= 2 ? window_ - 1 : 3;
  const int need = D == 3 ? 14 : (D + 1) * (D + 2);
  const int r_first = D == 3 ? 2 : D / 2 + 1, r_step = D == 3 ? 2 : 1, r_last = D == 3 ? 4 : D + 1;
  const double pf = (x + y) / lat_.H, qf = (x - y) / lat_.H;
  const int p0 = static_cast<int>(std::floor(pf)), q0 = static_cast<int>(std::floor(qf));
  constexpr int kMax = 18 * 18;
  double u[kMax], v[kMax], val[kMax], wt[kMax];
  int n = 0;
  double scale = 1.0;  // (u, v) in units of `scale` nodes, for the conditioning of high degrees
  // 6 x 6 window; in the acute corners of T it holds too few nodes, so widen it to 10 x 10.
  for (int r = r_first; r <= r_last && n < need; r += r_step) {
    n = 0;
    scale = D == 3 ? 1.0 : static_cast<double>(r);
    for (int q = q0 - r; q <= q0 + r + 1; ++q)
      for (int p = p0 - r; p <= p0 + r + 1; ++p) {
        if (!lat_.inside(p, q)) continue;
        u[n] = (p - pf) / scale;
        v[n] = (q - qf) / scale;
        val[n] = G_[lat_.index(p, q)];
        wt[n] = 1.0 / (1.0 + scale * scale * (u[n] * u[n] + v[n] * v[n]));
        ++n;
      }
  }
  int degree = D;
  while (degree > 0 && n < (degree + 1) * (degree + 2) / 2 + 2) --degree;
  const int nb = (degree + 1) * (degree + 2) / 2;
  Eigen::MatrixXd A(n, nb);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double sw = std::sqrt(wt[i]);
    int c = 0;
    for (int d = 0; d <= degree; ++d)
      for (int j = 0; j <= d; ++j) A(i, c++) = sw * std::pow(u[i], d - j) * std::pow(v[i], j);
    b(i) = sw * val[i];
  }
  const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(b);
  KernelValue r;
  r.K = coef(0);
  if (nb >= 3) {
    const double gxi = coef(1) / (lat_.H * scale), geta = coef(2) / (lat_.H * scale);
    r.Kx = gxi + geta;
    r.Ky = gxi - geta;
  }
  return r;
}

namespace {

// Values of lambda and f on the lattice: lambda constant, per node, or (of_x / of_y) on the 2M + 1
// lattice lines, x = (p + q) H / 2 or y = (p - q) H / 2 (index m = p + q or p - q); f per node or zero.
struct NodeData {
  enum class Lam { constant, node, line_x, line_y } lam_kind = Lam::constant;
  bool f_zero = true;
  double lam_c = 0.0;
  std::vector<double> lam, f;  // lam: per node or per line
  // h on the diagonal nodes, h(p H / 2), p = 0..2M; g on the Dirichlet edge nodes, g(q H), q = 0..M
  // (empty: Neumann, whose edge data are at the midpoints).
  std::vector<double> h_diag, g_edge;
  [[nodiscard]] double lam_at(long long k, int p, int q) const {
    switch (lam_kind) {
      case Lam::constant: return lam_c;
      case Lam::node: return lam[k];
      case Lam::line_x: return lam[p + q];
      case Lam::line_y: return lam[p - q];
    }
    return lam_c;
  }
};

// Every value is computed once: per node, or per line for a one-variable lambda.
NodeData sample(const GoursatProblem& p, const Lattice& lat) {
  NodeData d;
  {
    std::vector<double> t(2 * lat.M + 1);
    for (int m = 0; m <= 2 * lat.M; ++m) t[m] = 0.5 * m * lat.H;
    d.h_diag.resize(t.size());
    p.h.evaluate(t.data(), d.h_diag.data(), t.size());
    if (p.edge == EdgeCondition::dirichlet) {
      for (int q = 0; q <= lat.M; ++q) t[q] = q * lat.H;
      d.g_edge.resize(lat.M + 1);
      p.g.evaluate(t.data(), d.g_edge.data(), d.g_edge.size());
    }
  }
  d.lam_c = p.lambda.constant_value();
  d.f_zero = p.f.is_zero();
  switch (p.lambda.kind()) {
    case Field2::Kind::constant: d.lam_kind = NodeData::Lam::constant; break;
    case Field2::Kind::function: d.lam_kind = NodeData::Lam::node; break;
    case Field2::Kind::of_x: d.lam_kind = NodeData::Lam::line_x; break;
    case Field2::Kind::of_y: d.lam_kind = NodeData::Lam::line_y; break;
  }
  if (d.lam_kind == NodeData::Lam::line_x || d.lam_kind == NodeData::Lam::line_y) {
    std::vector<double> t(2 * lat.M + 1);
    for (int m = 0; m <= 2 * lat.M; ++m) t[m] = 0.5 * m * lat.H;
    d.lam.resize(t.size());
    p.lambda.evaluate_one_variable(t.data(), d.lam.data(), t.size());
  }
  const bool per_node = d.lam_kind == NodeData::Lam::node;
  if (!per_node && d.f_zero) return d;
  // The nodes' coordinates in index order, then one (batch) evaluation per field.
  std::vector<double> x(lat.size()), y(lat.size());
  for (int q = 0; q <= lat.M; ++q)
    for (int pp = q; pp <= 2 * lat.M - q; ++pp) {
      const long long k = lat.index(pp, q);
      x[k] = lat.x(pp, q);
      y[k] = lat.y(pp, q);
    }
  if (per_node) {
    d.lam.resize(lat.size());
    p.lambda.evaluate(x.data(), y.data(), d.lam.data(), x.size());
  }
  if (!d.f_zero) {
    d.f.resize(lat.size());
    p.f.evaluate(x.data(), y.data(), d.f.data(), x.size());
  }
  return d;
}

// The data of the half lattice (every other line of `fine`): no new evaluation.
NodeData subsample(const NodeData& fine, const Lattice& fl, const Lattice& half) {
  NodeData d = fine;
  d.h_diag.resize(2 * half.M + 1);
  for (int m = 0; m <= 2 * half.M; ++m) d.h_diag[m] = fine.h_diag[2 * m];
  if (!fine.g_edge.empty()) {
    d.g_edge.resize(half.M + 1);
    for (int q = 0; q <= half.M; ++q) d.g_edge[q] = fine.g_edge[2 * q];
  }
  if (fine.lam_kind == NodeData::Lam::line_x || fine.lam_kind == NodeData::Lam::line_y) {
    d.lam.resize(2 * half.M + 1);
    for (int m = 0; m <= 2 * half.M; ++m) d.lam[m] = fine.lam[2 * m];
  }
  const bool per_node = fine.lam_kind == NodeData::Lam::node;
  if (per_node) d.lam.assign(half.size(), 0.0);
  if (!fine.f_zero) d.f.assign(half.size(), 0.0);
  for (int q = 0; q <= half.M && (per_node || !fine.f_zero); ++q)
    for (int p = q; p <= 2 * half.M - q; ++p) {
      const long long k = half.index(p, q), kf = fl.index(2 * p, 2 * q);
      if (per_node) d.lam[k] = fine.lam[kf];
      if (!fine.f_zero) d.f[k] = fine.f[kf];
    }
  return d;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

}  // namespace

namespace {

// The march over the lattice in blocks of kRows rows swept together (a wavefront): within a block,
// node (p, q0 + j) follows (p, q0 + j - 1) at the same p, so that the rows' recurrences, each a
// chain of dependent operations, overlap; in the block's middle the nodes of the last column stay
// in registers. `edge(q)` sets the edge node (q, q); `step(p, q, a, b, d)` returns G(p, q) from
// a = G(p-1, q), b = G(p, q-1), d = G(p-1, q-1). The values are those of a row-by-row march.
constexpr int kRows = 4;
template <class Edge, class Step>
void wavefront(const Lattice& lat, std::vector<double>& G, const Edge& edge, const Step& step) {
  const int M = lat.M;
  const auto node = [&](int p, int q) {
    if (p == q) return edge(q);
    G[lat.index(p, q)] = step(p, q, G[lat.index(p - 1, q)], G[lat.index(p, q - 1)], G[lat.index(p - 1, q - 1)]);
  };
  int q0 = 1;
  for (; q0 + kRows - 1 <= M; q0 += kRows) {
    const int q_last = q0 + kRows - 1, p_end = 2 * M - q0;
    const int p_steady = q_last + 1, p_steady_end = 2 * M - q_last;  // every row of the block interior
    for (int p = q0; p < p_steady && p <= p_end; ++p)
      for (int q = q0; q <= std::min(p, q_last); ++q)
        if (p <= 2 * M - q) node(p, q);
    if (p_steady <= p_steady_end) {
      double a[kRows];
      for (int j = 0; j < kRows; ++j) a[j] = G[lat.index(p_steady - 1, q0 + j)];
      for (int p = p_steady; p <= p_steady_end; ++p) {
        double b = G[lat.index(p, q0 - 1)], d = G[lat.index(p - 1, q0 - 1)];
        for (int j = 0; j < kRows; ++j) {
          const double v = step(p, q0 + j, a[j], b, d);
          d = a[j];
          b = v;
          a[j] = v;
          G[lat.index(p, q0 + j)] = v;
        }
      }
    }
    for (int p = std::max(p_steady, p_steady_end + 1); p <= p_end; ++p)
      for (int q = q0; q <= q_last; ++q)
        if (q <= p && p <= 2 * M - q) node(p, q);
  }
  for (int q = q0; q <= M; ++q)  // the rows left over, one by one
    for (int p = q; p <= 2 * M - q; ++p) node(p, q);
}

// A one-variable lambda: the cell step's coefficients 1 + c lambda, 1 - c lambda and the inverse of
// the latter once per line, so that the recurrence along a row has no division in it.
struct LineCoefficients {
  std::vector<double> P, Q, inv;
  LineCoefficients(const NodeData& nd, double c) {
    const std::size_t n = nd.lam.size();
    P.resize(n), Q.resize(n), inv.resize(n);
    for (std::size_t m = 0; m < n; ++m) {
      P[m] = 1.0 + c * nd.lam[m];
      Q[m] = 1.0 - c * nd.lam[m];
      inv[m] = 1.0 / Q[m];
    }
  }
  // Lines m in [lo, hi] are the ones a cell's new node lies on.
  [[nodiscard]] bool singular(int lo, int hi, double tiny) const {
    for (int m = lo; m <= hi; ++m)
      if (std::abs(Q[m]) < tiny) return true;
    return false;
  }
};

bool march_with(const GoursatProblem& prob, const Lattice& lat, const NodeData& nd, std::vector<double>& G,
                GoursatSummary& s) {
  const int M = lat.M;
  const double H = lat.H, c = H * H / 16.0;
  const bool by_line = nd.lam_kind == NodeData::Lam::line_x || nd.lam_kind == NodeData::Lam::line_y;
  const LineCoefficients lc = by_line ? LineCoefficients(nd, c) : LineCoefficients(NodeData{}, c);
  G.assign(lat.size(), 0.0);
  const bool neumann = prob.edge == EdgeCondition::neumann;
  // The boundary data: h on the diagonal and g at the Dirichlet edge nodes from the node data
  // (sampled once, subsampled for the coarser lattices); lambda, f, g at the Neumann edge
  // midpoints, each in one (batch) evaluation.
  std::copy(nd.h_diag.begin(), nd.h_diag.end(), G.begin());
  std::vector<double> te(M + 1, 0.0), zero(M + 1, 0.0), ge(M + 1), le(M + 1), fe(M + 1);
  if (!neumann) std::copy(nd.g_edge.begin(), nd.g_edge.end(), ge.begin());
  if (neumann) {
    for (int q = 1; q <= M; ++q) te[q] = (q - 0.5) * H;
    prob.g.evaluate(te.data() + 1, ge.data() + 1, M);
    prob.lambda.evaluate(te.data() + 1, zero.data() + 1, le.data() + 1, M);
    prob.f.evaluate(te.data() + 1, zero.data() + 1, fe.data() + 1, M);
  }
  const double tiny = 1e-10;
  // Every division checked before the march, so that the steps below cannot fail.
  const auto singular = [&s](const char* what) {
    s.status = GoursatStatus::singular;
    s.message = std::string("marching: ") + what + " singular (1 - H^2 lambda / " +
                (what[0] == 'e' ? "8" : "16") + " = 0); refine the grid";
    return false;
  };
  if (neumann)
    for (int q = 1; q <= M; ++q)
      if (std::abs(1.0 - H * H * le[q] / 8.0) < tiny) return singular("edge step");
  if (nd.lam_kind == NodeData::Lam::constant && std::abs(1.0 - c * nd.lam_c) < tiny) return singular("cell step");
  if (by_line && (nd.lam_kind == NodeData::Lam::line_y ? lc.singular(1, 2 * M - 2, tiny) : lc.singular(3, 2 * M, tiny)))
    return singular("cell step");
  if (nd.lam_kind == NodeData::Lam::node)
    for (int q = 1; q <= M; ++q)
      for (int p = q + 1; p <= 2 * M - q; ++p)
        if (std::abs(1.0 - c * nd.lam[lat.index(p, q)]) < tiny) return singular("cell step");
  // The edge node (q, q) from (q, q-1) and (q-1, q-1).
  const auto edge = [&](int q) {
    const long long row = lat.offset(q), below = lat.offset(q - 1);
    if (!neumann) {
      G[row] = ge[q];
      return;
    }
    const double lm = le[q], fm = fe[q], gm = ge[q];
    const double A = G[below + 1], B = G[below];
    const double ghost = A - H * gm;
    G[row] = (A + ghost - B + H * H * (lm * B / 8.0 + fm / 4.0)) / (1.0 - H * H * lm / 8.0);
  };
  const double* f = nd.f_zero ? nullptr : nd.f.data();
  const auto forcing = [&](int p, int q) {
    if (!f) return 0.0;
    return f[lat.index(p, q)] + f[lat.index(p - 1, q)] + f[lat.index(p, q - 1)] + f[lat.index(p - 1, q - 1)];
  };
  // One cell: G(p, q) from a = G(p-1, q), b = G(p, q-1), d = G(p-1, q-1); the same expression
  // whichever way lambda is stored (the one-variable paths give the general one's values bit for bit).
  switch (nd.lam_kind) {
    case NodeData::Lam::constant: {
      const double cl = c * nd.lam_c, inv = 1.0 / (1.0 - cl), one_p = 1.0 + cl, one_m = 1.0 - cl;
      if (!f) {
        wavefront(lat, G, edge, [=](int, int, double a, double b, double d) { return (one_p * (a + b) - one_m * d) * inv; });
      } else {
        wavefront(lat, G, edge, [&, cl, inv](int p, int q, double a, double b, double d) {
          return ((1.0 + cl) * a + (1.0 + cl) * b - (1.0 - cl) * d + c * forcing(p, q)) * inv;
        });
      }
      break;
    }
    case NodeData::Lam::node:
      wavefront(lat, G, edge, [&](int p, int q, double a, double b, double d) {
        const double la = nd.lam[lat.index(p - 1, q)], lb = nd.lam[lat.index(p, q - 1)],
                     ld = nd.lam[lat.index(p - 1, q - 1)], lk = nd.lam[lat.index(p, q)];
        const double inv = 1.0 / (1.0 - c * lk);
        return ((1.0 + c * la) * a + (1.0 + c * lb) * b - (1.0 - c * ld) * d + c * forcing(p, q)) * inv;
      });
      break;
    case NodeData::Lam::line_x:  // node (p, q) on line m = p + q; (p-1, q), (p, q-1) on m - 1
      wavefront(lat, G, edge, [&](int p, int q, double a, double b, double d) {
        const int m = p + q;
        return (lc.P[m - 1] * a + lc.P[m - 1] * b - lc.Q[m - 2] * d + c * forcing(p, q)) * lc.inv[m];
      });
      break;
    case NodeData::Lam::line_y:  // node (p, q) on line m = p - q; (p-1, q) on m - 1, (p, q-1) on m + 1
      wavefront(lat, G, edge, [&](int p, int q, double a, double b, double d) {
        const int m = p - q;
        return (lc.P[m - 1] * a + lc.P[m + 1] * b - lc.Q[m] * d + c * forcing(p, q)) * lc.inv[m];
      });
      break;
  }
  if (!all_finite(G)) {
    s.status = GoursatStatus::not_finite;
    s.message = "marching: the solution is not finite (lambda, f, h or g not finite on the triangle?)";
    return false;
  }
  return true;
}

}  // namespace

bool march(const GoursatProblem& prob, const Lattice& lat, std::vector<double>& G, GoursatSummary& s) {
  return march_with(prob, lat, sample(prob, lat), G, s);
}

namespace {

void check_grid(const GoursatOptions& o) {
  const int k = o.extrapolation;
  if (k > 0 && (o.grid % (1 << k) != 0 || o.grid / (1 << k) < 4)) {
    throw std::invalid_argument("solve_goursat: options.extrapolation = " + std::to_string(k) +
                                " needs options.grid divisible by 2^" + std::to_string(k) + " = " +
                                std::to_string(1 << k) + " with grid / 2^" + std::to_string(k) +
                                " >= 4, got grid " + std::to_string(o.grid));
  }
}

double lattice_difference(const Lattice& fine, const std::vector<double>& Gf, const Lattice& coarse,
                          const std::vector<double>& Gc) {
  double e = 0.0;
  for (int q = 0; q <= coarse.M; ++q)
    for (int p = q; p <= 2 * coarse.M - q; ++p)
      e = std::max(e, std::abs(Gc[coarse.index(p, q)] - Gf[fine.index(2 * p, 2 * q)]));
  return e;
}

// The value at the half-integer position t of a line of nodes 0..J, value(j) at node j: 6-point
// Lagrange centred on t, shifted inside the line near its ends (fewer points on a short line).
constexpr double kMid[6] = {3.0 / 256, -25.0 / 256, 150.0 / 256, 150.0 / 256, -25.0 / 256, 3.0 / 256};
// With `err`, an estimate of the rule's error is kept in *err (the largest seen): on a line of six
// nodes or more, its change to the 7-point rule (whose error is of higher order: asymptotically
// the 6-point rule's own); on a shorter line, the change from n - 1 to n points (dropping the
// farthest node: the lower rule's error, an estimate from above). The centred stencils of the
// lines' interiors are estimated separately, from sixth differences (extrapolate).
template <class Value>
double along_line(int J, double t, const Value& value, double* err = nullptr) {
  // Weights of n unit-spaced nodes at the half-integer offsets o + 1/2 from the first, once.
  static const auto weights = [] {
    std::array<std::array<std::array<double, 7>, 7>, 8> w{};
    for (int n = 1; n <= 7; ++n)
      for (int o = 0; o < n; ++o) barycentric_basis(unit_nodes(n).x, unit_nodes(n).w, o + 0.5, w[n][o].data());
    return w;
  }();
  const int n = std::min(6, J + 1);
  const int f = static_cast<int>(std::floor(t));
  const int start = std::clamp(f - 2, 0, J + 1 - n);
  const int o = std::clamp(f - start, 0, n - 1);
  double vals[6], v = 0.0;
  for (int i = 0; i < n; ++i) {
    vals[i] = value(start + i);
    v += weights[n][o][i] * vals[i];
  }
  if (!err) return v;
  if (n == 6 && J >= 6) {
    const int s7 = start + 6 <= J ? start : start - 1;
    double v7 = 0.0;
    for (int i = 0; i < 7; ++i) v7 += weights[7][f - s7][i] * value(s7 + i);
    *err = std::max(*err, std::abs(v - v7));
  } else if (n >= 2 && n < 6) {
    // n - 1 points: drop the node farthest from t (the first when t is past the middle).
    const int s0 = o + 0.5 > 0.5 * (n - 1) ? 1 : 0, oo = std::clamp(o - s0, 0, n - 2);
    double v1 = 0.0;
    for (int i = 0; i < n - 1; ++i) v1 += weights[n - 1][oo][i] * vals[s0 + i];
    *err = std::max(*err, std::abs(v - v1));
  }
  return v;
}

// sum_i kMid[i] r_i[k]: the centred stencil over six lines of values.
inline double mid6(const double* const* r, long long k) {
  return kMid[0] * r[0][k] + kMid[1] * r[1][k] + kMid[2] * r[2][k] + kMid[3] * r[3][k] + kMid[4] * r[4][k] +
         kMid[5] * r[5][k];
}

// Values on `coarse` (spacing 2H) carried to every node of `fine` (M = 2 Mc). A fine node (p, q)
// that is not a coarse one is the midpoint of two coarse neighbours along a lattice line:
//   p odd, q even: along the coarse row q/2 (eta constant);
//   p even, q odd: along the coarse column p/2 (xi constant);
//   both odd: along the coarse line (p + q)/2 = pc + qc (x constant), or along the edge y = 0 when
//   p = q.
// Each line runs between two sides of the triangle and the node lies strictly inside it, so the
// interpolation never extrapolates. Where a line is short (near a corner) the node is carried
// along a longer one through fine nodes already computed (see below). Where the six nodes centred
// on the node exist (all but a few nodes near the sides) the weights are kMid and the sums run
// along the rows, for the cache.
std::vector<double> refine(const Lattice& coarse, const std::vector<double>& C, const Lattice& fine, double* err) {
  const int M = fine.M, Mc = coarse.M;
  std::vector<double> F(fine.size());
  const auto c = [&](int pc, int qc) { return C[coarse.index(pc, qc)]; };
  std::vector<int> short_rows;
  for (int q = 0; q <= M; ++q) {
    double* Frow = &F[fine.offset(q)];  // Frow[p - q] = F(p, q)
    const int qc = q / 2;
    if (q % 2 == 0) {
      const double* R = &C[coarse.offset(qc)];  // R[j] = C(qc + j, qc), j = 0..J
      const int J = 2 * Mc - 2 * qc;
      for (int j = 0; j <= J; ++j) Frow[2 * j] = R[j];
      const double* r[6] = {R - 2, R - 1, R, R + 1, R + 2, R + 3};
      for (int j = 0; j < J; ++j) {  // p - q = 2 j + 1, t = j + 1/2
        if (j == 2 && J >= 5) {
          for (; j <= J - 3; ++j) Frow[2 * j + 1] = mid6(r, j);
          if (j >= J) break;
        }
        if (J < 5) {  // a short row near the corner (L, 0): along the fine column, after the odd rows
          short_rows.push_back(q);
          break;
        }
        Frow[2 * j + 1] = along_line(J, j + 0.5, [&](int i) { return R[i]; }, err);
      }
      continue;
    }
    // q odd, t = qc + 1/2 on its line. Column pc = p/2 (p even): C(pc, qc - 2 + i) = rc_i[pc];
    // x constant, S = (p + q)/2 (p odd): C(S - j, j) with j = qc - 2 + i, = rx_i[S].
    const double* rc[6] = {};
    const double* rx[6] = {};
    const bool deep = qc >= 2 && qc + 3 <= Mc;
    if (deep)
      for (int i = 0; i < 6; ++i) {
        const int row = qc - 2 + i;
        rc[i] = &C[coarse.offset(row)] - row;
        rx[i] = &C[coarse.offset(row)] - 2 * row;
      }
    // p odd first: the edge p = q, then S = (p + q)/2 = q + 1 .. M (p = 2 S - q), centred on the
    // x line for S >= 2 qc + 6; nearer the vertex, where the x line is short, along the y line
    // through the same coarse neighbours, (D + j, j) with D = (p - q)/2, when that one is longer.
    Frow[0] = along_line(Mc, 0.5 * q, [&](int j) { return c(j, j); }, err);
    for (int S = q + 1; S <= M; ++S) {
      if (deep && S >= 2 * qc + 6) {
        for (; S <= M; ++S) Frow[2 * S - 2 * q] = mid6(rx, S);
        break;
      }
      const int D = S - q, Jy = (2 * Mc - D) / 2;
      Frow[2 * S - 2 * q] = Jy > S / 2 ? along_line(Jy, 0.5 * q, [&](int j) { return c(D + j, j); }, err)
                                       : along_line(S / 2, 0.5 * q, [&](int j) { return c(S - j, j); }, err);
    }
    // p even: pc = qc + 1 .. 2 Mc - qc - 1, centred on the column for qc + 3 <= pc <= 2 Mc - qc - 3;
    // where the column is shorter than this row, along the row from its odd nodes just computed
    // (Frow[2 i] at p = q + 2 i, i = 0..M - q; the node sits at i = (p - q)/2).
    const int Jr = M - q;
    const auto column = [&](int pc) {
      const int J = std::min(pc, 2 * Mc - pc);
      if (J < Jr && J < 5) return along_line(Jr, 0.5 * (2 * pc - q), [&](int i) { return Frow[2 * i]; }, err);
      return along_line(J, 0.5 * q, [&](int j) { return c(pc, j); }, err);
    };
    for (int pc = qc + 1; pc <= 2 * Mc - qc - 1; ++pc) {
      if (deep && pc == qc + 3) {
        for (; pc <= 2 * Mc - qc - 3; ++pc) Frow[2 * pc - q] = mid6(rc, pc);
        if (pc > 2 * Mc - qc - 1) break;
      }
      Frow[2 * pc - q] = column(pc);
    }
  }
  // The odd nodes of the short even rows: along their fine column p, whose odd nodes (2 i + 1, both
  // indices odd) are known; the node q sits at i = q/2 - 1/2.
  for (int q : short_rows)
    for (int p = q + 1; p < 2 * M - q; p += 2) {
      const int top = std::min(p, 2 * M - p);
      F[fine.index(p, q)] =
          along_line((top - 1) / 2, 0.5 * q - 0.5, [&](int i) { return F[fine.index(p, 2 * i + 1)]; }, err);
    }
  return F;
}

// The Romberg table of T[first..first+j] along row q of lattice m (first + j <= m): out[k] =
// A(0, j) at node (q + k, q), and lower[k] = A(0, j - 1) when asked. Lattice i holds that node at
// (p, q) << (m - i). Column kk of the table removes the power H^(2 + step (kk - 1)) of the error
// expansion (the table's own spacing counts as H: the powers' ratios are the same).
void table_row(const std::vector<Lattice>& lat, const std::vector<std::vector<double>>& T, int first, int j,
               int m, int q, int step, double* out, double* lower, std::vector<double>& work) {
  const int n = 2 * lat[m].M - 2 * q + 1;
  work.resize(static_cast<std::size_t>(j + 1) * n);
  for (int i = 0; i <= j; ++i) {
    const int sh = m - (first + i);
    const double* row = &T[first + i][lat[first + i].offset(q << sh)];
    double* A = &work[static_cast<std::size_t>(i) * n];
    for (int k = 0; k < n; ++k) A[k] = row[static_cast<long long>(k) << sh];
  }
  if (j == 0 && lower) std::copy(work.begin(), work.begin() + n, lower);
  for (int kk = 1; kk <= j; ++kk) {
    if (kk == j && lower) std::copy(work.begin(), work.begin() + n, lower);
    const double f = static_cast<double>(1 << (2 + step * (kk - 1))), inv = 1.0 / (f - 1.0);
    for (int i = 0; i + kk <= j; ++i) {
      double* A = &work[static_cast<std::size_t>(i) * n];
      const double* B = A + n;
      for (int k = 0; k < n; ++k) A[k] = (f * A[k] - B[k]) * inv;
    }
  }
  std::copy(work.begin(), work.begin() + n, out);
}

// Richardson extrapolation over the lattices T[0] (M), T[1] (M/2), ..., T[L] (M/2^L), L = levels.
// At a node of lattice m the Romberg table of T[0..j] (j <= m) gives the value of order 2 + step j.
// Working up from the coarsest lattice: D_L is the full table; D_j is the table of T[0..j] plus the
// correction D_{j+1} - (table of T[0..j]) carried from lattice j + 1 (a smooth function of the size
// of the error of order 2 + step j, so that its interpolation error is of higher order still).
// Returns D_0; *change gets the last column's change on lattice L, max |A(0, L) - A(0, L - 1)|, and
// *err the corrections' interpolation error: the largest indicator on short lines (along_line)
// plus the 6-point rule's error from sixth differences, summed over the levels.
std::vector<double> extrapolate(const std::vector<Lattice>& lat, const std::vector<std::vector<double>>& T,
                                int levels, int step, double* change, double* err) {
  const int L = levels;
  std::vector<double> work, row, lower;
  std::vector<double> D(lat[L].size());
  *change = 0.0;
  for (int q = 0; q <= lat[L].M; ++q) {
    const int n = 2 * lat[L].M - 2 * q + 1;
    lower.resize(n);
    double* out = &D[lat[L].offset(q)];
    table_row(lat, T, 0, L, L, q, step, out, lower.data(), work);
    for (int k = 0; k < n; ++k) *change = std::max(*change, std::abs(out[k] - lower[k]));
  }
  for (int j = L - 1; j >= 0; --j) {
    const Lattice& c = lat[j + 1];
    std::vector<double> corr(c.size());
    for (int q = 0; q <= c.M; ++q) {
      const int n = 2 * c.M - 2 * q + 1;
      row.resize(n);
      table_row(lat, T, 0, j, j + 1, q, step, row.data(), nullptr, work);
      const double* d = &D[c.offset(q)];
      double* r = &corr[c.offset(q)];
      for (int k = 0; k < n; ++k) r[k] = d[k] - row[k];
    }
    // The 6-point midpoint rule's own error, f^(6) h^6 (5/2 3/2 1/2)^2 / 6!, from the correction's
    // sixth differences along the coarse rows: added to *err.
    double d6 = 0.0;
    for (int q = 0; q <= c.M && err; ++q) {
      const double* r = &corr[c.offset(q)];
      for (int i = 0; i + 6 <= 2 * c.M - 2 * q; ++i)
        d6 = std::max(d6, std::abs(r[i] - 6 * r[i + 1] + 15 * r[i + 2] - 20 * r[i + 3] + 15 * r[i + 4] -
                                   6 * r[i + 5] + r[i + 6]));
    }
    if (err) *err += d6 * (2.5 * 1.5 * 0.5) * (2.5 * 1.5 * 0.5) / 720.0;
    std::vector<double> next = refine(c, corr, lat[j], err);
    if (j == 0) {
      for (std::size_t k = 0; k < next.size(); ++k) next[k] += T[0][k];
    } else {
      for (int q = 0; q <= lat[j].M; ++q) {
        const int n = 2 * lat[j].M - 2 * q + 1;
        row.resize(n);
        table_row(lat, T, 0, j, j, q, step, row.data(), nullptr, work);
        double* r = &next[lat[j].offset(q)];
        for (int k = 0; k < n; ++k) r[k] += row[k];
      }
    }
    D.swap(next);
  }
  return D;
}

// The summary of a lattice method before it runs.
GoursatSummary start_summary(const GoursatOptions& o, GoursatMethod method) {
  GoursatSummary s;
  s.method = method;
  s.grid = o.grid;
  return s;
}

// A solved lattice G: the Richardson error estimate from the half lattice (marched; the two
// lattice methods solve the same equations), success, the representation.
GoursatSolution finish(const GoursatProblem& p, const GoursatOptions& o, const Lattice& lat, const NodeData& data,
                       std::vector<double> G, GoursatSummary& s, std::chrono::steady_clock::time_point t0) {
  s.nodes = lat.size();
  if (o.extrapolation > 0) {
    std::vector<Lattice> lats{lat};
    std::vector<std::vector<double>> T;
    T.push_back(std::move(G));
    NodeData d = data;
    for (int k = 1; k <= o.extrapolation; ++k) {
      const int Mk = lat.M >> k;
      lats.push_back(Lattice{Mk, p.L, p.L / Mk});
      d = subsample(d, lats[k - 1], lats[k]);
      std::vector<double> Gk;
      if (!march_with(p, lats[k], d, Gk, s)) {
        s.message += " (at extrapolation level " + std::to_string(k) + ", M = " + std::to_string(Mk) + ")";
        s.wall_time_s = seconds_since(t0);
        return {nullptr, s};
      }
      s.nodes += lats[k].size();
      T.push_back(std::move(Gk));
    }
    // The Dirichlet lattice's error expansion is in even powers of H; the Neumann edge's ghost step
    // adds the odd ones from H^3 on (observed: its table over even powers stalls at order 3).
    const int step = p.edge == EdgeCondition::dirichlet ? 2 : 1;
    double change = 0.0, interpolation = 0.0;
    G = extrapolate(lats, T, o.extrapolation, step, &change, o.estimate_error ? &interpolation : nullptr);
    // The estimate, where the coarsest lattice halves once more: Richardson's for the result. The
    // same table one lattice coarser (T[1..k+1]) differs from it by (2^order - 1) times its error,
    // asymptotically. Otherwise (or without estimate_error) the last column's change, the error
    // of the value one order lower: a bound where the expansion holds, but pessimistic. To either
    // the corrections' interpolation error is added.
    s.error_estimate = change + interpolation;
    const int k = o.extrapolation, Mc = lat.M >> (k + 1);
    if (o.estimate_error && (lat.M >> k) % 2 == 0) {
      lats.push_back(Lattice{Mc, p.L, p.L / Mc});
      std::vector<double> Gc;
      GoursatSummary sc;
      if (march_with(p, lats.back(), subsample(d, lats[k], lats.back()), Gc, sc)) {
        T.push_back(std::move(Gc));
        std::vector<double> work, a, b;
        double diff = 0.0;
        for (int q = 0; q <= Mc; ++q) {
          const int n = 2 * Mc - 2 * q + 1;
          a.resize(n);
          b.resize(n);
          table_row(lats, T, 0, k, k + 1, q, step, a.data(), nullptr, work);
          table_row(lats, T, 1, k, k + 1, q, step, b.data(), nullptr, work);
          for (int i = 0; i < n; ++i) diff = std::max(diff, std::abs(a[i] - b[i]));
        }
        s.error_estimate = diff / (std::pow(2.0, 2.0 + step * k) - 1.0) + interpolation;
      }
    }
    // Round-off: a march accumulates about M roundings of max |K|.
    double gmax = 0.0;
    for (double v : G) gmax = std::max(gmax, std::abs(v));
    s.error_estimate = std::max(s.error_estimate, std::numeric_limits<double>::epsilon() * lat.M * gmax);
    // The boundary data are exact on every lattice: keep them exactly.
    for (int q = 0; q <= lat.M; ++q) {
      if (q == 0)
        for (int pp = 0; pp <= 2 * lat.M; ++pp) G[lat.index(pp, 0)] = T[0][lat.index(pp, 0)];
      else if (p.edge == EdgeCondition::dirichlet)
        G[lat.index(q, q)] = T[0][lat.index(q, q)];
    }
    if (!all_finite(G)) {
      s.status = GoursatStatus::not_finite;
      s.message = "marching: the extrapolated solution is not finite";
      s.wall_time_s = seconds_since(t0);
      return {nullptr, s};
    }
  } else if (o.estimate_error && o.grid % 2 == 0 && o.grid >= 4) {
    Lattice half{o.grid / 2, p.L, p.L / (o.grid / 2)};
    std::vector<double> Gh;
    GoursatSummary sh;
    if (march_with(p, half, subsample(data, lat, half), Gh, sh))
      s.error_estimate = lattice_difference(lat, G, half, Gh) / 3.0;
  }
  s.status = GoursatStatus::success;
  s.wall_time_s = seconds_since(t0);
  // Between the nodes: cubic tensor windows for the second-order values (order 4, as the fit's),
  // windows of 2k + 4 (at most 8) for extrapolated ones.
  const int window = o.extrapolation > 0 ? 2 * o.extrapolation + 4 : 4;
  return {std::make_shared<LatticeRepresentation>(lat, std::move(G), window), s};
}

}  // namespace

GoursatSolution solve_marching(const GoursatProblem& p, const GoursatOptions& o) {
  check_grid(o);
  const auto t0 = std::chrono::steady_clock::now();
  GoursatSummary s = start_summary(o, GoursatMethod::marching);
  Lattice lat{o.grid, p.L, p.L / o.grid};
  std::vector<double> G;
  const NodeData data = sample(p, lat);
  if (!march_with(p, lat, data, G, s)) {
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  return finish(p, o, lat, data, std::move(G), s, t0);
}

// ---------------------------------------------------------------- sparse assembly
namespace {

using Triplet = Eigen::Triplet<double>;

// Assembles the lattice equations. Unknowns: the (M+1)^2 lattice nodes, then (when the Neumann
// edge is imposed) the M ghosts G(q-1, q). Each equation is multiplied by `scale_*` so that the
// residual norm approximates the continuous L2 norm of the PDE and boundary residuals.
struct Assembly {
  std::vector<Triplet> t;
  std::vector<double> rhs;
  long long rows = 0, cols = 0;
  void add(long long r, long long c, double v) {
    t.emplace_back(static_cast<int>(r), static_cast<int>(c), v);
  }
};

Assembly assemble(const GoursatProblem& prob, const Lattice& lat, const KernelConditions& cond, bool scaled) {
  const int M = lat.M;
  const double H = lat.H, c = H * H / 16.0;
  const NodeData nd = sample(prob, lat);
  auto f_at = [&](long long k) { return nd.f_zero ? 0.0 : nd.f[k]; };
  Assembly a;
  const long long nn = lat.size();
  a.cols = nn + (cond.edge_neumann ? M : 0);
  auto ghost = [&](int q) { return nn + (q - 1); };
  long long r = 0;
  const double w_cell = scaled ? 1.0 / H : 1.0;              // (1/H^2) * sqrt(H^2)
  const double w_edge = scaled ? std::sqrt(H) : 1.0;         // line element H on y = 0
  const double w_ghost = scaled ? 1.0 / std::sqrt(H) : 1.0;  // (1/H) * sqrt(H)
  const double w_diag = scaled ? std::sqrt(0.5 * H) : 1.0;   // line element H/2 in x
  // Diagonal.
  if (cond.diagonal_values) {
    for (int p = 0; p <= 2 * M; ++p) {
      a.add(r, lat.index(p, 0), w_diag);
      a.rhs.push_back(w_diag * cond.h(0.5 * p * H));
      ++r;
    }
  } else {
    const double wd = scaled ? w_diag / (0.5 * H) : 1.0 / (0.5 * H);
    for (int p = 1; p <= 2 * M; ++p) {
      a.add(r, lat.index(p, 0), wd);
      a.add(r, lat.index(p - 1, 0), -wd);
      a.rhs.push_back((scaled ? w_diag : 1.0) * cond.h_derivative((p - 0.5) * 0.5 * H));
      ++r;
    }
  }
  // Edge.
  if (cond.edge_dirichlet) {
    // The corner (0,0) is also a diagonal node: with diagonal values imposed it is not repeated.
    for (int q = cond.diagonal_values ? 1 : 0; q <= M; ++q) {
      a.add(r, lat.index(q, q), w_edge);
      a.rhs.push_back(w_edge * cond.g_dirichlet(q * H));
      ++r;
    }
  }
  if (cond.edge_neumann) {
    for (int q = 1; q <= M; ++q) {
      const double xm = (q - 0.5) * H;
      const double lm = prob.lambda(xm, 0.0), fm = prob.f(xm, 0.0), gm = cond.g_neumann(xm);
      // (G(q, q-1) - ghost) / H = g(x_m); w_ghost carries the 1/H of the difference.
      a.add(r, lat.index(q, q - 1), w_ghost);
      a.add(r, ghost(q), -w_ghost);
      a.rhs.push_back(w_ghost * H * gm);
      ++r;
      // Edge cell, midpoint rule.
      a.add(r, lat.index(q, q), w_cell * (1.0 - H * H * lm / 8.0));
      a.add(r, lat.index(q, q - 1), -w_cell);
      a.add(r, ghost(q), -w_cell);
      a.add(r, lat.index(q - 1, q - 1), w_cell * (1.0 - H * H * lm / 8.0));
      a.rhs.push_back(w_cell * H * H * fm / 4.0);
      ++r;
    }
  }
  // Interior cells.
  for (int q = 1; q <= M; ++q)
    for (int p = q + 1; p <= 2 * M - q; ++p) {
      const long long k = lat.index(p, q), ka = lat.index(p - 1, q), kb = lat.index(p, q - 1),
                      kd = lat.index(p - 1, q - 1);
      a.add(r, k, w_cell * (1.0 - c * nd.lam_at(k, p, q)));
      a.add(r, ka, -w_cell * (1.0 + c * nd.lam_at(ka, p - 1, q)));
      a.add(r, kb, -w_cell * (1.0 + c * nd.lam_at(kb, p, q - 1)));
      a.add(r, kd, w_cell * (1.0 - c * nd.lam_at(kd, p - 1, q - 1)));
      a.rhs.push_back(w_cell * c * (f_at(k) + f_at(ka) + f_at(kb) + f_at(kd)));
      ++r;
    }
  a.rows = r;
  return a;
}

KernelConditions conditions_of(const GoursatProblem& p) {
  KernelConditions c;
  c.edge_neumann = p.edge == EdgeCondition::neumann;
  c.edge_dirichlet = p.edge == EdgeCondition::dirichlet;
  c.diagonal_values = true;
  c.h = p.h;
  if (c.edge_neumann)
    c.g_neumann = p.g;
  else
    c.g_dirichlet = p.g;
  return c;
}

}  // namespace

GoursatSolution solve_sparse(const GoursatProblem& p, const GoursatOptions& o) {
  check_grid(o);
  const auto t0 = std::chrono::steady_clock::now();
  GoursatSummary s = start_summary(o, GoursatMethod::sparse);
  Lattice lat{o.grid, p.L, p.L / o.grid};
  Assembly a = assemble(p, lat, conditions_of(p), false);
  Eigen::SparseMatrix<double> A(a.rows, a.cols);
  A.setFromTriplets(a.t.begin(), a.t.end());
  A.makeCompressed();
  Eigen::Map<const Eigen::VectorXd> b(a.rhs.data(), static_cast<Eigen::Index>(a.rhs.size()));
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) {
    s.status = GoursatStatus::singular;
    s.message = "sparse: UMFPACK could not factor the lattice system (singular to working precision)";
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  const Eigen::VectorXd u = lu.solve(b);
  if (lu.info() != Eigen::Success || !u.allFinite()) {
    s.status = GoursatStatus::not_finite;
    s.message = "sparse: UMFPACK solve failed or produced non-finite values";
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  const double bn = b.norm();
  s.residual = (A * u - b).norm() / (bn > 0 ? bn : 1.0);
  if (!(s.residual <= 1e-8)) {
    s.status = GoursatStatus::singular;
    s.message =
        "sparse: the UMFPACK solve is inaccurate (relative residual " + std::to_string(s.residual) + ")";
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  std::vector<double> G(u.data(), u.data() + lat.size());
  return finish(p, o, lat, sample(p, lat), std::move(G), s, t0);
}

}  // namespace hyperarm::detail

namespace hyperarm {

LeastSquaresReport solve_kernel_least_squares(const GoursatProblem& problem, const KernelConditions& cond,
                                              int grid) {
  problem.validate();
  if (grid < 2)
    throw std::invalid_argument("solve_kernel_least_squares: grid must be >= 2, got " + std::to_string(grid));
  const auto t0 = std::chrono::steady_clock::now();
  LeastSquaresReport rep;
  rep.grid = grid;
  detail::Lattice lat{grid, problem.L, problem.L / grid};
  detail::Assembly a = detail::assemble(problem, lat, cond, true);
  using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, SuiteSparse_long>;
  SpMat A(a.rows, a.cols);
  std::vector<Eigen::Triplet<double, SuiteSparse_long>> t;
  t.reserve(a.t.size());
  for (const auto& e : a.t) t.emplace_back(e.row(), e.col(), e.value());
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  Eigen::Map<const Eigen::VectorXd> b(a.rhs.data(), static_cast<Eigen::Index>(a.rhs.size()));
  rep.rows = a.rows;
  rep.cols = a.cols;
  Eigen::SPQR<SpMat> qr;
  qr.compute(A);
  if (qr.info() != Eigen::Success) {
    rep.status = Status::failed;
    rep.message = "SPQR could not factor the least-squares system";
    rep.wall_time_s = detail::seconds_since(t0);
    return rep;
  }
  const Eigen::VectorXd u = qr.solve(b);
  if (qr.info() != Eigen::Success || !u.allFinite()) {
    rep.status = Status::failed;
    rep.message = "SPQR solve failed or produced non-finite values";
    rep.wall_time_s = detail::seconds_since(t0);
    return rep;
  }
  rep.residual = (A * u - b).norm();
  rep.status = Status::success;
  rep.wall_time_s = detail::seconds_since(t0);
  return rep;
}

}  // namespace hyperarm
