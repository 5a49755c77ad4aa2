/// @file
/// hyperarm/environment.hpp — the arm as an environment for learned policies and laws of one's
/// own: ArmEnv (one arm: reset, step, observation, reward, episode) and VectorArmEnv (independent
/// arms stepped together on threads). The Python environments hyperarm.ArmEnv and VectorArmEnv
/// (gymnasium API) are these.
///
/// An episode starts at the arm's initial state (ArmSimulation::reset) with, under domain
/// randomisation, a true plant drawn for the episode: each coefficient a, b, c, d of every
/// segment's model scaled by 1 + U(-r, r). An action is one torque per segment, clipped to
/// EnvOptions::torque_limit and held for one sample period. The reward of a period is the tuning
/// objective's terms, -(w_t sum_i ||q_i - q^r_i||^2 + w_e sum_i tau_i^2) T, with the norm of each
/// segment's grid (its quadrature) at the end of the period (or, with Reward::tip, the tip's
/// error (q_i(l) - q^r_i(l))^2 in place of the norm). An episode is truncated after
/// episode_steps periods and terminated when the state diverges or max |q| exceeds max_angle (when
/// one is set).
/// Everything an episode draws comes from the seed of reset(): the same seed gives the same
/// episode, and VectorArmEnv's environment k is ArmEnv reset with seed + k, on any thread count.
///
/// Example (examples/headers/environment.cpp, compiled and run by the tests):
/// @code
///   hyperarm::EnvOptions o;
///   o.observe = hyperarm::Observe::estimate;
///   o.episode_steps = 1500;
///   hyperarm::ArmEnv env({hyperarm::default_scenario()}, o);
///   std::vector<double> obs(env.observation_size());
///   env.reset(7, obs.data());
///   const hyperarm::UserLaw law = env.arm().loop(0).builtin_law();  // the backstepping law
///   double total = 0.0;
///   for (bool done = false; !done;) {
///     const double tau = std::clamp(law(env.arm().reading(0)), -5.0, 5.0);  // saturated, one's own
///     const hyperarm::EnvStep r = env.step(&tau, obs.data());
///     total += r.reward;
///     done = r.terminated || r.truncated;
///   }
/// @endcode
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <random>
#include <string>
#include <vector>

#include "hyperarm/arm.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/names.hpp"
#include "hyperarm/parallel.hpp"

namespace hyperarm {

/// What an environment observes of each segment (segments one after the other):
/// sensors = (y0, yl) and the tip rate dy_l/dt when the segment's observer injects it
/// (observer.damping > 0); estimate = the sensors, then the observer's q^ and q^_t at the nodes;
/// state = the true q and q_t at the nodes (for full-state policies; a real arm has no such reading).
enum class Observe { sensors, estimate, state };
/// The names of Observe's values.
template <>
struct EnumNames<Observe> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Observe::sensors, "sensors"},
                                    std::pair{Observe::estimate, "estimate"},
                                    std::pair{Observe::state, "state"}};
};

/// The reward's tracking term: the tuning objective's ||q - q^r||^2 over the segment (tuning), or
/// the tip's error (q(l) - q^r(l))^2 alone (tip; what the tip sensor sees).
enum class Reward { tuning, tip };
/// The names of Reward's values.
template <>
struct EnumNames<Reward> {
  /// (value, name) pairs.
  static constexpr std::array table{std::pair{Reward::tuning, "tuning"}, std::pair{Reward::tip, "tip"}};
};

/// An environment's choices: observation, episode, sampling, actuator, noise, reward and the
/// domain randomisation.
struct EnvOptions {
  Observe observe = Observe::sensors;
  long long episode_steps = 500;
  double sample_period = ArmOptions{}.sample_period;
  double dt = ArmOptions{}.dt;
  double torque_limit = 20.0;  ///< the action space, and the actuator's saturation
  double sensor_noise = -1.0;
  Reward reward = Reward::tuning;
  double w_tracking = TuningWeights{}.tracking;
  double w_effort = TuningWeights{}.effort;
  double max_angle = 0.0;
  double divergence_reward = -1e6;
  double randomize_a = 0.0;
  double randomize_b = 0.0;
  double randomize_c = 0.0;
  double randomize_d = 0.0;

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<EnvOptions>& fields() {
    using S = EnvOptions;
    constexpr Range weight = Range::nonnegative(), randomize{0.0, 1.0, false, true};
    static const FieldTable<S> table = {
        field("observe", &S::observe, "", "what is observed: sensors, estimate or state").library(),
        field("episode_steps", &S::episode_steps, Range::count(1, 1e12), "", "periods per episode (then truncated)")
            .library(),
        field("sample_period", &S::sample_period, Range::positive(), "s", "T: each action is held for T").library(),
        field("dt", &S::dt, Range::nonnegative(), "s", "integration step inside a period (0 = T)").library(),
        field("torque_limit", &S::torque_limit, Range::positive(), "N m", "|tau| <= torque_limit").library(),
        field("sensor_noise", &S::sensor_noise, Range::finite(), "rad",
              "the sensors' noise (< 0: each segment's sensors.noise)")
            .library(),
        field("reward", &S::reward, "", "the reward's tracking term: tuning or tip").library(),
        field("w_tracking", &S::w_tracking, weight, "", "reward weight of ||q - q^r||^2").library(),
        field("w_effort", &S::w_effort, weight, "", "reward weight of tau^2").library(),
        field("max_angle", &S::max_angle, Range::nonnegative(), "rad",
              "terminated when max |q| exceeds it (0 = never)")
            .library(),
        field("divergence_reward", &S::divergence_reward, Range::finite(), "",
              "the reward of the period in which the state diverges")
            .library(),
        field("randomize_a", &S::randomize_a, randomize, "", "true a = a (1 + U(-r, r)) per episode").library(),
        field("randomize_b", &S::randomize_b, randomize, "", "true b = b (1 + U(-r, r)) per episode").library(),
        field("randomize_c", &S::randomize_c, randomize, "", "true c = c (1 + U(-r, r)) per episode").library(),
        field("randomize_d", &S::randomize_d, randomize, "", "true d = d (1 + U(-r, r)) per episode").library(),
    };
    return table;
  }
  static constexpr const char* type_name = "EnvOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" for a violated rule.
  void validate(const std::string& prefix = "env") const;
  /// Whether any coefficient is randomised.
  [[nodiscard]] bool randomized() const { return randomize_a + randomize_b + randomize_c + randomize_d > 0.0; }
};

/// The outcome of one ArmEnv::step.
struct EnvStep {
  double reward = 0.0;      ///< the period's reward
  bool terminated = false;  ///< diverged or beyond max_angle: the episode ended
  bool truncated = false;   ///< episode_steps periods taken
};

/// One arm as an environment (see the file's comment).
class ArmEnv {
 public:
  /// Designs every segment (ArmSimulation) with the options' sampling, saturation and noise.
  /// Throws std::invalid_argument (FieldError naming "<field>" of the options) for bad options or
  /// segments, std::runtime_error naming the segment when the design fails.
  ArmEnv(std::vector<SegmentSpec> segments, const EnvOptions& options = {});
  /// An independent copy (its own arm, generator and episode; the designs are copied, not redone).
  ArmEnv(const ArmEnv& other);
  ArmEnv& operator=(const ArmEnv& other) = delete;  ///< (copy-construct instead)

  [[nodiscard]] const EnvOptions& options() const { return options_; }  ///< the choices
  [[nodiscard]] int action_size() const { return static_cast<int>(segments_.size()); }  ///< one torque per segment
  [[nodiscard]] int observation_size() const;  ///< the length of an observation
  /// The start of each segment's block in the observation, and the size of each block
  /// (observation_layout(i) = {offset, sensors, nodes}: sensors values, then, for estimate and state,
  /// two blocks of `nodes` values).
  [[nodiscard]] std::array<int, 3> observation_layout(int segment) const;
  [[nodiscard]] const ArmSimulation& arm() const { return *arm_; }  ///< the arm of the current episode
  /// The true plant of segment i in the current episode (the model's, unless randomised).
  [[nodiscard]] const PlantCoefficients& truth(int i) const;
  [[nodiscard]] bool done() const { return done_; }  ///< the episode ended (step refuses until reset)

  /// A new episode; writes its first observation to obs[observation_size()]. With a seed the
  /// environment's generator restarts from it, without one it goes on (the next episode). q0:
  /// nodal profiles per segment (ArmSimulation::reset), empty = the scenario's initial shape.
  void reset(std::optional<std::uint64_t> seed, double* obs, const std::vector<std::vector<double>>& q0 = {});
  /// One period with action[action_size()] (clipped to the torque limit) held; writes the next
  /// observation to obs (zeros when terminated by divergence). Throws std::invalid_argument for a
  /// non-finite action (naming action[i]), std::logic_error after the episode ended.
  EnvStep step(const double* action, double* obs);
  /// Writes the current observation to obs.
  void observe(double* obs) const;

 private:
  friend class VectorArmEnv;
  [[nodiscard]] double cost(const double* tau) const;
  std::span<const double> clip(const double* action);  // the checked torques of step()
  EnvStep finish(double* obs);                         // step() once the arm has stepped

  EnvOptions options_;
  std::vector<SegmentSpec> segments_;
  std::vector<PlantCoefficients> truths_;
  std::unique_ptr<ArmSimulation> arm_;
  std::mt19937_64 rng_;
  std::vector<int> sensors_;    // values of each segment's sensor block (2 or 3)
  std::vector<double> scratch_;  // the clipped torques of step()
  bool done_ = true;
};

/// num_envs independent ArmEnv stepped together on threads (arrays with a leading num_envs axis);
/// a finished episode is reset at once (the next episode of that environment) and its last
/// observation kept in final_observation().
class VectorArmEnv {
 public:
  /// num_envs copies of ArmEnv(segments, options), stepped on `threads` threads (0 = all cores).
  /// Throws FieldError naming num_envs when the copies would need more than half of the machine's
  /// memory (measured on the first copy, before the others are made).
  VectorArmEnv(const std::vector<SegmentSpec>& segments, int num_envs, const EnvOptions& options = {},
               int threads = 0);
  [[nodiscard]] int num_envs() const { return static_cast<int>(envs_.size()); }  ///< B
  [[nodiscard]] int threads() const { return threads_; }                        ///< the threads of step()
  [[nodiscard]] const ArmEnv& env(int k) const { return *envs_[index_in(k, envs_.size(), "environment")]; }  ///< environment k
  /// Environment k reset with seed + k (or each going on without a seed); obs[B][observation_size].
  void reset(std::optional<std::uint64_t> seed, double* obs);
  /// Every environment one period: actions[B][action_size] in; obs, rewards[B], terminated[B],
  /// truncated[B] out. Environments whose episode ended are reset (obs then holds the new episode's
  /// first observation; final_observation(k) the last one).
  /// The arms of each thread step together (ArmSimulation::step of many: one pass over the shared
  /// factorisation for a block of arms; randomised plants, each with its own, arm by arm).
  void step(const double* actions, double* obs, double* rewards, bool* terminated, bool* truncated);
  /// The last observation of environment k's episode that ended in the last step().
  [[nodiscard]] const std::vector<double>& final_observation(int k) const {
    return finals_[index_in(k, finals_.size(), "environment")];
  }

 private:
  std::vector<std::unique_ptr<ArmEnv>> envs_;
  std::vector<std::vector<double>> finals_;
  int threads_ = 1;
  std::unique_ptr<ThreadTeam> team_;  // kept from step to step
};

}  // namespace hyperarm
