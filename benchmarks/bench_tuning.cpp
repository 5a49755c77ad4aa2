// One evaluation of the closed-loop tuning objective at the default tuning sizes (N = 32,
// 10 s at dt = 0.02, abscissa on N = 12): observer design, controller kernel, simulation, spectrum.
#include <benchmark/benchmark.h>

#include "hyperarm/tuning.hpp"

using namespace hyperarm;

static void BM_TuningObjective(benchmark::State& state) {
  TuningSpec ts;
  ts.base.N = 32;
  ts.base.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
  ts.base.reference.active = true;
  ts.base.reference.tip_angle = 0.2;
  ts.parameters = {{"observer.cbar", -8, -0.2, -1}, {"observer.theta", 0, 1, 0.5}};
  const Objective f = tuning_objective(ts);
  const std::vector<double> x{-1.0, 0.5};
  for (auto _ : state) benchmark::DoNotOptimize(f(x));
}
BENCHMARK(BM_TuningObjective)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
