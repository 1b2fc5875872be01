"""All 15 landmarks of a scan, the body-shape groups and the corrections."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from surfacing import FitParams, Scan, SectionCurve, SectionParams

from .armpit import CREASE_METHOD
from .armscye import find_armscye
from .back import find_back
from .body import Body
from .bust import find_bust
from .corrections import WHOLE_POINT_PARAMETERS, Profile, active_rules, apply_offsets, load_profile, onto_surface
from .neck import NeckResult, find_neck
from .params import LandmarkParams
from .plausibility import check_body, check_landmarks
from .results import LANDMARK_IDS, LANDMARK_SCHEMA, Correction, Landmark, ShapeFactors
from .shape import shape_factors
from .waist import find_waist


@dataclass(frozen=True, eq=False)
class LandmarkResult:
    """Landmarks of one scan with the curves they were found on."""

    scan: Scan
    landmarks: dict[str, Landmark]
    factors: ShapeFactors
    corrections: tuple[Correction, ...]
    profile: str
    curves: dict[str, SectionCurve] = field(default_factory=dict)
    params: LandmarkParams = field(default_factory=LandmarkParams)
    timings: dict[str, float] = field(default_factory=dict)
    body: Body | None = None
    #: Height of each side's temporary axilla, where the arm separates from the torso (mm).
    temporary_axilla_z: dict[str, float] = field(default_factory=dict)
    #: What the body-level checks found doubtful (:mod:`landmarks.plausibility`).
    body_warnings: tuple[str, ...] = ()

    @property
    def status(self) -> str:
        """"ok", or "warning" when the scan, the body or any landmark has a
        warning or a landmark is missing."""
        doubtful = self.scan.report.warnings or self.body_warnings or any(
            l.status != "ok" for l in self.landmarks.values())
        return "warning" if doubtful else "ok"

    def position(self, lid: str, frame: str = "canonical") -> np.ndarray | None:
        """A landmark's position, canonical mm or in the scan's own frame."""
        l = self.landmarks[lid]
        if l.position is None:
            return None
        p = np.asarray(l.position)
        return p if frame == "canonical" else self.scan.frame.to_scan(p[None])[0]

    def to_dict(self) -> dict:
        """The documented JSON form (schema ``scanblock.landmarks/0.1``)."""
        fr = self.scan.frame
        found = {k: l for k, l in self.landmarks.items() if l.found}
        scan_pos = fr.to_scan(np.array([l.position for l in found.values()])) if found else np.zeros((0, 3))
        return {
            "schema": LANDMARK_SCHEMA,
            "source": self.scan.source,
            "units": fr.units,
            "frame": fr.to_dict(),
            "landmarks": {k: [float(x) for x in p] for k, p in zip(found, scan_pos)},
            "landmarks_canonical_mm": {k: list(l.position) for k, l in found.items()},
            "missing": {k: l.missing_reason for k, l in self.landmarks.items() if not l.found},
            "status": self.status,
            "body_warnings": list(self.body_warnings),
            "details": {k: {"status": l.status, "method": l.method, "warnings": list(l.warnings),
                            "uncorrected_canonical_mm": None if l.uncorrected is None else list(l.uncorrected),
                            "height_range_canonical_mm": None if l.height_range is None else list(l.height_range)}
                        for k, l in self.landmarks.items()},
            "shape": self.factors.to_dict(),
            "profile": self.profile,
            "corrections": [{"landmark": c.landmark, "group": c.group, "offset_mm": list(c.offset_mm),
                             "note": c.note} for c in self.corrections],
            "stature_mm": self.scan.stature,
            "warnings": list(self.scan.report.warnings),
            "parameters": self.params.to_dict(),
        }

    def to_csv(self) -> str:
        """One row per landmark: id, scan-frame x y z, canonical x y z, corrected flag."""
        rows = ["id,x,y,z,x_mm,y_mm,z_mm,found,corrected"]
        fixed = {c.landmark for c in self.corrections}
        for k in LANDMARK_IDS:
            l = self.landmarks[k]
            if l.found:
                s = self.position(k, "scan")
                c = l.position
                rows.append(f"{k},{s[0]:.6g},{s[1]:.6g},{s[2]:.6g},{c[0]:.3f},{c[1]:.3f},{c[2]:.3f},1,{int(k in fixed)}")
            else:
                rows.append(f"{k},,,,,,,0,0")
        return "\n".join(rows) + "\n"


def find_landmarks(scan: Scan, params: LandmarkParams = LandmarkParams(),
                   profile: str | Profile = "none", weight_kg: float | None = None,
                   sections: SectionParams = SectionParams(), fit: FitParams = FitParams()) -> LandmarkResult:
    """Find the 15 landmarks (left and right), shape factors, groups and corrections.

    Args:
        scan: a canonical scan (:func:`surfacing.prepare_scan`).
        params: the method's parameters.
        profile: correction profile name ("none", "study", "anny", "sizestream")
            or a :class:`Profile`; its parameters, if any, override ``params``.
        weight_kg: the subject's weight for the BMI; else estimated from volume.
        sections, fit: sectioning and fitting parameters (the stack spacing
            comes from ``params.stack``).

    Returns:
        Every landmark ID of :data:`LANDMARK_IDS`, found or missing with a reason.
    """
    prof = load_profile(profile) if isinstance(profile, str) else profile
    if prof.parameters:  # the parameters the profile was calibrated with
        params = params.with_overrides(dict(prof.parameters))
    t = {"start": time.perf_counter()}
    body = Body(scan, replace(sections, spacing_mm=params.stack.spacing_mm), fit)
    lm: dict[str, Landmark] = {}
    curves: dict[str, SectionCurve] = {}
    tol = params.confidence.flat_tolerance_mm
    neck = find_neck(body, params.neck, tol=tol)
    lm.update(neck.landmarks)
    for name, c in (("neck_min_girth", neck.min_girth_curve), ("neck_line", neck.neck_line)):
        if c is not None:
            curves[name] = c
    t["neck"] = time.perf_counter()
    ax_z: dict[str, float] = {}
    ax_x: dict[str, float | None] = {"left": None, "right": None}
    gaps: list[float] = []
    for side in ("left", "right"):
        r = find_armscye(body, side, params.armscye, _neck_base(lm))
        lm.update(r.landmarks)
        if r.armscye is not None:
            curves[f"armscye_{side}"] = r.armscye
        if r.arm_gap_mm is not None:
            gaps.append(r.arm_gap_mm)
        if r.temporary_axilla is not None:
            ax_z[side] = float(r.temporary_axilla[2])
            ax_x[side] = float(r.temporary_axilla[0])
    t["armscye"] = time.perf_counter()
    axilla_z = float(np.mean(list(ax_z.values()))) if ax_z else params.armscye.fallback_axilla_fraction * scan.stature
    w = find_waist(body, axilla_z, params.waist, tol)
    lm.update(w.landmarks)
    if w.waistline is not None:
        curves["waistline"] = w.waistline
    t["waist"] = time.perf_counter()
    for side in ("left", "right"):
        lm[f"bust_{side}"] = find_bust(body, axilla_z, side, params.bust, ax_x[side], tol)
    t["bust"] = time.perf_counter()
    for side in ("left", "right"):
        lm.update(find_back(body, side, lm, params.back, tol))
    t["back"] = time.perf_counter()
    factors = shape_factors(body, lm, params.shape, weight_kg, float(np.mean(gaps)) if gaps else None)
    t["shape"] = time.perf_counter()
    rules = active_rules(prof, factors)
    # a height a parameter rule set goes onto the surface from either side; a
    # whole point found again (the armpit crease) stays where it was found
    lm, done, by_rule = _parameter_rules(body, lm, rules, params, neck, tol)
    lm, offs = apply_offsets(lm, rules)
    done += offs
    # a horizontal offset slides a point along the surface: back onto it from either side
    by_rule.update(dict.fromkeys(c.landmark for c in offs if c.offset_mm[0] or c.offset_mm[1]))
    # the armpit's crease is a point inside the body, corrected or not
    inside = {k for k, l in lm.items() if l.found and l.method.startswith(CREASE_METHOD)}
    lm, placed = onto_surface(body, lm, dict.fromkeys(c.landmark for c in done if c.landmark not in inside),
                              params.correction, by_rule)
    done += placed
    t["corrections"] = time.perf_counter()
    ordered = {k: lm.get(k, Landmark.missing(k, "not searched")) for k in LANDMARK_IDS}
    body_warnings: tuple[str, ...] = ()
    if params.checks.enabled:
        body_warnings = check_body(scan, ordered, params.checks)
        ordered = check_landmarks(scan, ordered, params.checks, frozenset(inside))
    t["checks"] = time.perf_counter()
    keys = list(t)
    timings = {k: t[k] - t[keys[i - 1]] for i, k in enumerate(keys) if i}
    return LandmarkResult(scan, ordered, factors, tuple(done), prof.name, curves, params, timings, body, ax_z,
                          body_warnings)


def _parameter_rules(body: Body, lm: dict[str, Landmark], rules, params: LandmarkParams, neck: NeckResult,
                     tol: float) -> tuple[dict[str, Landmark], list[Correction], dict[str, None]]:
    """Apply the active rules that set a method parameter: each point they
    list takes the height found again with the rule's value (the neck is
    found once per value; steps 1-2 are reused when only the girth deviation
    changes).  A rule sets the height only: across the body the point stays
    where the method found it (then goes onto the surface there), as a larger
    deviation's own side neck points slide out over the shoulders; a
    parameter of :data:`WHOLE_POINT_PARAMETERS` gives the whole point found
    again (the armpit's crease lies between the folds, not above the lowest
    point of the armscye curve).  A rule
    moves points, not curves: the neck line stays the one found with the
    method's own parameters (a larger deviation's plane often runs into the
    shoulders and gives none), so points it moved lie off it.  Returns the
    landmarks, the corrections and the IDs given a height only."""
    lm, done, heights = dict(lm), [], {}
    reruns: dict[tuple[str, float], dict[str, Landmark]] = {}
    for r in rules:
        if r.parameter is None:
            continue
        if (r.parameter, r.value) not in reruns:
            reruns[(r.parameter, r.value)] = _found_again(body, lm, params, r.parameter, r.value, neck, tol)
        again = reruns[(r.parameter, r.value)]
        for k in r.landmarks:
            if k in again and again[k].found and lm[k].found:
                old = lm[k].position
                whole = r.parameter in WHOLE_POINT_PARAMETERS
                new = tuple(again[k].position) if whole else (old[0], old[1], float(again[k].position[2]))
                lm[k] = replace(again[k], position=new, uncorrected=lm[k].uncorrected,
                                method=again[k].method + f"; {'found again' if whole else 'height corrected'} "
                                                         f"{r.factor}={r.group}")
                done.append(Correction(k, f"{r.factor}={r.group}", tuple(float(a - b) for a, b in zip(new, old)),
                                       f"{r.parameter} = {r.value}"))
                if not whole:
                    heights[k] = None
    return lm, done, heights


def _found_again(body: Body, lm: dict[str, Landmark], params: LandmarkParams, parameter: str, value: float,
                 neck: NeckResult, tol: float) -> dict[str, Landmark]:
    """The landmarks of the family ``parameter`` belongs to (neck, armscye),
    found again with it set to ``value`` (none for another family)."""
    p2 = params.with_overrides({parameter: value})
    if parameter.startswith("neck."):
        same = replace(p2.neck, girth_deviation=params.neck.girth_deviation) == params.neck
        return find_neck(body, p2.neck, p2.neck.girth_deviation, tol, neck.minimum if same else None).landmarks
    if parameter.startswith("armscye."):
        base = _neck_base(lm)
        return {k: v for side in ("left", "right") for k, v in find_armscye(body, side, p2.armscye, base).landmarks.items()}
    return {}


def _neck_base(lm: dict[str, Landmark]) -> float | None:
    """The neck's base height (the lowest of the back and side neck points), or None."""
    z = [lm[k].position[2] for k in ("side_neck_left", "side_neck_right", "back_neck") if k in lm and lm[k].found]
    return min(z) if z else None
