"""Waist points (Table 1, points 10-12; waist steps under Results).

Sections every 2 mm from the axilla level to the crotch.  The back centre
profile (where each section crosses the mid-sagittal plane at the back) is
fitted as a smooth curve; its most recessed point (most anterior, least y) is
the back waist point.  The front waist point is where the section at that
height crosses the mid-sagittal plane at the front; the side waist points are
on that section at half the depth between front and back waist points.

Choices made here: "the point recessed the most toward the inside of the
body on the back plane" is the point of the smoothed back centre profile
deepest below the back plane, the plane resting on the buttocks and the
shoulder blades (the back-facing edge of the profile's convex hull); where the
lumbar hollow is flat this is far better conditioned than the least-y point
(``recess = "minimum"`` gives that instead).  The point lies
``range_margin_mm`` above the crotch and below the axilla; the profile reaches
``profile_above_axilla_mm`` above the axilla, to the shoulder blades.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from surfacing import OpenCurve, SectionCurve

from .body import Body, flat_range, hull_edges, midline_points, side_points
from .params import ConfidenceParams, WaistParams
from .results import Landmark


@dataclass(frozen=True, eq=False)
class WaistResult:
    """Waist landmarks, the waistline and the back centre profile."""

    landmarks: dict[str, Landmark]
    waistline: SectionCurve | None = None
    back_profile: OpenCurve | None = None


def _missing(reason: str) -> WaistResult:
    ids = ("back_waist", "front_waist", "side_waist_left", "side_waist_right")
    return WaistResult({k: Landmark.missing(k, reason) for k in ids})


def waist_at(body: Body, z: float, p: WaistParams) -> tuple[dict[str, Landmark], SectionCurve | None]:
    """Front and side waist points and the waistline at height ``z``."""
    c = body.torso(body.index(z))
    if c is None:
        return {}, None
    front, back = midline_points(c, p.midline_x_mm)
    out = {}
    if front is None or back is None:
        why = "the waist section at the back waist height does not cross the mid-sagittal plane"
        return {k: Landmark.missing(k, why) for k in ("front_waist", "side_waist_left", "side_waist_right")}, c
    out["front_waist"] = Landmark.at("front_waist", front, "waist section on the mid-sagittal plane, front")
    if p.side_points == "widest":
        for side, sgn in (("left", 1.0), ("right", -1.0)):
            lid = f"side_waist_{side}"
            # horizontal plane: local (u, v) = world (x, y)
            pt = c.points3d(np.atleast_1d(c.curve.extreme_param((sgn, 0.0))))[0]
            out[lid] = Landmark.at(lid, pt, "outermost point of the waist section")
        return out, c
    y_mid = 0.5 * (front[1] + back[1])
    for side, pt in zip(("left", "right"), side_points(c, y_mid, p.midline_x_mm)):
        lid = f"side_waist_{side}"
        if pt is not None:
            out[lid] = Landmark.at(lid, pt, "waist section at half the depth")
        else:
            out[lid] = Landmark.missing(lid, "the waist section does not reach mid depth")
    return out, c


def _deepest_below_back_plane(prof: OpenCurve, min_cos: float, tol: float,
                              window: tuple[float, float] = (-np.inf, np.inf),
                              ) -> tuple[np.ndarray, tuple[float, float]] | None:
    """The point of the back profile (y, z) deepest inside the back plane (the
    longest back-facing convex hull edge, resting on buttocks and shoulder
    blades) within the heights ``window``, and the heights where the depth is
    within ``tol`` of it."""
    q = prof(np.linspace(0.0, 1.0, 2000))
    # the back plane: the longest hull edge facing backwards (+y)
    edges = hull_edges(q, (1.0, 0.0), min_cos)
    if not edges:
        return None
    nrm, off, simplex = max(edges, key=lambda e: float(np.linalg.norm(q[e[2][0]] - q[e[2][1]])))
    z0, z1 = sorted(q[simplex, 1])
    inside = (q[:, 1] > z0) & (q[:, 1] < z1) & (q[:, 1] >= window[0]) & (q[:, 1] <= window[1])
    if not inside.any():
        return None
    d = np.where(inside, -(q @ nrm + off), -np.inf)
    k = int(np.argmax(d))
    return (q[k], flat_range(q[:, 1], d, k, tol)) if d[k] > 0 else None


def find_waist(body: Body, axilla_z: float, p: WaistParams,
               tol: float = ConfidenceParams.flat_tolerance_mm) -> WaistResult:
    """Find back, front and side waist points between the axilla and the crotch
    (``tol``: criterion tolerance of the back waist's height range, mm)."""
    stature = body.scan.stature
    lo = max(body.scan.crotch_height + p.range_margin_mm, p.profile_floor_fraction * stature)
    # the profile reaches above the armpit, to the shoulder blades the back plane rests on;
    # the point stays range_margin_mm below the axilla
    hi = axilla_z + p.profile_above_axilla_mm
    window = (p.height_fraction[0] * stature, min(p.height_fraction[1] * stature, axilla_z - p.range_margin_mm))
    zs, ys = [], []
    inside = [i for i, z in enumerate(body.heights) if lo <= z <= hi]
    for i, c in zip(inside, body.torsos(inside)):
        if c is None:
            continue
        _, back = midline_points(c, p.midline_x_mm)
        if back is not None:
            zs.append(body.heights[i])
            ys.append(back[1])
    zs, ys = np.array(zs), np.array(ys)
    if len(zs) >= p.min_sections:
        # a back point far off its neighbours' is a bridge across a scanner hole
        from scipy.ndimage import median_filter

        ok = np.abs(ys - median_filter(ys, p.profile_median_sections, mode="nearest")) <= p.profile_outlier_mm
        zs, ys = zs[ok], ys[ok]
    if len(zs) < p.min_sections:
        return _missing("too few waist sections cross the mid-sagittal plane")
    prof = OpenCurve.fit(np.column_stack([ys, zs]), body.fit_params)
    warn: tuple[str, ...] = ()
    hit = _deepest_below_back_plane(prof, p.back_plane_min_cos, tol, window) if p.recess == "back_plane" else None
    span = None
    if hit is not None:
        (y_b, z_b), span = hit
        method = "deepest point of the back centre profile below the back plane"
    else:
        _, minima = prof.extremes_along([1.0, 0.0])
        zm = prof(minima)[:, 1] if len(minima) else np.zeros(0)
        in_window = (zm >= window[0]) & (zm <= window[1])
        if in_window.any():
            minima = minima[in_window]
        if len(minima):
            pts = prof(minima)
            y_b, z_b = pts[int(np.argmin(pts[:, 0]))]
            method = "most recessed (least posterior) point of the back centre profile"
        else:
            u = np.linspace(0, 1, 400)
            pts = prof(u)
            y_b, z_b = pts[np.argmin(pts[:, 0])]
            method = "least posterior point of the back centre profile (no hollow)"
            warn = ("the back profile has no hollow between axilla and crotch",)
    lm, line = waist_at(body, float(z_b), p)
    lm["back_waist"] = Landmark.at("back_waist", (0.0 + p.midline_x_mm, y_b, z_b), method, warn, span)
    for k in ("front_waist", "side_waist_left", "side_waist_right"):
        lm.setdefault(k, Landmark.missing(k, "no waist section at the back waist height"))
    return WaistResult(lm, line, prof)
