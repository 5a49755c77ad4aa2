// The opening example of hyperarm/tuning.hpp, compiled and run by the tests.
#include "hyperarm/tuning.hpp"

int main() {
  // example begin
  hyperarm::TuningSpec spec;  // base segment, run, parameters, weights, constraints
  spec.parameters = {{"observer.cbar", -6, -0.5, -2}, {"observer.theta", 0, 1, 0.5}};
  auto r = hyperarm::tune(spec, {.algorithm = "LN_COBYLA", .max_evaluations = 20});
  bool better = r.best.objective <= r.start.objective;
  // example end
  return better ? 0 : 1;
}
