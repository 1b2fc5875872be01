"""The convex hull of a densely sampled closed curve (a tape measure's girth).

A section sampled at thousands of points has most of them on its hull, which is
what makes Qhull slow there (about 3.5 ms for 4096 points).  The samples come in
order along the curve, so the hull is built from a coarse one instead: every
:data:`COARSE_STEP`-th sample is hulled by Qhull; between two neighbouring coarse
corners every sample is taken as a corner, and across each pocket (where the
coarse hull skips samples) the bridge's exact end points are found by hulling
the samples near its two coarse ends; samples in shallow dents between coarse
corners (where the polygon turns right) are dropped.  The polygon is then checked (it turns
left everywhere, winds once, and holds every sample) and, should it fail, the
samples get Qhull's hull after all, so the result is always the samples' hull.
"""

from __future__ import annotations

import numpy as np

#: The coarse hull takes every COARSE_STEP-th sample.
COARSE_STEP = 8
#: Fewer samples than this (or a count that is no multiple of COARSE_STEP) go to Qhull whole.
MIN_SAMPLES = 16 * COARSE_STEP
#: A bridge's exact ends are sought within this many coarse steps of its coarse ends.
BRIDGE_REACH = 2
#: Turns and containment are decided to this fraction of the squared extent
#: (rounding, not geometry: a straight run's middle samples turn by about 1e-16).
RELATIVE_TOLERANCE = 1e-12
#: Passes that drop the samples where the polygon turns right (a shallow dent
#: between two coarse corners: such a sample is never a hull corner).
SHALLOW_PASSES = 8


def _qhull(p: np.ndarray) -> np.ndarray:
    """Qhull's hull corners of 2D points, counter-clockwise."""
    from scipy.spatial import ConvexHull

    return ConvexHull(p).vertices


def _qhull_perimeter(p: np.ndarray) -> float:
    return _perimeter(p[_qhull(p)])


def _perimeter(q: np.ndarray) -> float:
    return float(np.linalg.norm(q - np.roll(q, -1, axis=0), axis=1).sum())


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a[:, 0] - o[:, 0]) * (b[:, 1] - o[:, 1]) - (a[:, 1] - o[:, 1]) * (b[:, 0] - o[:, 0])


def _turns(h: np.ndarray) -> np.ndarray:
    """(n,) the turn at each corner of the closed polygon h (positive: left)."""
    return _cross(np.roll(h, 1, axis=0), h, np.roll(h, -1, axis=0))


def _cyclic(start: int, stop: int, n: int) -> np.ndarray:
    """Indices start, start + 1, ... up to stop (inclusive), modulo n."""
    return np.arange(start, start + (stop - start) % n + 1) % n


def _is_hull(p: np.ndarray, idx: np.ndarray, tol: float) -> bool:
    """p[idx] turns left (or goes straight) at every corner, winds once round
    its centre and holds every point of p."""
    h = p[idx]
    if len(h) < 3 or np.any(_turns(h) < -tol):
        return False
    c = h.mean(axis=0)
    ang = np.arctan2(h[:, 1] - c[1], h[:, 0] - c[0])
    rel = np.mod(ang - ang[0], 2 * np.pi)
    if np.any(np.diff(rel) <= 0.0):
        return False
    phi = np.mod(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]) - ang[0], 2 * np.pi)
    order = np.argsort(phi, kind="stable")  # nearly sorted already: along the curve
    k = np.searchsorted(rel, phi[order], side="right") - 1
    return bool(np.all(_cross(h[k], h[(k + 1) % len(h)], p[order]) >= -tol))


def _bridge(p: np.ndarray, a: int, b: int, n: int) -> tuple[int, int] | None:
    """The exact ends (ta, tb) of the hull edge that crosses the pocket between
    the coarse corners a and b: from the hull of the samples near them."""
    r = BRIDGE_REACH * COARSE_STEP
    near_a, near_b = _cyclic(a - r, a + r, n), _cyclic(b - r, b + r, n)
    w = np.concatenate([near_a, near_b])
    hv = _qhull(p[w])
    in_a = hv < len(near_a)
    for k in range(len(hv)):  # the counter-clockwise edge from a's side to b's
        nxt = (k + 1) % len(hv)
        if in_a[k] and not in_a[nxt]:
            return int(w[hv[k]]), int(w[hv[nxt]])
    return None


def hull_perimeter(points: np.ndarray) -> float:
    """Perimeter of the convex hull of a closed curve's samples.

    Args:
        points : (n, 2) float, in order along the curve (either direction, the
            end point not repeated), dense enough that neighbouring samples
            are close.

    Returns:
        The perimeter of the samples' convex hull.
    """
    p = np.asarray(points, dtype=float)
    n = len(p)
    if n < MIN_SAMPLES or n % COARSE_STEP:
        return _qhull_perimeter(p)
    x, y = p[:, 0], p[:, 1]
    if float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)) < 0:
        p = p[::-1].copy()
    m = COARSE_STEP
    coarse = np.arange(0, n, m)
    nc = len(coarse)
    hv = _qhull(p[coarse])
    hv = np.roll(hv, -int(np.argmin(hv)))
    if np.any(np.diff(hv) <= 0):  # not in order along the curve: not a simple curve
        return _qhull_perimeter(p)
    on = np.zeros(n, dtype=bool)
    nxt = np.roll(hv, -1)
    run = (nxt - hv) % nc == 1
    starts = coarse[hv[run]]  # runs end at the next coarse sample, or at n for the last
    on[(starts[:, None] + np.arange(m + 1)[None, :]).ravel() % n] = True
    for a, b in zip(coarse[hv[~run]].tolist(), coarse[nxt[~run]].tolist()):
        t = _bridge(p, a, b, n)
        if t is None:
            return _qhull_perimeter(p)
        ta, tb = t
        on[_cyclic(ta, tb, n)] = False
        if (ta - a) % n < (tb - a) % n:  # the tangent lies after the coarse corner
            on[_cyclic(a, ta, n)] = True
        if (b - tb) % n < (b - ta) % n:
            on[_cyclic(tb, b, n)] = True
        on[[ta, tb]] = True
    idx = np.flatnonzero(on)
    scale = float(np.ptp(p, axis=0).max()) or 1.0
    tol = RELATIVE_TOLERANCE * scale * scale
    for _ in range(SHALLOW_PASSES):  # shallow dents between coarse corners
        keep = _turns(p[idx]) >= -tol
        if keep.all():
            break
        idx = idx[keep]
    if _is_hull(p, idx, tol):
        return _perimeter(p[idx])
    return _qhull_perimeter(p)
