// The exported controller's step (export.hpp): the generated C compiled by the system's compiler
// (cc -O2, as a controller's build would) and loaded, one step per iteration on the default
// scenario's design at 1 kHz; beside it the same recursion through Eigen and through
// ControllerState in this process; the period scan with one of its evaluations; and the check.
#include <benchmark/benchmark.h>

#include "baseline.hpp"
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "hyperarm/export.hpp"
#include "hyperarm/schedule.hpp"
#include "hyperarm/studies.hpp"

using namespace hyperarm;

namespace {

struct Compiled {
  void* handle = nullptr;
  void (*init)(void*) = nullptr;
  int (*step)(void*, const double*, double*) = nullptr;
};

// The controller generated, compiled and loaded.
Compiled compile(const DiscreteController& c, const std::string& tag) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hyperarm_bench_export_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const GeneratedCode code = generate_c(c, "benchmark");
  std::ofstream(dir / "hyperarm_controller.h") << code.header;
  std::ofstream(dir / "hyperarm_controller.c") << code.source;
  const std::string so = (dir / ("controller_" + tag + ".so")).string();
  const std::string cmd =
      "cc -std=c99 -O2 -shared -fPIC -o " + so + " " + (dir / "hyperarm_controller.c").string();
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot compile: " + cmd);
  Compiled out;
  out.handle = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!out.handle) throw std::runtime_error(dlerror());
  out.init = reinterpret_cast<void (*)(void*)>(dlsym(out.handle, "hyperarm_controller_init"));
  out.step =
      reinterpret_cast<int (*)(void*, const double*, double*)>(dlsym(out.handle, "hyperarm_controller_step"));
  return out;
}

// The default design exported at 1 kHz with export.degree = `degree`.
DiscreteController design(int degree) {
  const ClosedLoop loop(default_scenario());
  DiscreteController c = export_controller(loop, {.sample_period = 1e-3, .degree = degree});
  if (!c.ok()) throw std::runtime_error(c.message);
  return c;
}

// Arg: export.degree (12, the default: the observer's 26 states on its spectral grid and the last
// two readings, A banded; 0: every state of the loop's own grid, finite differences N = 128).
void BM_GeneratedStep(benchmark::State& state) {
  if (std::system("cc --version > /dev/null 2>&1") != 0) {
    state.SkipWithError("no C compiler (cc)");
    return;
  }
  const DiscreteController c = design(static_cast<int>(state.range(0)));
  const Compiled f = compile(c, std::to_string(state.range(0)));
  std::vector<double> mem(
      static_cast<std::size_t>(c.order() + 6));  // x[order], pending, last, rejected, started
  f.init(mem.data());
  double u[3] = {c.u_ref(0) + 1e-3, c.u_ref(1) - 1e-3, 0.0}, tau = 0.0;
  for (auto _ : state) {
    f.step(mem.data(), u, &tau);
    benchmark::DoNotOptimize(tau);
    u[0] = tau * 1e-9 + c.u_ref(0);  // the next reading depends on this torque, as in a loop
  }
  state.counters["order"] = c.order();
  state.counters["state_bytes"] = 8.0 * (std::max(c.order(), 1) + 1);
  state.counters["constant_bytes"] = 8.0 * static_cast<double>(c.constants());
  state.counters["banded"] = c.banded() ? 1 : 0;
  state.counters["steps_per_s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  dlclose(f.handle);
}
BENCHMARK(BM_GeneratedStep)->Arg(12)->Arg(0)->Unit(benchmark::kNanosecond);

// The baseline: the same recursion by Eigen's dense products in this process.
void BM_EigenStep(benchmark::State& state) {
  const DiscreteController c = design(static_cast<int>(state.range(0)));
  Eigen::VectorXd x = c.x0, in = Eigen::VectorXd::Zero(c.inputs() + 1), next(c.order());
  in(0) = 1e-3;
  for (auto _ : state) {
    const double tau = (c.C * x)(0) + (c.D * in.head(c.inputs()))(0) + c.tau_ref;
    in(c.inputs()) = tau - c.tau_ref;
    next.noalias() = c.A * x;
    next.noalias() += c.B * in;
    x.swap(next);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["order"] = c.order();
}
BENCHMARK(BM_EigenStep)->Arg(12)->Arg(0)->Unit(benchmark::kNanosecond);

// The same recursion through the library's ControllerState (the readings checked, the torque
// held on a bad one): its cost beside the bare Eigen products above.
void BM_ControllerState(benchmark::State& state) {
  const DiscreteController c = design(static_cast<int>(state.range(0)));
  ControllerState s(c);
  double u[3] = {c.u_ref(0) + 1e-3, c.u_ref(1) - 1e-3, 0.0};
  for (auto _ : state) {
    const double tau = s.step(u);
    benchmark::DoNotOptimize(tau);
    u[0] = tau * 1e-9 + c.u_ref(0);
  }
  state.counters["order"] = c.order();
}
BENCHMARK(BM_ControllerState)->Arg(12)->Unit(benchmark::kNanosecond);

// One evaluation of the period scan: the default design exported at T = 1 ms and its sampled
// loop's spectral radius on the 128-interval plant (the baseline of the scan below).
void BM_SampledRadiusAt(benchmark::State& state) {
  const ClosedLoop loop(default_scenario());
  for (auto _ : state) benchmark::DoNotOptimize(sampled_radius_at(loop, ExportOptions{}, 1e-3));
}
BENCHMARK(BM_SampledRadiusAt)->Unit(benchmark::kMillisecond);

// The first stable interval of sample periods of the default design (scan_sample_periods, what
// `hyperarm export` reports twice per segment), on the threads the process may use.
void BM_PeriodScan(benchmark::State& state) {
  const ClosedLoop loop(default_scenario());
  PeriodScan s;
  for (auto _ : state) s = scan_sample_periods(loop, ExportOptions{});
  state.counters["evaluations"] = s.evaluations;
  state.counters["largest_stable_period"] = s.largest_stable_period;
}
BENCHMARK(BM_PeriodScan)->Unit(benchmark::kSecond)->Iterations(1);

// The export's check (check_controller, what `hyperarm export --check` runs): the default design
// at 1 kHz for 30 s on the 256-interval plant beside the continuous design, without the compiled
// code (the exported matrices' recursion).
void BM_ControllerCheck(benchmark::State& state) {
  const ClosedLoop loop(default_scenario());
  const DiscreteController c = design(12);
  ControllerCheck k;
  for (auto _ : state) k = check_controller(loop, c, 30.0);
  state.counters["relative_tip_error"] = k.relative_tip_error;
}
BENCHMARK(BM_ControllerCheck)->Unit(benchmark::kSecond)->Iterations(3);

// A segment (c = 1) on the sine-Gordon plant, and a path from 0 to 1 rad by designs + 1 set points.
SegmentSpec soft_segment() {
  SegmentSpec s = default_scenario();
  s.plant.c = 1.0;
  s.space = SpaceScheme::spectral;
  s.N = 16;
  s.rod.model = PlantModel::sine_gordon;
  s.initial_shape = {};
  return s;
}
ScheduleSpec path_of(int designs) {
  ScheduleSpec p{.rate = 0.006, .lag = 0.05};
  p.tips.clear();
  for (int i = 0; i <= designs; ++i) p.tips.push_back(static_cast<double>(i) / designs);
  return p;
}

// The scheduled design exported (export_schedule, what `hyperarm export --schedule` builds): Arg
// + 1 designs, each a design about its equilibrium and its export at full order (export.degree 12).
void BM_ExportSchedule(benchmark::State& state) {
  const SegmentSpec s = soft_segment();
  const ScheduleSpec p = path_of(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(export_schedule(s, p, {.sample_period = 1e-3}).order());
}
BENCHMARK(BM_ExportSchedule)->Arg(4)->Arg(24)->Unit(benchmark::kMillisecond);

// The scheduled controller's generated step (cc -O2) with the path's parameter moving across the
// designs, one step per iteration (two designs' dense products: BM_GeneratedStep/12 is one banded design's).
void BM_GeneratedScheduledStep(benchmark::State& state) {
  if (std::system("cc --version > /dev/null 2>&1") != 0) {
    state.SkipWithError("no C compiler (cc)");
    return;
  }
  const ScheduledController c = export_schedule(soft_segment(), path_of(4), {.sample_period = 1e-3});
  if (!c.ok()) throw std::runtime_error(c.message);
  const auto dir =
      std::filesystem::temp_directory_path() / ("hyperarm_bench_sched_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const GeneratedCode code = generate_c(c, "benchmark");
  std::ofstream(dir / "hyperarm_scheduled.h") << code.header;
  std::ofstream(dir / "hyperarm_scheduled.c") << code.source;
  const std::string so = (dir / "scheduled.so").string();
  const std::string cmd =
      "cc -std=c99 -O2 -shared -fPIC -o " + so + " " + (dir / "hyperarm_scheduled.c").string();
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot compile: " + cmd);
  void* handle = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error(dlerror());
  const auto init = reinterpret_cast<void (*)(void*)>(dlsym(handle, "hyperarm_scheduled_init"));
  const auto step = reinterpret_cast<int (*)(void*, const double*, double, double*)>(
      dlsym(handle, "hyperarm_scheduled_step"));
  std::vector<double> mem(static_cast<std::size_t>(c.order() + 6));
  init(mem.data());
  double u[2] = {1e-3, -1e-3}, tau = 0.0, p = 0.0;
  for (auto _ : state) {
    step(mem.data(), u, p, &tau);
    benchmark::DoNotOptimize(tau);
    u[0] = tau * 1e-9;
    p = p < 1.0 ? p + 1e-6 : 0.0;
  }
  state.counters["order"] = c.order();
  state.counters["designs"] = static_cast<double>(c.designs.size());
  state.counters["constant_bytes"] = 8.0 * static_cast<double>(c.constants());
  dlclose(handle);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_GeneratedScheduledStep)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
