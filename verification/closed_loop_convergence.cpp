// Time integration: the plant's manufactured solution (source term and matching boundary torque)
// under refinement in space (fine dt) and in time (fine N), Crank–Nicolson; and the observer-error
// decay of the closed loop against the target rate. Tables to OUTDIR and stdout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/convergence.hpp"
#include "hyperarm/manufactured.hpp"

using namespace hyperarm;

int main(int argc, char** argv) {
  const std::string outdir = argc > 1 ? argv[1] : "verification-results";
  std::filesystem::create_directories(outdir);
  const ManufacturedPlant m;
  auto err = [&](int N, double dt, TimeScheme scheme) {
    const double T = 1.0;
    auto run = simulate_plant(
        m.plant, N, T, dt, [&](double s) { return m.q(0, s); }, [&](double s) { return m.qt(0, s); },
        [&](double t) { return m.torque(t); }, [&](double t, double s) { return m.source(t, s); }, false, scheme);
    double e = 0;
    for (int j = 0; j <= N; ++j) e = std::max(e, std::abs(run.q[j] - m.q(T, j * m.plant.l / N)));
    return e;
  };
  int failures = 0;
  ConvergenceStudy space("plant, manufactured, Crank-Nicolson: space (dt = 1e-4, t = 1), max nodal error");
  for (int N : {8, 16, 32, 64, 128}) space.add(m.plant.l / N, N, err(N, 1e-4, TimeScheme::crank_nicolson));
  ConvergenceStudy time("plant, manufactured, Crank-Nicolson: time (N = 512, t = 1), h = dt");
  for (double dt : {0.08, 0.04, 0.02, 0.01}) time.add(dt, 0, err(512, dt, TimeScheme::crank_nicolson));
  for (const auto* s : {&space, &time}) {
    const std::string text = "# " + s->name() + "\n" + s->table();
    std::cout << text << "\n";
    const std::string file = s == &space ? "plant_space.txt" : "plant_time.txt";
    std::ofstream(std::filesystem::path(outdir) / file) << text;
  }
  if (std::abs(space.observed_orders().back() - 2.0) > 0.1) ++failures;
  if (std::abs(time.observed_orders().back() - 2.0) > 0.1) ++failures;

  // Observer-error decay vs the target rate |b|/2.
  std::string text = "# closed loop, output feedback, default scenario: fitted decay of log||q~|| over [T/4, T]\n"
                     "#    N       dt      T   fitted   predicted   rel.diff\n";
  for (int N : {32, 64, 128})
    for (double T : {20.0, 40.0}) {
      SegmentSpec sp;
      sp.N = N;
      sp.initial_shape = [](double s) { return 0.2 * std::cos(1.3 * s) + 0.1; };
      auto sim = simulate(ClosedLoop(sp), {.t_end = T, .dt = 0.01});
      char buf[120];
      std::snprintf(buf, sizeof buf, "%6d  %7.4f  %5.0f  %7.4f  %9.4f  %8.2e\n", N, 0.01, T, sim.observer_decay_rate,
                    sim.predicted_decay_rate, sim.observer_decay_rate / sim.predicted_decay_rate - 1);
      text += buf;
    }
  std::cout << text;
  std::ofstream(std::filesystem::path(outdir) / "observer_decay.txt") << text;
  if (failures) std::cerr << failures << " verification check(s) failed\n";
  return failures ? 1 : 0;
}
