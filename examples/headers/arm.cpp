// The opening example of hyperarm/arm.hpp, compiled and run by the tests.
#include <algorithm>
#include <cmath>
#include "hyperarm/arm.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec spec = hyperarm::default_scenario();
  hyperarm::ArmSimulation arm({spec}, {.sample_period = 0.01});
  arm.reset(1);
  for (int k = 0; k < 2000; ++k) {                 // 20 s
    const auto& y = arm.sensors()[0];             // y0, yl (and the tip rate) at this sample
    double tau = arm.builtin_torques()[0];         // the backstepping law, or one's own
    if (std::abs(y.yl) > 1.0) tau = std::clamp(tau, -2.0, 2.0);  // a rule of one's own
    arm.step({tau});
  }
  double tip = arm.state(0).back();                // q(t, l) of the first segment
  // example end
  // After 20 s the tip has come from its initial angle 0.3 to the reference 0.2 (within 0.01).
  return arm.ok() && std::abs(tip - 0.2) < 0.01 ? 0 : 1;
}
