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
// centre: second order, with an error expansion in even powers of H.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SPQRSupport>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "goursat_detail.hpp"

namespace hyperarm::detail {

LatticeRepresentation::LatticeRepresentation(Lattice lat, std::vector<double> values)
    : lat_(lat), G_(std::move(values)) {}

std::vector<GridPoint> LatticeRepresentation::grid() const {
  std::vector<GridPoint> pts;
  pts.reserve(G_.size());
  for (int q = 0; q <= lat_.M; ++q)
    for (int p = q; p <= 2 * lat_.M - q; ++p)
      pts.push_back({lat_.x(p, q), lat_.y(p, q), G_[lat_.index(p, q)]});
  return pts;
}

KernelValue LatticeRepresentation::evaluate(double x, double y) const {
  // Weighted least-squares fit of a total-degree-3 polynomial in (xi, eta) to the lattice values
  // in a 6 x 6 window clipped to T: values to O(H^4), derivatives to O(H^3), well inside the
  // scheme's O(H^2). A fit near a corner with too few nodes drops to a lower degree.
  const double pf = (x + y) / lat_.H, qf = (x - y) / lat_.H;
  const int p0 = static_cast<int>(std::floor(pf)), q0 = static_cast<int>(std::floor(qf));
  double u[128], v[128], val[128], wt[128];
  int n = 0;
  // 6 x 6 window; in the acute corners of T it holds too few nodes, so widen it to 10 x 10.
  for (int r = 2; r <= 4 && n < 14; r += 2) {
    n = 0;
    for (int q = q0 - r; q <= q0 + r + 1; ++q)
      for (int p = p0 - r; p <= p0 + r + 1; ++p) {
        if (!lat_.inside(p, q)) continue;
        u[n] = p - pf;
        v[n] = q - qf;
        val[n] = G_[lat_.index(p, q)];
        wt[n] = 1.0 / (1.0 + u[n] * u[n] + v[n] * v[n]);
        ++n;
      }
  }
  int degree = 3;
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
    const double gxi = coef(1) / lat_.H, geta = coef(2) / lat_.H;
    r.Kx = gxi + geta;
    r.Ky = gxi - geta;
  }
  // At a lattice node the value is the node's own.
  const double rp = std::round(pf), rq = std::round(qf);
  if (std::abs(pf - rp) < 1e-9 && std::abs(qf - rq) < 1e-9 && lat_.inside(int(rp), int(rq))) {
    r.K = G_[lat_.index(int(rp), int(rq))];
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
  // The boundary data, each in one (batch) evaluation: h on the diagonal; g at the edge nodes
  // (Dirichlet) or lambda, f, g at the edge midpoints (Neumann).
  {
    std::vector<double> t(2 * M + 1);
    for (int p = 0; p <= 2 * M; ++p) t[p] = 0.5 * p * H;
    prob.h.evaluate(t.data(), G.data(), t.size());
  }
  std::vector<double> te(M + 1, 0.0), zero(M + 1, 0.0), ge(M + 1), le(M + 1), fe(M + 1);
  for (int q = 1; q <= M; ++q) te[q] = neumann ? (q - 0.5) * H : q * H;
  prob.g.evaluate(te.data() + 1, ge.data() + 1, M);
  if (neumann) {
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
  GoursatOptions::grid_rule.check("solve_goursat: options.grid", o.grid);
}

double lattice_difference(const Lattice& fine, const std::vector<double>& Gf, const Lattice& coarse,
                          const std::vector<double>& Gc) {
  double e = 0.0;
  for (int q = 0; q <= coarse.M; ++q)
    for (int p = q; p <= 2 * coarse.M - q; ++p)
      e = std::max(e, std::abs(Gc[coarse.index(p, q)] - Gf[fine.index(2 * p, 2 * q)]));
  return e;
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
  if (o.estimate_error && o.grid % 2 == 0 && o.grid >= 4) {
    Lattice half{o.grid / 2, p.L, p.L / (o.grid / 2)};
    std::vector<double> Gh;
    GoursatSummary sh;
    if (march_with(p, half, subsample(data, lat, half), Gh, sh))
      s.error_estimate = lattice_difference(lat, G, half, Gh) / 3.0;
  }
  s.status = GoursatStatus::success;
  s.wall_time_s = seconds_since(t0);
  return {std::make_shared<LatticeRepresentation>(lat, std::move(G)), s};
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
