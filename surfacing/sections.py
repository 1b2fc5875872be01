"""Planar sections of a scan: loops per plane, gap bridging, the torso loop,
and their B-spline curves."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .curves import ClosedCurve
from .errors import ParameterError
from .fitting import FitParams
from .params import Params, param
from .planes import Plane
from .polygons import signed_area
from .scan import Scan
from .slicing import FaceCells, slab_points, slice_mesh


@dataclass(frozen=True)
class SectionParams(Params, relations=(("slab_mm", "<=", "max_slab_mm"),)):
    """Tunable numbers of sectioning.

    Attributes:
        spacing_mm: distance between horizontal sections, mm (the study: 2).
        min_loop_points: loops with fewer points are dropped as noise.
        min_loop_length_mm: loops shorter than this are dropped as noise, mm.
        slab_mm: thickness of the slab of a point cloud taken as one section, mm.
        cloud_contour_spacing_mm: a sparse cloud's slab is thickened until it
            holds about one point per this much contour length, mm...
        max_slab_mm: ...but never beyond this thickness, mm.
        cluster_spacings: the clustering radius is at least this many expected
            point spacings along the contour.
        cluster_mm: points of a point-cloud slab closer than this belong to one loop, mm.
        torso_reference: fraction of stature where the torso loop is first
            identified (the loop around the body axis), then tracked.
        self_close_fraction: an open chain whose ends are closer than this
            fraction of its length is closed on itself.
    """

    spacing_mm: float = param(2.0, ge=0.1, le=100.0)
    min_loop_points: int = param(8, ge=3, le=1000)
    min_loop_length_mm: float = param(30.0, ge=0.0, le=1000.0)
    slab_mm: float = param(2.0, gt=0.0, le=100.0)
    cloud_contour_spacing_mm: float = param(3.0, gt=0.0, le=100.0)
    max_slab_mm: float = param(12.0, gt=0.0, le=200.0)
    cluster_spacings: float = param(6.0, gt=0.0, le=100.0)
    cluster_mm: float = param(15.0, gt=0.0, le=500.0)
    torso_reference: float = param(0.65, gt=0.0, lt=1.0)
    self_close_fraction: float = param(0.25, ge=0.0, le=1.0)


@dataclass(frozen=True, eq=False)
class Loop:
    """One closed loop of a section, in the plane's 2D coordinates.

    Attributes:
        points: (N, 2) ordered points, counter-clockwise, first not repeated.
        bridged: the scan had a hole here; gaps were closed with straight spans.
        gap_mm: total length of the bridging spans.
        label: "torso", "arm_left", "arm_right", "leg_left", "leg_right" or "other".
    """

    points: np.ndarray
    bridged: bool = False
    gap_mm: float = 0.0
    label: str = "other"

    @cached_property
    def area(self) -> float:
        """Enclosed area (mm^2)."""
        return abs(signed_area(self.points))

    @cached_property
    def centroid(self) -> np.ndarray:
        """Mean of the loop's points."""
        return self.points.mean(axis=0)

    @cached_property
    def length(self) -> float:
        """Polyline length (mm)."""
        return float(np.linalg.norm(np.diff(np.vstack([self.points, self.points[:1]]), axis=0), axis=1).sum())

    def contains(self, xy) -> bool:
        """True if the 2D point lies inside the loop (even-odd rule)."""
        x, y = float(xy[0]), float(xy[1])
        p = self.points
        q = np.concatenate([p[1:], p[:1]])
        cond = (p[:, 1] > y) != (q[:, 1] > y)
        xi = p[:, 0] + (y - p[:, 1]) * (q[:, 0] - p[:, 0]) / np.where(q[:, 1] != p[:, 1], q[:, 1] - p[:, 1], 1.0)
        return bool(np.count_nonzero(cond & (x < xi)) % 2)


@dataclass(frozen=True, eq=False)
class SectionCurve:
    """A fitted section curve: a 2D B-spline in a plane.

    Attributes:
        plane: the section plane.
        curve: the periodic B-spline in plane coordinates.
        label: the loop's label.
        bridged: the loop crossed a hole in the scan.
    """

    plane: Plane
    curve: ClosedCurve
    label: str = "torso"
    bridged: bool = False

    @property
    def girth(self) -> float:
        """Contour length of the curve (mm)."""
        return self.curve.length

    @property
    def tape_girth(self) -> float:
        """Girth as a tape measure takes it: convex-hull perimeter (mm)."""
        return self.curve.tape_length

    def points3d(self, u) -> np.ndarray:
        """World points of the curve at parameters u."""
        return self.plane.to_world(self.curve(u))

    @property
    def ctrl3d(self) -> np.ndarray:
        """Control points in world coordinates (the curve is affine-invariant)."""
        return self.plane.to_world(self.curve.ctrl)

    def to_dict(self) -> dict:
        """JSON-ready description: plane, periodic knots and control points."""
        return {
            "label": self.label,
            "bridged": self.bridged,
            "plane": self.plane.to_dict(),
            "degree": 3,
            "periodic": True,
            "knots": self.curve.knots.tolist(),
            "control_points_2d": self.curve.ctrl.tolist(),
            "girth_mm": self.girth,
            "tape_girth_mm": self.tape_girth,
            "noise_mm": self.curve.noise,
        }


@dataclass(frozen=True, eq=False)
class Section:
    """All loops of one plane, with the torso loop identified."""

    plane: Plane
    loops: tuple[Loop, ...] = field(default=())

    @property
    def torso(self) -> Loop | None:
        """The torso loop, or None."""
        for lp in self.loops:
            if lp.label == "torso":
                return lp
        return None

    def fit(self, label: str = "torso", params: FitParams = FitParams()) -> SectionCurve | None:
        """Fit the loop with the given label as a periodic B-spline."""
        return fit_sections([self], label, params)[0]


def fit_sections(sections: list[Section], label: str = "torso",
                 params: FitParams = FitParams()) -> list[SectionCurve | None]:
    """Each section's loop labelled ``label`` fitted as a periodic B-spline (None
    where a section has none); the loops are fitted together, which is faster
    than one by one."""
    loops = [next((lp for lp in s.loops if lp.label == label), None) for s in sections]
    fits = iter(ClosedCurve.fit_many([lp.points for lp in loops if lp is not None], params))
    return [None if lp is None else SectionCurve(s.plane, next(fits), label, lp.bridged)
            for s, lp in zip(sections, loops)]


def close_chains(chains: list[tuple[np.ndarray, bool]], params: SectionParams) -> list[Loop]:
    """Turn the chains of one plane into closed, counter-clockwise loops.

    Open chains (cut through a hole in the scan) are closed on themselves when
    their gap is a small part of their length (a torso cut under the arm must
    not be joined to the arm); otherwise joined end to start with the nearest
    open chain (possibly themselves) by a straight span, greedily.  Bridged
    loops are flagged.
    """
    loops: list[Loop] = []
    open_ = [p for p, c in chains if not c and len(p) >= 2]
    for pts, closed in chains:
        if closed:
            loops.append(Loop(pts))
    while open_:
        cur = open_.pop(0)
        gap = 0.0
        bridged = True
        while True:
            end = cur[-1]
            self_gap = float(np.linalg.norm(cur[0] - end))
            clen = float(np.linalg.norm(np.diff(cur, axis=0), axis=1).sum())
            if open_ and self_gap > params.self_close_fraction * clen:
                d = [float(np.linalg.norm(o[0] - end)) for o in open_]
                j = int(np.argmin(d))
                if d[j] < self_gap:
                    gap += d[j]
                    cur = np.vstack([cur, open_.pop(j)])
                    continue
            gap += self_gap
            break
        loops.append(Loop(cur, bridged=bridged, gap_mm=gap))
    out = []
    for lp in loops:
        p = lp.points
        if len(p) < params.min_loop_points or lp.length < params.min_loop_length_mm:
            continue
        if signed_area(p) < 0:
            p = p[::-1].copy()
        out.append(Loop(p, lp.bridged, lp.gap_mm, lp.label))
    return out


def _order_cloud_loops(pts2: np.ndarray, params: SectionParams, radius: float | None = None) -> list[Loop]:
    """Split the 2D points of a point-cloud slab into loops and order each.

    Clusters are connected components of the neighbourhood graph with the
    given radius (default ``cluster_mm`` or ``cluster_spacings`` median point
    spacings, whichever is larger); each cluster is ordered by angle about its centroid (valid for the
    star-shaped outlines of torso, arm and neck sections).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    if len(pts2) < params.min_loop_points:
        return []
    tree = cKDTree(pts2)
    if radius is None:
        nn = tree.query(pts2, k=2)[0][:, 1]
        radius = max(params.cluster_mm, params.cluster_spacings * float(np.median(nn)))
    pairs = tree.query_pairs(radius, output_type="ndarray")
    n = len(pts2)
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, lab = connected_components(g, directed=False)
    loops = []
    for k in np.unique(lab):
        p = pts2[lab == k]
        if len(p) < params.min_loop_points:
            continue
        c = p.mean(axis=0)
        order = np.argsort(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]), kind="stable")
        p = p[order]
        # merge near-duplicate points of the slab (same angle, stacked in depth)
        keep = np.concatenate([[True], np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-6])
        lp = Loop(p[keep])
        if lp.length >= params.min_loop_length_mm:
            loops.append(lp)
    return loops


def _plane_family_loops(scan: Scan, normal: np.ndarray, offsets: np.ndarray, xdir: np.ndarray,
                        params: SectionParams, cells: FaceCells | None = None) -> list[tuple[Plane, list[Loop]]]:
    """Loops of every plane x . normal = offset (``cells``: see :func:`slice_mesh`)."""
    planes = [Plane.make(normal * off, normal, xdir) for off in offsets]
    out = []
    if scan.is_point_cloud:
        # surface area per point a ~ (2 * nn)^2; a slab of thickness t holds a
        # point per a / t mm of contour
        area = (2.0 * scan.point_spacing) ** 2
        thick = float(np.clip(area / params.cloud_contour_spacing_mm, params.slab_mm, params.max_slab_mm))
        gap = max(params.cluster_mm, params.cluster_spacings * area / thick)
        slabs = slab_points(scan.vertices, normal, offsets, thick)
        for pl, pts in zip(planes, slabs):
            out.append((pl, _order_cloud_loops(pl.to_local(pts), params, gap)))
        return out
    chains = slice_mesh(scan.vertices, scan.faces, normal, offsets, cells)
    for pl, ch in zip(planes, chains.by_plane(len(offsets))):
        out.append((pl, close_chains([(pl.to_local(p), c) for p, c in ch], params)))
    return out


def _label_side(lp: Loop, torso: Loop, kind: str) -> Loop:
    side = "left" if lp.centroid[0] > torso.centroid[0] else "right"
    return Loop(lp.points, lp.bridged, lp.gap_mm, f"{kind}_{side}")


def horizontal_sections(scan: Scan, z_from: float, z_to: float,
                        params: SectionParams = SectionParams()) -> list[Section]:
    """Horizontal sections every ``params.spacing_mm`` from ``z_from`` to ``z_to``.

    The torso loop is the one around the body axis at ``torso_reference``
    of stature (or the plane nearest it), tracked plane to plane: the largest
    loop around the previous torso loop's centroid (the skin, not a cavity
    inside it), else the loop of the nearest centroid; other loops are arms
    above the crotch, legs below.

    Returns:
        One Section per height, ascending.
    """
    if z_to < z_from:
        raise ParameterError(f"section range is empty: {z_from} > {z_to}")
    z = np.arange(z_from, z_to + 1e-9, params.spacing_mm)
    fam = _plane_family_loops(scan, np.array([0.0, 0.0, 1.0]), z, np.array([1.0, 0.0, 0.0]), params)
    labelled: list[list[Loop]] = [list(lps) for _, lps in fam]
    ref = int(np.argmin(np.abs(z - params.torso_reference * scan.stature)))
    nonempty = [i for i, l in enumerate(labelled) if l]
    if nonempty:
        ref = min(nonempty, key=lambda i: abs(i - ref))
        axis = np.zeros(2)
        first = [lp for lp in labelled[ref] if lp.contains(axis)]
        start = max(first, key=lambda lp: lp.area) if first else max(labelled[ref], key=lambda lp: lp.area)
        torso_of: dict[int, Loop] = {ref: start}
        for rng in (range(ref + 1, len(z)), range(ref - 1, -1, -1)):
            prev = start
            for i in rng:
                if not labelled[i]:
                    continue
                inside = [lp for lp in labelled[i] if lp.contains(prev.centroid)]
                if inside:  # the outermost: the skin, not a cavity inside it
                    best = max(inside, key=lambda lp: lp.area)
                else:
                    best = min(labelled[i], key=lambda lp: np.linalg.norm(lp.centroid - prev.centroid) - 1e-6 * lp.area)
                torso_of[i] = best
                prev = best
        for i, lps in enumerate(labelled):
            t = torso_of.get(i)
            if t is None:
                continue
            kind = "leg" if z[i] < scan.crotch_height else "arm"
            labelled[i] = [Loop(lp.points, lp.bridged, lp.gap_mm, "torso") if lp is t
                           else _label_side(lp, t, kind) for lp in lps]
    return [Section(pl, tuple(lps)) for (pl, _), lps in zip(fam, labelled)]


def plane_section(scan: Scan, plane: Plane, params: SectionParams = SectionParams(),
                  cells: FaceCells | None = None) -> Section:
    """Section by one arbitrary plane; the loop around the plane's origin (or
    nearest to it) is labelled "torso" (``cells``: the scan's
    :attr:`Scan.face_cells`, for a scan cut many times; see :func:`slice_mesh`)."""
    n = np.asarray(plane.normal)
    (pl0, loops), = _plane_family_loops(scan, n, np.array([plane.offset]), np.asarray(plane.xdir), params, cells)
    # express in the given plane's own origin
    shift = plane.to_local(pl0.to_world(np.zeros((1, 2))))[0]
    loops = [Loop(lp.points + shift, lp.bridged, lp.gap_mm) for lp in loops]
    if loops:
        # the outermost loop around the origin: the skin, not a cavity inside it (a mouth, a scanner's inner sheet)
        inside = [lp for lp in loops if lp.contains((0.0, 0.0))]
        t = max(inside, key=lambda lp: lp.area) if inside else min(loops, key=lambda lp: np.linalg.norm(lp.centroid))
        loops = [Loop(lp.points, lp.bridged, lp.gap_mm, "torso" if lp is t else "other") for lp in loops]
    return Section(plane, tuple(loops))


def body_sections(scan: Scan, params: SectionParams = SectionParams(),
                  fit: FitParams | None = FitParams()) -> tuple[list[Section], list[SectionCurve]]:
    """Horizontal sections from the crotch to the top of the head, and the
    B-spline fits of their torso loops (pass ``fit=None`` to skip fitting)."""
    secs = horizontal_sections(scan, scan.crotch_height + params.spacing_mm, scan.stature - 0.5, params)
    if fit is None:
        return secs, []
    return secs, [c for c in fit_sections(secs, "torso", fit) if c is not None]
