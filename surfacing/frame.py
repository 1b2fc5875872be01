"""Units and body frame: from the scan's own frame to the canonical frame.

Canonical frame (see DEVELOPERS.md): millimetres, Z up, floor at z = 0, the
subject facing -Y, the subject's left at +X.  The map from the scan's frame is
``p_canonical = scale * R @ p_scan + t`` with a proper rotation R; it is stored
exactly so that every result can be carried back onto the original scan.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import NotAPersonError, ParameterError
from .params import Params, param, span

#: Millimetres per unit of every unit name accepted.
UNIT_SCALE = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class FrameParams(Params):
    """Tunable numbers of units and frame detection.

    Attributes:
        stature_range_mm: (from, to) plausible adult stature, mm; used to
            detect units and to reject geometry that is not a person.
        detect_units: unit names tried, in order, when the units are not given.
        torso_band: (from, to) fractions of stature bounding the band whose
            horizontal principal axes fix the yaw and whose centroid becomes x = y = 0.
        feet_band: (from, to) fractions of stature holding the feet.
        shin_band: (from, to) fractions of stature holding the lower legs.
        min_aspect: stature over the body's typical width (the median over
            height bands of the horizontal extent, so arms held out do not
            count) below which the geometry is no standing person.
        end_band: fraction of the height axis at each end whose horizontal
            spread tells the feet (wide: two feet) from the head top (a small cap).
        end_spread_ratio: the feet end's spread must exceed the other end's by
            this factor to decide the up direction; else the area centroid decides.
        sole_band, sole_cell_mm: the soles are the lowest point of each
            ``sole_cell_mm`` cell of the footprint of the bottom ``sole_band``
            of stature (:func:`sole_tilt_deg`).
        sole_fit_rounds, sole_fit_percentile: the sole plane is refitted this
            many times to the cells whose residual is at or below this
            percentile, so toes and insteps curving up do not tilt it.
        max_sole_tilt_deg: soles lying in a plane tilted more than this from
            the floor warn that the scan may not stand upright (the up axis is
            one of the scan's axes; a tilted body moves every landmark).
        head_end_max_spread: the canonical body's top ``end_band`` may spread at
            most this fraction of its bottom one's (points weighing equally):
            wider, the head is at the bottom (an upside-down body, as a wrong
            ``--up`` gives).
        width_bands: height bands over which the median width is taken.
        max_leg_depth: the body's depth front to back, in any band of
            ``end_band`` between the feet and ``leg_depth_top`` of its height,
            at most this fraction of stature: deeper, the thighs lie
            horizontal (seated).
        leg_depth_top: see ``max_leg_depth`` (fraction of the height).
        leg_bands: fractions of stature where two separate legs are looked for.
        leg_gap_mm: width of the empty strip between the legs that proves two legs, mm.
        leg_slab: half-thickness of the slab searched, as a fraction of stature.
        leg_centre: the strip must lie within this fraction of the body width
            of the mid-sagittal plane.
    """

    stature_range_mm: tuple[float, float] = span((1200.0, 2200.0), gt=0.0, le=5000.0)
    detect_units: tuple[str, ...] = param(("mm", "cm", "m"), choices=tuple(UNIT_SCALE), min_length=1, distinct=True)
    torso_band: tuple[float, float] = span((0.55, 0.75), ge=0.0, le=1.0)
    feet_band: tuple[float, float] = span((0.0, 0.03), ge=0.0, le=1.0)
    shin_band: tuple[float, float] = span((0.08, 0.14), ge=0.0, le=1.0)
    min_aspect: float = param(1.5, gt=0.0, le=20.0)
    end_band: float = param(0.04, gt=0.0, le=0.2)
    end_spread_ratio: float = param(1.5, ge=1.0, le=10.0)
    head_end_max_spread: float = param(1.0, gt=0.0, le=10.0)
    sole_band: float = param(0.04, gt=0.0, le=0.2)
    sole_cell_mm: float = param(10.0, gt=0.0, le=100.0)
    sole_fit_rounds: int = param(5, ge=1, le=50)
    sole_fit_percentile: float = param(60.0, gt=0.0, le=100.0)
    max_sole_tilt_deg: float = param(7.0, gt=0.0, le=45.0)
    width_bands: int = param(20, ge=3, le=200)
    max_leg_depth: float = param(0.35, gt=0.0, le=5.0)
    leg_depth_top: float = param(0.5, gt=0.0, le=1.0)
    leg_bands: tuple[float, ...] = param((0.12, 0.2, 0.28), ge=0.0, le=1.0, min_length=1)
    leg_gap_mm: float = param(6.0, ge=0.0, le=500.0)
    leg_slab: float = param(0.02, gt=0.0, le=0.5)
    leg_centre: float = param(0.15, gt=0.0, le=1.0)


@dataclass(frozen=True)
class Frame:
    """Similarity transform from the scan's frame to the canonical frame.

    Attributes:
        units: the scan's length unit.
        up: the scan axis that points up, e.g. "+z" or "-y".
        facing: the scan direction the subject faces (unit 3-vector, scan frame).
        rotation: 3x3 proper rotation (row-major nested tuples).
        scale: millimetres per scan unit.
        translation: canonical-frame offset in mm.
    """

    units: str
    up: str
    facing: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...]
    scale: float
    translation: tuple[float, float, float]

    @property
    def matrix(self) -> np.ndarray:
        """4x4 homogeneous matrix: scan coordinates -> canonical mm."""
        m = np.eye(4)
        m[:3, :3] = self.scale * np.asarray(self.rotation)
        m[:3, 3] = self.translation
        return m

    def to_canonical(self, points: np.ndarray) -> np.ndarray:
        """Map (N, 3) scan-frame points to canonical mm."""
        return self.scale * apply_linear(points, np.asarray(self.rotation)) + np.asarray(self.translation)

    def to_scan(self, points: np.ndarray) -> np.ndarray:
        """Map (N, 3) canonical points back to the scan's frame and units."""
        d = (np.asarray(points, dtype=float) - np.asarray(self.translation)) / self.scale
        return apply_linear(d, np.asarray(self.rotation).T)

    def vector_to_scan(self, vectors: np.ndarray) -> np.ndarray:
        """Map canonical direction vectors to the scan frame (no translation)."""
        return np.asarray(vectors, dtype=float) @ np.asarray(self.rotation)

    def to_dict(self) -> dict:
        """JSON-ready description, including the 4x4 matrix and its inverse."""
        return {
            "units": self.units,
            "up": self.up,
            "facing": list(self.facing),
            "scale_mm_per_unit": self.scale,
            "scan_to_canonical": self.matrix.tolist(),
            "canonical_to_scan": np.linalg.inv(self.matrix).tolist(),
        }


def apply_linear(points: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``points @ m.T`` for (N, 3) points and a 3x3 matrix, via the transposed
    product (BLAS is slow on tall, skinny matrices)."""
    return (np.asarray(m, dtype=float) @ np.asarray(points, dtype=float).T).T


def face_cross(vertices: np.ndarray, faces: np.ndarray, chunk: int = 500_000) -> np.ndarray:
    """(m, 3) unnormalised face normals (twice the area vector) of a triangle mesh,
    ``chunk`` faces at a time (the work arrays stay small at millions of faces)."""
    out = np.empty((len(faces), 3), dtype=np.result_type(vertices.dtype, np.float64))
    for i in range(0, len(faces), chunk):
        f = faces[i:i + chunk]
        a = vertices[f[:, 0]]
        e1 = vertices[f[:, 1]] - a
        e2 = vertices[f[:, 2]] - a
        o = out[i:i + chunk]
        o[:, 0] = e1[:, 1] * e2[:, 2] - e1[:, 2] * e2[:, 1]
        o[:, 1] = e1[:, 2] * e2[:, 0] - e1[:, 0] * e2[:, 2]
        o[:, 2] = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    return out


def parse_axis(text: str) -> np.ndarray:
    """Parse an axis name such as "z", "+y", "-x" into a unit vector."""
    t = str(text).strip().lower()
    sign = -1.0 if t.startswith("-") else 1.0
    t = t.lstrip("+-")
    if t not in _AXES:
        raise ParameterError(f"axis must be one of x, y, z with optional sign, got {text!r}")
    v = np.zeros(3)
    v[_AXES[t]] = sign
    return v


def _axis_name(v: np.ndarray) -> str:
    i = int(np.argmax(np.abs(v)))
    return ("+" if v[i] > 0 else "-") + "xyz"[i]


def _weights(vertices: np.ndarray, faces: np.ndarray | None,
             cross: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Sample points and weights for area-weighted statistics."""
    if faces is None or len(faces) == 0:
        return vertices, np.ones(len(vertices))
    if cross is None:
        cross = face_cross(vertices, faces)
    area = 0.5 * np.sqrt(np.einsum("ij,ij->i", cross, cross))
    cen = (vertices[faces[:, 0]] + vertices[faces[:, 1]] + vertices[faces[:, 2]]) / 3.0
    return cen, area


def end_spread(pts: np.ndarray, w: np.ndarray, axis: int, lo: float, hi: float) -> float:
    """Weighted RMS distance across ``axis`` from the centroid of the points
    whose ``axis`` coordinate lies in [lo, hi] (0 where there are none)."""
    sel = (pts[:, axis] >= lo) & (pts[:, axis] <= hi)
    if sel.sum() < 3:
        return 0.0
    q = np.delete(pts[sel], axis, axis=1)
    ws = w[sel]
    d = q - np.average(q, axis=0, weights=ws)
    return float(np.sqrt(np.average((d * d).sum(axis=1), weights=ws)))


def _up_sign(pts: np.ndarray, w: np.ndarray, axis: int, params: FrameParams) -> float:
    """+1 if the person's head is at the high end of ``axis``, else -1.

    The feet end is wide (two feet, toes forward) and the head end a small
    cap; where the two ends' spreads do not differ by ``end_spread_ratio``,
    the surface-area centroid decides (above mid-height: torso, arms and head
    above, only the legs below).
    """
    lo, hi = float(pts[:, axis].min()), float(pts[:, axis].max())
    band = params.end_band * (hi - lo)
    bottom = end_spread(pts, w, axis, lo, lo + band)
    top = end_spread(pts, w, axis, hi - band, hi)
    if bottom > params.end_spread_ratio * top:
        return 1.0
    if top > params.end_spread_ratio * bottom:
        return -1.0
    c = np.average(pts[:, axis], weights=w)
    return 1.0 if c >= 0.5 * (lo + hi) else -1.0


def _rotation_to_z(up: np.ndarray) -> np.ndarray:
    """The proper axis-permutation rotation taking unit axis ``up`` to +Z."""
    i = int(np.argmax(np.abs(up)))
    s = float(np.sign(up[i]))
    if i == 2:
        return np.diag([1.0, s, s])  # +z: identity; -z: half turn about x
    if i == 1:  # quarter turn about x
        return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -s], [0.0, s, 0.0]])
    return np.array([[0.0, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, 0.0]])  # about y


def resolve_units(extent: float, units: str | None, params: FrameParams) -> str:
    """Pick the scan units: the given ones, or those giving an adult stature."""
    lo, hi = params.stature_range_mm
    if units is not None:
        u = units.lower()
        if u not in UNIT_SCALE:
            raise ParameterError(f"units must be one of {', '.join(UNIT_SCALE)}, got {units!r}")
        return u
    for u in params.detect_units:
        if lo <= extent * UNIT_SCALE[u] <= hi:
            return u
    raise NotAPersonError(
        f"not a standing person: the height {extent:.4g} (scan units) is no adult stature "
        f"({lo:.0f}-{hi:.0f} mm) in {', '.join(params.detect_units)}; pass --units if it is"
    )


def detect_frame(
    vertices: np.ndarray,
    faces: np.ndarray | None = None,
    units: str | None = None,
    up: str | None = None,
    facing: str | None = None,
    params: FrameParams = FrameParams(),
    cross: np.ndarray | None = None,
) -> Frame:
    """Find units, up axis and facing direction of a scan of a standing person.

    Args:
        vertices: (N, 3) scan-frame points.
        faces: triangles, or None for a point cloud (then points weigh equally).
        units, up, facing: explicit overrides ("mm"/"cm"/"m"/"in"; "+z", "-y"...).
        params: detection thresholds.
        cross: precomputed :func:`face_cross` of the mesh (optional).

    Returns:
        The frame; ``frame.to_canonical(vertices)`` gives the canonical body.

    Raises:
        ParameterError, NotAPersonError.
    """
    pts, w = _weights(vertices, faces, cross)
    if up is not None:
        up_v = parse_axis(up)
    else:
        ext = np.ptp(vertices, axis=0)
        i = int(np.argmax(ext))
        up_v = np.zeros(3)
        up_v[i] = _up_sign(pts, w, i, params)
    height_axis = int(np.argmax(np.abs(up_v)))
    extent = float(np.ptp(vertices[:, height_axis]))
    u = resolve_units(extent, units, params)
    scale = UNIT_SCALE[u]
    r0 = _rotation_to_z(up_v)
    p = scale * apply_linear(pts, r0)
    v = scale * apply_linear(vertices, r0)
    zmin = float(v[:, 2].min())
    stature = float(v[:, 2].max()) - zmin
    rel = (p[:, 2] - zmin) / stature

    band = (rel >= params.torso_band[0]) & (rel <= params.torso_band[1])
    if band.sum() < 3:
        raise NotAPersonError("not a standing person: no torso found at mid height")
    bw = w[band]
    bxy = p[band, :2]
    centre = np.average(bxy, axis=0, weights=bw)

    if facing is not None:
        f_scan = parse_axis(facing)
        f = f_scan @ r0.T
        if abs(f[2]) > 0.5:
            raise ParameterError("the facing direction cannot be the up axis")
        front = f[:2] / np.linalg.norm(f[:2])
    else:
        d = bxy - centre
        cov = (d * bw[:, None]).T @ d / bw.sum()
        evals, evecs = np.linalg.eigh(cov)
        ap = evecs[:, 0]  # smallest spread: anterior-posterior axis
        feet = (rel >= params.feet_band[0]) & (rel <= params.feet_band[1])
        shin = (rel >= params.shin_band[0]) & (rel <= params.shin_band[1])
        if feet.sum() == 0 or shin.sum() == 0:
            raise NotAPersonError("not a standing person: no feet and lower legs found")
        fy = np.average(p[feet, :2], axis=0, weights=w[feet]) @ ap
        sy = np.average(p[shin, :2], axis=0, weights=w[shin]) @ ap
        front = ap if fy >= sy else -ap  # toes reach forward of the shins
    # canonical: front -> -Y, so +Y = -front, +X = (+Y) x (+Z) ... left = (-front) x up
    back = -front
    x_axis = np.array([back[1], -back[0]])  # rotate "back" by -90 deg: subject's left
    r_yaw = np.array([[x_axis[0], x_axis[1], 0.0], [back[0], back[1], 0.0], [0.0, 0.0, 1.0]])
    rot = r_yaw @ r0
    c3 = r_yaw @ np.array([centre[0], centre[1], zmin])
    trans = -c3
    facing_scan = tuple(float(x) for x in (np.array([front[0], front[1], 0.0]) @ r0))
    frame = Frame(
        units=u,
        up=_axis_name(up_v),
        facing=facing_scan,
        rotation=tuple(tuple(float(x) for x in row) for row in rot),
        scale=scale,
        translation=tuple(float(x) for x in trans),
    )
    return frame
