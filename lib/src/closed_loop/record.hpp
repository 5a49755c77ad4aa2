// The steps of a run and its record (simulate.cpp; the rod's loop, rod_loop.cpp): the plan of
// whole steps, the sampled series and shapes, and the metrics computed from them.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/metrics.hpp"
#include "hyperarm/rules.hpp"

namespace hyperarm::detail {

// The steps of a run: dt rounded so that a whole number of steps spans t_end.
struct StepPlan {
  long long steps = 0;
  double dt = 0.0;
  long long every = 1;  // record every this many steps
};
// Every number a simulation reports is finite, else it is a numerical failure, not a success (the
// settling time is NaN by design when the run did not settle: settled says so).
inline bool all_finite(const SimulationResult& r) {
  for (double v :
       {r.ise, r.effort, r.observer_ise, r.max_abs_tau, r.overshoot, r.final_error, r.observer_decay_rate})
    if (!std::isfinite(v)) return false;
  return true;
}

// The whole steps of dt in t_end (at least 1) and the recording stride, computed in floating point
// first so that no ratio overflows an integer; refused above `max_steps` before any work.
inline StepPlan plan_steps(const SimulationOptions& o) {
  const double steps = std::max(1.0, std::round(o.t_end / o.dt));
  if (!(steps <= o.max_steps))
    throw FieldError(member_name<SimulationOptions>("dt"),
                     "gives t_end / dt = " + format_number(o.t_end) + " / " + format_number(o.dt) + " = " +
                         format_number(o.t_end / o.dt) + " steps, above " +
                         member_name<SimulationOptions>("max_steps") + " = " + format_number(o.max_steps) +
                         " (take a larger dt, or raise max_steps)");
  StepPlan p;
  p.steps = static_cast<long long>(steps);
  p.dt = o.t_end / static_cast<double>(p.steps);
  const double every = std::clamp(std::round(o.output_interval / p.dt), 1.0, steps);
  p.every = static_cast<long long>(every);
  return p;
}

// The record of a run: samples of the sensors, torque and error norms, and profiles at the
// requested times.
class Recorder {
 public:
  Recorder(const ClosedLoop& loop, const SimulationOptions& o, double dt, SimulationResult& res)
      : loop_(loop), dt_(dt), res_(res), shape_times_(o.shape_times) {
    std::sort(shape_times_.begin(), shape_times_.end());
  }
  double tracking_error(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd& qr = loop_.reference();
    const auto& w = loop_.weights();
    double acc = 0.0;
    for (int j = 0; j < loop_.nodes(); ++j) acc += w[j] * (x(j) - qr(j)) * (x(j) - qr(j));
    return std::sqrt(acc);
  }
  double observer_error(const Eigen::VectorXd& x) const {
    const int n = loop_.nodes();
    const auto& w = loop_.weights();
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += w[j] * (x(j) - x(n + j)) * (x(j) - x(n + j));
    return std::sqrt(acc);
  }
  void record(double t, const Eigen::VectorXd& x, double tau) {
    const int n = loop_.nodes(), N = n - 1;
    res_.series.push_back({.t = t,
                           .q0 = x(0),
                           .ql = x(N),
                           .qh0 = x(n),
                           .qhl = x(n + N),
                           .tau = tau,
                           .observer_error = observer_error(x),
                           .tracking_error = tracking_error(x)});
    while (next_shape_ < shape_times_.size() && shape_times_[next_shape_] <= t + 0.5 * dt_) {
      res_.shapes.emplace_back(t, std::vector<double>(x.data(), x.data() + n));
      ++next_shape_;
    }
  }

 private:
  const ClosedLoop& loop_;
  double dt_;
  SimulationResult& res_;
  std::vector<double> shape_times_;
  std::size_t next_shape_ = 0;
};

// Settling time, overshoot and the observer decay fit, from the recorded series.
inline void series_metrics(const ClosedLoop& loop, double t_end, SimulationResult& res) {
  const double qr_tip = loop.reference()(loop.nodes() - 1);
  std::vector<double> t, tip, obs;
  for (const auto& s : res.series) {
    t.push_back(s.t);
    tip.push_back(s.ql - qr_tip);
    obs.push_back(s.observer_error);
  }
  res.settling_time = settling_time(t, tip);
  res.settled = !std::isnan(res.settling_time);
  res.overshoot = overshoot(tip);
  res.final_error = res.series.back().tracking_error;
  res.observer_decay_rate = decay_rate(t, obs, 0.25 * t_end);
  res.predicted_decay_rate = loop.observer().predicted_decay_rate;
}

// The loop with the rod as its plant (SegmentSpec::rod.model = rod; rod_loop.cpp): simulate()'s
// path for it.
SimulationResult simulate_on_rod(const ClosedLoop& loop, const SimulationOptions& o);

}  // namespace hyperarm::detail
