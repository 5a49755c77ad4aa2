// Benchmarks of the observer design: the whole pipeline (kernels + k00, k01 + both gains), a tapered
// segment's design, the Fredholm factorisation by dense LU against UMFPACK, and the spectral proof.
#include <benchmark/benchmark.h>

#include "baseline.hpp"

#include <cmath>

#include "hyperarm/fredholm.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/tapered.hpp"

using namespace hyperarm;

namespace {
const PlantCoefficients kPlant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
const ObserverTarget kTarget{.cbar = -2.0, .theta = 0.5, .C0 = 0.3, .C1 = -0.2};
double gain_error(const ObserverDesign& d, const ObserverDesign& ref) {
  double e = 0;
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    e = std::max({e, std::abs(d.k10(s) - ref.k10(s)), std::abs(d.k11(s) - ref.k11(s))});
  }
  return e;
}
const ObserverDesign& reference() {
  static const ObserverDesign ref = [] {
    ObserverDesignOptions o;
    o.fredholm.nodes = 64;
    return design_observer(kPlant, kTarget, o);
  }();
  return ref;
}
}  // namespace

// Whole design at the default accuracy (closed-form kernels, 16 Gauss–Legendre nodes).
static void BM_ObserverDesign(benchmark::State& state) {
  ObserverDesignOptions o;
  o.fredholm.nodes = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(design_observer(kPlant, kTarget, o));
  state.counters["gain_error"] = gain_error(design_observer(kPlant, kTarget, o), reference());
}
BENCHMARK(BM_ObserverDesign)->Arg(12)->Arg(16)->Arg(24)->Unit(benchmark::kMicrosecond);

// The design's own check of its gains in the integral equations (equation_residual): arg 0 the
// design without it (gains_tolerance = 0), 1 with it (the default), 16 nodes.
static void BM_ObserverDesignCheck(benchmark::State& state) {
  ObserverDesignOptions o;
  if (state.range(0) == 0) o.gains_tolerance = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(design_observer(kPlant, kTarget, o));
  state.counters["equation_residual"] = design_observer(kPlant, kTarget, o).equation_residual;
}
BENCHMARK(BM_ObserverDesignCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same with the kernels from the spectral Goursat solver (the path for variable c(s)).
static void BM_ObserverDesignSpectralKernels(benchmark::State& state) {
  ObserverDesignOptions o;
  o.closed_form_kernels = false;
  o.kernel.method = GoursatMethod::high_order;
  o.kernel.degree = static_cast<int>(state.range(0));
  (void)design_observer(kPlant, kTarget, o);
  for (auto _ : state) benchmark::DoNotOptimize(design_observer(kPlant, kTarget, o));
  state.counters["gain_error"] = gain_error(design_observer(kPlant, kTarget, o), reference());
}
BENCHMARK(BM_ObserverDesignSpectralKernels)->Arg(12)->Arg(16)->Unit(benchmark::kMicrosecond);

// A tapered segment's whole design (MATH.md §12): the travel-time map, the observer's kernels and
// gains in sigma with their residual check, the controller kernel with its Robin edge. Arg: the cone's
// tip/base radius ratio in per cent (100 = a uniform segment given as a cone, 50 = the tapered default).
static void BM_TaperedDesign(benchmark::State& state) {
  const Taper cone{.law = TaperLaw::cone, .radius_ratio = state.range(0) / 100.0};
  Taper taper = cone;
  if (state.range(0) == 100) taper.stiffness_fn = [](double) { return 1.0; };  // the tapered path, uniform
  const ControllerSpec controller{};
  (void)design_tapered(kPlant, taper, kTarget, {}, controller);
  for (auto _ : state) benchmark::DoNotOptimize(design_tapered(kPlant, taper, kTarget, {}, controller));
  const TaperedDesign d = design_tapered(kPlant, taper, kTarget, {}, controller);
  state.counters["equation_residual"] = d.observer.equation_residual;
  state.counters["map_degree"] = d.map.degree;
}
BENCHMARK(BM_TaperedDesign)->Arg(100)->Arg(50)->Unit(benchmark::kMicrosecond);

// Fredholm operator: assembly + factorisation + condition estimate + one solve, by backend.
static void BM_FredholmBackend(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto backend = state.range(1) == 0 ? LinearBackend::dense_lu : LinearBackend::umfpack;
  auto lower = [](double s, double z) { return 0.6 * std::exp(-0.4 * (s - z)); };
  auto upper = [](double s, double z) { return 0.35 * std::exp(0.5 * (s + z)); };
  double factor = 0;
  for (auto _ : state) {
    FredholmOperator op(lower, upper, 1.3, {.nodes = n, .piece_points = 8, .backend = backend});
    benchmark::DoNotOptimize(op.solve([](double s) { return std::exp(s); }));
    factor = op.summary().factor_time_s;
  }
  state.counters["factor_s"] = factor;
  state.SetLabel(backend == LinearBackend::dense_lu ? "dense_lu" : "umfpack");
}
BENCHMARK(BM_FredholmBackend)->ArgsProduct({{16, 64, 256, 1024}, {0, 1}})->Unit(benchmark::kMicrosecond);

// Spectral proof of the default design.
static void BM_ErrorSpectrum(benchmark::State& state) {
  const auto d = design_observer(kPlant, kTarget);
  const SpectrumOptions so{
      .discretisation = state.range(0) == 0 ? Discretisation::finite_difference : Discretisation::collocation,
      .N = static_cast<int>(state.range(1))};
  for (auto _ : state) benchmark::DoNotOptimize(error_system_spectrum(d, so));
  state.SetLabel(to_string(so.discretisation));
}
BENCHMARK(BM_ErrorSpectrum)->Args({0, 100})->Args({0, 400})->Args({1, 32})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
