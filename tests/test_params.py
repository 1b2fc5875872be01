"""surfacing.params: every parameter's declared range, tested at both ends from
the metadata itself; the defaults; the issue's bad values through the Python
API, ``--set``, ``--config`` and a profile (all refused before a scan is
loaded); ``scanblock defaults`` as TOML; the shipped profiles; and the
documentation of every parameter."""

from __future__ import annotations

import dataclasses
import importlib
import math
import tomllib
from pathlib import Path
from typing import Any

import pytest

from landmarks import load_profile
from landmarks.body_cad import BodySurfaceParams
from landmarks.calibrate import CalibrationParams, profile_to_toml
from landmarks.corrections import builtin_profiles
from landmarks.paramfile import field_docs
from landmarks.params import LandmarkParams
from scanblock.cli import main
from surfacing import (CleaningParams, FitParams, FrameParams, ParameterError, ReconstructParams, ScanParams,
                       SectionParams, SurfaceParams)
from surfacing.params import Bounds, NestedSpec, TupleSpec, fmt, qualified, spec_of

ROOT = Path(__file__).resolve().parents[1]
THIN = str(ROOT / "examples" / "data" / "female_thin.ply")

#: Every parameter class: the landmark groups, calibration, the body's CAD
#: surfaces and the surfacing classes.
CLASSES = [type(getattr(LandmarkParams(), f.name)) for f in dataclasses.fields(LandmarkParams)] + [
    CalibrationParams, BodySurfaceParams, FitParams, SectionParams, FrameParams, CleaningParams,
    ReconstructParams, ScanParams, SurfaceParams]
FIELDS = [(cls, f.name) for cls in CLASSES for f in dataclasses.fields(cls)]
IDS = [qualified(cls, name) for cls, name in FIELDS]


def _step(v: Any, up: bool) -> Any:
    """The next representable value above (``up``) or below ``v``."""
    if isinstance(v, int) and not isinstance(v, bool):
        return v + (1 if up else -1)
    return math.nextafter(float(v), math.inf if up else -math.inf)


def _ends(b: Bounds) -> list[tuple[Any, Any, bool]]:
    """(just inside, just outside, at the lower end?) at each declared end of a numeric range."""
    out = []
    if b.ge is not None:
        out.append((b.ge, _step(b.ge, False), True))
    if b.gt is not None:
        out.append((_step(b.gt, True), b.gt, True))
    if b.le is not None:
        out.append((b.le, _step(b.le, True), False))
    if b.lt is not None:
        out.append((_step(b.lt, False), b.lt, False))
    if b.kind == "int":
        out = [(int(i), int(o), low) for i, o, low in out]
    return out


def _with_item(spec: TupleSpec, tup: tuple, i: int, v: Any) -> tuple:
    """``tup`` with item ``i`` set to ``v``, the other items moved (within
    their range) where an increasing tuple would fall out of order."""
    t = list(tup)
    t[i] = v
    if spec.ordered:
        for j in range(i - 1, -1, -1):
            if not t[j] < t[j + 1]:
                lo = spec.item(j).ge if spec.item(j).ge is not None else spec.item(j).gt
                t[j] = lo if lo is not None and lo < t[j + 1] and spec.item(j).accepts(lo) else _step(t[j + 1], False)
        for j in range(i + 1, len(t)):
            if not t[j - 1] < t[j]:
                hi = spec.item(j).le if spec.item(j).le is not None else spec.item(j).lt
                t[j] = hi if hi is not None and hi > t[j - 1] and spec.item(j).accepts(hi) else _step(t[j - 1], True)
    return tuple(t)


def _ref(ref: str) -> tuple[str, int | None]:
    name, _, idx = ref.partition("[")
    return name, int(idx.rstrip("]")) if idx else None


def _get(values: dict, ref: str) -> Any:
    name, i = _ref(ref)
    return values[name] if i is None else values[name][i]


def _set(cls: type, values: dict, ref: str, v: Any) -> None:
    name, i = _ref(ref)
    values[name] = v if i is None else _with_item(spec_of(cls, name), values[name], i, v)


def _touches(ref: str, tested: str) -> bool:
    """Whether a relation side ``ref`` is the tested field (or item)."""
    (rn, ri), (tn, ti) = _ref(ref), _ref(tested)
    return rn == tn and (ri is None or ti is None or ri == ti)


def _build(cls: type, name: str, value: Any, item: int | None = None):
    """An instance with ``name`` = ``value`` (whose item ``item`` is the one
    tested) and the other fields at their defaults, except where a declared
    relation needs its other side moved."""
    values = {f.name: getattr(cls(), f.name) for f in dataclasses.fields(cls)}
    values[name] = value
    tested = name if item is None else f"{name}[{item}]"
    for left, op, right in cls._relations:
        a, b = _get(values, left), _get(values, right)
        if (a < b) if op == "<" else (a <= b):
            continue
        if _touches(left, tested):  # move the right side up to the tested value
            _set(cls, values, right, a if op == "<=" else _step(a, True))
        elif _touches(right, tested):
            _set(cls, values, left, b if op == "<=" else _step(b, False))
    return cls(**values)


def _refused(cls: type, name: str, value: Any) -> None:
    """Constructing with ``name`` = ``value`` raises one line naming the parameter."""
    with pytest.raises(ParameterError) as err:
        dataclasses.replace(cls(), **{name: value})
    msg = str(err.value)
    assert msg.startswith(qualified(cls, name) + " must be "), msg
    assert "\n" not in msg and msg.endswith(fmt(value)), msg


def test_every_field_declares_a_range_and_a_meaning():
    for cls, name in FIELDS:
        assert spec_of(cls, name) is not None, qualified(cls, name)
        assert field_docs(cls).get(name), f"{qualified(cls, name)} is not in the class docstring"
        assert "__post_init__" not in vars(cls), f"{cls.__name__} checks by hand"


def test_defaults_pass():
    for cls in CLASSES:
        obj = cls()
        for f in dataclasses.fields(cls):
            assert spec_of(cls, f.name).accepts(getattr(obj, f.name)), qualified(cls, f.name)


@pytest.mark.parametrize("cls,name", FIELDS, ids=IDS)
def test_range_at_both_ends(cls, name):
    spec = spec_of(cls, name)
    default = getattr(cls(), name)
    if isinstance(spec, NestedSpec):
        _refused(cls, name, 5)
        return
    if isinstance(spec, Bounds):
        if spec.kind == "bool":
            for v in (True, False):
                assert getattr(_build(cls, name, v), name) is v
            for bad in (1, "yes"):
                _refused(cls, name, bad)
        elif spec.choices is not None:
            for v in spec.choices:
                assert getattr(_build(cls, name, v), name) == v
            _refused(cls, name, "no_such_choice")
        else:
            ends = _ends(spec)
            assert ends, f"{qualified(cls, name)}: no bound declared"
            for inside, outside, _ in ends:
                assert getattr(_build(cls, name, inside), name) == inside
                _refused(cls, name, outside)
            _refused(cls, name, "5")
            if spec.kind == "int":
                _refused(cls, name, default + 0.5)
            else:
                _refused(cls, name, math.nan)
        return
    # tuples: each position's ends (the first item at the lower end, the last at
    # the upper one when all share a range), their number, order and repeats
    n = len(default)
    shared = not isinstance(spec.items, tuple)
    tested = 0
    if shared and spec.items.choices is not None:
        for v in spec.items.choices:
            assert getattr(_build(cls, name, (v,)), name) == (v,)
        _refused(cls, name, ("no_such_choice",))
        tested += 1
    for i in range(n) if not shared else (0, n - 1) if spec.items.choices is None else ():
        for inside, outside, lower in _ends(spec.item(i)):
            if shared and (i == 0) != lower:
                continue
            assert getattr(_build(cls, name, _with_item(spec, default, i, inside), i), name)[i] == inside
            _refused(cls, name, _with_item(spec, default, i, outside))
            tested += 1
    assert tested, f"{qualified(cls, name)}: no item range declared"
    _refused(cls, name, 5.0)
    if spec.length is not None:
        _refused(cls, name, default + default[-1:])
    if spec.min_length:
        _refused(cls, name, ())
    if spec.ordered:
        _refused(cls, name, tuple(reversed(default)))
    if spec.distinct:
        _refused(cls, name, default + default[:1])


def test_relations_are_checked():
    for cls in CLASSES:
        for left, op, right in cls._relations:
            values = {f.name: getattr(cls(), f.name) for f in dataclasses.fields(cls)}
            b = _get(values, right)
            _set(cls, values, left, b if op == "<" else _step(b, True))  # just beyond the right side
            lname = _ref(left)[0]
            assert spec_of(cls, lname).accepts(values[lname]), left  # in its own range
            with pytest.raises(ParameterError) as err:
                cls(**values)
            msg = str(err.value)
            assert msg.startswith(qualified(cls, left) + " must be ") and qualified(cls, right) in msg, msg


def test_the_issues_examples_through_the_python_api():
    from landmarks.params import NeckParams, StackParams
    from landmarks.params_upper import ArmscyeParams

    for bad in (-5.0, 7.0):
        with pytest.raises(ParameterError, match=r"^neck\.girth_deviation must be between 0\.01 and 0\.6, got "):
            NeckParams(girth_deviation=bad)
    with pytest.raises(ParameterError, match=r"^armscye\.search_range must be 2 increasing values"):
        ArmscyeParams(search_range=(0.85, 0.62))
    with pytest.raises(ParameterError, match=r"^stack\.spacing_mm must be between 0\.5 and 20, got 1e-06$"):
        StackParams(spacing_mm=1e-6)
    # limits that must stay ordered can be moved together in any order
    p = LandmarkParams().with_overrides({"shape.bmi_obese": 30.0, "shape.bmi_thin": 26.0})
    assert (p.shape.bmi_thin, p.shape.bmi_obese) == (26.0, 30.0)


@pytest.fixture
def no_scan_loading(monkeypatch):
    """Loading a scan fails the test: the parameters must be refused first."""
    def boom(*args, **kwargs):
        raise AssertionError("the scan was loaded before the parameters were checked")

    monkeypatch.setattr(importlib.import_module("scanblock.run"), "prepare_scan", boom)


@pytest.mark.parametrize("setting,expected", [
    ("neck.girth_deviation=-5", "neck.girth_deviation must be between 0.01 and 0.6, got -5"),
    ("neck.girth_deviation=7", "neck.girth_deviation must be between 0.01 and 0.6, got 7"),
    ("armscye.search_range=[0.85, 0.62]", "armscye.search_range must be 2 increasing values, each between 0 and 1, "
                                          "got (0.85, 0.62)"),
    ("stack.spacing_mm=1e-6", "stack.spacing_mm must be between 0.5 and 20, got 1e-06"),
    ("waist.min_sections=4.5", "parameter waist.min_sections: cannot use 4.5 (an integer is needed)"),
])
def test_bad_values_on_the_command_line(setting, expected, capsys, no_scan_loading):
    assert main(["landmarks", THIN, "--set", setting]) == 2
    err = capsys.readouterr().err
    assert err == f"scanblock: error: {expected}\n"


def test_bad_values_in_a_configuration_file_and_a_profile(tmp_path, capsys, no_scan_loading):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[neck]\ngirth_deviation = -5\n")
    assert main(["landmarks", THIN, "--config", str(cfg)]) == 2
    assert capsys.readouterr().err == "scanblock: error: neck.girth_deviation must be between 0.01 and 0.6, got -5\n"
    prof = tmp_path / "prof.toml"
    prof.write_text('[[correction]]\nfactor = "bmi"\ngroup = "thin"\nlandmarks = ["back_neck"]\n'
                    'parameter = "neck.girth_deviation"\nvalue = 7\n')
    assert main(["landmarks", THIN, "--profile", str(prof)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("scanblock: error: profile ") and err.count("\n") == 1
    assert err.endswith("neck.girth_deviation must be between 0.01 and 0.6, got 7\n")


def test_defaults_print_as_toml_that_reads_back(capsys):
    assert main(["defaults"]) == 0
    text = capsys.readouterr().out
    data = tomllib.loads(text)

    def plain(v):
        return {k: plain(x) for k, x in v.items()} if isinstance(v, dict) else list(v) if isinstance(v, tuple) else v

    assert data == plain(LandmarkParams().to_dict())
    # one comment line before each parameter, none longer than a line
    lines = text.splitlines()
    keys = [i for i, t in enumerate(lines) if t and t[0].isalpha()]
    assert len(keys) == sum(len(g) for g in data.values())
    assert all(lines[i - 1].startswith("# ") and not lines[i - 2].startswith("# ") for i in keys)
    assert "range [0.01, 0.6]" in lines[keys[[lines[i].split(" ")[0] for i in keys].index("girth_deviation")] - 1]


def test_shipped_profiles_load_and_their_rules_pass():
    for name in builtin_profiles():
        prof = load_profile(name)
        for r in prof.rules:
            if r.parameter is not None:
                p = LandmarkParams().with_overrides({r.parameter: r.value})
                group, field = r.parameter.split(".")
                assert getattr(getattr(p, group), field) == r.value


def test_profile_toml_round_trips(tmp_path):
    for name in builtin_profiles():
        prof = load_profile(name)
        f = tmp_path / f"{name}.toml"
        f.write_text(profile_to_toml(prof), encoding="utf-8")
        assert load_profile(str(f)) == prof


def test_every_parameter_is_in_the_docs():
    text = (ROOT / "docs" / "parameters.md").read_text(encoding="utf-8")
    for cls, name in FIELDS:
        spec = spec_of(cls, name)
        if isinstance(spec, NestedSpec):
            head = f"- **`{name}`**: a `{spec.cls.__name__}`"
        else:
            head = f"- **`{name}`** = `{fmt(getattr(cls(), name))}`, range `{spec.short()}`."
        section = f"## [{cls._group}]" if cls._group else f"## {cls.__name__}"
        part = text.split(section + "\n", 1)
        assert len(part) == 2, f"docs/parameters.md has no section {section}"
        assert head in part[1].split("\n## ", 1)[0], f"docs/parameters.md: {qualified(cls, name)} is stale"
