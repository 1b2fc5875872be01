"""Parameter files as text: TOML values, the field documentation of the
parameter classes, and values from TOML or the command line coerced to a
parameter's type."""

from __future__ import annotations

import tomllib

from surfacing import ParameterError


def toml_value(v) -> str:
    """A Python value (float, bool, str, tuple) as a TOML value."""
    if isinstance(v, tuple):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return str(v)


def field_docs(cls) -> dict[str, str]:
    """One-line descriptions of a parameter class's attributes, from its docstring."""
    out: dict[str, str] = {}
    cur = None
    for line in (cls.__doc__ or "").splitlines():
        t = line.strip()
        if ":" in t and t.split(":", 1)[0].replace("_", "").replace(", ", "").isalnum() and line.startswith("        ") \
                and not line.startswith("            "):
            name, text = t.split(":", 1)
            cur = [n.strip() for n in name.split(",")]
            for n in cur:
                out[n] = text.strip()
        elif cur and line.startswith("            ") and t:
            for n in cur:
                out[n] += " " + t
        else:
            cur = None
    return out


def coerce(current, value, key: str):
    """Convert ``value`` (from TOML or the command line) to the type of ``current``."""
    try:
        if isinstance(value, str) and not isinstance(current, str):
            value = tomllib.loads(f"v = {value}")["v"]
        if isinstance(current, tuple):
            out = tuple(type(current[0])(x) for x in value) if current else tuple(value)
            if len(current) and len(out) != len(current) and len(current) == 2:
                raise ValueError("needs two values")
            return out
        if isinstance(current, bool):
            return bool(value)
        return type(current)(value)
    except (ValueError, TypeError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"parameter {key}: cannot use {value!r} ({exc})") from exc


def parse_assignments(items: list[str]) -> dict:
    """``["neck.tilt_max_deg=25", ...]`` -> ``{"neck.tilt_max_deg": "25"}``."""
    out = {}
    for it in items:
        if "=" not in it:
            raise ParameterError(f"--set takes group.name=value, got {it!r}")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out
