"""Measuring the noise of ordered section points, normal to the curve they sample."""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def fast_median(a: np.ndarray) -> float:
    """Median of a non-empty 1D array (upper median for even sizes)."""
    n = len(a)
    return float(np.partition(a, n // 2)[n // 2])


def merge_clusters(points: np.ndarray, closed: bool, fraction: float) -> np.ndarray:
    """Replace each run of ordered points closer together than ``fraction`` of
    the mean point spacing by the run's mean, where such runs make up most of
    the steps.

    A plane passing next to mesh vertices crosses every edge fanning out of
    each within a hair of it: clusters of near-copies of one point among
    neighbours a whole edge away.  Where they are most of the points they fake
    a fine median spacing, and any estimate that works in point counts (the
    noise, the parameter window) then spans far too much of the curve.  A few
    clusters leave the median alone and are kept (merging them would only
    thin the data).

    Args:
        points: (N, D) ordered points.
        closed: the points form a loop (the last is followed by the first).
        fraction: threshold as a fraction of the mean spacing (0 keeps all).

    Returns:
        The points with each cluster merged (order kept).
    """
    p = np.asarray(points, dtype=float)
    n = len(p)
    if n < 3 or fraction <= 0:
        return p
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    total = float(seg.sum() + (np.linalg.norm(p[0] - p[-1]) if closed else 0.0))
    close = seg < fraction * total / (n if closed else n - 1)
    if 2 * int(close.sum()) <= len(seg):
        return p
    group = np.concatenate([[0], np.cumsum(~close)])
    count = np.bincount(group).astype(float)
    return np.column_stack([np.bincount(group, p[:, j]) / count for j in range(p.shape[1])])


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
