// The planar Cosserat rod (rod.hpp) on PyElastica's reinforcement-learning arm: l = 1 m,
// r = 5 cm, E = 10 MPa, rho = 1000 kg/m^3, 40 elements, whose explicit step is bounded by
// dl sqrt(rho / E) = 2.5e-4 s; here clamped, under gravity, driven by a tip couple, at ten times
// that step. Each figure is one step; real_time_factor is the simulated time per second of wall time, and
// tip_error the tip's distance after 1 s from a run at a hundredth of the step.
#include <benchmark/benchmark.h>

#include "baseline.hpp"

#include <cmath>
#include <numbers>

#include "hyperarm/rod.hpp"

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

}  // namespace

BENCHMARK_MAIN();
