"""Set points off the model from Python: the design linearised about the nonlinear equilibrium on
the sine-Gordon plant (controller.linearise = equilibrium, plant.model = sine_gordon), its steady
state against the fixed design's, and the refusal of a set point no equilibrium holds."""
import math

import numpy as np
import pytest

import hyperarm as ha


def segment(*settings):
    return ha.load_config(None, ["simulation.space=spectral", "simulation.N=24",
                                 "plant.model=sine_gordon", *settings]).segment


def test_the_linearised_design_holds_its_equilibrium():
    """Linearised about its own equilibrium, the loop's steady state is that equilibrium (tip to
    1e-9, its shape to 1e-9) with the design's decay b / 2; the observer's load is
    c (sin q_r - q_r cos q_r)."""
    spec = segment("controller.linearise=equilibrium", "reference.tip_angle=0.06")
    loop = ha.ClosedLoop(spec)
    assert loop.ok and loop.nonlinear
    e = loop.equilibrium
    assert e.principal and e.shape(spec.plant.l) == pytest.approx(0.06, abs=1e-11)
    steady = ha.loop_equilibrium(loop)
    assert steady.ok, steady.message
    assert abs(steady.tip_error) < 1e-9
    assert steady.decay_rate == pytest.approx(-spec.plant.b / 2, abs=1e-8)
    n = len(loop.grid)
    q = loop.reference
    assert np.allclose(loop.bias[3 * n:], spec.plant.c * (np.sin(q) - q * np.cos(q)), atol=1e-14)
    assert np.abs(np.array(steady.q) - q).max() < 1e-9  # the plant rests on q_r


def test_the_study_sets_the_fixed_design_beside_the_linearised_one():
    """At 0.05 rad the fixed design misses the tip by millirad, the linearised one does not; at
    0.2 rad the fixed design's steady state is unstable, the linearised one keeps its decay."""
    study = ha.set_point_study(segment(), [0.05, 0.2])
    assert study.ok and study.target_decay == pytest.approx(0.25)
    rows = {(r.tip_angle, r.design): r for r in study.rows}
    assert abs(rows[0.05, "none"].tip_error) > 1e-3
    assert abs(rows[0.05, "equilibrium"].tip_error) < 1e-9
    assert rows[0.2, "none"].decay_rate < 0
    assert rows[0.2, "equilibrium"].decay_kept == pytest.approx(1.0, abs=1e-6)


def test_no_equilibrium_is_refused_by_name():
    loop = ha.ClosedLoop(segment("controller.linearise=equilibrium", "reference.tip_angle=5"))
    assert not loop.ok and loop.status == "no_solution"
    assert "reference.tip_angle" in loop.message
    with pytest.raises(ValueError, match="tips"):
        ha.set_point_study(segment(), [math.nan])


def test_a_scheduled_ramp_from_python():
    """A segment with c = 1 ramped from 0 to 0.5 rad by three designs at the rule's rate: the tip
    ends at the last set point; four times faster it is unverified and lags about four times more."""
    spec = ha.load_config(None, ["simulation.space=spectral", "simulation.N=16", "plant.model=sine_gordon",
                                 "plant.c=1", "initial.offset=0", "initial.bend=0"]).segment
    path = ha.ScheduleSpec(tips=[0.0, 0.25, 0.5], rate=1.0, lag=0.05)
    rule = ha.run_schedule(spec, path, ha.SimulationOptions(t_end=0.1, dt=0.05)).rule_rate
    runs = []
    for rate in (rule, 4 * rule, 16 * rule):
        path.rate = rate
        runs.append(ha.run_schedule(spec, path, ha.SimulationOptions(t_end=0.5 / rate + 40, dt=0.05)))
    slow, fast, faster = runs
    assert slow.ok and slow.max_lag <= 0.05 and abs(slow.final_tip_error) < 1e-3
    assert fast.status == "unverified" and "schedule.rate" in fast.message
    assert faster.max_lag / fast.max_lag == pytest.approx(4.0, rel=0.2)
    assert len(slow.t) == len(slow.tip) == len(slow.set_point)


def test_a_path_by_the_base_angle_passes_the_fold():
    """The default segment (c = 3) by the base angle from 0 to -1 rad: the tip's set point rises to
    the principal branch's fold (0.0765 rad) and turns back; the designs there are on the branches
    beyond it (controller.branch), and the tip follows at the rule's rate."""
    spec = ha.load_config(None, ["simulation.space=spectral", "simulation.N=16", "plant.model=sine_gordon",
                                 "initial.offset=0", "initial.bend=0"]).segment
    path = ha.ScheduleSpec(base_angles=[-0.1 * k for k in range(11)], rate=1.0, lag=0.02)
    path.rate = ha.run_schedule(spec, path, ha.SimulationOptions(t_end=0.1, dt=0.05)).rule_rate
    run = ha.run_schedule(spec, path, ha.SimulationOptions(t_end=1.0 / path.rate + 40, dt=0.05))
    assert run.ok, run.message
    assert run.max_lag <= 0.02 and abs(run.final_tip_error) < 1e-3
    set_point = np.asarray(run.set_point)
    fold = ha.nonlinear_equilibrium(spec.plant, 0.05).reachable_high
    assert set_point.max() == pytest.approx(fold, abs=2e-3) and set_point[-1] < fold - 0.01
    assert run.parameter[-1] == pytest.approx(-1.0)
    spec.controller.linearise = "equilibrium"
    spec.controller.branch = -1.0
    spec.tip_angle = set_point[-1]
    loop = ha.ClosedLoop(spec)
    assert loop.ok and loop.equilibrium.base_angle == pytest.approx(-1.0, abs=1e-6)
    assert not loop.equilibrium.principal


def test_the_export_check_runs_the_controller_on_the_nonlinear_plant():
    """check_controller on the sine-Gordon plant: the linearised design's controller ends at its
    set point there (passed), the fixed design's ends millirad off (the clause names it)."""
    for how, passes in (("equilibrium", True), ("none", False)):
        spec = ha.load_config(None, ["simulation.N=32", "plant.model=sine_gordon", "reference.tip_angle=0.05",
                                     "controller.linearise=" + how]).segment
        loop = ha.ClosedLoop(spec)
        check = ha.check_controller(loop, ha.export_controller(loop, sample_period=1e-3), 30.0)
        assert check.ok, check.message
        assert check.nonlinear_plant == "sine_gordon finite_difference N = 256"
        assert check.passed == passes, check.shortfall
        assert (abs(check.nonlinear_tip_error) > 4e-3) == (not passes)
        if not passes:
            assert "off the set point 0.05" in check.shortfall


def test_the_exported_controller_holds_its_set_point_against_gravity():
    """The weighted sine-Gordon plant (rod.gravity across the segment, rho_A g l^3 / EI = 0.3): the
    controller exported from the design linearised about the weighted equilibrium ends at its set
    point on that plant (the check passes, 60 s: the default initial shape is far from the weighted
    equilibrium and swings the tip through 1 rad, and at 30 s the transient is still 8e-4 rad); the
    fixed design's ends far off (its steady error, 0.086 rad by Newton on the loop)."""
    for how, passes in (("equilibrium", True), ("none", False)):
        spec = ha.load_config(None, ["simulation.N=32", "plant.model=sine_gordon", "reference.tip_angle=0.05",
                                     "rod.gravity=300", "controller.linearise=" + how]).segment
        assert ha.segment_weight(spec).per_inertia == pytest.approx(0.3, rel=1e-14)
        loop = ha.ClosedLoop(spec)
        check = ha.check_controller(loop, ha.export_controller(loop, sample_period=1e-3), 60.0)
        assert check.ok, check.message
        assert check.passed == passes, check.shortfall
        if passes:
            assert abs(check.nonlinear_tip_error) < 1e-4
        else:
            assert abs(check.nonlinear_tip_error) > 1e-2


def test_the_scheduled_controller_from_python():
    """The path of test_a_scheduled_ramp_from_python exported as one controller: its state steps
    with the set point, its generated C declares the step with p, and along the ramp (at the rule's
    rate) the sampled loop follows the continuous one within 1e-3 of the travel, a Python step beside
    it agreeing to rounding; a reduced order is refused naming the keyword."""
    spec = ha.load_config(None, ["simulation.space=spectral", "simulation.N=16", "plant.model=sine_gordon",
                                 "plant.c=1", "initial.offset=0", "initial.bend=0"]).segment
    path = ha.ScheduleSpec(tips=[0.0, 0.25, 0.5], rate=1.0, lag=0.05)
    path.rate = ha.run_schedule(spec, path, ha.SimulationOptions(t_end=0.1, dt=0.05)).rule_rate
    c = ha.export_schedule(spec, path, sample_period=1e-3)
    assert c.ok and len(c.designs) == 3 and c.order == c.designs[0].order
    assert c.tips == pytest.approx([0.0, 0.25, 0.5], abs=1e-12)
    header, source = ha.generate_c(c)
    assert "hyperarm_scheduled_real p" in header and "#include <" not in source
    mirror = ha.ScheduledControllerState(c)
    check = ha.check_schedule(spec, path, c, ha.SimulationOptions(t_end=0.5 / path.rate + 40, dt=0.01),
                              step=lambda u, p: mirror.step(u, p))
    assert check.ok, check.message
    assert check.passed, check.shortfall
    assert check.relative_tip_error <= 1e-3 and check.code_error <= 1e-12
    with pytest.raises(ValueError, match="^order"):
        ha.export_schedule(spec, path, order=4)
    with pytest.raises(ValueError, match="u"):
        ha.ScheduledControllerState(c).step([0.0], 0.1)
