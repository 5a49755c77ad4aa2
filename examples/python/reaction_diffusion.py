"""PDEControlGym's reaction-diffusion kernel, by hyperarm and by first-order numpy loops.

The backstepping kernel of u_t = u_xx + beta(x) u (the gym's example, beta(y) = 50 cos(8 arccos y))
solves, on 0 <= y <= x <= 1,

    k_xx - k_yy = beta(y) k,   k(x, 0) = 0,   k(x, x) = -1/2 int_0^x beta,

and the control law is U(t) = int_0^1 k(1, y) u(t, y) dy: the gain row k(1, y). The gym hands beta
over as samples on its spatial grid; so does this script (Field2.of_y from samples, interpolated
to fourth order). Both baselines below are first-order schemes in characteristic coordinates
xi = x + y, eta = x - y (G_{xi eta} = beta G / 4), written as numpy users write them: a loop over
the nodes (the way the gym's solver is written), and the same scheme vectorised along rows.

    python3 examples/python/reaction_diffusion.py [--nx 201] [--repeat 7]

prints the time (median of --repeat runs, one process, one core) and the relative error (against
hyperarm's high-order solution at degree 40, itself converged to about 1e-15) of each solver, the
ratios, and a few values of the gain row k(1, y).
"""
import argparse
import math
import statistics
import time

import numpy as np

import hyperarm as ha


def beta_of(y):
    return 50.0 * np.cos(8.0 * np.arccos(np.clip(y, -1.0, 1.0)))


def diagonal(x):
    # -1/2 int_0^x 50 T_8 = -25 (T_9(x)/9 - T_7(x)/7)
    t = np.arccos(np.clip(x, -1.0, 1.0))
    return -25.0 * (np.cos(9 * t) / 9.0 - np.cos(7 * t) / 7.0)


def first_order_loops(beta_samples, n):
    """G on the characteristic lattice (xi_i, eta_j) = (i d, j d), d = 1/(n - 1), 0 <= j <= i <= 2(n-1) - j;
    G(i, j) = G(i-1, j) + G(i, j-1) - G(i-1, j-1) + d^2/4 beta G at (i-1, j-1): first order.
    Returns k(1, y) at y_j = j d (the nodes with x = (xi + eta)/2 = 1)."""
    m = n - 1
    d = 1.0 / m
    G = np.zeros((2 * m + 1, m + 1))
    for i in range(2 * m + 1):
        G[i, 0] = diagonal(0.5 * i * d)  # eta = 0: y = x
    for j in range(1, m + 1):
        G[j, j] = 0.0  # eta = xi: y = 0
        for i in range(j + 1, 2 * m - j + 1):
            # node (i-1, j-1) is at y = (xi - eta)/2 = (i - j) d / 2: beta by linear interpolation
            y = 0.5 * (i - j) * d
            k = min(int(y * m), m - 1)
            r = y * m - k
            b = (1 - r) * beta_samples[k] + r * beta_samples[k + 1]
            G[i, j] = G[i - 1, j] + G[i, j - 1] - G[i - 1, j - 1] + 0.25 * d * d * b * G[i - 1, j - 1]
    # x = 1: xi + eta = 2m d, i.e. i = 2m - j; y = (i - j) d / 2 = (m - j) d
    row = np.array([G[2 * m - j, j] for j in range(m + 1)])  # y = 1 - j d
    return row[::-1]


def first_order_rows(beta_samples, n):
    """The same scheme vectorised along each row eta = const (a cumulative sum in xi)."""
    m = n - 1
    d = 1.0 / m
    G = np.zeros((2 * m + 1, m + 1))
    xi = np.arange(2 * m + 1) * d
    G[:, 0] = diagonal(0.5 * xi)
    grid = np.linspace(0.0, 1.0, n)
    for j in range(1, m + 1):
        i = np.arange(j + 1, 2 * m - j + 1)
        b = np.interp(0.5 * (i - j) * d, grid, beta_samples)
        step = G[i, j - 1] - G[i - 1, j - 1] + 0.25 * d * d * b * G[i - 1, j - 1]
        G[j, j] = 0.0
        G[i, j] = np.cumsum(step)
    row = np.array([G[2 * m - j, j] for j in range(m + 1)])
    return row[::-1]


def median_time(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=201, help="grid points per side (the gym's 201)")
    ap.add_argument("--repeat", type=int, default=7, help="runs per solver; the median is reported")
    ap.add_argument("--check", action="store_true", help="exit 1 unless hyperarm is 100x more accurate")
    args = ap.parse_args()
    n = args.nx
    y = np.linspace(0.0, 1.0, n)
    beta_samples = beta_of(y)

    reference = ha.solve_goursat(ha.GoursatProblem(edge="dirichlet", lam=ha.Field2.of_y(beta_of, vectorized=True),
                                                   h=ha.Field1.function(diagonal, vectorized=True)),
                                 method="high_order", degree=40)
    assert reference.ok, reference.message
    exact_row = reference(np.ones(n), y)
    scale = np.max(np.abs(exact_row))

    def rel(row):
        return np.max(np.abs(row - exact_row)) / scale

    problem = ha.GoursatProblem(edge="dirichlet", lam=ha.Field2.of_y(beta_samples, 0.0, 1.0),
                                h=ha.Field1.samples(diagonal(y), 0.0, 1.0))
    # beta and the diagonal data as numpy functions, called once per set of points (vectorized)
    problem_fn = ha.GoursatProblem(edge="dirichlet", lam=ha.Field2.of_y(beta_of, vectorized=True),
                                   h=ha.Field1.function(diagonal, vectorized=True))
    rows = []
    t, row = median_time(lambda: first_order_loops(beta_samples, n), max(1, args.repeat // 2))
    rows.append(("numpy, first-order loop over the nodes", t, rel(row)))
    t, row = median_time(lambda: first_order_rows(beta_samples, n), args.repeat)
    rows.append(("numpy, first-order, vectorised rows", t, rel(row)))
    for label, p, opts in (
        ("hyperarm marching, beta samples (of_y)", problem, dict(method="marching", grid=n - 1)),
        ("hyperarm marching, no error estimate", problem, dict(method="marching", grid=n - 1, estimate_error=False)),
        ("hyperarm marching, beta(y) numpy-vectorised", problem_fn, dict(method="marching", grid=n - 1)),
        ("hyperarm marching, extrapolation=2 (order 6)", problem_fn,
         dict(method="marching", grid=n - 1, extrapolation=2)),
        ("same, estimate_error=False", problem_fn,
         dict(method="marching", grid=n - 1, extrapolation=2, estimate_error=False)),
        ("hyperarm high_order n = 28, numpy-vectorised", problem_fn, dict(method="high_order", degree=28)),
        ("hyperarm high_order n = 32, numpy-vectorised", problem_fn, dict(method="high_order", degree=32)),
    ):
        t, sol = median_time(lambda: ha.solve_goursat(p, **opts), args.repeat)
        assert sol.ok, sol.message
        rows.append((label, t, rel(sol(np.ones(n), y))))

    base_t, base_e = rows[0][1], rows[0][2]
    print(f"k_xx - k_yy = beta(y) k on {n} x {n}; times are medians of {args.repeat} runs")
    print(f"{'solver':48s} {'time':>10s} {'rel. error':>11s} {'faster':>8s} {'smaller error':>14s}")
    for label, t, e in rows:
        print(f"{label:48s} {1e3 * t:8.3f} ms {e:11.2e} {base_t / t:7.0f}x {base_e / e:13.0f}x")
    sol = ha.solve_goursat(problem, method="marching", grid=n - 1)
    print("gain row k(1, y):", ", ".join(f"k(1, {v:.2f}) = {float(sol(1.0, v)):+.5f}" for v in (0.0, 0.25, 0.5, 0.75, 1.0)))
    if args.check and not rows[2][2] * 100 <= base_e:
        raise SystemExit("hyperarm's marching is not 100x more accurate than the first-order loop")


if __name__ == "__main__":
    main()
