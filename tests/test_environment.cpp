// The arm as an environment (hyperarm/environment.hpp): observations are the arm's readings and
// states, the reward is its defining sum, episodes follow their seed on any thread count,
// VectorArmEnv is B single environments, randomised plants stay in their box, bad input is refused
// naming the argument.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <cmath>

#include "hyperarm/environment.hpp"

using namespace hyperarm;

namespace {

SegmentSpec segment(int N = 24) {
  SegmentSpec s = default_scenario();
  s.N = N;
  return s;
}

EnvOptions options(Observe observe, int steps = 40) {
  EnvOptions o;
  o.observe = observe;
  o.episode_steps = steps;
  return o;
}

// Sensors, estimate and state: the blocks hold the arm's readings, q^ and q^_t, q and q_t; the tip
// rate is observed only where the observer injects it.
TEST(Environment, ObservationsAreTheArmsReadingsAndStates) {
  SegmentSpec damped = segment();
  damped.observer.damping = 1.0;
  for (const Observe kind : {Observe::sensors, Observe::estimate, Observe::state}) {
    ArmEnv env({segment(), damped}, options(kind));
    std::vector<double> obs(env.observation_size());
    env.reset(1, obs.data());
    const double tau[2] = {0.3, -0.2};
    env.step(tau, obs.data());
    const ArmSimulation& arm = env.arm();
    for (int i = 0; i < 2; ++i) {
      const auto [offset, sensors, nodes] = env.observation_layout(i);
      EXPECT_EQ(nodes, 25);
      if (kind == Observe::state) {
        EXPECT_EQ(sensors, 0);
      } else {
        EXPECT_EQ(sensors, i == 0 ? 2 : 3);
        EXPECT_EQ(obs[offset], arm.sensors()[i].y0);
        EXPECT_EQ(obs[offset + 1], arm.sensors()[i].yl);
        if (i == 1) EXPECT_EQ(obs[offset + 2], arm.sensors()[i].yl_rate);
      }
      if (kind == Observe::sensors) continue;
      const auto q = kind == Observe::state ? arm.state(i) : arm.estimate(i);
      const Eigen::VectorXd& x = arm.full_state(i);
      const int rate = kind == Observe::state ? 2 * nodes : 3 * nodes;
      for (int j = 0; j < nodes; ++j) {
        EXPECT_EQ(obs[offset + sensors + j], q[j]);
        EXPECT_EQ(obs[offset + sensors + nodes + j], x(rate + j));
      }
    }
    const int expected = kind == Observe::sensors ? 5 : kind == Observe::estimate ? 5 + 4 * 25 : 4 * 25;
    EXPECT_EQ(env.observation_size(), expected);
  }
}

// The reward of a period is -(w_t sum_i int (q_i - q^r_i)^2 + w_e sum_i tau_i^2) T at its end, the
// torques clipped to the limit; truncation after episode_steps.
TEST(Environment, RewardIsTheTuningTermsOfThePeriod) {
  EnvOptions o = options(Observe::sensors, 5);
  o.w_tracking = 2.0;
  o.w_effort = 0.5;
  o.torque_limit = 3.0;
  ArmEnv env({segment()}, o);
  std::vector<double> obs(env.observation_size());
  env.reset(2, obs.data());
  for (int k = 1; k <= 5; ++k) {
    const double action = 10.0 * (k % 2 ? 1 : -1);  // beyond the limit
    const EnvStep r = env.step(&action, obs.data());
    const ClosedLoop& loop = env.arm().loop(0);
    const auto q = env.arm().state(0);
    double e = 0.0;  // the trapezoid rule of the finite-difference grid
    const double h = loop.spec().plant.l / loop.spec().N;
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double d = q[j] - loop.reference()(static_cast<Eigen::Index>(j));
      e += (j == 0 || j + 1 == q.size() ? 0.5 : 1.0) * h * d * d;
    }
    EXPECT_EQ(env.arm().applied_torques()[0], std::copysign(3.0, action));
    EXPECT_NEAR(r.reward, -(2.0 * e + 0.5 * 9.0) * 0.01, 1e-14);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, k == 5);
  }
  const double zero = 0.0;
  EXPECT_THROW(env.step(&zero, obs.data()), std::logic_error);  // after the end
}

// The same seed gives the same episode (noise and randomised plant); another seed another one;
// without a seed the next episode differs from the first.
TEST(Environment, EpisodesFollowTheirSeed) {
  SegmentSpec noisy = segment();
  noisy.sensors.noise = 1e-3;
  EnvOptions o = options(Observe::sensors, 30);
  o.randomize_a = 0.2;
  o.randomize_c = 0.1;
  auto episode = [&](ArmEnv& env, std::optional<std::uint64_t> seed) {
    std::vector<double> obs(env.observation_size()), all;
    env.reset(seed, obs.data());
    all.insert(all.end(), obs.begin(), obs.end());
    for (bool done = false; !done;) {
      const double tau = env.arm().builtin_torques()[0];
      const EnvStep r = env.step(&tau, obs.data());
      all.insert(all.end(), obs.begin(), obs.end());
      all.push_back(r.reward);
      done = r.terminated || r.truncated;
    }
    return all;
  };
  ArmEnv a({noisy}, o), b({noisy}, o);
  const auto first = episode(a, 5);
  const double a_truth = a.truth(0).a;
  EXPECT_EQ(first, episode(b, 5));
  EXPECT_EQ(b.truth(0).a, a_truth);
  EXPECT_NE(first, episode(b, 6));
  EXPECT_NE(first, episode(a, std::nullopt));
  EXPECT_NE(a.truth(0).a, a_truth);
  // The drawn plants stay in their box, b and d untouched.
  for (int k = 0; k < 50; ++k) {
    episode(a, std::nullopt);
    EXPECT_LE(std::abs(a.truth(0).a / noisy.plant.a - 1.0), 0.2);
    EXPECT_LE(std::abs(a.truth(0).c / noisy.plant.c - 1.0), 0.1);
    EXPECT_EQ(a.truth(0).b, noisy.plant.b);
    EXPECT_EQ(a.truth(0).d, noisy.plant.d);
  }
}

// VectorArmEnv's environment k is ArmEnv reset with seed + k, bit for bit, on one thread or two,
// through automatic resets; a diverging arm (the state overflows) terminates with the divergence
// reward.
TEST(Environment, VectorEnvIsSingleEnvsOnAnyThreadCount) {
  EnvOptions o = options(Observe::estimate, 7);
  o.randomize_a = 0.3;
  const int B = 5;
  VectorArmEnv one({segment()}, B, o, 1), two({segment()}, B, o, 2);
  EXPECT_EQ(two.threads(), 2);
  std::vector<ArmEnv> singles;
  singles.reserve(B);
  for (int k = 0; k < B; ++k) singles.emplace_back(std::vector<SegmentSpec>{segment()}, o);
  const int m = singles[0].observation_size();
  std::vector<double> obs1(B * m), obs2(B * m), single(m), rewards1(B), rewards2(B);
  bool te1[B], tr1[B], te2[B], tr2[B];
  one.reset(10, obs1.data());
  two.reset(10, obs2.data());
  for (int k = 0; k < B; ++k) {
    singles[k].reset(10 + k, single.data());
    EXPECT_TRUE(std::equal(single.begin(), single.end(), obs1.begin() + k * m));
  }
  std::mt19937_64 rng(0);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int step = 0; step < 16; ++step) {
    std::vector<double> actions(B);
    for (double& a : actions) a = u(rng);
    one.step(actions.data(), obs1.data(), rewards1.data(), te1, tr1);
    two.step(actions.data(), obs2.data(), rewards2.data(), te2, tr2);
    EXPECT_EQ(obs1, obs2);
    EXPECT_EQ(rewards1, rewards2);
    for (int k = 0; k < B; ++k) {
      const EnvStep r = singles[k].step(&actions[k], single.data());
      EXPECT_EQ(r.reward, rewards1[k]);
      EXPECT_EQ(r.truncated, tr1[k]);
      if (r.truncated) {
        EXPECT_EQ(single, one.final_observation(k));
        singles[k].reset(std::nullopt, single.data());
      }
      EXPECT_TRUE(std::equal(single.begin(), single.end(), obs1.begin() + k * m)) << "env " << k;
    }
  }
  // An arm driven to divergence (an unstable plant, no control, a huge step) terminates.
  SegmentSpec open = segment();
  open.controller.type = ControllerType::none;
  EnvOptions wild = options(Observe::sensors, 1000000);
  wild.sample_period = 2.0;
  wild.dt = 0.02;
  ArmEnv env({open}, wild);
  std::vector<double> obs(env.observation_size());
  env.reset(1, obs.data());
  EnvStep r;
  const double zero = 0.0;  // the unstable mode (growth ~1.7/s) overflows the cost (its square) first
  for (int k = 0; k < 400 && !r.terminated; ++k) {
    r = env.step(&zero, obs.data());
    ASSERT_TRUE(std::isfinite(r.reward)) << k;  // never an infinite reward: the divergence's instead
  }
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, wild.divergence_reward);
}

// max_angle terminates an episode when the arm bends past it.
TEST(Environment, MaxAngleTerminates) {
  EnvOptions o = options(Observe::state, 1000);
  o.max_angle = 0.5;
  ArmEnv env({segment()}, o);
  std::vector<double> obs(env.observation_size());
  env.reset(1, obs.data());
  const double push = 20.0;
  EnvStep r;
  int k = 0;
  for (; k < 1000 && !r.terminated; ++k) r = env.step(&push, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  double largest = 0.0;
  for (double q : env.arm().state(0)) largest = std::max(largest, std::abs(q));
  EXPECT_GT(largest, 0.5);
}

TEST(Environment, BadInput) {
  auto field_of = [](auto&& f) {
    try {
      f();
    } catch (const FieldError& e) {
      return e.field;
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of([] {
              EnvOptions o;
              o.episode_steps = 0;
              ArmEnv({segment()}, o);
            }),
            "episode_steps");
  EXPECT_EQ(field_of([] {
              EnvOptions o;
              o.randomize_c = 1.0;
              ArmEnv({segment()}, o);
            }),
            "randomize_c");
  EXPECT_EQ(field_of([] {
              EnvOptions o;
              o.dt = 0.003;
              ArmEnv({segment()}, o);
            }),
            "sample_period");
  EXPECT_EQ(field_of([] { VectorArmEnv({segment()}, 0); }), "num_envs");
  EXPECT_THROW(ArmEnv({}, EnvOptions{}), std::invalid_argument);
  ArmEnv env({segment()}, EnvOptions{});
  std::vector<double> obs(env.observation_size());
  const double nan = std::nan("");
  EXPECT_THROW(env.step(&nan, obs.data()), std::logic_error);  // before reset
  env.reset(1, obs.data());
  try {
    env.step(&nan, obs.data());
    ADD_FAILURE() << "a NaN action was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action[0]"), std::string::npos) << e.what();
  }
}

// The team behind VectorArmEnv: every region runs each task once, and a task's
// exception reaches run() after the others returned; the team goes on after it.
TEST(ThreadTeam, RegionsRunEachTaskOnce) {
  for (int size : {1, 2, 3}) {
    ThreadTeam team(size);
    std::vector<std::atomic<int>> runs(static_cast<std::size_t>(size));
    for (int region = 0; region < 500; ++region)
      team.run([&](int i) { runs[static_cast<std::size_t>(i)].fetch_add(1); });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 500);
    EXPECT_THROW(team.run([&](int i) {
      if (i == size - 1) throw std::runtime_error("task");
    }),
                 std::runtime_error);
    std::atomic<int> after{0};
    team.run([&](int) { after.fetch_add(1); });
    EXPECT_EQ(after.load(), size);
  }
  EXPECT_THROW(ThreadTeam(0), std::invalid_argument);
}

}  // namespace
