"""Writes the generated reference pages of the documentation site, so that they cannot drift:

    python3 docs/gen_reference.py HYPERARM_CLI OUT_DIR

OUT_DIR/command-line.md: every command with its options (the command line's own --help) and
every configuration key (`hyperarm keys --json`: the key registry) with its kind, rule, default,
unit and help. OUT_DIR/python-api.md: every public name of the `hyperarm` package with its
signature and docstring (the package must be importable)."""
import inspect
import json
import re
import subprocess
import sys
from pathlib import Path


def cli(exe, *args):
    return subprocess.run([exe, *args], capture_output=True, text=True, check=True).stdout


def cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def command_line_page(exe):
    top = cli(exe, "--help").replace(exe, "hyperarm")
    commands = re.findall(r"^  ([a-z][a-z-]+)\s{2,}", top.split("Subcommands:")[1], re.M)
    page = ["# Command-line reference", "",
            "Generated from the command line itself (`hyperarm --help`, `hyperarm <command> --help`,",
            "`hyperarm keys --json`) when the site is built.", "",
            "```text", top.rstrip(), "```", ""]
    for c in commands:
        page += [f"## hyperarm {c}", "", "```text", cli(exe, c, "--help").replace(exe, "hyperarm").rstrip(), "```", ""]
    keys = json.loads(cli(exe, "keys", "--json"))
    page += ["## Configuration keys", "",
             f"All {len(keys)} keys of `hyperarm keys`, in a TOML scenario (`[plant] a = 1`) or as",
             "`--set plant.a=1`; per-segment keys may be set for one segment (`[[segment]]` tables,",
             "`--set segment[2].plant.a=1`).", "",
             "| key | kind | rule | default | unit | scope | description |", "|---|---|---|---|---|---|---|"]
    for k in keys:
        rule = k.get("rule", " \\| ".join(k.get("choices", [])))
        default = k.get("default", "")
        if isinstance(default, list):
            default = ", ".join(str(x) for x in default)
        page.append(f"| `{k['key']}` | {k['kind']} | {cell(rule)} | {cell(default)} | {cell(k['unit'])} | "
                    f"{k['scope']} | {cell(k['help'])} |")
    return "\n".join(page) + "\n"


def block(text):
    return ["```text", text.rstrip() or "(no docstring)", "```", ""]


def members(name, cls):
    """Every public attribute of a class, each with its whole docstring (properties, methods)."""
    out = []
    for member, value in sorted(vars(cls).items()):
        if member.startswith("_") or member in ("fields", "members"):
            continue
        kind = "property" if isinstance(value, property) else "method" if callable(value) else "attribute"
        doc = inspect.getdoc(value) or ""
        out += [f"#### {name}.{member}", "", f"*{kind}*", ""] + block(doc)
    return out


def python_page():
    import hyperarm

    page = ["# Python API", "",
            f"The names of the `hyperarm` package {hyperarm.__version__}, with their signatures and",
            "docstrings, generated from the installed module when the site is built. The names mirror",
            "the C++ API one to one (see the C++ reference).", ""]
    for name in sorted(n for n in dir(hyperarm) if not n.startswith("_")):
        obj = getattr(hyperarm, name)
        if inspect.ismodule(obj):
            continue
        kind = "class" if inspect.isclass(obj) else "function" if callable(obj) else "value"
        page += [f"## {name}", "", f"*{kind}*", ""]
        doc = inspect.getdoc(obj) or ""
        if kind == "value":
            doc = repr(obj)
        page += block(doc)
        if inspect.isclass(obj):
            init = inspect.getdoc(obj.__init__) if "__init__" in vars(obj) else ""
            if init:
                page += [f"### {name}(...)", ""] + block(init)
            page += members(name, obj)
    page += ["## hyperarm.lti", ""] + block(inspect.getdoc(hyperarm.lti) or "")
    for name, fn in sorted(vars(hyperarm.lti).items()):
        if inspect.isfunction(fn) and not name.startswith("_") and fn.__module__ == "hyperarm.lti":
            page += [f"### lti.{name}{inspect.signature(fn)}", ""] + block(inspect.getdoc(fn) or "")
    return "\n".join(page) + "\n"


def main(exe, out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "command-line.md").write_text(command_line_page(exe))
    (out / "python-api.md").write_text(python_page())


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
