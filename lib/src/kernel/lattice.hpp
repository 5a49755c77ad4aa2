// Internal: the characteristic lattice's data and the steps its two methods (marching, sparse)
// share. The scheme is described in lattice_march.cpp.
#pragma once

#include <vector>

#include "core/scratch.hpp"
#include "goursat_detail.hpp"

namespace hyperarm::detail {

// Values of lambda and f on the lattice: lambda constant, per node, or (of_x / of_y) on the 2M + 1
// lattice lines, x = (p + q) H / 2 or y = (p - q) H / 2 (index m = p + q or p - q); f per node or zero.
struct NodeData {
  enum class Lam { constant, node, line_x, line_y } lam_kind = Lam::constant;
  bool f_zero = true;
  double lam_c = 0.0;
  PooledVector lam, f;  // lam: per node or per line (storage pooled: core/scratch.hpp)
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

// The unit-spaced nodes 0, 1, ..., n - 1 (n = 1..8) and their barycentric weights, built once: the
// interpolation windows and the extrapolation's lines interpolate on them with barycentric_basis.
struct UnitNodes {
  std::vector<double> x, w;
};
const UnitNodes& unit_nodes(int n);

// Every value is computed once: per node, or per line for a one-variable lambda.
NodeData sample(const GoursatProblem& p, const Lattice& lat);
// The data of the half lattice (every other line of `fine`): no new evaluation.
NodeData subsample(const NodeData& fine, const Lattice& fl, const Lattice& half);
// The march with the data sampled; false (and the summary says why) on a singular step or a
// non-finite value.
bool march_with(const GoursatProblem& prob, const Lattice& lat, const NodeData& nd, std::vector<double>& G,
                GoursatSummary& s);

// The opening of a lattice solve: the options checked, the clock, the summary, the lattice.
struct LatticeSolve {
  Clock::time_point t0;
  GoursatSummary summary;
  Lattice lat;
};
LatticeSolve start_lattice_solve(const GoursatProblem& p, const GoursatOptions& o, GoursatMethod method);
// A solved lattice G: the error estimate (Richardson from the half lattice, or the extrapolation's),
// success, the representation.
GoursatSolution finish(const GoursatProblem& p, const GoursatOptions& o, const Lattice& lat, const NodeData& data,
                       std::vector<double> G, GoursatSummary& s, Clock::time_point t0);

}  // namespace hyperarm::detail
