// Benchmarks of the Goursat kernel solvers (Google Benchmark).
//
//   bench_kernels --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Counters: nodes_per_s (grid nodes per second), points_per_s (closed-form evaluations per
// second), max_error (vs the closed form, measured once outside the timed loop).
#include <benchmark/benchmark.h>

#include "baseline.hpp"
#include "gym.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/equilibrium.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/manufactured.hpp"

using namespace hyperarm;

namespace {
GoursatProblem bessel(double lam, EdgeCondition edge, double alpha, double beta) {
  GoursatProblem p;
  p.L = 1.0;
  p.edge = edge;
  p.lambda = Field2::constant(lam);
  p.h = Field1::affine(alpha, beta);
  return p;
}
double exact_error(const GoursatSolution& s, const GoursatProblem& p) {
  return max_error(
      s, [&p](double x, double y) { return closed_form(p, x, y); }, p.L);
}
// The observer kernel k1 of the default scenario (a = 1, c = 3, cbar = -2, theta = 1/2).
GoursatProblem observer_k1() {
  return observer_k1_problem({.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0},
                             {.cbar = -2.0, .theta = 0.5});
}
}  // namespace

// Marching, constant lambda (observer kernel k1), against N.
static void BM_Marching(benchmark::State& state) {
  const int M = static_cast<int>(state.range(0));
  const auto p = observer_k1();
  const GoursatOptions o{.method = GoursatMethod::marching, .grid = M, .estimate_error = false};
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  const auto s = solve_goursat(p, o);
  state.counters["nodes_per_s"] =
      benchmark::Counter(double(s.summary().nodes), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["max_error"] = exact_error(s, p);
}
BENCHMARK(BM_Marching)->RangeMultiplier(2)->Range(32, 1024)->Unit(benchmark::kMicrosecond);

// Marching, variable lambda and forcing (manufactured solution), against N.
static void BM_MarchingVariable(benchmark::State& state) {
  const int M = static_cast<int>(state.range(0));
  const auto m = manufactured_goursat(EdgeCondition::neumann);
  const GoursatOptions o{.method = GoursatMethod::marching, .grid = M, .estimate_error = false};
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(m.problem, o));
  const auto s = solve_goursat(m.problem, o);
  state.counters["nodes_per_s"] =
      benchmark::Counter(double(s.summary().nodes), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["max_error"] = max_error(s, m.exact, m.problem.L);
}
BENCHMARK(BM_MarchingVariable)->RangeMultiplier(2)->Range(32, 512)->Unit(benchmark::kMicrosecond);

// The textbook Dirichlet kernel (lambda = 10, L = 1, K(x,0) = 0, K(x,x) = -5x) on a 201 x 201 lattice.
static void BM_TextbookDirichlet201(benchmark::State& state) {
  const auto p = bessel(10.0, EdgeCondition::dirichlet, 0.0, -5.0);
  const GoursatOptions o{.method = GoursatMethod::marching, .grid = 200, .estimate_error = false};
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  const auto s = solve_goursat(p, o);
  state.counters["nodes"] = double(s.summary().nodes);
  state.counters["max_error"] = exact_error(s, p);
  // relative to max |K| on T
  double kmax = 0;
  for (auto& g : s.grid()) kmax = std::max(kmax, std::abs(closed_form(p, g.x, g.y).K));
  state.counters["rel_error"] = exact_error(s, p) / kmax;
}
BENCHMARK(BM_TextbookDirichlet201)->Unit(benchmark::kMicrosecond);

// The same textbook kernel by the high-order method (degree n, warm plan).
static void BM_TextbookDirichletHighOrder(benchmark::State& state) {
  const auto p = bessel(10.0, EdgeCondition::dirichlet, 0.0, -5.0);
  const GoursatOptions o{.method = GoursatMethod::high_order, .degree = static_cast<int>(state.range(0))};
  (void)solve_goursat(p, o);
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  const auto s = solve_goursat(p, o);
  state.counters["max_error"] = exact_error(s, p);
}
BENCHMARK(BM_TextbookDirichletHighOrder)->Arg(12)->Arg(16)->Unit(benchmark::kMicrosecond);

// Exact method: closed-form evaluations per second (K only, and K with K_x, K_y).
static void BM_ExactEvaluate(benchmark::State& state) {
  const auto p = observer_k1();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> pts(4096);
  for (auto& [x, y] : pts) {
    x = u(rng);
    y = x * u(rng);
  }
  const bool derivs = state.range(0) != 0;
  for (auto _ : state) {
    double acc = 0.0;
    for (auto [x, y] : pts) {
      if (derivs) {
        const auto v = closed_form(p, x, y);
        acc += v.K + v.Kx + v.Ky;
      } else {
        acc += closed_form_value(p, x, y);
      }
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["points_per_s"] =
      benchmark::Counter(double(pts.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ExactEvaluate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// High order (spectral) against the degree n, observer kernel k1; the plan is cached (warm).
static void BM_HighOrder(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto p = observer_k1();
  const GoursatOptions o{.method = GoursatMethod::high_order, .degree = n};
  (void)solve_goursat(p, o);  // builds the cached plan
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  const auto s = solve_goursat(p, o);
  state.counters["nodes"] = double(s.summary().nodes);
  state.counters["max_error"] = exact_error(s, p);
}
BENCHMARK(BM_HighOrder)->DenseRange(8, 24, 4)->Unit(benchmark::kMicrosecond);

// Both observer kernels k0, k1 and the constants k00, k01 with the high-order method at degree n.
static void BM_ObserverKernelsHighOrder(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  const ObserverTarget t{.cbar = -2.0, .theta = 0.5, .C0 = 0.3, .C1 = -0.2};
  const GoursatOptions o{.method = GoursatMethod::high_order, .degree = n};
  (void)solve_observer_kernels(plant, t, o);
  for (auto _ : state) benchmark::DoNotOptimize(solve_observer_kernels(plant, t, o));
  const auto k = solve_observer_kernels(plant, t, o);
  double e = 0.0;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const double s = i / 40.0, z = j / 40.0;
      if (s <= z) e = std::max(e, std::abs(k.k1(s, z) - k.k1.exact(s, z).k));
      if (z <= s) e = std::max(e, std::abs(k.k0(s, z) - k.k0.exact(s, z).k));
    }
  state.counters["max_error"] = e;
}
BENCHMARK(BM_ObserverKernelsHighOrder)->Arg(10)->Arg(12)->Arg(16)->Unit(benchmark::kMicrosecond);

// Global sparse system (UMFPACK) against N.
static void BM_Sparse(benchmark::State& state) {
  const int M = static_cast<int>(state.range(0));
  const auto p = observer_k1();
  const GoursatOptions o{.method = GoursatMethod::sparse, .grid = M, .estimate_error = false};
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  const auto s = solve_goursat(p, o);
  state.counters["nodes_per_s"] =
      benchmark::Counter(double(s.summary().nodes), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["max_error"] = exact_error(s, p);
}
BENCHMARK(BM_Sparse)->RangeMultiplier(2)->Range(32, 256)->Unit(benchmark::kMicrosecond);

// Erratum E2: the printed (over-determined) kernel system in least squares by SPQR.
static void BM_PaperSystemLeastSquares(benchmark::State& state) {
  const int M = static_cast<int>(state.range(0));
  const PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  const ObserverTarget t{.cbar = -2.0, .theta = 0.5};
  for (auto _ : state) benchmark::DoNotOptimize(paper_k1_system_residual(plant, t, M));
  state.counters["residual"] = paper_k1_system_residual(plant, t, M).residual;
}
BENCHMARK(BM_PaperSystemLeastSquares)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

// PDEControlGym's reaction-diffusion kernel on its 201 x 201 grid (gym.hpp), M = 200: first arg
// lambda as a function of (x, y) (0), Field2::of_y (1), of_y from 201 samples of beta (2); second
// arg the error estimate off or on. max_rel_error against a degree-40 high-order solution.
static void BM_GymMarching201(benchmark::State& state) {
  const auto p = gym::problem(static_cast<int>(state.range(0)));
  const GoursatOptions o{.method = GoursatMethod::marching, .grid = 200, .estimate_error = state.range(1) != 0};
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  state.counters["max_rel_error"] = gym::error(solve_goursat(p, o));
}
BENCHMARK(BM_GymMarching201)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The marching with Richardson extrapolation (order 2 + 2 x levels): args grid M, levels.
static void BM_GymExtrapolated(benchmark::State& state) {
  const auto p = gym::problem(1);
  GoursatOptions o{.method = GoursatMethod::marching, .grid = static_cast<int>(state.range(0))};
  o.extrapolation = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  const GoursatSolution s = solve_goursat(p, o);
  state.counters["max_rel_error"] = gym::error(s);
  state.counters["error_estimate"] = s.summary().error_estimate;
}
BENCHMARK(BM_GymExtrapolated)->Args({200, 1})->Args({200, 2})->Args({400, 1})->Args({400, 2})->Unit(benchmark::kMicrosecond);

// Evaluating a lattice solution between its nodes (values and derivatives) at 1000 points of T:
// arg = extrapolation levels (window 4, 6, 8).
static void BM_LatticeEvaluate(benchmark::State& state) {
  const auto p = gym::problem(1);
  GoursatOptions o{.method = GoursatMethod::marching, .grid = 200};
  o.extrapolation = static_cast<int>(state.range(0));
  const GoursatSolution s = solve_goursat(p, o);
  std::vector<double> x(1000), y(1000);
  for (int i = 0; i < 1000; ++i) {
    x[i] = 0.001 * (i + 0.5);
    y[i] = x[i] * std::fmod(0.618034 * i, 1.0);
  }
  for (auto _ : state)
    for (int i = 0; i < 1000; ++i) benchmark::DoNotOptimize(s.evaluate(x[i], y[i]));
  state.SetItemsProcessed(1000 * state.iterations());
}
BENCHMARK(BM_LatticeEvaluate)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

static void BM_GymHighOrder(benchmark::State& state) {
  const auto p = gym::problem(1);
  const GoursatOptions o{.method = GoursatMethod::high_order, .degree = static_cast<int>(state.range(0))};
  for (auto _ : state) benchmark::DoNotOptimize(solve_goursat(p, o));
  state.counters["max_rel_error"] = gym::error(solve_goursat(p, o));
}
BENCHMARK(BM_GymHighOrder)->DenseRange(16, 32, 4)->Unit(benchmark::kMicrosecond);

// The nonlinear equilibrium of the default segment's set point (a q'' + c sin q = 0, MATH.md §14)
// at 0.05 rad on the principal branch: the steps chosen, the scan of 256 base angles, every branch
// refined, the folds and the shape; error is the tip's Richardson estimate.
static void BM_NonlinearEquilibrium(benchmark::State& state) {
  const PlantCoefficients p{};
  for (auto _ : state) benchmark::DoNotOptimize(nonlinear_equilibrium(p, 0.05));
  const NonlinearEquilibrium e = nonlinear_equilibrium(p, 0.05);
  if (!e.ok()) state.SkipWithError(e.message.c_str());
  state.counters["branches"] = static_cast<double>(e.branches.size());
  state.counters["error"] = e.error;
}
BENCHMARK(BM_NonlinearEquilibrium)->Unit(benchmark::kMillisecond);

// A design at a new set point (MATH.md §15): the default segment's loop with controller.linearise =
// equilibrium at 0.05 rad on the sine-Gordon plant (128 intervals), from the spec: the equilibrium,
// the observer and controller kernels with the reaction c cos q_r(s), the gains, the law and the
// loop's matrices; baseline the same loop designed on the model (linearise = none).
static void BM_LinearisedDesign(benchmark::State& state) {
  SegmentSpec s = default_scenario();
  s.rod.model = PlantModel::sine_gordon;
  s.reference.tip_angle = 0.05;
  s.controller.linearise = state.range(0) ? Linearisation::equilibrium : Linearisation::none;
  for (auto _ : state) benchmark::DoNotOptimize(ClosedLoop(s));
  const ClosedLoop loop(s);
  if (!loop.ok()) state.SkipWithError(loop.message().c_str());
}
BENCHMARK(BM_LinearisedDesign)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
