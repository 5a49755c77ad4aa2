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

namespace hyperarm::detail {
namespace {

// The rod's angle and its rate at the grid's nodes: linear through theta(0), the elements' middles
// and theta(l) (second order, as the rod's own end angles).
class RodSampler {
 public:
  RodSampler(const Rod& rod, const std::vector<double>& s) : rod_(rod) {
    const int N = rod.elements();
    const double h = rod.h(), l = rod.parameters().l;
    for (double sj : s) {
      // Points 0, h/2, 3h/2, ..., l - h/2, l: point k + 1 is element k's middle.
      const double k = std::clamp(sj / h + 0.5, 0.0, static_cast<double>(N + 1));
      int lo = std::min(static_cast<int>(std::floor(k)), N);
      const double left = lo == 0 ? 0.0 : (lo - 0.5) * h, right = lo == N ? l : (lo + 0.5) * h;
      lower_.push_back(lo);
      weight_.push_back(std::clamp((sj - left) / (right - left), 0.0, 1.0));
    }
  }
  // Writes the angles to q[j] and the rates to v[j].
  void operator()(const RodState& x, const RodInput& input, double* q, double* v) const {
    const int N = rod_.elements();
    const auto angle = [&](int k) {
      if (k == 0) return rod_.base_angle(x);
      if (k == N + 1) return rod_.tip_angle(x, input);
      return x.u(Rod::angle_index(k - 1));
    };
    const bool clamped = rod_.parameters().base == RodBase::clamped;
    const auto rate = [&](int k) {
      if (k == 0) return clamped ? 0.0 : x.v(Rod::angle_index(0));
      return x.v(Rod::angle_index(std::min(k, N) - 1));
    };
    for (std::size_t j = 0; j < lower_.size(); ++j) {
      const int k = lower_[j];
      const double w = weight_[j];
      q[j] = (1.0 - w) * angle(k) + w * angle(k + 1);
      v[j] = (1.0 - w) * rate(k) + w * rate(k + 1);
    }
  }

 private:
  const Rod& rod_;
  std::vector<int> lower_;
  std::vector<double> weight_;
};

// The open loop's observer rows alone (the plant's rows emptied: the plant's block then stays as
// the rod's sample put it over a step, which the observer's rows read as held).
SparseMatrix observer_rows(const ClosedLoop& loop) {
  const SparseMatrix& M = loop.open_matrix();
  const StateLayout L = loop.layout();
  const auto plant = [&L](Eigen::Index r) { return r < L.q_hat() || (r >= L.v() && r < L.v_hat()); };
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < M.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(M, k); it; ++it)
      if (!plant(it.row()))
        t.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
  SparseMatrix A(M.rows(), M.cols());
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// The largest |angle| of the rod's elements.
double largest_angle(const Rod& rod, const RodState& x) {
  double m = 0.0;
  for (int e = 0; e < rod.elements(); ++e) m = std::max(m, std::abs(x.u(Rod::angle_index(e))));
  return m;
}

// The sensors, the law and the actuator of the rod's loop: a sample reads the rod's ends (with the
// sensors' noise), evaluates the law and turns its torque into the rod's input.
class RodInputs {
 public:
  RodInputs(const ClosedLoop& loop, const Rod& rod, const SimulationOptions& o)
      : loop_(loop), rod_(rod), law_(o.law), rng_(loop.spec().sensors.seed) {
    const StateLayout L = loop.layout();
    By_ = loop.input_y();
    Btau_ = loop.input_tau();
    for (Eigen::Index r = 0; r < By_.rows(); ++r)
      if (r < L.q_hat() || (r >= L.v() && r < L.v_hat())) By_.row(r).setZero(), Btau_(r) = 0.0;
  }
  // The sample at t: readings of the rod `rx` (x holds its sampled plant block), the law's torque,
  // the input; the record's cable counts.
  void sample(double t, const RodState& rx, const Eigen::VectorXd& x, RodRecord& rec) {
    const SegmentSpec& sp = loop_.spec();
    const double y0 = rod_.base_angle(rx) + noise(), yl = rod_.tip_angle(rx, input_) + noise();
    const double rate = rx.v(Rod::angle_index(rod_.elements() - 1));
    if (law_) {
      const double tau = law_(LawReading::of(t, {y0, yl, rate}, x, loop_.nodes()));
      if (!std::isfinite(tau))
        throw std::invalid_argument("the law of one's own returned " + format_number(tau) +
                                    " at t = " + format_number(t) + " (a torque must be finite)");
      tau_ = std::clamp(tau, -sp.tau_max, sp.tau_max);
    } else {
      tau_ = loop_.law_torque(x, y0, yl);
    }
    if (sp.rod.actuator == RodActuator::cables) {
      const CableTensions c = allocate_cables(rod_.parameters(), tau_);
      input_ = RodInput(0.0, c.a, c.b);
      if (c.slack && rec.slack_samples++ == 0) rec.first_slack = t;
      if (c.saturated && rec.saturated_samples++ == 0) rec.first_saturated = t;
    } else {
      input_ = RodInput(tau_);
    }
    f_ = By_.col(0) * y0 + By_.col(1) * yl + Btau_ * tau_;
  }
  [[nodiscard]] double torque() const { return tau_; }
  [[nodiscard]] const RodInput& input() const { return input_; }
  [[nodiscard]] const Eigen::VectorXd& forcing() const { return f_; }

 private:
  double noise() {
    const double s = loop_.spec().sensors.noise;
    return s > 0.0 ? s * gauss_(rng_) : 0.0;
  }
  const ClosedLoop& loop_;
  const Rod& rod_;
  UserLaw law_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Eigen::MatrixXd By_;
  Eigen::VectorXd Btau_, f_;
  RodInput input_;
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
        rod_(rod_parameters(sp_.true_plant ? *sp_.true_plant : sp_.plant, sp_.rod)),
        stepper_(rod_),
        rx_(rod_.from_angles(sp_.initial_shape ? sp_.initial_shape : [](double) { return 0.0; })),
        observer_(make_stepper(Stepper::crank_nicolson, observer_rows(loop), plan.dt)),
        sample_plant_(rod_, loop.grid()),
        inputs_(loop, rod_, o),
        x_(loop.initial_state()),
        rec_(loop, o, plan.dt, res) {}
  [[nodiscard]] const TimeStepper& observer() const { return *observer_; }

  // The first sample and record.
  void start() {
    next_sample_ = sp_.sensors.sample_period;
    sample_plant_(rx_, RodInput{}, x_.data() + L().q(), x_.data() + L().v());
    inputs_.sample(0.0, rx_, x_, res_.rod);
    record(0.0);
    res_.max_abs_tau = std::abs(inputs_.torque());
    ise_ = RunningIntegral(plan_.dt, std::pow(rec_.tracking_error(x_), 2));
    oise_ = RunningIntegral(plan_.dt, std::pow(rec_.observer_error(x_), 2));
    effort_ = RunningIntegral(plan_.dt, std::pow(inputs_.torque(), 2));
  }
  // Step k (from t = k dt): a sample when one is due, the rod's steps, the observer's; the failure's
  // message (res's status set) or "".
  std::string advance(long long k) {
    const double t = k * plan_.dt, period = sp_.sensors.sample_period, eps = 1e-12 * plan_.dt;
    if (k > 0 && (period == 0.0 || t + eps >= next_sample_)) {
      inputs_.sample(t, rx_, x_, res_.rod);
      if (period > 0.0)
        while (next_sample_ <= t + eps) next_sample_ += period;
    }
    for (int i = 0; i < sp_.rod.substeps; ++i) {
      const RodStepResult s = stepper_.step(rx_, plan_.dt / sp_.rod.substeps, inputs_.input());
      if (!s.ok()) return lost("the rod's step failed at t = " + format_number(rx_.t) + ": " + s.message);
    }
    const Eigen::VectorXd& f = inputs_.forcing();
    observer_->step(t, x_, [&f](double) -> const Eigen::VectorXd& { return f; });
    sample_plant_(rx_, inputs_.input(), x_.data() + L().q(), x_.data() + L().v());
    const double tn = (k + 1) * plan_.dt, angle = largest_angle(rod_, rx_);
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
      if (rod_.self_intersects(rx_))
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
  [[nodiscard]] StateLayout L() const { return loop_.layout(); }
  std::string lost(const std::string& why, Status status = Status::diverged) {
    res_.status = status;
    res_.message = why;
    return why;
  }
  void record(double t) {
    RodRecord& rr = res_.rod;
    const std::size_t shapes = res_.shapes.size();
    rec_.record(t, x_, inputs_.torque());
    rr.energy.push_back(rod_.energy(rx_));
    rr.tension_a.push_back(inputs_.input().cable_a);
    rr.tension_b.push_back(inputs_.input().cable_b);
    if (res_.shapes.size() == shapes) return;
    std::vector<double> nodes;
    for (int i = 0; i <= rod_.elements(); ++i)
      for (int c = 0; c < 2; ++c) nodes.push_back(rx_.u(Rod::x_index(i) + c));
    rr.backbones.emplace_back(t, std::move(nodes));
  }

  const ClosedLoop& loop_;
  const SegmentSpec& sp_;
  const StepPlan& plan_;
  SimulationResult& res_;
  Rod rod_;
  RodStepper stepper_;
  RodState rx_;
  std::unique_ptr<TimeStepper> observer_;
  RodSampler sample_plant_;
  RodInputs inputs_;
  Eigen::VectorXd x_;
  Recorder rec_;
  RunningIntegral ise_{1.0, 0.0}, oise_{1.0, 0.0}, effort_{1.0, 0.0};
  double next_sample_ = 0.0;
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
