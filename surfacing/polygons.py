"""Plane polygons: signed area, area centroid, and the largest part of one
inside a box (a section cut at the armpit lines, at the crotch, at the
centre line), resampled along its outline."""

from __future__ import annotations

import numpy as np


def signed_area(p: np.ndarray) -> float:
    """Shoelace area of a closed polygon (n, 2), positive counter-clockwise."""
    x, y = p[:, 0], p[:, 1]
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def area_centroid(p: np.ndarray) -> np.ndarray:
    """Area centroid (2,) of a closed polygon (n, 2)."""
    x, y = p[:, 0], p[:, 1]
    cr = x * np.roll(y, -1) - np.roll(x, -1) * y
    a = 0.5 * cr.sum()
    return np.array([np.sum((x + np.roll(x, -1)) * cr), np.sum((y + np.roll(y, -1)) * cr)]) / (6 * a)


def largest_part_in_box(p: np.ndarray, box: tuple[float, float, float, float],
                        step_mm: float | None = None) -> np.ndarray | None:
    """The largest part of the polygon ``p`` (n, 2) inside ``box`` (x_min,
    y_min, x_max, y_max): its outline's corners (first not repeated), or with
    ``step_mm`` points every that far along it; None when nothing is inside."""
    import shapely
    from shapely.geometry import Polygon
    from shapely.geometry import box as make_box

    cut = Polygon(p).buffer(0).intersection(make_box(*box))
    parts = [g for g in getattr(cut, "geoms", [cut]) if isinstance(g, Polygon) and g.area > 0]
    if not parts:
        return None
    ring = max(parts, key=lambda g: g.area).exterior
    if step_mm is None:
        return np.asarray(ring.coords)[:-1]
    return shapely.get_coordinates(shapely.line_interpolate_point(ring, np.arange(0.0, ring.length, step_mm)))
