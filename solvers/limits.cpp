#include "limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/rules.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

// Costs per node (or per flop) on the reference machine, fitted to the commands' whole work
// (three kernels, the error estimate, the comparison with the closed form) at sizes that take
// seconds. Estimates are for planning, not promises: they are meant to be right within a few times.
constexpr double kMarchingBytes = 48, kMarchingSeconds = 3.7e-7;
constexpr double kSparseBytes = 340, kSparseSeconds = 6.1e-6;
constexpr double kSystemBytes = 2900, kSystemSeconds = 3.5e-5;
constexpr double kFredholmSeconds = 5.6e-9;  // per n^3
constexpr double kDenseEigSeconds = 2.4e-9;  // per n^3 (closed loop: nonsymmetric, eigenvectors)
constexpr double kErrorEigSeconds = 2.5e-10; // per n^3 (error system, eigenvalues only)
constexpr double kDenseBytes = 64;           // per n^2 (matrix, Schur form, eigenvectors, complex)
constexpr double kStepSeconds = 2e-8;        // per state and Crank-Nicolson step (bench_closed_loop, N = 512)
constexpr double kMatVecSeconds = 1e-9;      // per multiply-add of a dense matrix-vector product
constexpr double kSeriesBytes = 8 * 7;       // per sample of an exported controller's run (its seven series)
constexpr double kScanEvaluations = 250;     // exports per period scan (the default design's takes about 200)
// Closed-loop spectra of one robust radius (the default design's at N = 24, docs/ROBUSTNESS.md,
// with room), of the margins of four parameters, and of one box's worst plant.
constexpr double kRadiusSpectra = 200, kMarginSpectra = 500, kBoxSpectra = 60;

double lattice(int M) { return std::pow(M + 1.0, 2); }

// An estimated time as the messages say it: whole seconds from 10 s, two significant digits below.
std::string about(double seconds) {
  if (seconds >= 10) return format_number(std::round(seconds));
  char b[32];
  std::snprintf(b, sizeof b, "%.2g", seconds);
  return b;
}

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

// One closed-loop spectrum of the robustness analyses (finite differences or the spectral loop:
// 4 (N + 1) states either way).
double spectrum_seconds(int N) { return kDenseEigSeconds * std::pow(4.0 * (N + 1), 3); }
double spectrum_bytes(int N) { return kDenseBytes * std::pow(4.0 * (N + 1), 2); }

// A simulation of `spec` under `o`: the exact scheme's decomposition, or the steps.
WorkEstimate simulation_estimate(const SegmentSpec& spec, const SimulationOptions& o,
                                 const std::string& what) {
  const double states = 4.0 * (spec.N + 1);
  const double steps = std::max(1.0, std::round(o.t_end / o.dt));
  const bool exact =
      o.scheme == TimeScheme::exact ||
      (o.scheme == TimeScheme::automatic && states <= exact_state_limit && nonlinearity(spec).empty());
  if (exact) return dense_eig(what, states);
  return {what + ": " + format_number(steps) + " steps of " + format_number(states) + " states", 200 * states,
          kStepSeconds * steps * states};
}

// One evaluation of the tuning objective (tuning.*): its simulations and spectra, or the radius.
WorkEstimate evaluation_estimate(const Scenario& sc) {
  const TuningSpec& t = sc.tuning;
  WorkEstimate w{"one tuning evaluation", 0, 0};
  if (t.objective == TuningObjective::radius) {
    w.seconds = kRadiusSpectra * spectrum_seconds(t.robustness.N);
    w.bytes = spectrum_bytes(t.robustness.N);
    return w;
  }
  if (t.objective == TuningObjective::box_abscissa) {
    w.seconds = kBoxSpectra * spectrum_seconds(t.robustness.N);
    w.bytes = spectrum_bytes(t.robustness.N);
    return w;
  }
  SegmentSpec design = t.base;
  design.N = t.N;
  const bool modal =
      (t.simulation.scheme == TimeScheme::automatic || t.simulation.scheme == TimeScheme::modal) &&
      t.robust == RobustMode::nominal && modal_inapplicability(design).empty();
  double plants = 1;
  if (t.robust != RobustMode::nominal)
    plants += std::max<double>(t.perturbations.size(), sc.tuning_input.samples.value_or(0));
  if (modal) {
    w.seconds = 2e-3;  // a modal evaluation (BM_DefaultObjective), with room
    w.bytes = 1e6;
  } else {
    const WorkEstimate s = simulation_estimate(design, t.simulation, "");
    w.seconds = plants * s.seconds + dense_eig("", 4.0 * (t.spectrum_N + 1)).seconds;
    w.bytes = s.bytes;
  }
  return w;
}

}  // namespace

WorkEstimate sweep_point_estimate(const Scenario& sc, bool radius) {
  const SegmentSpec& seg = sc.segment;
  const double states = 4.0 * (seg.N + 1);
  WorkEstimate w = dense_eig("", states);  // the closed-loop abscissa
  w.seconds += kErrorEigSeconds * std::pow(2.0 * (sc.spectrum_options.N + 1), 3);
  w.seconds += evaluation_estimate(sc).seconds;
  w.seconds += simulation_estimate(seg, sc.simulation, "").seconds;
  if (radius) {
    w.seconds += kRadiusSpectra * spectrum_seconds(sc.robustness.N);
    w.bytes = std::max(w.bytes, spectrum_bytes(sc.robustness.N));
  }
  return w;
}

void check_campaign(const Scenario& sc, const std::string& what, double points, const WorkEstimate& per_point,
                    int workers) {
  const double total = points * per_point.seconds / std::max(1, workers);
  if (per_point.bytes > sc.limits.memory_gb * 1e9)
    throw ConfigError(what + ": one point needs about " +
                      format_number(std::round(per_point.bytes / 1e8) / 10) +
                      " GB, above limits.memory_gb = " + format_number(sc.limits.memory_gb));
  if (total > sc.limits.seconds)
    throw ConfigError(what + ": " + format_number(points) + " points of about " + about(per_point.seconds) +
                      " s each on " + std::to_string(std::max(1, workers)) + " worker(s) take about " +
                      about(total) + " s, above limits.seconds = " + format_number(sc.limits.seconds) +
                      " (fewer points, more workers, or raise the limit)");
}

WorkEstimate kernel_work(const Scenario& sc) { return kernel_estimate(sc.segment.observer_options.kernel); }

std::vector<WorkEstimate> kernel_system_work(const std::vector<int>& grids) {
  std::vector<WorkEstimate> w;
  for (int G : grids)
    w.push_back({"--grids " + std::to_string(G) + ": global sparse system of " + format_number(lattice(G)) +
                     " unknowns",
                 kSystemBytes * lattice(G), kSystemSeconds * lattice(G)});
  return w;
}

WorkEstimate gains_work(const Scenario& sc) {
  const double n = sc.segment.observer_options.fredholm.nodes;
  return {"gains.nodes = " + format_number(n) + ": dense Fredholm operator of order " + format_number(n),
          4 * 8 * n * n, kFredholmSeconds * n * n * n};
}

WorkEstimate spectrum_work(const Scenario& sc, const std::string& system) {
  if (system == "arm") {  // the coupled plant and every segment's observer, one dense eigenproblem (the
                          // independent designs; the coupled design's cascade has small blocks)
    const double N = sc.arm[0].N, size = 2.0 * (sc.run.segments * N + 1) + 2.0 * sc.run.segments * (N + 1);
    return dense_eig("simulation.segments = " + std::to_string(sc.run.segments) +
                         ", simulation.N = " + std::to_string(sc.arm[0].N) + " (the coupled loop)",
                     size);
  }
  WorkEstimate e =
      system == "closed_loop"
          ? dense_eig("simulation.N = " + std::to_string(sc.segment.N) + " (closed loop)", 4 * (sc.segment.N + 1))
          : dense_eig("spectrum.N = " + std::to_string(sc.spectrum_options.N) + " (error system)",
                      2.0 * (sc.spectrum_options.N + 1), kErrorEigSeconds);
  e.seconds *= 1.125;  // and once more at N/2 for the error estimate (spectrum.hpp)
  return e;
}

std::vector<WorkEstimate> simulation_work(const Scenario& sc, const std::string& command, int laws) {
  const SegmentSpec& seg = sc.segment;
  if (sc.simulation.scheme == TimeScheme::modal)
    throw ConfigError("simulation.scheme = modal gives the tuning costs only (no time series): use auto or "
                      "exact for `" + command + "`");
  // The time stepping (or the exact scheme's decomposition) of every segment, for each law.
  WorkEstimate s = simulation_estimate(
      seg, sc.simulation, "simulation.N = " + std::to_string(seg.N) + ", simulation.t_end / simulation.dt");
  s.seconds *= sc.run.segments * laws;
  const double steps = std::max(1.0, std::round(sc.simulation.t_end / sc.simulation.dt));
  const double rows = std::min(steps, std::ceil(sc.simulation.t_end / sc.simulation.output_interval)) + 1;
  return {s,
          {"simulation.t_end / simulation.output_interval: " + format_number(rows) + " recorded rows per segment",
           rows * sc.run.segments * (8 * 8 + 8.0 * (seg.N + 1)), 0}};
}

// `export`: the margins' searches, about 25 exports at other periods, each a matrix exponential
// and the modes of the observer (order 2 (N + 1)) and a spectrum of the sampled loop.
// One export and its sampled loop's spectrum (the period scans' and the margins' evaluations):
// the observer's exponentials and modes, the plant's exponential and the loop's eigenvalues.
double export_evaluation_seconds(int plant_N, int observer_states, int order) {
  const double np = 2.0 * (plant_N + 1), no = observer_states;
  return kDenseEigSeconds * (3.0 * std::pow(no + 4.0, 3) + std::pow(no, 3) + std::pow(np + 1.0, 3) +
                             std::pow(np + order + 1.0, 3));
}

std::vector<WorkEstimate> export_work(const Scenario& sc, bool check, double run_t_end) {
  const ExportOptions& o = sc.export_options;
  std::vector<WorkEstimate> w;
  for (int i = 0; i < sc.run.segments; ++i) {
    const SegmentSpec& s = sc.arm[i];
    // An order above the observer's states is refused by the export itself, naming them.
    const int D = o.degree == 0 ? s.N : o.degree, no = 2 * (D + 1), order = o.order == 0 ? no + 3 : std::min(o.order, no + 3);
    const std::string seg = sc.run.segments > 1 ? "segment[" + std::to_string(i + 1) + "]: " : "";
    // The design at the export's degree, the two period scans and the margins' robust radii.
    const double evaluations = 2.0 * kScanEvaluations + 3.0 * kRadiusSpectra;
    const double evaluation_seconds = 2.0 * kScanEvaluations * export_evaluation_seconds(s.N, no, order) +
                                      3.0 * kRadiusSpectra * export_evaluation_seconds(sc.robustness.N, no, order);
    WorkEstimate e{seg + "export.degree = " + std::to_string(D) + ", simulation.N = " + std::to_string(s.N) +
                       ": the observer's design, about " + format_number(evaluations) +
                       " exports and sampled spectra (order " + format_number(2.0 * (s.N + 1) + order) + " and below)",
                   kDenseBytes * std::pow(2.0 * (s.N + 1) + order + no, 2),
                   kFredholmSeconds * std::pow(D + 1.0, 3) + kDenseEigSeconds * std::pow(4.0 * (D + 1), 3) +
                       evaluation_seconds};
    w.push_back(e);
    const double t_end = check ? sc.simulation.t_end : run_t_end;
    if (t_end > 0.0) {  // the controller in closed loop, sample by sample, beside the continuous design
      const int fine = check ? std::max(256, s.space == SpaceScheme::finite_difference ? 2 * s.N : 256) : s.N;
      const double np = 2.0 * (fine + 1), samples = std::floor(t_end / o.sample_period) + 1;
      const double per_sample = kMatVecSeconds * (np * np + (np + no) * (np + no) + double(order) * order);
      w.push_back({seg + (check ? "export --check, simulation.t_end = " : "the exported controller's run over ") +
                       format_number(t_end) + " s at export.sample_period = " + format_number(o.sample_period) +
                       ": " + format_number(samples) + " samples of a plant of " + format_number(np) + " states",
                   kSeriesBytes * samples + kDenseBytes * std::pow(np + no + 1.0, 2),
                   samples * per_sample + kDenseEigSeconds * std::pow(np + no + 1.0, 3)});
    }
  }
  return w;
}

WorkEstimate tune_work(const Scenario& sc, int workers) {
  workers = std::max(1, workers);
  const WorkEstimate e = evaluation_estimate(sc);
  const double runs = std::max(1, sc.tuning_input.starts), evaluations = sc.optimizer.max_evaluations + 2.0;
  // One run is serial (its robust plants aside); the starts of a multistart share the workers.
  const double share = runs > 1 ? std::min<double>(workers, runs) : 1.0;
  return {"tuning.max_evaluations = " + std::to_string(sc.optimizer.max_evaluations) +
              (runs > 1 ? " x tuning.starts = " + std::to_string(sc.tuning_input.starts) : "") + ": " +
              format_number(runs * evaluations) + " evaluations of about " + about(e.seconds) + " s on " +
              format_number(share) + " worker(s)",
          e.bytes,
          // a time limit bounds each run (tuning.max_time_s, checked between evaluations)
          std::min(runs * evaluations * e.seconds,
                   sc.optimizer.max_time_s > 0 ? runs * (sc.optimizer.max_time_s + e.seconds) : INFINITY) /
              share,
          true};
}

WorkEstimate robustness_work(const Scenario& sc, int workers) {
  if (sc.run.segments > 1 || !first_segment_key(sc).empty()) {  // coupled_loop_radius: two designs' corners
    const double N = sc.arm[0].N, m = sc.run.segments, size = 2.0 * (m * N + 1) + 2.0 * m * (N + 1);
    WorkEstimate e =
        dense_eig("simulation.segments = " + std::to_string(sc.run.segments) +
                      ", simulation.N = " + std::to_string(sc.arm[0].N) + ": about 320 coupled loops",
                  size);
    e.seconds *= 320;
    return e;
  }
  workers = std::max(1, workers);
  const RobustnessOptions& o = sc.robustness;
  const double P = sc.robustness_input.map.points, at_N = 3 * kRadiusSpectra + kMarginSpectra + P * P;
  const double seconds =
      at_N * spectrum_seconds(o.N) + (sc.robustness_input.refine ? kRadiusSpectra * spectrum_seconds(2 * o.N) : 0);
  return {"robustness.N = " + std::to_string(o.N) + ", robustness.map_points = " + std::to_string(sc.robustness_input.map.points) +
              ": about " + format_number(std::round(at_N + (sc.robustness_input.refine ? kRadiusSpectra : 0))) +
              " closed-loop spectra of order " + format_number(4.0 * (o.N + 1)) +
              (sc.robustness_input.refine ? " (and on 2N)" : "") + " on " + std::to_string(workers) + " worker(s)",
          spectrum_bytes(sc.robustness_input.refine ? 2 * o.N : o.N), seconds / workers, true};
}

void check_work(const Scenario& sc, const std::vector<WorkEstimate>& work) {
  for (const WorkEstimate& e : work) {
    if (e.bytes > sc.limits.memory_gb * 1e9)
      throw ConfigError(e.what + " needs about " + format_number(std::round(e.bytes / 1e8) / 10) +
                        " GB, above limits.memory_gb = " + format_number(sc.limits.memory_gb) +
                        " (raise it if the machine has the memory)");
    if (e.seconds > sc.limits.seconds)
      throw ConfigError(e.what + " takes about " + about(e.seconds) + (e.campaign ? " s" : " s on one core") +
                        ", above limits.seconds = " + format_number(sc.limits.seconds) +
                        " (raise it to run it anyway)");
  }
}

}  // namespace hyperarm::cli
