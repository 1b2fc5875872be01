"""The body in CAD: the torso and neck surfaces of a landmark result, and the
:class:`~surfacing.CadDocument` that holds them with the landmarks as named
points and the landmark and section curves as exact B-splines.

Geometry is in the canonical frame (mm) or, with ``frame="scan"``, in the
scan's own frame and units (B-splines are affine invariant, so transforming
the control points transforms the curves exactly).  The document is written
by :func:`surfacing.write_cad` (STEP, IGES, .3dm).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from surfacing import CadCurve, CadDocument, CadMesh, CadPoint, CadSurface, Plane
from surfacing.params import Params, nested, param
from surfacing.surface import MIN_SECTIONS, BSplineSurface, SurfaceParams, surface_between

from .finder import LandmarkResult

#: Rhino layer of each landmark (by ID prefix).
LANDMARK_LAYERS = (
    ("neck", ("back_neck", "front_neck", "side_neck")),
    ("shoulder", ("shoulder",)),
    ("axilla", ("axilla", "front_axilla_fold", "back_axilla_fold", "front_mid_axilla", "back_mid_axilla")),
    ("waist", ("back_waist", "front_waist", "side_waist")),
    ("bust", ("bust",)),
    ("back", ("scapular", "back_protrusion")),
)


def landmark_layer(lid: str) -> str:
    """The layer a landmark goes on."""
    base = lid.removesuffix("_left").removesuffix("_right")
    for layer, bases in LANDMARK_LAYERS:
        if base in bases:
            return layer
    return "landmarks"


@dataclass(frozen=True)
class BodySurfaceParams(Params):
    """Where the torso and neck surfaces start and stop.

    Attributes:
        arm_cut_below_axilla_mm: the arms are cut off at the armscye planes
            from this far below the temporary axilla (where the arm separates
            from the torso, the study's axilla) up, mm.
        neck_above_min_girth_mm: the neck surface stops this far above the
            minimum neck girth (below the jaw), mm.
        surface: the lofting parameters.
    """

    arm_cut_below_axilla_mm: float = param(40.0, ge=0.0, le=300.0)
    neck_above_min_girth_mm: float = param(15.0, ge=0.0, le=200.0)
    surface: SurfaceParams = nested(SurfaceParams)


def body_surfaces(result: LandmarkResult, p: BodySurfaceParams = BodySurfaceParams()) -> dict[str, BSplineSurface]:
    """The torso (crotch to the front neck point, arms cut off at the armscye)
    and the neck (front neck point to just above the minimum neck girth)."""
    scan, lm = result.scan, result.landmarks
    out = {}
    fn = lm["front_neck"]
    if not fn.found:
        return out
    top = fn.position[2]
    cuts, cut_z = torso_cuts(result, p)
    out["torso"] = surface_between(scan, scan.crotch_height, top, cuts, p.surface, label="torso",
                                   cut_from_z=cut_z)
    neck = result.curves.get("neck_min_girth")
    if neck is not None:
        zmax = float(neck.points3d(np.linspace(0, 1, 64, endpoint=False))[:, 2].max()) + p.neck_above_min_girth_mm
        start = out["torso"].z_range[1] - p.surface.margin_mm  # its first section is the torso's last
        if zmax - start > MIN_SECTIONS * p.surface.section_spacing_mm:
            out["neck"] = surface_between(scan, start, zmax, (), p.surface, label="neck")
    return out


def torso_cuts(result: LandmarkResult, p: BodySurfaceParams = BodySurfaceParams()) -> tuple[tuple[Plane, ...], float]:
    """(the planes the arms are cut off at, the height above which they cut):
    each armscye curve's plane, from ``arm_cut_below_axilla_mm`` below where
    the arm separates from the torso (the study's axilla) up."""
    lm = result.landmarks
    top = lm["front_neck"].position[2] if lm["front_neck"].found else result.scan.stature
    cuts = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        c = result.curves.get(f"armscye_{side}")
        if c is not None:
            n = np.asarray(c.plane.normal)
            cuts.append(Plane.make(c.plane.origin, n if n[0] * sign > 0 else -n, (0.0, 0.0, 1.0)))
    # where the arm separates from the torso (the study's axilla), not the crease above it
    ax = list(result.temporary_axilla_z.values()) or [
        lm[f"axilla_{s}"].position[2] for s in ("left", "right") if lm[f"axilla_{s}"].found]
    cut_z = (min(ax) if ax else top) - p.arm_cut_below_axilla_mm
    return tuple(cuts), cut_z


class _ToScan:
    """A plane-like adapter: section-plane coordinates -> the scan's own frame."""

    def __init__(self, plane: Plane | None, frame) -> None:
        self.plane, self.frame = plane, frame

    def to_world(self, uv: np.ndarray) -> np.ndarray:
        w = self.plane.to_world(uv) if self.plane is not None else uv
        return self.frame.to_scan(w) if self.frame is not None else w


def _surface_in(surf: BSplineSurface, frame) -> BSplineSurface:
    if frame is None:
        return surf
    c = surf.ctrl
    return replace(surf, ctrl=frame.to_scan(c.reshape(-1, 3)).reshape(c.shape))


def cad_document(result: LandmarkResult, surfaces: dict[str, BSplineSurface], frame: str = "canonical",
                 section_every_mm: float = 20.0, with_scan: bool = False) -> CadDocument:
    """The CAD document of a landmark result.

    Args:
        result: a :func:`landmarks.find_landmarks` result.
        surfaces: named surfaces (:func:`body_surfaces`).
        frame: "canonical" (mm) or "scan" (the scan's own frame and units).
        section_every_mm: a torso section curve every this many mm (0: none).
        with_scan: add the scan's mesh (layer "scan") where it has faces.

    Returns:
        Landmarks as points on the layers of :data:`LANDMARK_LAYERS`, the
        landmark curves (layer "curves"), the sections (layer "sections") and
        the surfaces (layer "surfaces"); named after the scan file.
    """
    if frame not in ("canonical", "scan"):
        raise ValueError("frame must be 'canonical' or 'scan'")
    fr = result.scan.frame if frame == "scan" else None
    points = tuple(CadPoint(k, np.asarray(l.position) if fr is None else fr.to_scan(np.asarray(l.position)[None])[0],
                            landmark_layer(k)) for k, l in result.landmarks.items() if l.found)
    curves = [CadCurve(k, c.curve, _ToScan(c.plane, fr)) for k, c in result.curves.items()]
    body = result.body
    if body is not None and section_every_mm > 0:
        step = max(1, int(round(section_every_mm / max(body.section_params.spacing_mm, 1e-9))))
        every = range(0, len(body.heights), step)
        for i, c in zip(every, body.torsos(every)):
            if c is not None:
                curves.append(CadCurve(f"section_{body.heights[i]:.0f}mm", c.curve, _ToScan(c.plane, fr),
                                       "sections"))
    meshes = ()
    if with_scan and result.scan.faces is not None:
        v = result.scan.vertices if fr is None else fr.to_scan(result.scan.vertices)
        meshes = (CadMesh("scan", v, result.scan.faces),)
    return CadDocument(name=Path(result.scan.source).stem, units=result.scan.frame.units if fr else "mm",
                       points=points, curves=tuple(curves),
                       surfaces=tuple(CadSurface(k, _surface_in(s, fr)) for k, s in surfaces.items()),
                       meshes=meshes, layers=tuple(name for name, _ in LANDMARK_LAYERS))
