// Lattice solutions between the nodes: tensor Lagrange windows in four frames of lattice lines,
// or a local least-squares fit (the marching and sparse methods' representation).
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


}  // namespace hyperarm::detail
