"""Measuring the noise of ordered section points, normal to the curve they sample."""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def fast_median(a: np.ndarray) -> float:
    """Median of a non-empty 1D array (upper median for even sizes)."""
    n = len(a)
    return float(np.partition(a, n // 2)[n // 2])


def merge_clusters(points: np.ndarray, closed: bool, fraction: float, majority: float = 0.5,
                   min_points: int = 4) -> np.ndarray:
    """Replace each cluster of ordered points, a run spanning less than
    ``fraction`` of the mean point spacing, by its mean, where the steps inside
    clusters are more than ``majority`` of all steps.

    A plane passing next to mesh vertices crosses every edge fanning out of
    each within a hair of it: clusters of near-copies of one point among
    neighbours a whole edge away.  Where they are most of the steps they fake a
    fine median spacing, and any estimate that works in point counts (the
    noise, the parameter window) then spans far too much of the curve.  A few
    clusters leave the median alone and are kept (merging them would only
    thin the data).

    Args:
        points: (N, D) ordered points.
        closed: the points form a loop (the last is followed by the first).
        fraction: cluster extent as a fraction of the mean spacing (0 keeps all).
        majority: share of the steps that must lie inside clusters.
        min_points: the points are kept as they are if merging would leave fewer.

    Returns:
        The points with each cluster merged (order kept; on a loop a cluster
        across the first point is merged too).
    """
    p = np.asarray(points, dtype=float)
    n = len(p)
    if n < 3 or fraction <= 0:
        return p
    steps = np.linalg.norm(np.diff(np.vstack([p, p[:1]]) if closed else p, axis=0), axis=1)
    tol = fraction * float(steps.sum()) / len(steps)
    if int(np.count_nonzero(steps < tol)) <= majority * len(steps):
        return p
    start = 0
    if closed:  # begin at a point that starts a run, so no cluster is split at index 0
        far = np.flatnonzero(steps >= tol)
        start = int(far[-1] + 1) % n if len(far) else 0
    q = np.roll(p, -start, axis=0)
    group = np.zeros(n, dtype=np.int64)
    g, first = 0, q[0]
    for i in range(1, n):  # a run ends once it spans ``tol`` (no chaining along dense samples)
        if np.linalg.norm(q[i] - first) >= tol:
            g, first = g + 1, q[i]
        group[i] = g
    if g + 1 < min_points:
        return p
    count = np.bincount(group).astype(float)
    return np.column_stack([np.bincount(group, q[:, j]) / count for j in range(p.shape[1])])


def _leave_out_kernel(half: int, gap: int, degree: int) -> np.ndarray:
    """Weights predicting a point from neighbours at offsets gap < |s| <= half by a
    local least-squares polynomial of the given degree (centre weight 0)."""
    s = np.arange(-half, half + 1)
    use = np.abs(s) > gap
    vander = np.vander(s[use].astype(float), degree + 1, increasing=True)
    w = np.zeros(len(s))
    w[use] = np.linalg.pinv(vander)[0]
    return w


def estimate_noise(points: np.ndarray, closed: bool, scale_mm: float = 15.0,
                   correlation_mm: float = 4.0) -> float:
    """Robust standard deviation of the scatter of ordered points normal to the curve.

    Each point is predicted from its neighbours within ``scale_mm`` of arc
    length by a local cubic, leaving out those within ``correlation_mm``
    (mesh sections share vertices between neighbours, so their scatter is
    correlated).  The normal component of the prediction error is noise: the
    cubic follows the outline's own shape, and the median absolute deviation
    ignores the rare sharp feature.
    """
    p = np.asarray(points, dtype=float)[:, :2]
    n = len(p)
    if n < 12:
        return 0.0
    seg = np.linalg.norm(np.diff(np.vstack([p, p[:1]]) if closed else p, axis=0), axis=1)
    step = fast_median(seg[seg > 0]) if np.any(seg > 0) else 0.0
    if step <= 0:
        return 0.0
    gap = int(np.clip(round(correlation_mm / step) - 1, 0, 3))
    half = int(max(gap + 3, min(n // 4, round(0.5 * scale_mm / step))))
    w = _leave_out_kernel_cached(half, gap, 3)
    if closed:
        ext = np.vstack([p[-half:], p, p[:half]])
        core = p
    else:
        if n < 2 * half + 3:
            return 0.0
        ext = p
        core = p[half: n - half]
    pred = np.column_stack([np.convolve(ext[:, j], w[::-1], mode="valid") for j in range(2)])
    tan = np.gradient(pred, axis=0)
    d = core - pred
    ln = np.linalg.norm(tan, axis=1)
    ok = ln > 0
    e = (tan[ok, 0] * d[ok, 1] - tan[ok, 1] * d[ok, 0]) / ln[ok]
    if e.size < 3:
        return 0.0
    mad = fast_median(np.abs(e - fast_median(e)))
    return float(1.4826 * mad / np.sqrt(1.0 + float(np.sum(w**2))))



@lru_cache(maxsize=64)
def _leave_out_kernel_cached(half: int, gap: int, degree: int) -> np.ndarray:
    """Cached :func:`_leave_out_kernel`."""
    return _leave_out_kernel(half, gap, degree)
