"""A parametric torso: the fitted torso as control sections at the landmark
levels, interpolated in height, with the scan's own shape between them as a
detail that follows every edit.

Each horizontal section of the torso is ``n_points`` points about its
centroid, at equal steps of the fitted surface's own parameter around the
body (so that point j of every section lies on the same line up the body).
A control section sits at each landmark level (:data:`LEVELS`, between the
hip level, the bottom, and the surface's top, the neck base); between them
the centroid and every point are interpolated in height by a monotone cubic
(PCHIP: an edit at one level changes the shape no further than the
neighbouring levels, and makes no new bulge or hollow), and each row of the
scan's own sections is kept as its difference from that interpolation, in
units of the interpolated section's size (the *detail*), at its fractional
height between two levels.
Edits change the control sections only; the rows follow.  The surface is the
loft of the rows (:func:`surfacing.surface.loft`).

Measured the way scanblock measures: a girth is the tape girth (convex hull
perimeter, :func:`surfacing.hull.hull_perimeters`) of the section, by the
horizontal plane, of a triangle mesh of the lofted surface.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from surfacing import ParameterError
from surfacing.polygons import area_centroid
from surfacing.surface import BSplineSurface, SurfaceParams, loft

#: Landmark levels of the control sections, bottom to top: name -> the
#: measurement giving its height (None: derived, see :func:`level_heights`).
LEVELS = {"hip": "hip_height", "high_hip": None, "waist": "waist_height", "underbust": None,
          "bust": "bust_height", "axilla": "axilla_height", "shoulder": "shoulder_height"}
#: The measurement ID of the girth at each level (others: :meth:`ParametricTorso.girth`).
GIRTHS = {"hip_girth": "hip", "waist_girth": "waist", "bust_girth": "bust", "underbust_girth": "underbust"}
#: The section fits of the torso's surfaces leave this fraction of the measured
#: noise variance (:class:`surfacing.surface.SurfaceParams`; the body surfaces' 0.05
#: smooths the samples' sections 0.1 mm past the round trip's 1.5 mm, docs/torso.md).
NOISE_FACTOR = 0.01
#: Format of the parameter file.
TORSO_SCHEMA = "scanblock.torso/0.1"
#: The torso starts this far below its lowest level (the hip), mm: the dress form's hip cut.
BOTTOM_BELOW_MM = 30.0
#: Levels closer than this are merged (the upper one dropped), mm.
MIN_LEVEL_GAP_MM = 15.0
#: Triangle mesh of the surface for measuring: points around and rows per mm of height.
MESH_AROUND = 360
MESH_ROW_MM = 2.0
#: Rows closer than this fraction of their median spacing are one; knots at least this many spacings apart.
ROW_MIN_GAP = 0.25
KNOTS_PER_ROWS = 2.0
#: Iterations of an edit by measurement (each measures again and corrects).
EDIT_ITERATIONS = 6


@dataclass(frozen=True)
class ParametricTorso:
    """The torso as control sections and detail rows (see the module).

    Attributes:
        levels: level names, bottom to top (the last "top").
        z: (k,) heights of the levels, mm.
        centres: (k, 2) section centroids (x, y) at the levels.
        shapes: (k, m, 2) each level's points about its centroid.
        row_at: (r, 2) each detail row's place: (index of the level below, fraction to the next).
        row_detail: (r, m, 2) each row's points minus the interpolated ones,
            over the interpolated section's RMS radius.
        row_offsets: (r, 2) each row's centroid minus the interpolated one, mm.
        source: what it was made from.
        offsets: {measurement ID: scanblock's measurement of the scan minus
            the torso's own girth}: the torso's sections have the arms cut at
            the armscye planes, the bust girth at the armpit lines (+20 mm on
            the average sample); :meth:`measure` and :meth:`set` speak
            scanblock's measurements.
        surface: lofting parameters.
    """

    levels: tuple[str, ...]
    z: np.ndarray
    centres: np.ndarray
    shapes: np.ndarray
    row_at: np.ndarray
    row_detail: np.ndarray
    row_offsets: np.ndarray
    source: str = ""
    offsets: dict = field(default_factory=dict)
    surface: SurfaceParams = field(default_factory=lambda: SurfaceParams(section_noise_factor=NOISE_FACTOR))

    # --- made from ---------------------------------------------------------------

    @classmethod
    def from_surface(cls, surf: BSplineSurface, heights: dict[str, float], n_points: int = 320,
                     row_mm: float = 2.0, source: str = "") -> ParametricTorso:
        """From a torso surface and the heights of its landmark levels.

        Args:
            surf: a torso surface (:func:`landmarks.body_surfaces`).
            heights: {level: height} of (some of) :data:`LEVELS`; the torso
                starts ``BOTTOM_BELOW_MM`` below the lowest (within the
                surface) and ends at the surface's top; levels outside, or
                within ``MIN_LEVEL_GAP_MM`` of the one below, are left out.
            n_points: points per section.
            row_mm: height between detail rows.
            source: recorded.
        """
        lo, hi = surf.z_range
        first = min((z for n, z in heights.items() if n in LEVELS and z is not None and z > lo), default=lo)
        lv = [("bottom", max(lo, first - BOTTOM_BELOW_MM))]
        for name in LEVELS:
            z = heights.get(name)
            if z is not None and lv[-1][1] + MIN_LEVEL_GAP_MM <= z <= hi - MIN_LEVEL_GAP_MM:
                lv.append((name, float(z)))
        lv.append(("top", hi))
        zk = np.array([z for _, z in lv])
        allz = np.unique(np.concatenate([np.arange(zk[0], zk[-1], row_mm), zk]))
        secs = _sections(surf, allz, n_points)
        cen = np.array([area_centroid(p) for p in secs])
        k_idx = np.searchsorted(allz, zk)
        base = cls(tuple(n for n, _ in lv), zk, cen[k_idx], secs[k_idx] - cen[k_idx][:, None, :],
                   np.zeros((0, 2)), np.zeros((0, n_points, 2)), np.zeros((0, 2)), source)
        at = np.array([base._place(z) for z in allz])
        c_int, q_int = base._interpolated(allz)
        rho = _rms(q_int)
        detail = (secs - cen[:, None, :] - q_int) / rho[:, None, None]
        return replace(base, row_at=at, row_detail=detail, row_offsets=cen - c_int)

    # --- geometry ----------------------------------------------------------------

    @property
    def n_points(self) -> int:
        return self.shapes.shape[1]

    def level_z(self, level: str) -> float:
        """Height of a level (raises ParameterError naming the levels)."""
        if level not in self.levels:
            raise ParameterError(f"no level {level!r}; the levels are " + ", ".join(self.levels))
        return float(self.z[self.levels.index(level)])

    def _place(self, z: float) -> tuple[float, float]:
        k = int(np.clip(np.searchsorted(self.z, z, side="right") - 1, 0, len(self.z) - 2))
        return float(k), float((z - self.z[k]) / (self.z[k + 1] - self.z[k]))

    def _interpolated(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(centres (n, 2), points about them (n, m, 2)) of the control sections interpolated at heights z."""
        from scipy.interpolate import PchipInterpolator

        return PchipInterpolator(self.z, self.centres)(z), PchipInterpolator(self.z, self.shapes)(z)

    def rows(self) -> list[tuple[float, np.ndarray]]:
        """The detail rows as (height, (m, 2) outline points), bottom to top."""
        k = self.row_at[:, 0].astype(int)
        z = self.z[k] + self.row_at[:, 1] * (self.z[k + 1] - self.z[k])
        c, q = self._interpolated(z)
        pts = (c + self.row_offsets)[:, None, :] + q + _rms(q)[:, None, None] * self.row_detail
        # a row at a level's end and the next's start, or two squeezed together by a moved level: one
        gap = ROW_MIN_GAP * float(np.median(np.diff(z))) if len(z) > 1 else 0.0
        keep = np.concatenate([[True], np.diff(z) > gap])
        return [(float(zi), p) for zi, p in zip(z[keep], pts[keep])]

    def to_surface(self) -> BSplineSurface:
        """The lofted B-spline surface (periodic around, clamped in height)."""
        rows = self.rows()
        d = float(np.median(np.diff([z for z, _ in rows])))
        sp = replace(self.surface, v_knot_spacing_mm=max(self.surface.v_knot_spacing_mm, KNOTS_PER_ROWS * d))
        return loft(rows, sp, label="torso")

    def mesh(self, surf: BSplineSurface | None = None) -> tuple[np.ndarray, np.ndarray]:
        """A closed triangle mesh of the surface, capped flat at both ends: (vertices (n, 3), faces (f, 3))."""
        surf = self.to_surface() if surf is None else surf
        nv = int(max(8, (surf.z_range[1] - surf.z_range[0]) / MESH_ROW_MM))
        g = surf.grid(np.arange(MESH_AROUND) / MESH_AROUND, np.linspace(0.0, 1.0, nv))
        v = g.reshape(-1, 3)
        i = np.arange(nv - 1)[:, None] * MESH_AROUND
        j = np.arange(MESH_AROUND)[None, :]
        a, b = i + j, i + (j + 1) % MESH_AROUND
        f = np.concatenate([np.stack([a, b, b + MESH_AROUND], -1).reshape(-1, 3),
                            np.stack([a, b + MESH_AROUND, a + MESH_AROUND], -1).reshape(-1, 3)])
        caps = [len(v), len(v) + 1]
        v = np.vstack([v, g[0].mean(axis=0), g[-1].mean(axis=0)])
        bot = np.stack([np.full(MESH_AROUND, caps[0]), (j[0] + 1) % MESH_AROUND, j[0]], -1)
        top = (nv - 1) * MESH_AROUND
        tp = np.stack([np.full(MESH_AROUND, caps[1]), top + j[0], top + (j[0] + 1) % MESH_AROUND], -1)
        return v, np.vstack([f, bot, tp])

    # --- measured ----------------------------------------------------------------

    def girths(self, heights, surf: BSplineSurface | None = None) -> np.ndarray:
        """Tape girths (mm) of the horizontal sections at ``heights``, of a mesh of the surface."""
        from surfacing.hull import hull_perimeters
        from surfacing.slicing import slice_mesh

        v, f = self.mesh(surf)
        z = np.atleast_1d(np.asarray(heights, dtype=float))
        order = np.argsort(z)
        chains = slice_mesh(v, f, np.array([0.0, 0.0, 1.0]), z[order]).by_plane(len(z))
        out = np.empty(len(z))
        for k, ch in zip(order, chains):
            pts = [p[:, :2] for p, _ in ch]
            if not pts:
                raise ParameterError(f"the torso has no section at {z[k]:.0f} mm")
            out[k] = hull_perimeters([np.vstack(pts)])[0]
        return out

    def girth(self, level: str) -> float:
        """Tape girth at a level (mm)."""
        return float(self.girths([self.level_z(level)])[0])

    def measure(self) -> dict[str, float]:
        """{measurement ID: value} of :data:`GIRTHS` (the girths plus :attr:`offsets`)
        and the levels' heights (``LEVEL_height``)."""
        names = [m for m, lv in GIRTHS.items() if lv in self.levels]
        g = self.girths([self.level_z(GIRTHS[m]) for m in names])
        out = {m: float(x) + self.offsets.get(m, 0.0) for m, x in zip(names, g)}
        out.update({f"{lv}_height": float(z) for lv, z in zip(self.levels, self.z) if lv in LEVELS})
        return out

    # --- edits ---------------------------------------------------------------------

    def scaled(self, level: str, sx: float, sy: float | None = None) -> ParametricTorso:
        """The section at a level scaled about its centroid: across (x) by
        ``sx``, front to back (y) by ``sy`` (default ``sx``)."""
        sy = sx if sy is None else sy
        if not (sx > 0 and sy > 0):
            raise ParameterError("a section's scale must be positive")
        self.level_z(level)
        q = self.shapes.copy()
        q[self.levels.index(level)] *= (sx, sy)
        return replace(self, shapes=q)

    def set_girth(self, level: str, girth_mm: float, tol_mm: float = 0.01) -> ParametricTorso:
        """The torso whose tape girth at ``level``, measured again, is ``girth_mm``
        (the section scaled about its centroid; secant steps)."""
        if not girth_mm > 0:
            raise ParameterError(f"a girth must be positive, got {girth_mm}")
        cur, t = self.girth(level), self
        for _ in range(EDIT_ITERATIONS):
            if abs(cur - girth_mm) <= tol_mm:
                return t
            t = t.scaled(level, girth_mm / cur)
            cur = t.girth(level)
        if abs(cur - girth_mm) > 0.1:
            raise ParameterError(f"the {level} girth reached {cur:.2f} mm, not {girth_mm:.2f}")
        return t

    def set(self, measurement: str, value: float) -> ParametricTorso:
        """An edit by measurement: a girth of :data:`GIRTHS` or a level's height (``LEVEL_height``)."""
        if measurement in GIRTHS:
            return self.set_girth(GIRTHS[measurement], value - self.offsets.get(measurement, 0.0))
        if measurement.endswith("_height") and measurement[:-7] in self.levels:
            lv = measurement[:-7]
            return self.moved(lv, value - self.level_z(lv))
        raise ParameterError(f"cannot set {measurement!r}: one of " + ", ".join(
            [*GIRTHS, *(f"{lv}_height" for lv in self.levels if lv in LEVELS)]))

    def scale(self, measurement: str, factor: float) -> ParametricTorso:
        """``set(measurement, factor * its value now)``."""
        return self.set(measurement, factor * self.measure()[measurement])

    def moved(self, level: str, dz_mm: float, keep_girth: bool = True) -> ParametricTorso:
        """The level (and the shape about it) moved up by ``dz_mm`` (down if
        negative); with ``keep_girth``, its girth measured again is kept (the
        rows about it stretch, which changes it by up to a millimetre)."""
        self.level_z(level)
        k = self.levels.index(level)
        if k == 0:
            raise ParameterError(f"cannot move {level!r}: the hip cut follows the hip level")
        z = self.z.copy()
        z[k] += dz_mm
        if not (z[k - 1] + MIN_LEVEL_GAP_MM <= z[k] <= (z[k + 1] if k + 1 < len(z) else np.inf) - MIN_LEVEL_GAP_MM):
            raise ParameterError(f"the {level} level would pass a neighbouring level")
        out = replace(self, z=z)
        return out.set_girth(level, self.girth(level)) if keep_girth else out

    def leaned(self, degrees: float, above: str = "waist") -> ParametricTorso:
        """The torso above a level leaned forward (positive) or back by an angle
        (the upper-body slope), the sections shifted, not turned."""
        z0 = self.level_z(above)
        c = self.centres.copy()
        up = self.z > z0
        c[up, 1] -= (self.z[up] - z0) * np.tan(np.radians(degrees))  # forward is -y
        return replace(self, centres=c)

    def blended(self, other: ParametricTorso, t: float) -> ParametricTorso:
        """``(1 - t)`` of this torso and ``t`` of another with the same levels and angles."""
        if self.levels != other.levels or self.n_points != other.n_points:
            raise ParameterError("torsos to blend need the same levels and points per section")
        from scipy.interpolate import interp1d

        def at(tt: ParametricTorso, where: np.ndarray, what: np.ndarray) -> np.ndarray:
            key = tt.row_at[:, 0] + tt.row_at[:, 1]
            return interp1d(key, what, axis=0, bounds_error=False, fill_value=(what[0], what[-1]))(where)

        key = self.row_at[:, 0] + self.row_at[:, 1]
        mix = lambda a, b: (1 - t) * a + t * b  # noqa: E731
        return replace(self, z=mix(self.z, other.z), centres=mix(self.centres, other.centres),
                       shapes=mix(self.shapes, other.shapes),
                       row_detail=mix(self.row_detail, at(other, key, other.row_detail)),
                       row_offsets=mix(self.row_offsets, at(other, key, other.row_offsets)),
                       source=f"blend {1 - t:g} {self.source} + {t:g} {other.source}",
                       offsets={k: mix(v, other.offsets[k]) for k, v in self.offsets.items() if k in other.offsets})

    # --- saved ---------------------------------------------------------------------

    def to_dict(self) -> dict:
        """JSON-ready parameters (mm, 0.01 mm)."""
        r = lambda a, d=2: np.round(np.asarray(a, dtype=float), d).tolist()  # noqa: E731
        return {"schema": TORSO_SCHEMA, "source": self.source, "levels": list(self.levels), "z": r(self.z),
                "centres": r(self.centres), "shapes": r(self.shapes), "row_at": r(self.row_at, 6),
                "row_detail": r(self.row_detail, 4), "row_offsets": r(self.row_offsets),
                "offsets": {k: round(float(v), 3) for k, v in self.offsets.items()}}

    @classmethod
    def from_dict(cls, d: dict) -> ParametricTorso:
        """From :meth:`to_dict` (raises ParameterError on another schema)."""
        if d.get("schema") != TORSO_SCHEMA:
            raise ParameterError(f"not a scanblock torso file (schema {d.get('schema')!r}, expected {TORSO_SCHEMA})")
        a = lambda k: np.asarray(d[k], dtype=float)  # noqa: E731
        return cls(tuple(d["levels"]), a("z"), a("centres"), a("shapes"), a("row_at"), a("row_detail"),
                   a("row_offsets"), d.get("source", ""), dict(d.get("offsets", {})))

    def save(self, path: str | Path) -> None:  # noqa: D102 -- the parameters as JSON (:meth:`to_dict`)
        Path(path).write_text(json.dumps(self.to_dict()), encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path) -> ParametricTorso:
        return cls.from_dict(json.loads(Path(path).read_text(encoding="utf-8")))


def _rms(q: np.ndarray) -> np.ndarray:
    """RMS radius of each section's points about its centroid: (n, m, 2) -> (n,)."""
    return np.sqrt((q ** 2).sum(axis=2).mean(axis=1))


def _sections(surf: BSplineSurface, z: np.ndarray, n: int) -> np.ndarray:
    """The surface's horizontal sections at heights z, each ``n`` points at
    equal steps of its parameter around: (len(z), n, 2) (the height found
    per point by the surface's own heights, which rise with v)."""
    u = np.arange(n) / n
    g = surf.grid(u, np.linspace(0.0, 1.0, 4001))  # (nv, n, 3)
    z = np.asarray(z, dtype=float)
    out = np.empty((len(z), n, 2))
    for i in range(n):
        col = g[:, i]
        zc = np.maximum.accumulate(col[:, 2])
        out[:, i, 0] = np.interp(z, zc, col[:, 0])
        out[:, i, 1] = np.interp(z, zc, col[:, 1])
    return out
