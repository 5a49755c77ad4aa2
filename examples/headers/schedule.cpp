// The opening example of hyperarm/schedule.hpp, compiled and run by the tests.
#include <cmath>

#include "hyperarm/schedule.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec spec = hyperarm::default_scenario();
  spec.plant.c = 1.0;  // a segment whose principal branch reaches 1 rad
  spec.space = hyperarm::SpaceScheme::spectral;
  spec.N = 16;
  spec.rod.model = hyperarm::PlantModel::sine_gordon;
  spec.initial_shape = {};  // straight, at rest
  hyperarm::ScheduleSpec path{.tips = {0.0, 0.25, 0.5}, .rate = 0.02};
  const hyperarm::ScheduledRun run = hyperarm::run_schedule(spec, path, {.t_end = 40.0, .dt = 0.01});
  // run.max_lag: the tip's largest distance behind the moving set point
  // example end
  // Faster than the rule (0.02 rad/s against about 0.0014): kept but unverified; the tip still ends
  // at the last set point.
  return run.status == hyperarm::Status::unverified && std::abs(run.final_tip_error) < 1e-3 ? 0 : 1;
}
