"""The main job's figures draw all of their data: figures.gp, run with gnuplot's `set table` in
place of its terminals, gives the points of every curve, which are compared with the rows of the
CSV files the figure reads (a header read as data, or a row filtered away, would show)."""
import csv
import math
import os
import re
import shutil
import subprocess

import pytest

CLI = os.environ.get("HYPERARM_CLI")


def tables(directory):
    """{figure: [(title, defined points, points outside the range)]} from figures.gp in `directory`."""
    script = open(os.path.join(directory, "figures.gp")).read()
    script = script.replace("do for [fmt in 'png svg'] {", "fmt = 'table'\nif (1) {")
    script = re.sub(r"^\s*if \(fmt eq 'png'\).*$", "  set terminal unknown", script, flags=re.M)
    script = re.sub(r"set output '([a-z_]+)\.'\.fmt", r"unset table\n  set table '\1.table'", script)
    script = script.replace("set output", "# set output")  # the animation's frames
    with open(os.path.join(directory, "tables.gp"), "w") as f:
        f.write(script + "\nunset table\n")
    subprocess.run(["gnuplot", "tables.gp"], cwd=directory, check=True, capture_output=True, timeout=300)
    out = {}
    for name in os.listdir(directory):
        if not name.endswith(".table"):
            continue
        curves = []
        for line in open(os.path.join(directory, name)):
            if line.startswith("# Curve title:"):
                curves.append([line.split(":", 1)[1].strip().strip('"'), 0, 0])
            elif line.strip() and not line.startswith("#") and curves:
                kind = line.split()[-1]
                curves[-1][1] += kind in ("i", "o")
                curves[-1][2] += kind == "o"
        out[name[:-len(".table")]] = curves
    return out


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    if not CLI or shutil.which("gnuplot") is None:
        pytest.skip("needs HYPERARM_CLI and gnuplot")
    out = tmp_path_factory.mktemp("report")
    subprocess.run([CLI, "run", "--out", str(out)], check=True, capture_output=True, timeout=600)
    return str(out), tables(str(out))


def rows(directory, name):
    with open(os.path.join(directory, name)) as f:
        return list(csv.DictReader(f))


def test_the_eigenvalue_plot_draws_every_row_of_every_set(report):
    directory, figures = report
    data = rows(directory, "eigenvalues.csv")
    curves = {title: (n, outside) for title, n, outside in figures["eigenvalues"]}
    for law in sorted({r["set"] for r in data}):
        title = "target (observer + controller)" if law == "target" else law.replace("_", " ")
        assert curves[title][0] == sum(r["set"] == law for r in data), law
    paper = [float(r["re"]) for r in data if r["set"] == "paper"]
    assert paper and max(paper) > 1.0  # the printed law's unstable eigenvalue is among those drawn


def test_the_time_series_figures_draw_every_sample_and_the_tip_shows_each_bounded_law_whole(report):
    directory, figures = report
    data = rows(directory, "timeseries.csv")
    for figure, prefix in (("tip_angle", "tip_"), ("torque", "tau_"), ("observer_error", "obs_err_")):
        for title, n, outside in figures[figure]:
            law = title.split(" (")[0].replace(" ", "_")
            if prefix + law not in data[0]:
                continue  # the reference, the predicted rate
            column = [r[prefix + law] for r in data]
            defined = sum(v not in ("", "nan") and math.isfinite(float(v)) and
                          (prefix != "obs_err_" or float(v) > 0) for v in column)
            assert n == defined, (figure, title)
            if figure == "tip_angle":
                assert (outside > 0) == ("leaves the plot" in title), title
