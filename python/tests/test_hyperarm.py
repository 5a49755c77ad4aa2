"""pytest suite of the Python package: every bound function on a case whose answer is known (closed
forms, defining equations, the command line's results on the same inputs), bad input, the GIL."""
import json
import math
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import hyperarm as ha

CLI = os.environ.get("HYPERARM_CLI")
EXAMPLES = os.environ.get("HYPERARM_EXAMPLES")


def bessel_problem(lam=-5.0, edge="neumann"):
    # h = -lam x / 2, g = 0: K = -lam/2 Q_lam (neumann) or -lam/2 D_lam (dirichlet)
    return ha.GoursatProblem(L=1.0, edge=edge, lam=lam, h=ha.Field1.affine(0.0, -lam / 2))


# ---------------------------------------------------------------- Goursat problems
@pytest.mark.parametrize("edge", ["neumann", "dirichlet"])
@pytest.mark.parametrize("lam", [-10.0, 10.0])
def test_every_method_reaches_the_closed_form(edge, lam):
    p = bessel_problem(lam, edge)
    assert ha.has_closed_form(p)
    x = np.linspace(0, 1, 11)
    X, Y = np.meshgrid(x, x)
    inside = Y <= X
    exact = np.array([ha.closed_form(p, a, b)[0] for a, b in zip(X[inside], Y[inside])])
    tolerances = {"exact": 1e-13, "high_order": 1e-11, "marching": 2e-3, "sparse": 2e-3}
    for method, tol in tolerances.items():
        sol = ha.solve_goursat(p, method=method, grid=128, degree=20)
        assert sol.ok and sol.status == "success", sol.message
        assert sol.summary.method == method
        err = np.max(np.abs(sol(X[inside], Y[inside]) - exact))
        assert err <= tol * max(1.0, np.max(np.abs(exact))), (method, err)


def test_marching_is_second_order_and_its_estimate_is_richardson():
    p = bessel_problem(-10.0)
    errors = []
    for M in (32, 64, 128):
        sol = ha.solve_goursat(p, method="marching", grid=M)
        x, y, K = sol.grid()
        assert x.shape == y.shape == K.shape == (sol.summary.nodes,)
        exact = np.array([ha.closed_form(p, a, b)[0] for a, b in zip(x, y)])
        errors.append(np.max(np.abs(K - exact)))
        assert 0.5 < sol.summary.error_estimate / errors[-1] < 2.0
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 2.0) < 0.1), orders


def test_extrapolated_marching_is_of_order_six_between_the_nodes():
    # Dirichlet edge (even powers of H): two levels give order 6; errors off the nodes, against
    # the closed form, with the estimate near the error (an asymptotic estimate, not a bound).
    p = ha.GoursatProblem(edge="dirichlet", lam=ha.Field2.constant(12.0), h=ha.Field1.affine(0.0, -6.0))
    rng = np.random.default_rng(3)
    x = rng.uniform(0.0, 1.0, 300)
    y = x * rng.uniform(0.0, 1.0, 300)
    exact = np.array([ha.closed_form(p, a, b)[0] for a, b in zip(x, y)])
    errors = []
    for M in (32, 64, 128):
        sol = ha.solve_goursat(p, method="marching", grid=M, extrapolation=2)
        errors.append(np.max(np.abs(sol(x, y) - exact)))
        # asymptotically the error itself; near round-off (1e-12) it may fall to half of it
        ratio = sol.summary.error_estimate / errors[-1]
        assert ratio >= (0.9 if errors[-1] > 1e-12 else 0.5), ratio
        assert errors[-1] <= 1e-12 or ratio <= 2.0, ratio
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 5.7), orders
    with pytest.raises(ValueError, match="options.extrapolation"):
        ha.solve_goursat(p, method="marching", grid=30, extrapolation=2)


def test_evaluate_gives_the_derivatives_of_the_closed_form():
    p = bessel_problem(-5.0)
    sol = ha.solve_goursat(p, method="high_order")
    K, Kx, Ky = sol.evaluate(0.7, 0.2)
    assert np.allclose((K, Kx, Ky), ha.closed_form(p, 0.7, 0.2), atol=1e-11)
    assert sol(0.7, 0.2) == pytest.approx(K, abs=1e-15)


def test_bessel_series_is_the_modified_bessel_function():
    # S_0(w) = I_0(2 sqrt w) for w > 0, J_0 for w < 0; S_m(0) = 1/m!
    assert ha.bessel_series(0, 1.0) == pytest.approx(2.2795853023360673, rel=1e-15)  # I_0(2)
    assert ha.bessel_series(0, -1.0) == pytest.approx(0.22389077914123567, rel=1e-14)  # J_0(2)
    assert ha.bessel_series(2, 0.0) == pytest.approx(1 / 2, rel=1e-15)
    with pytest.raises(ValueError, match="m must be 0, 1 or 2"):
        ha.bessel_series(3, 0.0)


def test_one_variable_fields_equal_the_general_function():
    beta = lambda t: 1.0 + 3.0 * math.cos(2.0 * t)  # noqa: E731
    for of, general in ((ha.Field2.of_y(beta), lambda x, y: beta(y)), (ha.Field2.of_x(beta), lambda x, y: beta(x))):
        for method in ("marching", "sparse", "high_order"):
            common = dict(L=1.3, edge="neumann", f=lambda x, y: math.sin(x + 2 * y), h=lambda x: 0.5 + x * x,
                          g=ha.Field1.affine(0.0, 0.2))
            a = ha.solve_goursat(ha.GoursatProblem(lam=of, **common), method=method, grid=64, degree=14)
            b = ha.solve_goursat(ha.GoursatProblem(lam=ha.Field2.function(general), **common), method=method,
                                 grid=64, degree=14)
            Ka, Kb = a.grid()[2], b.grid()[2]
            assert np.max(np.abs(Ka - Kb)) <= 1e-14 * max(1.0, np.max(np.abs(Ka))), method


def test_vectorized_callables_are_called_once_per_set_of_points():
    calls = []

    def beta(y):
        calls.append(len(y))
        return 1.0 + 3.0 * np.cos(2.0 * y)

    def beta2(x, y):
        calls.append(len(x))
        return x * y + np.sin(x)

    def h(x):
        return 0.5 + x * x

    for method in ("marching", "high_order"):
        for vec, point in ((ha.Field2.of_y(beta, vectorized=True), ha.Field2.of_y(lambda y: 1.0 + 3.0 * math.cos(2.0 * y))),
                           (ha.Field2.function(beta2, vectorized=True), ha.Field2.function(lambda x, y: x * y + math.sin(x)))):
            calls.clear()
            a = ha.solve_goursat(ha.GoursatProblem(lam=vec, h=ha.Field1.function(h, vectorized=True)), method=method, grid=64)
            # once per set of points: the lattice or its lines, the edge midpoints of each lattice
            assert 1 <= len(calls) <= 3 and sum(calls) <= 65 * 65 + 96, calls
            b = ha.solve_goursat(ha.GoursatProblem(lam=point, h=h), method=method, grid=64)
            assert np.max(np.abs(a.grid()[2] - b.grid()[2])) <= 1e-14 * max(1, np.max(np.abs(b.grid()[2]))), method
    with pytest.raises(ValueError, match=r"returned 3 values for \d+ points"):
        ha.solve_goursat(ha.GoursatProblem(lam=ha.Field2.function(lambda x, y: np.zeros(3), vectorized=True)),
                         method="marching", grid=8)


def test_samples_and_fields_are_callable_on_arrays():
    t = np.linspace(0.0, 2.0, 21)
    s = ha.UniformSamples(t ** 3 - t, 0.0, 2.0)  # a cubic: interpolated exactly
    u = np.linspace(0.0, 2.0, 97)
    assert np.max(np.abs(s(u) - (u ** 3 - u))) < 1e-13
    f = ha.Field2.of_y(np.arange(5.0), 0.0, 4.0)  # samples of y on [0, 4]
    assert f.kind == "of_y"
    assert np.allclose(f(np.zeros(3), np.array([0.5, 1.5, 3.25])), [0.5, 1.5, 3.25], atol=1e-14)
    g = ha.Field1.samples(np.array([1, 2, 3, 4]), 0.0, 3.0)  # integers are real numbers too
    assert g(1.5) == pytest.approx(2.5, abs=1e-14)


def test_arrays_of_the_wrong_shape_or_dtype_are_refused():
    with pytest.raises(ValueError, match=r"1-D array, got shape \(2, 3\)"):
        ha.UniformSamples(np.zeros((2, 3)), 0.0, 1.0)
    with pytest.raises(ValueError, match="real numbers, got dtype complex128"):
        ha.Field2.of_y(np.zeros(5, dtype=complex))
    with pytest.raises(ValueError, match="real numbers, got dtype <U1"):
        ha.Field1.samples(np.array(list("abcd")))
    with pytest.raises(ValueError, match="at least 4 values"):
        ha.UniformSamples([1.0, 2.0], 0.0, 1.0)
    with pytest.raises(ValueError, match=r"outside \[0, 1\]"):
        ha.UniformSamples(np.zeros(5), 0.0, 1.0)(1.5)


def test_bad_input_raises_value_error_naming_the_field():
    with pytest.raises(ValueError, match="method must be one of"):
        ha.solve_goursat(bessel_problem(), method="bogus")
    with pytest.raises(TypeError, match="unknown option 'gird'"):
        ha.solve_goursat(bessel_problem(), gird=10)
    with pytest.raises(ValueError, match="grid"):
        ha.solve_goursat(bessel_problem(), method="marching", grid=1)
    with pytest.raises(ValueError, match=r"^a must be > 0, got -1$"):
        ha.PlantCoefficients(a=-1.0)
    with pytest.raises(ValueError, match="edge must be one of"):
        ha.GoursatProblem(edge="robin")
    with pytest.raises(ValueError, match=r"^theta must be in \[0, 1\], got 2$"):
        ha.ObserverTarget(theta=2.0)
    with pytest.raises(ValueError, match="lam must be a number, a Field2 or a callable"):
        ha.GoursatProblem(lam="five")
    with pytest.raises(ValueError, match="must return a real number"):
        ha.solve_goursat(ha.GoursatProblem(lam=lambda x, y: "x"), method="marching", grid=8)


def test_a_python_exception_in_a_coefficient_reaches_the_caller():
    def broken(x, y):
        raise ZeroDivisionError("from the coefficient")

    with pytest.raises(ZeroDivisionError, match="from the coefficient"):
        ha.solve_goursat(ha.GoursatProblem(lam=broken), method="marching", grid=8)


def test_a_numerical_failure_is_a_status():
    # 1 - H^2 lambda / 16 = 0 on the coarsest lattice: singular, no values.
    sol = ha.solve_goursat(ha.GoursatProblem(lam=ha.Field2.function(lambda x, y: 64.0)), method="marching",
                           grid=2, estimate_error=False)
    assert not sol.ok and sol.status == "singular" and "refine the grid" in sol.message
    with pytest.raises(ValueError, match="the solve failed"):
        sol(0.5, 0.1)


# ---------------------------------------------------------------- Fredholm operator
def test_fredholm_operator_solves_a_known_equation():
    # K g = int_0^l g: (I - K) g = 1 has g = 1 / (1 - l).
    op = ha.FredholmOperator(lambda s, z: 1.0, lambda s, z: 1.0, 0.5, nodes=12)
    assert op.ok, op.message
    g = op.solve(lambda s: 1.0)
    assert np.max(np.abs(g.values - 2.0)) < 1e-13
    assert g(np.array([0.1, 0.3])) == pytest.approx([2.0, 2.0], abs=1e-13)
    assert op.equation_residual(g, lambda s: 1.0) < 1e-13
    assert np.max(np.abs(op.apply(g.values) - 1.0)) < 1e-13
    same = op.solve(np.ones(len(op.nodes)))
    assert np.array_equal(same.values, g.values)
    with pytest.raises(ValueError, match="must have 12 entries, got 3"):
        op.solve(np.ones(3))


# ---------------------------------------------------------------- observer design and spectra
def default_plant():
    return ha.PlantCoefficients(a=1.0, b=-0.5, c=3.0, d=1.0, l=1.0)


def test_design_matches_the_command_line():
    if not CLI:
        pytest.skip("HYPERARM_CLI not set")
    out = subprocess.run([CLI, "gains", "--json", "--samples", "7"], check=True, capture_output=True, text=True)
    j = json.loads(out.stdout)
    d = ha.design_observer(default_plant(), ha.ObserverTarget())
    assert d.ok and d.status == "success"
    assert d.k00 == pytest.approx(j["k00"], abs=1e-14)
    assert d.k01 == pytest.approx(j["k01"], abs=1e-14)
    s = np.array(j["s"])
    assert np.max(np.abs(d.k10(s) - np.array(j["k10"]))) < 1e-14
    assert np.max(np.abs(d.k11(s) - np.array(j["k11"]))) < 1e-14
    assert d.equation_residual == pytest.approx(j["equation_residual"], rel=1e-12)


def test_error_spectrum_is_the_target():
    d = ha.design_observer(default_plant(), ha.ObserverTarget(), nodes=24)
    s = ha.error_system_spectrum(d, discretisation="collocation", N=32, modes=10, tolerance=1e-6)
    assert s.ok, s.message
    target = ha.observer_target(d, 10)
    assert ha.max_mode_error(s.eigenvalues, target, 10) < 1e-9
    assert s.spectral_abscissa == pytest.approx(-0.25, abs=1e-9)
    assert 0 <= s.error_estimate < 1e-6
    assert s.eigenvalues.dtype == np.complex128
    coarse = ha.error_system_spectrum(d, N=8, modes=10, tolerance=1e-3)
    assert coarse.status == "inaccurate" and "raise SpectrumOptions::N" in coarse.message


def test_paper_variant_is_unstable():
    # Erratum E3: the printed gains leave an eigenvalue near +1.39.
    d = ha.design_observer(default_plant(), ha.ObserverTarget(), variant="paper")
    s = ha.error_system_spectrum(d, discretisation="collocation", N=32)
    assert 1.3 < s.spectral_abscissa < 1.5


def test_controller_kernel_is_the_closed_form():
    k = ha.solve_controller_kernel(default_plant(), -4.0, method="high_order", degree=20)
    assert k.ok and k.kind == "kappa"
    for s, z in ((0.7, 0.2), (1.0, 0.5), (0.3, 0.3), (1.0, 0.0)):
        assert k.contains(s, z)
        assert np.allclose(k.at(s, z), k.exact(s, z), atol=1e-11)


# ---------------------------------------------------------------- closed loop and simulation
def test_closed_loop_spectrum_and_simulation():
    spec = ha.SegmentSpec(N=32, tip_angle=0.2)
    spec.initial_shape = lambda s: 0.1 * s * s
    loop = ha.ClosedLoop(spec)
    assert loop.ok, loop.message
    assert loop.size == 4 * 33 and loop.grid.shape == (33,)
    spectrum = ha.closed_loop_spectrum(loop, modes=8)
    assert spectrum.spectral_abscissa == pytest.approx(-0.25, abs=1e-6)
    M = loop.matrix()
    assert M.shape == (loop.size, loop.size)
    assert np.max(np.linalg.eigvals(M).real) == pytest.approx(spectrum.spectral_abscissa, abs=1e-9)
    r = ha.simulate(loop, t_end=60.0, dt=0.01, shape_times=[0.0, 30.0])
    assert r.ok and r.scheme == "exact", r.message
    assert r.t.shape == r.ql.shape == r.tau.shape
    assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(60.0)
    assert r.shapes.shape == (2, 33) and np.array_equal(r.shape_times, [0.0, 30.0])
    assert np.allclose(r.shapes[0], 0.1 * loop.grid ** 2, atol=1e-14)  # the initial shape
    assert r.observer_decay_rate == pytest.approx(r.predicted_decay_rate, rel=0.05)
    # The state settled on its reference (decay e^{-t/4}) to the grid's accuracy, O(h^2).
    assert r.final_error == pytest.approx(r.tracking_error[-1], rel=1e-12)
    assert r.final_error < 1e-3 and abs(r.ql[-1] - 0.2) < 1e-3
    # Crank-Nicolson converges to the exact scheme at order 2 (in the integrated cost).
    errors = []
    for dt in (0.02, 0.01):
        cn = ha.simulate(loop, t_end=60.0, dt=dt, scheme="crank_nicolson")
        assert cn.scheme == "crank_nicolson"
        errors.append(abs(cn.ise - r.ise))
    assert 1.7 < math.log2(errors[0] / errors[1]) < 2.3, errors
    with pytest.raises(ValueError, match=r"^dt must be > 0, got -1$"):  # the keyword as typed
        ha.simulate(loop, t_end=1.0, dt=-1.0)


# ---------------------------------------------------------------- tuning
def test_tune_and_evaluate_design_agree():
    base = ha.SegmentSpec()
    base.initial_shape = lambda s: 0.1 * s * s
    spec = ha.TuningSpec(base, [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)], N=16)
    spec.simulation.t_end = 4.0
    r = ha.tune(spec, max_evaluations=4)
    assert len(r.history) == 4
    assert r.objectives.shape == (4,)
    e = ha.evaluate_design(spec, base)
    assert e.objective == pytest.approx(r.start.objective, rel=1e-12)
    assert r.best.objective <= r.start.objective
    assert "controller.cbar" in ha.tunable_parameters()
    with pytest.raises(TypeError, match="unknown option 'max_evals'"):
        ha.tune(spec, max_evals=3)


# ---------------------------------------------------------------- modal costs
def test_modal_costs_are_the_limit_of_the_simulated_ones():
    spec = ha.SegmentSpec(N=16, tip_angle=0.2)
    spec.initial_shape = lambda s: 0.1 + 0.2 * s * s
    loop = ha.ClosedLoop(spec)
    m = ha.modal_costs(loop, 6.0)
    assert m.ok, m.message
    assert m.ise_error < 1e-5 * m.ise and m.effort_error < 1e-5 * m.effort
    assert m.spectral_abscissa == pytest.approx(-0.25, abs=1e-14)
    # The spectral loop, exact in time, converges to the modal costs (order about 3 from 16 to 32).
    errors = []
    for degree in (16, 32):
        fine = ha.SegmentSpec(N=degree, tip_angle=0.2, space="spectral")
        fine.initial_shape = spec.initial_shape
        r = ha.simulate(ha.ClosedLoop(fine), t_end=6.0, dt=0.02, scheme="exact")
        errors.append(abs(r.ise - m.ise))
    assert math.log2(errors[0] / errors[1]) > 2.5, errors
    assert r.max_abs_tau == pytest.approx(m.max_abs_tau, rel=1e-4)
    # The tuning costs take it (auto), and it refuses what it does not describe, saying why.
    ts = ha.TuningSpec(spec, [ha.Parameter("observer.theta", 0.0, 1.0, 0.5)])
    ts.simulation.t_end = 6.0
    assert (ts.modal.observer_modes, ts.modal.controller_modes) == (32, 64)  # modal_costs' defaults
    e = ha.evaluate_design(ts, spec)
    assert e.objective == pytest.approx(m.ise + 0.01 * m.effort + 0.1 * m.observer_ise, rel=1e-12)
    noisy = ha.SegmentSpec(N=16, tip_angle=0.2, sensors=ha.SensorSpec(noise=0.01))
    assert "noisy" in ha.modal_inapplicability(noisy)
    refused = ha.modal_costs(ha.ClosedLoop(noisy), 6.0)
    assert refused.status == "not_applicable" and "noisy" in refused.message
    with pytest.raises(ValueError, match=r"^observer_modes must be in \[2, 4096\], got 1$"):
        ha.modal_costs(loop, 6.0, observer_modes=1)


# ---------------------------------------------------------------- configuration files
def test_load_config_reads_the_command_lines_files():
    sc = ha.load_config(set=["plant.c=2", "observer.cbar=-3"])
    assert sc.plant.c == 2.0 and sc.observer.cbar == -3.0
    assert sc.values["plant.c"] == 2.0
    loop = ha.ClosedLoop(sc.segment)
    assert loop.ok
    r = ha.simulate(loop, **dict(sc.simulation, t_end=2.0, shape_times=[]))
    assert r.ok
    with pytest.raises(ValueError, match="plant.a"):
        ha.load_config(set=["plant.a=-1"])
    with pytest.raises(ValueError, match="unknown config key 'plant.q'.*did you mean 'plant.a'"):
        ha.load_config(set=["plant.q=1"])
    if EXAMPLES:
        robust = ha.load_config(os.path.join(EXAMPLES, "robust.toml"))
        assert robust.observer.cbar == pytest.approx(-1.7084173560949394, rel=1e-15)


# ---------------------------------------------------------------- the GIL
def test_long_solves_release_the_gil():
    p = bessel_problem(-5.0)
    done = []

    def solve():
        done.append(ha.solve_goursat(p, method="marching", grid=3000, estimate_error=False))

    t = threading.Thread(target=solve)
    ticks = 0
    start = time.perf_counter()
    t.start()
    while t.is_alive():
        ticks += 1
        time.sleep(0.0005)
    elapsed = time.perf_counter() - start
    t.join()
    assert done[0].ok
    # The main thread ran all along: about one tick per 0.5 ms (a held GIL would allow none).
    assert elapsed > 0.05
    assert ticks > 0.3 * elapsed / 0.0005, (ticks, elapsed)


def test_two_solves_in_threads_give_the_same_results():
    p = ha.GoursatProblem(lam=ha.Field2.of_y(lambda y: 2.0 + y), h=lambda x: x)
    results = [None, None]

    def run(i):
        results[i] = ha.solve_goursat(p, method="marching", grid=200).grid()[2]

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0], results[1])


def test_reprs_name_the_fields():
    assert repr(ha.PlantCoefficients()) == "PlantCoefficients(a=1.0, b=-0.5, c=3.0, d=1.0, l=1.0)"
    assert "status='success'" in repr(ha.design_observer(default_plant()))


# ---------------------------------------------------------------- robustness and sweeps
def test_robustness_matches_the_command_line(tmp_path):
    if not CLI:
        pytest.skip("HYPERARM_CLI not set")
    out = subprocess.run([CLI, "robustness", "--json", "--out", str(tmp_path), "--set", "robustness.N=12",
                          "--set", "robustness.map_points=5", "--set", "robustness.refine=0",
                          "--set", "robustness.threads=1"], check=True, capture_output=True, text=True)
    j = json.loads(out.stdout)
    sc = ha.load_config(set=["robustness.N=12"])
    a = ha.RobustnessAnalysis(sc.segment, N=12, threads=1)
    assert a.ok, a.message
    r = a.radius()
    assert r.ok and r.radius == pytest.approx(j["radius"], abs=1e-12)
    # The worst plant it reports fails: its abscissa is >= 0 (within the radius' tolerance).
    assert a.abscissa(r.worst_scale) == pytest.approx(r.worst_abscissa, abs=1e-12)
    assert r.worst_abscissa > -1e-3
    assert a.abscissa([1, 1, 1, 1]) == pytest.approx(r.nominal_abscissa, abs=1e-12)
    margins = a.margins()
    assert margins.ok and [m.parameter for m in margins.margins] == ["a", "b", "c", "d"]
    for p, m in margins.by_parameter.items():
        assert m.rise == pytest.approx(j["margins"][p]["rise"], abs=1e-12)
    grid = a.map("a", "c", 0.3, 5, 5)
    assert grid.abscissa.shape == (25,) and grid.grid.shape == (5, 5)
    assert grid.grid[2, 2] == pytest.approx(r.nominal_abscissa, abs=1e-12)  # the centre is the model
    assert grid.grid[1, 3] == grid.abscissa[1 * 5 + 3]
    with pytest.raises(ValueError, match="scale must have 4 entries"):
        a.abscissa([1, 1])
    with pytest.raises(TypeError, match="unknown option 'n'"):
        ha.RobustnessAnalysis(sc.segment, n=12)


def test_sweep_points_are_the_single_runs():
    s = ha.sweep({"plant.c": np.linspace(2.0, 4.0, 3), "controller.cbar": [-4.0, -6.0]}, N=16, threads=2)
    assert s["plant.c"].shape == (6,) and list(s["controller.cbar"][:2]) == [-4.0, -6.0]
    assert s["status"] == ["success"] * 6
    for i in range(6):
        sc = ha.load_config(set=[f"plant.c={s['plant.c'][i]!r}", f"controller.cbar={s['controller.cbar'][i]!r}",
                                 "simulation.N=16"])
        single = ha.closed_loop_spectrum(ha.ClosedLoop(sc.segment)).spectral_abscissa
        assert s["abscissa"][i] == single  # bit for bit, whatever the thread
    bad = ha.sweep({"plant.a": [-1.0, 1.0]}, N=16)
    assert bad["status"] == ["refused", "success"] and "plant.a" in bad["message"][0]
    assert math.isnan(bad["abscissa"][0])


# ---------------------------------------------------------------- the remaining bindings
def test_physical_parameters_and_the_target_spectrum():
    p = ha.PlantCoefficients.from_physical(EI=2.0, I_rho=4.0, b1=1.0, c1=-8.0, l=1.5)
    assert (p.a, p.b, p.c, p.d, p.l) == (0.5, -0.25, 2.0, 0.5, 1.5)
    # lambda_n = b/2 +- sqrt(b^2/4 - (a (n pi / l)^2 - cbar)) (MATH.md §2)
    t = ha.target_spectrum(1.0, -0.5, -2.0, 1.0, 3)
    for n in range(3):
        w2 = (n * math.pi) ** 2 + 2.0
        root = complex(0.0625 - w2) ** 0.5
        assert t[2 * n] == pytest.approx(-0.25 + root, abs=1e-15)
        assert t[2 * n + 1] == pytest.approx(-0.25 - root, abs=1e-15)
    both = ha.closed_loop_target(ha.SegmentSpec(), 6)
    assert set(np.round(both, 12)) == set(np.round(np.concatenate(
        [ha.target_spectrum(1.0, -0.5, -2.0, 1.0, 6), ha.target_spectrum(1.0, -0.5, -4.0, 1.0, 6)]), 12))


def test_kernel_problems_are_the_designs_kernels():
    plant, target = default_plant(), ha.ObserverTarget(C0=0.2, C1=-0.1)
    d = ha.design_observer(plant, target, closed_form_kernels=False, kernel_degree=20)
    assert d.ok, d.message
    for name, problem in (("k0", ha.observer_k0_problem(plant, target)), ("k1", ha.observer_k1_problem(plant, target))):
        assert ha.has_closed_form(problem)
        kernel = getattr(d, name)
        sol = kernel.solution
        x, y, K = sol.grid()
        exact = np.array([ha.closed_form(problem, a, b)[0] for a, b in zip(x, y)])
        assert np.max(np.abs(K - exact)) < 1e-11, name
    kappa = ha.controller_kappa_problem(plant, -4.0)
    assert ha.has_closed_form(kappa) and kappa.edge in ("neumann", "dirichlet")
    # A reaction profile c(s) makes the problem variable: no closed form.
    assert not ha.has_closed_form(ha.observer_k1_problem(plant, target, c=lambda s: 3.0 + s))


def test_gains_are_callable_with_their_derivative():
    d = ha.design_observer(default_plant(), ha.ObserverTarget(), nodes=24)
    s = np.linspace(0.05, 0.95, 7)
    h = 1e-5
    fd = (d.k10(s + h) - d.k10(s - h)) / (2 * h)
    assert np.max(np.abs(d.k10.derivative(s) - fd)) < 1e-7
    assert d.k10.nodes.shape == d.k10.values.shape == (24,)
    assert np.allclose(d.k10(d.k10.nodes), d.k10.values, atol=1e-13)


def test_fields_constant_and_affine():
    assert ha.Field2.constant(2.5)(np.zeros(3), np.ones(3)).tolist() == [2.5, 2.5, 2.5]
    f = ha.Field1.affine(1.0, -2.0)
    assert f.is_affine and (f.alpha, f.beta) == (1.0, -2.0) and f(0.25) == 0.5
    assert ha.Field2.of_x(lambda x: x * x)(0.5, 0.9) == 0.25
    assert ha.Field2.function(lambda x, y: x - y)(np.array([1.0, 2.0]), 0.5).tolist() == [0.5, 1.5]


def test_scenario_segments_of_an_arm():
    sc = ha.load_config(set=["simulation.segments=3", "plant.c=2"])
    assert len(sc.arm) == 3
    for seg in sc.arm:
        assert seg.plant.c == 2.0 and ha.ClosedLoop(seg).ok


def test_docstrings_carry_the_headers_and_the_defaults():
    doc = ha.solve_goursat.__doc__
    assert "method='high_order'" in doc and "degree=16" in doc
    sol = ha.solve_goursat(bessel_problem())  # the defaults the docstring names
    assert sol.summary.method == "high_order" and sol.summary.grid == 16
    assert "fourth order in the spacing" in ha.UniformSamples.__doc__  # goursat.hpp's comment
    assert "(C++: hyperarm::UniformSamples)" in ha.UniformSamples.__doc__
    assert "max-norm estimate" in ha.GoursatSummary.error_estimate.__doc__  # a member's comment


def test_multistart_is_the_best_of_its_starts_whatever_the_threads():
    base = ha.SegmentSpec()
    base.initial_shape = lambda s: 0.1 * s * s
    spec = ha.TuningSpec(base, [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)], N=12)
    spec.simulation.t_end = 3.0
    results = []
    for threads in (1, 2):
        spec.threads = threads
        results.append(ha.tune_multistart(spec, 3, max_evaluations=3))
    one, two = results
    assert len(one.starts) == 3 and 0 <= one.best < 3
    objectives = [r.best.objective for r in one.starts]
    assert one.best == int(np.argmin(objectives))
    assert [r.best.objective for r in two.starts] == objectives  # bit for bit on 1 and 2 threads
    assert one.starts[0].start.x[0] == -4.0  # start 0 is the configured start


def test_every_row_of_the_option_tables_is_a_keyword_of_its_calls():
    # The keywords come from the field tables (hyperarm/fields.hpp): each row, given its default,
    # is accepted, and an unknown keyword is refused naming the known ones.
    tables = ha.field_tables()
    problem = bessel_problem()
    for row in tables["GoursatOptions"]:
        assert ha.solve_goursat(problem, **{row["name"]: row["default"]}).ok, row["name"]
    plant, target = ha.PlantCoefficients(c=3.0, b=-0.5), ha.ObserverTarget()
    for row in tables["FredholmOptions"] + tables["ObserverDesignOptions"]:
        assert ha.design_observer(plant, target, **{row["name"]: row["default"]}).ok, row["name"]
    for row in tables["GoursatOptions"]:
        assert ha.design_observer(plant, target, **{"kernel_" + row["name"]: row["default"]}).ok, row["name"]
    loop = ha.ClosedLoop(ha.SegmentSpec(N=16, tip_angle=0.2))
    for row in tables["SimulationOptions"]:
        value = row["default"] if row["name"] != "t_end" else 1.0
        assert ha.simulate(loop, **{"t_end": 1.0, row["name"]: value}).ok, row["name"]
    for row in tables["ModalOptions"]:
        assert ha.modal_costs(loop, 6.0, **{row["name"]: row["default"]}).ok, row["name"]
    with pytest.raises(TypeError, match="unknown option 'gird'.*grid"):
        ha.solve_goursat(problem, gird=64)
    # A rule's violation names the keyword as the caller wrote it.
    with pytest.raises(ValueError, match=r"^grid must be in \[2, 32768\], got 1$"):
        ha.solve_goursat(problem, method="marching", grid=1)
    with pytest.raises(ValueError, match=r"^kernel_grid must be in \[2, 32768\], got 1$"):
        ha.design_observer(plant, target, kernel_grid=1)
    with pytest.raises(ValueError, match=r"^nodes must be in \[2, 2000\], got 1$"):
        ha.design_observer(plant, target, nodes=1)
    with pytest.raises(ValueError, match=r"^gains_tolerance must be >= 0, got -1$"):
        ha.design_observer(plant, target, gains_tolerance=-1.0)
    with pytest.raises(ValueError, match=r"^starts must be >= 1, got 0$"):
        ha.tune_multistart(ha.TuningSpec(ha.SegmentSpec(), [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)]), 0)
    # The rows say what the command line's keys say: rule, unit, help.
    grid = next(r for r in tables["GoursatOptions"] if r["name"] == "grid")
    assert grid["rule"] == "in [2, 32768]" and grid["type"] == "integer" and not grid["library_only"]
    assert next(r for r in tables["SimulationOptions"] if r["name"] == "dt")["unit"] == "s"


def test_the_default_scenario_is_the_command_lines():
    # The library's default scenario and the configuration's defaults are one: the same segment,
    # reference and initial shape, so the same closed-loop cost.
    d = ha.default_scenario()
    sc = ha.load_config(None, [])
    assert d.tip_angle == sc.segment.tip_angle == 0.2
    a = ha.simulate(ha.ClosedLoop(d), t_end=2.0, dt=0.02)
    b = ha.simulate(ha.ClosedLoop(sc.segment), t_end=2.0, dt=0.02)
    assert a.ok and b.ok and a.ise == b.ise and a.effort == b.effort


def test_results_have_success_status_and_message():
    # As SciPy's and python-control's results: `success`, `status`, `message`.
    d = ha.design_observer(ha.PlantCoefficients(), ha.ObserverTarget())
    assert d.success is True and d.ok is True and d.status == "success" and isinstance(d.message, str)
    bad = ha.design_observer(ha.PlantCoefficients(), ha.ObserverTarget(), nodes=2, gains_tolerance=1e-14)
    assert bad.success is False and bad.status != "success" and bad.message
    for cls in (ha.SimulationResult, ha.ObserverDesign, ha.SpectrumResult, ha.ClosedLoop, ha.GoursatSolution,
                ha.ModalCosts, ha.TuningResult, ha.RobustnessAnalysis):
        assert isinstance(cls.__dict__["success"], property), cls


def test_simulation_to_pandas():
    pd = pytest.importorskip("pandas")
    sc = ha.load_config(None, ["simulation.N=16", "reference.tip_angle=0.2"])
    r = ha.simulate(ha.ClosedLoop(sc.segment), t_end=2.0)
    assert r.success
    frame = r.to_pandas()
    assert isinstance(frame, pd.DataFrame) and frame.index.name == "t"
    assert list(frame.index) == list(r.t)
    assert {"ql", "tau", "q0"} <= set(frame.columns)
    assert (frame["ql"].to_numpy() == r.ql).all() and (frame["tau"].to_numpy() == r.tau).all()


# ---------------------------------------------------------------- pickling and pandas
def _same(a, b):
    """Every public attribute of a and b equal (arrays elementwise, nested results recursively)."""
    assert type(a) is type(b)
    names = [n for n in dir(a) if not n.startswith("_") and not callable(getattr(a, n))]
    assert names, type(a)
    for n in names:
        x, y = getattr(a, n), getattr(b, n)
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and np.array_equal(x, y, equal_nan=True), n
        elif isinstance(x, float) and math.isnan(x):
            assert math.isnan(y), n
        elif hasattr(x, "__getstate__") and type(x).__module__.startswith("hyperarm"):
            _same(x, y)
        else:
            assert x == y, n


def test_results_and_specs_survive_pickling():
    import copy
    import pickle

    sc = ha.load_config(None, ["simulation.N=16"])
    loop = ha.ClosedLoop(sc.segment)
    sim = ha.simulate(loop, t_end=1.0, shape_times=[0.0, 0.5])
    a = ha.RobustnessAnalysis(sc.segment, N=8, threads=1)
    spec = ha.TuningSpec(ha.SegmentSpec(), [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)], N=8)
    spec.simulation.t_end = 1.0
    objects = [sim, ha.closed_loop_spectrum(loop), ha.modal_costs(loop, 2.0), a.radius(), a.margins(),
               a.map("a", "c", 0.2, 3, 4), ha.evaluate_design(spec, ha.SegmentSpec()),
               ha.Parameter("observer.cbar", -6.0, -0.5, -2.0), ha.PlantCoefficients(a=2.0, c=-1.0, l=0.7),
               ha.ObserverTarget(cbar=-3.0, theta=0.25, C1=0.5, damping=1.5), sc.segment.controller,
               ha.solve_goursat(ha.GoursatProblem(lam=-2.0, h=1.0), method="marching", grid=16).summary]
    for obj in objects:
        back = pickle.loads(pickle.dumps(obj))
        _same(obj, back)
        _same(obj, copy.deepcopy(obj))
    assert len(sim.t) > 10 and sim.shapes.shape[0] == 2  # non-trivial states were compared
    # A state of another class or version is refused, not misread.
    state = sim.__getstate__()
    with pytest.raises(RuntimeError, match="cannot unpickle"):
        ha.SimulationResult.__new__(ha.SimulationResult).__setstate__((state[0], "0.0.0", state[2]))
    # What holds callables or a factorisation says so, as Python does.
    with pytest.raises(TypeError):
        pickle.dumps(loop)


def test_tables_to_pandas():
    pd = pytest.importorskip("pandas")
    sc = ha.load_config(None, ["simulation.N=16"])
    loop = ha.ClosedLoop(sc.segment)
    eig = ha.closed_loop_spectrum(loop)
    f = eig.to_pandas()
    assert list(f.columns) == ["real", "imag"] and len(f) == len(eig.eigenvalues)
    assert np.array_equal(f["real"].to_numpy() + 1j * f["imag"].to_numpy(), eig.eigenvalues)
    a = ha.RobustnessAnalysis(sc.segment, N=8, threads=1)
    grid = a.map("a", "c", 0.2, 3, 4)
    g = grid.to_pandas()
    assert list(g.columns) == ["a", "c", "abscissa"] and len(g) == 12
    row = g.iloc[5]  # i = 1, j = 1 in the (3, 4) grid
    assert row["a"] == grid.x_scales[1] and row["c"] == grid.y_scales[1] and row["abscissa"] == grid.grid[1, 1]
    m = a.margins().to_pandas()
    assert m.index.name == "parameter" and set(m.index) == {"a", "b", "c", "d"}
    assert {"rise", "fall", "rise_at_least", "fall_at_least"} <= set(m.columns)
    spec = ha.TuningSpec(ha.SegmentSpec(), [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)], N=8)
    spec.simulation.t_end = 1.0
    r = ha.tune(spec, max_evaluations=3)
    h = r.to_pandas(names=["controller.cbar"])
    assert len(h) == 3 and list(h["objective"]) == list(r.objectives)
    assert list(h["controller.cbar"]) == [e.x[0] for e in r.history]
    with pytest.raises(ValueError, match="names has 2 entries"):
        r.to_pandas(names=["a", "b"])
