"""Parameter dataclasses whose ranges are declared on their fields and checked in one place.

A parameter class derives from :class:`Params` and declares every field with
:func:`param` (a number, string, bool or tuple, and its range), :func:`span`
(an increasing ``(from, to)`` pair) or :func:`nested` (a parameter group held
by another)::

    @dataclass(frozen=True)
    class StackParams(Params, group="stack"):
        spacing_mm: float = param(2.0, ge=0.5, le=20.0)

Constructing an instance (directly, by :func:`dataclasses.replace`, from a
TOML file or from ``--set``) runs :func:`check`: a value outside its range
raises :class:`~surfacing.ParameterError` with one line naming the parameter
as the user writes it and its range (``stack.spacing_mm must be between 0.5
and 20, got 1e-06``).  Rules between fields are declared per class, as
``relations=(("tilt_step_deg", "<=", "tilt_max_deg"),)``; a side may name a
tuple's item (``"front_window_mm[1]"``).
"""

from __future__ import annotations

import math
import numbers
import operator
import re
from dataclasses import dataclass, field, fields, replace
from typing import Any, Callable, ClassVar

from .errors import ParameterError

#: A rule between two fields of one class: (left, "<" or "<=", right).
Relation = tuple[str, str, str]

_OPS: dict[str, tuple[Callable[[Any, Any], bool], str]] = {
    "<": (operator.lt, "less than"),
    "<=": (operator.le, "at most"),
}
_REF = re.compile(r"^(\w+)(?:\[(\d+)\])?$")


def fmt(value: Any) -> str:
    """A value as the user writes it: ``-5`` for -5.0, ``(300, 100)`` for a tuple."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, (tuple, list)):
        return "(" + ", ".join(fmt(v) for v in value) + ")"
    if isinstance(value, numbers.Real):
        v = float(value)
        return str(int(v)) if v.is_integer() and abs(v) < 1e15 else repr(v)
    return repr(value)


def _kind(value: Any) -> str:
    """The kind of a default value: "bool", "int", "float" or "str"."""
    for t, k in ((bool, "bool"), (str, "str"), (numbers.Integral, "int")):
        if isinstance(value, t):
            return k
    return "float"


@dataclass(frozen=True)
class Bounds:
    """The range of one value: bounds (``ge`` >=, ``gt`` >, ``le`` <=, ``lt`` <) or ``choices``.

    Attributes:
        kind: "float" (any real number), "int" (an integer), "bool" or "str".
    """

    ge: float | None = None
    gt: float | None = None
    le: float | None = None
    lt: float | None = None
    choices: tuple[Any, ...] | None = None
    kind: str = "float"

    def accepts(self, value: Any) -> bool:
        """Whether ``value`` lies in the range (NaN never does)."""
        if self.kind == "bool":
            return isinstance(value, bool)
        if self.kind == "str" and not isinstance(value, str):
            return False
        if self.choices is not None:
            return value in self.choices
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            return False
        if self.kind == "int" and not isinstance(value, numbers.Integral):
            return False
        limits = ((self.ge, operator.ge), (self.gt, operator.gt), (self.le, operator.le), (self.lt, operator.lt))
        return not math.isnan(value) and all(b is None or op(value, b) for b, op in limits)

    def describe(self) -> str:
        """The range in words: "between 0.5 and 20", "one of 'hull', 'local_max'"."""
        if self.kind == "bool":
            return "true or false"
        if self.choices is not None:
            return "one of " + ", ".join(fmt(c) for c in self.choices)
        if self.ge is not None and self.le is not None:
            words = f"between {fmt(self.ge)} and {fmt(self.le)}"
        else:
            parts = [f"{w} {fmt(b)}" for b, w in ((self.ge, "at least"), (self.gt, "greater than"),
                                                  (self.le, "at most"), (self.lt, "less than")) if b is not None]
            words = " and ".join(parts) or "any number"
        return ("an integer " + words) if self.kind == "int" else words

    def short(self) -> str:
        """The range as an interval: "[0.5, 20]", "(0, 1)", "tilted | horizontal"."""
        if self.kind == "bool":
            return "true | false"
        if self.choices is not None:
            return " | ".join(str(c) for c in self.choices)
        lo = f"[{fmt(self.ge)}" if self.ge is not None else f"({fmt(self.gt)}" if self.gt is not None else "(-inf"
        hi = f"{fmt(self.le)}]" if self.le is not None else f"{fmt(self.lt)})" if self.lt is not None else "inf)"
        return ("integer " if self.kind == "int" else "") + f"{lo}, {hi}"


@dataclass(frozen=True)
class TupleSpec:
    """The range of a tuple parameter.

    Attributes:
        items: the range of every item, or one range per position.
        length: exactly this many items (None: any number from ``min_length``).
        min_length: at least this many items.
        ordered: the items strictly increase (a ``(from, to)`` span).
        distinct: no item repeats.
    """

    items: Bounds | tuple[Bounds, ...]
    length: int | None = None
    min_length: int = 1
    ordered: bool = False
    distinct: bool = False

    def item(self, i: int) -> Bounds:
        """The range of item ``i``."""
        return self.items[i] if isinstance(self.items, tuple) else self.items

    def accepts(self, value: Any) -> bool:
        """Whether ``value`` is a sequence of the right length whose items are in range."""
        if not isinstance(value, (tuple, list)):
            return False
        n = len(value)
        if (self.length is not None and n != self.length) or n < self.min_length:
            return False
        if not all(self.item(i).accepts(v) for i, v in enumerate(value)):
            return False
        if self.ordered and not all(a < b for a, b in zip(value, value[1:])):
            return False
        return not self.distinct or len(set(value)) == n

    def describe(self) -> str:
        """The range in words: "2 increasing values, each between 0 and 1"."""
        count = str(self.length) if self.length is not None else f"{self.min_length} or more"
        adj = " increasing" if self.ordered else " distinct" if self.distinct else ""
        head = f"{count}{adj} value" + ("" if self.length == 1 else "s")
        if isinstance(self.items, tuple):
            return head + " (" + "; ".join(b.describe() for b in self.items) + ")"
        return head + ", each " + self.items.describe()

    def short(self) -> str:
        """The range in brief: "2 increasing in [0, 1]"."""
        count = str(self.length) if self.length is not None else f"{self.min_length}+"
        adj = " increasing" if self.ordered else " distinct" if self.distinct else ""
        if isinstance(self.items, tuple):
            return f"{count}{adj}: " + ", ".join(b.short() for b in self.items)
        return f"{count}{adj} in {self.items.short()}"


@dataclass(frozen=True)
class NestedSpec:
    """A parameter group held by another (checked when it was constructed)."""

    cls: type

    def accepts(self, value: Any) -> bool:
        """Whether ``value`` is an instance of the group's class."""
        return isinstance(value, self.cls)

    def describe(self) -> str:
        """"a SurfaceParams"."""
        return f"a {self.cls.__name__}"

    def short(self) -> str:
        """The group's class name."""
        return self.cls.__name__


Spec = Bounds | TupleSpec | NestedSpec


def param(default: Any, *, ge: float | None = None, gt: float | None = None, le: float | None = None,
          lt: float | None = None, choices: tuple[Any, ...] | None = None, length: int | None = None,
          min_length: int = 1, ordered: bool = False, distinct: bool = False,
          items: tuple[Bounds, ...] | None = None) -> Any:
    """A dataclass field with its range.

    Args:
        default: the default value; its type sets the kind (bool, int, float,
            str, or a tuple of them).
        ge, gt, le, lt: bounds (>=, >, <=, <), of every item for a tuple.
        choices: the values allowed (strings, or the items of a tuple).
        length, min_length, ordered, distinct: of a tuple (see :class:`TupleSpec`).
        items: per-position ranges of a tuple whose items differ (made with
            :class:`Bounds`; the kinds follow the default's items).

    Returns:
        A :func:`dataclasses.field` whose metadata ``"spec"`` holds the range.
    """
    if isinstance(default, tuple):
        if items is not None:
            per = tuple(replace(b, kind=_kind(d)) for b, d in zip(items, default))
            spec: Spec = TupleSpec(per, len(per), len(per), ordered, distinct)
        else:
            kind = _kind(default[0]) if default else "float"
            spec = TupleSpec(Bounds(ge, gt, le, lt, choices, kind), length,
                             length if length is not None else min_length, ordered, distinct)
    else:
        spec = Bounds(ge, gt, le, lt, choices, _kind(default))
    return field(default=default, metadata={"spec": spec})


def span(default: tuple[float, float], *, ge: float | None = None, gt: float | None = None,
         le: float | None = None, lt: float | None = None) -> Any:
    """A ``(from, to)`` field: two values, from < to, each within the bounds."""
    return param(default, ge=ge, gt=gt, le=le, lt=lt, length=2, ordered=True)


def nested(cls: type) -> Any:
    """A field holding a parameter group of class ``cls`` (default: its defaults)."""
    return field(default_factory=cls, metadata={"spec": NestedSpec(cls)})


def spec_of(cls: type, name: str) -> Spec | None:
    """The declared range of field ``name`` of a parameter class (None: none declared)."""
    return next((f.metadata.get("spec") for f in fields(cls) if f.name == name), None)


def qualified(cls: type, name: str) -> str:
    """A parameter's name as the user writes it: ``neck.girth_deviation``."""
    return f"{getattr(cls, '_group', '') or cls.__name__}.{name}"


def _resolve(obj: Any, ref: str) -> Any:
    m = _REF.match(ref)
    if m is None:
        raise TypeError(f"bad field reference {ref!r}")
    v = getattr(obj, m.group(1))
    return v if m.group(2) is None else v[int(m.group(2))]


def check(obj: Any) -> None:
    """Check every field of a parameter instance against its range, then the class's relations.

    Raises:
        ParameterError: the first value out of range, in one line naming it.
    """
    cls = type(obj)
    for f in fields(obj):
        spec = f.metadata.get("spec")
        value = getattr(obj, f.name)
        if spec is not None and not spec.accepts(value):
            raise ParameterError(f"{qualified(cls, f.name)} must be {spec.describe()}, got {fmt(value)}")
    for left, op, right in getattr(cls, "_relations", ()):
        a, b = _resolve(obj, left), _resolve(obj, right)
        test, words = _OPS[op]
        if not test(a, b):
            raise ParameterError(f"{qualified(cls, left)} must be {words} {qualified(cls, right)}, "
                                 f"got {fmt(a)} and {fmt(b)}")


class Params:
    """Base of the parameter dataclasses: every field is checked on construction.

    Subclass keywords:
        group: the prefix the user writes (``neck`` in ``neck.girth_deviation``;
            default: the class name).
        relations: rules between fields, ``(left, "<" or "<=", right)``.
    """

    _group: ClassVar[str] = ""
    _relations: ClassVar[tuple[Relation, ...]] = ()

    def __init_subclass__(cls, *, group: str = "", relations: tuple[Relation, ...] = (), **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        for _, op, _ in relations:
            if op not in _OPS:
                raise TypeError(f"{cls.__name__}: relation operator must be < or <=, got {op!r}")
        cls._group = group
        cls._relations = tuple(relations)

    def __post_init__(self) -> None:
        check(self)
