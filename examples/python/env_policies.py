"""Policies against the arm through the environments: the random policy, the backstepping baseline
and a random search on a linear policy over the two sensors (numpy only), with and without domain
randomisation.

    python3 examples/python/env_policies.py [--out DIR] [--iterations 60] [--set key=value ...]

Episodes are 5 s (500 periods of T = 0.01 s) from the scenario's initial shape; an episode in which
the arm bends past 10 rad (far past any real bend; the default design's transient reaches 3.3 rad)
ends with a penalty of 100. The random search is basic random search (Mania, Guy and Recht 2018,
"V1"): 8 directions, the return of the policy plus and minus each direction on the same seed, the
step scaled by the returns' spread. It runs on the default segment (plant.c = 3) and on a milder
one (plant.c = 1). On the default segment a spring at the tip alone cannot stabilise the arm (with
q_s(l) = -k q(l) the lowest mode's wavenumber stays below pi/(2l), and c = 3 > a pi^2/4;
docs/MATH.md, erratum E5), and the search finds no law on the two sensors that keeps it up: the
observer-based baseline is the way. On the milder one (c = 1 < a pi^2/4) a static law exists and
the search finds it. The baseline is also run on plants drawn per episode (a and c within
+-20 %), as a learned robust policy would be trained. Prints the returns and writes
DIR/env_policies.png.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hyperarm as ha  # noqa: E402

STEPS = 500
PENALTY = 100.0
MAX_ANGLE = 10.0  # [rad]
DIRECTIONS = 8


def returns(vec, act, seed):
    """The return of each of vec's environments over one episode under act(obs) -> actions."""
    obs, _ = vec.reset(seed=seed)
    total = np.zeros(vec.num_envs)
    alive = np.ones(vec.num_envs, dtype=bool)
    for _ in range(STEPS):
        obs, reward, terminated, truncated, _ = vec.step(act(obs))
        total += np.where(alive, reward, 0.0)
        total -= np.where(alive & terminated, PENALTY, 0.0)
        alive &= ~(terminated | truncated)
        if not alive.any():
            break
    return total


def linear(thetas, m):
    """Actions of the linear policies tau = theta[:m] . obs + theta[m], one per environment."""
    return lambda obs: (np.einsum("bi,bi->b", obs, thetas[:, :m]) + thetas[:, m])[:, None]


def random_search(scenario, iterations, seed=0, step=0.5, noise=0.5):
    """Basic random search on a linear policy over the sensors; the return of the current policy
    (mean over 8 episodes of other seeds) after each iteration."""
    kw = dict(observe="sensors", episode_steps=STEPS, max_angle=MAX_ANGLE)
    vec = ha.VectorArmEnv(scenario, num_envs=2 * DIRECTIONS, **kw)
    probe = ha.VectorArmEnv(scenario, num_envs=8, **kw)
    m = vec.single_observation_space.shape[0]
    rng = np.random.default_rng(seed)
    theta = np.zeros(m + 1)
    history = []
    for it in range(iterations):
        delta = rng.normal(size=(DIRECTIONS, m + 1))
        thetas = np.concatenate([theta + noise * delta, theta - noise * delta])
        r = returns(vec, linear(thetas, m), seed=1000 * it)
        plus, minus = r[:DIRECTIONS], r[DIRECTIONS:]
        theta = theta + step / (DIRECTIONS * (np.std(r) + 1e-12)) * ((plus - minus)[:, None] * delta).sum(axis=0)
        history.append(returns(probe, linear(np.tile(theta, (8, 1)), m), seed=10**6 + it).mean())
    return np.array(history), theta


def baseline(scenario, episodes=32, randomize=None):
    vec = ha.VectorArmEnv(scenario, num_envs=episodes, observe="estimate", episode_steps=STEPS, max_angle=MAX_ANGLE,
                          randomize=randomize)
    return returns(vec, vec.backstepping_policy(), seed=7)


def random_policy(scenario, episodes=32):
    vec = ha.VectorArmEnv(scenario, num_envs=episodes, observe="sensors", episode_steps=STEPS, max_angle=MAX_ANGLE)
    rng = np.random.default_rng(3)
    lim = vec.torque_limit
    return returns(vec, lambda obs: rng.uniform(-lim, lim, size=(vec.num_envs, 1)), seed=11)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="hyperarm-python-out")
    ap.add_argument("--iterations", type=int, default=60)
    ap.add_argument("--set", action="append", default=[], help="key=value, as on the command line")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    segments = {"default segment (c = 3)": ha.load_config(None, ["simulation.N=32", *args.set]),
                "milder segment (c = 1)": ha.load_config(None, ["simulation.N=32", "plant.c=1", *args.set])}
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    print("returns over %d-period episodes (mean over episodes; a fall past 10 rad costs %g):" % (STEPS, PENALTY))
    for (name, sc), colour in zip(segments.items(), ("C0", "C1")):
        history, theta = random_search(sc, args.iterations)
        base = baseline(sc).mean()
        rand = random_policy(sc).mean()
        print("  %-24s random %9.3f   backstepping %8.4f   random search: first %9.3f, last %8.4f, "
              "policy tau = %.3g + %.3g y0 + %.3g yl"
              % (name, rand, base, history[0], history[-1], theta[-1], theta[0], theta[1]))
        left.plot(np.arange(1, len(history) + 1), -history, color=colour, label="random search, " + name)
        left.axhline(-base, color=colour, ls="--", lw=1, label="backstepping, " + name)
        left.axhline(-rand, color=colour, ls=":", lw=1, label="random policy, " + name)
    left.set_yscale("log")
    left.set_xlabel("iteration of the random search")
    left.set_ylabel("cost = -return (log)")
    left.set_title("linear policies on the two sensors")
    left.legend(fontsize=7)
    sc = segments["default segment (c = 3)"]
    nominal = baseline(sc)
    randomized = baseline(sc, randomize={"a": 0.2, "c": 0.2})
    print("  backstepping on the default segment over 32 episodes: nominal plant %.4f (spread %.2g), "
          "a and c drawn within +-20 %%: %.4f (worst %.4f)"
          % (nominal.mean(), nominal.std(), randomized.mean(), randomized.min()))
    right.boxplot([-nominal, -randomized], labels=["nominal plant", "a, c within ±20 %"])
    right.set_yscale("log")
    right.set_ylabel("cost = -return per episode (log)")
    right.set_title("backstepping baseline, default segment, 32 episodes")
    fig.tight_layout()
    path = os.path.join(args.out, "env_policies.png")
    fig.savefig(path, dpi=110)
    print("wrote " + path)


if __name__ == "__main__":
    main()
