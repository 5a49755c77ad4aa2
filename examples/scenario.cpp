// A scenario from a TOML file, as the command line reads it (hyperarm::config): the shipped
// default with one value overridden, its closed loop designed and its spectrum checked against the
// union of the two targets. Built and run as a test, and against the installed package.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <hyperarm/closed_loop.hpp>
#include <hyperarm/config/scenario.hpp>
#include <string>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "";  // empty: the defaults alone
  const auto scenario = hyperarm::config::load_scenario(path, {"simulation.N=48"});
  hyperarm::ClosedLoop loop(scenario.segment);
  if (!loop.ok()) return std::fprintf(stderr, "design failed: %s\n", loop.message().c_str()), 1;
  const auto eig = hyperarm::closed_loop_spectrum(loop);
  double target = -1e300;
  for (const auto& z : hyperarm::closed_loop_target(scenario.segment, 4)) target = std::max(target, z.real());
  std::printf("%s: N = %d, closed-loop abscissa %.6f (targets' %.6f)\n", path.empty() ? "defaults" : path.c_str(),
              scenario.segment.N, eig.spectral_abscissa, target);
  return std::abs(eig.spectral_abscissa - target) < 1e-3 ? 0 : 1;
}
