// The library where a user meets it: a program built against the installed package, the kernels
// of PDEControlGym's reaction-diffusion problem as a research code solves them, a tapered design
// as the first call of a fresh process, `hyperarm gains` of each shipped example and
// `hyperarm export --check` as a user runs them (start-up included).
#include <benchmark/benchmark.h>

#include "baseline.hpp"
#include "gym.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "hyperarm/hyperarm.hpp"

using namespace hyperarm;

namespace {
const char* const kExamples[] = {"default.toml",         "robust.toml",  "robust_tapered.toml",
                                 "robust_tip_rate.toml", "tapered.toml", "tune.toml"};
std::string self_path;
}  // namespace

// PDEControlGym's kernel on its 201 x 201 grid (M = 200) by the second-order march, lambda as
// Field2::of_y, no error estimate: arg 0. Arg 1: Richardson extrapolation over 2 levels (order 6).
static void BM_InstalledGymKernel(benchmark::State& state) {
  const GoursatProblem p = gym::problem();
  GoursatOptions o{.method = GoursatMethod::marching, .grid = 200, .estimate_error = false};
  o.extrapolation = state.range(0) == 0 ? 0 : 2;
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  state.counters["max_rel_error"] = gym::error(solve_goursat(p, o));
}
BENCHMARK(BM_InstalledGymKernel)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The first design of a fresh process: each iteration starts this program again to design the
// tapered cone of examples/tapered.toml once (radius ratio 0.5, cbar = -2, the default options);
// the iteration's time is the whole process, the counter first_design_ms the design alone, as the
// child timed it (median over the iterations).
static void BM_FirstTaperedDesignInAFreshProcess(benchmark::State& state) {
  std::vector<double> design_ms;
  for (auto _ : state) {
    int fd[2];
    if (pipe(fd) != 0) {
      state.SkipWithError("pipe failed");
      break;
    }
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(fd[1], STDOUT_FILENO);
      close(fd[0]);
      execl(self_path.c_str(), self_path.c_str(), "--first-tapered-design", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fd[1]);
    char buffer[64] = {};
    const ssize_t got = read(fd[0], buffer, sizeof buffer - 1);
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (got <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError("the design's process failed");
      break;
    }
    design_ms.push_back(std::atof(buffer));
  }
  if (design_ms.empty()) return;
  std::sort(design_ms.begin(), design_ms.end());
  state.counters["first_design_ms"] = design_ms[design_ms.size() / 2];
}
BENCHMARK(BM_FirstTaperedDesignInAFreshProcess)->Iterations(20)->Unit(benchmark::kMillisecond);

// `hyperarm gains <example>` of the installed command line, start-up included (arg: the example,
// in the order default, robust, robust_tapered, robust_tip_rate, tapered, tune).
static void BM_InstalledGainsCommand(benchmark::State& state) {
  const std::string cmd = std::string("\"") + HYPERARM_INSTALLED_CLI + "\" gains \"" + HYPERARM_EXAMPLES +
                          "/" + kExamples[state.range(0)] + "\" >/dev/null 2>&1";
  for (auto _ : state)
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("hyperarm gains failed");
      break;
    }
  state.SetLabel(kExamples[state.range(0)]);
}
BENCHMARK(BM_InstalledGainsCommand)->DenseRange(0, 5)->Iterations(10)->Unit(benchmark::kMillisecond);

// `hyperarm export --check --out DIR` of the installed command line on the default scenario:
// the export, its two period scans and margins, the generated C compiled (cc) and run for 30 s at
// 1 kHz beside the continuous design on the 256-interval plant; start-up included. Arg 0: on the
// one core the benchmarks are pinned to; 1: on every core of the machine, as a user's shell runs
// it (the scans' periods and the check's two loops run in parallel).
static void BM_InstalledExportCheck(benchmark::State& state) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("hyperarm_bench_export_" + std::to_string(getpid())))
          .string();
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const std::string every = "taskset -c 0-" + std::to_string(std::max(0L, cores - 1)) + " ";
  const bool unpinned = state.range(0) == 1 && std::system("command -v taskset >/dev/null 2>&1") == 0;
  const std::string cmd = (unpinned ? every : std::string()) + "\"" + HYPERARM_INSTALLED_CLI +
                          "\" export --check --out \"" + dir + "\" >/dev/null 2>&1";
  for (auto _ : state)
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("hyperarm export --check failed");
      break;
    }
  state.counters["cores"] = static_cast<double>(unpinned ? cores : 1);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_InstalledExportCheck)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kSecond);

int main(int argc, char** argv) {
  self_path = argv[0];
  if (argc > 1 && std::strcmp(argv[1], "--first-tapered-design") == 0) {
    const Taper cone{.law = TaperLaw::cone, .radius_ratio = 0.5};
    const auto t0 = std::chrono::steady_clock::now();
    const TaperedDesign d = design_tapered(PlantCoefficients{}, cone, {.cbar = -2.0});
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!d.ok()) return 1;
    std::printf("%.6f\n", ms);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
