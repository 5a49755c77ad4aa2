"""Doxygen's input filter for the public headers: each member described by a row of its struct's
field table (hyperarm/fields.hpp), or by a result's members() (hyperarm/members.hpp), gets that
description as its brief, so that the one help text of a field is also its C++ documentation.

    python3 docs/field_docs.py HEADER               (prints the header with the briefs added)
    python3 docs/field_docs.py --check HEADER...    (fails on a member that nothing describes)

A row `field("grid", &S::grid, Range::count(2, 32768), "", "lattice intervals M")` turns the member
line `int grid = 128;` into `int grid = 128;  ///< lattice intervals M; in [2, 32768]`
(the unit in brackets after the help when there is one; a comment already on the line follows the
row's text). Lines are only ever extended, never added or removed, so Doxygen's line numbers stay
those of the header. A part (a member with a table of its own, listed by `parts()`) gets its help
the same way. A member of a struct with a table that is neither a row nor a part must carry a
comment of its own (a callback, a process group): --check, run by CTest (docs_fields), fails on one
that has none, and on a member of a field's type (a number, a flag, a text, a list of numbers)
that is no row; Doxygen's build of the site fails on an undocumented one too."""
import re
import sys

STRUCT = re.compile(r"^\s*struct\s+(\w+)\s*(?::[^{;]*)?\{")
TABLE = re.compile(r"static const FieldTable<(\w+)>& fields\(\)\s*\{")
MEMBER = re.compile(r"^(?P<decl>\s*[A-Za-z_][\w:<>,\s\*&]*?\b(?P<name>\w+)\s*(?:=[^;]*|\{[^;]*\})?;)"
                    r"(?P<rest>\s*///<\s*(?P<note>.*))?\s*$")
# The first line of a member whose initialiser runs over several lines: "T name{.a = 1," (its brief
# goes in front, as /** ... */, to keep the line count).
OPENING = re.compile(r"^(?P<indent>\s*)(?P<decl>[A-Za-z_][\w:<>,\*&]*\s+(?P<name>\w+)\s*\{[^;]*)$")


def call_args(text, start):
    """The top-level arguments of the call whose '(' is at text[start], and the index after ')'."""
    args, depth, cur, i, quote = [], 0, [], start, False
    while i < len(text):
        c = text[i]
        if quote:
            cur.append(c)
            if c == "\\":
                cur.append(text[i + 1])
                i += 1
            elif c == '"':
                quote = False
        elif c == '"':
            quote = True
            cur.append(c)
        elif c in "({[":
            depth += 1
            if depth > 1:
                cur.append(c)
        elif c in ")}]":
            depth -= 1
            if depth == 0:
                args.append("".join(cur).strip())
                return args, i + 1
            cur.append(c)
        elif c == "," and depth == 1:
            args.append("".join(cur).strip())
            cur = []
        else:
            cur.append(c)
        i += 1
    raise ValueError("unbalanced call")


def literal(arg):
    """The text of one or more adjacent C++ string literals."""
    return "".join(re.findall(r'"((?:[^"\\]|\\.)*)"', arg)).replace('\\"', '"')


def number(text):
    """A C++ number as rules.hpp's format_number() prints it (whole numbers below 1e15 as integers,
    else the shortest %g form that reads back)."""
    v = float(text)
    if v.is_integer() and abs(v) < 1e15:
        return str(int(v))
    for p in range(1, 17):
        if float("%.*g" % (p, v)) == v:
            return "%.*g" % (p, v)
    return "%.17g" % v


def describe(rule, names):
    """A Range expression as rules.hpp's Range::describe() says it (a count's wholeness is its type's)."""
    rule = names.get(rule, rule)
    m = re.fullmatch(r"Range::(\w+)\((.*)\)", rule)
    if m:
        kind, args = m.group(1), [a.strip() for a in m.group(2).split(",") if a.strip()]
        simple = {"finite": "finite", "positive": "> 0", "negative": "< 0", "nonnegative": ">= 0"}
        if kind in simple:
            return simple[kind]
        if kind == "above":
            return "> " + number(args[0])
        if kind == "at_least":
            return ">= " + number(args[0])
        if kind in ("closed", "open", "count"):
            lo, hi = number(args[0]), number(args[1])
            interval = f"[{lo}, {hi}]" if kind != "open" else f"({lo}, {hi})"
            return "in " + interval
    m = re.fullmatch(r"Range\s*\{(.*)\}", rule)
    if m:
        lo, hi, lo_open, hi_open = [a.strip() for a in m.group(1).split(",")][:4]
        return f"in {'(' if lo_open == 'true' else '['}{number(lo)}, {number(hi)}{')' if hi_open == 'true' else ']'}"
    return ""


def rows_of(body):
    """{member: brief} of the rows in a fields() body."""
    names = dict(re.findall(r"constexpr Range (\w+) = (Range::\w+\([^)]*\))", body))
    names.update(re.findall(r"(\w+)\s*(?:=\s*)?(\{[^{}]*\})[,;]", body))
    names = {k: (v if v.startswith("Range") else "Range" + v) for k, v in names.items()}
    rows = {}
    for m in re.finditer(r"\b(?:limit_)?field\(", body):
        args, _ = call_args(body, m.end() - 1)
        if len(args) not in (4, 5) or not re.fullmatch(r"&\w+::\w+", args[1]):
            continue
        member = args[1].split("::")[1]
        rule = describe(args[2], names) if len(args) == 5 else ""
        unit, help_text = literal(args[-2]), literal(args[-1])
        brief = help_text + (f" [{unit}]" if unit else "") + (f"; {rule}" if rule else "")
        rows[member] = brief
    return rows


def parts_of(body):
    """{member: help} of the parts in a parts() body."""
    return {m.group(2): m.group(3).replace('\\"', '"')
            for m in re.finditer(r'\bpart\(\s*"(\w+)",\s*&\w+::(\w+),\s*"((?:[^"\\]|\\.)*)"\)', body)}


def function_body(text, pattern):
    m = re.search(pattern, text)
    if not m:
        return ""
    depth, i = 1, m.end()
    while depth and i < len(text):
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        i += 1
    return text[m.end():i]


def members_of(body):
    """{member: brief} of the described members in a members() body."""
    out = {}
    for m in re.finditer(r"\bmember\(", body):
        args, _ = call_args(body, m.end() - 1)
        if len(args) != 4 or not re.fullmatch(r"&\w+::\w+", args[1]):
            continue
        unit, help_text = literal(args[2]), literal(args[3])
        out[args[1].split("::")[1]] = help_text + (f" [{unit}]" if unit else "")
    return out


def struct_body(text, struct):
    """The text of the definition of `struct` (from its name to its closing brace), or ""."""
    return function_body(text, r"\bstruct\s+%s\b[^;{]*\{" % struct)


def described(text, struct):
    """{member: brief} of a struct's rows, parts and described members."""
    members = members_of(function_body(struct_body(text, struct), r"static constexpr auto members\(\)\s*\{"))
    if members:
        return members
    rows = rows_of(function_body(text, r"static const FieldTable<%s>& fields\(\)\s*\{" % struct))
    if rows:
        # parts() of this struct: the first one after its table
        start = text.find("static const FieldTable<%s>& fields()" % struct)
        after = text[start:]
        end = after.find("\n};")
        rows.update(parts_of(function_body(after[:end], r"static constexpr auto parts\(\)\s*\{")))
    return rows


# The types a field row holds: a member of one of these in a struct with a table is a field, and
# must be a row even when it has a comment of its own.
VALUE = re.compile(r"^\s*(?:double|int|unsigned|bool|std::string|std::vector<double>|"
                   r"std::optional<(?:double|int|unsigned)>)\s+\w+\b")


def undescribed(text):
    """(struct, member) of the members of structs with tables that nothing describes, or that hold
    a field's type without being a row."""
    out, stack, depth, comment = [], [], 0, False
    for line in text.split("\n"):
        code = line.split("//")[0]
        s = STRUCT.match(line)
        if s and "{" in code:
            stack.append((s.group(1), described(text, s.group(1)), depth + 1))
        elif stack and depth == stack[-1][2] and stack[-1][1]:
            m = MEMBER.match(line) or OPENING.match(line)
            if m and not re.match(r"\s*(static|using|return|friend)\b", line) and "(" not in m.group("decl"):
                note = m.groupdict().get("note")
                if m.group("name") not in stack[-1][1] and (VALUE.match(line) or (not note and not comment)):
                    out.append((stack[-1][0], m.group("name")))
        comment = line.strip().startswith("///")
        depth += code.count("{") - code.count("}")
        while stack and depth < stack[-1][2]:
            stack.pop()
    return out


def filtered(text):
    lines = text.split("\n")
    out = []
    stack = []  # (struct name, its rows, brace depth at which its members are)
    depth = 0
    for line in lines:
        code = line.split("//")[0]
        s = STRUCT.match(line)
        if s and "{" in code:
            stack.append((s.group(1), described(text, s.group(1)), depth + 1))
        elif stack and depth == stack[-1][2]:
            m = MEMBER.match(line)
            o = OPENING.match(line)
            rows = stack[-1][1]
            if m and m.group("name") in rows:
                note = m.group("note")
                line = m.group("decl") + "  ///< " + rows[m.group("name")] + (f"; {note}" if note else "")
            elif o and o.group("name") in rows and "//" not in line:
                line = o.group("indent") + "/** " + rows[o.group("name")].replace("*/", "* /") + " */ " + o.group("decl")
        out.append(line)
        depth += code.count("{") - code.count("}")
        while stack and depth < stack[-1][2]:
            stack.pop()
    return "\n".join(out)


if __name__ == "__main__":
    if sys.argv[1] == "--check":
        missing = []
        for path in sys.argv[2:]:
            with open(path, encoding="utf-8") as f:
                missing += [f"{path}: {s}::{m} is neither a row, a part nor a described member of {s}, nor documented"
                            for s, m in undescribed(f.read())]
        print("\n".join(missing) or f"field_docs: every member of {len(sys.argv) - 2} headers described")
        sys.exit(1 if missing else 0)
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write(filtered(f.read()))
