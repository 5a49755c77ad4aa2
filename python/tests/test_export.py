"""The exported controller from Python (hyperarm.export_controller, sampled_radius, generate_c):
its recursion in numpy drives the stepped arm as the library's Tustin observer does, the keys of
the scenario, the generated files, and bad input named by its keyword."""
import numpy as np
import pytest

import hyperarm as ha


def test_tustin_controller_in_numpy_is_the_stepped_observer():
    """At full order the Tustin controller is the arm's observer stepped once per period: its
    torques, evaluated here from A, B, C, D, equal the built-in law's along the same run."""
    T = 0.01
    sc = ha.load_config(None, ["simulation.N=16", "sensors.sample_period=%g" % T])
    loop = ha.ClosedLoop(sc.segment)
    c = ha.export_controller(loop, sample_period=T, degree=0, method="tustin")
    assert c.ok, c.message
    assert c.A.shape == (34, 34) and c.B.shape == (34, 3) and c.C.shape == (1, 34) and c.D.shape == (1, 2)
    arm = ha.ArmSimulation(sc.segment, sample_period=T)
    arm.reset(1)
    x, worst = c.x0.copy(), 0.0
    for _ in range(200):
        y = arm.sensors[0]
        du = y[:2] - c.u_ref  # (y0, yl, dyl/dt) of the segment
        tau = float(c.C @ x + c.D @ du) + c.tau_ref
        x = c.A @ x + c.B @ np.append(du, tau - c.tau_ref)
        worst = max(worst, abs(tau - arm.builtin_torques()[0]))
        arm.step([tau])
    assert worst <= 1e-10


def test_scenario_keys_radius_and_code():
    sc = ha.load_config(None, ["simulation.N=16", "export.order=8", "export.precision=float"])
    assert sc.export_options == {"sample_period": 1e-3, "degree": 12, "order": 8, "method": "foh",
                                 "delay_samples": 0, "precision": "float"}
    loop = ha.ClosedLoop(sc.segment)
    c = ha.export_controller(loop, **sc.export_options)
    assert c.ok and c.order == 8 + 2 and c.precision == "float"  # foh: the last readings join the state
    assert 0.99 < ha.sampled_radius(loop, c) < 1.0
    header, source = ha.generate_c(c, name="arm_ctrl")
    assert "int arm_ctrl_step(arm_ctrl* c, const arm_ctrl_real u[], arm_ctrl_real* tau);" in header
    assert "typedef float arm_ctrl_real;" in header and "#include <" not in source


def test_bad_input_names_the_keyword():
    loop = ha.ClosedLoop(ha.load_config(None, ["simulation.N=16"]).segment)
    with pytest.raises(ValueError, match="^order must be at most the observer's 34 states"):
        ha.export_controller(loop, degree=0, order=35)
    with pytest.raises(ValueError, match="^degree must be 0"):
        ha.export_controller(loop, degree=2)
    with pytest.raises(ValueError, match="sample_period"):
        ha.export_controller(loop, sample_period=0.0)
    with pytest.raises(ValueError, match="method must be one of zoh, tustin, foh"):
        ha.export_controller(loop, method="euler")
    with pytest.raises(TypeError, match="unknown option 'rate'"):
        ha.export_controller(loop, rate=1)
    state = ha.ClosedLoop(ha.load_config(None, ["simulation.N=16", "controller.type=state_feedback"]).segment)
    c = ha.export_controller(state)
    assert not c.ok and c.status == "not_applicable" and "true state" in c.message
    with pytest.raises(ValueError, match="not exported"):
        ha.generate_c(c)


def test_run_controller_with_a_python_step_and_the_sampled_radius():
    """A controller of one's own in closed loop: the exported matrices' recursion written here in
    numpy (the first sample's correction for foh) as the step gives the library's own run; foh's
    tip angle error falls four times when the period halves; the robust radius of the sampled loop."""
    sc = ha.load_config(None, ["simulation.N=32"])
    loop = ha.ClosedLoop(sc.segment)
    plant = ha.ClosedLoop(ha.load_config(None, ["simulation.N=64"]).segment)
    errors = []
    for T in (2e-3, 1e-3):
        c = ha.export_controller(loop, sample_period=T)
        state = {"x": None}

        def step(u, c=c, state=state):
            du = u - c.u_ref
            if state["x"] is None:
                state["x"] = c.x0 - c.x0_input @ du
            x = state["x"]
            tau = float(c.C @ x + c.D @ du) + c.tau_ref
            state["x"] = c.A @ x + c.B @ np.append(du, tau - c.tau_ref)
            return tau

        r = ha.run_controller(loop, c, plant, 2.0, step)
        assert r.ok, r.message
        assert r.code_error <= 1e-12 * r.tau_scale
        assert len(r.t) == len(r.tip) == round(2.0 / T) + 1
        errors.append(r.relative_tip_error)
    assert 3.4 < errors[0] / errors[1] < 4.6, errors
    c = ha.export_controller(loop)
    assert ha.sampled_abscissa(c, loop) < 0.0
    analysis = ha.sampled_robustness(sc.segment, c, N=12)
    assert analysis.ok and analysis.radius().radius > 0.0


def test_check_controller_is_the_run_on_a_finer_plant_with_a_verdict():
    """export --check's verdict from Python: its agreements are run_controller's on the
    finite-difference plant of 256 intervals, and it passes or not where the tolerance crosses them."""
    loop = ha.ClosedLoop(ha.load_config(None, ["simulation.N=32"]).segment)
    c = ha.export_controller(loop, sample_period=1e-3)
    k = ha.check_controller(loop, c, 2.0)
    assert k.ok, k.message
    assert k.plant == "finite_difference N = 256" and k.tolerance == ha.check_tolerance
    fine = ha.ClosedLoop(ha.load_config(None, ["simulation.N=256", "simulation.space=finite_difference"]).segment)
    r = ha.run_controller(loop, c, fine, 2.0)
    assert k.relative_tip_error == r.relative_tip_error and k.samples == len(r.t)
    assert k.passed == (max(k.relative_tip_error, k.relative_torque_error, k.relative_observer_error_gap)
                        <= k.tolerance and not k.saturated)
    strict = ha.check_controller(loop, c, 2.0, tolerance=0.5 * k.relative_tip_error)
    assert not strict.passed and "the tip angle is" in strict.shortfall
    assert "shortfall" in [row["name"] for row in ha.ControllerCheck.members()]


def test_a_run_too_long_for_memory_is_refused_and_a_long_one_interrupted():
    """run_controller's series for t_end = 1e12 s would not fit in memory: refused naming t_end,
    before anything runs. A long run (1e4 s, 1e7 samples) ends at Ctrl-C with KeyboardInterrupt."""
    import os
    import signal
    import threading
    import time
    sc = ha.load_config(None, ["simulation.N=16"])
    loop = ha.ClosedLoop(sc.segment)
    c = ha.export_controller(loop)
    with pytest.raises(ValueError, match=r"^t_end = 1000000000000 s is .* samples at T = 0.001 s"):
        ha.run_controller(loop, c, loop, 1e12)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ha.run_controller(loop, c, loop, 1e4)
    timer.join()
    assert time.monotonic() - start < 30.0
