#!/usr/bin/env python3
"""Copy each example program examples/headers/<name>.cpp into the opening comment of
the public header <name>.hpp (lib/, verification/ or config/include/hyperarm): the @code block
after its "/// Example (examples/headers/<name>.cpp" line. The program is the copy that is compiled and run; tests/test_header_examples.cpp fails
when the two differ, and this script makes them the same again."""
import pathlib
import sys

root = pathlib.Path(__file__).resolve().parent.parent


def program_block(path):
    lines = path.read_text().split("\n")
    begin = lines.index("  // example begin")
    end = lines.index("  // example end")
    return [line[2:] if line.startswith("  ") else line for line in lines[begin + 1:end]]


def sync(name):
    header = next(d / "include" / "hyperarm" / f"{name}.hpp" for d in (root / "lib", root / "verification", root / "config")
                  if (d / "include" / "hyperarm" / f"{name}.hpp").exists())
    lines = header.read_text().split("\n")
    marker = f"/// Example (examples/headers/{name}.cpp"
    start = next((i for i, l in enumerate(lines) if l.startswith(marker)), None)
    if start is None or lines[start + 1] != "/// @code":
        sys.exit(f"{header}: no line starting with '{marker}' followed by '/// @code'")
    end = next(i for i in range(start + 2, len(lines)) if lines[i] == "/// @endcode")
    code = ["///   " + c if c else "///" for c in program_block(root / "examples" / "headers" / f"{name}.cpp")]
    lines[start + 2:end] = code
    header.write_text("\n".join(lines))


for program in sorted((root / "examples" / "headers").glob("*.cpp")):
    sync(program.stem)
