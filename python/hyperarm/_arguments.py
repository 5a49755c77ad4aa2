"""Readable errors for arguments of the wrong type: pybind11 answers them with every overload's
signature; this names the argument, the type it takes and the one it got, or the unknown keyword
and the accepted ones."""
import functools
import numbers
import re


def _split(params):
    """The top-level comma-separated parts of a parameter list (defaults may hold brackets)."""
    parts, depth, cur = [], 0, ""
    for ch in params:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        parts.append(cur.strip())
    return parts


def _parameters(message):
    """[(name, type)] of the first overload in pybind11's message, with '**kwargs' as ('**', '')."""
    m = re.search(r"1\. \((.*)\) -> ", message)
    if not m:
        return None
    out = []
    for p in _split(m.group(1)):
        if p.startswith("**"):
            out.append(("**", ""))
            continue
        if p.startswith("*"):
            continue
        name, _, rest = p.partition(":")
        out.append((name.strip(), rest.split("=", 1)[0].strip()))
    return out


def _matches(value, type_name, core):
    """False when value surely is not of type_name; True when it is, or when the type is not one
    this can check."""
    if type_name == "float":
        return isinstance(value, numbers.Real) and not isinstance(value, bool)
    if type_name == "int":
        return isinstance(value, numbers.Integral) and not isinstance(value, bool)
    if type_name in ("str", "bool"):
        return isinstance(value, {"str": str, "bool": bool}[type_name])
    m = re.fullmatch(r"hyperarm\._core\.(\w+)", type_name)
    if m and hasattr(core, m.group(1)):
        return isinstance(value, getattr(core, m.group(1)))
    return True


def explain(name, message, args, kwargs, core):
    params = _parameters(message)
    if params is None:
        return message
    named = [p for p in params if p[0] != "**"]
    accepted = ", ".join(p[0] for p in named)
    if len(args) > len(named):
        return "%s() takes at most %d positional arguments (%s), got %d" % (name, len(named), accepted, len(args))
    given = list(zip((p[0] for p in named), args)) + list(kwargs.items())
    types = dict(named)
    for key, value in given:
        if key not in types:
            if any(p[0] == "**" for p in params):
                continue  # options: the function names the unknown ones itself
            return "%s() got an unknown keyword '%s' (it takes %s)" % (name, key, accepted)
        if not _matches(value, types[key], core):
            wanted = types[key].replace("hyperarm._core.", "")
            return "%s(): argument '%s' must be %s, got %s (arguments: %s)" % (
                name, key, wanted, type(value).__name__, accepted)
    return message


def readable(fn, core):
    """fn, raising TypeError in the words above where pybind11 finds no matching overload."""
    @functools.wraps(fn)
    def call(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except TypeError as error:
            if "incompatible function arguments" not in str(error):
                raise
            raise TypeError(explain(fn.__name__, str(error), args, kwargs, core)) from None
    return call
