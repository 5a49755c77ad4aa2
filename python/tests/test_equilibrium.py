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


def test_gravitys_moment_balances_about_the_pin():
    """With the weight: a q'(l) = -c y(l) - w int (l - s) sin(phi - q) ds (the moments about the pin of
    the tip's compression and of the weight), by Simpson's rule on the tabulated shape; the weight
    a spec's sine-Gordon plant carries is the rod's rho_A g / I_rho."""
    spec = ha.load_config(None, ["plant.model=sine_gordon", "rod.gravity=300", "rod.gravity_angle=-1.2"]).segment
    w = ha.segment_weight(spec)
    rod = ha.rod_parameters(spec.plant, spec.rod)
    assert w.per_inertia == pytest.approx(rod.rho_A * rod.gravity / rod.I_rho, rel=1e-15)
    assert w.angle == -1.2 and w.beyond(0.25, 1.0) == pytest.approx(0.75 * w.per_inertia, rel=1e-15)
    p = spec.plant
    e = ha.nonlinear_equilibrium(p, 0.04, weight=w)
    assert e.ok and e.principal
    s, q = np.array(e.s), np.array(e.q)
    h = s[1] - s[0]
    simpson = lambda f: h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())
    weight = simpson((p.l - s) * np.sin(w.angle - q))
    assert p.a * e.q_s[-1] == pytest.approx(-p.c * simpson(np.sin(q)) - w.per_inertia * weight, abs=1e-8)
    assert ha.nonlinear_equilibrium(p, 0.04).base_angle != pytest.approx(e.base_angle, abs=1e-3)
    with pytest.raises(ValueError, match="rod.gravity"):
        ha.nonlinear_equilibrium(p, 0.04, weight=ha.SegmentWeight(-1.0))


def test_the_equilibrium_at_a_base_angle_is_on_the_family_through_the_fold():
    """Past the default segment's fold (q0 = -0.71) the base angle still names one equilibrium: kept
    to 1e-9, satisfying the pendulum's first integral (a / 2) q'(l)^2 = c (cos q(l) - cos q0), and
    near_base reaches it again from its tip."""
    plant = ha.PlantCoefficients()
    for base in (-0.3, -1.0, 2.0):
        e = ha.equilibrium_at_base(plant, base)
        assert e.ok, e.message
        assert e.base_angle == pytest.approx(base, abs=1e-9)
        assert e.principal == (abs(base) < 0.71)
        assert 0.5 * plant.a * e.q_s[-1] ** 2 == pytest.approx(plant.c * (math.cos(e.q[-1]) - math.cos(base)), abs=1e-9)
        again = ha.nonlinear_equilibrium(plant, e.tip_angle, options=ha.EquilibriumOptions(near_base=base + 0.05))
        assert again.base_angle == pytest.approx(base, abs=1e-9)
