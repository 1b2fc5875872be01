"""Bust points (Table 1, point 13; bust steps under Results).

The study takes contour lines of the bust and sets the highest point of the
contour as the bust point: the point most prominent along the normal of the
contour planes.  Planes parallel to the coronal plane drew the point toward
the centre of the body, so the planes are turned outward by 35 deg.  Here the
prominence along d = (+-sin 35 deg, -cos 35 deg, 0) is maximised on every
horizontal torso curve of the search band (an analytic extreme point of the
spline), and over the heights by a parabola through the best section and its
neighbours.
"""

from __future__ import annotations

import numpy as np

from .body import Body, extreme, flat_range
from .params import BustParams, ConfidenceParams
from .results import Landmark


def _prominent(c, d: np.ndarray, sgn: float, x_limit: float | None) -> np.ndarray | None:
    """The point of a torso curve furthest along ``d`` on this side and medial
    of ``x_limit`` (a torso loop joined to the arm must not give the arm)."""
    if x_limit is None:
        q = extreme(c, d)
        return q if sgn * q[0] > 0 else None
    u = np.arange(2048) / 2048
    pts = c.points3d(u)
    ok = (sgn * pts[:, 0] > 0) & (sgn * pts[:, 0] < sgn * x_limit)
    if not ok.any():
        return None
    k = int(np.argmax(np.where(ok, pts @ d, -np.inf)))
    local = np.array([d @ np.asarray(c.plane.xdir), d @ c.plane.ydir])
    cand = c.curve.extremes_along(local, (u[k] - 0.01, u[k] + 0.01))[0]
    if len(cand):
        q = c.points3d(cand)
        j = int(np.argmax(q @ d))
        if sgn * q[j, 0] < sgn * x_limit:
            return q[j]
    return pts[k]


def _bust_row(vals: np.ndarray) -> int:
    """Index of the bust section among ``vals`` (prominence per section, from
    low to high): the most prominent, unless that is the lowest section and an
    interior local maximum exists (the belly below the breast), then the most
    prominent interior local maximum."""
    k = int(np.argmax(vals))
    if k != 0 or len(vals) < 3:
        return k
    inner = [i for i in range(1, len(vals) - 1) if vals[i] >= vals[i - 1] and vals[i] >= vals[i + 1]]
    return max(inner, key=lambda i: vals[i]) if inner else k


def find_bust(body: Body, axilla_z: float, side: str, p: BustParams,
              axilla_x: float | None = None, tol: float = ConfidenceParams.flat_tolerance_mm) -> Landmark:
    """The bust point of one side (medial of the temporary axilla ``axilla_x``
    when it is known; ``tol``: criterion tolerance of its height range, mm)."""
    sgn = 1.0 if side == "left" else -1.0
    a = np.radians(p.contour_angle_deg)
    d = np.array([sgn * np.sin(a), -np.cos(a), 0.0])
    stature = body.scan.stature
    lo = max(axilla_z - p.range_below_axilla_mm[1], p.height_fraction[0] * stature)
    hi = min(axilla_z - p.range_below_axilla_mm[0], p.height_fraction[1] * stature)
    rows = []
    inside = [i for i, z in enumerate(body.heights) if lo <= z <= hi]
    for i, c in zip(inside, body.torsos(inside)):
        q = None if c is None else _prominent(c, d, sgn, axilla_x)
        if q is not None:
            rows.append((body.heights[i], float(q @ d), q))
    lid = f"bust_{side}"
    if len(rows) < 3:
        return Landmark.missing(lid, "no bust sections below the axilla")
    vals = np.array([r[1] for r in rows])
    k = _bust_row(vals)
    span = flat_range(np.array([r[0] for r in rows]), vals, k, tol)
    if k in (0, len(rows) - 1):
        return Landmark.at(lid, rows[k][2], f"most prominent point along the {p.contour_angle_deg:g} deg contour normal",
                           ("the bust maximum is at the edge of the search band",), span)
    v0, v1, v2 = vals[k - 1:k + 2]
    den = v0 - 2 * v1 + v2
    t = 0.5 * (v0 - v2) / den if den < 0 else 0.0
    q0, q1, q2 = rows[k - 1][2], rows[k][2], rows[k + 1][2]
    # quadratic interpolation of the point itself through the three sections
    pt = q1 + 0.5 * t * (q2 - q0) + 0.5 * t * t * (q2 - 2 * q1 + q0)
    return Landmark.at(lid, pt, f"most prominent point along the {p.contour_angle_deg:g} deg contour normal",
                       height_range=span)
