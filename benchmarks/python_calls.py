"""The same work from Python and from the command line, in one run (scripts/benchmarks.sh):

- tuning evaluation: `hyperarm tune` of the default scenario on observer.cbar (LN_COBYLA, 200
  evaluations, the tolerances off), from hyperarm.tune(scenario.tuning, **scenario.optimizer) and
  from the command line; the median of each evaluation's time_s (the history), and their ratio;
- first tapered design: a fresh interpreter importing hyperarm and designing examples/tapered.toml's
  cone (design_tapered, timed inside the interpreter), against the same design's time printed by a
  fresh `hyperarm gains examples/tapered.toml`.

    PYTHONPATH=build/python python3 benchmarks/python_calls.py --cli build/solvers/hyperarm [--repeat 5]
"""
import argparse
import csv
import statistics
import subprocess
import sys
import tempfile
import json
import time
from pathlib import Path

import hyperarm

TUNE_SET = ["tuning.bounds.observer.cbar=-8,-0.5", "tuning.algorithm=LN_COBYLA", "tuning.max_evaluations=200",
            "tuning.ftol_rel=0", "tuning.xtol_rel=0"]
FIRST_DESIGN = """
import time, hyperarm
t0 = time.perf_counter()
d = hyperarm.design_tapered(hyperarm.PlantCoefficients(), hyperarm.Taper(law="cone", radius_ratio=0.5),
                            hyperarm.ObserverTarget(cbar=-2.0))
t = time.perf_counter() - t0
assert d.ok
print(1e3 * t)
"""


def python_evaluation_ms():
    s = hyperarm.load_config(None, TUNE_SET)
    r = hyperarm.tune(s.tuning, **s.optimizer)
    return 1e3 * statistics.median(e.time_s for e in r.history), len(r.history)


def cli_evaluation_ms(cli):
    with tempfile.TemporaryDirectory() as out:
        args = [cli, "tune", "--quiet", "--out", out]
        for s in TUNE_SET:
            args += ["--set", s]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        rows = list(csv.DictReader(open(Path(out) / "history.csv")))
    return 1e3 * statistics.median(float(r["time_s"]) for r in rows), len(rows)


def fresh_python_design_ms():
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", FIRST_DESIGN], check=True, capture_output=True, text=True)
    return float(out.stdout), 1e3 * (time.perf_counter() - t0)


def fresh_cli_design_ms(cli, examples):
    t0 = time.perf_counter()
    out = subprocess.run([cli, "gains", str(Path(examples) / "tapered.toml"), "--json"], check=True,
                         capture_output=True, text=True)
    wall = 1e3 * (time.perf_counter() - t0)

    return 1e3 * json.loads(out.stdout)["wall_time_s"], wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--examples", default=str(Path(__file__).resolve().parent.parent / "examples"))
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    py = [python_evaluation_ms() for _ in range(a.repeat)]
    cl = [cli_evaluation_ms(a.cli) for _ in range(a.repeat)]
    pm, cm = statistics.median(v for v, _ in py), statistics.median(v for v, _ in cl)
    print(f"tuning evaluation, Python        {pm:8.3f} ms  (median of {a.repeat} runs' medians, {py[0][1]} evaluations)")
    print(f"tuning evaluation, command line  {cm:8.3f} ms  ({cl[0][1]} evaluations)")
    print(f"  Python / command line          {pm / cm:8.3f}")
    pd = [fresh_python_design_ms() for _ in range(a.repeat)]
    cd = [fresh_cli_design_ms(a.cli, a.examples) for _ in range(a.repeat)]
    print(f"first tapered design, fresh Python       {statistics.median(v for v, _ in pd):8.3f} ms"
          f"  (the process with its import: {statistics.median(w for _, w in pd):.1f} ms)")
    print(f"first tapered design, fresh command line {statistics.median(v for v, _ in cd):8.3f} ms"
          f"  (the process: {statistics.median(w for _, w in cd):.1f} ms)")


if __name__ == "__main__":
    main()
