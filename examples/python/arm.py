"""Design, prove, simulate and plot one unstable arm segment from Python (numpy + matplotlib).

    python3 examples/python/arm.py [--out DIR] [--config FILE] [--set key=value ...]

The scenario is the command line's (a TOML file and --set overrides, the same keys as `hyperarm
keys`). Steps: the observer design (kernels, gains), its spectral proof against the target, the
closed loop's spectrum, a simulation, and one figure DIR/arm.png with the tip angle, the observer
error, the torque and the shapes.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hyperarm as ha  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="hyperarm-python-out")
    ap.add_argument("--config", default=None, help="a TOML configuration (default: the built-in scenario)")
    ap.add_argument("--set", action="append", default=[], help="key=value, as on the command line")
    args = ap.parse_args()
    sc = ha.load_config(args.config, args.set)
    seg = sc.segment

    design = ha.design_observer(seg.plant, seg.observer)
    print(design)
    if not design.ok:
        raise SystemExit(f"design failed: {design.message}")
    proof = ha.error_system_spectrum(design, discretisation="collocation", N=32, modes=10, tolerance=1e-6)
    err = ha.max_mode_error(proof.eigenvalues, ha.observer_target(design, 10), 10)
    print(f"observer error spectrum: abscissa {proof.spectral_abscissa:.6f}, "
          f"10 slowest modes vs the target {err:.1e} (estimate {proof.error_estimate:.1e})")

    loop = ha.ClosedLoop(seg)
    if not loop.ok:
        raise SystemExit(f"closed loop failed: {loop.message}")
    spectrum = ha.closed_loop_spectrum(loop, modes=10)
    print(f"closed loop ({seg.controller.type}): abscissa {spectrum.spectral_abscissa:.6f}")
    sim = dict(sc.simulation)
    r = ha.simulate(loop, **sim)
    print(r)
    if not r.ok:
        raise SystemExit(f"simulation failed: {r.message}")

    os.makedirs(args.out, exist_ok=True)
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    ax[0, 0].plot(r.t, r.ql, label="q(t, l)")
    ax[0, 0].plot(r.t, r.qhl, "--", label="observer")
    if seg.tip_angle is not None:
        ax[0, 0].axhline(seg.tip_angle, color="k", lw=0.5, label="reference")
    ax[0, 0].set(title="tip angle", xlabel="t")
    ax[0, 0].legend()
    ax[0, 1].semilogy(r.t, np.maximum(r.observer_error, 1e-16))
    ax[0, 1].semilogy(r.t, r.observer_error[1] * np.exp(-design.predicted_decay_rate * (r.t - r.t[1])), "k:",
                      label=f"predicted decay {design.predicted_decay_rate:.3f}")
    ax[0, 1].set(title="observer error ||q - q^||", xlabel="t")
    ax[0, 1].legend()
    ax[1, 0].plot(r.t, r.tau)
    ax[1, 0].set(title="torque tau", xlabel="t")
    for t, q in zip(r.shape_times, r.shapes):
        ax[1, 1].plot(loop.grid, q, label=f"t = {t:g}")
    ax[1, 1].set(title="shape q(t, s)", xlabel="s")
    ax[1, 1].legend()
    fig.tight_layout()
    path = os.path.join(args.out, "arm.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
