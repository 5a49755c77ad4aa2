// The arm as an environment (environment.hpp): episodes, observations and rewards over an
// ArmSimulation, one arm or many on threads.
#include "hyperarm/environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hyperarm/parallel.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include "core/memory.hpp"

namespace hyperarm {

void EnvOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  ArmOptions{.sample_period = sample_period, .dt = dt}.validate(prefix);
}

// ---- ArmEnv

ArmEnv::ArmEnv(std::vector<SegmentSpec> segments, const EnvOptions& options)
    : options_(options), segments_(std::move(segments)) {
  options_.validate("");
  if (segments_.empty()) throw std::invalid_argument("ArmEnv: an arm needs at least one segment");
  for (SegmentSpec& s : segments_) {
    s.tau_max = options_.torque_limit;
    if (options_.sensor_noise >= 0.0) s.sensors.noise = options_.sensor_noise;
    s.sensors.sample_period = options_.sample_period;
    truths_.push_back(s.true_plant.value_or(s.plant));
    sensors_.push_back(s.observer.damping > 0.0 ? 3 : 2);
  }
  arm_ = std::make_unique<ArmSimulation>(
      segments_, ArmOptions{.sample_period = options_.sample_period, .dt = options_.dt});
  if (!arm_->ok()) throw std::runtime_error("ArmEnv: the arm cannot be built: " + arm_->message());
}

ArmEnv::ArmEnv(const ArmEnv& o)
    : options_(o.options_),
      segments_(o.segments_),
      truths_(o.truths_),
      arm_(std::make_unique<ArmSimulation>(*o.arm_)),
      rng_(o.rng_),
      sensors_(o.sensors_),
      done_(o.done_) {}

int ArmEnv::observation_size() const {
  const auto last = observation_layout(action_size() - 1);
  return last[0] + last[1] + (options_.observe == Observe::sensors ? 0 : 2 * last[2]);
}

std::array<int, 3> ArmEnv::observation_layout(int segment) const {
  if (segment < 0 || segment >= action_size())
    throw std::out_of_range("ArmEnv::observation_layout: no segment " + std::to_string(segment));
  int offset = 0;
  std::array<int, 3> out{};
  for (int i = 0; i <= segment; ++i) {
    const int nodes = segments_[i].N + 1;
    const int sensors = options_.observe == Observe::state ? 0 : sensors_[i];
    out = {offset, sensors, nodes};
    offset += sensors + (options_.observe == Observe::sensors ? 0 : 2 * nodes);
  }
  return out;
}

const PlantCoefficients& ArmEnv::truth(int i) const { return truths_[index_in(i, truths_.size(), "segment")]; }

void ArmEnv::reset(std::optional<std::uint64_t> seed, double* obs,
                   const std::vector<std::vector<double>>& q0) {
  if (seed) {
    std::seed_seq seq{static_cast<unsigned>(*seed & 0xffffffffu), static_cast<unsigned>(*seed >> 32),
                      0x5eedu};
    rng_.seed(seq);
  }
  if (options_.randomized()) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < segments_.size(); ++i) {
      PlantCoefficients p = segments_[i].plant;
      p.a *= 1.0 + options_.randomize_a * u(rng_);
      p.b *= 1.0 + options_.randomize_b * u(rng_);
      p.c *= 1.0 + options_.randomize_c * u(rng_);
      p.d *= 1.0 + options_.randomize_d * u(rng_);
      truths_[i] = p;
      arm_->set_truth(static_cast<int>(i), p);
    }
  }
  if (options_.max_angle > 0.0)
    for (std::size_t i = 0; i < q0.size(); ++i)
      for (std::size_t j = 0; j < q0[i].size(); ++j)
        if (std::abs(q0[i][j]) > options_.max_angle)
          throw std::invalid_argument("q0[" + std::to_string(i) + "][" + std::to_string(j) + "] = " +
                                      format_number(q0[i][j]) + " is beyond max_angle = " +
                                      format_number(options_.max_angle) + " rad: the episode would end at once");
  arm_->reset(rng_(), q0);
  done_ = false;
  observe(obs);
}

void ArmEnv::observe(double* obs) const {
  for (int i = 0; i < action_size(); ++i) {
    const auto [offset, sensors, nodes] = observation_layout(i);
    const Eigen::VectorXd& x = arm_->full_state(i);
    const StateLayout L{nodes};
    double* o = obs + offset;
    if (sensors > 0) {
      const SegmentReading& y = arm_->sensors()[i];
      o[0] = y.y0;
      o[1] = y.yl;
      if (sensors == 3) o[2] = y.yl_rate;
      o += sensors;
    }
    if (options_.observe == Observe::sensors) continue;
    const bool truth = options_.observe == Observe::state;
    std::copy_n(x.data() + (truth ? L.q() : L.q_hat()), nodes, o);
    std::copy_n(x.data() + (truth ? L.v() : L.v_hat()), nodes, o + nodes);
  }
}

double ArmEnv::cost(const double* tau) const {
  double tracking = 0.0, effort = 0.0;
  for (int i = 0; i < action_size(); ++i) {
    const ClosedLoop& loop = arm_->loop(i);
    const Eigen::VectorXd& x = arm_->full_state(i);
    const std::vector<double>& w = loop.weights();
    const Eigen::VectorXd& qr = loop.reference();
    if (options_.reward == Reward::tip) {
      const int N = loop.nodes() - 1;
      tracking += (x(N) - qr(N)) * (x(N) - qr(N));
    } else {
      for (int j = 0; j < loop.nodes(); ++j) {
        const double e = x(j) - qr(j);
        tracking += w[j] * e * e;
      }
    }
    effort += tau[i] * tau[i];
  }
  return (options_.w_tracking * tracking + options_.w_effort * effort) * options_.sample_period;
}

EnvStep ArmEnv::step(const double* action, double* obs) {
  arm_->step(clip(action));
  return finish(obs);
}

std::span<const double> ArmEnv::clip(const double* action) {
  if (done_) throw std::logic_error("ArmEnv::step: the episode ended; call reset()");
  const int n = action_size();
  std::vector<double>& tau = scratch_;
  tau.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(action[i]))
      throw std::invalid_argument("action[" + std::to_string(i) + "] = " + format_number(action[i]) +
                                  " is not finite");
    tau[i] = std::clamp(action[i], -options_.torque_limit, options_.torque_limit);
  }
  return tau;
}

EnvStep ArmEnv::finish(double* obs) {
  const int n = action_size();
  EnvStep r;
  if (!arm_->ok()) {  // diverged
    r.terminated = true;
    r.reward = options_.divergence_reward;
    std::fill_n(obs, observation_size(), 0.0);
    done_ = true;
    return r;
  }
  r.reward = -cost(scratch_.data());
  if (!std::isfinite(r.reward)) {  // the state is finite but its cost overflows: diverged as well
    r.terminated = true;
    r.reward = options_.divergence_reward;
    observe(obs);
    done_ = true;
    return r;
  }
  if (options_.max_angle > 0.0)
    for (int i = 0; i < n && !r.terminated; ++i)
      r.terminated =
          arm_->full_state(i).head(arm_->loop(i).nodes()).cwiseAbs().maxCoeff() > options_.max_angle;
  r.truncated = !r.terminated && arm_->periods() >= options_.episode_steps;
  done_ = r.terminated || r.truncated;
  observe(obs);
  return r;
}

// ---- VectorArmEnv

namespace {
// The bytes the allocator has handed out (0 where it cannot say).
double heap_bytes() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
#else
  return 0.0;
#endif
}

// Refuses num_envs copies of `each` bytes beyond half of the machine's memory, before they are made.
void refuse_beyond_memory(int num_envs, double each) {
  const double budget = detail::memory_budget_bytes();
  if (!(each > 0.0) || budget <= 0.0 || each * num_envs <= budget) return;
  const auto g3 = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  throw FieldError("num_envs", "= " + std::to_string(num_envs) + ": the environments need about " +
                                   g3(each * num_envs / 1e9) + " GB (" + g3(each / 1e3) +
                                   " kB each), above half of this machine's memory (" + g3(budget / 1e9) + " GB)");
}
}  // namespace

VectorArmEnv::VectorArmEnv(const std::vector<SegmentSpec>& segments, int num_envs, const EnvOptions& options,
                           int threads) {
  if (num_envs < 1) throw FieldError("num_envs", "must be >= 1, got " + std::to_string(num_envs));
  if (threads < 0) throw FieldError("threads", "must be >= 0, got " + std::to_string(threads));
  threads_ = std::min(threads == 0 ? hardware_threads() : threads, num_envs);
  team_ = std::make_unique<ThreadTeam>(threads_);
  envs_.push_back(std::make_unique<ArmEnv>(segments, options));
  if (num_envs > 1) {
    const double before = heap_bytes();
    envs_.push_back(std::make_unique<ArmEnv>(*envs_.front()));
    refuse_beyond_memory(num_envs, heap_bytes() - before);
  }
  for (int k = 2; k < num_envs; ++k) envs_.push_back(std::make_unique<ArmEnv>(*envs_.front()));
  finals_.resize(static_cast<std::size_t>(num_envs));
}

void VectorArmEnv::reset(std::optional<std::uint64_t> seed, double* obs) {
  const std::size_t m = static_cast<std::size_t>(envs_.front()->observation_size());
  const std::size_t B = envs_.size(), T = static_cast<std::size_t>(threads_);
  team_->run([&](int c) {
    for (std::size_t k = c * B / T; k < (c + 1) * B / T; ++k)
      envs_[k]->reset(seed ? std::optional<std::uint64_t>(*seed + k) : std::nullopt, obs + k * m);
  });
}

void VectorArmEnv::step(const double* actions, double* obs, double* rewards, bool* terminated,
                        bool* truncated) {
  const std::size_t m = static_cast<std::size_t>(envs_.front()->observation_size());
  const std::size_t a = static_cast<std::size_t>(envs_.front()->action_size());
  for (std::size_t k = 0; k < envs_.size() * a; ++k)
    if (!std::isfinite(actions[k]))
      throw std::invalid_argument("actions[" + std::to_string(k / a) + ", " + std::to_string(k % a) +
                                  "] = " + format_number(actions[k]) + " is not finite");
  // Each thread a contiguous range of arms, stepped together.
  const std::size_t B = envs_.size(), T = static_cast<std::size_t>(threads_);
  team_->run([&](int c) {
    const std::size_t begin = c * B / T, end = (c + 1) * B / T;
    std::vector<ArmSimulation*> arms;
    std::vector<std::span<const double>> taus;
    for (std::size_t k = begin; k < end; ++k) {
      taus.push_back(envs_[k]->clip(actions + k * a));
      arms.push_back(envs_[k]->arm_.get());
    }
    ArmSimulation::step(arms, taus);
    for (std::size_t k = begin; k < end; ++k) {
      ArmEnv& e = *envs_[k];
      const EnvStep r = e.finish(obs + k * m);
      rewards[k] = r.reward;
      terminated[k] = r.terminated;
      truncated[k] = r.truncated;
      if (r.terminated || r.truncated) {
        finals_[k].assign(obs + k * m, obs + (k + 1) * m);
        e.reset(std::nullopt, obs + k * m);
      } else {
        finals_[k].clear();
      }
    }
  });
}

}  // namespace hyperarm
