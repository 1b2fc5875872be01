"""Group corrections as named calibration profiles stored as TOML.

A profile is a list of ``[[correction]]`` tables, each applying to the
landmarks it lists when the body falls in ``group`` of ``factor`` ("bmi",
"neck", "shoulder", "upper_body", "arms" (close/apart, not a study factor); or
"all", every body), either as an ``offset_mm`` added to the
position or as a ``parameter`` of the method set to ``value`` before the
landmark is found again.  ``study`` (the published corrections), ``anny``
(calibrated on generated bodies, ``benchmarks/make_anny_profile.py``) and
``none`` ship with scanblock; a user passes a file of their own for their
scanner.  The study's offsets are vertical; a calibration against another
scanner's points may add horizontal ones.  A point they leave in the air (or,
moved horizontally, inside the body) is put back on the surface at its
corrected height (:func:`onto_surface`).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np

from surfacing import ParameterError, Plane

from .results import Correction, Landmark, ShapeFactors

#: Factors a rule may name ("all", group "all": every body) and their groups.
GROUPS = {
    "all": ("all",),
    "bmi": ("thin", "normal", "obese"),
    "neck": ("forward", "normal", "backward"),
    "shoulder": ("raised", "normal", "sloped"),
    "upper_body": ("forward", "normal", "backward"),
    "arms": ("close", "apart"),
}
FACTORS = tuple(GROUPS)

#: Method parameters whose rule gives a point the whole position found again
#: with the rule's value, not only its height: the armpit's crease is a point
#: of its own, between the axilla folds inside the body (as a scanner's
#: armpit is), not above the lowest point of the armscye curve.  It stays
#: there (:func:`onto_surface` moves it only out of the air), and calibration
#: fits it no horizontal offsets.
WHOLE_POINT_PARAMETERS = frozenset({"armscye.axilla_notch_fraction"})


@dataclass(frozen=True)
class CorrectionRule:
    """One rule of a profile."""

    factor: str
    group: str
    landmarks: tuple[str, ...]
    offset_mm: tuple[float, float, float] | None = None
    parameter: str | None = None
    value: float | None = None

    def applies(self, groups: dict) -> bool:
        """Whether the rule corrects a body in ``groups`` (factor -> group)."""
        return self.factor == "all" or groups.get(self.factor) == self.group


@dataclass(frozen=True)
class Profile:
    """A named calibration profile.

    Attributes:
        name, description: of the profile.
        rules: its corrections.
        parameters: method parameters ("group.name", value) the landmarks are
            found with before the rules apply: the ones the profile was
            calibrated with (a scanner's definition of a point, e.g. its
            side waist at the widest point).
    """

    name: str
    description: str
    rules: tuple[CorrectionRule, ...]
    parameters: tuple[tuple[str, object], ...] = ()


def builtin_profiles() -> list[str]:
    """Names of the profiles that ship with scanblock."""
    return sorted(p.name[:-5] for p in resources.files("landmarks.profiles").iterdir() if p.name.endswith(".toml"))


def load_profile(name_or_path: str) -> Profile:
    """A built-in profile by name, or a profile TOML file by path."""
    if name_or_path in builtin_profiles():
        text = resources.files("landmarks.profiles").joinpath(f"{name_or_path}.toml").read_text("utf-8")
        where = name_or_path
    else:
        p = Path(name_or_path)
        if not p.is_file():
            raise ParameterError(f"unknown correction profile {name_or_path!r} "
                                 f"(built in: {', '.join(builtin_profiles())}; or a TOML file)")
        text, where = p.read_text("utf-8"), str(p)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{where}: not a valid TOML profile ({exc})") from exc
    rules = []
    for i, r in enumerate(data.get("correction", [])):
        try:
            factor, group = str(r["factor"]), str(r["group"])
            lms = tuple(str(x) for x in r["landmarks"])
        except (KeyError, TypeError) as exc:
            raise ParameterError(f"{where}: correction {i + 1} needs factor, group and landmarks") from exc
        if factor not in FACTORS:
            raise ParameterError(f"{where}: correction {i + 1}: factor must be one of {', '.join(FACTORS)}")
        if group not in GROUPS[factor]:
            raise ParameterError(f"{where}: correction {i + 1}: group of {factor} must be one of "
                                 f"{', '.join(GROUPS[factor])}, got {group!r}")
        off = r.get("offset_mm")
        if off is not None and len(off) != 3:
            raise ParameterError(f"{where}: correction {i + 1}: offset_mm needs three numbers")
        if (off is None) == ("parameter" not in r):
            raise ParameterError(f"{where}: correction {i + 1}: give either offset_mm or parameter and value")
        rules.append(CorrectionRule(factor, group, lms, None if off is None else tuple(float(x) for x in off),
                                    r.get("parameter"), None if "value" not in r else float(r["value"])))
    pars = data.get("parameters", {})
    if not isinstance(pars, dict):
        raise ParameterError(f"{where}: [parameters] must be a table of group.name = value")
    flat = {f"{k}.{k2}": v2 for k, v in pars.items() if isinstance(v, dict) for k2, v2 in v.items()}
    flat.update({str(k): v for k, v in pars.items() if not isinstance(v, dict)})
    try:
        from .params import LandmarkParams

        LandmarkParams().with_overrides(flat)
    except ParameterError as exc:
        raise ParameterError(f"{where}: [parameters]: {exc}") from exc
    return Profile(str(data.get("name", Path(where).stem)), str(data.get("description", "")), tuple(rules),
                   tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in flat.items())))


def active_rules(profile: Profile, factors: ShapeFactors) -> list[CorrectionRule]:
    """The rules whose group the body falls in."""
    return [r for r in profile.rules if r.applies(factors.groups)]


def apply_offsets(lm: dict[str, Landmark], rules: list[CorrectionRule]) -> tuple[dict[str, Landmark], list[Correction]]:
    """Add the offsets of the active rules; the uncorrected position is kept
    (a height range moves with its point)."""
    out = dict(lm)
    done = []
    for r in rules:
        if r.offset_mm is None:
            continue
        for k in r.landmarks:
            l = out.get(k)
            if l is None or l.position is None:
                continue
            pos = tuple(a + b for a, b in zip(l.position, r.offset_mm))
            hr = None if l.height_range is None else tuple(z + r.offset_mm[2] for z in l.height_range)
            out[k] = replace(l, position=pos, method=l.method + f"; corrected {r.factor}={r.group}", height_range=hr)
            done.append(Correction(k, f"{r.factor}={r.group}", r.offset_mm))
    return out, done


_SLAB_MM = 50.0  # half-height of the scan cut around a point's height (not a method number)


def _nearest_on_loops(loops, q: np.ndarray) -> tuple[float, np.ndarray] | None:
    """Distance from the 2D point ``q`` to the nearest closed polyline of
    ``loops``, and that nearest point."""
    best = None
    for lp in loops:
        a = lp.points
        b = np.roll(a, -1, axis=0)
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0.0, 1.0)
        c = a + t[:, None] * ab
        d = np.linalg.norm(c - q, axis=1)
        i = int(np.argmin(d))
        if best is None or d[i] < best[0]:
            best = (float(d[i]), c[i])
    return best


def onto_surface(body, lm: dict[str, Landmark], ids, p, always=()) -> tuple[dict[str, Landmark], list[Correction]]:
    """Put corrected points back on the surface at their corrected heights.

    Args:
        body: the scan's :class:`landmarks.body.Body`.
        lm: the landmarks, corrected.
        ids: the IDs a correction moved.
        p: :class:`landmarks.params.CorrectionParams`.
        always: of those, the IDs a parameter rule gave a new height or an
            offset moved horizontally: they go onto the surface from inside
            the body too (a vertical offset's point only from the air: the
            study's axilla offsets lift it into the armpit).

    Returns:
        The landmarks, and a correction ("surface") for each point moved: the
        nearest point of the horizontal section at its height, the height kept.
        A point farther than ``p.onto_surface_max_mm`` stays, with a warning.
    """
    out, done = dict(lm), []
    if not p.onto_surface:
        return out, done
    for k in ids:
        l = out.get(k)
        if l is None or l.position is None:
            continue
        pos = np.asarray(l.position, dtype=float)
        # a slab wide enough to hold whole faces of a coarse mesh
        sec = body.section(Plane.horizontal(float(pos[2])), float(pos[2]) - _SLAB_MM, float(pos[2]) + _SLAB_MM)
        q = np.asarray(sec.plane.to_local(pos[None])[0][:2], dtype=float)
        if not sec.loops or (k not in always and any(lp.contains(q) for lp in sec.loops)):
            continue
        hit = _nearest_on_loops(sec.loops, q)
        if hit is None or hit[0] < p.onto_surface_min_mm:
            continue
        if hit[0] > p.onto_surface_max_mm:
            out[k] = replace(l, warnings=l.warnings + (f"the corrected point lies {hit[0]:.0f} mm off the surface",))
            continue
        w = sec.plane.to_world(hit[1][None])[0]
        new = (float(w[0]), float(w[1]), float(pos[2]))
        out[k] = replace(l, position=new, method=l.method + "; put on the surface at its corrected height")
        done.append(Correction(k, "surface", (new[0] - pos[0], new[1] - pos[1], 0.0),
                               "moved horizontally onto the surface at the corrected height"))
    return out, done
