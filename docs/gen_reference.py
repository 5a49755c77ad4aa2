"""Writes the generated reference pages of the documentation site, so that they cannot drift:

    python3 docs/gen_reference.py HYPERARM_CLI OUT_DIR

OUT_DIR/command-line.md: every command with its options (the command line's own --help) and
every configuration key (`hyperarm keys --json`: the key registry) with its kind, rule, default,
unit and help. OUT_DIR/python-api.md: every public name of the `hyperarm` package with its
signature and docstring (the package must be importable). OUT_DIR/cpp/<header>.md: one page per
public header, with the include line a user writes."""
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


HEADERS = [("lib/include", "hyperarm"), ("config/include", "hyperarm/config"), ("verification/include", "hyperarm")]


def doxygen_entities(xml_dir):
    """{header path as included: [breathe directive lines]} from Doxygen's XML: the header's
    classes and structs, and the namespace members (functions, enums, typedefs, variables)
    declared in it."""
    import xml.etree.ElementTree as ET
    xml_dir = Path(xml_dir)
    out = {}

    def key(location):
        if location.startswith("hyperarm/"):
            return location  # Doxygen strips the include directories (STRIP_FROM_PATH)
        for base, _ in HEADERS:
            marker = "/" + base + "/"
            if marker in location:
                return location.split(marker, 1)[1]
        return None

    for f in sorted(xml_dir.glob("*.xml")):
        root = ET.parse(f).getroot()
        for compound in root.iter("compounddef"):
            kind = compound.get("kind")
            if kind in ("struct", "class"):
                name = compound.findtext("compoundname")
                if name.count("::") != len(name.split("::")) - 1 or compound.get("prot") not in (None, "public"):
                    continue
                loc = compound.find("location")
                header = key(loc.get("file")) if loc is not None else None
                outer = name.rsplit("::", 1)[0]
                if header is None or (outer not in ("hyperarm", "hyperarm::config")):
                    continue  # nested types appear with their owner
                out.setdefault(header, []).append(f".. doxygen{kind}:: {name}\n   :members:")
            elif kind == "namespace":
                ns = compound.findtext("compoundname")
                names = [m.findtext("name") for m in compound.iter("memberdef")]
                for m in compound.iter("memberdef"):
                    mk, loc = m.get("kind"), m.find("location")
                    header = key(loc.get("file")) if loc is not None else None
                    if header is None:
                        continue
                    name = f"{ns}::{m.findtext('name')}"
                    if m.find("templateparamlist") is not None:
                        if mk == "function" and names.count(m.findtext("name")) == 1:
                            out.setdefault(header, []).append(f".. doxygenfunction:: {name}")
                        continue  # an overloaded template: in its header's text
                    if mk == "function":
                        params = ", ".join("".join(p.find("type").itertext()).strip() for p in m.findall("param")
                                           if p.find("type") is not None)
                        out.setdefault(header, []).append(f".. doxygenfunction:: {name}({params})")
                    elif mk in ("enum", "typedef", "variable"):
                        out.setdefault(header, []).append(f".. doxygen{mk}:: {name}")
    return out


def cpp_pages(out, xml_dir):
    """One page per public header: its @file line as the title, the include a user writes, the
    header's comment, then its entities."""
    root = Path(__file__).resolve().parent.parent
    entities = doxygen_entities(xml_dir)
    (out / "cpp").mkdir(parents=True, exist_ok=True)
    for base, sub in HEADERS:
        for header in sorted((root / base / sub).glob("*.hpp")):
            include = f"{sub}/{header.name}"
            first = header.read_text(encoding="utf-8").split("\n", 3)[:3]
            brief = next((l[3:].strip() for l in first if l.startswith("/// ") and "@file" not in l), include)
            title = brief.split(" — ", 1)[1] if " — " in brief else brief
            page = [f"# {include}", "", title, "", "```cpp", f"#include <{include}>", "```", "",
                    "```{eval-rst}", f".. doxygenfile:: {include}", "   :project: hyperarm",
                    "   :sections: briefdescription detaileddescription", ""]
            for directive in entities.get(include, []):
                page += [directive, "   :project: hyperarm", ""]
            page += ["```", ""]
            (out / "cpp" / (include.replace("/", "_") + ".md")).write_text("\n".join(page))


def main(exe, out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "command-line.md").write_text(command_line_page(exe))
    (out / "python-api.md").write_text(python_page())
    if len(sys.argv) > 3:
        cpp_pages(out, sys.argv[3])


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
