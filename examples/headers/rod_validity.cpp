// The opening example of hyperarm/rod_validity.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/rod_validity.hpp"

int main() {
  // example begin
  hyperarm::RodValidityOptions o;
  o.amplitudes = {0.01, 0.05};
  o.mass_ratios = {1e-3};
  o.gravities = {0.0};
  const hyperarm::RodValidity v = hyperarm::rod_validity(hyperarm::default_scenario(), o);
  double kept = v.amplitude[1].keeps;  // the decay rate kept at a set point of 0.05 rad
  // example end
  return v.ok() && kept > 0.5 && std::isfinite(v.linear_decay_rate) ? 0 : 1;
}
