// One evaluation of the closed-loop tuning objective at the default tuning sizes (N = 32,
// 10 s at dt = 0.02, abscissa on N = 12): observer design, controller kernel, simulation, spectrum;
// the costs stepped by Crank–Nicolson (arg 0), exact in time (arg 1) or modal (arg 2, what auto takes).
#include <benchmark/benchmark.h>

#include "baseline.hpp"
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hyperarm/tuning.hpp"

using namespace hyperarm;

static void BM_TuningObjective(benchmark::State& state) {
  TuningSpec ts;
  ts.base = default_scenario();
  ts.base.N = 32;
  ts.parameters = {{"observer.cbar", -8, -0.2, -1}, {"observer.theta", 0, 1, 0.5}};
  const TimeScheme schemes[] = {TimeScheme::crank_nicolson, TimeScheme::exact, TimeScheme::automatic};
  ts.simulation.scheme = schemes[state.range(0)];
  const Objective f = tuning_objective(ts);
  const std::vector<double> x{-1.0, 0.5};
  for (auto _ : state) benchmark::DoNotOptimize(f(x));
}
BENCHMARK(BM_TuningObjective)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The simulation alone, default design on N = 32 over 10 s: stepped (dt = 0.02) or exact.
static void BM_Simulation(benchmark::State& state) {
  SegmentSpec sp;
  sp.N = 32;
  const ClosedLoop loop(sp);
  const SimulationOptions o{.t_end = 10.0, .dt = 0.02,
                            .scheme = state.range(0) == 0 ? TimeScheme::crank_nicolson : TimeScheme::exact};
  for (auto _ : state) benchmark::DoNotOptimize(simulate(loop, o).ise);
}
BENCHMARK(BM_Simulation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The command line's default objective (examples/default.toml: tracking the tip angle 0.2 from
// 0.1 + 0.2 s^2, observer.cbar = -2, theta = 1/2; t_end = 10), one whole evaluation (designs,
// costs, constraints) by each way of getting it (see kDefaultObjective). Counters: J and its
// relative error against the modal costs with 128 / 256 modes (converged to ~1e-11:
// verification/'s objective_modal_extrapolated).
static TuningSpec default_objective() {
  TuningSpec ts;
  ts.base = default_scenario();
  ts.parameters = {{"observer.cbar", -6, -0.5, -2}, {"observer.theta", 0, 1, 0.5}};
  return ts;
}
struct ObjectiveWay {
  TimeScheme scheme;
  SpaceScheme space;
  int N;
  double dt;
  int modes;  // N_o of the modal costs (N_c = 2 N_o); 0 = simulated
  bool extrapolate;
};
static const ObjectiveWay kDefaultObjective[] = {
    {TimeScheme::crank_nicolson, SpaceScheme::finite_difference, 32, 0.02, 0, true},   // 0: tuning defaults, stepped
    {TimeScheme::crank_nicolson, SpaceScheme::finite_difference, 64, 0.01, 0, true},   // 1
    {TimeScheme::crank_nicolson, SpaceScheme::finite_difference, 128, 0.005, 0, true}, // 2
    {TimeScheme::exact, SpaceScheme::finite_difference, 32, 0.02, 0, true},            // 3: exact in time
    {TimeScheme::exact, SpaceScheme::spectral, 16, 0.02, 0, true},                     // 4
    {TimeScheme::exact, SpaceScheme::spectral, 32, 0.02, 0, true},                     // 5
    {TimeScheme::automatic, SpaceScheme::finite_difference, 32, 0.02, 32, false},      // 6: modal, plain sums
    {TimeScheme::automatic, SpaceScheme::finite_difference, 32, 0.02, 24, true},       // 7
    {TimeScheme::automatic, SpaceScheme::finite_difference, 32, 0.02, 32, true},       // 8: what auto takes
    {TimeScheme::automatic, SpaceScheme::finite_difference, 32, 0.02, 48, true},       // 9
};
static void BM_DefaultObjective(benchmark::State& state) {
  const ObjectiveWay& w = kDefaultObjective[state.range(0)];
  TuningSpec ts = default_objective();
  ts.simulation.scheme = w.scheme;
  ts.simulation.dt = w.dt;
  ts.base.space = w.space;
  ts.N = w.N;
  if (w.modes > 0) ts.modal = {.observer_modes = w.modes, .controller_modes = 2 * w.modes, .estimate_error = w.extrapolate};
  TuningSpec ref = default_objective();
  ref.modal = {.observer_modes = 128, .controller_modes = 256};
  const std::vector<double> x{-2.0, 0.5};
  const Objective f = tuning_objective(ts);
  for (auto _ : state) benchmark::DoNotOptimize(f(x));
  // The reference after the loop: its larger blocks, freed, would raise glibc's mmap threshold and
  // spare the loop the page faults that a process with the default threshold pays (BM_TuneCommand).
  const double J_ref = tuning_objective(ref)(x).objective;
  const double J = f(x).objective;
  state.counters["J"] = J;
  state.counters["rel_error"] = std::abs(J - J_ref) / J_ref;
}
BENCHMARK(BM_DefaultObjective)->DenseRange(0, 9)->Unit(benchmark::kMillisecond);

#ifdef HYPERARM_CLI
// The command's own evaluation path: `hyperarm tune` of the default scenario on observer.cbar
// (LN_COBYLA, a budget of 200 evaluations, the tolerances off), as a user runs it. The iteration is the whole
// command; the counter evaluation_ms is the median of its history's time_s column (what each
// evaluation took inside the command), against BM_DefaultObjective/8's in-process loop.
static void BM_TuneCommand(benchmark::State& state) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bench_tune_command_" + std::to_string(::getpid()));
  const std::string cmd =
      std::string("\"") + HYPERARM_CLI +
      "\" tune --quiet --set tuning.bounds.observer.cbar=-8,-0.5 --set tuning.algorithm=LN_COBYLA"
      " --set tuning.max_evaluations=200 --set tuning.ftol_rel=0 --set tuning.xtol_rel=0 --out " +
      dir.string() + " >/dev/null 2>&1";
  std::vector<double> medians;
  std::size_t evaluations = 0;
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("hyperarm tune failed");
      break;
    }
    state.PauseTiming();
    std::ifstream in(dir / "history.csv");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> head;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
    const auto column = std::find(head.begin(), head.end(), "time_s") - head.begin();
    std::vector<double> t;
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::string c;
      for (long k = 0; k <= column && std::getline(ls, c, ','); ++k) {
      }
      t.push_back(std::stod(c));
    }
    evaluations = t.size();
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    if (!t.empty()) medians.push_back(t[t.size() / 2]);
    state.ResumeTiming();
  }
  std::filesystem::remove_all(dir);
  if (medians.empty()) return;
  std::sort(medians.begin(), medians.end());
  state.counters["evaluation_ms"] = 1e3 * medians[medians.size() / 2];
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_TuneCommand)->Iterations(3)->Unit(benchmark::kMillisecond);
#endif

BENCHMARK_MAIN();
