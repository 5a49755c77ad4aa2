/// @file
/// hyperarm/metrics.hpp — figures of merit computed from a recorded time series, apart from the
/// integrator that produced it (simulate() calls these on its own record).
///
/// Example (examples/headers/metrics.cpp, compiled and run by the tests):
/// @code
///   std::vector<double> t, tip_error, observer_error;  // a recorded series
///   for (int k = 0; k <= 1000; ++k) {
///     t.push_back(0.01 * k);
///     tip_error.push_back(std::exp(-t.back()) * std::cos(3 * t.back()));
///     observer_error.push_back(std::exp(-0.5 * t.back()));
///   }
///   double ts = hyperarm::settling_time(t, tip_error);  // 2 % band (NaN: not settled)
///   double os = hyperarm::overshoot(tip_error);         // per cent of the step |tip_error[0]|
///   double rate = hyperarm::decay_rate(t, observer_error, 0.25 * t.back());
/// @endcode
#pragma once

#include <vector>

namespace hyperarm {

/// The last recorded time at which |e| exceeds `fraction` of max |e| (0 when it never does); NaN
/// when the last sample itself exceeds it: the record ends before e settles (a diverging run's
/// largest |e| is its last), so there is no settling time to report.
double settling_time(const std::vector<double>& t, const std::vector<double>& e, double fraction = 0.02);

/// The largest excursion of e beyond zero on the side opposite to e[0], in per cent of |e[0]|:
/// for the error e = y - y_final of a step from y(0), python-control's step_info overshoot
/// (0 when |e[0]| <= kAtReference: a tip that starts at its reference has nothing to overshoot,
/// and dividing by round-off would report 1e16).
inline constexpr double kAtReference = 1e-9;
/// The overshoot of the error samples e, as described above.
double overshoot(const std::vector<double>& e);

/// -slope of the least-squares line through (t_k, log v_k) for t_k >= t_from and v_k above
/// floor * v[0] (the round-off floor); 0 with fewer than 3 such points.
double decay_rate(const std::vector<double>& t, const std::vector<double>& v, double t_from,
                  double floor = 1e-11);

/// Trapezoid integral of samples f_k at equally spaced times with spacing dt, accumulated one
/// sample at a time.
class RunningIntegral {
 public:
  /// Starts from the first sample, f_0 = first (the integral 0).
  explicit RunningIntegral(double dt, double first) : dt_(dt), prev_(first) {}
  /// Adds the next sample's panel.
  void add(double f) {
    sum_ += 0.5 * dt_ * (f + prev_);
    prev_ = f;
  }
  [[nodiscard]] double value() const { return sum_; }  ///< the integral so far

 private:
  double dt_, prev_, sum_ = 0.0;
};

}  // namespace hyperarm
