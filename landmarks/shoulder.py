"""The shoulder point (Table 1, point 4) from sagittal sections of the shoulder.

The study averages the highest points of three closed curves of the shoulder
area, which lie at fixed distances lateral of the temporary axilla
(:func:`offsets_shoulder`, ``shoulder_mode = "offsets"``).  That places them
well only when the temporary axilla lies under the armpit: in an A-pose the
arm parts from the torso far below it and the sections slide out onto the
arm.  The default (``"ridge"``) cuts sagittal sections across the whole
shoulder instead; their highest points form the shoulder's ridge line, and the
shoulder point is the highest point of the section where that line bends most
sharply down into the arm (:func:`ridge_shoulder`).  Why: ``docs/method.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from surfacing import Plane

from .body import Body, extreme, points_at
from .params import ArmscyeParams

#: Samples of the ridge line's spline per ridge point where its bend is sought.
_BEND_SAMPLES_PER_POINT = 8


@dataclass(frozen=True)
class ShoulderPoint:
    """A shoulder point and how it was found."""

    position: np.ndarray
    method: str
    notes: tuple[str, ...] = ()


def _sagittal_top(body: Body, ax: np.ndarray, x: float, p: ArmscyeParams):
    """The sagittal section at ``x`` of the shoulder region: the plane and the
    loop near the temporary axilla front-to-back with the highest top (None)."""
    plane = Plane.vertical((x, ax[1], ax[2] + p.shoulder_plane_rise_mm), 0.0)
    sec = body.section(plane, ax[2] - p.shoulder_region_below_mm, body.scan.stature)
    cands = [lp for lp in sec.loops if abs(lp.centroid[0] - ax[1]) < p.shoulder_reach_mm]
    if not cands:
        return plane, None
    return plane, max(cands, key=lambda lp: lp.points[:, 1].max())


def offsets_shoulder(body: Body, ax: np.ndarray, sgn: float, p: ArmscyeParams,
                     shift: float = 0.0) -> np.ndarray | None:
    """The study's shoulder point: the mean of the highest points of the
    sagittal sections ``shoulder_offsets_mm`` (plus ``shift``) lateral of the
    temporary axilla ``ax``, put back on the middle section's top."""
    tops, curves = [], []
    for off in p.shoulder_offsets_mm:
        plane, lp = _sagittal_top(body, ax, ax[0] + sgn * (off + shift), p)
        if lp is None:
            continue
        c = body.fit_loop(plane, lp.points, "shoulder")
        tops.append(extreme(c, (0.0, 0.0, 1.0)))
        curves.append(c)
    if not tops:
        return None
    avg = np.mean(tops, axis=0)
    mid = curves[len(curves) // 2]
    us = points_at(mid, 1, float(avg[1]))
    if len(us):
        pts = mid.points3d(us)
        return pts[np.argmax(pts[:, 2])]
    return avg


def ridge_line(body: Body, ax: np.ndarray, sgn: float, p: ArmscyeParams,
               z_limit: float) -> np.ndarray:
    """The shoulder's ridge line: the highest points below ``z_limit`` (the
    neck's base, so the head is left out) of sagittal sections every
    ``shoulder_ridge_step_mm`` across ``shoulder_ridge_range_mm`` lateral of
    the temporary axilla.

    Returns:
        (n, 3) float: the points, in order outward.
    """
    lo, hi = p.shoulder_ridge_range_mm
    out = []
    for off in np.arange(lo, hi + 1e-9, p.shoulder_ridge_step_mm):
        plane, lp = _sagittal_top(body, ax, ax[0] + sgn * off, p)
        if lp is None:
            continue
        top = plane.to_world(lp.points[np.argmax(lp.points[:, 1])][None, :])[0]
        if top[2] < z_limit:
            out.append(top)
    return np.array(out).reshape(-1, 3)


def ridge_shoulder(body: Body, ax: np.ndarray, sgn: float, p: ArmscyeParams,
                   z_limit: float) -> ShoulderPoint | None:
    """The shoulder point where the ridge line bends most into the arm: the
    line's height as a smoothing spline of the lateral distance (weight
    ``shoulder_ridge_smoothing``), the point of its most negative curvature,
    then the highest point of the fitted sagittal section there (None with
    fewer than ``shoulder_ridge_min_points`` ridge points)."""
    from scipy.interpolate import make_smoothing_spline

    line = ridge_line(body, ax, sgn, p, z_limit)
    if len(line) < p.shoulder_ridge_min_points:
        return None
    s = sgn * line[:, 0]
    spline = make_smoothing_spline(s, line[:, 2], lam=p.shoulder_ridge_smoothing)
    ss = np.linspace(s[0], s[-1], _BEND_SAMPLES_PER_POINT * len(s))
    d1, d2 = spline(ss, 1), spline(ss, 2)
    i = int(np.argmin(d2 / (1.0 + d1 * d1) ** 1.5))
    notes: tuple[str, ...] = ()
    if i in (0, len(ss) - 1):
        notes = ("the shoulder's ridge line bends most at the end of the range searched: "
                 "the shoulder point may lie outside it",)
    plane, lp = _sagittal_top(body, ax, sgn * ss[i], p)
    pos = extreme(body.fit_loop(plane, lp.points, "shoulder"), (0.0, 0.0, 1.0)) if lp is not None else None
    if pos is None or pos[2] >= z_limit:
        pos = np.array([sgn * ss[i], float(np.interp(ss[i], s, line[:, 1])), float(spline(ss[i]))])
    return ShoulderPoint(np.asarray(pos, dtype=float),
                         "highest point of the sagittal section where the shoulder's ridge line bends most", notes)
