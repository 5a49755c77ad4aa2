// A segment's closed loop with the rod as its plant (closed_loop.hpp, SegmentSpec::rod; MATH.md
// §13): the design, its observer and its law unchanged, the plant the rod whose design model is the
// simulated plant. Per step: the sensors read the rod's end angles, the law's torque (held over the
// step, or over the sample period) drives the rod's tip as a couple or through the cables, the rod
// takes its implicit steps and the observer its Crank–Nicolson step with the readings held.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "closed_loop/record.hpp"
#include "core/timer.hpp"
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/rod.hpp"
#include "rod_plant.hpp"

namespace hyperarm::detail {
namespace {

// The sensors, the law and the actuator of the rod's loop: a sample reads the rod's ends (with the
// sensors' noise), evaluates the law and turns its torque into the rod's input.
class RodInputs {
 public:
  RodInputs(const ClosedLoop& loop, const SimulationOptions& o)
      : loop_(loop), law_(o.law), rng_(loop.spec().sensors.seed) {}
  // The sample at t: the readings of the plant (x holds its sampled block), the law's torque, the
  // plant's input; the record's cable counts.
  void sample(double t, RodPlant& plant, const Eigen::VectorXd& x, RodRecord& rec) {
    const SegmentSpec& sp = loop_.spec();
    SegmentReading y = plant.reading();
    y.y0 += noise();
    y.yl += noise();
    if (law_) {
      const double tau = law_(LawReading::of(t, y, x, loop_.nodes()));
      if (!std::isfinite(tau))
        throw std::invalid_argument("the law of one's own returned " + format_number(tau) +
                                    " at t = " + format_number(t) + " (a torque must be finite)");
      tau_ = std::clamp(tau, -sp.tau_max, sp.tau_max);
    } else {
      tau_ = loop_.law_torque(x, y.y0, y.yl);
    }
    const CableTensions c = plant.set_torque(tau_);
    if (c.slack && rec.slack_samples++ == 0) rec.first_slack = t;
    if (c.saturated && rec.saturated_samples++ == 0) rec.first_saturated = t;
    f_ = plant.observer_forcing(y.y0, y.yl, tau_);
  }
  [[nodiscard]] double torque() const { return tau_; }
  [[nodiscard]] const Eigen::VectorXd& forcing() const { return f_; }

 private:
  double noise() {
    const double s = loop_.spec().sensors.noise;
    return s > 0.0 ? s * gauss_(rng_) : 0.0;
  }
  const ClosedLoop& loop_;
  UserLaw law_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Eigen::VectorXd f_;
  double tau_ = 0.0;
};

// One run of the loop on the rod: its parts, and the step that advances all of them.
class RodRun {
 public:
  RodRun(const ClosedLoop& loop, const SimulationOptions& o, const StepPlan& plan, SimulationResult& res)
      : loop_(loop),
        sp_(loop.spec()),
        plan_(plan),
        res_(res),
        plant_(loop, sp_.true_plant ? *sp_.true_plant : sp_.plant),
        observer_(make_stepper(Stepper::crank_nicolson, plant_.observer_matrix(), plan.dt)),
        inputs_(loop, o),
        x_(loop.initial_state()),
        rec_(loop, o, plan.dt, res) {}
  [[nodiscard]] const TimeStepper& observer() const { return *observer_; }

  // The first sample and record.
  void start() {
    next_sample_ = sp_.sensors.sample_period;
    samples_ = 1;
    plant_.reset(sp_.initial_shape);
    plant_.sample(x_);
    inputs_.sample(0.0, plant_, x_, res_.rod);
    record(0.0);
    res_.max_abs_tau = std::abs(inputs_.torque());
    ise_ = RunningIntegral(plan_.dt, std::pow(rec_.tracking_error(x_), 2));
    oise_ = RunningIntegral(plan_.dt, std::pow(rec_.observer_error(x_), 2));
    effort_ = RunningIntegral(plan_.dt, std::pow(inputs_.torque(), 2));
  }
  // Step k (from t = k dt): a sample when one is due, the rod's steps, the observer's; the failure's
  // message (res's status set) or "".
  std::string advance(long long k) {
    const double t = k * plan_.dt, period = sp_.sensors.sample_period, eps = 1e-9 * plan_.dt;
    if (k > 0 && (period == 0.0 || t + eps >= next_sample_)) {
      inputs_.sample(t, plant_, x_, res_.rod);
      if (period > 0.0)
        while (next_sample_ <= t + eps) next_sample_ = static_cast<double>(++samples_) * period;
    }
    if (std::string failed = plant_.advance(plan_.dt, sp_.rod.substeps); !failed.empty()) return lost(failed);
    const Eigen::VectorXd& f = inputs_.forcing();
    observer_->step(t, x_, [&f](double) -> const Eigen::VectorXd& { return f; });
    plant_.sample(x_);
    const double tn = (k + 1) * plan_.dt, angle = plant_.largest_angle();
    res_.rod.largest_angle = std::max(res_.rod.largest_angle, angle);
    if (!x_.allFinite()) return lost("simulation diverged (non-finite state) at t = " + format_number(tn));
    if (!(angle <= sp_.rod.angle_limit))
      return lost("the rod's angle passed rod.angle_limit = " + format_number(sp_.rod.angle_limit) +
                  " rad at t = " + format_number(tn));
    res_.max_abs_tau = std::max(res_.max_abs_tau, std::abs(inputs_.torque()));
    ise_.add(std::pow(rec_.tracking_error(x_), 2));
    oise_.add(std::pow(rec_.observer_error(x_), 2));
    effort_.add(std::pow(inputs_.torque(), 2));
    if ((k + 1) % plan_.every == 0 || k + 1 == plan_.steps) {
      record(tn);
      if (plant_.rod().self_intersects(plant_.state()))
        return lost("the rod meets itself at t = " + format_number(tn) +
                        " (a backbone that crosses itself is outside the model; rod.angle_limit stops a run "
                        "before it)",
                    Status::failed);
    }
    return "";
  }
  // The integrals into the result.
  void finish() {
    res_.steps = plan_.steps;
    res_.ise = ise_.value();
    res_.effort = effort_.value();
    res_.observer_ise = oise_.value();
  }

 private:
  std::string lost(const std::string& why, Status status = Status::diverged) {
    res_.status = status;
    res_.message = why;
    return why;
  }
  void record(double t) {
    RodRecord& rr = res_.rod;
    const std::size_t shapes = res_.shapes.size();
    rec_.record(t, x_, inputs_.torque());
    rr.energy.push_back(plant_.rod().energy(plant_.state()));
    rr.tension_a.push_back(plant_.input().cable_a);
    rr.tension_b.push_back(plant_.input().cable_b);
    if (res_.shapes.size() == shapes) return;
    std::vector<double> nodes;
    for (int i = 0; i <= plant_.rod().elements(); ++i)
      for (int c = 0; c < 2; ++c) nodes.push_back(plant_.state().u(Rod::x_index(i) + c));
    rr.backbones.emplace_back(t, std::move(nodes));
  }

  const ClosedLoop& loop_;
  const SegmentSpec& sp_;
  const StepPlan& plan_;
  SimulationResult& res_;
  RodPlant plant_;
  std::unique_ptr<TimeStepper> observer_;
  RodInputs inputs_;
  Eigen::VectorXd x_;
  Recorder rec_;
  RunningIntegral ise_{1.0, 0.0}, oise_{1.0, 0.0}, effort_{1.0, 0.0};
  double next_sample_ = 0.0;
  long long samples_ = 0;  // the samples taken since t = 0 (the next is due at samples_ T)
};

}  // namespace

SimulationResult simulate_on_rod(const ClosedLoop& loop, const SimulationOptions& o) {
  const auto t0 = Clock::now();
  const StepPlan plan = plan_steps(o);
  SimulationResult res;
  res.scheme = TimeScheme::crank_nicolson;
  res.scheme_reason =
      "the plant is the rod: the rod by its energy-conserving midpoint step, the observer by "
      "Crank-Nicolson, the sensors and the torque held over each step";
  RodRun run(loop, o, plan, res);
  if (!run.observer().ok()) {
    res.status = run.observer().status();
    res.message = run.observer().message();
    return res;
  }
  run.start();
  for (long long k = 0; k < plan.steps; ++k) {
    if (o.stop && k % 64 == 0 && o.stop()) {
      res.status = Status::failed;
      res.message =
          "stopped at t = " + format_number(k * plan.dt) + " of " + format_number(o.t_end) + " (time limit)";
      return res;
    }
    if (!run.advance(k).empty()) {
      res.wall_time_s = seconds_since(t0);
      return res;
    }
  }
  run.finish();
  series_metrics(loop, o.t_end, res);
  res.status = all_finite(res) ? Status::success : Status::diverged;
  if (!res.ok()) res.message = "simulation diverged: its costs or metrics are not finite";
  res.wall_time_s = seconds_since(t0);
  return res;
}

}  // namespace hyperarm::detail
