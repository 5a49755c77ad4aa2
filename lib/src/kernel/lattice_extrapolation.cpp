// The marching method: the march, its Richardson error estimate, and the extrapolation over
// halvings of the lattice (kernel.extrapolation), with the corrections carried to the finer lattices.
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

namespace {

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
void refine(const Lattice& coarse, const std::vector<double>& C, const Lattice& fine, double* err,
            std::vector<double>& F) {
  const int M = fine.M, Mc = coarse.M;
  F.resize(fine.size());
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
// Writes D_0 - T[0], the correction to the finest march, to *correction (T stays as it is, for the
// estimate); *change gets the last column's change on lattice L, max |A(0, L) - A(0, L - 1)|, and
// *err the corrections' interpolation error: the largest indicator on short lines (along_line)
// plus the 6-point rule's error from sixth differences, summed over the levels.
void extrapolate(const std::vector<Lattice>& lat, const std::vector<std::vector<double>>& T, int levels, int step,
                 double* change, double* err, std::vector<double>& correction) {
  const int L = levels;
  PooledVector work, row, lower, D, corr, next;
  D.resize(lat[L].size());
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
    corr.resize(c.size());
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
    if (j == 0) {
      refine(c, corr, lat[0], err, correction);
      return;
    }
    refine(c, corr, lat[j], err, next);
    for (int q = 0; q <= lat[j].M; ++q) {
      const int n = 2 * lat[j].M - 2 * q + 1;
      row.resize(n);
      table_row(lat, T, 0, j, j, q, step, row.data(), nullptr, work);
      double* r = &next[lat[j].offset(q)];
      for (int k = 0; k < n; ++k) r[k] += row[k];
    }
    D.swap(next);
  }
}

}  // namespace

LatticeSolve start_lattice_solve(const GoursatProblem& p, const GoursatOptions& o, GoursatMethod method) {
  const int k = o.extrapolation;
  if (k > 0 && (o.grid % (1 << k) != 0 || o.grid / (1 << k) < 4)) {
    throw std::invalid_argument("solve_goursat: options.extrapolation = " + std::to_string(k) +
                                " needs options.grid divisible by 2^" + std::to_string(k) + " = " +
                                std::to_string(1 << k) + " with grid / 2^" + std::to_string(k) +
                                " >= 4, got grid " + std::to_string(o.grid));
  }
  LatticeSolve r{Clock::now(), {}, Lattice{o.grid, p.L, p.L / o.grid}};
  r.summary.method = method;
  r.summary.grid = o.grid;
  return r;
}

namespace {
// The extrapolation over o.extrapolation halvings of the lattice (G on the finest): G becomes the
// extrapolated values and s.error_estimate their estimate; false (s says why) on a failed march or
// a non-finite result.
bool extrapolate_solution(const GoursatProblem& p, const GoursatOptions& o, const Lattice& lat,
                          const NodeData& data, std::vector<double>& G, GoursatSummary& s, Clock::time_point t0) {
  std::vector<Lattice> lats{lat};
  std::vector<std::vector<double>> T;
  T.push_back(std::move(G));
  NodeData coarse;  // the data of the coarsest lattice marched so far (the finest's are `data`)
  for (int k = 1; k <= o.extrapolation; ++k) {
    const int Mk = lat.M >> k;
    lats.push_back(Lattice{Mk, p.L, p.L / Mk});
    coarse = subsample(k == 1 ? data : coarse, lats[k - 1], lats[k]);
    std::vector<double> Gk;
    if (!march_with(p, lats[k], coarse, Gk, s)) {
      s.message += " (at extrapolation level " + std::to_string(k) + ", M = " + std::to_string(Mk) + ")";
      s.wall_time_s = seconds_since(t0);
      return false;
    }
    s.nodes += lats[k].size();
    T.push_back(std::move(Gk));
  }
  // The Dirichlet lattice's error expansion is in even powers of H; the Neumann edge's ghost step
  // adds the odd ones from H^3 on (observed: its table over even powers stalls at order 3).
  const int step = p.edge == EdgeCondition::dirichlet ? 2 : 1;
  double change = 0.0, interpolation = 0.0;
  PooledVector correction;
  extrapolate(lats, T, o.extrapolation, step, &change, o.estimate_error ? &interpolation : nullptr, correction);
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
    if (march_with(p, lats.back(), subsample(k == 0 ? data : coarse, lats[k], lats.back()), Gc, sc)) {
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
  // The result in place of the finest march (no second lattice-sized block). The boundary data are
  // exact on every lattice: they keep the march's values (the row q = 0, the Dirichlet edge).
  G = std::move(T[0]);
  const bool dirichlet = p.edge == EdgeCondition::dirichlet;
  for (int q = 1; q <= lat.M; ++q) {
    double* g = &G[lat.offset(q)];
    const double* c = &correction[lat.offset(q)];
    for (int i = dirichlet ? 1 : 0, n = 2 * lat.M - 2 * q + 1; i < n; ++i) g[i] += c[i];
  }
  // Round-off: a march accumulates about M roundings of max |K|.
  double gmax = 0.0;
  for (double v : G) gmax = std::max(gmax, std::abs(v));
  s.error_estimate = std::max(s.error_estimate, std::numeric_limits<double>::epsilon() * lat.M * gmax);
  if (!all_finite(G)) {
    s.status = Status::not_finite;
    s.message = "marching: the extrapolated solution is not finite";
    s.wall_time_s = seconds_since(t0);
    return false;
  }
  return true;
}
}  // namespace

// The largest odd (or tiny) lattice whose error is estimated on the doubled lattice (4 times its
// nodes: up to 16 M doubles); above it an odd lattice has no estimate (unverified under a tolerance).
constexpr int kRefinedEstimateGrid = 2047;

// A solved lattice G: the Richardson error estimate from the half lattice, or from the doubled one
// when there is no half (marched; the two lattice methods solve the same equations), success, the
// representation.
GoursatSolution finish(const GoursatProblem& p, const GoursatOptions& o, const Lattice& lat, const NodeData& data,
                       std::vector<double> G, GoursatSummary& s, Clock::time_point t0) {
  s.nodes = lat.size();
  if (o.extrapolation > 0) {
    if (!extrapolate_solution(p, o, lat, data, G, s, t0)) return {nullptr, s};
  } else if (o.estimate_error && o.grid % 2 == 0 && o.grid >= 4) {
    Lattice half{o.grid / 2, p.L, p.L / (o.grid / 2)};
    std::vector<double> Gh;
    GoursatSummary sh;
    if (march_with(p, half, subsample(data, lat, half), Gh, sh))
      s.error_estimate = lattice_difference(lat, G, half, Gh) / 3.0;
  } else if (o.estimate_error && o.grid <= kRefinedEstimateGrid) {
    // An odd or tiny lattice has no half: Richardson against the doubled lattice, whose nodes hold
    // every node of this one (second order: the error here is 4/3 of the difference).
    Lattice twice{2 * o.grid, p.L, p.L / (2 * o.grid)};
    std::vector<double> G2;
    GoursatSummary s2;
    if (march_with(p, twice, sample(p, twice), G2, s2))
      s.error_estimate = lattice_difference(twice, G2, lat, G) * 4.0 / 3.0;
  }
  s.status = Status::success;
  s.wall_time_s = seconds_since(t0);
  // Between the nodes: cubic tensor windows for the second-order values (order 4, as the fit's),
  // windows of 2k + 4 (at most 8) for extrapolated ones.
  const int window = o.extrapolation > 0 ? 2 * o.extrapolation + 4 : 4;
  return {std::make_shared<LatticeRepresentation>(lat, std::move(G), window), s};
}

GoursatSolution solve_marching(const GoursatProblem& p, const GoursatOptions& o) {
  auto [t0, s, lat] = start_lattice_solve(p, o, GoursatMethod::marching);
  std::vector<double> G;
  const NodeData data = sample(p, lat);
  if (!march_with(p, lat, data, G, s)) {
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  return finish(p, o, lat, data, std::move(G), s, t0);
}

}  // namespace hyperarm::detail
