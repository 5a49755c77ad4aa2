"""The stepped arm and its environments (hyperarm.ArmSimulation, ArmEnv, VectorArmEnv): the
gymnasium contract as its env checker states it, the built-in law through step() against
simulate(), determinism under a seed, domain randomisation, the vector env against single envs,
and bad input."""
import numpy as np
import pytest

import hyperarm as ha


def scenario(*sets):
    return ha.load_config(None, ["simulation.N=32", *sets])


def test_builtin_law_through_the_env_is_simulate():
    """The baseline policy on the observation (output feedback on the estimate, state feedback on
    the state, the env's own observer on the sensors) reproduces simulate() of that law."""
    T = 0.02
    for law, observe in (("output_feedback", "estimate"), ("output_feedback", "sensors"),
                         ("state_feedback", "state")):
        sc = scenario("sensors.sample_period=%g" % T, "controller.type=" + law, "controller.damping=0.3")
        sim = ha.simulate(ha.ClosedLoop(sc.segment), t_end=2.0, dt=T, scheme="crank_nicolson", output_interval=T)
        assert sim.success, sim.message
        env = ha.ArmEnv(sc, observe=observe, episode_steps=100, sample_period=T, torque_limit=1e9)
        obs, _ = env.reset(seed=3)
        policy = env.backstepping_policy()
        tips, torques = [], []
        for _ in range(100):
            action = policy(obs)
            obs, *_ = env.step(action)
            tips.append(env.arm.state(0)[-1])
            torques.append(action[0])
        scale = max(1.0, np.max(np.abs(sim.ql)))
        assert np.max(np.abs(np.array(tips) - sim.ql[1:101])) <= 1e-12 * scale, (law, observe)
        assert np.max(np.abs(np.array(torques) - sim.tau[1:101])) <= 1e-12 * max(1.0, np.max(np.abs(sim.tau)))


@pytest.mark.parametrize("gravity", ["0", "300"])
def test_the_env_on_the_sine_gordon_plant(gravity):
    """On the sine-Gordon plant (weightless, and hanging across gravity) with the design linearised
    about the 0.05 rad set point, the baseline policy through the env reproduces simulate() of that
    loop, and a vector env of such arms steps as the single envs do."""
    T = 0.02
    sets = ("sensors.sample_period=%g" % T, "plant.model=sine_gordon", "controller.linearise=equilibrium",
            "reference.tip_angle=0.05", "rod.gravity=" + gravity)
    sc = scenario(*sets)
    sim = ha.simulate(ha.ClosedLoop(sc.segment), t_end=2.0, dt=T, scheme="crank_nicolson", output_interval=T)
    assert sim.success, sim.message
    env = ha.ArmEnv(sc, observe="estimate", episode_steps=100, sample_period=T, torque_limit=1e9)
    obs, _ = env.reset(seed=3)
    policy = env.backstepping_policy()
    tips = []
    for _ in range(100):
        obs, *_ = env.step(policy(obs))
        tips.append(env.arm.state(0)[-1])
    assert np.max(np.abs(np.array(tips) - sim.ql[1:101])) <= 1e-12 * max(1.0, np.max(np.abs(sim.ql)))
    vec = ha.VectorArmEnv(scenario(*sets), num_envs=2, observe="estimate", episode_steps=10, sample_period=T)
    singles = [ha.ArmEnv(scenario(*sets), observe="estimate", episode_steps=10, sample_period=T) for _ in range(2)]
    obs, _ = vec.reset(seed=5)
    for k, e in enumerate(singles):
        assert np.array_equal(e.reset(seed=5 + k)[0], obs[k])
    actions = np.full((2, 1), 0.3)
    for _ in range(5):
        obs, *_ = vec.step(actions)
        for k, e in enumerate(singles):
            assert np.array_equal(e.step(actions[k])[0], obs[k])


def test_builtin_laws_as_callables_to_wrap():
    """loop.builtin_law() is the built-in law as a law of one's own: inside simulate it gives the
    built-in run, wrapped in a saturation the run on a saturating actuator; on the arm's reading
    it is the arm's built-in torque."""
    T = 0.02
    sc = scenario("sensors.sample_period=%g" % T)
    loop = ha.ClosedLoop(sc.segment)
    base = loop.builtin_law()
    plain = ha.simulate(loop, t_end=2.0, dt=0.01, scheme="crank_nicolson", output_interval=T)
    own = ha.simulate(loop, t_end=2.0, dt=0.01, scheme="crank_nicolson", output_interval=T, law=base)
    assert np.max(np.abs(own.ql - plain.ql)) <= 1e-12
    limited = scenario("sensors.sample_period=%g" % T, "actuator.tau_max=1.5")
    saturated = ha.simulate(ha.ClosedLoop(limited.segment), t_end=2.0, dt=0.01, output_interval=T)
    wrapped = ha.simulate(loop, t_end=2.0, dt=0.01, output_interval=T, law=lambda r: float(np.clip(base(r), -1.5, 1.5)))
    assert saturated.max_abs_tau == 1.5 and np.max(np.abs(wrapped.ql - saturated.ql)) <= 1e-12
    arm = ha.ArmSimulation(sc.segment, sample_period=T)
    arm.reset(1)
    for _ in range(5):
        arm.step(arm.builtin_torques())
    r = arm.reading(0)
    assert r.estimate.shape == (33,) and r.state.shape == (33,) and r.t == pytest.approx(5 * T)
    assert base(r) == pytest.approx(arm.builtin_torques()[0], abs=1e-12)
    with pytest.raises(ValueError, match="estimate"):
        base(ha.LawReading(0.0, [0.1, 0.2]))  # the output feedback law needs the estimate


def test_gymnasium_contract():
    for observe, size in (("sensors", 2), ("estimate", 2 + 66), ("state", 66)):
        env = ha.ArmEnv(scenario(), observe=observe, episode_steps=20)
        assert env.observation_space.shape == (size,) and env.action_space.shape == (1,)
        assert env.action_space.dtype == np.float64 and env.observation_space.dtype == np.float64
        obs, info = env.reset(seed=1)
        assert isinstance(info, dict) and obs.dtype == np.float64 and env.observation_space.contains(obs)
        rewards = []
        for k in range(20):
            a = env.action_space.sample()
            assert env.action_space.contains(a)
            obs, reward, terminated, truncated, info = env.step(a)
            assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
            assert env.observation_space.contains(obs) and reward <= 0.0
            rewards.append(reward)
            if terminated or truncated:
                break
        assert truncated and k == 19  # the episode length
        with pytest.raises(RuntimeError, match="reset"):
            env.step(np.zeros(1))
        assert env.render_mode is None and env.render() is None  # gymnasium's default
        env.close()
        drawn = ha.ArmEnv(scenario(), observe=observe, episode_steps=20, render_mode="rgb_array")
        drawn.reset(seed=1)
        img = drawn.render()
        assert img.shape == (240, 240, 3) and img.dtype == np.uint8 and (img < 255).any()
        # Determinism under a seed, as the env checker asks: the same seed, the same sampled
        # actions and observations.
        runs = []
        for _ in range(2):
            e = ha.ArmEnv(scenario("sensors.noise=0.01"), observe=observe, episode_steps=5)
            o, _ = e.reset(seed=11)
            seq = [o]
            for _ in range(5):
                seq.append(e.step(e.action_space.sample())[0])
            runs.append(np.array(seq))
        assert np.array_equal(runs[0], runs[1])


def test_same_seed_same_episode_and_randomised_plants():
    def episode(seed, **kw):
        env = ha.ArmEnv(scenario("sensors.noise=0.001"), observe="sensors", episode_steps=30, **kw)
        obs, info = env.reset(seed=seed)
        out = [obs]
        policy = env.backstepping_policy()
        for _ in range(30):
            obs, *_ = env.step(policy(obs))
            out.append(obs)
        return np.array(out), info.get("truth")
    a, _ = episode(5)
    b, _ = episode(5)
    c, _ = episode(6)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    r1, t1 = episode(5, randomize={"a": 0.2, "c": 0.1})
    r2, t2 = episode(5, randomize={"a": 0.2, "c": 0.1})
    r3, t3 = episode(7, randomize={"a": 0.2, "c": 0.1})
    assert np.array_equal(r1, r2) and t1[0].a == t2[0].a
    assert t1[0].a != t3[0].a and abs(t1[0].a - 1.0) <= 0.2 and abs(t1[0].c / 3.0 - 1.0) <= 0.1
    assert t1[0].b == -0.5  # not randomised


def test_vector_env_is_single_envs():
    vec = ha.VectorArmEnv(scenario(), num_envs=3, observe="estimate", episode_steps=10)
    singles = [ha.ArmEnv(scenario(), observe="estimate", episode_steps=10) for _ in range(3)]
    obs, _ = vec.reset(seed=10)
    assert obs.shape == (3, 68)
    assert vec.single_observation_space.shape == (68,) and vec.observation_space.shape == (3, 68)
    assert vec.single_action_space.shape == (1,) and vec.action_space.shape == (3, 1)
    for k, e in enumerate(singles):
        o, _ = e.reset(seed=10 + k)
        assert np.array_equal(o, obs[k])
    rng = np.random.default_rng(0)
    for _ in range(12):  # past the episode's end: the vector env resets the finished ones
        actions = rng.uniform(-1, 1, size=(3, 1))
        obs, rew, term, trunc, info = vec.step(actions)
        for k, e in enumerate(singles):
            o, r, te, tr, _ = e.step(actions[k])
            assert r == rew[k] and te == term[k] and tr == trunc[k]
            ended = bool(te or tr)
            assert ended == bool(info.get("_final_observation", np.zeros(3, bool))[k])  # gymnasium's mask
            if ended:
                assert np.array_equal(info["final_observation"][k], o)
                assert info["_final_info"][k] and info["final_info"][k] == {}
                o, _ = e.reset()
            assert np.array_equal(o, obs[k])


def test_a_law_of_ones_own_and_the_arm_directly():
    arm = ha.ArmSimulation(scenario().segment, sample_period=0.01)
    arm.reset(seed=1)
    for _ in range(300):
        y0, yl, rate = arm.sensors[0]
        arm.step(np.clip(arm.builtin_torques(), -4.0, 4.0))  # a saturated backstepping law
    assert arm.success and abs(arm.applied_torques[0]) <= 4.0
    assert arm.t == pytest.approx(3.0, abs=1e-12)
    two = ha.ArmSimulation(ha.load_config(None, ["simulation.N=16", "simulation.segments=2"]), sample_period=0.01)
    assert two.segments == 2
    two.reset()
    two.step([0.1, -0.1])
    assert list(two.applied_torques) == [0.1, -0.1]


def test_bad_input():
    with pytest.raises(ValueError, match="observe must be one of"):
        ha.ArmEnv(scenario(), observe="pixels")
    with pytest.raises(ValueError, match="reward must be one of"):
        ha.ArmEnv(scenario(), reward="speed")
    with pytest.raises(ValueError, match="episode_steps"):
        ha.ArmEnv(scenario(), episode_steps=0)
    with pytest.raises(ValueError, match="randomize"):
        ha.ArmEnv(scenario(), randomize={"q": 0.1})
    with pytest.raises(ValueError, match="randomize_a must be"):
        ha.ArmEnv(scenario(), randomize={"a": 1.5})
    with pytest.raises(ValueError, match="torque_limit must be > 0"):
        ha.ArmEnv(scenario(), torque_limit=-1.0)
    with pytest.raises(ValueError, match="sample_period must be > 0"):
        ha.ArmSimulation(scenario().segment, sample_period=0.0)
    env = ha.ArmEnv(scenario())
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(1))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must have shape \(1,\), got \(2,\)"):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match=r"action\[0\] = nan is not finite"):
        env.step(np.array([np.nan]))
    with pytest.raises(ValueError, match=r"seed must be in \[0, 2\*\*64\), got -1"):
        env.reset(seed=-1)
    vec = ha.VectorArmEnv(scenario(), num_envs=2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions must have shape \(2, 1\)"):
        vec.step(np.zeros(2))
    with pytest.raises(ValueError, match=r"actions\[1, 0\] = inf is not finite"):
        vec.step(np.array([[0.0], [np.inf]]))
    with pytest.raises(ValueError, match="num_envs"):
        ha.VectorArmEnv(scenario(), num_envs=0)
    arm = ha.ArmSimulation(scenario().segment)
    with pytest.raises(RuntimeError, match="reset"):
        arm.step([0.0])
    arm.reset()
    with pytest.raises(ValueError, match="tau has 2 values for 1 segments"):
        arm.step([0.0, 1.0])


def test_vector_env_threads_and_the_tip_reward():
    """The same episodes on one thread and two; the tip reward is -(w_t e(l)^2 + w_e tau^2) T."""
    kw = dict(num_envs=6, observe="sensors", episode_steps=15, randomize={"a": 0.2})
    one, two = ha.VectorArmEnv(scenario(), threads=1, **kw), ha.VectorArmEnv(scenario(), threads=2, **kw)
    a, _ = one.reset(seed=4)
    b, _ = two.reset(seed=4)
    assert np.array_equal(a, b)
    rng = np.random.default_rng(1)
    for _ in range(20):
        u = rng.uniform(-3, 3, size=(6, 1))
        ra, rb = one.step(u), two.step(u)
        for x, y in zip(ra[:4], rb[:4]):
            assert np.array_equal(x, y)
    env = ha.ArmEnv(scenario(), reward="tip", weights=(2.0, 0.5), episode_steps=5)
    env.reset(seed=1)
    _, reward, *_ = env.step(np.array([0.7]))
    e = env.arm.state(0)[-1] - env.arm.reference(0)[-1]
    assert reward == pytest.approx(-(2.0 * e * e + 0.5 * 0.49) * env.sample_period, rel=1e-13)


def test_a_python_law_inside_simulate():
    sc = scenario("sensors.sample_period=0.02")
    loop = ha.ClosedLoop(sc.segment)
    seen = []

    def law(r):
        seen.append((r.t, r.y.shape, r.estimate.shape, r.estimate_rate.shape))
        return 2.0 + 3.0 * (0.2 - r.yl)

    res = ha.simulate(loop, t_end=1.0, dt=0.01, law=law)
    assert res.success and res.scheme == "crank_nicolson"
    assert len(seen) == 50 and seen[1][0] == pytest.approx(0.02) and seen[0][1:] == ((3,), (33,), (33,))
    # The same law through ArmSimulation: the same run.
    arm = ha.ArmSimulation(sc.segment, sample_period=0.02, dt=0.01)
    arm.reset()
    for _ in range(50):
        arm.step([law(arm.reading(0))])
    assert abs(arm.state(0)[-1] - res.ql[-1]) < 1e-12

    def broken(r):
        if r.t > 0.5:
            raise ZeroDivisionError("the law's own error")
        return 0.0

    with pytest.raises(ZeroDivisionError, match="the law's own error") as info:
        ha.simulate(loop, t_end=1.0, dt=0.01, law=broken)
    assert info.traceback[-1].name == "broken"  # the traceback reaches into the law
    with pytest.raises(TypeError, match="callable"):
        ha.simulate(loop, t_end=1.0, law=3.0)
    with pytest.raises(ValueError, match="real number"):
        ha.simulate(loop, t_end=1.0, law=lambda r: "x")


def test_the_policies_example_runs(tmp_path):
    """examples/python/env_policies.py (two iterations of its search): it writes its figure and
    prints the returns of every policy, finite."""
    import os
    import re
    import subprocess
    import sys
    pytest.importorskip("matplotlib")
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "examples", "python", "env_policies.py")
    out = subprocess.run([sys.executable, script, "--iterations", "2", "--out", str(tmp_path)], check=True,
                         capture_output=True, text=True, env=dict(os.environ)).stdout
    assert (tmp_path / "env_policies.png").stat().st_size > 10000
    numbers = [float(x) for x in re.findall(r"-?\d+\.\d+", out)]
    assert len(numbers) >= 12 and all(np.isfinite(numbers))
    assert "milder segment" in out and "within +-20 %" in out


def test_the_contract_without_or_with_gymnasium():
    """What gymnasium asks of an env, stated here so that it holds without gymnasium too: a seeded
    np_random (the same seed, the same draws), unknown reset options refused, a diverging loop
    terminated at the documented threshold within tens of periods, not at overflow; and where
    gymnasium is importable, its spaces, its env checker and gym.make with ArmEnv's arguments."""
    from hyperarm import env as env_module
    env = ha.ArmEnv(scenario("controller.type=none"), observe="state", episode_steps=100000)
    env.reset(seed=5)
    first = env.np_random.random(3)
    env.reset(seed=5)
    assert np.array_equal(first, env.np_random.random(3))
    with pytest.raises(ValueError, match="unknown option.*'q_0'.*q0"):
        env.reset(options={"q_0": [0.1]})
    env.reset(seed=0)
    periods, terminated = 0, False
    while not terminated:
        obs, reward, terminated, truncated, info = env.step(np.zeros(1))
        periods += 1
        assert not truncated and periods < 10000
    n = len(obs) // 2
    assert np.max(np.abs(obs[:n])) > env_module.DIVERGENCE_ANGLE and np.all(np.isfinite(obs))
    assert periods < 2000, periods  # the threshold, not the overflow (47,091 periods)
    try:
        import gymnasium as gym
        from gymnasium.utils.env_checker import check_env
    except ImportError:
        assert isinstance(env.action_space, env_module.Box)
        return
    assert isinstance(env, gym.Env) and isinstance(env.action_space, gym.spaces.Box)
    check_env(ha.ArmEnv(scenario(), episode_steps=20), skip_render_check=True)
    made = gym.make("hyperarm/Arm-v0", episode_steps=7)
    made.reset(seed=0)
    assert made.unwrapped.episode_steps == 7


def test_too_many_environments_are_refused_before_they_are_made():
    """num_envs copies that would need more than half of the machine's memory are refused naming
    num_envs, from the first copy's size, instead of exhausting the memory."""
    with pytest.raises(ValueError, match=r"num_envs = 1000000000: the environments need about .* GB \(.* kB each\)"):
        ha.VectorArmEnv(scenario(), num_envs=10**9)
    assert ha.VectorArmEnv(scenario(), num_envs=2).num_envs == 2
