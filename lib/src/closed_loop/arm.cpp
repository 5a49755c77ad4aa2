// The closed loop stepped from outside (arm.hpp): each segment's plant + observer with the sensors
// and the torque held over a sample period, Crank–Nicolson on dt inside it.
#include "hyperarm/arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "closed_loop/plant_rows.hpp"
#include "rod/rod_plant.hpp"

namespace hyperarm {

void ArmOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (dt > 0.0) {
    const double r = sample_period / dt;
    if (!(r >= 1.0 - 1e-9) || std::abs(r - std::round(r)) > 1e-9 * r)
      throw FieldError(
          field_name(prefix, "sample_period"),
          "must be a whole number of steps dt = " + format_number(dt) + ", got T / dt = " + format_number(r));
  }
}

// A segment: its design and factored stepper, shared by the copies of an arm (VectorArmEnv's arms
// read one copy of the matrices), and its own state, forcing, noise and stepper work space.
struct ArmSimulation::Segment {
  explicit Segment(const SegmentSpec& spec) : loop(std::make_shared<const ClosedLoop>(spec)) {}
  explicit Segment(std::shared_ptr<const ClosedLoop> l) : loop(std::move(l)) {}
  std::shared_ptr<const ClosedLoop> loop;
  std::unique_ptr<TimeStepper> stepper;
  std::unique_ptr<detail::RodPlant> rod;  // the plant as the rod (spec.rod.model = rod), else null
  std::string lost;                       // why the rod's period failed ("" when it did not)
  Eigen::VectorXd x, f;
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
  [[nodiscard]] double noise() {
    const double s = loop->spec().sensors.noise;
    return s > 0.0 ? s * gauss(rng) : 0.0;
  }
  // The stepper, and the rod when the plant is one (the observer's rows stepped, the rod beside).
  void build_plant(const PlantCoefficients& truth, double dt) {
    rod.reset();
    if (loop->spec().rod.model == PlantModel::rod) rod = std::make_unique<detail::RodPlant>(*loop, truth);
    stepper = make_stepper(Stepper::crank_nicolson, rod ? rod->observer_matrix() : loop->open_matrix(), dt);
  }
  // One step of the design model's plant from t (the sine-Gordon plant's load iterated).
  void advance(double t) {
    if (!loop->nonlinear()) {
      stepper->step(t, x, [this](double) -> const Eigen::VectorXd& { return f; });
    } else if (!detail::load_step(*stepper, *loop, t, f, x) && lost.empty()) {
      lost = "the sine-Gordon load's iteration did not converge at t = " + format_number(t);
    }
  }
  // One period on the rod from t0: the observer's steps and the rod's, then the rod's sample in x.
  void advance_rod(int substeps, double dt, double t0) {
    for (int k = 0; k < substeps && lost.empty(); ++k) {
      stepper->step(t0 + k * dt, x, [this](double) -> const Eigen::VectorXd& { return f; });
      lost = rod->advance(dt, loop->spec().rod.substeps);
    }
    rod->sample(x);
    const double limit = loop->spec().rod.angle_limit;
    if (lost.empty() && !(rod->largest_angle() <= limit))
      lost = "the rod's angle passed rod.angle_limit = " + format_number(limit) +
             " rad at t = " + format_number(rod->state().t);
  }
};

const std::shared_ptr<ArmSimulation::Segment>& ArmSimulation::part(int i) const {
  return parts_[index_in(i, parts_.size(), "segment")];
}

ArmSimulation::ArmSimulation(std::vector<SegmentSpec> segments, const ArmOptions& options)
    : options_(options) {
  options_.validate("options");
  if (segments.empty()) throw std::invalid_argument("ArmSimulation: an arm needs at least one segment");
  const double dt = step_size();
  substeps_ = static_cast<int>(std::llround(options_.sample_period / dt));
  status_ = Status::success;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string prefix = segments.size() > 1 ? "segment[" + std::to_string(i + 1) + "]" : "";
    segments[i].validate(prefix);
    auto part = std::make_shared<Segment>(segments[i]);
    if (part->loop->ok()) {
      part->build_plant(part->loop->spec().true_plant.value_or(part->loop->spec().plant), dt);
      if (!part->stepper->ok() && status_ == Status::success) {
        status_ = part->stepper->status();
        message_ = (prefix.empty() ? "" : prefix + ": ") + part->stepper->message();
      }
    } else if (status_ == Status::success) {
      status_ = part->loop->status();
      message_ = (prefix.empty() ? "" : prefix + ": ") + part->loop->message();
    }
    parts_.push_back(std::move(part));
  }
  readings_.resize(parts_.size());
  applied_.assign(parts_.size(), 0.0);
  built_ = ok();
}

ArmSimulation::ArmSimulation(const ArmSimulation& other)
    : options_(other.options_),
      readings_(other.readings_),
      applied_(other.applied_),
      status_(other.status_),
      message_(other.message_),
      periods_(other.periods_),
      substeps_(other.substeps_),
      started_(other.started_),
      built_(other.built_) {
  for (const auto& p : other.parts_) {
    auto part = std::make_shared<Segment>(p->loop);
    if (p->stepper) part->stepper = p->stepper->clone();  // the factorisation shared
    if (p->rod) part->rod = std::make_unique<detail::RodPlant>(*p->rod);
    part->x = p->x;
    part->rng = p->rng;
    part->gauss = p->gauss;
    parts_.push_back(std::move(part));
  }
}

void ArmSimulation::set_truth(int i, const PlantCoefficients& truth) {
  if (!built_) throw std::logic_error("ArmSimulation::set_truth: the arm was not built: " + message_);
  Segment& s = *part(i);
  Segment next(std::make_shared<const ClosedLoop>(s.loop->with_truth(truth)));
  next.build_plant(truth, step_size());
  if (!next.stepper->ok())
    throw std::runtime_error("ArmSimulation::set_truth: segment " + std::to_string(i + 1) + ": " +
                             next.stepper->message());
  s.loop = std::move(next.loop);
  s.stepper = std::move(next.stepper);
  s.rod = std::move(next.rod);
  started_ = false;
}

double ArmSimulation::time() const { return static_cast<double>(periods_) * substeps_ * step_size(); }

const ClosedLoop& ArmSimulation::loop(int i) const { return *part(i)->loop; }

void ArmSimulation::reset(unsigned long long seed) { reset(seed, {}); }

void ArmSimulation::reset(unsigned long long seed, const std::vector<std::vector<double>>& q0) {
  if (!built_) throw std::logic_error("ArmSimulation::reset: the arm was not built: " + message_);
  if (!q0.empty() && q0.size() != parts_.size())
    throw std::invalid_argument("ArmSimulation::reset: q0 has " + std::to_string(q0.size()) +
                                " profiles for " + std::to_string(parts_.size()) + " segments");
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    Segment& s = *parts_[i];
    s.x = s.loop->initial_state();
    if (!q0.empty()) {
      const int n = s.loop->nodes();
      if (static_cast<int>(q0[i].size()) != n)
        throw std::invalid_argument("ArmSimulation::reset: q0[" + std::to_string(i) + "] has " +
                                    std::to_string(q0[i].size()) + " values for " + std::to_string(n) +
                                    " nodes");
      for (int j = 0; j < n; ++j) {
        if (!std::isfinite(q0[i][j]))
          throw std::invalid_argument("ArmSimulation::reset: q0[" + std::to_string(i) + "] is not finite");
        s.x(s.loop->layout().q() + j) = q0[i][j];
        s.x(s.loop->layout().v() + j) = 0.0;
      }
    }
    if (s.rod) {
      if (q0.empty())
        s.rod->reset(s.loop->spec().initial_shape);
      else
        s.rod->reset(q0[i]);
      s.rod->sample(s.x);
      s.lost.clear();
    }
    std::seed_seq seq{static_cast<unsigned>(seed & 0xffffffffu), static_cast<unsigned>(seed >> 32),
                      static_cast<unsigned>(i)};
    s.rng.seed(seq);
    s.gauss.reset();
  }
  periods_ = 0;
  started_ = true;
  status_ = Status::success;
  message_.clear();
  std::fill(applied_.begin(), applied_.end(), 0.0);
  read_sensors();
}

void ArmSimulation::read_sensors() {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    Segment& s = *parts_[i];
    const StateLayout L = s.loop->layout();
    const int N = s.loop->nodes() - 1;
    const double n0 = s.noise();
    const double nl = s.noise();
    if (s.rod) {
      const SegmentReading r = s.rod->reading();
      readings_[i] = {r.y0 + n0, r.yl + nl, r.yl_rate};
    } else {
      readings_[i] = {s.x(L.q()) + n0, s.x(L.q() + N) + nl, s.x(L.v() + N)};
    }
  }
}

void ArmSimulation::require_ready() const {
  if (!started_) throw std::logic_error("ArmSimulation: call reset() first");
  if (status_ == Status::diverged) throw std::logic_error("ArmSimulation: " + message_ + "; call reset()");
  if (!ok()) throw std::logic_error("ArmSimulation: the arm was not built: " + message_);
}

std::vector<double> ArmSimulation::builtin_torques() const {
  require_ready();
  std::vector<double> tau(parts_.size());
  for (std::size_t i = 0; i < parts_.size(); ++i)
    tau[i] = parts_[i]->loop->law_torque(parts_[i]->x, readings_[i].y0, readings_[i].yl);
  return tau;
}

LawReading ArmSimulation::reading(int i) const {
  require_ready();
  const Segment& s = *part(i);
  return LawReading::of(time(), readings_[static_cast<std::size_t>(i)], s.x, s.loop->nodes());
}

void ArmSimulation::step(std::span<const double> tau) {
  check_torques(tau);
  hold(tau);
  const double t0 = time();
  const double dt = step_size();
  for (auto& part : parts_) {
    Segment& s = *part;
    if (s.rod) {
      s.advance_rod(substeps_, dt, t0);
      continue;
    }
    for (int k = 0; k < substeps_; ++k) s.advance(t0 + k * dt);
  }
  end_period();
}

void ArmSimulation::step(std::span<ArmSimulation* const> arms,
                         std::span<const std::span<const double>> taus) {
  if (arms.size() != taus.size())
    throw std::invalid_argument("ArmSimulation::step: " + std::to_string(taus.size()) +
                                " torque vectors for " + std::to_string(arms.size()) + " arms");
  for (std::size_t k = 0; k < arms.size(); ++k) arms[k]->check_torques(taus[k]);
  for (std::size_t k = 0; k < arms.size(); ++k) arms[k]->hold(taus[k]);
  // Segment i of consecutive arms that step the same system with the same substeps, together.
  std::vector<Eigen::VectorXd*> xs;
  std::vector<const Eigen::VectorXd*> fs;
  std::size_t most = 0;
  for (const ArmSimulation* a : arms) most = std::max(most, a->parts_.size());
  for (std::size_t i = 0; i < most; ++i) {
    for (std::size_t first = 0; first < arms.size();) {
      const ArmSimulation& a = *arms[first];
      if (i >= a.parts_.size() || a.parts_[i]->rod || a.parts_[i]->loop->nonlinear()) {  // stepped alone
        if (i < a.parts_.size() && a.parts_[i]->rod)
          a.parts_[i]->advance_rod(a.substeps_, a.step_size(), a.time());
        else if (i < a.parts_.size())
          for (int s = 0; s < a.substeps_; ++s) a.parts_[i]->advance(a.time() + s * a.step_size());
        ++first;
        continue;
      }
      TimeStepper& stepper = *a.parts_[i]->stepper;
      xs.clear(), fs.clear();
      std::size_t last = first;
      for (; last < arms.size(); ++last) {
        const ArmSimulation& b = *arms[last];
        if (i >= b.parts_.size() || b.parts_[i]->rod || b.parts_[i]->loop->nonlinear() ||
            b.substeps_ != a.substeps_ ||
            !stepper.same_system(*b.parts_[i]->stepper))
          break;
        xs.push_back(&b.parts_[i]->x);
        fs.push_back(&b.parts_[i]->f);
      }
      for (int s = 0; s < a.substeps_; ++s) stepper.step_held(xs, fs);
      first = last;
    }
  }
  for (ArmSimulation* a : arms) a->end_period();
}

void ArmSimulation::check_torques(std::span<const double> tau) const {
  require_ready();
  if (tau.size() != parts_.size())
    throw std::invalid_argument("ArmSimulation::step: tau has " + std::to_string(tau.size()) +
                                " values for " + std::to_string(parts_.size()) + " segments");
  for (std::size_t i = 0; i < tau.size(); ++i)
    if (!std::isfinite(tau[i]))
      throw std::invalid_argument("ArmSimulation::step: tau[" + std::to_string(i) +
                                  "] = " + format_number(tau[i]) + " is not finite");
}

void ArmSimulation::hold(std::span<const double> tau) {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    Segment& s = *parts_[i];
    const ClosedLoop& loop = *s.loop;
    applied_[i] = std::clamp(tau[i], -loop.spec().tau_max, loop.spec().tau_max);
    if (s.rod) {
      s.rod->set_torque(applied_[i]);
      s.f = s.rod->observer_forcing(readings_[i].y0, readings_[i].yl, applied_[i]);
      continue;
    }
    s.f = loop.input_y().col(0) * readings_[i].y0 + loop.input_y().col(1) * readings_[i].yl +
          loop.input_tau() * applied_[i] + loop.bias();
  }
}

void ArmSimulation::end_period() {
  for (std::size_t i = 0; i < parts_.size(); ++i)
    if (status_ == Status::success && !parts_[i]->lost.empty()) {
      status_ = Status::diverged;
      message_ = "segment " + std::to_string(i + 1) + ": " + parts_[i]->lost;
    } else if (status_ == Status::success && !parts_[i]->x.allFinite()) {
      status_ = Status::diverged;
      message_ = "segment " + std::to_string(i + 1) +
                 " diverged (non-finite state) at t = " + format_number(time() + options_.sample_period);
    }
  ++periods_;
  if (status_ == Status::success) read_sensors();
}

namespace {
std::vector<double> block(const Eigen::VectorXd& x, int offset, int n) {
  return {x.data() + offset, x.data() + offset + n};
}
}  // namespace

const Eigen::VectorXd& ArmSimulation::full_state(int i) const {
  require_ready();
  return part(i)->x;
}
std::vector<double> ArmSimulation::state(int i) const {
  const auto& s = *part(i);
  return block(full_state(i), s.loop->layout().q(), s.loop->nodes());
}
std::vector<double> ArmSimulation::velocity(int i) const {
  const auto& s = *part(i);
  return block(full_state(i), s.loop->layout().v(), s.loop->nodes());
}
std::vector<double> ArmSimulation::estimate(int i) const {
  const auto& s = *part(i);
  return block(full_state(i), s.loop->layout().q_hat(), s.loop->nodes());
}
std::vector<double> ArmSimulation::reference(int i) const {
  const auto& r = part(i)->loop->reference();
  return {r.data(), r.data() + r.size()};
}

}  // namespace hyperarm
