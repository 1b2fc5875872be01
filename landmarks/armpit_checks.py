"""Checks that an armpit found on the sections is doubtful, for the
warnings of :func:`landmarks.armscye.find_armscye`: a scanner hole at the
temporary axilla, and an arm lying against the chest above it."""

from __future__ import annotations

import numpy as np

from .body import Body
from .params import ArmscyeParams


def hole_above(body: Body, ax: np.ndarray, p: ArmscyeParams) -> bool:
    """Whether a torso loop of the stack sections within ``axilla_hole_check_mm``
    of the temporary axilla's height crossed a hole in the scan next to it (a
    bridging span, longer than ``axilla_hole_bridge_spacings`` median point
    spacings, with its middle within ``axilla_hole_reach_mm`` of it): where a
    hole takes the armpit, the arm is merged with the torso across it, or its
    own loop ends early, and the highest section holding it apart is no longer
    just below the armpit."""
    zs = body.heights
    for i in np.flatnonzero(np.abs(zs - ax[2]) <= p.axilla_hole_check_mm):
        t = body.stack[i].torso
        if t is None or not t.bridged:
            continue
        pts = t.points
        seg = np.linalg.norm(np.roll(pts, -1, axis=0) - pts, axis=1)
        mid = 0.5 * (np.roll(pts, -1, axis=0) + pts)
        long = seg > p.axilla_hole_bridge_spacings * np.median(seg)
        if np.any(np.linalg.norm(mid[long] - np.asarray(ax[:2]), axis=1) <= p.axilla_hole_reach_mm):
            return True
    return False


def contact_notch(body: Body, ax: np.ndarray, side: str, p: ArmscyeParams) -> float | None:
    """Mean depth (mm) of the front and back notches between arm and torso in
    the stack section ``contact_check_above_mm`` above the temporary axilla:
    the deepest points, inside the section's convex hull, within
    ``contact_band_mm`` laterally of the temporary axilla in front of and
    behind the section's middle depth (None without a section there).  Deep
    notches that high mean the arm lies against the chest above the
    temporary axilla, not that the armpit is there."""
    from scipy.spatial import ConvexHull, QhullError

    t = body.stack[body.index(ax[2] + p.contact_check_above_mm)].torso
    if t is None or len(t.points) < 4:
        return None
    q = t.points  # horizontal plane: local (u, v) = world (x, y)
    try:
        eq = ConvexHull(q).equations
    except QhullError:
        return None
    inside = np.min(-(q @ eq[:, :2].T + eq[:, 2]), axis=1)
    sgn = 1.0 if side == "left" else -1.0
    near = np.abs(sgn * (q[:, 0] - ax[0])) < p.contact_band_mm
    mid = np.median(q[:, 1])
    depths = [float(inside[near & half].max()) if (near & half).any() else 0.0
              for half in (q[:, 1] < mid, q[:, 1] >= mid)]
    return float(np.mean(depths))
