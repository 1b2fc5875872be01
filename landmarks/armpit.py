"""The armpit beyond the armscye curve, for :func:`landmarks.armscye.find_armscye`:
checks that an armpit found on the sections is doubtful (a scanner hole at
the temporary axilla, an arm lying against the chest above it), and the
armpit's crease above an arm lying against the chest."""

from __future__ import annotations

import numpy as np

from .body import Body
from .params import ArmscyeParams
from .results import Landmark

#: How an axilla found at the armpit's crease is described (its method's
#: start): a point inside the body, between the folds, never put onto the surface.
CREASE_METHOD = "armpit crease"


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


def _notches(t, ax: np.ndarray, side: str, band_mm: float) -> tuple[float, np.ndarray] | None:
    """Mean depth (mm) of the front and back notches between arm and torso in
    a horizontal torso loop, and the point halfway between their deepest
    points: the points, inside the loop's convex hull, deepest within
    ``band_mm`` laterally of ``ax`` in front of and behind the loop's middle
    depth (a half without one counts 0 deep, at ``ax``).  None for a loop
    too small for a hull."""
    from scipy.spatial import ConvexHull, QhullError

    if t is None or len(t.points) < 4:
        return None
    q = t.points  # horizontal plane: local (u, v) = world (x, y)
    try:
        eq = ConvexHull(q).equations
    except QhullError:
        return None
    inside = np.min(-(q @ eq[:, :2].T + eq[:, 2]), axis=1)
    sgn = 1.0 if side == "left" else -1.0
    near = np.abs(sgn * (q[:, 0] - ax[0])) < band_mm
    mid = np.median(q[:, 1])
    depths, apex = [], []
    for half in (q[:, 1] < mid, q[:, 1] >= mid):
        idx = np.flatnonzero(near & half)
        k = idx[np.argmax(inside[idx])] if len(idx) else None
        depths.append(0.0 if k is None else float(inside[k]))
        apex.append(np.asarray(ax[:2], dtype=float) if k is None else q[k])
    return float(np.mean(depths)), 0.5 * (apex[0] + apex[1])


def contact_notch(body: Body, ax: np.ndarray, side: str, p: ArmscyeParams) -> float | None:
    """Mean depth (mm) of the front and back notches between arm and torso in
    the stack section ``contact_check_above_mm`` above the temporary axilla,
    within ``contact_band_mm`` laterally of it (None without a section
    there).  Deep notches that high mean the arm lies against the chest above
    the temporary axilla, not that the armpit is there."""
    n = _notches(body.stack[body.index(ax[2] + p.contact_check_above_mm)].torso, ax, side, p.contact_band_mm)
    return None if n is None else n[0]


def notch_profile(body: Body, ax: np.ndarray, side: str, p: ArmscyeParams) -> list[tuple[float, float, np.ndarray]]:
    """(height, mean notch depth, point halfway between the notches) of each
    stack section above the temporary axilla ``ax`` within
    ``notch_search_mm``, the notches within ``contact_band_mm`` of it
    laterally; sections without a torso loop (a hole) left out."""
    zs = body.heights
    rows = []
    for i in np.flatnonzero((zs > ax[2]) & (zs <= ax[2] + p.notch_search_mm)):
        n = _notches(body.stack[i].torso, ax, side, p.contact_band_mm)
        if n is not None:
            rows.append((float(zs[i]), n[0], n[1]))
    return rows


def notch_axilla(rows: list[tuple[float, float, np.ndarray]], ax: np.ndarray, p: ArmscyeParams,
                 fraction: float) -> np.ndarray | None:
    """The armpit's crease: where, going up the stack sections from the
    temporary axilla (:func:`notch_profile`), the arm-torso notches have
    shallowed to ``fraction`` of their deepest within ``notch_reference_mm``
    above it, the height interpolated between the sections on either side.
    The point is halfway between the front and back notches there, inside the
    body, where the anterior and posterior axillary folds meet the arm; it
    holds above an arm lying against the chest.

    Args:
        rows: :func:`notch_profile` of the side.
        ax: (3,) float: the temporary axilla, canonical mm.
        p: the method's parameters.
        fraction: of the notch depth just above the temporary axilla, in (0, 1).

    Returns:
        (3,) float: the point, canonical mm; None where the notches do not
        shallow so far within ``notch_search_mm``.
    """
    ref = [d for z, d, _ in rows if z <= ax[2] + p.notch_reference_mm]
    if not ref or max(ref) <= 0.0:
        return None
    k = int(np.argmax(ref))
    limit = fraction * ref[k]
    for (z0, d0, _), (z1, d1, xy) in zip(rows[k:], rows[k + 1:]):
        if d1 < limit <= d0:
            z = z0 + (d0 - limit) / (d0 - d1) * (z1 - z0)
            return np.array([xy[0], xy[1], z])
    return None


def crease_axilla(body: Body, ax0: np.ndarray, lowest: np.ndarray, side: str, p: ArmscyeParams,
                   note: tuple[str, ...]) -> Landmark:
    """The axilla at the armpit's crease (``axilla_notch_fraction`` > 0), or
    the armscye curve's lowest point with a warning where there is none."""
    lid = f"axilla_{side}"
    pt = notch_axilla(notch_profile(body, ax0, side, p), ax0, p, p.axilla_notch_fraction)
    if pt is None:
        return Landmark.at(lid, lowest, "lowest point of the armscye curve", note + (
            f"the arm-torso notches never shallow to {p.axilla_notch_fraction:g} of their depth within "
            f"{p.notch_search_mm:.0f} mm above the temporary axilla: the lowest point of the armscye curve instead",))
    return Landmark.at(lid, pt, f"{CREASE_METHOD}: the arm-torso notches shallowed to "
                       f"{p.axilla_notch_fraction:g} of their depth (inside the body, between the folds)", note)
