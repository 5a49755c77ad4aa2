// The opening example of hyperarm/set_point.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>

#include "hyperarm/set_point.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec spec = hyperarm::default_scenario();
  spec.space = hyperarm::SpaceScheme::spectral;
  spec.N = 24;
  spec.rod.model = hyperarm::PlantModel::sine_gordon;  // the plant: q_tt = a q_ss + b q_t + c sin q
  spec.reference.tip_angle = 0.05;
  spec.controller.linearise = hyperarm::Linearisation::equilibrium;
  const hyperarm::ClosedLoop loop(spec);
  if (!loop.ok()) throw std::runtime_error(loop.message());
  const hyperarm::LoopEquilibrium e = hyperarm::loop_equilibrium(loop);
  // e.tip_error: the steady tip's miss; e.decay_rate: the loop's decay linearised there
  // example end
  // Linearised about its own equilibrium the loop keeps the design's decay b / 2 = 0.25 and holds
  // the tip where it was asked to.
  return e.ok() && std::abs(e.decay_rate - 0.25) < 1e-8 && std::abs(e.tip_error) < 1e-8 ? 0 : 1;
}
