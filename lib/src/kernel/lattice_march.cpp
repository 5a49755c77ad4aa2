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
// midpoint rule, K(x_m, 0) = (G(q,q) + G(q-1,q-1)) / 2 (which also carries a Robin edge's
// beta K(x_m, 0) in the difference). Every equation is symmetric about its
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

#include "lattice.hpp"
#include "hyperarm/quadrature.hpp"

namespace hyperarm::detail {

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
  PooledVector x(lat.size()), y(lat.size());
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
  NodeData d;
  d.lam_kind = fine.lam_kind;
  d.f_zero = fine.f_zero;
  d.lam_c = fine.lam_c;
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

// Every division of the march checked before it starts, so that its steps cannot fail: the edge
// step's 1 - H^2 lambda / 8 + H beta / 2 (Neumann, Robin beta; `edge_lambda` at the edge midpoints) and the cell step's
// 1 - H^2 lambda / 16. False, with the summary saying which, when one is zero to 1e-10.
bool divisions_hold(const Lattice& lat, const NodeData& nd, const LineCoefficients& lc,
                    const std::vector<double>* edge_lambda, double beta, GoursatSummary& s) {
  const int M = lat.M;
  const double H = lat.H, c = H * H / 16.0, tiny = 1e-10;
  const auto singular = [&s](const char* what) {
    s.status = Status::singular;
    s.message = std::string("marching: ") + what + " singular (1 - H^2 lambda / " +
                (what[0] == 'e' ? "8" : "16") + " = 0); refine the grid";
    return false;
  };
  if (edge_lambda)
    for (int q = 1; q <= M; ++q)
      if (std::abs(1.0 - H * H * (*edge_lambda)[q] / 8.0 + 0.5 * H * beta) < tiny)
        return singular("edge step");
  switch (nd.lam_kind) {
    case NodeData::Lam::constant:
      if (std::abs(1.0 - c * nd.lam_c) < tiny) return singular("cell step");
      break;
    case NodeData::Lam::line_y:
      if (lc.singular(1, 2 * M - 2, tiny)) return singular("cell step");
      break;
    case NodeData::Lam::line_x:
      if (lc.singular(3, 2 * M, tiny)) return singular("cell step");
      break;
    case NodeData::Lam::node:
      for (int q = 1; q <= M; ++q)
        for (int p = q + 1; p <= 2 * M - q; ++p)
          if (std::abs(1.0 - c * nd.lam[lat.index(p, q)]) < tiny) return singular("cell step");
      break;
  }
  return true;
}

// g at the Dirichlet edge nodes (from the node data); g, lambda, f at the Neumann edge midpoints.
struct EdgeData {
  std::vector<double> g, lambda, f;
};
EdgeData edge_data(const GoursatProblem& prob, const Lattice& lat, const NodeData& nd) {
  const int M = lat.M;
  EdgeData d{std::vector<double>(M + 1), std::vector<double>(M + 1), std::vector<double>(M + 1)};
  if (prob.edge != EdgeCondition::neumann) {
    std::copy(nd.g_edge.begin(), nd.g_edge.end(), d.g.begin());
    return d;
  }
  std::vector<double> te(M + 1, 0.0), zero(M + 1, 0.0);
  for (int q = 1; q <= M; ++q) te[q] = (q - 0.5) * lat.H;
  prob.g.evaluate(te.data() + 1, d.g.data() + 1, M);
  prob.lambda.evaluate(te.data() + 1, zero.data() + 1, d.lambda.data() + 1, M);
  prob.f.evaluate(te.data() + 1, zero.data() + 1, d.f.data() + 1, M);
  return d;
}

}  // namespace

bool march_with(const GoursatProblem& prob, const Lattice& lat, const NodeData& nd, std::vector<double>& G,
                GoursatSummary& s) {
  const double H = lat.H, c = H * H / 16.0;
  const bool by_line = nd.lam_kind == NodeData::Lam::line_x || nd.lam_kind == NodeData::Lam::line_y;
  const LineCoefficients lc = by_line ? LineCoefficients(nd, c) : LineCoefficients(NodeData{}, c);
  G.assign(lat.size(), 0.0);
  const bool neumann = prob.edge == EdgeCondition::neumann;
  // The boundary data: h on the diagonal and g at the Dirichlet edge nodes from the node data
  // (sampled once, subsampled for the coarser lattices); lambda, f, g at the Neumann edge
  // midpoints, each in one (batch) evaluation.
  std::copy(nd.h_diag.begin(), nd.h_diag.end(), G.begin());
  const EdgeData ed = edge_data(prob, lat, nd);
  const std::vector<double>&ge = ed.g, &le = ed.lambda, &fe = ed.f;
  const double beta = prob.robin;
  if (!divisions_hold(lat, nd, lc, neumann ? &le : nullptr, beta, s)) return false;
  // The edge node (q, q) from (q, q-1) and (q-1, q-1).
  const auto edge = [&](int q) {
    const long long row = lat.offset(q), below = lat.offset(q - 1);
    if (!neumann) {
      G[row] = ge[q];
      return;
    }
    const double lm = le[q], fm = fe[q], gm = ge[q];
    const double A = G[below + 1], B = G[below];
    // Ghost G(q-1, q) = A - H (g + beta K(x_m, 0)), K(x_m, 0) = (G(q,q) + B) / 2: the Robin term
    // moves half of itself onto the new node.
    const double ghost_known = A - H * gm - 0.5 * H * beta * B;
    G[row] =
        (A + ghost_known - B + H * H * (lm * B / 8.0 + fm / 4.0)) / (1.0 - H * H * lm / 8.0 + 0.5 * H * beta);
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
    s.status = Status::not_finite;
    s.message = "marching: the solution is not finite (lambda, f, h or g not finite on the triangle?)";
    return false;
  }
  return true;
}

bool march(const GoursatProblem& prob, const Lattice& lat, std::vector<double>& G, GoursatSummary& s) {
  return march_with(prob, lat, sample(prob, lat), G, s);
}

}  // namespace hyperarm::detail
