"""The convex hull perimeter of densely sampled closed curves (a tape measure's girth).

A section sampled at thousands of points has most of them on its hull, which
is what makes Qhull slow there (about 3.5 ms for 4096 points).  GEOS (through
shapely) hulls such a sampling about three times faster and takes many curves
in one call, so a stack of sections costs a single call.
"""

from __future__ import annotations

import numpy as np


def hull_perimeters(samples: list[np.ndarray] | np.ndarray) -> np.ndarray:
    """Perimeter of the convex hull of each of many point sets.

    Args:
        samples : G arrays of (n_i, 2) float (or one (G, n, 2) array), at least
            one point each.

    Returns:
        (G,) float: each hull's perimeter (twice its length where the points
        are collinear, 0 for coincident points).
    """
    import shapely

    groups: dict[int, list[int]] = {}
    for i, s in enumerate(samples):
        groups.setdefault(len(s), []).append(i)
    out = np.zeros(len(samples))
    for n, ids in groups.items():
        pts = np.asarray([samples[i] for i in ids], dtype=float)[:, :, :2]
        if n < 2:
            continue
        hulls = shapely.convex_hull(shapely.linestrings(pts))
        flat = shapely.get_type_id(hulls) != shapely.GeometryType.POLYGON  # collinear: a segment, both ways
        out[ids] = shapely.length(hulls) * np.where(flat, 2.0, 1.0)
    return out


def hull_perimeter(points: np.ndarray) -> float:
    """Perimeter of the convex hull of points.

    Args:
        points : (n, 2) float.

    Returns:
        The perimeter of the points' convex hull.
    """
    return float(hull_perimeters([np.asarray(points, dtype=float)])[0])
