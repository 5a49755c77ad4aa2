"""The designs as LTI systems (hyperarm.lti): the exported controller's state space, run as the
controller on the arm, gives the library's own recursion's torque (code_error), with and without
the delay; the closed loop's state space, integrated by SciPy from the loop's initial state,
gives the exact simulation's tip angle and torque; M is the open loop closed by the law."""
import numpy as np
import pytest

import hyperarm as ha

signal = pytest.importorskip("scipy.signal")


def loop(*sets):
    return ha.ClosedLoop(ha.load_config(None, ["simulation.N=16", *sets]).segment)


@pytest.mark.parametrize("delay", [0, 1])
def test_the_controller_system_is_the_exported_recursion(delay):
    design = loop()
    c = ha.export_controller(design, sample_period=2e-3, delay_samples=delay)
    K = ha.lti.controller_system(c)
    assert K.dt == 2e-3 and K.B.shape[1] == c.inputs
    state = {"x": None}

    def step(u):
        du = u - c.u_ref
        if state["x"] is None:  # the first sample's correction, which the LTI system leaves out
            x0 = c.x0 - c.x0_input @ du
            state["x"] = np.append(x0, 0.0) if delay else x0
        x = state["x"]
        tau = float(K.C @ x + K.D @ du) + c.tau_ref
        state["x"] = K.A @ x + K.B @ du
        return tau

    r = ha.run_controller(design, c, loop(), 1.0, step)
    assert r.ok, r.message
    assert r.code_error <= 1e-10 * r.tau_scale, r.code_error


def test_the_closed_loop_system_is_the_exact_simulation():
    design = loop()
    G = ha.lti.closed_loop_system(design)
    Kx, Ky, tau0 = design.law()
    n = design.size // 4
    Cy = np.zeros((2, design.size))
    Cy[0, 0], Cy[1, n - 1] = 1.0, 1.0
    M = design.open_matrix() + design.input_y @ Cy + np.outer(design.input_tau, Kx + Ky @ Cy)
    assert np.allclose(M, G.A, rtol=0, atol=1e-9 * np.abs(G.A).max())
    x_eq = ha.lti.equilibrium(design)
    t = np.linspace(0.0, 3.0, 31)
    _, y, _ = signal.lsim(G, np.zeros_like(t), t, X0=design.initial_state() - x_eq)
    sim = ha.simulate(design, t_end=3.0, dt=0.1, scheme="exact", output_interval=0.1)
    assert sim.ok, sim.message
    y_eq = G.C @ x_eq + np.array([0.0, 0.0, tau0])
    assert np.allclose(y[:, 1] + y_eq[1], sim.ql, atol=1e-7)
    assert np.allclose(y[:, 2] + y_eq[2], sim.tau, atol=1e-6 * max(1.0, np.abs(sim.tau).max()))


def test_to_control_where_python_control_is_importable():
    control = pytest.importorskip("control")
    c = ha.export_controller(loop(), sample_period=1e-3)
    K = ha.lti.to_control(ha.lti.controller_system(c))
    assert isinstance(K, control.StateSpace) and K.dt == 1e-3
