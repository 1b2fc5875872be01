"""Whether a scan in the canonical frame is a standing person: its width and
depth against its height, two separate legs, the soles' tilt
(:func:`check_person`, :func:`sole_tilt_deg`; their bounds are
:class:`~surfacing.frame.FrameParams`)."""

from __future__ import annotations

import numpy as np

from .errors import NotAPersonError
from .frame import FrameParams, end_spread


def _typical_width(vertices: np.ndarray, bands: int) -> float:
    """Median over ``bands`` height bands of the largest horizontal extent, mm."""
    z = vertices[:, 2]
    edges = np.linspace(z.min(), z.max(), bands + 1)
    k = np.clip(np.searchsorted(edges, z, side="right") - 1, 0, bands - 1)
    widths = []
    for b in range(bands):
        q = vertices[k == b, :2]
        if len(q):
            widths.append(float(np.ptp(q, axis=0).max()))
    return float(np.median(widths)) if widths else 0.0


def _deepest_band(vertices: np.ndarray, band: float, top: float) -> float:
    """Largest front-to-back (y) extent of the height bands of ``band`` of the
    height from the top of the bottom band (the feet) to ``top`` of it, mm."""
    z = vertices[:, 2]
    z0, h = float(z.min()), float(np.ptp(z))
    k = np.floor((z - z0) / (band * h)).astype(np.int64)
    sel = (k >= 1) & (z - z0 < top * h)
    if not sel.any():
        return 0.0
    ks, y = k[sel], vertices[sel, 1]
    hi = np.full(ks.max() + 1, -np.inf)
    lo = np.full(ks.max() + 1, np.inf)
    np.maximum.at(hi, ks, y)
    np.minimum.at(lo, ks, y)
    ok = np.isfinite(hi)
    return float((hi[ok] - lo[ok]).max())


def check_person(vertices: np.ndarray, params: FrameParams = FrameParams()) -> None:
    """Raise NotAPersonError unless canonical ``vertices`` look like a standing person.

    Checks the stature, that the body is taller than wide, that its feet end
    is at the bottom, that its legs stand (the lower half is not deep front to
    back), and that two legs stand apart at one of the ``leg_bands`` heights.
    """
    z = vertices[:, 2]
    stature = float(z.max() - z.min())
    lo, hi = params.stature_range_mm
    if not lo <= stature <= hi:
        raise NotAPersonError(
            f"not a standing person: stature {stature:.0f} mm is outside {lo:.0f}-{hi:.0f} mm"
        )
    ones, band = np.ones(len(z)), params.end_band * stature
    top = end_spread(vertices, ones, 2, float(z.max()) - band, float(z.max()))
    bottom = end_spread(vertices, ones, 2, float(z.min()), float(z.min()) + band)
    if top > params.head_end_max_spread * bottom:
        raise NotAPersonError(
            f"not a standing person: its top end spreads {top:.0f} mm, wider than its bottom end ({bottom:.0f} mm): "
            "upside down? (check --up)"
        )
    width = float(np.ptp(vertices[:, :2], axis=0).max())
    typical = _typical_width(vertices, params.width_bands)
    if stature < params.min_aspect * typical:
        raise NotAPersonError(
            f"not a standing person: {stature:.0f} mm tall but {typical:.0f} mm wide"
        )
    deep = _deepest_band(vertices, params.end_band, params.leg_depth_top) / stature
    if deep > params.max_leg_depth:
        raise NotAPersonError(
            f"not a standing person: its lower half is {deep:.2f} of its height deep front to back "
            f"(standing legs: at most {params.max_leg_depth:g}): seated?"
        )
    for f in params.leg_bands:
        zc = z.min() + f * stature
        sl = vertices[np.abs(z - zc) < params.leg_slab * stature]
        if len(sl) < 10:
            continue
        x = np.sort(sl[:, 0])
        gaps = np.diff(x)
        centre = np.abs(0.5 * (x[1:] + x[:-1])) < params.leg_centre * width
        if np.any(gaps[centre] > params.leg_gap_mm):
            return
    raise NotAPersonError("not a standing person: no two separate legs found")


def sole_tilt_deg(vertices: np.ndarray, params: FrameParams = FrameParams()) -> float:
    """Angle between the floor and the plane of the soles of canonical
    ``vertices`` (the plane fitted to the lowest point of each footprint cell,
    refitted ``sole_fit_rounds`` times to the cells at or below the
    ``sole_fit_percentile`` of its residuals), degrees."""
    z = vertices[:, 2]
    feet = vertices[z < z.min() + params.sole_band * (z.max() - z.min())]
    keys, inv = np.unique(np.floor(feet[:, :2] / params.sole_cell_mm).astype(np.int64), axis=0, return_inverse=True)
    if len(keys) < 3:
        return 0.0
    low = np.full(len(keys), np.inf)
    np.minimum.at(low, inv.ravel(), feet[:, 2])
    a = np.column_stack([(keys + 0.5) * params.sole_cell_mm, np.ones(len(keys))])
    keep = np.ones(len(keys), dtype=bool)
    for _ in range(params.sole_fit_rounds):
        coef = np.linalg.lstsq(a[keep], low[keep], rcond=None)[0]
        r = low - a @ coef
        keep = r <= np.percentile(r, params.sole_fit_percentile)
    return float(np.degrees(np.arctan(np.hypot(coef[0], coef[1]))))
