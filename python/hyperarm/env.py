"""Environments with the gymnasium API over the stepped arm (ArmSimulation), for laws and learned
policies of one's own: ArmEnv (one arm) and VectorArmEnv (B independent arms).

    >>> import numpy as np, hyperarm as ha
    >>> env = ha.ArmEnv(ha.load_config(None, ["simulation.N=32"]), observe="sensors", episode_steps=100)
    >>> obs, info = env.reset(seed=0)
    >>> policy = env.backstepping_policy()
    >>> obs, reward, terminated, truncated, info = env.step(policy(obs))

gymnasium is not needed; when it is importable, ArmEnv is a gymnasium.Env and the id
"hyperarm/Arm-v0" is registered. The spaces are Box objects with low, high, shape, dtype, sample()
and contains().
"""
import math

import numpy as np

from . import _core

try:  # gymnasium is optional (not in Debian): without it ArmEnv is a plain class with its API
    import gymnasium as _gym

    _EnvBase = _gym.Env
except ImportError:  # pragma: no cover - depends on the environment
    _gym = None
    _EnvBase = object

OBSERVATIONS = ("sensors", "estimate", "state")


class Box:
    """A box of float64 arrays: low <= x <= high elementwise (gymnasium.spaces.Box's fields)."""

    def __init__(self, low, high, shape, dtype=np.float64, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """A uniform point of the box (finite bounds), or normal where a bound is infinite."""
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        x = self._rng.uniform(lo, hi)
        free = ~(np.isfinite(self.low) & np.isfinite(self.high))
        x[free] = self._rng.normal(size=int(free.sum()))
        return x.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return "Box(%s, %s, %s, %s)" % (self.low.min(), self.high.max(), self.shape, self.dtype)


def _draw_plant(model, ranges, rng):
    """The true plant of an episode: each coefficient of `ranges` scaled by 1 + U(-r, r)."""
    p = _core.PlantCoefficients(a=model.a, b=model.b, c=model.c, d=model.d, l=model.l)
    for name, r in ranges.items():
        setattr(p, name, getattr(model, name) * (1.0 + rng.uniform(-r, r)))
    return p


class ArmEnv(_EnvBase):
    """One arm (every segment of the scenario) as an environment.

    scenario: what hyperarm.load_config returns (grid, noise, design, reference, truth from its
        keys); None = the default scenario.
    observe: 'sensors' (y0, yl and the tip rate of each segment), 'estimate' (the sensors and the
        observer's estimate q^ at the nodes) or 'state' (the true q and q_t at the nodes).
    episode_steps: periods per episode (then truncated); sample_period: T [s] (None = the
        scenario's sensors.sample_period, or 0.01 when that is 0); dt: the integration step inside
        a period (None = T).
    torque_limit: |tau| <= limit (the action space; larger actions are saturated by the actuator);
        None = the scenario's actuator.tau_max, or 20 when that is unlimited.
    sensor_noise: standard deviation of the sensors' noise (None = the scenario's sensors.noise).
    randomize: domain randomisation, {'a': 0.2, 'c': 0.1, ...}: each episode's true plant has each
        named coefficient of the model scaled by 1 + U(-r, r), drawn from the reset's seed.
    weights: (w_t, w_e) of the reward -(w_t ||q - q^r||^2 + w_e sum tau^2) T (None = the
        scenario's tuning.weights tracking and effort).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario=None, observe="sensors", episode_steps=500, sample_period=None, dt=None,
                 torque_limit=None, sensor_noise=None, randomize=None, weights=None, render_mode="rgb_array",
                 render_size=(240, 240)):
        if observe not in OBSERVATIONS:
            raise ValueError("observe must be one of %s, got %r" % (", ".join(OBSERVATIONS), observe))
        if not (isinstance(episode_steps, int) and episode_steps >= 1):
            raise ValueError("episode_steps must be a whole number >= 1, got %r" % (episode_steps,))
        self.scenario = scenario if scenario is not None else _core.load_config(None, [])
        self.observe = observe
        self.episode_steps = episode_steps
        self.render_mode = render_mode
        self.render_size = tuple(render_size)
        segments = list(self.scenario.arm) or [self.scenario.segment]
        first = segments[0]
        period = sample_period if sample_period is not None else first.sample_period
        self.sample_period = float(period) if period and period > 0 else 0.01
        self.dt = 0.0 if dt is None else float(dt)
        limit = torque_limit if torque_limit is not None else first.tau_max
        self.torque_limit = float(limit) if math.isfinite(limit) else 20.0
        if not self.torque_limit > 0:
            raise ValueError("torque_limit must be > 0, got %r" % (torque_limit,))
        if sensor_noise is not None and not sensor_noise >= 0:
            raise ValueError("sensor_noise must be >= 0, got %r" % (sensor_noise,))
        self.randomize = dict(randomize or {})
        for name, r in self.randomize.items():
            if name not in ("a", "b", "c", "d") or not 0 <= r < 1:
                raise ValueError("randomize takes a, b, c, d with half-widths in [0, 1), got %s=%r" % (name, r))
        tuning = self.scenario.tuning
        self.weights = tuple(weights) if weights is not None else (tuning.w_tracking, tuning.w_effort)
        for s in segments:
            s.tau_max = self.torque_limit
            if sensor_noise is not None:
                s.noise = float(sensor_noise)
        self._segments = segments
        self._models = [s.plant for s in segments]
        self._truths = [s.true_plant for s in segments]
        self._arm = None
        self._build([None] * len(segments))
        n = len(segments)
        self.action_space = Box(-self.torque_limit, self.torque_limit, (n,))
        size = {"sensors": 3, "estimate": 3 + self._nodes, "state": 2 * self._nodes}[observe] * n
        self.observation_space = Box(-np.inf, np.inf, (size,))
        self._done = True
        self._rng = np.random.default_rng()

    # ---- the arm
    def _build(self, truths):
        for s, model, base, truth in zip(self._segments, self._models, self._truths, truths):
            s.true_plant = truth if truth is not None else base
        self._arm = _core.ArmSimulation(self._segments, sample_period=self.sample_period, dt=self.dt)
        if not self._arm.ok:
            raise ValueError("the arm cannot be built: " + self._arm.message)
        self._arm.reset(0)  # (reset() draws the episode's noise seed)
        self._nodes = len(self._arm.state(0))
        self._weights_q = [self._arm.weights(i) for i in range(self._arm.segments)]

    @property
    def arm(self):
        """The ArmSimulation of the current episode (readings, states, the built-in law)."""
        return self._arm

    def _observation(self):
        a = self._arm
        parts = []
        for i in range(a.segments):
            if self.observe == "state":
                parts += [a.state(i), a.velocity(i)]
            else:
                parts.append(a.sensors[i])
                if self.observe == "estimate":
                    parts.append(a.estimate(i))
        return np.concatenate(parts).astype(np.float64)

    def _cost(self, tau):
        w_t, w_e = self.weights
        e = 0.0
        for i in range(self._arm.segments):
            d = self._arm.state(i) - self._arm.reference(i)
            e += float(np.dot(self._weights_q[i], d * d))
        return (w_t * e + w_e * float(np.dot(tau, tau))) * self.sample_period

    # ---- the gymnasium API
    def reset(self, seed=None, options=None):
        """A new episode: the arm at its initial state (the scenario's shape, at rest; options
        {'q0': [profile per segment]} for another), a true plant drawn when randomising. Returns
        (observation, info)."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            self.action_space.seed(seed)
        if self.randomize:
            self._build([_draw_plant(m, self.randomize, self._rng) for m in self._models])
        noise_seed = int(self._rng.integers(0, 2**63))
        q0 = (options or {}).get("q0")
        self._arm.reset(noise_seed, q0)
        self._done = False
        return self._observation(), self._info()

    def _info(self):
        return {"t": self._arm.t, "truth": [s.true_plant for s in self._segments] if self.randomize else None,
                "status": self._arm.status}

    def step(self, action):
        """One sample period with the torques `action` (float array of shape (segments,)) held.
        Returns (observation, reward, terminated, truncated, info): terminated when the state
        diverged, truncated after episode_steps periods."""
        if self._done:
            raise RuntimeError("step() after the episode ended: call reset()")
        tau = np.asarray(action, dtype=np.float64).reshape(-1) if np.ndim(action) <= 1 else None
        if tau is None or tau.shape != self.action_space.shape:
            raise ValueError("action must have shape %s, got %s" % (self.action_space.shape, np.shape(action)))
        if not np.all(np.isfinite(tau)):
            raise ValueError("action must be finite, got %s" % (tau,))
        tau = np.clip(tau, -self.torque_limit, self.torque_limit)
        self._arm.step(tau)
        terminated = not self._arm.ok
        truncated = not terminated and self._arm.periods >= self.episode_steps
        self._done = terminated or truncated
        if terminated:
            obs = np.zeros(self.observation_space.shape)
            reward = -1e6
        else:
            obs = self._observation()
            reward = -self._cost(tau)
        return obs, float(reward), bool(terminated), bool(truncated), self._info()

    def backstepping_policy(self):
        """The baseline: the scenario's built-in law (output feedback on the observer's estimate,
        or state feedback on the state), computed at each sample from the readings and the estimate
        of this environment's arm. Returns policy(obs) -> action."""
        def policy(obs=None):
            return np.clip(self._arm.builtin_torques(), -self.torque_limit, self.torque_limit)
        return policy

    def render(self):
        """The arm's backbone (every segment joined, from its base at the left) as an RGB array of
        render_size, uint8."""
        h, w = self.render_size
        img = np.full((h, w, 3), 255, dtype=np.uint8)
        profiles = [self._arm.state(i) for i in range(self._arm.segments)]
        lengths = [s.plant.l for s in self._segments]
        points = np.asarray(_core.backbone(profiles, lengths))
        total = sum(lengths)
        scale = 0.45 * min(h, w) / total
        cx, cy = w * 0.5, h * 0.5
        xs = cx + scale * (points[:, 0] - total / 2)
        ys = cy - scale * points[:, 1]
        for (x0, y0), (x1, y1) in zip(zip(xs[:-1], ys[:-1]), zip(xs[1:], ys[1:])):
            n = int(max(abs(x1 - x0), abs(y1 - y0))) + 2
            for u in np.linspace(0.0, 1.0, n):
                px, py = int(round(x0 + u * (x1 - x0))), int(round(y0 + u * (y1 - y0)))
                img[max(py - 1, 0):py + 2, max(px - 1, 0):px + 2] = (30, 80, 200)
        return img

    def close(self):
        self._arm = None


class VectorArmEnv:
    """num_envs independent ArmEnv in one call: actions of shape (num_envs, segments) in, arrays with
    a leading num_envs axis out; reset(seed) seeds env k with seed + k. Finished episodes are reset
    automatically (their final observation in info['final_observation'])."""

    def __init__(self, scenario=None, num_envs=8, **kwargs):
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError("num_envs must be a whole number >= 1, got %r" % (num_envs,))
        self.num_envs = num_envs
        self.envs = [ArmEnv(scenario, **kwargs) for _ in range(num_envs)]
        self.single_observation_space = self.envs[0].observation_space
        self.single_action_space = self.envs[0].action_space
        self.observation_space = Box(-np.inf, np.inf, (num_envs,) + self.single_observation_space.shape)
        self.action_space = Box(self.single_action_space.low[0], self.single_action_space.high[0],
                                (num_envs,) + self.single_action_space.shape)

    def reset(self, seed=None, options=None):
        out = [e.reset(seed=None if seed is None else seed + k, options=options) for k, e in enumerate(self.envs)]
        return np.stack([o for o, _ in out]), {"t": np.array([i["t"] for _, i in out])}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != self.action_space.shape:
            raise ValueError("actions must have shape %s, got %s" % (self.action_space.shape, actions.shape))
        obs, rew, term, trunc, finals = [], [], [], [], []
        for e, a in zip(self.envs, actions):
            o, r, te, tr, _ = e.step(a)
            finals.append(o if (te or tr) else None)
            if te or tr:
                o, _ = e.reset()
            obs.append(o)
            rew.append(r)
            term.append(te)
            trunc.append(tr)
        return (np.stack(obs), np.array(rew), np.array(term), np.array(trunc), {"final_observation": finals})

    def backstepping_policy(self):
        policies = [e.backstepping_policy() for e in self.envs]
        return lambda obs=None: np.stack([p() for p in policies])

    def close(self):
        for e in self.envs:
            e.close()


if _gym is not None:  # pragma: no cover - depends on the environment
    try:
        _gym.register(id="hyperarm/Arm-v0", entry_point="hyperarm.env:ArmEnv")
    except Exception:  # already registered
        pass
