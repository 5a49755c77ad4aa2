#include "limits.hpp"

#include <algorithm>
#include <cmath>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/rules.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

// Costs per node (or per flop) measured on the reference machine, with the commands' whole
// overhead (three kernels, the error estimate, the comparison with the closed form): e.g.
// `kernel --method marching --grid 4096` 6.1 s and 0.80 GB, `--method sparse --grid 1024` 6.4 s and
// 0.35 GB, `kernel-system --grids 1024` 37 s and 3.0 GB, `gains --set gains.nodes=500` 0.7 s,
// `spectrum --set spectrum.N=800` 1.0 s, `spectrum --system closed_loop --set simulation.N=400`
// 9.7 s. Estimates are for planning, not promises: they are meant to be right within a few times.
constexpr double kMarchingBytes = 48, kMarchingSeconds = 3.7e-7;
constexpr double kSparseBytes = 340, kSparseSeconds = 6.1e-6;
constexpr double kSystemBytes = 2900, kSystemSeconds = 3.5e-5;
constexpr double kFredholmSeconds = 5.6e-9;  // per n^3
constexpr double kDenseEigSeconds = 2.4e-9;  // per n^3 (closed loop: nonsymmetric, eigenvectors)
constexpr double kErrorEigSeconds = 2.5e-10; // per n^3 (error system, eigenvalues only)
constexpr double kDenseBytes = 64;           // per n^2 (matrix, Schur form, eigenvectors, complex)

double lattice(int M) { return std::pow(M + 1.0, 2); }

WorkEstimate kernel_estimate(const GoursatOptions& k) {
  const int M = k.grid, n = k.degree;
  switch (k.method) {
    case GoursatMethod::marching: {
      // Extrapolation keeps the coarser lattices and two more of the finest (measured time ~3x).
      const double more = k.extrapolation > 0 ? 3.0 : 1.0;
      return {"kernel.grid = " + std::to_string(M) + ": marching lattice of " + format_number(lattice(M)) + " nodes",
              more * kMarchingBytes * lattice(M), more * kMarchingSeconds * lattice(M)};
    }
    case GoursatMethod::sparse:
      return {"kernel.grid = " + std::to_string(M) + ": sparse system of " + format_number(lattice(M) / 2) +
                  " unknowns",
              kSparseBytes * lattice(M), kSparseSeconds * lattice(M)};
    case GoursatMethod::high_order: {
      const double nodes = std::pow(n + 1.0, 2);
      return {"kernel.degree = " + std::to_string(n) + ": dense system of " + format_number(nodes) + " unknowns",
              8 * nodes * nodes, kDenseEigSeconds * nodes * nodes * nodes / 3};
    }
    case GoursatMethod::exact:
      return {"kernel.grid = " + std::to_string(M) + ": tabulated closed form", 24 * lattice(M), 1e-8 * lattice(M)};
  }
  return {};
}

WorkEstimate dense_eig(const std::string& what, double n, double per_flop = kDenseEigSeconds) {
  return {what + ": dense eigen-decomposition of order " + format_number(n), kDenseBytes * n * n,
          per_flop * n * n * n};
}

}  // namespace

std::vector<WorkEstimate> estimate_work(const Scenario& sc, const CommandSizes& c) {
  std::vector<WorkEstimate> w;
  const SegmentSpec& seg = sc.segment;
  const int states = 4 * (seg.N + 1);
  if (c.command == "kernel") w.push_back(kernel_estimate(seg.observer_options.kernel));
  if (c.command == "kernel-system")
    for (int G : c.grids)
      w.push_back({"--grids " + std::to_string(G) + ": global sparse system of " + format_number(lattice(G)) +
                       " unknowns",
                   kSystemBytes * lattice(G), kSystemSeconds * lattice(G)});
  if (c.command == "gains" || c.command == "run") {
    const double n = seg.observer_options.fredholm.nodes;
    w.push_back({"gains.nodes = " + format_number(n) + ": dense Fredholm operator of order " + format_number(n),
                 4 * 8 * n * n, kFredholmSeconds * n * n * n});
  }
  if (c.command == "spectrum") {
    if (c.system == "closed_loop")
      w.push_back(dense_eig("simulation.N = " + std::to_string(seg.N) + " (closed loop)", states));
    else
      w.push_back(dense_eig("spectrum.N = " + std::to_string(sc.spectrum_options.N) + " (error system)",
                            2.0 * (sc.spectrum_options.N + 1), kErrorEigSeconds));
    w.back().seconds *= 1.125;  // and once more at N/2 for the error estimate (spectrum.hpp)
  }
  if (c.command == "simulate" || c.command == "run") {
    if (sc.simulation.scheme == TimeScheme::modal)
      throw ConfigError("simulation.scheme = modal gives the tuning costs only (no time series): use auto or "
                        "exact for `" + c.command + "`");
    if (sc.simulation.scheme == TimeScheme::exact)
      w.push_back(dense_eig("simulation.N = " + std::to_string(seg.N) + " (simulation.scheme = exact)", states));
    const double steps = std::max(1.0, std::round(sc.simulation.t_end / sc.simulation.dt));
    const double rows = std::min(steps, std::ceil(sc.simulation.t_end / sc.simulation.output_interval)) + 1;
    w.push_back({"simulation.t_end / simulation.output_interval: " + format_number(rows) +
                     " recorded rows per segment",
                 rows * sc.segments * (8 * 8 + 8.0 * (seg.N + 1)), 0});
  }
  return w;
}

void check_work(const Scenario& sc, const CommandSizes& c) {
  double bytes = 0;
  for (const WorkEstimate& e : estimate_work(sc, c)) {
    bytes = std::max(bytes, e.bytes);
    if (e.bytes > sc.limits.memory_gb * 1e9)
      throw ConfigError(e.what + " needs about " + format_number(std::round(e.bytes / 1e8) / 10) +
                        " GB, above limits.memory_gb = " + format_number(sc.limits.memory_gb) +
                        " (raise it if the machine has the memory)");
    if (e.seconds > sc.limits.seconds)
      throw ConfigError(e.what + " takes about " + format_number(std::round(e.seconds)) +
                        " s on one core, above limits.seconds = " + format_number(sc.limits.seconds) +
                        " (raise it to run it anyway)");
  }
}

}  // namespace hyperarm::cli
