"""benchmarks/results_page.py: a median is compared with the previous page as a multiple of its
program's BM_Baseline in the same run, and marked a regression beyond 1.5x."""
import json
import subprocess
import sys
from pathlib import Path

PAGE = Path(__file__).resolve().parents[2] / "benchmarks" / "results_page.py"


def write_run(directory, times_ms):
    """A Google Benchmark JSON with one median aggregate per (name, ms)."""
    rows = []
    for name, ms in times_ms.items():
        for agg, value in (("median", ms), ("mean", ms)):
            rows.append({"name": f"{name}_{agg}", "run_name": name, "run_type": "aggregate",
                         "aggregate_name": agg, "real_time": value, "cpu_time": value, "time_unit": "ms"})
    (directory / "bench_fake.json").write_text(json.dumps({"context": {"date": "today"}, "benchmarks": rows}))


def render(directory, previous=None):
    args = [sys.executable, str(PAGE), str(directory)]
    if previous is not None:
        args += ["--previous", str(previous)]
    r = subprocess.run(args + ["bench_fake"], check=True, capture_output=True, text=True)
    return r.stdout, r.stderr


def row(page, name):
    return next(line for line in page.splitlines() if line.startswith(f"| `{name}`"))


def test_a_slower_machine_is_not_a_regression_and_a_slower_figure_is(tmp_path):
    old, new = tmp_path / "old", tmp_path / "new"
    old.mkdir()
    new.mkdir()
    write_run(old, {"BM_Baseline": 1.0, "BM_Steady": 10.0, "BM_Slower": 10.0, "BM_Faster": 10.0})
    first, _ = render(old)
    assert "No median could be compared" in first
    (tmp_path / "previous.md").write_text(first)
    # The machine twice as slow: BM_Steady doubles with it, BM_Slower quadruples, BM_Faster stays.
    write_run(new, {"BM_Baseline": 2.0, "BM_Steady": 20.0, "BM_Slower": 40.0, "BM_Faster": 10.0})
    page, err = render(new, tmp_path / "previous.md")
    assert "| 1.00x |" in row(page, "BM_Steady")
    assert "**2.00x: regression**" in row(page, "BM_Slower")
    assert "| 0.50x |" in row(page, "BM_Faster")
    assert "Regressions against the previous page: BM_Slower (2.00x)." in page
    assert "regression BM_Slower" in err


def test_a_program_not_run_keeps_its_previous_section(tmp_path):
    old, new = tmp_path / "old", tmp_path / "new"
    old.mkdir()
    new.mkdir()
    write_run(old, {"BM_Baseline": 1.0, "BM_Steady": 10.0})
    first, _ = render(old)
    (tmp_path / "previous.md").write_text(first)
    page, _ = render(new, tmp_path / "previous.md")  # no bench_fake.json this time
    assert row(page, "BM_Steady") == row(first, "BM_Steady")
