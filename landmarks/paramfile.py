"""Parameter files as text: parameter groups written as TOML (with tomli-w),
the field documentation of the parameter classes, and values from TOML or the
command line coerced to a parameter's type."""

from __future__ import annotations

import numbers
import tomllib
from dataclasses import fields
from typing import Any, Mapping

import tomli_w

from surfacing import ParameterError
from surfacing.params import spec_of

def field_docs(cls: type) -> dict[str, str]:
    """One-line descriptions of a parameter class's attributes, from the
    ``Attributes:`` section of its docstring (``name: text`` or ``a, b: text``)."""
    out: dict[str, str] = {}
    cur: list[str] | None = None
    for line in (cls.__doc__ or "").splitlines():
        t = line.strip()
        head = t.split(":", 1)[0]
        if ":" in t and head.replace("_", "").replace(", ", "").isalnum() and line.startswith("        ") \
                and not line.startswith("            "):
            cur = [n.strip() for n in head.split(",")]
            for n in cur:
                out[n] = t.split(":", 1)[1].strip()
        elif cur and line.startswith("            ") and t:
            for n in cur:
                out[n] += " " + t
        else:
            cur = None
    return out


def comment(cls: type, name: str) -> str:
    """A parameter's comment line: the first sentence of its meaning (from the
    class docstring) and its range."""
    meaning = field_docs(cls).get(name, "").split(". ")[0].rstrip(".")
    spec = spec_of(cls, name)
    rng = f"range {spec.short()}" if spec is not None else ""
    return "# " + "; ".join(x for x in (meaning, rng) if x)


def params_toml(groups: Mapping[str, Any], title: str) -> str:
    """Parameter groups (``{table name: params instance}``) as a TOML file, one
    comment line per parameter; :func:`tomllib.loads` reads back the same values."""
    chunks = [f"# {title}\n"]
    for table, obj in groups.items():
        chunks.append("\n" + tomli_w.dumps({table: {}}))
        for f in fields(obj):
            chunks.append(comment(type(obj), f.name) + "\n" + tomli_w.dumps({f.name: getattr(obj, f.name)}))
    return "".join(chunks)


def toml_text(data: Mapping[str, Any]) -> str:
    """A mapping of TOML values (tables, arrays of tables) as TOML text."""
    return tomli_w.dumps(data)


def coerce(current: Any, value: Any, key: str) -> Any:
    """Convert ``value`` (from TOML or the command line) to the type of ``current``.

    Whether the value lies in its range is the parameter class's check.

    Raises:
        ParameterError: a value of the wrong kind (text for a number, 2.5 for a count...).
    """
    try:
        if isinstance(value, str) and not isinstance(current, str):
            value = tomllib.loads(f"v = {value}")["v"]
        if isinstance(current, tuple):
            if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
                raise ValueError("a list of values is needed")
            return tuple(_scalar(current[0], x) for x in value) if current else tuple(value)
        return _scalar(current, value)
    except (ValueError, TypeError, OverflowError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"parameter {key}: cannot use {value!r} ({exc})") from exc


def _scalar(current: Any, value: Any) -> Any:
    """``value`` as the type of the scalar ``current``."""
    if isinstance(current, bool):
        if not isinstance(value, bool):
            raise ValueError("true or false is needed")
        return value
    if isinstance(current, numbers.Integral):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or float(value) != int(value):
            raise ValueError("an integer is needed")
        return int(value)
    if isinstance(current, float):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ValueError("a number is needed")
        return float(value)
    return type(current)(value)


def parse_assignments(items: list[str]) -> dict[str, str]:
    """``["neck.tilt_max_deg=25", ...]`` -> ``{"neck.tilt_max_deg": "25"}``."""
    out = {}
    for it in items:
        if "=" not in it:
            raise ParameterError(f"--set takes group.name=value, got {it!r}")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out
