"""Segments in series from Python (hyperarm/coupled.hpp, MATH.md §16): the coupled plant of identical
segments has the spectrum of one rod of their whole length, and the segments' independent designs
close around it with their own sensors and couples."""
import cmath
import math

import numpy as np
import pytest

import hyperarm as ha


def test_identical_segments_are_one_rod():
    p = ha.PlantCoefficients()
    arm = ha.coupled_plant([p, p, p], scheme="spectral", N=16)
    assert arm.segments == 3 and arm.A.shape == (2 * arm.unknowns, 2 * arm.unknowns)
    assert arm.S[arm.first[-1]] == pytest.approx(3 * p.l)
    s = ha.coupled_spectrum(arm)
    for n in range(6):
        mu = p.c - p.a * (n * math.pi / (3 * p.l)) ** 2
        for z in (0.5 * p.b + cmath.sqrt(0.25 * p.b ** 2 + mu), 0.5 * p.b - cmath.sqrt(0.25 * p.b ** 2 + mu)):
            assert np.min(np.abs(s - z)) < 1e-10 * max(1.0, abs(z))
    with pytest.raises(ValueError, match="^N"):
        ha.coupled_plant([p, p], scheme="spectral", N=2)
    with pytest.raises(ValueError, match="base"):
        ha.coupled_plant([p], base="hinged")


def test_the_independent_designs_on_the_coupled_plant():
    spec = ha.load_config(None, ["simulation.space=spectral", "simulation.N=16", "simulation.viscosity=0"]).segment
    one = ha.coupled_loop_spectrum([spec], design="independent")
    assert one.ok and one.abscissa == pytest.approx(one.design_abscissa[0], abs=1e-9)
    two = ha.coupled_loop_spectrum([spec, spec], base="free", design="independent")
    assert two.ok and len(two.design_abscissa) == 2 and len(two.eigenvalues) > len(one.eigenvalues)


def test_the_coupled_design_keeps_the_decay():
    """Two default segments: the independent designs are unstable on the arm, the coupled design's
    loop has the designs' decay b/2 (its cascade's residual at rounding)."""
    spec = ha.load_config(None, ["simulation.space=spectral", "simulation.N=16", "simulation.viscosity=0"]).segment
    independent = ha.coupled_loop_spectrum([spec, spec], design="independent")
    coupled = ha.coupled_loop_spectrum([spec, spec], design="coupled")
    assert independent.ok and independent.abscissa > 0.0
    assert coupled.ok and coupled.design == "coupled"
    assert coupled.abscissa == pytest.approx(0.5 * spec.plant.b, abs=1e-9)
    assert coupled.cascade_residual < 1e-12
    with pytest.raises(ValueError, match="design"):
        ha.coupled_loop_spectrum([spec], design="joint")


def test_the_coupled_loop_in_time_and_under_model_error():
    """The coupled design's response decays at b/2 where the independent designs' grows; the arm's
    radius for a shared model error, both designs, on segments stable alone (c = -1)."""
    spec = ha.load_config(None, ["simulation.space=spectral", "simulation.N=12", "simulation.viscosity=0"]).segment
    c = ha.coupled_loop_response([spec, spec], design="coupled", T=160.0, samples=800)
    i = ha.coupled_loop_response([spec, spec], design="independent", T=60.0, samples=300)
    assert c.ok and i.ok
    assert len(c.tip) == 2 and len(c.tip[0]) == len(c.t) == 801
    assert 0.25 - 1.0 / 80.0 <= c.decay_rate <= 0.26 and i.decay_rate < 0.0
    stable = ha.load_config(None, ["simulation.space=spectral", "simulation.N=12", "simulation.viscosity=0",
                                   "plant.c=-1"]).segment
    r = ha.coupled_loop_radius([stable, stable], design="independent")
    assert r.ok and 0.0 < r.radius < 0.5 and r.plants > 16
    with pytest.raises(ValueError, match="T"):
        ha.coupled_loop_response([spec], T=-1.0)
