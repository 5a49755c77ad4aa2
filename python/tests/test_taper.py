"""Tapered segments from Python (docs/MATH.md §12): profiles as lists or callables, the travel-time
map against its closed form, and the proof of a tapered design on the spectral loop."""
import math

import numpy as np
import pytest

import hyperarm as h


def test_map_of_a_quadratic_stiffness_is_its_closed_form():
    # EI = (1 + alpha s)^2, I_rho = 1: sigma = ln(1 + alpha s) / (alpha sqrt(a)), and the reaction
    # of the transformed plant is the constant c - alpha^2 a / 4.
    p = h.PlantCoefficients(a=1.7, b=-0.4, c=2.5, d=0.8, l=1.3)
    alpha = 0.8
    taper = h.Taper(law="polynomial", stiffness=lambda s: (1 + alpha * s) ** 2)
    m = h.liouville_map(p, taper)
    assert m.ok, m.message
    s = np.linspace(0, p.l, 7)
    np.testing.assert_allclose(m.sigma(s), np.log1p(alpha * s) / (alpha * math.sqrt(p.a)), atol=1e-13)
    c = p.c - alpha**2 * p.a / 4
    np.testing.assert_allclose(m.reaction(m.sigma(s)), c, atol=1e-10 * (abs(c) + (math.pi / m.L) ** 2))


def test_tapered_loop_has_the_targets_spectrum():
    spec = h.default_scenario()
    spec.taper = h.Taper(law="cone", radius_ratio=0.5)
    spec.space = "spectral"
    spec.N = 24
    loop = h.ClosedLoop(spec)
    assert loop.ok, loop.message
    assert loop.tapered is not None and loop.tapered.ok
    eig = h.closed_loop_spectrum(loop).eigenvalues
    target = h.closed_loop_target(spec, 6)
    slow = [t for t in target if abs(t) < 10]
    worst = max(min(abs(e - t) for e in eig) for t in slow)
    assert worst <= 1e-10


def test_bad_profiles_name_the_profile():
    with pytest.raises(ValueError, match="taper.stiffness"):
        h.liouville_map(h.PlantCoefficients(), h.Taper(law="polynomial", stiffness=[1.0, -1.5]))
    with pytest.raises(ValueError, match="radius_ratio"):
        h.Taper(law="cone", radius_ratio=-1.0)


def test_table_of_samples_is_fitted_and_checked():
    # Samples of EI = (1 + 0.8 s)^2 (degree 2) at 9 points: the degree-6 fit is exact, so the map is
    # the closed form's; a step cannot be fitted and is refused naming the profile.
    p = h.PlantCoefficients()
    x = np.linspace(0, 1, 9)
    taper = h.Taper(law="table", positions=list(x), stiffness=list((1 + 0.8 * x) ** 2))
    degree, residual = taper.table_fit()
    assert degree == 6 and residual <= 1e-14
    m = h.liouville_map(p, taper)
    assert m.ok, m.message
    np.testing.assert_allclose(m.L, np.log1p(0.8) / 0.8, atol=1e-13)
    with pytest.raises(ValueError, match="^stiffness is too rough"):  # the keyword as written
        h.Taper(law="table", positions=list(x), stiffness=[1.0 if v < 0.5 else 2.0 for v in x])
    with pytest.raises(ValueError, match="^positions must run from 0 to 1"):
        h.Taper(law="table", positions=[0.0, 0.5], stiffness=[1.0, 1.1])
