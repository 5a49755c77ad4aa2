// Quick start (the README's): design the observer of an unstable segment, prove it by its
// spectrum, and simulate the closed loop with output feedback. Built and run as a test, and
// built against the installed package by the packaging test.
#include <cmath>
#include <cstdio>
#include <hyperarm/closed_loop.hpp>

int main() {
  // readme begin
  hyperarm::SegmentSpec spec;                                        // one segment of the arm
  spec.plant = {.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};  // c > 0: unstable open loop
  spec.observer = {.cbar = -2.0, .theta = 0.5, .C0 = 0.0, .C1 = 0.0};
  spec.controller = {.type = hyperarm::ControllerType::output_feedback, .cbar = -4.0};
  spec.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };  // the observer starts from 0

  hyperarm::ClosedLoop loop(spec);  // kernels, gains, kappa, the operator
  if (!loop.ok()) return std::fprintf(stderr, "design failed: %s\n", loop.message().c_str()), 1;

  auto proof = hyperarm::error_system_spectrum(
      loop.observer(), {.discretisation = hyperarm::Discretisation::collocation, .N = 32});
  auto sim = hyperarm::simulate(loop, {.t_end = 30.0, .dt = 0.01});
  // readme end

  std::printf("k00 = %.6g, k01 = %.6g, observer error abscissa %.6g (target %.6g)\n", loop.observer().k00,
              loop.observer().k01, proof.spectral_abscissa, spec.plant.b / 2);
  std::printf(
      "observer error decays at %.4f (predicted %.4f); final ||q|| = %.2e after %lld steps in %.1f ms\n",
      sim.observer_decay_rate, sim.predicted_decay_rate, sim.final_error, sim.steps, 1e3 * sim.wall_time_s);
  const bool ok = std::abs(proof.spectral_abscissa - spec.plant.b / 2) < 1e-9 &&
                  std::abs(sim.observer_decay_rate / sim.predicted_decay_rate - 1) < 0.05 &&
                  sim.final_error < 1e-2;
  return ok ? 0 : 1;
}
