#!/usr/bin/env python3
"""A hostile probe of the command line: every command through the classes of input that once broke
its contract (a hang inside a documented range, success with an inaccurate, null or non-finite
result, work past the limits, configs that do not reload, options that disagree with their keys,
stale outputs) and the general groups (every numeric key given NaN, infinity and a wrong type,
unknown keys, malformed files, output-directory errors).

The contract, checked on every invocation:
  * it ends within its time bound, with exit 0 (success), 2 (refused input) or 3 (a numerical
    failure with a message), never a crash, a signal or an internal error;
  * exit 2 says `error:` and, where the case names a key, names it as the user wrote it;
  * a successful --json output is valid JSON, and for the design commands (kernel, gains,
    spectrum, kernel-system, simulate) carries no null and no non-finite number;
  * an output directory holds no temporary file and no lock after the command.

Usage: probe.py PATH/TO/hyperarm [EXAMPLES_DIR]. Prints the count of invocations and groups and
every breach; exits 1 on a breach. Bounded: about two minutes on two cores.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

CLI = os.path.abspath(sys.argv[1])
EXAMPLES = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "examples"))
WORK = tempfile.mkdtemp(prefix="hyperarm_probe_")
OUT = os.path.join(WORK, "out")
DESIGN = {"kernel", "gains", "spectrum", "kernel-system", "simulate"}
# The time bounds scale for slow builds (CI's sanitizer run sets HYPERARM_TIME_FACTOR=10).
TIME_FACTOR = float(os.environ.get("HYPERARM_TIME_FACTOR", "1"))
NULL_ALLOWED = set()  # no success carries a null

count = 0
groups = []
breaches = []


def bad_values(node, path=""):
    """Paths of the nulls and non-finite numbers in a JSON value."""
    if node is None:
        return [] if path.rsplit(".", 1)[-1] in NULL_ALLOWED else [path]
    if isinstance(node, float):
        return [] if math.isfinite(node) else [path]
    if isinstance(node, dict):
        return [p for k, v in node.items() for p in bad_values(v, path + "." + k)]
    if isinstance(node, list):
        return [p for i, v in enumerate(node) for p in bad_values(v, "%s[%d]" % (path, i))]
    return []


def probe(group, args, codes=(0, 2, 3), needle=None, timeout=60, json_out=False, env=None):
    """Runs one invocation and checks the contract; returns (exit code, stdout, stderr)."""
    global count
    count += 1
    if not groups or groups[-1] != group:
        groups.append(group)
    shutil.rmtree(OUT, ignore_errors=True)
    argv = [CLI] + args + (["--json"] if json_out else [])
    shown = " ".join(args)
    t0 = time.monotonic()
    bound = timeout * TIME_FACTOR
    try:  # (subprocess.run kills the command when the bound is passed)
        p = subprocess.run(argv, capture_output=True, text=True, timeout=bound, cwd=WORK,
                           env=None if env is None else dict(os.environ, **env))
    except subprocess.TimeoutExpired:
        breaches.append("%s: %s did not end within %g s" % (group, shown, bound))
        return None, "", ""
    code, out, err = p.returncode, p.stdout, p.stderr

    def breach(what):
        breaches.append("%s: %s: %s (exit %d, %.1f s)\n    %s" % (group, shown, what, code, time.monotonic() - t0,
                                                              err.strip().splitlines()[-1:] if err.strip() else ""))

    if code not in (0, 2, 3):
        breach("exit code %d" % code)
    elif code not in codes:
        breach("expected exit %s" % (codes,))
    if "internal error" in err:
        breach("internal error")
    if code == 2 and "error:" not in err:
        breach("a refusal without an error message")
    if needle and needle not in err + out:
        breach("the message does not say %r" % needle)
    if json_out and code == 0:
        try:
            j = json.loads(out)
        except ValueError:
            breach("--json output is not JSON")
            j = None
        if j is not None and args[0] in DESIGN:
            bad = bad_values(j)
            if bad:
                breach("success carries null or non-finite values at " + ", ".join(bad[:4]))
    if os.path.isdir(OUT):
        left = [f for f in os.listdir(OUT) if ".tmp" in f or f == ".hyperarm.lock"]
        if left:
            breach("left behind: " + ", ".join(left))
    return code, out, err


def keys():
    return json.loads(subprocess.run([CLI, "keys", "--json"], capture_output=True, text=True, check=True).stdout)


def main():
    out = ["--out", OUT]
    tune_toml = os.path.join(EXAMPLES, "tune.toml")

    # 1. Loops on a tolerance end, whatever the tolerance.
    for tol in ("1e-17", "1e-300", "0"):
        probe("loops end", ["robustness", "--set", "robustness.tolerance=" + tol, "--set", "robustness.parameters=a",
                            "--set", "robustness.refine=0", "--set", "robustness.threads=1", "--set",
                            "robustness.N=8", "--set", "robustness.map_points=2"] + out, timeout=60)
    # 2. No success with an accuracy that could not be estimated (every small lattice and degree).
    for method in ("marching", "sparse"):
        for grid in range(2, 10):
            probe("no unverified success", ["kernel", "--method", method, "--grid", str(grid)], json_out=True)
    for n in range(4, 10):
        probe("no unverified success", ["spectrum", "--set", "spectrum.N=%d" % n], json_out=True)
    for n in range(4, 8):
        probe("no unverified success", ["spectrum", "--system", "closed_loop", "--set", "simulation.N=%d" % n],
              json_out=True)
    # 3. No success with nulls or non-finite values at the ends of the ranges.
    for key, value in (("plant.c", "1e308"), ("plant.c", "-1e308"), ("plant.a", "1e-300"), ("plant.a", "1e300"),
                       ("plant.b", "-1e300"), ("plant.l", "1e-300"), ("plant.l", "1e6"), ("plant.d", "1e-300"),
                       ("observer.cbar", "-1e300"), ("observer.C0", "1e300"), ("controller.cbar", "-1e300")):
        for command in ("kernel", "gains", "spectrum"):
            probe("no null success", [command, "--set", key + "=" + value], json_out=True)
    # 4. Limits for single solves and whole campaigns.
    for command in (["kernel"], ["gains"], ["spectrum"], ["simulate"] + out, ["tune", tune_toml] + out,
                    ["robustness"] + out, ["sweep", "--over", "plant.c=2:4:3"] + out, ["run"] + out,
                    ["export"] + out):
        probe("limits", command + ["--set", "limits.seconds=1e-300"], codes=(2,), needle="limits.seconds")
    probe("limits", ["robustness", "--set", "robustness.map_points=1000"] + out, codes=(2,), needle="limits.seconds")
    probe("limits", ["sweep", "--threads", "1", "--over", "simulation.N=100:1600:2"] + out, codes=(2,),
          needle="limits.seconds")
    many = os.path.join(WORK, "many.toml")
    with open(many, "w") as f:
        f.write("[simulation]\nN = 8\n" + "[[segment]]\n" * 101)
    probe("limits", ["kernel", many], codes=(2,), needle="simulation.segments")
    # 5. Options go through their keys' rules.
    for option, value in (("--grid", "0"), ("--grid", "-1"), ("--grid", "1e9"), ("--grid", "x"), ("--degree", "0"),
                          ("--degree", "1000"), ("--method", "bogus")):
        probe("options are keys", ["kernel", option, value], codes=(2,), needle="kernel.")
    for spec in ("plant.c=-1.7e308:1.7e308:3", "plant.c=nan:1:2", "plant.c=1:inf:2", "plant.c=2:1:2", "plant.q=1:2:2"):
        code, _, _ = probe("options are keys", ["sweep", "--threads", "1", "--over", spec] + out)
        if code == 0:  # every point of the grid is a finite number
            with open(os.path.join(OUT, "points.csv")) as f:
                values = [line.split(",")[1] for line in f.read().splitlines()[1:]]
            if not values or not all(math.isfinite(float(v)) for v in values):
                breaches.append("options are keys: --over %s yields the points %s" % (spec, values))
    probe("options are keys", ["tune", tune_toml, "--set", "tuning.algorithm=G_MLSL_LDS", "--set",
                               "tuning.local_algorithm=G_MLSL_LDS"] + out, codes=(2,), needle="local_algorithm")
    probe("options are keys", ["simulate", "--set", "simulation.scheme=exact", "--set", "sensors.noise=0.01"] + out,
          codes=(2,), needle="simulation.scheme")
    # 6. Written configs reload: a tuned design with a segment override and an odd text.
    code, _, _ = probe("configs reload", ["tune", tune_toml, "--set", "simulation.segments=3", "--set",
                                          "segment[2].plant.l=0.8", "--set", 'robustness.compare=a "b" \\c',
                                          "--set", "tuning.max_evaluations=3"] + out, codes=(0,))
    if code == 0:
        best = os.path.join(WORK, "best.toml")
        shutil.copy(os.path.join(OUT, "best.toml"), best)
        probe("configs reload", ["simulate", best, "--set", "simulation.t_end=1"] + out, codes=(0,))
    for name in sorted(os.listdir(EXAMPLES)):
        if name.endswith(".toml"):
            probe("configs reload", ["kernel", os.path.join(EXAMPLES, name)], codes=(0,), json_out=True)
    # 7. The robust radius reported is not above its converged value (0.14050 for robust.toml).
    code, text, _ = probe("converged radius", ["robustness", os.path.join(EXAMPLES, "robust.toml"), "--set",
                                                "robustness.map_points=2"] + out, codes=(0,), json_out=True)
    if code == 0 and json.loads(text)["radius"] > 0.1406:
        breaches.append("converged radius: robust.toml reports %g > 0.1406" % json.loads(text)["radius"])
    # 8. Output directories: a file in the way, a lock of a live process, a missing directory.
    blocker = os.path.join(WORK, "file")
    open(blocker, "w").close()
    probe("output directories", ["simulate", "--out", blocker], codes=(2,))
    probe("output directories", ["simulate", "--out", os.path.join(blocker, "sub")], codes=(2,))
    os.makedirs(OUT, exist_ok=True)
    locked = os.path.join(WORK, "locked")
    os.makedirs(locked, exist_ok=True)
    with open(os.path.join(locked, ".hyperarm.lock"), "w") as f:
        f.write("%d\n" % os.getpid())
    probe("output directories", ["simulate", "--out", locked], codes=(2,), needle=str(os.getpid()))
    os.remove(os.path.join(locked, ".hyperarm.lock"))
    # 9. Every numeric key: NaN, infinity and a word are refused naming the key.
    for k in keys():
        if k["kind"] not in ("number", "integer") or k["key"].startswith("tuning.bounds."):
            continue
        for value in ("nan", "inf", "word"):
            probe("every numeric key", ["kernel", "--set", "%s=%s" % (k["key"], value)], codes=(2,), needle=k["key"],
                  timeout=30)
    # 10. Unknown keys, malformed and odd files.
    for s in ("plant.q=1", "plant=1", "=1", "plant.a", "segment[0].plant.a=1", "segment[x].plant.a=1"):
        probe("unknown and malformed", ["kernel", "--set", s], codes=(2,))
    for text in ("[plant\na = 1", "plant.a = [1, 2]", "[plant]\na = 'x'", "\x00\x01", "[[segment]]\nplant.a = -1"):
        bad = os.path.join(WORK, "bad.toml")
        with open(bad, "w") as f:
            f.write(text)
        probe("unknown and malformed", ["kernel", bad], codes=(2,))
    probe("unknown and malformed", ["kernel", "/dev/zero"], codes=(2,))
    probe("unknown and malformed", ["kernel", os.path.join(WORK, "missing.toml")], codes=(2,))
    # 11. Hostile profiles of a tapered segment: refused naming the profile, or a failure status; a
    #     success never carries a null or non-finite value.
    cone, poly, table = "taper.law=cone", "taper.law=polynomial", "taper.law=table"
    five = "taper.positions=0,0.25,0.5,0.75,1"
    for sets, needle in (([cone, "taper.radius_ratio=0"], "taper.radius_ratio"),
                         ([cone, "taper.radius_ratio=1e-300"], "taper."),
                         ([cone, "taper.radius_ratio=1e300"], "taper.radius_ratio"),
                         ([poly, "taper.stiffness=1,-1.5"], "taper.stiffness"),
                         ([poly, "taper.inertia=0"], "taper.inertia"),
                         ([poly, "taper.inertia=1e-300"], None),
                         ([poly, "taper.foundation=1e300"], None),
                         ([poly, "taper.stiffness=1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1e3"], None),
                         ([table], "taper.positions"),
                         ([table, "taper.positions=0,0.5,0.5,1"], "taper.positions"),
                         ([table, "taper.positions=-1,1"], "taper.positions"),
                         ([table, five, "taper.stiffness=1,2"], "taper.stiffness"),
                         ([table, five, "taper.stiffness=1,1,5,1,1", "taper.fit_degree=2"], "taper.stiffness"),
                         ([table, five, "taper.inertia=1,1,-1,1,1"], "taper.inertia"),
                         ([table, five, "taper.stiffness=1,1.1,1.3,1.2,1", "taper.fit_tolerance=1e-300"], "taper.fit_tolerance"),
                         ([table, five, "taper.fit_degree=9"], "taper.fit_degree"),
                         ([table, five, "taper.stiffness=1e300,1e300,1e300,1e300,1e300"], None)):
        args = [a for kv in sets for a in ("--set", kv)]
        for command in ("kernel", "gains", "spectrum"):
            probe("hostile profiles", [command] + args, codes=(0, 2, 3), needle=needle, json_out=True)

    # 12. The export, the taper laws and the arm under hostile input: overflow is no stability,
    #     work is bounded, input a command would not read is refused, a segment's rule names it,
    #     the compile takes any path, and an export leaves no file of the previous one.
    small = ["--set", "simulation.N=16"]
    for sets, needle in ((["export.sample_period=5e2"], "export.sample_period"),
                         (["export.sample_period=1e300"], "export.sample_period"),
                         (["export.degree=400", "limits.seconds=20"], "export.degree = 400"),
                         (["export.order=99999"], "export.order must be at most the observer's")):
        probe("export, taper and arm", ["export"] + small + [a for kv in sets for a in ("--set", kv)] +
              ["--out", OUT], codes=(2,), needle=needle)
    probe("export, taper and arm", ["export", "--check"] + small + ["--set", "simulation.t_end=1e6", "--set",
                                              "limits.seconds=100", "--out", OUT], codes=(2,), needle="simulation.t_end")
    probe("export, taper and arm", ["export", "--check", "--set", "export.sample_period=1e-8", "--out", OUT],
          codes=(2,), needle="samples")
    quoted = os.path.join(WORK, "it's a dir")
    os.makedirs(quoted, exist_ok=True)
    probe("export, taper and arm", ["export", "--check"] + small + ["--set", "simulation.t_end=0.5", "--out", OUT],
          codes=(0,), env={"TMPDIR": quoted}, timeout=120)
    for law, key in (("cone", "taper.stiffness=-1,2"), ("polynomial", "taper.positions=0,1"),
                     ("table", "taper.radius_ratio=-3"), ("uniform", "taper.fit_degree=3")):
        probe("export, taper and arm", ["kernel", "--set", "taper.law=" + law, "--set", key], codes=(2,),
              needle=key.split("=")[0])
    for command in ("kernel", "gains", "spectrum"):
        probe("export, taper and arm", [command, "--set", "segment[1].plant.c=5"], codes=(2,), needle="segment[1].plant.c")
        probe("export, taper and arm", [command, "--set", "simulation.segments=2"], codes=(2,), needle="2 segments")
    probe("export, taper and arm", ["robustness", "--set", "simulation.segments=3", "--out", OUT], codes=(2,),
          needle="simulation.segments = 3")
    for key in ("export.degree=4:8:2", "limits.seconds=10:20:2", "tuning.max_evaluations=5:9:2"):
        probe("export, taper and arm", ["sweep", "--over", key, "--out", OUT], codes=(2,), needle=key.split("=")[0])
    two = ["--set", "simulation.segments=2", "--set", "simulation.t_end=0.1"]
    for sets, needle in ((["segment[2].plant.b=0.5"], "segment[2].plant.b"),
                         (["segment[2].observer.cbar=0.5"], "segment[2].observer.cbar"),
                         (["segment[1].controller.cbar=1"], "segment[1].controller.cbar"),
                         (["segment[2].taper.law=polynomial", "segment[2].taper.stiffness=1,-1.5"], "segment[2].taper.stiffness"),
                         (["segment[1].plant.a=2", "segment[1].plant.EI=3"], "segment[1].plant: give either")):
        probe("export, taper and arm", ["simulate"] + two + [a for kv in sets for a in ("--set", kv)] + ["--out", OUT],
              codes=(2,), needle=needle)
    stale = os.path.join(WORK, "stale")
    probe("export, taper and arm", ["export"] + small + ["--set", "simulation.segments=2", "--out", stale], codes=(0,),
          timeout=120)
    probe("export, taper and arm", ["export"] + small + ["--out", stale], codes=(0,), timeout=120)
    left = sorted(f for f in os.listdir(stale) if f.startswith("hyperarm_controller_"))
    if left:
        breaches.append("export, taper and arm: a one-segment export left the previous arm's %s" % left)

    # 13. The nonlinear plant and the designs about an equilibrium: a set point no equilibrium holds is
    #     a failure naming it, never a success; the stepped plant refuses the schemes it cannot take.
    sg, lin = ["--set", "plant.model=sine_gordon"], ["--set", "controller.linearise=equilibrium"]
    for tip in ("5", "1e300", "-1e300"):
        for command in (["gains"], ["kernel"], ["simulate", "--out", OUT], ["export", "--out", OUT]):
            probe("set points", command + sg + lin + ["--set", "reference.tip_angle=" + tip], codes=(2, 3),
                  needle="reference.tip_angle")
    for scheme in ("rk4", "exact"):
        probe("set points", ["simulate"] + sg + ["--set", "simulation.scheme=" + scheme, "--out", OUT], codes=(2,),
              needle="simulation.scheme")
    for tips, needle in (("[]", "set_points.tips"), ("[nan]", "set_points.tips"), ("[0.1,inf]", "set_points.tips")):
        probe("set points", ["set-points", "--set", "set_points.tips=" + tips], codes=(2,), needle=needle)
    probe("set points", ["set-points", "--set", "simulation.N=8", "--set", "set_points.tips=[1e300,-4]", "--set",
                         "set_points.check=steady_state"], codes=(0, 3), json_out=True)

    # 14. The scheduled export and the arm's segments in series: a path or an arm they cannot take is a
    #     refusal naming the key, a failure naming the point, never a success nor a half-written output.
    for sets, codes, needle in (([], (2,), "export.order"), (["--set", "simulation.segments=2"], (2,),
                                "simulation.segments"), (["--set", "schedule.tips=[0,0.1]"], (3,), "schedule.tips[1]"),
                                (["--set", "schedule.tips=[0,nan]"], (2,), "schedule.tips"),
                                (["--set", "schedule.base_angles=[0,20]"], (2,), "schedule.base_angles[1]"),
                                (["--set", "export.sample_period=1e300"], (2, 3), None)):
        extra = ["--set", "export.order=4"] if needle == "export.order" else []
        probe("schedule export and arm", ["export", "--schedule"] + sets + extra + ["--out", OUT], codes=codes,
              needle=needle)
    for segments in ("1", "3"):
        probe("schedule export and arm", ["spectrum", "--system", "arm", "--set", "simulation.segments=" + segments,
                                          "--set", "simulation.N=8"], codes=(0,), json_out=True)
    probe("schedule export and arm", ["spectrum", "--system", "arm", "--set", "segment[2].plant.a=-1", "--set",
                                      "simulation.segments=2"], codes=(2,), needle="segment[2].plant.a")
    probe("schedule export and arm", ["spectrum", "--system", "error", "--set", "simulation.segments=2"], codes=(2,),
          needle="--system arm")

    shutil.rmtree(WORK, ignore_errors=True)
    # The README states the count: it must be this run's.
    readme = os.path.join(EXAMPLES, "..", "README.md")
    stated = "%d invocations in %d groups" % (count, len(groups))
    if os.path.exists(readme) and stated not in open(readme).read().replace("\n", " "):
        breaches.append("README.md does not state '%s'" % stated)
    print("probe: %s, %d breach(es)" % (stated, len(breaches)))
    for b in breaches:
        print("  " + b)
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
