"""The designs as linear time-invariant systems for SciPy and python-control.

    >>> import hyperarm as ha
    >>> loop = ha.ClosedLoop(ha.load_config(None, ["simulation.N=16"]).segment)
    >>> c = ha.export_controller(loop, sample_period=1e-3)
    >>> K = ha.lti.controller_system(c)       # scipy.signal.StateSpace, dt = 1e-3
    >>> G = ha.lti.closed_loop_system(loop)   # scipy.signal.StateSpace, continuous

Both are systems in deviations from the design's equilibrium. Their offsets are documented with
each function, as is what they leave out: saturation, and the first sample's correction. With
python-control installed, `to_control(sys)` gives its `StateSpace` of the same matrices (and dt).
"""
import numpy as np


def _signal():
    try:
        from scipy import signal
    except ImportError as error:  # pragma: no cover - scipy is a Debian package the tests install
        raise ImportError("hyperarm.lti needs scipy (Debian: python3-scipy)") from error
    return signal


def controller_matrices(controller):
    """(A, B, C, D) of the exported controller from the sensor deviations u - u_ref to the applied
    torque's deviation tau - tau_ref, one sample period apart, saturation left out.

    The exported recursion (DiscreteController: B's last column takes the torque the arm
    receives) is closed on that torque here. Without delay, the applied torque is the one computed
    at the sample. With export.delay_samples = 1, the torque computed at a sample is applied at
    the next, and the state gains that pending torque as its last entry (0 at reset).
    """
    c = controller
    if not c.ok:
        raise ValueError("controller_matrices: the controller was not exported: " + c.message)
    A, B = np.asarray(c.A, float), np.asarray(c.B, float)
    C, D = np.atleast_2d(np.asarray(c.C, float)), np.atleast_2d(np.asarray(c.D, float))
    m = D.shape[1]
    Bu, b = B[:, :m], B[:, m:m + 1]
    if c.options.delay_samples == 0:
        return A + b @ C, Bu + b @ D, C, D
    n = A.shape[0]
    Ad = np.block([[A, b], [C, np.zeros((1, 1))]])
    Bd = np.vstack([Bu, D])
    Cd = np.hstack([np.zeros((1, n)), np.ones((1, 1))])
    return Ad, Bd, Cd, np.zeros((1, m))


def controller_system(controller):
    """The exported controller as a discrete scipy.signal.StateSpace, dt = its sample period.

    Inputs: u - u_ref, the sensors' deviations (y0, yl[, dyl/dt]). Output: tau - tau_ref, the
    applied torque's deviation. The system leaves out the saturation |tau| <= tau_max and foh's
    correction of the first sample, x = x0 - x0_input (u_0 - u_ref); the generated code applies
    both. Its initial state is x0 (with a pending torque of 0 under a delay).
    """
    A, B, C, D = controller_matrices(controller)
    return _signal().StateSpace(A, B, C, D, dt=controller.options.sample_period)


def closed_loop_matrices(loop):
    """(A, B, C, D) of the closed loop (continuous sensing, no saturation) in the deviation
    x - x_eq from its equilibrium x_eq = -M^-1 f. The input is a torque w added at the tip to the
    law's torque. The outputs are (q(0), q(l), tau): the sensors' deviations and the law's torque
    deviation. A = M: the state is the loop's [q, q^, q_t, q^_t] at the nodes (ClosedLoop.layout).
    """
    if not loop.ok:
        raise ValueError("closed_loop_matrices: the loop was not designed: " + loop.message)
    M = np.asarray(loop.matrix(), float)
    n = M.shape[0] // 4  # nodes per block
    Cy = np.zeros((2, M.shape[0]))
    Cy[0, 0], Cy[1, n - 1] = 1.0, 1.0
    Kx, Ky, _ = loop.law()
    Ctau = np.asarray(Kx, float)[None, :] + np.asarray(Ky, float)[None, :] @ Cy
    C = np.vstack([Cy, Ctau])
    D = np.zeros((3, 1))
    D[2, 0] = 1.0  # the output torque includes the added one, as the arm receives it
    return M, np.asarray(loop.input_tau, float)[:, None], C, D


def equilibrium(loop):
    """x_eq = -M^-1 f, where the closed loop rests (the reference, with the observer converged)."""
    return -np.linalg.solve(np.asarray(loop.matrix(), float), np.asarray(loop.forcing, float))


def closed_loop_system(loop):
    """The closed loop as a continuous scipy.signal.StateSpace (closed_loop_matrices): a tip torque
    w in; (q(0), q(l), tau) out, in deviations from equilibrium(loop) and its outputs."""
    return _signal().StateSpace(*closed_loop_matrices(loop))


def to_control(system):
    """python-control's StateSpace of a scipy.signal.StateSpace (its matrices, and dt when discrete).
    Needs python-control (`import control`), which Debian does not package."""
    try:
        import control
    except ImportError as error:
        raise ImportError("hyperarm.lti.to_control needs python-control (pip install control)") from error
    dt = getattr(system, "dt", None)
    args = (system.A, system.B, system.C, system.D)
    return control.ss(*args, dt) if dt else control.ss(*args)
