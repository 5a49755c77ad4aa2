"""Renders docs/benchmarks.md from Google Benchmark's JSON output (scripts/benchmarks.sh), and the
Python comparisons' output when DIR/reaction_diffusion.txt, DIR/env_throughput.txt and
DIR/python_calls.txt exist:

    python3 benchmarks/results_page.py DIR [--previous PAGE] [--ran P1,P2] bench_kernels bench_observer ...

One table per program: each benchmark's median real time over the repetitions, the coefficient of
variation, its counters (rates, errors) at the median, and its change against PAGE (the page
before this run): the median divided by the same run's BM_Baseline (baseline.hpp), against the
same ratio on PAGE, marked a regression beyond 1.5x. A program not run (not in --ran, when given,
or without its JSON) keeps PAGE's section. The
machine and the date from the JSON's context. Nothing in the page is written by hand."""
import json
import os
import re
import sys
from pathlib import Path

UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def fmt_time(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


def fmt_counter(value):
    return f"{value:.3g}" if isinstance(value, float) else str(value)


SKIP = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
        "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
        "aggregate_name", "aggregate_unit", "error_occurred", "error_message", "label"}


def descriptions(source):
    """The comment right above each `void BM_x(` of a benchmark program: what BM_x measures."""
    found, comment = {}, []
    for line in Path(source).read_text().splitlines():
        text = line.strip()
        if text.startswith("//"):
            comment.append(text.lstrip("/").strip())
            continue
        m = re.match(r"(?:static\s+)?void\s+(BM_\w+)\s*\(", text)
        if m and comment:
            found[m.group(1)] = " ".join(comment)
        comment = []
    return found


REGRESSION = 1.5


def parse_time(text):
    """'1.28 ms' -> 1.28e-3 s (the page's own fmt_time, read back)."""
    value, unit = text.split()
    return float(value) * {"s": 1.0, "ms": 1e-3, "µs": 1e-6, "ns": 1e-9}[unit]


def previous_sections(page):
    """PAGE's sections by program ('## bench_x' up to the next '## '): the text, and the medians of
    its table rows by benchmark name."""
    sections, name, lines = {}, None, []
    for line in (page.splitlines() if page else []):
        if line.startswith("## "):
            if name:
                sections[name] = lines
            name, lines = line[3:].strip(), []
        if name:
            lines.append(line)
    if name:
        sections[name] = lines
    out = {}
    for prog, text in sections.items():
        medians = {}
        for line in text:
            cells = [c.strip() for c in line.split("|")]
            if len(cells) > 3 and cells[1].startswith("`"):
                try:
                    medians[cells[1].strip("`")] = parse_time(cells[2])
                except (ValueError, KeyError):
                    pass
        out[prog] = (text, medians)
    return out


def program_table(path, previous=None, regressions=None, compared=None):
    data = json.loads(Path(path).read_text())
    rows = {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "aggregate":
            continue
        entry = rows.setdefault(b["run_name"], {})
        entry[b["aggregate_name"]] = b
    lines = ["| benchmark | median | CV | counters (at the median) | against the previous page |",
             "|---|---|---|---|---|"]
    medians = {name: agg["median"]["real_time"] * UNITS[agg["median"]["time_unit"]]
               for name, agg in rows.items() if "median" in agg}
    base, old_base = medians.get("BM_Baseline"), (previous or {}).get("BM_Baseline")
    for name, agg in rows.items():
        med = agg.get("median")
        if med is None:
            continue
        t = medians[name]
        cv = agg.get("cv")
        cv_text = f"{cv['real_time'] * 100:.1f} %" if cv and cv.get("aggregate_unit") == "percentage" else ""
        counters = ", ".join(f"{k} = {fmt_counter(v)}" for k, v in med.items() if k not in SKIP)
        change = ""
        old = (previous or {}).get(name)
        if name != "BM_Baseline" and base and old_base and old:
            ratio = (t / base) / (old / old_base)
            change = f"{ratio:.2f}x"
            if compared is not None:
                compared[0] += 1
            if ratio > REGRESSION:
                change = f"**{change}: regression**"
                if regressions is not None:
                    regressions.append(f"{name} ({ratio:.2f}x)")
        lines.append(f"| `{name}` | {fmt_time(t)} | {cv_text} | {counters} | {change} |")
    return data["context"], lines


def main(out_dir, programs, previous_page="", ran=None):
    previous = previous_sections(previous_page)
    regressions, compared = [], [0]
    page = ["# Benchmark results", "",
            "Generated by `bash scripts/benchmarks.sh` from the benchmark programs' JSON output",
            "(`benchmarks/results_page.py`); do not edit by hand. Times are wall-clock medians over",
            "the repetitions on one pinned core; ratios within one table were measured in the same run.",
            "The last column compares each median, as a multiple of its program's `BM_Baseline` (fixed",
            f"work, `benchmarks/baseline.hpp`) in the same run, with the same multiple on the previous page;",
            f"beyond {REGRESSION}x it is marked a regression. A program not run keeps its previous section.", "",
            "@REGRESSIONS@", "", "@MACHINE@", ""]
    first = True
    # The machine of this run (of the previous page when no program ran), in the page's opening.
    machine = next((line for line in (previous_page or "").splitlines() if line.startswith("Machine: ")), "")
    for p in programs:
        if not (Path(out_dir) / f"{p}.json").exists() or (ran is not None and p not in ran):
            if p in previous:
                page += previous[p][0] + [""]
            continue
        context, table = program_table(Path(out_dir) / f"{p}.json", previous.get(p, (None, {}))[1], regressions, compared)
        if first:
            first = False
            cpu = os.environ.get("HYPERARM_CPU", "")
            machine = (f"Machine: {cpu + ', ' if cpu else ''}{context.get('num_cpus', '?')} CPUs at "
                       f"{context.get('mhz_per_cpu', '?')} MHz, one pinned core used; hyperarm built "
                       f"{os.environ.get('HYPERARM_BUILD_TYPE', 'Release')} with {os.environ.get('HYPERARM_CXX', 'the system compiler')}; "
                       f"{os.environ.get('HYPERARM_REPS', '?')} repetitions of each benchmark.")
        page += [f"## {p}", "", f"`benchmarks/{p}.cpp`, run at {context.get('date', '?')}. What each family",
                 "measures (its comment in the source; the arguments after `/`):", ""]
        source = Path(__file__).resolve().parent / f"{p}.cpp"
        if not source.exists():
            source = Path(__file__).resolve().parent / "installed" / f"{p}.cpp"
        names = {row.split("`")[1].split("/")[0] for row in table[2:]}
        found = descriptions(source) if source.exists() else {}
        found.update(descriptions(Path(__file__).resolve().parent / "baseline.hpp"))
        for name, text in found.items():
            if name in names:
                page.append(f"- `{name}`: {text}")
        page += [""] + table + [""]
    texts = [("reaction_diffusion.txt", "Python: PDEControlGym's reaction-diffusion kernel",
              ["`examples/python/reaction_diffusion.py` on the same pinned core (docs/python.md says what",
               "each row is); its output as printed:"]),
             ("env_throughput.txt", "Python: the environments against a numpy explicit finite-difference environment",
              ["`benchmarks/env_throughput.py` (both cores, not pinned; its docstring says what each row",
               "is); its output as printed:"]),
             ("python_calls.txt", "Python and the command line: the same work from each",
              ["`benchmarks/python_calls.py` (one pinned core; its docstring says what each row is); its",
               "output as printed:"])]
    for name, title, intro in texts:
        text = Path(out_dir) / name
        if text.exists():
            page += [f"## {title}", ""] + intro + ["", "```text", text.read_text().rstrip(), "```", ""]
        elif title in previous:
            page += previous[title][0] + [""]
    if regressions:
        summary = "Regressions against the previous page: " + ", ".join(regressions) + "."
    elif compared[0]:
        summary = f"No regression against the previous page ({compared[0]} medians compared)."
    else:
        summary = "No median could be compared with the previous page (it has no BM_Baseline of the same program)."
    sys.stdout.write("\n".join(page).replace("@REGRESSIONS@", summary).replace("@MACHINE@", machine))
    for r in regressions:
        print(f"benchmarks: regression {r}", file=sys.stderr)


if __name__ == "__main__":
    args = sys.argv[2:]
    page_text, ran_set = "", None
    while len(args) >= 2 and args[0] in ("--previous", "--ran"):
        if args[0] == "--previous":
            prev = Path(args[1])
            page_text = prev.read_text() if prev.exists() else ""
        else:
            ran_set = set(filter(None, args[1].split(",")))
        args = args[2:]
    main(sys.argv[1], args, page_text, ran_set)
