#!/usr/bin/env python3
"""The size limits of the sources (CONTRIBUTING.md): no function in lib/, config/, solvers/,
python/src or verification/ longer than 80 lines and no source file longer than 600 lines
(generated code excepted: it is not in these folders). Prints each violation; exits 1 when
there is one. A function is found as a statement that starts a line at namespace or class level
and opens a brace after a parameter list; it ends where that brace closes."""
import pathlib
import re
import sys

MAX_FUNCTION, MAX_FILE = 80, 600
root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
folders = ["lib", "config", "solvers", "python/src", "verification"]
NOT_A_FUNCTION = re.compile(r"^\s*(namespace|struct|class|enum|union|public|private|protected|using|typedef|"
                            r"template|static_assert|return|if|for|while|else|case)\b")


def code_of(line):
    line = re.sub(r"//.*", "", line)
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    return re.sub(r"'(\\.|[^'\\])*'", "''", line)


def long_functions(lines):
    depth, start, stmt, fdepth = 0, None, None, 0
    for i, line in enumerate(lines):
        code = code_of(line)
        if start is None:
            if re.match(r"^(  )?[A-Za-z~\[]", line) and not NOT_A_FUNCTION.match(line):
                if stmt is None or re.search(r"[;{}]\s*$", code_of(lines[i - 1]) if i else ";"):
                    stmt = i
            if stmt is not None and re.search(r"\{\s*$", code):
                text = " ".join(lines[stmt:i + 1])
                if "(" in text and not re.search(r"=\s*\{|\]\s*\(", text):
                    start, fdepth = stmt, depth
            if re.search(r"[;}]\s*$", code):
                stmt = None
        depth += code.count("{") - code.count("}")
        if start is not None and depth <= fdepth:
            if i - start + 1 > MAX_FUNCTION:
                yield start + 1, i - start + 1, lines[start].strip()[:80]
            start, stmt = None, None


violations = 0
for folder in folders:
    for path in sorted((root / folder).rglob("*")):
        if path.suffix not in (".cpp", ".hpp"):
            continue
        lines = path.read_text().split("\n")
        name = path.relative_to(root)
        if len(lines) > MAX_FILE:
            print(f"{name}: {len(lines)} lines (at most {MAX_FILE})")
            violations += 1
        for line, length, head in long_functions(lines):
            print(f"{name}:{line}: a function of {length} lines (at most {MAX_FUNCTION}): {head}")
            violations += 1
print(f"source sizes: {violations} violation(s)")
sys.exit(1 if violations else 0)
