// The opening example of hyperarm/environment.hpp, compiled and run by the tests.
#include <algorithm>
#include <cmath>
#include <vector>
#include "hyperarm/environment.hpp"

int main() {
  // example begin
  hyperarm::EnvOptions o;
  o.observe = hyperarm::Observe::estimate;
  o.episode_steps = 1500;
  hyperarm::ArmEnv env({hyperarm::default_scenario()}, o);
  std::vector<double> obs(env.observation_size());
  env.reset(7, obs.data());
  const hyperarm::UserLaw law = env.arm().loop(0).builtin_law();  // the backstepping law
  double total = 0.0;
  for (bool done = false; !done;) {
    const double tau = std::clamp(law(env.arm().reading(0)), -5.0, 5.0);  // saturated, one's own
    const hyperarm::EnvStep r = env.step(&tau, obs.data());
    total += r.reward;
    done = r.terminated || r.truncated;
  }
  // example end
  // After the episode's 15 s the return is negative and finite and the tip is at the reference
  // 0.2 (within 0.05; the saturated law still regulates).
  const double tip = env.arm().state(0).back();
  return std::isfinite(total) && total < 0.0 && std::abs(tip - 0.2) < 0.05 ? 0 : 1;
}
