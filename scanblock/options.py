"""Options of the ``scanblock`` commands, checked: each bad one is a
:class:`~surfacing.ParameterError` naming the option."""

from __future__ import annotations

import json
import os
from dataclasses import fields, replace
from pathlib import Path
from typing import Iterable

from landmarks import LandmarkParams, Profile, load_profile, parse_assignments
from patterns import BlockError, BlockOptions
from surfacing import ParameterError, ScanNotFoundError

#: Largest seam allowance accepted (mm).
MAX_SEAM_ALLOWANCE_MM = 50.0
#: Body weights accepted for the BMI (kg).
WEIGHT_RANGE_KG = (20.0, 300.0)


def check_seam_allowance(mm: float) -> None:
    """A seam allowance outside 0..MAX_SEAM_ALLOWANCE_MM is a user error."""
    if not 0.0 <= mm <= MAX_SEAM_ALLOWANCE_MM:
        raise ParameterError(f"--seam-allowance must be between 0 and {MAX_SEAM_ALLOWANCE_MM:g} mm, got {mm}")


def check_weight(weight_kg: float | None) -> None:
    """A body weight outside :data:`WEIGHT_RANGE_KG` is a user error (None: not given)."""
    lo, hi = WEIGHT_RANGE_KG
    if weight_kg is not None and not lo <= weight_kg <= hi:
        raise ParameterError(f"weight must be between {lo:g} and {hi:g} kg, got {weight_kg}")


def parse_choices(text: str, choices: Iterable[str], option: str = "--format") -> list[str]:
    """``"dxf,svg"`` -> ["dxf", "svg"]; names not in ``choices`` are a user error."""
    choices = list(choices)
    items = [t.strip().lower() for t in text.split(",") if t.strip()]
    bad = [t for t in items if t not in choices]
    if bad or not items:
        raise ParameterError(f"{option} takes a comma list of {', '.join(choices)}; got {text!r}")
    return items


def block_options(assignments: list[str]) -> BlockOptions:
    """BlockOptions with ``name=value`` overrides (user errors as ParameterError)."""
    names = {f.name for f in fields(BlockOptions)}
    kw = {}
    for a in assignments:
        k, sep, v = a.partition("=")
        k = k.strip()
        if not sep or k not in names:
            raise ParameterError(f"--option takes NAME=VALUE with NAME one of {', '.join(sorted(names))}; got {a!r}")
        try:
            kw[k] = float(v)
        except ValueError:
            raise ParameterError(f"--option {k}: {v!r} is not a number") from None
    try:
        return replace(BlockOptions(), **kw)
    except BlockError as exc:
        raise ParameterError(str(exc)) from None


def measurement_values(path: str | os.PathLike) -> tuple[dict[str, float | None], str]:
    """``{id: value}`` and the subject name from a ``scanblock measure`` JSON file."""
    p = Path(path)
    if not p.is_file():
        raise ScanNotFoundError(f"{p}: no such file")
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
        if not str(data.get("schema", "")).startswith("scanblock.measurements/"):
            raise ValueError("not a scanblock measurement file (no schema scanblock.measurements/...)")
        values = {k: v.get("value") for k, v in data["measurements"].items()}
    except (ValueError, KeyError, AttributeError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{p}: {exc}") from None
    return values, Path(str(data.get("source") or p.stem)).stem


def method_setup(config: str | None = None, overrides: Iterable[str] = (),
                 profile: str = "none") -> tuple[LandmarkParams, Profile]:
    """The method parameters (defaults, a TOML file, ``group.name=value``
    overrides) and the correction profile; bad ones raise ParameterError
    (before any scan is loaded: the value of each of the profile's parameter
    rules is checked too, though it is applied only to the bodies of its group;
    an override that contradicts a parameter the profile was calibrated with is refused)."""
    params = LandmarkParams.from_toml(config) if config else LandmarkParams()
    if overrides:
        params = params.with_overrides(parse_assignments(list(overrides)))
    prof = load_profile(profile)
    given = method_overrides(list(overrides)) if overrides else {}
    for k, v in prof.parameters:
        if k in given and given[k] != v:
            raise ParameterError(f"--set {k}={given[k]} conflicts with profile {profile}, calibrated with {k} = {v}")
    for r in prof.rules:
        if r.parameter is not None:
            try:
                params.with_overrides({r.parameter: r.value})
            except ParameterError as exc:
                raise ParameterError(f"profile {profile}: {exc}") from None
    return params, prof


def method_overrides(items: list[str]) -> dict:
    """``--set`` assignments as method parameters, typed and range-checked
    (an unknown name or a value out of range fails in one line)."""
    raw = parse_assignments(items)
    p = LandmarkParams().with_overrides(raw)
    return {k: getattr(getattr(p, k.split(".", 1)[0]), k.split(".", 1)[1]) for k in raw}
