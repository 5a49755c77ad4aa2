// The scheduled design as one discrete-time controller (schedule.hpp, MATH.md §15): every design of
// the path exported in the observer's own states, their recursions blended in the path's parameter,
// and its check on the plant along run_schedule's ramp.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "closed_loop/schedule_path.hpp"
#include "core/timer.hpp"
#include "hyperarm/arm.hpp"
#include "internal.hpp"

namespace hyperarm {

std::pair<std::size_t, double> ScheduledController::locate(double p) const {
  return schedule_detail::locate_on(points, p);
}

long long ScheduledController::constants() const {
  long long n = 0;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const DiscreteController& d = designs[i];
    n += d.A.size() + d.B.size() + d.C.size() + d.D.size() + d.u_ref.size() + 1 + d.x0.size() +
         d.x0_input.size() + equilibria[i].size();
  }
  return n + static_cast<long long>(points.size());
}

ScheduledController export_schedule(const SegmentSpec& spec, const ScheduleSpec& path,
                                    const ExportOptions& o) {
  const auto t0 = detail::Clock::now();
  spec.validate();
  path.validate("schedule");
  o.validate("export");
  if (o.order != 0)
    throw FieldError("export.order",
                     "must be 0 for a scheduled controller (every state: the designs' modes "
                     "differ, the observer's own states do not), got " +
                         std::to_string(o.order));
  ScheduledController c;
  c.options = o;
  c.points = path.points();
  const schedule_detail::Path designs(spec, path);
  if (designs.status() != Status::success) {
    c.status = designs.status();
    c.message = designs.message();
    return c;
  }
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    DiscreteController d = export_detail::export_nodal(designs.loop(i), o);
    if (!d.ok()) {
      c.status = d.status;
      c.message = std::string("schedule.") + (path.by_base_angle() ? "base_angles[" : "tips[") +
                  std::to_string(i) + "]: " + d.message;
      return c;
    }
    Eigen::VectorXd e = Eigen::VectorXd::Zero(d.order());  // the observer's states, then the readings (foh)
    e.head(d.observer_equilibrium.size()) = d.observer_equilibrium;
    if (o.method == Discretization::foh) e.tail(d.inputs()) = d.u_ref;
    c.spectral_radii.push_back(sampled_radius(designs.loop(i), d));
    c.tips.push_back(designs.tip(i));
    c.equilibria.push_back(std::move(e));
    c.designs.push_back(std::move(d));
  }
  c.tau_max = c.designs.front().tau_max;
  c.status = Status::success;
  c.wall_time_s = detail::seconds_since(t0);
  return c;
}

ScheduledControllerState::ScheduledControllerState(const ScheduledController& c) : c_(c) {
  if (!c.ok())
    throw std::invalid_argument("ScheduledControllerState: the controller was not exported: " + c.message);
  reset();
}

void ScheduledControllerState::reset() {
  w_ = Eigen::VectorXd::Zero(c_.order());
  const double tau = std::clamp(c_.designs.front().tau_ref, -c_.tau_max, c_.tau_max);
  pending_ = last_ = tau;
  started_ = false;
  rejected_ = 0;
}

double ScheduledControllerState::step(const double* u, double p) {
  const int m = c_.inputs();
  bool finite = std::isfinite(p);
  for (int i = 0; i < m; ++i) finite = finite && std::isfinite(u[i]);
  if (!finite) {
    ++rejected_;
    return last_;
  }
  const auto [k, lambda] = c_.locate(p);
  const std::size_t ends[2] = {k, k + 1};
  const double weights[2] = {1.0 - lambda, lambda};
  const Eigen::Map<const Eigen::VectorXd> y(u, m);
  if (!started_) {  // the initial guess, (foh) the first readings' share, and the torque pending at p
    w_.setZero();
    double tau_ref = 0.0;
    for (int j = 0; j < 2; ++j) {
      const DiscreteController& d = c_.designs[ends[j]];
      w_ += weights[j] * (d.x0 + c_.equilibria[ends[j]] - d.x0_input * (y - d.u_ref));
      tau_ref += weights[j] * d.tau_ref;
    }
    pending_ = std::clamp(tau_ref, -c_.tau_max, c_.tau_max);
  }
  started_ = true;
  double tau = 0.0;
  for (int j = 0; j < 2; ++j) {
    const DiscreteController& d = c_.designs[ends[j]];
    tau += weights[j] * ((d.C * (w_ - c_.equilibria[ends[j]]))(0) + (d.D * (y - d.u_ref))(0) + d.tau_ref);
  }
  tau = std::clamp(tau, -c_.tau_max, c_.tau_max);
  const double applied = c_.options.delay_samples ? pending_ : tau;
  pending_ = tau;
  Eigen::VectorXd next = Eigen::VectorXd::Zero(w_.size()), in(m + 1);
  for (int j = 0; j < 2; ++j) {
    const DiscreteController& d = c_.designs[ends[j]];
    const Eigen::VectorXd& e = c_.equilibria[ends[j]];
    in << y - d.u_ref, applied - d.tau_ref;
    next += weights[j] * (d.A * (w_ - e) + d.B * in + e);
  }
  w_ = next;
  return last_ = applied;
}

namespace {

// The tip at time t of a run sampled every T (linear between samples).
double at_time(const std::vector<double>& tip, double T, double t) {
  const double x = t / T;
  const auto k =
      static_cast<std::size_t>(std::clamp(std::floor(x), 0.0, static_cast<double>(tip.size() - 1)));
  if (k + 1 >= tip.size()) return tip.back();
  return tip[k] + (x - static_cast<double>(k)) * (tip[k + 1] - tip[k]);
}

using export_detail::three_digits;

// The verdict's clauses.
void judge(ScheduleCheck& k, const ScheduledController& c, double tau_scale) {
  std::string why;
  if (!(k.relative_tip_error <= k.tolerance))
    why += "the tip is " + three_digits(k.relative_tip_error) +
           " of the path's travel off the continuous loop's; ";
  if (!(std::abs(k.final_tip_error) <= k.tolerance * k.tip_travel))
    why += "the tip ends " + three_digits(k.final_tip_error) + " rad off the last set point; ";
  const double code_tolerance = c.options.precision == Precision::float32 ? 1e-3 : 1e-9;
  if (!(k.code_error <= code_tolerance * std::max(tau_scale, 1e-300)))
    why += "the step's torque is " + three_digits(k.code_error) + " N m off the recursion's; ";
  if (!why.empty()) why.resize(why.size() - 2);
  k.passed = why.empty();
  k.shortfall = why;
}

}  // namespace

ScheduleCheck check_schedule(const SegmentSpec& spec, const ScheduleSpec& path, const ScheduledController& c,
                             const SimulationOptions& options, const ScheduledStep& step, double tolerance) {
  const auto t0 = detail::Clock::now();
  if (!c.ok()) throw std::invalid_argument("check_schedule: the controller was not exported: " + c.message);
  const ScheduledRun run = run_schedule(spec, path, options);
  ScheduleCheck k;
  if (!run.ok() && run.status != Status::unverified) {
    k.status = run.status;
    k.message = "the continuous loop: " + run.message;
    return k;
  }
  SegmentSpec plant = schedule_detail::design_at(spec, path.by_base_angle(), path.points().front());
  const double T = c.options.sample_period;
  const double substeps = std::max(1.0, std::ceil(T / std::min(options.dt, 0.01) - 1e-9));
  ArmSimulation arm({plant}, {.sample_period = T, .dt = T / substeps});
  if (!arm.ok()) throw std::runtime_error("check_schedule: the plant failed: " + arm.message());
  arm.reset(1);
  ScheduledControllerState law(c);
  const auto samples = static_cast<long long>(std::floor(options.t_end / T + 1e-9));
  std::vector<double> tip;
  double tau_lo = 0.0, tau_hi = 0.0;
  k.max_lag = 0.0;
  for (long long s = 0; s <= samples; ++s) {
    const SegmentReading& y = arm.sensors()[0];
    const double t = static_cast<double>(s) * T, p = schedule_detail::ramp_parameter(path, t);
    tip.push_back(y.yl);
    const auto [i, lambda] = c.locate(p);
    k.max_lag = std::max(k.max_lag, std::abs(y.yl - ((1.0 - lambda) * c.tips[i] + lambda * c.tips[i + 1])));
    if (s == samples) break;
    const double u[3] = {y.y0, y.yl, y.yl_rate};
    const double tau = law.step(u, p);
    tau_lo = s == 0 ? tau : std::min(tau_lo, tau), tau_hi = s == 0 ? tau : std::max(tau_hi, tau);
    if (step) k.code_error = std::max(k.code_error, std::abs(step(u, p) - tau));
    arm.step({tau});
    if (!arm.ok()) {
      k.status = Status::diverged;
      k.message = "the sampled loop diverged at t = " + format_number(t + T) + ": " + arm.message();
      return k;
    }
  }
  k.samples = static_cast<int>(samples);
  k.tolerance = tolerance;
  k.tip_travel = std::abs(c.tips.back() - c.tips.front());
  k.continuous_max_lag = run.max_lag;
  k.final_tip_error = tip.back() - c.tips.back();
  k.t = run.t;
  k.continuous_tip = run.tip;
  for (double t : run.t) {
    k.tip.push_back(at_time(tip, T, t));
    k.tip_error = std::max(k.tip_error, std::abs(k.tip.back() - run.tip[k.tip.size() - 1]));
  }
  k.relative_tip_error = k.tip_error / k.tip_travel;
  judge(k, c, tau_hi - tau_lo);
  k.status = Status::success;
  k.wall_time_s = detail::seconds_since(t0);
  return k;
}

}  // namespace hyperarm
