"""Environments with the gymnasium API over the stepped arm (ArmSimulation), for laws and learned
policies of one's own: ArmEnv (one arm) and VectorArmEnv (B independent arms).

    >>> import numpy as np, hyperarm as ha
    >>> env = ha.ArmEnv(ha.load_config(None, ["simulation.N=32"]), observe="sensors", episode_steps=100)
    >>> obs, info = env.reset(seed=0)
    >>> policy = env.backstepping_policy()
    >>> obs, reward, terminated, truncated, info = env.step(policy(obs))

gymnasium is not needed. When it is importable, ArmEnv is a gymnasium.Env: its spaces are
gymnasium.spaces.Box, reset(seed=...) seeds np_random through gymnasium.Env.reset, and the id
"hyperarm/Arm-v0" is registered (gym.make("hyperarm/Arm-v0", episode_steps=200, ...) takes
ArmEnv's arguments). Without it the same contract holds with the package's own Box (low, high,
shape, dtype, seed(), sample(), contains()) and an np_random of numpy's.

The contract: render_mode None by default ('rgb_array' draws the backbone); reset options other
than 'q0' are refused; an episode terminates when the state is non-finite or max |q| passes
max_angle, by default DIVERGENCE_ANGLE (1000 rad, far past any bending angle, so that a
diverging loop ends its episode in tens of periods rather than when the state overflows), and is
truncated after episode_steps.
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
DIVERGENCE_ANGLE = 1000.0  # rad: ArmEnv's default max_angle
RESET_OPTIONS = ("q0",)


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


def _box(low, high, shape):
    """gymnasium.spaces.Box when gymnasium is importable, else the package's Box."""
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, shape=tuple(shape), dtype=np.float64)
    return Box(low, high, shape)


_RANDOMIZED = ("a", "b", "c", "d")


PLANTS = ("linear", "rod")


def _segments(scenario, plant=None):
    """The scenario's segments, each simulated on `plant` ('linear' or 'rod'; None = its plant.model)."""
    segments = list(scenario.arm) or [scenario.segment]
    if plant is None:
        return segments
    if plant not in PLANTS:
        raise ValueError("plant must be one of %s, got %r" % (", ".join(PLANTS), plant))
    for s in segments:
        s.rod.model = plant
    return segments


def _options(scenario, observe, episode_steps, sample_period, dt, torque_limit, sensor_noise, randomize, weights,
             max_angle, reward):
    """The core's options (EnvOptions) from the environment's arguments and the scenario's keys."""
    first = _segments(scenario)[0]
    period = sample_period if sample_period is not None else first.sensors.sample_period
    if sample_period is None and not period > 0:
        period = 0.01
    limit = torque_limit if torque_limit is not None else first.tau_max
    if torque_limit is None and limit is None:
        limit = 20.0
    tuning = scenario.tuning
    if weights is None:
        weights = (tuning.weights.tracking, tuning.weights.effort)
    if len(tuple(weights)) != 2:
        raise ValueError("weights must be (w_tracking, w_effort), got %r" % (weights,))
    o = dict(observe=observe, episode_steps=episode_steps, sample_period=period, dt=0.0 if dt is None else dt,
             torque_limit=limit, sensor_noise=-1.0 if sensor_noise is None else sensor_noise,
             reward=reward, w_tracking=tuple(weights)[0], w_effort=tuple(weights)[1], max_angle=0.0 if max_angle is None or math.isinf(max_angle) else max_angle)
    for name, r in dict(randomize or {}).items():
        if name not in _RANDOMIZED:
            raise ValueError("randomize takes the coefficients a, b, c, d, got %r" % (name,))
        o["randomize_" + name] = r
    return o


def _policy_matrix(arm, layout, observe, size):
    """(W, bias) with action = obs @ W + bias for the built-in law of every segment on an observation
    of the estimate (output feedback) or of the state (state feedback); None for the sensors."""
    if observe == "sensors":
        return None
    W = np.zeros((size, arm.segments))
    bias = np.zeros(arm.segments)
    for i in range(arm.segments):
        kx, ky, tau0 = arm.feedback(i)
        offset, sensors, n = layout(i)
        kq, kv = kx[:n] + kx[n:2 * n], kx[2 * n:3 * n] + kx[3 * n:]
        start = offset + sensors
        W[start:start + n, i] = kq
        W[start + n:start + 2 * n, i] = kv
        if observe == "estimate":  # the law's sensor terms on the observed sensors
            W[offset, i] += ky[0]
            W[offset + 1, i] += ky[1]
        else:  # noise-free readings of the state
            W[start, i] += ky[0]
            W[start + n - 1, i] += ky[1]
        bias[i] = tau0
    return W, bias


class ArmEnv(_EnvBase):
    """One arm (every segment of the scenario) as an environment, over the library's ArmEnv.

    scenario: what hyperarm.load_config returns (grid, noise, design, reference, truth from its
        keys); None = the default scenario.
    observe: 'sensors' (y0, yl of each segment, and its tip rate where its observer injects it,
        observer.damping > 0), 'estimate' (the sensors, then the observer's q^ and q^_t at the
        nodes) or 'state' (the true q and q_t at the nodes).
    episode_steps: periods per episode (then truncated); sample_period: T [s] (None = the
        scenario's sensors.sample_period, or 0.01 when that is 0); dt: the integration step inside
        a period (None = T).
    torque_limit: |tau| <= limit (the action space; larger actions are clipped, the actuator
        saturates there); None = the scenario's actuator.tau_max, or 20 when that is unlimited.
    sensor_noise: standard deviation of the sensors' noise (None = the scenario's sensors.noise).
    randomize: domain randomisation, {'a': 0.2, 'c': 0.1, ...}: each episode's true plant has each
        named coefficient of the model scaled by 1 + U(-r, r), drawn from the reset's seed.
    weights: (w_t, w_e) of the reward -(w_t ||q - q^r||^2 + w_e sum tau^2) T (None = the
        scenario's tuning.weights tracking and effort).
    reward: 'tuning' (the tracking term ||q - q^r||^2 over each segment, the tuning objective's) or
        'tip' (the tip's error (q(l) - q^r(l))^2 in its place).
    max_angle: terminated when max |q| exceeds it [rad] (default DIVERGENCE_ANGLE; math.inf =
        only a non-finite state terminates).
    render_mode: None (the default) or 'rgb_array'.
    plant: the plant each segment is simulated on, 'linear' (the design model's equation) or 'rod'
        (the planar rod, with the scenario's rod.* keys: MATH.md section 13); None = the scenario's
        plant.model. The design, the observation and the reward are the same on either.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario=None, observe="sensors", episode_steps=500, sample_period=None, dt=None,
                 torque_limit=None, sensor_noise=None, randomize=None, weights=None, max_angle=DIVERGENCE_ANGLE,
                 reward="tuning", render_mode=None, render_size=(240, 240), plant=None):
        if observe not in OBSERVATIONS:
            raise ValueError("observe must be one of %s, got %r" % (", ".join(OBSERVATIONS), observe))
        if render_mode not in (None, "rgb_array"):
            raise ValueError("render_mode must be 'rgb_array' or None, got %r" % (render_mode,))
        self.scenario = scenario if scenario is not None else _core.load_config(None, [])
        self.observe = observe
        self.render_mode = render_mode
        self.render_size = tuple(render_size)
        self.options = _options(self.scenario, observe, episode_steps, sample_period, dt, torque_limit, sensor_noise,
                                randomize, weights, max_angle, reward)
        self.episode_steps = episode_steps
        self.sample_period = float(self.options["sample_period"])
        self.torque_limit = float(self.options["torque_limit"])
        self.randomize = dict(randomize or {})
        self.plant = plant
        self._env = _core.ArmEnvCore(_segments(self.scenario, plant), **self.options)
        n = self._env.action_size
        self.action_space = _box(-self.torque_limit, self.torque_limit, (n,))
        self.observation_space = _box(-np.inf, np.inf, (self._env.observation_size,))
        self._lengths = [s.plant.l for s in _segments(self.scenario)]
        self._steps = 0
        self._rng_seeded = False
        if _gym is None:
            self._np_random = None

    if _gym is None:
        @property
        def np_random(self):
            """The environment's numpy Generator (gymnasium.Env's, without gymnasium): seeded by
            reset(seed=...), else from fresh entropy on first use."""
            if self._np_random is None:
                self._np_random = np.random.default_rng()
            return self._np_random

    @property
    def arm(self):
        """The ArmSimulation of the current episode (readings, states, the built-in law)."""
        return self._env.arm

    @property
    def core(self):
        """The library's ArmEnv under this one (observation_layout, truth, ...)."""
        return self._env

    def reset(self, seed=None, options=None):
        """A new episode: the arm at its initial state (the scenario's shape, at rest; options
        {'q0': [profile per segment]} for another) and, when randomising, a true plant drawn for it.
        With a seed the environment's generator restarts from it; without, the next episode.
        Returns (observation, info). Options other than 'q0' are refused (ValueError)."""
        unknown = sorted(set(options or {}) - set(RESET_OPTIONS))
        if unknown:
            raise ValueError("ArmEnv.reset: unknown option(s) %s (it takes %s)" % (", ".join(map(repr, unknown)),
                                                                                 ", ".join(RESET_OPTIONS)))
        given = seed
        if seed is None and not self._rng_seeded:
            seed = int(self.np_random.integers(0, 2**63 - 1))
        q0 = (options or {}).get("q0")
        obs = self._env.reset(seed, q0)  # checks the seed and the profiles first
        if _gym is not None:
            super().reset(seed=given)  # np_random, as gymnasium seeds it
        elif given is not None:
            self._np_random = np.random.default_rng(given)
        if seed is not None:
            self.action_space.seed(seed)
            self._rng_seeded = True
        self._steps = 0
        return obs, self._info()

    def _info(self):
        info = {"t": self._steps * self.sample_period}
        if self.randomize:
            info["truth"] = [self._env.truth(i) for i in range(self._env.action_size)]
        return info

    def step(self, action):
        """One sample period with the torques `action` (float array of shape (segments,), clipped
        to the torque limit) held. Returns (observation, reward, terminated, truncated, info):
        terminated when the state diverged (or passed max_angle), truncated after episode_steps."""
        obs, reward, terminated, truncated = self._env.step(action)
        self._steps += 1
        return obs, reward, terminated, truncated, {"t": self._steps * self.sample_period}

    def backstepping_policy(self):
        """The baseline: the scenario's built-in law as policy(obs) -> action. On an observation of
        the estimate it is the output feedback law on the observed q^, q^_t and sensors; on the
        state, the state feedback law on the observed q, q_t; on the sensors alone it is the law on
        this environment's own observer (read from its arm), the observation unused."""
        m = _policy_matrix(self.arm, self._env.observation_layout, self.observe, self._env.observation_size)
        lim = self.torque_limit
        if m is None:
            return lambda obs=None: np.clip(self._env.arm.builtin_torques(), -lim, lim)
        W, bias = m
        return lambda obs: np.clip(np.asarray(obs) @ W + bias, -lim, lim)

    def render(self):
        """The arm's backbone (every segment joined, from its base at the left) as an RGB array of
        render_size, uint8, with render_mode 'rgb_array'; None with render_mode None."""
        if self.render_mode is None:
            return None
        h, w = self.render_size
        img = np.full((h, w, 3), 255, dtype=np.uint8)
        arm = self._env.arm
        profiles = [arm.state(i) for i in range(arm.segments)]
        points = np.asarray(_core.backbone(profiles, self._lengths))
        total = sum(self._lengths)
        scale = 0.45 * min(h, w) / total
        xs = w * 0.5 + scale * (points[:, 0] - total / 2)
        ys = h * 0.5 - scale * points[:, 1]
        for (x0, y0), (x1, y1) in zip(zip(xs[:-1], ys[:-1]), zip(xs[1:], ys[1:])):
            n = int(max(abs(x1 - x0), abs(y1 - y0))) + 2
            for u in np.linspace(0.0, 1.0, n):
                px, py = int(round(x0 + u * (x1 - x0))), int(round(y0 + u * (y1 - y0)))
                img[max(py - 1, 0):py + 2, max(px - 1, 0):px + 2] = (30, 80, 200)
        return img

    def close(self):
        pass


_VectorBase = _gym.vector.VectorEnv if _gym is not None and hasattr(_gym, "vector") else object


class VectorArmEnv(_VectorBase):
    """num_envs independent arms stepped together on threads (the library's VectorArmEnv): actions
    of shape (num_envs, segments) in, arrays with a leading num_envs axis out. reset(seed) starts
    environment k from seed + k, so that environment k is ArmEnv(...).reset(seed=seed + k) on any
    thread count.

    Autoreset in the same step (gymnasium's "same-step" mode): a finished episode is reset within
    the step that ends it, whose observation is then the next episode's first. Its last
    observation is info['final_observation'][k], with the mask info['_final_observation'] (True
    where an episode ended) and info['final_info'] / info['_final_info'] the same way, as
    gymnasium's vector envs give them. Where gymnasium is importable this is a
    gymnasium.vector.VectorEnv with gymnasium's Box spaces: single_observation_space,
    single_action_space, and their batches observation_space and action_space. plant: as ArmEnv's
    ('linear', 'rod' or None for the scenario's plant.model)."""

    metadata = {"autoreset_mode": "same-step", "render_modes": []}
    render_mode = None

    def __init__(self, scenario=None, num_envs=8, threads=0, observe="sensors", episode_steps=500,
                 sample_period=None, dt=None, torque_limit=None, sensor_noise=None, randomize=None, weights=None,
                 max_angle=DIVERGENCE_ANGLE, reward="tuning", plant=None):
        if observe not in OBSERVATIONS:
            raise ValueError("observe must be one of %s, got %r" % (", ".join(OBSERVATIONS), observe))
        self.scenario = scenario if scenario is not None else _core.load_config(None, [])
        self.observe = observe
        self.options = _options(self.scenario, observe, episode_steps, sample_period, dt, torque_limit, sensor_noise,
                                randomize, weights, max_angle, reward)
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError("num_envs must be a whole number >= 1, got %r" % (num_envs,))
        self.num_envs = num_envs
        self.torque_limit = float(self.options["torque_limit"])
        self._env = _core.VectorArmEnvCore(_segments(self.scenario, plant), num_envs, threads, **self.options)
        first = self._env.env(0)
        self.single_observation_space = _box(-np.inf, np.inf, (first.observation_size,))
        self.single_action_space = _box(-self.torque_limit, self.torque_limit, (first.action_size,))
        self.observation_space = _box(-np.inf, np.inf, (num_envs, first.observation_size))
        self.action_space = _box(-self.torque_limit, self.torque_limit, (num_envs, first.action_size))

    @property
    def threads(self):
        return self._env.threads

    def env(self, k):
        """The library's ArmEnv of environment k (its arm, truth, layout)."""
        return self._env.env(k)

    def reset(self, seed=None, options=None):
        """Every environment's new episode (k from seed + k). Returns (observations, info)."""
        if options:
            raise ValueError("VectorArmEnv.reset takes no options (initial profiles: ArmEnv)")
        return self._env.reset(seed), {}

    def step(self, actions):
        """Every arm one period. Returns (observations, rewards, terminated, truncated, info)."""
        obs, rewards, terminated, truncated = self._env.step(actions)
        info = {}
        mask = np.asarray(terminated | truncated, dtype=bool)
        if mask.any():
            finals = np.empty(self.num_envs, dtype=object)
            final_info = np.empty(self.num_envs, dtype=object)
            for k in np.flatnonzero(mask):
                finals[k] = self._env.final_observation(int(k))
                final_info[k] = {}
            info["final_observation"], info["_final_observation"] = finals, mask
            info["final_info"], info["_final_info"] = final_info, mask.copy()
        return obs, rewards, terminated, truncated, info

    def backstepping_policy(self):
        """The baseline on every environment at once: policy(obs of shape (num_envs, size)) ->
        actions (num_envs, segments), as ArmEnv.backstepping_policy."""
        first = self._env.env(0)
        m = _policy_matrix(first.arm, first.observation_layout, self.observe, first.observation_size)
        lim = self.torque_limit
        if m is None:
            envs = [self._env.env(k) for k in range(self.num_envs)]
            return lambda obs=None: np.clip(np.stack([e.arm.builtin_torques() for e in envs]), -lim, lim)
        W, bias = m
        return lambda obs: np.clip(np.asarray(obs) @ W + bias, -lim, lim)

    def close(self):
        pass


if _gym is not None:  # pragma: no cover - depends on the environment
    try:
        _gym.register(id="hyperarm/Arm-v0", entry_point="hyperarm.env:ArmEnv")
    except Exception:  # already registered
        pass
