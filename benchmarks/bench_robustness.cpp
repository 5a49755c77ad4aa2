// One robust-radius evaluation (robustness.hpp) at the default sizes, the closed-loop spectrum it
// is made of, and the same radius without the affine reuse of the design (a ClosedLoop per plant):
// what a robust tuning run pays per evaluation.
#include <benchmark/benchmark.h>

#include "baseline.hpp"

#include <Eigen/Eigenvalues>

#include "hyperarm/robustness.hpp"

namespace {

using namespace hyperarm;

// The default segment (output feedback); range(0) = N, range(1) = law (0 output, 1 damper c_d = 2).
SegmentSpec design(int law) {
  SegmentSpec d;
  if (law == 1) d.controller.damping = 2.0;
  return d;
}

void BM_RobustRadius(benchmark::State& st) {
  const SegmentSpec d = design(static_cast<int>(st.range(1)));
  double radius = 0;
  long long evaluations = 0;
  for (auto _ : st) {
    RobustnessAnalysis A(d, {.N = static_cast<int>(st.range(0)), .threads = 1});  // design included
    const RobustRadius r = A.radius();
    radius = r.radius;
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(radius);
  }
  st.counters["spectra"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_RobustRadius)
    ->Args({12, 0})
    ->Args({24, 0})
    ->Args({48, 0})
    ->Args({24, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// One closed-loop spectrum on a perturbed plant: M for the plant (no new design) + dense eigenvalues.
void BM_PerturbedAbscissa(benchmark::State& st) {
  const RobustnessAnalysis A(design(0), {.N = static_cast<int>(st.range(0))});
  for (auto _ : st) benchmark::DoNotOptimize(A.abscissa({1.02, 0.98, 0.98, 1.02}));
}
// The same radius on the spectral loop (degree range(0)) for the shipped tip-rate design
// (examples/robust_tip_rate.toml), one thread: the cost of a resolved radius of a damped design.
void BM_RobustRadiusSpectral(benchmark::State& st) {
  SegmentSpec d;
  d.observer = {.cbar = -2.035663881257087,
                .theta = 0.22748951700817582,
                .C0 = -9.505233510511129,
                .C1 = 2.1158722660800002,
                .damping = 2.9383566991189003};
  d.controller = {
      .type = ControllerType::output_feedback, .cbar = -9.970622617655414, .damping = 0.3942129367459084};
  double radius = 0;
  for (auto _ : st) {
    RobustnessAnalysis A(d,
                         {.N = static_cast<int>(st.range(0)), .space = SpaceScheme::spectral, .threads = 1});
    radius = A.radius().radius;
    benchmark::DoNotOptimize(radius);
  }
  st.counters["radius"] = radius;
}
BENCHMARK(BM_RobustRadiusSpectral)->Arg(8)->Arg(12)->Arg(24)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_PerturbedAbscissa)->Arg(12)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond);

// Baseline: the same spectrum by building the closed loop (design included) for the plant.
void BM_PerturbedAbscissaRebuilt(benchmark::State& st) {
  SegmentSpec d = design(0);
  d.N = static_cast<int>(st.range(0));
  d.true_plant = scaled_plant(d.plant, {1.02, 0.98, 0.98, 1.02});
  for (auto _ : st) {
    const ClosedLoop loop(d);
    benchmark::DoNotOptimize(closed_loop_spectrum(loop).spectral_abscissa);
  }
}
BENCHMARK(BM_PerturbedAbscissaRebuilt)->Arg(12)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
