// Benchmarks of the closed loop: 10 s of simulated time, plant + observer + output feedback,
// Crank–Nicolson with one KLU factorisation, against N; one step's cost; the stepped arm and the
// vector environment.
#include <benchmark/benchmark.h>

#include "baseline.hpp"

#include <cmath>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/coupled.hpp"
#include "hyperarm/environment.hpp"

using namespace hyperarm;

namespace {
SegmentSpec spec(int N) {
  SegmentSpec sp;
  sp.N = N;
  sp.initial_shape = [](double s) { return 0.2 * std::cos(1.3 * s) + 0.1; };
  return sp;
}
}  // namespace

// Whole run: 10 s at dt = 0.01 (1000 steps), including the factorisation; the loop is built once.
static void BM_Simulate10s(benchmark::State& state) {
  const ClosedLoop loop(spec(static_cast<int>(state.range(0))));
  const SimulationOptions o{.t_end = 10.0, .dt = 0.01};
  for (auto _ : state) benchmark::DoNotOptimize(simulate(loop, o));
  state.counters["steps_per_s"] = benchmark::Counter(1000, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Simulate10s)->RangeMultiplier(2)->Range(64, 1024)->Unit(benchmark::kMillisecond);

// Building the loop: observer design, controller kernel, matrices.
static void BM_BuildClosedLoop(benchmark::State& state) {
  const SegmentSpec sp = spec(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ClosedLoop(sp));
}
BENCHMARK(BM_BuildClosedLoop)->Arg(256)->Unit(benchmark::kMicrosecond);

// One Crank–Nicolson step of the linear closed loop.
static void BM_CrankNicolsonStep(benchmark::State& state) {
  const ClosedLoop loop(spec(static_cast<int>(state.range(0))));
  CrankNicolson cn(loop.matrix(), 0.01);
  Eigen::VectorXd x = loop.initial_state();
  const Eigen::VectorXd f = loop.forcing();
  const Forcing forcing = [&](double) -> const Eigen::VectorXd& { return f; };
  for (auto _ : state) {
    cn.step(0.0, x, forcing);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["nnz"] = double(loop.matrix().nonZeros());
}
BENCHMARK(BM_CrankNicolsonStep)->RangeMultiplier(4)->Range(64, 4096)->Unit(benchmark::kMicrosecond);

// One sample period of a stepped arm (environment.hpp) under the built-in law, T = dt = 0.01, in
// episodes of 500 periods (the reset counted): what ArmEnv does under Python's step.
static void BM_ArmSimulationStep(benchmark::State& state) {
  ArmSimulation arm({spec(static_cast<int>(state.range(0)))}, {.sample_period = 0.01});
  arm.reset(1);
  long long k = 0;
  for (auto _ : state) {
    if (++k % 500 == 0) arm.reset(1);
    arm.step(arm.builtin_torques());
  }
  state.counters["steps_per_s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ArmSimulationStep)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);

// One step of 256 environments at N = 32 on 1 or 2 threads (zero torque, sensors observed,
// episodes of 500 periods reset in place): arm-steps per second, wall time. On one pinned core (as
// scripts/benchmarks.sh runs these programs) the two-thread row measures the threads' overhead;
// benchmarks/env_throughput.py measures both cores.
static void BM_VectorArmEnvStep(benchmark::State& state) {
  const int B = 256;
  EnvOptions o;
  o.episode_steps = 500;
  VectorArmEnv env({spec(32)}, B, o, static_cast<int>(state.range(0)));
  const int m = env.env(0).observation_size();
  std::vector<double> actions(B, 0.0), obs(static_cast<std::size_t>(B * m)), rewards(B);
  std::unique_ptr<bool[]> terminated(new bool[B]), truncated(new bool[B]);
  env.reset(1, obs.data());
  for (auto _ : state)
    env.step(actions.data(), obs.data(), rewards.data(), terminated.get(), truncated.get());
  state.counters["arm_steps_per_s"] = benchmark::Counter(B, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_VectorArmEnvStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// The arm's default segments in series, each with its own design (spectrum --system arm): Arg
// segments on the spectral grid of degree 16, every design and the coupled loop's dense spectrum;
// the counter the coupled loop's abscissa.
static void BM_CoupledLoopSpectrum(benchmark::State& state) {
  SegmentSpec s = default_scenario();
  s.space = SpaceScheme::spectral;
  s.N = 16;
  s.viscosity = 0.0;
  const std::vector<SegmentSpec> arm(static_cast<std::size_t>(state.range(0)), s);
  CoupledLoopSpectrum r;
  for (auto _ : state) r = coupled_loop_spectrum(arm, ArmBase::free, ArmDesign::independent);
  state.counters["abscissa"] = r.abscissa;
}
BENCHMARK(BM_CoupledLoopSpectrum)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// The coupled design of the same arms (spectrum --system arm's second half): Arg segments, every
// segment's design (the first the seed's, the joints' in closed form), each run alone, and the
// loop's spectrum from its cascade's blocks; the counter the loop's abscissa.
static void BM_CoupledDesignSpectrum(benchmark::State& state) {
  SegmentSpec s = default_scenario();
  s.space = SpaceScheme::spectral;
  s.N = 16;
  s.viscosity = 0.0;
  const std::vector<SegmentSpec> arm(static_cast<std::size_t>(state.range(0)), s);
  CoupledLoopSpectrum r;
  for (auto _ : state) r = coupled_loop_spectrum(arm, ArmBase::free, ArmDesign::coupled);
  state.counters["abscissa"] = r.abscissa;
}
BENCHMARK(BM_CoupledDesignSpectrum)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
