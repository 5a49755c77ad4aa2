// A design scheduled along a path of set points (schedule.hpp, MATH.md §15).
#include "hyperarm/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/timer.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/rules.hpp"
#include "plant_rows.hpp"
#include "schedule_path.hpp"

namespace hyperarm {

void ScheduleSpec::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  const std::string name = field_name(prefix, by_base_angle() ? "base_angles" : "tips");
  const std::vector<double>& p = points();
  if (p.size() < 2) throw FieldError(name, "must hold at least two points (the path's ends)");
  const double direction = p.back() - p.front();
  if (direction == 0.0) throw FieldError(name, "must not end where it begins");
  if (by_base_angle())
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(std::abs(p[i]) < 10.0))
        throw FieldError(name + "[" + std::to_string(i) + "]",
                         "must be in (-10, 10) rad (the branches' search range), got " + format_number(p[i]));
  for (std::size_t i = 1; i < p.size(); ++i)
    if (!((p[i] - p[i - 1]) * direction > 0.0))
      throw FieldError(name, "must be strictly monotone; [" + std::to_string(i) + "] = " +
                                 format_number(p[i]) + " does not move on from " + format_number(p[i - 1]));
}

namespace schedule_detail {

SegmentSpec design_at(SegmentSpec s, bool by_base, double p, Outcome* failed) {
  s.reference.active = true;
  s.reference.tip_angle = p;
  s.controller.linearise = Linearisation::equilibrium;
  s.controller.branch.reset();
  if (!by_base) return s;
  const NonlinearEquilibrium e = equilibrium_at_base(s.plant, p, s.taper, {}, segment_weight(s));
  if (!e.ok() && failed) failed->status = e.status, failed->message = e.message;
  s.reference.tip_angle = e.tip_angle;
  s.controller.branch = p;
  return s;
}

Path::Path(const SegmentSpec& spec, const ScheduleSpec& path)
    : by_base_(path.by_base_angle()), points_(path.points()) {
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const std::string name = std::string("schedule.") + (by_base_ ? "base_angles[" : "tips[") +
                             std::to_string(i) + "] = " + format_number(points_[i]);
    Outcome e;
    e.status = Status::success;
    const SegmentSpec at = design_at(spec, by_base_, points_[i], &e);
    if (!e.ok()) {
      fail(e.status, name + ": " + e.message);
      return;
    }
    tips_.push_back(at.reference.tip_angle);
    loops_.push_back(std::make_unique<ClosedLoop>(at));
    const ClosedLoop& l = *loops_.back();
    if (!l.ok()) {
      fail(l.status(), name + ": " + l.message());
      return;
    }
    if (!by_base_ && l.equilibrium() && !l.equilibrium()->principal) {
      fail(Status::no_solution,
           name + " is beyond the principal branch's folds [" +
               format_number(l.equilibrium()->reachable_low) + ", " +
               format_number(l.equilibrium()->reachable_high) +
               "]: a path of set points by the tip angle cannot pass a fold (schedule.base_angles can)");
      return;
    }
  }
}

}  // namespace schedule_detail

namespace {

using schedule_detail::design_at;
using schedule_detail::Path;

// max over the intervals of |K_mid - (K_k + K_{k+1}) / 2| / |K_mid| (the law's gains).
double interpolation_error(const SegmentSpec& spec, const ScheduleSpec& path, const Path& designs) {
  double worst = 0.0;
  const std::vector<double>& p = path.points();
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    Outcome failed;
    failed.status = Status::success;
    const SegmentSpec at = design_at(spec, designs.by_base(), 0.5 * (p[k] + p[k + 1]), &failed);
    if (!failed.ok()) return std::numeric_limits<double>::quiet_NaN();
    const ClosedLoop mid(at);
    if (!mid.ok()) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::RowVectorXd K = 0.5 * (designs.loop(k).law_x() + designs.loop(k + 1).law_x());
    worst = std::max(worst, (K - mid.law_x()).cwiseAbs().maxCoeff() / mid.law_x().cwiseAbs().maxCoeff());
  }
  return worst;
}

void check_inputs(const SegmentSpec& spec) {
  if (spec.rod.model == PlantModel::rod)
    throw FieldError(member_name<RodModel>("model"), "= rod: a scheduled run steps the design model's plant");
  if (spec.sensors.noise > 0.0 || spec.sensors.sample_period > 0.0 || std::isfinite(spec.tau_max))
    throw FieldError(member_name<SegmentSpec>("tau_max"),
                     "and the sensors' noise and sampling: a scheduled run has continuous, noise-free sensing and "
                     "no saturation");
}

}  // namespace

ScheduledRun run_schedule(const SegmentSpec& spec, const ScheduleSpec& path, const SimulationOptions& o) {
  const auto t0 = detail::Clock::now();
  spec.validate();
  path.validate("schedule");
  o.validate("simulation");
  check_inputs(spec);
  ScheduledRun r;
  const Path p(spec, path);
  if (p.status() != Status::success) {
    r.status = p.status();
    r.message = p.message();
    return r;
  }
  const std::vector<double>& points = path.points();
  r.sensitivity = 1.0;  // d q_r / d parameter is 1 at the tip (by tips) or the base (by base angles)
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    r.sensitivity =
        std::max(r.sensitivity, (p.loop(k + 1).reference() - p.loop(k).reference()).cwiseAbs().maxCoeff() /
                                    std::abs(points[k + 1] - points[k]));
  r.rule_rate = detail::target_decay(spec) * path.lag / r.sensitivity;
  r.interpolation_error = interpolation_error(spec, path, p);
  const double from = points.front(), to = points.back();
  r.ramp_time = std::abs(to - from) / path.rate;
  const auto parameter = [&path](double t) { return schedule_detail::ramp_parameter(path, t); };
  const double last_tip = p.tip(points.size() - 1);
  const long long steps = std::llround(o.t_end / o.dt), every = std::max(1LL, std::llround(o.output_interval / o.dt));
  const int N = p.loop(0).nodes() - 1;
  Eigen::VectorXd x = p.loop(0).initial_state();
  std::unique_ptr<TimeStepper> stepper;
  double factored_at = std::numeric_limits<double>::quiet_NaN();
  r.max_lag = 0.0;
  const auto record = [&](double t) {
    r.t.push_back(t), r.parameter.push_back(parameter(t)), r.set_point.push_back(p.set_point(parameter(t)));
    r.tip.push_back(x(N));
    r.tau.push_back(p.torque(parameter(t), x));
  };
  record(0.0);
  for (long long k = 0; k < steps; ++k) {
    const double t = k * o.dt, mid = parameter(t + 0.5 * o.dt);
    if (mid != factored_at) stepper = make_stepper(Stepper::crank_nicolson, p.matrix(mid), o.dt), factored_at = mid;
    const double sb = parameter(t + o.dt);
    const auto end_forcing = [&p, sb](const Eigen::VectorXd& y) -> Eigen::VectorXd { return p.forcing(sb, y); };
    if (!detail::trapezoid_step(*stepper, t, p.forcing(parameter(t), x), end_forcing, x) || !x.allFinite()) {
      r.status = Status::diverged;
      r.message = "the scheduled loop was lost at t = " + format_number(t + o.dt);
      return r;
    }
    r.max_lag = std::max(r.max_lag, std::abs(x(N) - p.set_point(parameter(t + o.dt))));
    if ((k + 1) % every == 0 || k + 1 == steps) record((k + 1) * o.dt);
  }
  r.final_tip_error = x(N) - last_tip;
  r.status = Status::success;
  if (path.rate > r.rule_rate) {
    r.status = Status::unverified;
    r.message = "schedule.rate = " + format_number(path.rate) + " rad/s is faster than the slow-variation rule's " +
                format_number(r.rule_rate) + " rad/s (decay rate x schedule.lag / sensitivity): the run is kept, not vouched for";
  }
  r.wall_time_s = detail::seconds_since(t0);
  return r;
}

}  // namespace hyperarm
