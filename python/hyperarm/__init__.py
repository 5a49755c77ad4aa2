"""hyperarm: boundary observers and boundary control of continuum arm segments by backstepping.

The names mirror the C++ library one to one (the headers in lib/include/hyperarm document both):
GoursatProblem, solve_goursat, Field1/Field2, PlantCoefficients, ObserverTarget, design_observer,
error_system_spectrum, SegmentSpec, ClosedLoop, simulate, TuningSpec, tune, load_config, ...
Enums are their names ('dirichlet', 'marching'), options are keyword arguments with the C++
defaults, `lambda` is spelled `lam`. Bad input raises ValueError naming the field; a numerical
failure is a status ('singular', 'inaccurate', ...) with a message, as in C++.

    >>> import hyperarm as ha
    >>> p = ha.GoursatProblem(L=1.0, edge='neumann', lam=-5.0, h=ha.Field1.affine(0.0, 2.5))
    >>> sol = ha.solve_goursat(p, method='high_order')
    >>> round(float(sol(0.7, 0.2)), 6) == round(ha.closed_form(p, 0.7, 0.2)[0], 6)
    True
"""
try:
    from ._core import *  # noqa: F401,F403
    from ._core import __doc__ as _core_doc  # noqa: F401
    from ._core import __version__  # CMake's project() version, compiled into the extension
    from .env import ArmEnv, Box, VectorArmEnv  # noqa: F401
    from . import lti  # noqa: F401
    from . import _core as _core_module
    from ._arguments import readable as _readable
except ImportError as _error:  # an unbuilt, partly built or foreign-interpreter package
    import os as _os

    raise ImportError(
        "hyperarm: the compiled part (hyperarm/_core*.so) is missing or does not load ("
        + str(_error)
        + "). Install the package with `pip install --no-build-isolation .` from the source "
        "tree (in a `/usr/bin/python3 -m venv --system-site-packages` environment, Debian's interpreter with numpy), or build it in place "
        "with `cmake --build build --target hyperarm_python` and use PYTHONPATH=build/python. "
        "This package was imported from " + _os.path.dirname(__file__) + "."
    ) from _error



def _simulation_to_pandas(self):
    """The recorded time series as a pandas DataFrame indexed by t (columns q0, ql, qh0, qhl, tau,
    observer_error: those recorded at every t). Needs pandas."""
    import numpy as np
    import pandas as pd

    t = np.asarray(self.t)
    columns = {}
    for name in ("q0", "ql", "qh0", "qhl", "tau", "observer_error"):
        values = np.asarray(getattr(self, name))
        if values.ndim == 1 and len(values) == len(t):
            columns[name] = values
    return pd.DataFrame(columns, index=pd.Index(t, name="t"))


SimulationResult.to_pandas = _simulation_to_pandas  # noqa: F405


def _spectrum_to_pandas(self):
    """The eigenvalues as a pandas DataFrame, one row each in the result's order (slowest first),
    with columns real and imag. Needs pandas."""
    import numpy as np
    import pandas as pd

    values = np.asarray(self.eigenvalues)
    return pd.DataFrame({"real": values.real, "imag": values.imag})


def _map_to_pandas(self):
    """The map in long form: one row per grid point, columns named by the two parameters (their
    scale factors, as x_scales and y_scales) and abscissa. Needs pandas."""
    import numpy as np
    import pandas as pd

    x, y = np.meshgrid(np.asarray(self.x_scales), np.asarray(self.y_scales), indexing="ij")
    return pd.DataFrame({self.x: x.ravel(), self.y: y.ravel(), "abscissa": np.asarray(self.abscissa).ravel()})


def _margins_to_pandas(self):
    """The margins as a pandas DataFrame indexed by parameter, columns rise, fall, rise_at_least,
    fall_at_least. Needs pandas."""
    import pandas as pd

    columns = ("rise", "fall", "rise_at_least", "fall_at_least")
    frame = pd.DataFrame.from_dict(
        {m.parameter: {c: getattr(m, c) for c in columns} for m in self.margins}, orient="index")
    frame.index.name = "parameter"
    return frame


def _tuning_to_pandas(self, names=None):
    """The optimisation's history as a pandas DataFrame, one row per evaluation in order: the
    parameters (columns `names`, default x0, x1, ...; pass spec.parameters' names), objective,
    feasible, reason, time_s and the objective's terms. Needs pandas."""
    import pandas as pd

    rows = []
    for e in self.history:
        x = list(e.x)
        labels = list(names) if names is not None else ["x%d" % i for i in range(len(x))]
        if len(labels) != len(x):
            raise ValueError("names has %d entries for %d parameters" % (len(labels), len(x)))
        row = dict(zip(labels, x))
        row.update(objective=e.objective, feasible=e.feasible, reason=e.reason, time_s=e.time_s)
        row.update(e.terms)
        rows.append(row)
    frame = pd.DataFrame(rows)
    frame.index.name = "evaluation"
    return frame


SpectrumResult.to_pandas = _spectrum_to_pandas  # noqa: F405
StabilityMap.to_pandas = _map_to_pandas  # noqa: F405
Margins.to_pandas = _margins_to_pandas  # noqa: F405
TuningResult.to_pandas = _tuning_to_pandas  # noqa: F405


def sweep(over, config=None, set=(), N=None, threads=None, radius=False):
    """The closed loop over a grid of configuration keys: the command line's `sweep`, from Python,
    with its metrics (point_metrics, the same calls).

    over: {key: values} (any numeric key of `hyperarm keys`, e.g. {'plant.c': np.linspace(2, 4, 9)});
    the Cartesian product of the values is swept, the last key fastest. config, set: the scenario
    (a TOML file and key=value overrides) every point starts from; N: simulation.N (default: the
    scenario's); radius: the robust radius too (robustness.*). Points run on `threads` threads
    (default: all cores; the solves release the GIL). Returns a dict of numpy arrays, one entry per
    point: the swept values under their keys, each metric of PointMetrics.names(radius) (abscissa,
    observer_abscissa, objective, tracking_ise, effort, observer_ise, gain_norms, final_error,
    max_abs_tau, radius; NaN where a point failed), the list 'status' ('success', 'failed' or
    'refused', as in points.csv) and the list 'message' (why, or the evaluation's note).
    """
    import itertools
    import os
    from concurrent.futures import ThreadPoolExecutor

    import numpy as np

    keys = list(over)
    grids = [np.asarray(over[k], dtype=float).ravel() for k in keys]
    points = list(itertools.product(*grids))
    base = [str(s) for s in set] + ([f"simulation.N={int(N)}"] if N is not None else [])
    names = PointMetrics.names(radius)

    def one(point):
        try:
            sc = load_config(config, base + [f"{k}={v!r}" for k, v in zip(keys, point)])
        except ValueError as e:
            return [float("nan")] * len(names), "refused", str(e)
        # One thread per point: the point's own solves run serially, as the command line's do.
        tuning = sc.tuning
        tuning.threads = 1
        robustness = sc.robustness
        robustness.threads = 1
        simulation = SimulationOptions(**sc.simulation)
        try:
            m = point_metrics(sc.segment, sc.spectrum_options, tuning, simulation, robustness if radius else None)
        except ValueError as e:
            return [float("nan")] * len(names), "refused", str(e)
        if not m.ok:
            return [float("nan")] * len(names), "failed", m.message
        d = m.as_dict(radius)
        return [d[n] for n in names], "success", m.message

    with ThreadPoolExecutor(max_workers=threads or os.cpu_count() or 1) as pool:
        rows = list(pool.map(one, points))
    out = {k: np.array([p[i] for p in points]) for i, k in enumerate(keys)}
    for j, n in enumerate(names):
        out[n] = np.array([r[0][j] for r in rows])
    out["status"] = [r[1] for r in rows]
    out["message"] = [r[2] for r in rows]
    return out


# The library's functions with readable errors for arguments of the wrong type (_arguments.py).
for _name in [n for n in dir(_core_module) if not n.startswith("_")]:
    _fn = getattr(_core_module, _name)
    if type(_fn).__name__ == "builtin_function_or_method" and globals().get(_name) is _fn:
        globals()[_name] = _readable(_fn, _core_module)
del _name, _fn
