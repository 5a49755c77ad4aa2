// The sparse method (the lattice equations assembled and factored by UMFPACK) and the
// over-determined least-squares kernel systems (SPQR).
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
      // (G(q, q-1) - ghost) / H = g(x_m) + beta (G(q,q) + G(q-1,q-1)) / 2; w_ghost carries the 1/H
      // of the difference.
      a.add(r, lat.index(q, q - 1), w_ghost);
      a.add(r, ghost(q), -w_ghost);
      if (cond.robin != 0.0) {
        a.add(r, lat.index(q, q), -w_ghost * H * 0.5 * cond.robin);
        a.add(r, lat.index(q - 1, q - 1), -w_ghost * H * 0.5 * cond.robin);
      }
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
  c.robin = p.robin;
  if (c.edge_neumann)
    c.g_neumann = p.g;
  else
    c.g_dirichlet = p.g;
  return c;
}

}  // namespace

GoursatSolution solve_sparse(const GoursatProblem& p, const GoursatOptions& o) {
  auto [t0, s, lat] = start_lattice_solve(p, o, GoursatMethod::sparse);
  Assembly a = assemble(p, lat, conditions_of(p), false);
  Eigen::SparseMatrix<double> A(a.rows, a.cols);
  A.setFromTriplets(a.t.begin(), a.t.end());
  A.makeCompressed();
  Eigen::Map<const Eigen::VectorXd> b(a.rhs.data(), static_cast<Eigen::Index>(a.rhs.size()));
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) {
    s.status = Status::singular;
    s.message = "sparse: UMFPACK could not factor the lattice system (singular to working precision)";
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  const Eigen::VectorXd u = lu.solve(b);
  if (lu.info() != Eigen::Success || !u.allFinite()) {
    s.status = Status::not_finite;
    s.message = "sparse: UMFPACK solve failed or produced non-finite values";
    s.wall_time_s = seconds_since(t0);
    return {nullptr, s};
  }
  const double bn = b.norm();
  s.residual = (A * u - b).norm() / (bn > 0 ? bn : 1.0);
  if (!(s.residual <= 1e-8)) {
    s.status = Status::singular;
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
