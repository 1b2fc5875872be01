"""Lengths over the body surface between two points, as a tape measure takes them.

A surface length between points ``a`` and ``b`` is measured on one plane
section of the scan: the plane through both points that also contains a
chosen direction (the up axis for a shoulder seam, the facing axis for a
girth arc).  The section's loop nearest both points is fitted as a B-spline,
and the arc between them on the side named by ``side`` is measured either
along the surface or *taut*: the outward convex chain of the arc, which is
what a tape held at both ends lies on (it bridges hollows such as the
cleavage or the lumbar curve).  This planar path is the usual scan-software
approximation of a geodesic; on the torso it is within a few millimetres of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from surfacing import Plane, SectionCurve

from ..body import Body


@dataclass(frozen=True)
class Arc:
    """An arc of a fitted section curve between two parameters.

    Attributes:
        curve: the section curve.
        u0, u1: start and end parameters; the arc runs forward from u0 to u1
            (through u = 1 if u1 < u0).
    """

    curve: SectionCurve
    u0: float
    u1: float

    def params(self, n: int = 400) -> np.ndarray:
        """n parameters from u0 to u1 along the arc."""
        span = (self.u1 - self.u0) % 1.0
        return (self.u0 + span * np.linspace(0.0, 1.0, n)) % 1.0

    def points3d(self, n: int = 400) -> np.ndarray:
        """World points along the arc."""
        return self.curve.points3d(self.params(n))

    @property
    def length(self) -> float:
        """Length along the surface (mm)."""
        cv = self.curve.curve
        if self.u1 >= self.u0:
            return cv.arc_length(self.u0, self.u1)
        return cv.arc_length(self.u0, 1.0) + cv.arc_length(0.0, self.u1)

    @property
    def taut_length(self) -> float:
        """Length of a tape held taut over the arc (mm): the perimeter of the
        convex hull of the arc without the chord between its ends."""
        from scipy.spatial import ConvexHull, QhullError

        q = self.curve.curve(self.params(800))
        chord = float(np.linalg.norm(q[-1] - q[0]))
        try:
            hull = ConvexHull(q)
        except (QhullError, ValueError):  # a straight arc
            return chord
        return max(float(hull.area) - chord, chord)  # a 2D hull's "area" is its perimeter


def arc_between(curve: SectionCurve, a, b, side=None) -> Arc:
    """The arc of a closed section curve from the point nearest ``a`` to the
    point nearest ``b``: of the two arcs joining them, the one whose middle
    lies furthest along the world direction ``side``, or the shorter one when
    ``side`` is None."""
    pl, cv = curve.plane, curve.curve
    ua = cv.closest_param(pl.to_local(np.asarray(a, dtype=float)[None])[0])
    ub = cv.closest_param(pl.to_local(np.asarray(b, dtype=float)[None])[0])
    arcs = (Arc(curve, ua, ub), Arc(curve, ub, ua))
    if side is None:
        return min(arcs, key=lambda arc: arc.length)
    d = np.asarray(side, dtype=float)
    mids = [float(curve.points3d(arc.params(3)[1:2])[0] @ d) for arc in arcs]
    return arcs[int(np.argmax(mids))]


def nearest_loop_curve(body: Body, plane: Plane, points: np.ndarray, z_lo: float, z_hi: float,
                       max_gap_mm: float) -> SectionCurve | None:
    """Fit the loop of a plane section nearest all ``points`` (None if a point
    is further than ``max_gap_mm`` from every loop)."""
    sec = body.section(plane, z_lo, z_hi)
    if not sec.loops:
        return None
    loc = plane.to_local(np.asarray(points, dtype=float))

    def worst(lp) -> float:
        d = np.linalg.norm(lp.points[None, :, :] - loc[:, None, :], axis=2)
        return float(d.min(axis=1).max())

    lp = min(sec.loops, key=worst)
    if worst(lp) > max_gap_mm:
        return None
    return body.fit_loop(plane, lp.points, "path")


def surface_arc(body: Body, a, b, contains, side, margin_mm: float, max_gap_mm: float,
                extra=None) -> Arc | None:
    """The arc between surface points ``a`` and ``b`` on the plane through both
    that contains the direction ``contains`` (or, if ``extra`` is given, the
    plane through ``a``, ``b`` and the point ``extra``); the arc is the one
    bulging along ``side`` (the shorter one if ``side`` is None).

    Args:
        body: the scan's sections.
        a, b: the end points (canonical mm, on or near the surface).
        contains: a direction lying in the plane, e.g. (0, 0, 1).
        side: which of the two arcs: the one whose middle is furthest along
            it; None: the shorter one.
        margin_mm: the scan is cut this far below and above the points.
        max_gap_mm: an end point further than this from the section fails.
        extra: an optional third point the plane passes through.

    Returns:
        The arc, or None when the plane misses the points.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ab = b - a
    if np.linalg.norm(ab) < 1e-6:
        return None
    if extra is not None:
        n = np.cross(ab, np.asarray(extra, dtype=float) - a)
    else:
        n = np.cross(ab, np.asarray(contains, dtype=float))
    if np.linalg.norm(n) < 1e-9 * np.linalg.norm(ab):
        return None
    pts = [a, b] if extra is None else [a, b, np.asarray(extra, dtype=float)]
    zs = [p[2] for p in pts]
    plane = Plane.make(0.5 * (a + b), n, ab)
    c = nearest_loop_curve(body, plane, np.array([a, b]), min(zs) - margin_mm, max(zs) + margin_mm, max_gap_mm)
    return None if c is None else arc_between(c, a, b, side)
