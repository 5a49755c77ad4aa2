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

namespace hyperarm {

void ScheduleSpec::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  const std::string name = field_name(prefix, "tips");
  if (tips.size() < 2) throw FieldError(name, "must hold at least two set points (the path's ends)");
  const double direction = tips.back() - tips.front();
  if (direction == 0.0) throw FieldError(name, "must not end where it begins");
  for (std::size_t i = 1; i < tips.size(); ++i)
    if (!((tips[i] - tips[i - 1]) * direction > 0.0))
      throw FieldError(name, "must be strictly monotone; [" + std::to_string(i) + "] = " + format_number(tips[i]) +
                                 " does not move on from " + format_number(tips[i - 1]));
}

namespace {

// The designs along the path and the loop between two of them, interpolated in the set point.
class Path {
 public:
  Path(const SegmentSpec& spec, const ScheduleSpec& path) : tips_(path.tips) {
    for (std::size_t i = 0; i < tips_.size(); ++i) {
      loops_.push_back(std::make_unique<ClosedLoop>(at(spec, tips_[i])));
      const ClosedLoop& l = *loops_.back();
      const std::string name = "schedule.tips[" + std::to_string(i) + "] = " + format_number(tips_[i]);
      if (!l.ok()) fail(l.status(), name + ": " + l.message());
      else if (l.equilibrium() && !l.equilibrium()->principal)
        fail(Status::no_solution, name + " is beyond the principal branch's folds [" +
                                      format_number(l.equilibrium()->reachable_low) + ", " +
                                      format_number(l.equilibrium()->reachable_high) +
                                      "]: a path of set points by the tip angle cannot pass a fold");
      if (!message_.empty()) return;
    }
  }
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] Status status() const { return status_; }
  [[nodiscard]] const ClosedLoop& loop(std::size_t i) const { return *loops_[i]; }
  static SegmentSpec at(SegmentSpec s, double tip) {
    s.reference.active = true;
    s.reference.tip_angle = tip;
    s.controller.linearise = Linearisation::equilibrium;
    return s;
  }
  // The interval of the set point and its weight on the interval's right end.
  [[nodiscard]] std::pair<std::size_t, double> locate(double sp) const {
    const double dir = tips_.back() > tips_.front() ? 1.0 : -1.0;
    std::size_t k = 0;
    while (k + 2 < tips_.size() && (sp - tips_[k + 1]) * dir > 0.0) ++k;
    return {k, std::clamp((sp - tips_[k]) / (tips_[k + 1] - tips_[k]), 0.0, 1.0)};
  }
  [[nodiscard]] SparseMatrix matrix(double sp) const {
    const auto [k, w] = locate(sp);
    SparseMatrix M = (1.0 - w) * loops_[k]->matrix() + w * loops_[k + 1]->matrix();
    M.makeCompressed();
    return M;
  }
  // f + load(x) at the set point.
  [[nodiscard]] Eigen::VectorXd forcing(double sp, const Eigen::VectorXd& x) const {
    const auto [k, w] = locate(sp);
    const ClosedLoop &a = *loops_[k], &b = *loops_[k + 1];
    return (1.0 - w) * (a.forcing() + a.load(x)) + w * (b.forcing() + b.load(x));
  }
  [[nodiscard]] double torque(double sp, const Eigen::VectorXd& x) const {
    const auto [k, w] = locate(sp);
    const int N = loops_[k]->nodes() - 1;
    return (1.0 - w) * loops_[k]->law_torque(x, x(0), x(N)) + w * loops_[k + 1]->law_torque(x, x(0), x(N));
  }

 private:
  void fail(Status s, std::string m) { status_ = s, message_ = std::move(m); }
  std::vector<double> tips_;
  std::vector<std::unique_ptr<ClosedLoop>> loops_;
  Status status_ = Status::success;
  std::string message_;
};

// max over the intervals of |K_mid - (K_k + K_{k+1}) / 2| / |K_mid| (the law's gains).
double interpolation_error(const SegmentSpec& spec, const ScheduleSpec& path, const Path& designs) {
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < path.tips.size(); ++k) {
    const ClosedLoop mid(Path::at(spec, 0.5 * (path.tips[k] + path.tips[k + 1])));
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
  r.sensitivity = 1.0;  // at the tip, d q_r(l) / d set point = 1
  for (std::size_t k = 0; k + 1 < path.tips.size(); ++k)
    r.sensitivity = std::max(r.sensitivity, (p.loop(k + 1).reference() - p.loop(k).reference()).cwiseAbs().maxCoeff() /
                                                std::abs(path.tips[k + 1] - path.tips[k]));
  r.rule_rate = detail::target_decay(spec) * path.lag / r.sensitivity;
  r.interpolation_error = interpolation_error(spec, path, p);
  const double from = path.tips.front(), to = path.tips.back(), dir = to > from ? 1.0 : -1.0;
  r.ramp_time = std::abs(to - from) / path.rate;
  const auto set_point = [&](double t) { return t >= r.ramp_time ? to : from + dir * path.rate * t; };
  const long long steps = std::llround(o.t_end / o.dt), every = std::max(1LL, std::llround(o.output_interval / o.dt));
  const int N = p.loop(0).nodes() - 1;
  Eigen::VectorXd x = p.loop(0).initial_state();
  std::unique_ptr<TimeStepper> stepper;
  double factored_at = std::numeric_limits<double>::quiet_NaN();
  r.max_lag = 0.0;
  const auto record = [&](double t) {
    r.t.push_back(t), r.set_point.push_back(set_point(t)), r.tip.push_back(x(N));
    r.tau.push_back(p.torque(set_point(t), x));
  };
  record(0.0);
  for (long long k = 0; k < steps; ++k) {
    const double t = k * o.dt, mid = set_point(t + 0.5 * o.dt);
    if (mid != factored_at) stepper = make_stepper(Stepper::crank_nicolson, p.matrix(mid), o.dt), factored_at = mid;
    const double sb = set_point(t + o.dt);
    const auto end_forcing = [&p, sb](const Eigen::VectorXd& y) -> Eigen::VectorXd { return p.forcing(sb, y); };
    if (!detail::trapezoid_step(*stepper, t, p.forcing(set_point(t), x), end_forcing, x) || !x.allFinite()) {
      r.status = Status::diverged;
      r.message = "the scheduled loop was lost at t = " + format_number(t + o.dt);
      return r;
    }
    r.max_lag = std::max(r.max_lag, std::abs(x(N) - set_point(t + o.dt)));
    if ((k + 1) % every == 0 || k + 1 == steps) record((k + 1) * o.dt);
  }
  r.final_tip_error = x(N) - to;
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
