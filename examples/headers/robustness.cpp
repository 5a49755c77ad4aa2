// The opening example of hyperarm/robustness.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/robustness.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec design;  // the default segment, output feedback
  hyperarm::RobustnessAnalysis analysis(design, {.N = 16});
  hyperarm::RobustRadius r = analysis.radius();
  // r.radius ~ 0.025: a, b, c, d may each be 2.5 % off; r.worst_scale is a failing plant
  hyperarm::Margins m = analysis.margins();  // one parameter at a time: how far up, how far down
  // example end
  // The worst plant fails, and lies in the box of half-width radius + tolerance.
  bool inside = true;
  for (double s : r.worst.scale) inside = inside && std::abs(s - 1) <= r.radius + 1e-4 + 1e-12;
  return r.ok() && m.ok() && r.radius > 0.01 && r.radius < 0.05 && r.worst.abscissa > 0 && inside ? 0 : 1;
}
