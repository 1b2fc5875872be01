"""Shoulder, axilla, axilla folds and mid-axilla points (Table 1, points 4-9).

The study's armscye steps on one side of the body: the temporary axilla (the
highest stack section holding the arm as a loop of its own, the point halfway
across the arm-torso gap); the shoulder point from the highest points of
sagittal sections of the shoulder (``shoulder.py``); the armscye curve, the section by the plane
through the temporary axilla and the shoulder point holding the front-back
direction; the axilla, its lowest point under the arm; the front and back
axilla folds on transverse lines across it upward from the axilla; and the
mid-axilla points at half the height between shoulder point and fold.  The
choices made here and why: ``docs/method.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from surfacing import Plane, SectionCurve

from .armpit import contact_notch, crease_axilla, hole_above, notch_axilla, notch_profile
from .body import Body, points_at
from .params import ArmscyeParams
from .results import Landmark
from .shoulder import ShoulderPoint, offsets_shoulder, ridge_shoulder

_IDS = ("shoulder", "axilla", "front_axilla_fold", "back_axilla_fold", "front_mid_axilla", "back_mid_axilla")


@dataclass(frozen=True, eq=False)
class ArmscyeResult:
    """Landmarks of one side and its armscye curve."""

    landmarks: dict[str, Landmark]
    armscye: SectionCurve | None = None
    temporary_axilla: tuple[float, float, float] | None = None
    arm_gap_mm: float | None = None


def _missing(side: str, reason: str, gap: float | None = None) -> ArmscyeResult:
    return ArmscyeResult({f"{k}_{side}": Landmark.missing(f"{k}_{side}", reason) for k in _IDS}, arm_gap_mm=gap)


def temporary_axilla(body: Body, side: str, p: ArmscyeParams) -> np.ndarray | None:
    """Midpoint of the arm-torso gap in the highest section where the arm is separate."""
    lo, hi = (f * body.scan.stature for f in p.search_range)
    best = None
    for i, z in enumerate(body.heights):
        if not lo <= z <= hi:
            continue
        gap = _arm_torso_gap(body.stack[i], side, p)
        if gap is not None and (best is None or z > best[2]):
            best = np.array([gap[1][0], gap[1][1], z])
    return best


def _torso_side(torso, side: str) -> tuple[float, float, float]:
    """(sign, centre, edge) of a horizontal torso loop on one side: +1 left,
    -1 right, and the signed x of its centroid and of its outermost point
    (horizontal plane: local (u, v) = world (x, y))."""
    sgn = 1.0 if side == "left" else -1.0
    return sgn, sgn * float(torso.centroid[0]), float(np.max(sgn * torso.points[:, 0]))


def _arm_loop(sec, side: str, p: ArmscyeParams):
    """The arm's own loop in a stack section: the largest loop labelled as
    that arm whose centre lies beyond the torso loop's side (smaller than
    ``min_arm_area_mm2``: fingers, noise; a centre over the torso: a chin
    hanging over the throat, a breast, hair), or None."""
    torso = sec.torso
    if torso is None:
        return None
    sgn, _, edge = _torso_side(torso, side)
    arms = [lp for lp in sec.loops if lp.label == f"arm_{side}" and lp.area > p.min_arm_area_mm2
            and sgn * lp.centroid[0] > edge]
    return max(arms, key=lambda lp: lp.area) if arms else None


def _arm_torso_gap(sec, side: str, p: ArmscyeParams) -> tuple[float, np.ndarray] | None:
    """The gap (mm) between the arm's own loop and the torso loop of a stack
    section, and the point halfway across it (None: no arm loop of its own)."""
    from scipy.spatial import cKDTree

    torso, arm = sec.torso, _arm_loop(sec, side, p)
    if torso is None or arm is None:
        return None
    # closest pair of points between the arm and the torso loops
    d, j = cKDTree(torso.points).query(arm.points)
    k = int(np.argmin(d))
    # an arm meets the torso at its side: hair hanging down the back, or an
    # arm held behind it, comes closest to the back
    sgn, centre, edge = _torso_side(torso, side)
    if sgn * torso.points[j[k], 0] < centre + p.arm_gap_min_lateral_fraction * (edge - centre):
        return None
    return float(d[k]), 0.5 * (arm.points[k] + torso.points[j[k]])


def arm_gap(body: Body, ax: np.ndarray, side: str, p: ArmscyeParams) -> float | None:
    """Median gap (mm) between the arm and the torso in the stack sections
    ``arm_gap_span_mm`` below the temporary axilla: 0 where the arm is no loop
    of its own (it touches the torso); sections without a torso loop (a hole)
    are left out; None without sections there."""
    zs = body.heights
    sel = [i for i in np.flatnonzero((zs >= ax[2] - p.arm_gap_span_mm[1]) & (zs <= ax[2] - p.arm_gap_span_mm[0]))
           if body.stack[i].torso is not None]
    if not sel:
        return None
    gaps = [_arm_torso_gap(body.stack[i], side, p) for i in sel]
    return float(np.median([0.0 if g is None else g[0] for g in gaps]))


def coronal_axilla(body: Body, side: str, p: ArmscyeParams) -> np.ndarray | None:
    """Armpit from the coronal section when the arm never separates from the
    torso: the highest strongly concave, downward-facing point (a curvature
    minimum) of the outline on that side within the search range."""
    sgn = 1.0 if side == "left" else -1.0
    lo, hi = (f * body.scan.stature for f in p.search_range)
    zc = 0.5 * (lo + hi)
    i = body.index(zc)
    t = body.torso(i)
    yc = float(t.curve.centroid[1]) if t is not None else 0.0
    c = body.curve(Plane.vertical((0.0, yc, zc), 90.0), lo - p.coronal_margin_mm, hi + p.coronal_margin_mm)
    if c is None:
        return None
    us = c.curve.curvature_extrema("min")
    if not len(us):
        return None
    k = c.curve.curvature(us)
    pts = c.points3d(us)
    d = c.curve.derivative(us, 1)
    # outward normal of a counter-clockwise loop, as a world vector: the armpit faces down
    nrm = np.outer(d[:, 1], c.plane.xdir) - np.outer(d[:, 0], c.plane.ydir)
    down = nrm[:, 2] < -0.5 * np.linalg.norm(nrm, axis=1)
    ok = (down & (k < -1.0 / p.crease_radius_mm) & (sgn * pts[:, 0] > p.crease_min_x_mm)
          & (pts[:, 2] >= lo) & (pts[:, 2] <= hi))
    if not ok.any():
        return None
    q = pts[ok]
    return q[np.argmax(q[:, 2])]


def _slope_below(body: Body, z_ref: float, span_mm: tuple[float, float], value, min_sections: int) -> float | None:
    """d(value)/dz of a straight line through ``value(stack section)`` (None:
    the section has none) in the stack sections ``span_mm`` (from, to) below
    ``z_ref``; None with fewer than ``min_sections`` values."""
    zs, vs = [], []
    for i in np.flatnonzero((body.heights >= z_ref - span_mm[1]) & (body.heights <= z_ref - span_mm[0])):
        v = value(body.stack[i])
        if v is not None:
            zs.append(body.heights[i])
            vs.append(v)
    return float(np.polyfit(zs, vs, 1)[0]) if len(zs) >= min_sections else None


def arm_abduction(body: Body, ax: np.ndarray, side: str, p: ArmscyeParams) -> float | None:
    """Angle (deg) of the upper arm from the vertical, outward positive: the
    slope of the line through the centroids of the arm's own loops in the
    stack sections ``shoulder_abduction_span_mm`` below the temporary axilla
    (None where fewer than ``shoulder_abduction_min_sections`` hold the arm apart)."""
    sgn = 1.0 if side == "left" else -1.0

    def arm_x(sec) -> float | None:
        arm = _arm_loop(sec, side, p)
        return None if arm is None else arm.centroid[0]

    # dx/dz: an arm held out runs outward going down
    slope = _slope_below(body, ax[2], p.shoulder_abduction_span_mm, arm_x, p.shoulder_abduction_min_sections)
    return None if slope is None else float(np.degrees(np.arctan(-sgn * slope)))


def shoulder_shift(abduction: float | None, p: ArmscyeParams) -> float:
    """How far (mm) the shoulder sections move out from ``shoulder_offsets_mm``
    for an arm at ``abduction`` deg: ``shoulder_adduction_shift_mm_per_deg``
    per degree below ``shoulder_reference_abduction_deg`` (in, for an arm held
    further out), the angle clamped to ``shoulder_abduction_limits_deg``.
    Adducting the arm moves the armpit in under a shoulder that stays put.
    0 where the angle is unknown (the study's fixed offsets)."""
    if abduction is None:
        return 0.0
    a = min(max(abduction, p.shoulder_abduction_limits_deg[0]), p.shoulder_abduction_limits_deg[1])
    return p.shoulder_adduction_shift_mm_per_deg * (p.shoulder_reference_abduction_deg - a) + 0.0  # no -0.0


def _lowest_near(arm: SectionCurve, ax0: np.ndarray, sgn: float, medial_mm: float,
                 below_mm: float) -> np.ndarray | None:
    """The bottom of the armscye's U under the arm: the lowest local minimum of
    height on the curve that is not more than ``medial_mm`` medial of the
    temporary axilla (below the armpit the tilted plane runs into the side of
    the torso) nor more than ``below_mm`` below it (where noise or a hole lets
    the plane run on down the torso side)."""
    down = np.array([-arm.plane.xdir[2], -arm.plane.ydir[2]])  # local direction of -z
    lows, _ = arm.curve.extremes_along(down)
    if not len(lows):
        return None
    q = arm.points3d(lows)
    ok = (sgn * (q[:, 0] - ax0[0]) >= -medial_mm) & (q[:, 2] >= ax0[2] - below_mm)
    if not ok.any():
        return None
    q = q[ok]
    return q[int(np.argmin(q[:, 2]))]


def back_line_slope(body: Body, z_axilla: float, p: ArmscyeParams) -> float | None:
    """dy/dz of the centre back below the armpit: a straight line through the
    back-most points, within ``fold_back_line_half_width_mm`` of the canonical
    mid-sagittal plane x = 0 (the torso's centre, not moved by an arm merged on
    one side), of the stack sections ``fold_back_line_span_mm`` below the
    axilla (negative where the back leans forward going up; None with fewer
    than ``fold_back_line_min_sections`` such sections)."""

    def back_y(sec) -> float | None:
        loop = sec.torso
        if loop is None:
            return None
        q = loop.points  # horizontal plane: local (u, v) = world (x, y)
        near = np.abs(q[:, 0]) <= p.fold_back_line_half_width_mm
        return q[near, 1].max() if near.any() else None

    return _slope_below(body, z_axilla, p.fold_back_line_span_mm, back_y, p.fold_back_line_min_sections)


def _folds(arm: SectionCurve, z_axilla: float, z_shoulder: float,
           p: ArmscyeParams, back_slope: float = 0.0) -> tuple[np.ndarray, np.ndarray] | None:
    """Front and back fold points on the transverse lines upward from the axilla.
    The growth from one line to the next is taken at their mid height and
    interpolated linearly to the height where it falls to the limit, so the
    folds are not tied to the 2 mm line spacing.  ``back_slope`` (dy/dz, the
    body's lean) is the line the back end's growth is measured from ("ends"
    mode)."""
    zs, ends = [], []
    z = z_axilla + p.fold_min_rise_mm
    while z < z_shoulder:
        us = points_at(arm, 2, z)
        if len(us) >= 2:
            pts = arm.points3d(us)
            zs.append(z)
            ends.append((pts[np.argmin(pts[:, 1]), 1], pts[np.argmax(pts[:, 1]), 1]))
        z += p.fold_step_mm
    if len(zs) < 2:
        return None
    zs = np.array(zs)
    f, b = np.array(ends).T
    n = p.fold_confirm_steps

    def settled_at(growth: np.ndarray, limit: float) -> float | None:
        # the growth must first have exceeded the limit to fall below it: lines
        # that barely move at the bottom (an armpit bridged by the scan or its
        # meshing, a channel instead of a gap) do not settle the search; an
        # armscye that never widens by the limit settles on its first line
        small = growth < limit
        mid = 0.5 * (zs[:-1] + zs[1:])
        start = int(np.argmax(~small)) if (~small).any() else 0
        for i in range(start, len(small) - n + 1):
            if small[i:i + n].all():
                if i == 0:
                    return float(mid[0])
                t = (growth[i - 1] - limit) / (growth[i - 1] - growth[i])
                return float(mid[i - 1] + t * (mid[i] - mid[i - 1]))
        return None

    def end_at(zf: float, pick) -> np.ndarray | None:
        us = points_at(arm, 2, zf)
        if len(us) < 2:
            return None
        pts = arm.points3d(us)
        return pts[pick(pts[:, 1])]

    if p.fold_mode == "width":
        zf = settled_at(np.diff(b - f), p.fold_threshold_mm)
        zb = zf
    else:
        zf = settled_at(-np.diff(f), 0.5 * p.fold_threshold_mm)   # the front end moves to -y
        zb = settled_at(np.diff(b) - back_slope * np.diff(zs), 0.5 * p.fold_threshold_mm)  # the back end moves to +y
    if zf is None or zb is None:
        return None
    front, back = end_at(zf, np.argmin), end_at(zb, np.argmax)
    return None if front is None or back is None else (front, back)


def _shoulder(body: Body, ax0: np.ndarray, side: str, p: ArmscyeParams, z_limit: float) -> ShoulderPoint | None:
    """The shoulder point by ``shoulder_mode``: the ridge line's bend, or the
    study's sections at fixed offsets moved by the arm's angle."""
    sgn = 1.0 if side == "left" else -1.0
    if p.shoulder_mode == "ridge":
        return ridge_shoulder(body, ax0, sgn, p, z_limit)
    angle = arm_abduction(body, ax0, side, p)
    shift = shoulder_shift(angle, p)
    sh = offsets_shoulder(body, ax0, sgn, p, shift)
    if sh is None:
        return None
    if angle is None:
        return ShoulderPoint(sh, "mean of the highest points of three shoulder sections", (
            "arm angle not measured (the arm is not apart below the armpit): the study's fixed shoulder section offsets",))
    return ShoulderPoint(sh, "mean of the highest points of three shoulder sections (arm at "
                         f"{angle:.0f} deg from vertical: sections moved {shift:+.1f} mm outward)")


def notch_sweep(body: Body, p: ArmscyeParams, values) -> dict[float, dict[str, float]]:
    """Heights of both axillae at the armpit crease for each
    ``axilla_notch_fraction`` in ``values``: the data
    :func:`landmarks.calibrate.calibrate` chooses the fraction from.

    Returns:
        fraction -> {landmark ID: canonical height, mm} (points not found left out).
    """
    out: dict[float, dict[str, float]] = {float(v): {} for v in values}
    for side in ("left", "right"):
        ax0 = temporary_axilla(body, side, p)
        if ax0 is None:
            continue
        rows = notch_profile(body, ax0, side, p)
        for v in values:
            pt = notch_axilla(rows, ax0, p, float(v))
            if pt is not None:
                out[float(v)][f"axilla_{side}"] = float(pt[2])
    return out


def find_armscye(body: Body, side: str, p: ArmscyeParams, z_limit: float | None = None) -> ArmscyeResult:
    """Find the shoulder, axilla, fold and mid-axilla points of one side.

    Args:
        body: the scan's sections.
        side: "left" or "right".
        p: the method's parameters.
        z_limit: the neck's base height (mm): the shoulder lies below it (None: the stature).
    """
    sgn = 1.0 if side == "left" else -1.0
    ax0 = temporary_axilla(body, side, p)
    note: tuple[str, ...] = ()
    if ax0 is None:
        ax0 = coronal_axilla(body, side, p)
        note = ("the arm never separates from the torso: armpit from the coronal outline",)
    if ax0 is None:
        return _missing(side, "the arm never separates from the torso and the coronal outline has no armpit crease")
    if not note and hole_above(body, ax0, p):
        note = ("the armpit lies in a scanner hole (torso sections at the temporary axilla's height bridge one "
                "on this side): the temporary axilla, and the axilla and shoulder found from it, may be off",)
    depth = None if note else contact_notch(body, ax0, side, p)
    contact = (() if depth is None or depth <= p.contact_notch_mm else (
        f"the arm lies against the chest above the temporary axilla (the arm-torso notches are still "
        f"{depth:.0f} mm deep {p.contact_check_above_mm:.0f} mm above it): the axilla found is the bottom of "
        "the contact and may lie well below the armpit, the folds with it",))
    gap = arm_gap(body, ax0, side, p)
    found = _shoulder(body, ax0, side, p, body.scan.stature if z_limit is None else z_limit)
    if found is None:
        return _missing(side, "no shoulder sections found", gap)
    sh, how, sh_note = found.position, found.method, note + found.notes
    d = sh - ax0
    n = np.cross(d, (0.0, 1.0, 0.0))
    n = n / np.linalg.norm(n) * (1.0 if n[0] * sgn > 0 else -1.0)
    plane = Plane.make(0.5 * (ax0 + sh), n, (0.0, 1.0, 0.0))
    arm = body.curve(plane, ax0[2] - p.armscye_below_mm, sh[2] + p.armscye_above_mm)
    out = {f"shoulder_{side}": Landmark.at(f"shoulder_{side}", sh, how, sh_note)}
    if arm is None:
        for k in _IDS[1:]:
            out[f"{k}_{side}"] = Landmark.missing(f"{k}_{side}", "no armscye curve")
        return ArmscyeResult(out, None, tuple(ax0), gap)
    axilla = _lowest_near(arm, ax0, sgn, p.axilla_medial_mm, p.axilla_below_temporary_mm)
    if axilla is None or axilla[2] < ax0[2] - p.armscye_below_mm + 2.0:
        # the plane ran down the arm: the curve is cut at the region's floor
        axilla = np.asarray(ax0, dtype=float)
        out[f"axilla_{side}"] = Landmark.at(f"axilla_{side}", axilla, "temporary axilla (armscye curve open below)",
                                            note + ("the armscye section is not a closed ring below the armpit",))
    elif p.axilla_notch_fraction > 0.0:
        out[f"axilla_{side}"] = crease_axilla(body, ax0, axilla, side, p, note)
    else:
        out[f"axilla_{side}"] = Landmark.at(f"axilla_{side}", axilla, "lowest point of the armscye curve",
                                            note + contact)
    by_lean = p.fold_back_reference == "back_line" and p.fold_mode == "ends"  # "width" has no back end of its own
    slope = back_line_slope(body, float(axilla[2]), p) if by_lean else None
    lean = 0.0 if slope is None else slope - p.fold_back_line_upright_slope
    fold = _folds(arm, float(axilla[2]), float(sh[2]), p, lean)
    if fold is None:
        for k in _IDS[2:]:
            out[f"{k}_{side}"] = Landmark.missing(f"{k}_{side}", "the armscye width never settles")
        return ArmscyeResult(out, arm, tuple(ax0), gap)
    lean_note = (("no centre back below the armpit to measure the lean from: back fold measured in world y",)
                 if by_lean and slope is None else ())
    for name, pt in (("front_axilla_fold", fold[0]), ("back_axilla_fold", fold[1])):
        how = ("end of the first transverse line widening < " if p.fold_mode == "width"
               else "first transverse line whose end moves < half of ")
        out[f"{name}_{side}"] = Landmark.at(f"{name}_{side}", pt, f"{how}{p.fold_threshold_mm} mm",
                                            contact + (lean_note if name == "back_axilla_fold" else ()))
    for name, fpt, pick in (("front_mid_axilla", fold[0], np.argmin), ("back_mid_axilla", fold[1], np.argmax)):
        zm = 0.5 * (sh[2] + fpt[2])
        us = points_at(arm, 2, zm)
        lid = f"{name}_{side}"
        if len(us) >= 2:
            pts = arm.points3d(us)
            out[lid] = Landmark.at(lid, pts[pick(pts[:, 1])], "armscye curve at half the shoulder-fold height")
        else:
            out[lid] = Landmark.missing(lid, "the armscye curve does not reach that height")
    return ArmscyeResult(out, arm, tuple(ax0), gap)
