"""The nonlinear equilibrium of a set point from Python (hyperarm.nonlinear_equilibrium): the
pendulum's first integral along the shape, the principal branch's folds, the refusal by name."""
import math

import numpy as np
import pytest

import hyperarm as ha


def test_the_shape_keeps_the_pendulums_first_integral():
    """a q'' + c sin q = 0 with q'(0) = 0: q'^2 / 2 - (c / a) cos q = -(c / a) cos q(0) all along."""
    p = ha.PlantCoefficients()
    e = ha.nonlinear_equilibrium(p, 0.05)
    assert e.ok and e.principal
    q, qs = np.array(e.q), np.array(e.q_s)
    first = 0.5 * qs**2 - p.c / p.a * np.cos(q)
    assert np.allclose(first, -p.c / p.a * math.cos(e.base_angle), atol=1e-10)
    assert e.shape(1.0) == pytest.approx(0.05, abs=1e-11)
    assert e.torque == pytest.approx(qs[-1] / p.d, abs=1e-12)
    assert sum(b.principal for b in e.branches) == 1


def test_beyond_the_folds_and_out_of_reach():
    p = ha.PlantCoefficients()
    e = ha.nonlinear_equilibrium(p, 0.2)  # the default set point: beyond the principal branch
    assert e.ok and not e.principal
    assert 0.2 > e.reachable_high
    assert "beyond the principal branch" in e.message
    free = ha.PlantCoefficients(c=0.0)
    far = ha.nonlinear_equilibrium(free, 4.0)
    assert not far.ok and far.status == "no_solution"
    with pytest.raises(ValueError, match="reference.tip_angle"):
        ha.nonlinear_equilibrium(p, float("nan"))
    with pytest.raises(ValueError, match="scan"):
        ha.nonlinear_equilibrium(p, 0.1, options=ha.EquilibriumOptions(scan=2))
