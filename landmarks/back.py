"""Scapular and back protrusion points (Table 1, points 14-15).

Both lie on the back surface along the line through M1, the midpoint of side
neck and shoulder points, and M2, the midpoint of back waist and side waist
points.  The back surface along that line is the section by the plane through
M1 and M2 that contains the front-back (y) direction.  The scapular point is
on it at the height of the back mid-axilla point; the back protrusion point is
its most posterior (most protruding) point between M2 and M1.
"""

from __future__ import annotations

import numpy as np

from surfacing import Plane, SectionCurve

from .body import Body, flat_range, points_at, run_order
from .params import BackParams, ConfidenceParams
from .results import Landmark


def back_line(body: Body, m1: np.ndarray, m2: np.ndarray, p: BackParams) -> SectionCurve | None:
    """The section through M1 and M2 containing the y direction."""
    n = np.cross(m1 - m2, (0.0, 1.0, 0.0))
    if np.linalg.norm(n) < 1e-9:
        return None
    plane = Plane.make(0.5 * (m1 + m2), n, (0.0, 1.0, 0.0))
    return body.curve(plane, m2[2] - p.region_margin_mm, m1[2] + p.region_margin_mm)


def find_back(body: Body, side: str, lm: dict[str, Landmark], p: BackParams,
              tol: float = ConfidenceParams.flat_tolerance_mm) -> dict[str, Landmark]:
    """Scapular and back protrusion points of one side (``tol``: criterion
    tolerance of the back protrusion's height range, mm)."""
    need = [f"side_neck_{side}", f"shoulder_{side}", "back_waist", f"side_waist_{side}", f"back_mid_axilla_{side}"]
    ids = (f"scapular_{side}", f"back_protrusion_{side}")
    lacking = [k for k in need if k not in lm or not lm[k].found]
    if lacking:
        return {k: Landmark.missing(k, f"needs {', '.join(lacking)}") for k in ids}
    pos = {k: np.asarray(lm[k].uncorrected) for k in need}
    m1 = 0.5 * (pos[f"side_neck_{side}"] + pos[f"shoulder_{side}"])
    m2 = 0.5 * (pos["back_waist"] + pos[f"side_waist_{side}"])
    c = back_line(body, m1, m2, p)
    if c is None:
        return {k: Landmark.missing(k, "no back section through the line") for k in ids}
    out = {}
    us = points_at(c, 2, float(pos[f"back_mid_axilla_{side}"][2]))
    if len(us):
        pts = c.points3d(us)
        out[ids[0]] = Landmark.at(ids[0], pts[np.argmax(pts[:, 1])], "back line at the back mid-axilla height")
    else:
        out[ids[0]] = Landmark.missing(ids[0], "the back line does not reach the mid-axilla height")
    maxima, _ = c.curve.extremes_along([1.0, 0.0])  # local u is world y
    pts = c.points3d(maxima) if len(maxima) else np.zeros((0, 3))
    ok = (pts[:, 2] >= m2[2]) & (pts[:, 2] <= m1[2]) if len(pts) else np.zeros(0, bool)
    if ok.any():
        best = pts[ok][np.argmax(pts[ok, 1])]
        dense = c.points3d(np.arange(4096) / 4096)
        band = dense[run_order((dense[:, 2] >= m2[2]) & (dense[:, 2] <= m1[2]) & (dense[:, 1] > c.plane.origin[1]))]
        span = None
        if len(band):
            k = int(np.argmin(np.linalg.norm(band - best, axis=1)))
            span = flat_range(band[:, 2], band[:, 1], k, tol)
        out[ids[1]] = Landmark.at(ids[1], best, "most posterior point of the back line", height_range=span)
    else:
        u = np.linspace(0, 1, 2000, endpoint=False)
        pts = c.points3d(u)
        inside = (pts[:, 2] >= m2[2]) & (pts[:, 2] <= m1[2])
        if inside.any():
            best = pts[inside][np.argmax(pts[inside, 1])]
            out[ids[1]] = Landmark.at(ids[1], best, "most posterior point of the back line",
                                      ("no local maximum; the end of the band",))
        else:
            out[ids[1]] = Landmark.missing(ids[1], "the back line is empty between M2 and M1")
    return out
