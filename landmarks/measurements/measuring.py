"""Measurements from the landmarks and the fitted curves of one scan.

Every measurement is a small function below, registered in the catalogue of
:mod:`.measurements` with its ISO 20685-1 type and its Seamly2D and FreeSewing
names; its docstring is its definition.  Heights are from the floor (z = 0)
in the canonical frame; the study's own convention (Table 4: neck, shoulder,
axilla and bust heights above the waist level) is given by the
``*_above_waist`` measurements.  Girths taken as a tape takes them are the
perimeter of the convex hull of the section; surface lengths are measured on
plane sections (:mod:`.paths`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from surfacing import Plane, SectionCurve

from .catalogue import CATALOGUE, FUNCTIONS, MEASUREMENT_SCHEMA, Measurement, Missing, Taken
from ..params import MeasureParams
from .paths import surface_arc
from ..finder import LandmarkResult


#: Points of a section sampled to test and cut it at the armpit lines, and the
#: spacing of the points the cut loop is refitted to (mm).
ARM_CLIP_SAMPLES = 720
ARM_CLIP_STEP_MM = 2.0


@dataclass
class Context:
    """What a measurement function sees: the landmarks, the sections, the
    parameters, and a cache of sections shared between measurements."""

    result: LandmarkResult
    params: MeasureParams
    cache: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    @property
    def body(self):
        return self.result.body

    def p(self, lid: str) -> np.ndarray:
        """A found landmark's canonical position (raises :class:`Missing`)."""
        lm = self.result.landmarks.get(lid)
        if lm is None or not lm.found:
            raise Missing(f"landmark {lid} is missing")
        return np.asarray(lm.position, dtype=float)

    def curve(self, name: str, what: str) -> SectionCurve:
        """A curve of the landmark run (raises :class:`Missing` naming ``what``)."""
        c = self.result.curves.get(name)
        if c is None:
            raise Missing(f"no {what}")
        return c

    def z(self, base: str) -> tuple[float, dict]:
        """Height of a landmark, or the mean of its _left/_right points."""
        if base in self.result.landmarks:
            return float(self.p(base)[2]), {}
        sides = {}
        for s in ("left", "right"):
            lm = self.result.landmarks.get(f"{base}_{s}")
            if lm is not None and lm.found:
                sides[s] = float(lm.position[2])
        if not sides:
            raise Missing(f"landmarks {base}_left and {base}_right are missing")
        return float(np.mean(list(sides.values()))), sides

    def horizontal(self, z: float) -> SectionCurve:
        """The fitted torso curve of the horizontal section at height ``z``: the
        exact plane through the centre of the nearest stack section's torso
        (the stack labels the torso loop, tracked from plane to plane).

        Between the waist and the axillae, where the arms can touch the chest
        and join its loop, the loop is cut at the armpit lines (``arm_clip_mm``
        outside the axillae) and refitted; a measurement taken on such a
        section carries a warning saying so (:attr:`notes`)."""
        key = ("h", round(z, 3))
        if key not in self.cache:
            body = self.body
            near = body.torso(body.index(z)) if len(body.heights) else None
            c = None
            if near is not None and abs(body.heights[body.index(z)] - z) <= body.section_params.spacing_mm:
                cx, cy = near.curve.centroid
                m = self.params.arc_margin_mm
                c = body.curve(Plane.make((cx, cy, z), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)), z - m, z + m)
            self.cache[key] = (None, None) if c is None else self._arm_clipped(c, z)
        c, note = self.cache[key]
        if c is None:
            raise Missing(f"no torso section at height {z:.0f} mm")
        if note:
            self.notes.append(note)
        return c

    def _arm_clipped(self, c: SectionCurve, z: float) -> tuple[SectionCurve, str | None]:
        """The section cut at the armpit lines where it reaches past them
        between the waist and the axillae (see :meth:`horizontal`)."""
        from surfacing import ClosedCurve
        from surfacing.polygons import largest_part_in_box

        try:
            axl, axr, w = self.p("axilla_left"), self.p("axilla_right"), float(self.p("back_waist")[2])
        except Missing:
            return c, None
        if not w < z <= max(axl[2], axr[2]):
            return c, None
        lim = self.params.arm_clip_mm
        pts = c.points3d(np.linspace(0.0, 1.0, ARM_CLIP_SAMPLES, endpoint=False))
        lo, hi = axr[0] - lim, axl[0] + lim
        if pts[:, 0].min() >= lo and pts[:, 0].max() <= hi:
            return c, None
        ring = largest_part_in_box(pts[:, :2], (lo, -1e5, hi, 1e5), ARM_CLIP_STEP_MM)
        if ring is None:
            return c, None
        loop = c.plane.to_local(np.column_stack([ring, np.full(len(ring), z)]))
        fitted = ClosedCurve.fit(loop, self.body.fit_params)
        return (SectionCurve(c.plane, fitted, "torso"),
                f"the arms touch the torso at {z:.0f} mm: the section is cut at the armpit lines")

    def hip(self) -> tuple[float, float, tuple[str, ...]]:
        """(height, tape girth, warnings) of the fullest horizontal section below the
        waist: located on the raw stack loops (hull perimeters), then decided on the
        fitted curves of the sections around it."""
        from scipy.spatial import ConvexHull, QhullError

        if "hip" in self.cache:
            return self.cache["hip"]
        body, p = self.body, self.params
        w = float(self.p("back_waist")[2])
        lo, hi = body.scan.crotch_height + p.hip_margin_mm, w - p.hip_margin_mm
        raw = []
        for i, z in enumerate(body.heights):
            t = body.stack[i].torso if lo <= z <= hi else None
            if t is not None and len(t.points) >= 3:
                try:
                    raw.append((ConvexHull(t.points).area, i))  # a 2D hull's "area" is its perimeter
                except QhullError:
                    continue
        if not raw:
            raise Missing("the scan has no torso sections between waist and crotch")
        k = max(raw)[1]
        best = None
        for i in range(max(0, k - p.hip_refine_sections), min(len(body.heights), k + p.hip_refine_sections + 1)):
            c = body.torso(i) if lo <= body.heights[i] <= hi else None
            if c is not None and (best is None or c.tape_girth > best[1]):
                best = (float(body.heights[i]), c.tape_girth)
        if best is None:
            raise Missing("no fitted torso section at the hip")
        warn = ("the fullest section is at the crotch end of the search: the hip may be lower",) \
            if best[0] < lo + p.hip_margin_mm else ()
        self.cache["hip"] = (best[0], best[1], warn)
        return self.cache["hip"]

    def arc(self, a, b, contains, side, taut: bool, extra=None) -> float:
        """Surface (or taut) length between two points (see :func:`.paths.surface_arc`)."""
        p = self.params
        arc = surface_arc(self.body, a, b, contains, side, p.arc_margin_mm, p.arc_max_gap_mm, extra)
        if arc is None:
            raise Missing("the section plane through the end points misses the scan")
        return arc.taut_length if taut else arc.length

    def bilateral(self, fn) -> tuple[float, dict]:
        """Mean of ``fn(side)`` over the sides where it can be taken."""
        sides, why = {}, []
        for s in ("left", "right"):
            try:
                sides[s] = float(fn(s))
            except Missing as exc:
                why.append(f"{s}: {exc}")
        if not sides:
            raise Missing("; ".join(why))
        return float(np.mean(list(sides.values()))), sides


@dataclass(frozen=True)
class MeasurementSet:
    """All measurements of one scan."""

    source: str
    measurements: dict[str, Measurement]
    stature_mm: float
    groups: dict = field(default_factory=dict)
    shape: dict = field(default_factory=dict)

    def value(self, mid: str) -> float | None:
        """A measurement's value (None if missing or unknown)."""
        m = self.measurements.get(mid)
        return None if m is None else m.value

    def to_dict(self) -> dict:
        """The documented JSON form (schema ``scanblock.measurements/0.1``)."""
        return {
            "schema": MEASUREMENT_SCHEMA,
            "source": self.source,
            "units": "mm",
            "stature_mm": self.stature_mm,
            "groups": dict(self.groups),
            "shape": dict(self.shape),
            "measurements": {k: m.to_dict() for k, m in self.measurements.items()},
            "definitions": {k: {"definition": CATALOGUE[k].definition, "seamly2d": CATALOGUE[k].seamly2d,
                                "freesewing": CATALOGUE[k].freesewing} for k in self.measurements},
        }

    def to_csv(self) -> str:
        """One row per measurement: id, value, unit, kind, ISO tolerance, left, right, found."""
        rows = ["id,value,unit,kind,tolerance_mm,left,right,found"]
        for k, m in self.measurements.items():
            d = CATALOGUE[k]
            v = "" if m.value is None else f"{m.value:.2f}"
            tol = "" if d.tolerance_mm is None else f"{d.tolerance_mm:g}"
            lr = [f"{m.sides[s]:.2f}" if s in m.sides else "" for s in ("left", "right")]
            rows.append(f"{k},{v},{d.unit},{d.kind},{tol},{lr[0]},{lr[1]},{int(m.found)}")
        return "\n".join(rows) + "\n"

    def flat(self) -> dict[str, float | None]:
        """``{id: value}`` for every measurement (for tables of many scans)."""
        return {k: m.value for k, m in self.measurements.items()}


def measure(result: LandmarkResult, params: MeasureParams | None = None,
            only: tuple[str, ...] | None = None) -> MeasurementSet:
    """Take every catalogue measurement of a scan from its landmarks.

    Args:
        result: :func:`landmarks.find_landmarks` output (it carries the sections).
        params: measurement parameters (default: those of the landmark run).
        only: measurement IDs to take (default: all).

    Returns:
        Every requested measurement, taken or missing with the reason.
    """
    if result.body is None:
        raise ValueError("the landmark result carries no sections (body)")
    ctx = Context(result, params or result.params.measure)
    out: dict[str, Measurement] = {}
    for mid in (only or tuple(CATALOGUE)):
        fn = FUNCTIONS[mid]
        ctx.notes.clear()
        try:
            t = fn(ctx)
            if not isinstance(t, Taken):
                raise TypeError(f"measurement function {mid} returned {type(t).__name__}, not Taken")
            notes = tuple(dict.fromkeys(ctx.notes))
            out[mid] = Measurement(mid, float(t.value), t.method, tuple(t.landmarks), dict(t.sides),
                                   tuple(t.warnings) + notes)
        except Missing as exc:
            out[mid] = Measurement(mid, None, missing_reason=str(exc))
        except (ValueError, np.linalg.LinAlgError) as exc:  # a degenerate section
            out[mid] = Measurement(mid, None, missing_reason=f"could not be taken ({exc})")
    f = result.factors
    return MeasurementSet(result.scan.source, out, result.scan.stature, dict(f.groups), f.to_dict())


__all__ = ["Context", "MeasurementSet", "measure"]
