"""The crotch: the top of the gap between the legs, found two ways.

- **Downward surface**: the lowest downward-facing surface near the
  mid-sagittal plane.  Where the legs stand apart it is the crotch itself;
  where the thighs touch below it, it is the bottom of their contact.
- **Thighs apart**: going down horizontal sections, the first level where
  the section no longer crosses the mid-sagittal plane, or where it is
  notched there from the front and the back together by more than
  ``crotch_notch_mm`` (the groove between two thighs pressed together: above
  the crotch the belly and the seat are full at the midline).

The first is the crotch unless the thighs touch above it: the section
``crotch_contact_mm`` above it is notched by ``crotch_notch_mm`` at the
midline.  Then the crotch is the second, sought above the first, if it lies
at least ``crotch_min_rise_mm`` above it.  On real
scans (CAESAR women in shorts, re-meshed) the thighs touch below the crotch
on most bodies; the evidence is in ``docs/parameters.md``.  Where there is
no downward surface (a scanner hole takes the crotch, its sections bridged)
the crotch is not found.
"""

from __future__ import annotations

import numpy as np

from .frame import face_cross


def find_crotch(scan) -> tuple[float, bool]:
    """(height, found) of the scan's crotch; ``crotch_fallback`` of stature,
    False, when neither way finds it.

    Args:
        scan: a :class:`surfacing.Scan` in the canonical frame.
    """
    zf = downward_surface(scan)
    if zf is None:  # a hole takes the crotch (its sections bridged): no notch to trust either
        return scan.params.crotch_fallback * scan.stature, False
    if not _notched(scan, zf + scan.params.crotch_contact_mm):
        return zf, True
    zn = thighs_apart(scan, zf)
    if zn is None or zn - zf < scan.params.crotch_min_rise_mm:  # a narrow perineum's notch, not touching thighs
        return zf, True
    return zn, True


def _notched(scan, z: float) -> bool:
    """Is the horizontal section at height ``z`` notched at the midline by
    ``crotch_notch_mm`` (front and back together), as touching thighs are?"""
    n = midline_notches(_loops(scan, np.array([z]))[0])
    return n is not None and n[0] + n[1] >= scan.params.crotch_notch_mm


def _loops(scan, z: np.ndarray) -> list[list[np.ndarray]]:
    """The chains of the horizontal sections at heights ``z`` ((n, 3) each;
    an open one, cut through a hole, taken as if closed), per height; none
    for a point cloud."""
    from .slicing import slice_mesh

    if scan.faces is None:
        return [[] for _ in z]
    chains = slice_mesh(scan.vertices, scan.faces, np.array([0.0, 0.0, 1.0]), np.asarray(z, dtype=float))
    return [[p for p, _ in ch if len(p) >= 3] for ch in chains.by_plane(len(z))]


def downward_surface(scan) -> float | None:
    """Height of the lowest downward-facing surface near the mid-sagittal plane
    within ``crotch_range`` of stature (thighs that touch face sideways there),
    at least ``crotch_min_faces`` faces of it; a point cloud uses the points
    whose neighbours lie in a horizontal plane.  None when there is none."""
    p = scan.params
    v = scan.vertices
    lo, hi = p.crotch_range
    band = p.crotch_band_mm
    if scan.faces is not None:
        f = scan.faces
        c = (v[f[:, 0]] + v[f[:, 1]] + v[f[:, 2]]) / 3.0
        nrm = face_cross(v, f) if scan.face_cross is None else scan.face_cross
        flat = nrm[:, 2] < -p.crotch_normal_z * np.linalg.norm(nrm, axis=1)
    else:
        c = v
        flat = np.ones(len(v), dtype=bool)
    z = c[:, 2]
    sel = (np.abs(c[:, 0]) < band) & (z > lo * scan.stature) & (z < hi * scan.stature)
    if scan.faces is None and sel.any():
        flat = np.zeros(len(v), dtype=bool)
        flat[np.flatnonzero(sel)] = _horizontal_points(v, np.flatnonzero(sel), p.crotch_normal_z)
    sel &= flat
    zs = np.sort(z[sel])
    # the number of qualifying faces from each one to crotch_cluster_mm above it
    n = np.searchsorted(zs, zs + p.crotch_cluster_mm, side="right") - np.arange(len(zs))
    ok = np.flatnonzero(n >= p.crotch_min_faces)
    return float(zs[ok[0]]) if len(ok) else None


def midline_notches(loops_world: list[np.ndarray]) -> tuple[float, float] | None:
    """(front, back) depths (mm) by which the largest section loop crossing
    the mid-sagittal plane x = 0 lies behind its convex hull there, from the
    front (-Y) and from the back; None when no loop crosses it.

    Args:
        loops_world: the loops of one horizontal section, each (n, 3) canonical.
    """
    from scipy.spatial import ConvexHull, QhullError
    from shapely.geometry import LineString, Polygon

    best, area = None, 0.0
    for q in loops_world:
        if len(q) < 3 or not q[:, 0].min() < 0.0 < q[:, 0].max():
            continue
        poly = Polygon(q[:, :2]).buffer(0)
        if poly.area <= area:
            continue
        line = LineString([(0.0, q[:, 1].min() - 1.0), (0.0, q[:, 1].max() + 1.0)])
        cut = poly.intersection(line)
        try:
            hull = Polygon(q[ConvexHull(q[:, :2]).vertices, :2]).intersection(line)
        except QhullError:
            continue
        if cut.is_empty or hull.is_empty:
            continue
        best, area = (cut.bounds[1] - hull.bounds[1], hull.bounds[3] - cut.bounds[3]), poly.area
    return best


def thighs_apart(scan, above: float | None = None) -> float | None:
    """The highest level, going down horizontal sections every
    ``crotch_step_mm`` within ``crotch_range`` of stature (and above the
    height ``above``, if given), where the legs are
    apart at the mid-sagittal plane: no loop crosses it, or its front and back
    notches there (:func:`midline_notches`) add up to ``crotch_notch_mm``.
    None when no level qualifies (or every level does: no torso in range)."""
    p = scan.params
    lo, hi = p.crotch_range
    bottom = lo * scan.stature if above is None else max(lo * scan.stature, above)
    z = np.arange(hi * scan.stature, bottom, -p.crotch_step_mm)[::-1]
    if not len(z):
        return None
    apart = []
    for loops in _loops(scan, z):
        n = midline_notches(loops)
        apart.append(n is None or n[0] + n[1] >= p.crotch_notch_mm)
    apart = np.array(apart)
    if apart.all() or not apart.any():
        return None
    # from the top down: the first level apart below one that is not
    top = len(z) - 1 - int(np.argmax(~apart[::-1]))
    below = np.flatnonzero(apart[:top])
    return float(z[below[-1]]) if len(below) else None


def _horizontal_points(points: np.ndarray, idx: np.ndarray, normal_z: float,
                       radius: float = 12.0) -> np.ndarray:
    """For the points ``idx`` of a cloud: is the surface there horizontal?  The
    normal is the least-spread direction of the neighbours within ``radius``."""
    from scipy.spatial import cKDTree

    zs = points[idx, 2]
    near = points[(points[:, 2] > zs.min() - radius) & (points[:, 2] < zs.max() + radius)]
    tree = cKDTree(near)
    out = np.zeros(len(idx), dtype=bool)
    for i, nb in enumerate(tree.query_ball_point(points[idx], radius)):
        if len(nb) < 5:
            continue
        q = near[nb] - near[nb].mean(axis=0)
        w, vec = np.linalg.eigh(q.T @ q)
        out[i] = abs(vec[2, 0]) > normal_z
    return out
