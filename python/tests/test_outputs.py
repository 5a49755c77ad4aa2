"""The files the command line writes open in the usual tools: every CSV in pandas with its header
line as the columns, every summary.json with the package's version. Needs the command line
(HYPERARM_CLI, set by CTest) and pandas."""
import csv
import json
import os
import subprocess
from pathlib import Path

import pytest

import hyperarm as ha

CLI = os.environ.get("HYPERARM_CLI")
EXAMPLES = Path(os.environ.get("HYPERARM_EXAMPLES", Path(__file__).resolve().parents[2] / "examples"))
pd = pytest.importorskip("pandas")
pytestmark = pytest.mark.skipif(not CLI, reason="HYPERARM_CLI (the command line) not given")

FAST = ["--set", "simulation.t_end=3", "--set", "simulation.N=16"]


def run(tmp, name, *args):
    out = tmp / name
    r = subprocess.run([CLI, *args, "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (args, r.stdout, r.stderr)
    return out


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("outputs")
    return [
        run(tmp, "simulate", "simulate", *FAST),
        run(tmp, "tune", "tune", str(EXAMPLES / "tune.toml"), "--quiet", "--set", "tuning.max_evaluations=20"),
        run(tmp, "sweep", "sweep", "--quiet", "--over", "plant.c=2:3:3", *FAST),
        run(tmp, "robustness", "robustness", "--set", "robustness.N=12", "--set", "robustness.map_points=4",
            "--set", "robustness.refine=0"),
        run(tmp, "verify", "verify", "--quick"),
        run(tmp, "run", "run", "--set", "simulation.t_end=5"),
    ]


def test_every_csv_opens_with_its_header(outputs):
    tables = [p for d in outputs for p in sorted(d.rglob("*.csv"))]
    assert len(tables) >= 10, tables
    for path in tables:
        with open(path, newline="") as f:
            header = next(csv.reader(f))
        assert header and not header[0].startswith("#"), (path, header)
        frame = pd.read_csv(path)
        assert list(frame.columns) == header, path
        assert len(frame) > 0, path
        assert not any(str(c).startswith("Unnamed") for c in frame.columns), path


def test_every_summary_says_its_version(outputs):
    summaries = [p for d in outputs for p in d.rglob("summary.json")]
    assert len(summaries) >= 4, summaries
    for path in summaries:
        assert json.loads(path.read_text())["version"] == ha.__version__, path


def test_the_package_sweep_gives_the_command_lines_metrics(tmp_path):
    # The same points through both front ends: points.csv prints 12 significant digits.
    out = run(tmp_path, "sweep", "sweep", "--quiet", "--over", "plant.c=2:4:3", "--over", "controller.cbar=-6:-4:2",
              *FAST)
    rows = list(csv.DictReader(open(out / "points.csv")))
    s = ha.sweep({"plant.c": [2.0, 3.0, 4.0], "controller.cbar": [-6.0, -4.0]},
                 set=["simulation.t_end=3", "simulation.N=16"], threads=2)
    assert len(rows) == 6 and s["status"] == [r["status"] for r in rows]
    for name in ha.PointMetrics.names(False):
        for i, r in enumerate(rows):
            assert float(r["plant.c"]) == s["plant.c"][i] and float(r["controller.cbar"]) == s["controller.cbar"][i]
            assert s[name][i] == pytest.approx(float(r[name]), rel=1e-10, abs=1e-300), (name, i)
