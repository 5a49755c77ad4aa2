// The planar Cosserat rod (rod.hpp) on PyElastica's reinforcement-learning arm: l = 1 m,
// r = 5 cm, E = 10 MPa, rho = 1000 kg/m^3, 40 elements, whose explicit step is bounded by
// dl sqrt(rho / E) = 2.5e-4 s; here clamped, under gravity, driven by a tip couple, at ten times
// that step. Each figure is one step; real_time_factor is the simulated time per second of wall time, and
// tip_error the tip's distance after 1 s from a run at a hundredth of the step.
// BM_RodLoop: the default design's loop on the rod (simulate with plant.model = rod: the rod, the
// observer and the law per step of 0.01 s, 40 elements, the grid's N = 64; rod:1), beside the same
// loop on the linear plant sampled alike (rod:0); each figure is a run of 10 s, 1000 steps.
// BM_RodValidity: the validity study of the default design (rod_validity's defaults: 21 runs of
// 30 s at dt = 0.002 s on 80 elements, and the linear run) on one thread.
#include <benchmark/benchmark.h>

#include "baseline.hpp"

#include <cmath>
#include <numbers>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/rod.hpp"
#include "hyperarm/rod_validity.hpp"

using namespace hyperarm;

namespace {

RodParameters arm() {
  const double r = 0.05, A = std::numbers::pi * r * r, I = 0.25 * std::numbers::pi * std::pow(r, 4);
  const double E = 1e7, G = E / 3.0, rho = 1000.0;  // Poisson's ratio 1/2
  RodParameters p;
  p.l = 1.0;
  p.elements = 40;
  p.rho_A = rho * A;
  p.I_rho = rho * I;
  p.EI = E * I;
  p.EA = E * A;
  p.GA = G * A;
  p.base = RodBase::clamped;
  p.gravity = 9.81;
  p.c_t = 0.5;
  p.b1 = 1e-3;
  return p;
}

double couple(double t) { return 2.0 * std::sin(2.0 * std::numbers::pi * t); }

// The tip after 1 s with the step dt (a stepper reused across the steps).
Eigen::Vector2d tip_after_one_second(const Rod& rod, double dt) {
  RodState x = rod.straight();
  RodStepper stepper(rod);
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int k = 0; k < steps; ++k)
    if (!stepper.step(x, dt, couple(x.t + 0.5 * dt)).ok()) return {NAN, NAN};
  return rod.node(x, rod.elements());
}

// Arg 0: Rod::step (a Jacobian built at every step); 1: RodStepper (the Jacobian kept while the
// corrections halve).
void BM_RodStep(benchmark::State& state) {
  const Rod rod(arm());
  const double dt = 2.5e-3;
  RodState x = rod.straight();
  RodStepper stepper(rod);
  int steps = 0;
  for (auto _ : state) {
    const RodStepResult r = state.range(0) ? stepper.step(x, dt, couple(x.t + 0.5 * dt))
                                           : rod.step(x, dt, couple(x.t + 0.5 * dt));
    if (!r.ok()) {
      state.SkipWithError(r.message.c_str());
      break;
    }
    ++steps;
  }
  state.counters["real_time_factor"] = benchmark::Counter(dt * steps, benchmark::Counter::kIsRate);
  if (state.range(0))
    state.counters["jacobians_per_step"] = static_cast<double>(stepper.jacobians()) / std::max(steps, 1);
  state.counters["tip_error"] =
      (tip_after_one_second(rod, dt) - tip_after_one_second(rod, dt / 100.0)).norm();
}
BENCHMARK(BM_RodStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The default design at a tenth of its set point (which it holds on the rod), on the rod (arg 1)
// or on the linear plant with the sensors sampled at the step (arg 0).
void BM_Loop(benchmark::State& state) {
  SegmentSpec spec = default_scenario();
  spec.reference.tip_angle *= 0.1;
  const auto shape = spec.initial_shape;
  spec.initial_shape = [shape](double s) { return 0.1 * shape(s); };
  spec.N = 64;
  spec.sensors.sample_period = 0.01;
  if (state.range(0)) spec.rod.model = PlantModel::rod;
  const ClosedLoop loop(spec);
  SimulationOptions o;
  o.t_end = 10.0;
  o.dt = 0.01;
  for (auto _ : state) {
    const SimulationResult r = simulate(loop, o);
    if (!r.ok()) {
      state.SkipWithError(r.message.c_str());
      break;
    }
  }
}
BENCHMARK(BM_Loop)->ArgName("rod")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RodValidity(benchmark::State& state) {
  RodValidityOptions o;
  o.threads = 1;
  for (auto _ : state) {
    const RodValidity v = rod_validity(default_scenario(), o);
    if (!v.ok()) state.SkipWithError(v.message.c_str());
    benchmark::DoNotOptimize(v.amplitude_kept);
  }
}
BENCHMARK(BM_RodValidity)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
