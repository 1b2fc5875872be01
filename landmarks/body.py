"""The scan seen by the landmark finders: one horizontal stack of sections,
fitted lazily, plus arbitrary plane sections restricted to a body region."""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import replace
from functools import cached_property

import numpy as np

from surfacing import (
    ClosedCurve,
    FitParams,
    Plane,
    Scan,
    Section,
    SectionCurve,
    SectionParams,
    fit_sections,
    horizontal_sections,
    plane_section,
)
from surfacing.cleaning import compact

#: The most scan regions :meth:`Body.region` keeps (the least recently used goes
#: first): the finders ask for a few regions many times each, one family after the
#: other, and each region is a copy of part of the scan.
REGIONS_KEPT = 4


def _region_key(z_lo: float, z_hi: float, centre, radius: float | None) -> tuple:
    """The cache key of a :meth:`Body.region`."""
    return (round(z_lo, 1), round(z_hi, 1), None if centre is None else tuple(np.round(centre[:2], 1)), radius)


class Body:
    """Sections of one canonical scan, computed once and shared by all finders.

    Args:
        scan: the canonical scan.
        sections: sectioning parameters (the stack spacing is the study's 2 mm).
        fit: B-spline fit parameters.
    """

    def __init__(self, scan: Scan, sections: SectionParams = SectionParams(),
                 fit: FitParams = FitParams()) -> None:
        self.scan = scan
        self.section_params = sections
        self.fit_params = fit
        self._curves: dict[int, SectionCurve | None] = {}
        self._regions: OrderedDict[tuple, Scan] = OrderedDict()

    @cached_property
    def stack(self) -> list[Section]:
        """Horizontal sections every ``spacing_mm`` from the crotch to the head top."""
        s = self.scan
        return horizontal_sections(s, s.crotch_height + self.section_params.spacing_mm,
                                   s.stature - 0.5, self.section_params)

    @cached_property
    def heights(self) -> np.ndarray:
        """Heights of the stack's planes (mm)."""
        return np.array([sec.plane.origin[2] for sec in self.stack])

    def index(self, z: float) -> int:
        """Index of the stack plane nearest height ``z``."""
        return int(np.clip(np.argmin(np.abs(self.heights - z)), 0, len(self.heights) - 1))

    def torso(self, i: int) -> SectionCurve | None:
        """The fitted torso curve of stack plane ``i`` (cached)."""
        return self.torsos([i])[0]

    def torsos(self, indices) -> list[SectionCurve | None]:
        """The fitted torso curves of stack planes ``indices`` (cached; those not
        fitted yet are fitted together, which is faster than one by one)."""
        idx = list(indices)
        todo = [i for i in dict.fromkeys(idx) if i not in self._curves]
        self._curves.update(zip(todo, fit_sections([self.stack[i] for i in todo], "torso", self.fit_params)))
        return [self._curves[i] for i in idx]

    def fit_loop(self, plane: Plane, points: np.ndarray, label: str = "torso") -> SectionCurve:
        """Fit a loop's points as a section curve in ``plane``."""
        return SectionCurve(plane, ClosedCurve.fit(points, self.fit_params), label)

    def region(self, z_lo: float, z_hi: float, centre=None, radius: float | None = None) -> Scan:
        """The part of the scan between two heights, optionally within ``radius``
        of a vertical axis through ``centre`` (faster plane sections)."""
        key = _region_key(z_lo, z_hi, centre, radius)
        if key in self._regions:
            self._regions.move_to_end(key)
        else:
            s = self.scan
            keep = (s.vertices[:, 2] >= z_lo) & (s.vertices[:, 2] <= z_hi)
            if centre is not None and radius is not None:
                d = s.vertices[:, :2] - np.asarray(centre[:2])
                keep &= np.einsum("ij,ij->i", d, d) <= radius * radius
            v, f, cr = compact(s.vertices, s.faces, keep, s.face_cross)
            self._regions[key] = replace(s, vertices=v, faces=f, face_cross=cr)
            if len(self._regions) > REGIONS_KEPT:
                self._regions.popitem(last=False)
        return self._regions[key]

    def section(self, plane: Plane, z_lo: float, z_hi: float, centre=None,
                radius: float | None = None) -> Section:
        """Section by an arbitrary plane, of the scan between two heights (and
        within ``radius`` of ``centre``); the loop around the plane's origin is
        labelled "torso"."""
        reused = _region_key(z_lo, z_hi, centre, radius) in self._regions
        region = self.region(z_lo, z_hi, centre, radius)
        # a region cut again is cut by the faces near the plane only (building that costs ~two cuts)
        cells = region.face_cells if reused and region.faces is not None else None
        return plane_section(region, plane, self.section_params, cells)

    def curve(self, plane: Plane, z_lo: float, z_hi: float, centre=None,
              radius: float | None = None) -> SectionCurve | None:
        """The fitted loop around the plane's origin (None if there is none)."""
        return self.curves([plane], z_lo, z_hi, centre, radius)[0]

    def curves(self, planes: list[Plane], z_lo: float, z_hi: float, centre=None,
               radius: float | None = None) -> list[SectionCurve | None]:
        """The fitted loop around each plane's origin (None where there is none), the
        planes cut through one region and their loops fitted together."""
        loops = [(pl, self.section(pl, z_lo, z_hi, centre, radius).torso) for pl in planes]
        fits = iter(ClosedCurve.fit_many([t.points for _, t in loops if t is not None], self.fit_params))
        return [None if t is None else SectionCurve(pl, next(fits), "torso") for pl, t in loops]


def run_order(sel: np.ndarray) -> np.ndarray:
    """Indices of the selected samples of a closed curve, in order along it
    and starting after an unselected one (so a run across u = 0 stays whole)."""
    n = len(sel)
    off = np.flatnonzero(~sel)
    order = np.roll(np.arange(n), -int(off[0])) if len(off) else np.arange(n)
    return order[sel[order]]


def flat_range(z: np.ndarray, score: np.ndarray, k: int, tol: float) -> tuple[float, float]:
    """Heights of the contiguous run of samples about ``k`` (the optimum of
    ``score``, samples in order along a curve) whose score is within ``tol``
    of ``score[k]``."""
    ok = np.asarray(score) >= score[k] - tol
    lo = k
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    hi = k
    while hi < len(ok) - 1 and ok[hi + 1]:
        hi += 1
    seg = np.asarray(z)[lo:hi + 1]
    return float(seg.min()), float(seg.max())


def points_at(curve: SectionCurve, axis: int, value: float) -> np.ndarray:
    """Parameters where the world coordinate ``axis`` of a section curve equals ``value``."""
    pl = curve.plane
    o = np.asarray(pl.origin)[axis]
    a, b = np.asarray(pl.xdir)[axis], pl.ydir[axis]

    def f(u):
        uv = curve.curve(u)
        return o + a * uv[..., 0] + b * uv[..., 1] - value

    return curve.curve.roots(f)


def extreme(curve: SectionCurve, direction, within=None) -> np.ndarray:
    """World point of a section curve furthest along a world ``direction``."""
    d = np.asarray(direction, dtype=float)
    local = np.array([d @ np.asarray(curve.plane.xdir), d @ curve.plane.ydir])
    u = curve.curve.extreme_param(local, within)
    return curve.points3d(u)


def hull_edges(q: np.ndarray, direction, min_cos: float) -> list[tuple[np.ndarray, float, np.ndarray]]:
    """Edges of the convex hull of 2D points whose outward normal points along
    ``direction`` by more than ``min_cos``: (unit normal, offset, vertex pair).
    The depth of a point inside such an edge is ``-(q @ normal + offset)``."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(q)
    except (QhullError, ValueError):  # degenerate (straight) outline
        return []
    d = np.asarray(direction, dtype=float)
    return [(eq[:2], float(eq[2]), simplex) for simplex, eq in zip(hull.simplices, hull.equations)
            if eq[:2] @ d > min_cos]


def midline_points(curve: SectionCurve, x: float = 0.0) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(front, back) points where a section curve crosses the plane x = const."""
    us = points_at(curve, 0, x)
    if len(us) < 2:
        return None, None
    p = curve.points3d(us)
    return p[np.argmin(p[:, 1])], p[np.argmax(p[:, 1])]


def side_points(curve: SectionCurve, y: float, x_centre: float = 0.0) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(left, right): the outermost points where a section curve crosses the
    plane y = const on either side of x = ``x_centre`` (None where it does not)."""
    us = points_at(curve, 1, y)
    p = curve.points3d(us) if len(us) else np.zeros((0, 3))
    l, r = p[p[:, 0] > x_centre], p[p[:, 0] < x_centre]
    return (l[np.argmax(l[:, 0])] if len(l) else None, r[np.argmin(r[:, 0])] if len(r) else None)
