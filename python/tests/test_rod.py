"""The planar rod from Python (hyperarm.Rod, RodStepper, allocate_cables, design_coefficients,
identify_coefficients, run_controller_on_rod, profiles and segments in series): the closed forms and
identities the C++ tests check, through the bindings, and bad input named by its keyword."""
import math

import numpy as np
import pytest

import hyperarm as ha


def test_pure_couple_bends_a_circular_arc():
    """A couple tau on a clamped Kirchhoff rod: theta = tau s / EI exactly at the elements' middles."""
    rod = ha.Rod(ha.RodParameters(base="clamped", EA=1e9, GA=1e9, elements=20))
    x = rod.straight()
    r = rod.equilibrium(x, 1.5, 4)
    assert r.ok, r.message
    h = rod.h
    angles = np.array([x.u[ha.Rod.angle_index(e)] for e in range(rod.elements)])
    assert np.allclose(angles, 1.5 * (np.arange(rod.elements) + 0.5) * h, atol=1e-12)
    assert rod.tip_angle(x, 1.5) == pytest.approx(1.5, abs=1e-12)


def test_a_profile_and_a_joint_bend_the_integral_of_the_moment():
    """Clamped, EI(s) = 1 + s, a joint at l/2 driven by its cables (M0 = r_c (a - b)) and a tip couple
    M1: theta(s) = int_0^s m / EI with m = M0 + M1 below the joint, M1 beyond; the angle at the joint
    and at the tip converge at second order in h."""
    m0, m1 = 0.02 * 20.0, 0.3

    def exact(s):
        below = (m0 + m1) * math.log1p(min(s, 0.5))
        return below + (m1 * (math.log1p(s) - math.log1p(0.5)) if s > 0.5 else 0.0)

    errors = []
    for n in (20, 40, 80):
        p = ha.RodParameters(base="clamped", EA=1e9, GA=1e9, elements=n, cable_offset=0.02, joints=[0.5])
        p.stiffness_profile = lambda s: 1.0 + s
        assert p.stiffness_profile(1.0) == 2.0
        rod = ha.Rod(p)
        x = rod.straight()
        u = ha.RodInput(m1)
        u.joints = [ha.JointDrive(cable_a=30.0, cable_b=10.0)]
        assert rod.equilibrium(x, u, 2).ok
        base, tip = rod.segment_angles(x, 1, u)
        assert base == rod.joint_angle(x, 0, u)
        errors.append(max(abs(base - exact(0.5)), abs(tip - exact(1.0))))
    assert errors[-1] < 1e-4
    assert math.log2(errors[1] / errors[2]) == pytest.approx(2.0, abs=0.2)
    with pytest.raises(ValueError, match=r"joints\[0\]"):
        ha.Rod(ha.RodParameters(joints=[0.26]))
    p = ha.RodParameters()
    p.mass_profile = lambda s: 1.0 - 2.0 * s
    with pytest.raises(ValueError, match="rod.mass_profile"):
        ha.Rod(p)


def test_stepper_conserves_energy_and_the_cables_work_closes_the_balance():
    """Undamped, unforced: energy to the Newton tolerance; driven by the cables: dE = -F_a dL_a - F_b dL_b."""
    rod = ha.Rod(ha.RodParameters(EA=300.0, GA=300.0, gravity=9.81, base="clamped", cable_offset=0.05))
    stepper = ha.RodStepper(rod)
    x = rod.from_angles(lambda s: 0.6 * s * s)
    e0 = rod.energy(x)
    for _ in range(100):
        assert stepper.step(x, 5e-3).ok
    assert abs(rod.energy(x) - e0) < 1e-8 * abs(e0)  # Newton stops at corrections of 1e-10, 100 steps
    u = ha.RodInput(0.0, 25.0, 5.0)
    for _ in range(20):
        e, lengths = rod.energy(x), rod.cable_lengths(x)
        assert stepper.step(x, 5e-3, u).ok
        work = -u.cable_a * (rod.cable_lengths(x)[0] - lengths[0]) - u.cable_b * (rod.cable_lengths(x)[1] - lengths[1])
        assert rod.energy(x) - e == pytest.approx(work, abs=1e-10)
    assert stepper.jacobians >= 1


def test_cables_allocation_and_the_design_model():
    p = ha.RodParameters(cable_offset=0.01, cable_pretension=5.0, cable_max_tension=20.0, b1=0.5, tip_force_x=-3.0)
    t = ha.allocate_cables(p, 0.05)
    assert (t.a, t.b, t.couple, t.slack, t.saturated) == (7.5, 2.5, pytest.approx(0.05), False, False)
    assert ha.allocate_cables(p, -0.2).slack
    d = ha.design_coefficients(p)
    assert (d.a, d.b, d.c, d.d) == (1.0, -0.5, 3.0, 1.0)
    fit = ha.identify_coefficients(ha.RodParameters(b1=0.5, tip_force_x=-3.0, rho_A=1e-6, EA=1e6, GA=1e6))
    assert fit.ok and fit.plant.a == pytest.approx(1.0, rel=1e-3) and fit.plant.c == pytest.approx(3.0, rel=1e-3)


def test_the_exported_controller_on_the_rod():
    """The default design at a hundredth of its set point holds it on the rod; at the set point
    itself a small angle limit stops the run and says when."""
    sc = ha.load_config(None, ["reference.tip_angle=0.002", "initial.offset=0.001", "initial.bend=0.002"])
    c = ha.export_controller(ha.ClosedLoop(sc.segment))
    rod = ha.Rod(ha.RodParameters(b1=0.5, tip_force_x=-3.0, rho_A=1e-6, EA=1e6, GA=1e6, elements=20))
    x = rod.from_angles(lambda s: 0.001 + 0.002 * s * s)
    r = ha.run_controller_on_rod(c, rod, x, 30.0)
    assert r.ok, r.message
    assert len(r.t) == len(r.tip) == 30001
    assert r.tip[-1] == pytest.approx(0.002, rel=0.05)
    lost = ha.run_controller_on_rod(c, rod, x, 10.0, angle_limit=1e-3)
    assert lost.status == "diverged" and "at t = " in lost.message


def test_bad_input_names_the_field():
    with pytest.raises(ValueError, match="EI"):
        ha.Rod(ha.RodParameters(EI=-1.0))
    with pytest.raises(ValueError, match="cable_max_tension"):
        ha.allocate_cables(ha.RodParameters(cable_pretension=5.0, cable_max_tension=1.0), 0.0)
    rod = ha.Rod()
    with pytest.raises(ValueError, match="cables only pull"):
        rod.step(rod.straight(), 1e-2, ha.RodInput(0.0, -1.0, 0.0))


def small(*keys):
    """The default scenario at a tenth of its set point and initial shape, with `keys`."""
    return ha.load_config(None, ["reference.tip_angle=0.02", "initial.offset=0.01", "initial.bend=0.02",
                                 "simulation.N=48", "rod.elements=20", "rod.mass_ratio=1e-4", *keys])


def test_the_loop_on_the_rod_from_the_keys():
    """plant.model = rod: simulate() steps the rod under the same design; at a tenth of the set
    point it holds it as the linear loop does, and the rod's record comes with the run."""
    rod, lin = small("plant.model=rod"), small()
    r = ha.simulate(ha.ClosedLoop(rod.segment), t_end=20.0, dt=0.01)
    a = ha.simulate(ha.ClosedLoop(lin.segment), t_end=20.0, dt=0.01)
    assert r.ok and a.ok, r.message
    assert r.series[-1].ql == pytest.approx(a.series[-1].ql, rel=0.02)
    assert len(r.rod.energy) == len(r.series) and len(a.rod.energy) == 0
    assert r.rod.slack_samples == 0 and math.isnan(r.rod.first_slack)
    cables = small("plant.model=rod", "rod.actuator=cables", "rod.cable_pretension=50", "rod.cable_offset=0.02")
    c = ha.simulate(ha.ClosedLoop(cables.segment), t_end=2.0, dt=0.01)
    assert c.ok, c.message
    tau = np.array([s.tau for s in c.series])
    assert np.allclose(0.02 * (np.array(c.rod.tension_a) - np.array(c.rod.tension_b)), tau, atol=1e-12)
    # A law of one's own from Python on the rod: its torque is the rod's tip couple, and the rod
    # stepped by hand under the same couple has the same tip.
    own = ha.simulate(ha.ClosedLoop(rod.segment), t_end=1.0, dt=0.01, law=lambda reading: 1e-3)
    assert own.ok, own.message
    assert all(s.tau == 1e-3 for s in own.series[1:])
    bare = ha.Rod(ha.rod_parameters(rod.segment.plant, rod.segment.rod))
    x = bare.from_angles(rod.segment.initial_shape)
    stepper = ha.RodStepper(bare)
    for _ in range(100):
        assert stepper.step(x, 0.01, 1e-3).ok
    assert own.series[-1].ql == pytest.approx(bare.tip_angle(x, 1e-3), abs=1e-12)
    with pytest.raises(ValueError, match="rod.mass_ratio"):
        small("plant.model=rod", "rod.mass_ratio=-1")


def test_the_environment_on_the_rod():
    """ArmEnv(plant='rod'): the same spaces and API; the vector env's k-th is ArmEnv reset with seed + k."""
    sc = small()
    env = ha.ArmEnv(sc, plant="rod", episode_steps=50)
    lin = ha.ArmEnv(sc, episode_steps=50)
    assert env.observation_space.shape == lin.observation_space.shape
    o, _ = env.reset(seed=2)
    ol, _ = lin.reset(seed=2)
    assert o[1] == pytest.approx(ol[1], rel=0.05)  # the tip: the rod's element middles against the nodes
    vec = ha.VectorArmEnv(sc, num_envs=2, plant="rod", episode_steps=50, randomize={"a": 0.2})
    single = [ha.ArmEnv(sc, plant="rod", episode_steps=50, randomize={"a": 0.2}) for _ in range(2)]
    obs, _ = vec.reset(seed=5)
    for k, e in enumerate(single):
        assert np.array_equal(e.reset(seed=5 + k)[0], obs[k])
    for _ in range(20):
        u = np.full((2, 1), 0.3)
        obs, rew, *_ = vec.step(u)
        for k, e in enumerate(single):
            ok, rk, *_ = e.step(u[k])
            assert np.array_equal(ok, obs[k]) and rk == rew[k]
    with pytest.raises(ValueError, match="plant must be one of"):
        ha.ArmEnv(sc, plant="cosserat")


def test_the_validity_study_from_python():
    """rod_validity: the design's decay on the linear loop near b/2 = 0.25; at 0.01 rad the rod keeps
    it, at the default set point the default design loses the rod (MATH.md section 13)."""
    o = ha.RodValidityOptions(amplitudes=[0.01, 0.2], mass_ratios=[1e-3], gravities=[0.0], dt=0.004, elements=40)
    v = ha.rod_validity(ha.default_scenario(), o)
    assert v.ok, v.message
    assert v.linear_decay_rate == pytest.approx(0.25, abs=0.02)
    assert v.amplitude[0].ok and v.amplitude[0].keeps == pytest.approx(1.0, abs=0.1)
    assert v.amplitude[1].status == "diverged" and math.isnan(v.amplitude[1].tip_error)
    assert v.amplitude_kept == 0.01 and v.amplitude_lost == 0.2
    with pytest.raises(ValueError, match="amplitudes must list at least one value"):
        ha.rod_validity(ha.default_scenario(), ha.RodValidityOptions(amplitudes=[]))
