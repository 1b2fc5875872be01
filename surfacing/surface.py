"""B-spline surfaces of the body lofted from its horizontal section curves.

Every section between two heights is fitted as a periodic cubic B-spline with
the same number of control points on the same uniform knots, its parameter
starting at the same seam (the back, +y from the section's centroid); the
control points of all sections are then fitted along the height by one
clamped cubic least-squares spline on shared knots.  The result is a
tensor-product surface S(u, v), periodic in u (around the body), clamped in v
(v = 0 at the lowest section, 1 at the highest), whose every horizontal
section lofts cleanly.  Parts of the scan beyond given cut planes (the arms,
cut at the armscye) are removed first; the openings they leave are bridged by
the section loops like any other hole.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from scipy.interpolate import BSpline

from .errors import ParameterError
from .cleaning import compact
from .fitting import FitParams, clamped_knots, periodic_knots
from .periodic import fit_periodic_many
from .params import Params, param
from .planes import Plane
from .scan import Scan
from .sections import SectionParams, horizontal_sections


#: A surface needs at least this many sections.
MIN_SECTIONS = 6
#: Deviation grid: surface samples per u control point (at least
#: ``DEVIATION_MIN_AROUND``) and one row per this many mm of height.
DEVIATION_SAMPLES_PER_CTRL = 8
DEVIATION_MIN_AROUND = 360
DEVIATION_ROW_MM = 2.0
#: Spacing of the sections that tell a surface's own scan points (mm).
OWN_POINTS_SPACING_MM = 1.0
#: How far beyond its height range the scan is kept for a surface's sections (mm):
#: only the faces reaching into the range and this band are sectioned.
RANGE_BAND_MM = 20.0


@dataclass(frozen=True)
class SurfaceParams(Params):
    """Parameters of a lofted surface.

    Attributes:
        u_ctrl: control points around the body, shared by every section.
        section_spacing_mm: distance between the lofted sections, mm.
        v_knot_spacing_mm: height of one knot span along the body, mm.
        margin_mm: sections start and stop this far inside the height range, mm.
        section_noise_factor: the noise variance the surface's section fits
            may leave, as a fraction of the measured one (``FitParams.noise_factor``).
        own_points_mm: the deviation is measured on the scan points within
            this distance of a torso loop (of sections 1 mm apart), mm.
    """

    u_ctrl: int = param(160, ge=8, le=1000)
    section_spacing_mm: float = param(2.0, ge=0.1, le=100.0)
    v_knot_spacing_mm: float = param(4.0, gt=0.0, le=500.0)
    margin_mm: float = param(2.0, ge=0.0, le=200.0)
    section_noise_factor: float = param(0.05, gt=0.0, le=10.0)
    own_points_mm: float = param(5.0, gt=0.0, le=100.0)


@dataclass(frozen=True, eq=False)
class BSplineSurface:
    """A cubic tensor-product B-spline surface, periodic in u, clamped in v.

    Attributes:
        ctrl: (nv, nu, 3) control points; u periodic (no repeated points).
        v_knots: clamped knot vector in v (length nv + 4).
        z_range: heights of v = 0 and v = 1 (mm), for reference.
        label: a name ("torso", "neck").
    """

    ctrl: np.ndarray
    v_knots: np.ndarray
    z_range: tuple[float, float] = (0.0, 0.0)
    label: str = ""
    bridged_sections: int = 0
    deviation: dict = field(default_factory=dict)

    @property
    def u_knots(self) -> np.ndarray:
        """Extended uniform periodic knot vector in u."""
        return periodic_knots(self.ctrl.shape[1])

    def _basis(self, u: np.ndarray, v: np.ndarray) -> tuple:
        nu = self.ctrl.shape[1]
        bu = BSpline.design_matrix(np.mod(u, 1.0), self.u_knots, 3, extrapolate=True).toarray()
        bv = BSpline.design_matrix(np.clip(v, 0.0, 1.0), self.v_knots, 3).toarray()
        idx = (np.arange(nu + 3) - 3) % nu
        return bu, bv, idx

    def grid(self, u, v) -> np.ndarray:
        """Points on the grid u x v: (len(v), len(u), 3)."""
        u, v = np.atleast_1d(np.asarray(u, float)), np.atleast_1d(np.asarray(v, float))
        bu, bv, idx = self._basis(u, v)
        wrapped = self.ctrl[:, idx, :]  # (nv, nu + 3, 3)
        rows = (bv @ wrapped.reshape(len(wrapped), -1)).reshape(len(v), -1, 3)  # (a, nu + 3, 3)
        return np.matmul(rows.transpose(0, 2, 1), bu.T).transpose(0, 2, 1)

    def __call__(self, u, v) -> np.ndarray:
        """Points at paired parameters (u[i], v[i])."""
        u, v = np.atleast_1d(np.asarray(u, float)), np.atleast_1d(np.asarray(v, float))
        bu, bv, idx = self._basis(u, v)
        wrapped = self.ctrl[:, idx, :]
        rows = (bv @ wrapped.reshape(len(wrapped), -1)).reshape(len(v), -1, 3)
        return np.einsum("nic,ni->nc", rows, bu)

    def measure_deviation(self, points: np.ndarray, own_mm: float | None = None) -> dict:
        """Distance from points to the surface (mm): mean, p95, max and count,
        by the nearest of a dense grid of surface points refined by one
        projection on the local tangent plane.  With ``own_mm``, only points
        that close count (the surface's own points, not an arm beside it)."""
        from scipy.spatial import cKDTree

        pts = np.asarray(points, dtype=float)
        nu = int(max(self.ctrl.shape[1] * DEVIATION_SAMPLES_PER_CTRL, DEVIATION_MIN_AROUND))
        h = self.z_range[1] - self.z_range[0]
        nv = int(max(8, abs(h) / DEVIATION_ROW_MM))
        uu, vv = np.arange(nu) / nu, np.linspace(0.0, 1.0, nv)
        g = self.grid(uu, vv)
        flat = g.reshape(-1, 3)
        _, k = cKDTree(flat).query(pts)
        iv, iu = np.divmod(k, nu)
        # local tangent plane from the neighbouring grid points
        du = g[iv, (iu + 1) % nu] - g[iv, (iu - 1) % nu]
        dv = g[np.minimum(iv + 1, nv - 1), iu] - g[np.maximum(iv - 1, 0), iu]
        n = np.cross(du, dv)
        nn = np.linalg.norm(n, axis=1)
        n = n / np.where(nn > 0, nn, 1.0)[:, None]
        d_plane = np.abs(np.einsum("ij,ij->i", pts - flat[k], n))
        d_point = np.linalg.norm(pts - flat[k], axis=1)
        d = np.where(nn > 0, np.minimum(d_plane, d_point), d_point)
        n_all = len(d)
        if own_mm is not None:
            d = d[d <= own_mm]
        if not len(d):
            return {"n": 0, "of": n_all}
        return {"n": int(len(d)), "of": int(n_all), "mean_mm": float(d.mean()),
                "p95_mm": float(np.percentile(d, 95)), "max_mm": float(d.max())}


def loft(loops: list[tuple[float, np.ndarray]], params: SurfaceParams = SurfaceParams(),
         fit: FitParams = FitParams(), label: str = "") -> BSplineSurface:
    """Loft horizontal loops into a surface.

    Args:
        loops: (height, (N, 2) ordered loop points in world x, y), bottom to top.
        params: surface parameters; fit: section fit parameters (its knot
            count is replaced by ``params.u_ctrl``, its seam by +y).

    Returns:
        The surface (v = 0 at the first loop).
    """
    from scipy.interpolate import make_lsq_spline


    if len(loops) < MIN_SECTIONS:
        raise ParameterError(f"a surface needs at least {MIN_SECTIONS} sections")
    k = params.u_ctrl
    fp = replace(fit, min_knots=k, max_knots=k, seam_direction=(0.0, 1.0),
                 noise_factor=fit.noise_factor * params.section_noise_factor)
    zs = np.array([z for z, _ in loops])
    ctrl = np.array([f.ctrl for f in fit_periodic_many([p for _, p in loops], fp)])  # (ns, k, 2)
    v = (zs - zs[0]) / (zs[-1] - zs[0])
    spans = int(max(1, round((zs[-1] - zs[0]) / params.v_knot_spacing_mm)))
    spans = min(spans, len(loops) - 3)
    tv = clamped_knots(spans)
    y = ctrl.reshape(len(loops), -1)
    sp = make_lsq_spline(v, y, tv, k=3)
    cv = sp.c.reshape(len(tv) - 4, k, 2)
    # heights: one value per control row (the sections are horizontal)
    zrow = make_lsq_spline(v, zs, tv, k=3).c
    ctrl3 = np.concatenate([cv, np.repeat(zrow[:, None, None], k, axis=1)], axis=2)
    return BSplineSurface(ctrl3, tv, (float(zs[0]), float(zs[-1])), label)


def _in_range(scan: Scan, z_lo: float, z_hi: float) -> np.ndarray:
    """(n,) bool: the vertices of every face (every point, for a cloud) that reaches
    between two heights, so the sections between them are those of the whole scan."""
    z = scan.vertices[:, 2]
    if scan.faces is None:
        return (z >= z_lo) & (z <= z_hi)
    fz = z[scan.faces]
    hit = (fz.max(axis=1) >= z_lo) & (fz.min(axis=1) <= z_hi)
    keep = np.zeros(len(z), dtype=bool)
    keep[scan.faces[hit].ravel()] = True
    return keep


def cut_part(scan: Scan, z_lo: float, z_hi: float, cut_planes: tuple[Plane, ...] = (),
             cut_from_z: float = -np.inf) -> Scan:
    """The part of the scan a surface between two heights is made of: the faces
    reaching between them, less what lies on the positive side of each cut plane
    above ``cut_from_z`` (the arms at the armscye)."""
    v = scan.vertices
    keep = _in_range(scan, z_lo - RANGE_BAND_MM, z_hi + RANGE_BAND_MM)
    for pl in cut_planes:
        keep &= ((v - np.asarray(pl.origin)) @ np.asarray(pl.normal) <= 0.0) | (v[:, 2] <= cut_from_z)
    if keep.all():
        return scan
    if scan.faces is not None:
        v2, f2, cr = compact(v, scan.faces, keep, scan.face_cross)
        return replace(scan, vertices=v2, faces=f2, face_cross=cr)
    return replace(scan, vertices=v[keep])


def surface_between(scan: Scan, z_lo: float, z_hi: float, cut_planes: tuple[Plane, ...] = (),
                    params: SurfaceParams = SurfaceParams(), sections: SectionParams = SectionParams(),
                    fit: FitParams = FitParams(), label: str = "torso",
                    cut_from_z: float = -np.inf) -> BSplineSurface:
    """The surface of the scan's torso loop between two heights.

    Args:
        scan: the canonical scan.
        z_lo, z_hi: the height range.
        cut_planes: the scan on the positive side of each plane (normal side)
            and above ``cut_from_z`` is removed first (the arms at the armscye).
        params, sections, fit: surface, section and curve-fit parameters.
        label: the surface's name.

    Returns:
        The surface, with its deviation from the scan points it covers.
    """

    if not z_hi - z_lo > MIN_SECTIONS * params.section_spacing_mm:
        raise ParameterError(f"the {label} surface range {z_lo:.0f}-{z_hi:.0f} mm is too short")
    part = cut_part(scan, z_lo, z_hi, cut_planes, cut_from_z)
    z0, z1 = z_lo + params.margin_mm, z_hi - params.margin_mm
    every = params.section_spacing_mm / OWN_POINTS_SPACING_MM
    shared = abs(every - round(every)) < 1e-9  # the lofted heights are among the own points' sections
    if shared:
        fine = horizontal_sections(part, z0, z1, replace(sections, spacing_mm=OWN_POINTS_SPACING_MM))
        secs = fine[::int(round(every))]
    else:
        secs = horizontal_sections(part, z0, z1, replace(sections, spacing_mm=params.section_spacing_mm))
    loops, bridged = [], 0
    for sec in secs:
        t = sec.torso
        if t is not None:
            loops.append((float(sec.plane.origin[2]), t.points))
            bridged += int(t.bridged)
    surf = loft(loops, params, fit, label)
    if shared:
        own = _near_loops(part, [s for s in fine if surf.z_range[0] <= s.plane.origin[2] <= surf.z_range[1]],
                          *surf.z_range, params.own_points_mm)
    else:
        own = own_points(part, *surf.z_range, sections, params.own_points_mm)
    return replace(surf, bridged_sections=bridged, deviation=surf.measure_deviation(own))


def own_points(scan: Scan, z_lo: float, z_hi: float, sections: SectionParams = SectionParams(),
               reach_mm: float = 5.0) -> np.ndarray:
    """The scan points of the torso between two heights: those within
    ``reach_mm`` of a torso loop of sections ``OWN_POINTS_SPACING_MM`` apart (an arm or a hand beside
    the torso is further from every torso loop).  Independent of any fit."""
    secs = horizontal_sections(scan, z_lo, z_hi, replace(sections, spacing_mm=OWN_POINTS_SPACING_MM))
    return _near_loops(scan, secs, z_lo, z_hi, reach_mm)


def _near_loops(scan: Scan, secs: list, z_lo: float, z_hi: float, reach_mm: float) -> np.ndarray:
    """The scan points between two heights within ``reach_mm`` of a torso loop of ``secs``."""
    from scipy.spatial import cKDTree

    loops = [np.column_stack([s.torso.points, np.full(len(s.torso.points), s.plane.origin[2])])
             for s in secs if s.torso is not None]
    v = scan.vertices
    cand = v[(v[:, 2] >= z_lo) & (v[:, 2] <= z_hi)]
    if not loops or not len(cand):
        return cand[:0]
    # bounded: an unbounded nearest-neighbour query over dense, nearly planar loops
    # is very slow for the arm points far from every loop (19 s for 220k points at 778k vertices)
    d, _ = cKDTree(np.vstack(loops)).query(cand, distance_upper_bound=np.nextafter(reach_mm, np.inf))
    return cand[d <= reach_mm]
