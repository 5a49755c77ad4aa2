// The opening example of hyperarm/metrics.hpp, compiled and run by the tests.
#include <cmath>
#include <vector>
#include "hyperarm/metrics.hpp"

int main() {
  // example begin
  std::vector<double> t, tip_error, observer_error;  // a recorded series
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(0.01 * k);
    tip_error.push_back(std::exp(-t.back()) * std::cos(3 * t.back()));
    observer_error.push_back(std::exp(-0.5 * t.back()));
  }
  double ts = hyperarm::settling_time(t, tip_error);  // 2 % band (NaN: not settled)
  double os = hyperarm::overshoot(tip_error);         // per cent of the step |tip_error[0]|
  double rate = hyperarm::decay_rate(t, observer_error, 0.25 * t.back());
  // example end
  // |e| <= 0.02 from t = ln 50 = 3.91 on at the latest; the first undershoot is at tan 3t = -1/3,
  // t* = (pi - atan(1/3)) / 3, of depth e^{-t*} |cos 3t*| (overshoot: in per cent); the rate of e^{-t/2} is 1/2.
  const double ts_max = std::log(50.0), t_star = (M_PI - std::atan(1.0 / 3.0)) / 3.0;
  const double depth = std::exp(-t_star) * std::abs(std::cos(3 * t_star));
  return ts > 3.0 && ts <= ts_max && std::abs(os - 100 * depth) < 0.1 && std::abs(rate - 0.5) < 1e-9 ? 0 : 1;
}
