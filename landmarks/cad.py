"""The body in CAD: torso and neck surfaces, and STEP, IGES and Rhino .3dm files
with the landmarks as named points, the landmark curves and section curves as
exact B-spline edges and the surfaces as B-spline faces.

Everything is exact: the files carry the fits' own knots and control points.
Geometry is in the canonical frame (mm) or, with ``frame="scan"``, in the scan's
own frame and units (B-splines are affine invariant, so transforming the
control points transforms the curves exactly).  The CAD kernel and rhino3dm
are imported only when a file is written.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from surfacing import Plane, SectionCurve
from surfacing.surface import MIN_SECTIONS, BSplineSurface, SurfaceParams, surface_between

from .pipeline import LandmarkResult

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
class BodySurfaceParams:
    """Where the torso and neck surfaces start and stop.

    Attributes:
        arm_cut_below_axilla_mm: the arms are cut off at the armscye planes
            from this far below the axilla up.
        neck_above_min_girth_mm: the neck surface stops this far above the
            minimum neck girth (below the jaw).
        surface: the lofting parameters.
    """

    arm_cut_below_axilla_mm: float = 40.0
    neck_above_min_girth_mm: float = 15.0
    surface: SurfaceParams = SurfaceParams()


def body_surfaces(result: LandmarkResult, p: BodySurfaceParams = BodySurfaceParams()) -> dict[str, BSplineSurface]:
    """The torso (crotch to the front neck point, arms cut off at the armscye)
    and the neck (front neck point to just above the minimum neck girth)."""
    scan, lm = result.scan, result.landmarks
    out = {}
    fn = lm["front_neck"]
    if not fn.found:
        return out
    top = fn.position[2]
    cuts = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        c = result.curves.get(f"armscye_{side}")
        if c is not None:
            n = np.asarray(c.plane.normal)
            cuts.append(Plane.make(c.plane.origin, n if n[0] * sign > 0 else -n, (0.0, 0.0, 1.0)))
    ax = [lm[f"axilla_{s}"].position[2] for s in ("left", "right") if lm[f"axilla_{s}"].found]
    cut_z = (min(ax) if ax else top) - p.arm_cut_below_axilla_mm
    out["torso"] = surface_between(scan, scan.crotch_height, top, tuple(cuts), p.surface, label="torso",
                                   cut_from_z=cut_z)
    neck = result.curves.get("neck_min_girth")
    if neck is not None:
        zmax = float(neck.points3d(np.linspace(0, 1, 64, endpoint=False))[:, 2].max()) + p.neck_above_min_girth_mm
        start = out["torso"].z_range[1] - p.surface.margin_mm  # its first section is the torso's last
        if zmax - start > MIN_SECTIONS * p.surface.section_spacing_mm:
            out["neck"] = surface_between(scan, start, zmax, (), p.surface, label="neck")
    return out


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
    from dataclasses import replace

    c = surf.ctrl
    return replace(surf, ctrl=frame.to_scan(c.reshape(-1, 3)).reshape(c.shape))


def export_items(result: LandmarkResult, surfaces: dict[str, BSplineSurface], frame: str = "canonical",
                 section_every_mm: float = 20.0) -> dict:
    """What goes into a CAD file: ``{"points": {id: xyz}, "curves": {name:
    (curve, plane-like)}, "surfaces": {name: surface}}`` in the chosen frame."""
    if frame not in ("canonical", "scan"):
        raise ValueError("frame must be 'canonical' or 'scan'")
    fr = result.scan.frame if frame == "scan" else None
    pts = {k: (np.asarray(l.position) if fr is None else fr.to_scan(np.asarray(l.position)[None])[0])
           for k, l in result.landmarks.items() if l.found}
    curves: dict[str, tuple] = {k: (c.curve, _ToScan(c.plane, fr)) for k, c in result.curves.items()}
    body = result.body
    if body is not None and section_every_mm > 0:
        step = max(1, int(round(section_every_mm / max(body.section_params.spacing_mm, 1e-9))))
        for i in range(0, len(body.heights), step):
            c: SectionCurve | None = body.torso(i)
            if c is not None:
                curves[f"section_{body.heights[i]:.0f}mm"] = (c.curve, _ToScan(c.plane, fr))
    return {"points": pts, "curves": curves,
            "surfaces": {k: _surface_in(s, fr) for k, s in surfaces.items()}}


def _shapes(items: dict):
    """build123d shapes with labels: vertices, edges, faces."""
    from build123d import Edge, Face, Vertex

    from surfacing.interop import to_occ_edge, to_occ_face

    verts = []
    for k, p in items["points"].items():
        v = Vertex(*map(float, p))
        v.label = k
        verts.append(v)
    edges = []
    for k, (curve, pl) in items["curves"].items():
        e = Edge(to_occ_edge(curve, pl))
        e.label = k
        edges.append(e)
    faces = []
    for k, s in items["surfaces"].items():
        f = Face(to_occ_face(s))
        f.label = k
        faces.append(f)
    return verts, edges, faces


def _quiet_occt() -> None:
    """Keep OpenCascade's transfer statistics off standard output."""
    from OCP.Message import Message

    m = Message.DefaultMessenger_s()
    printers = m.Printers()
    for i in range(printers.Length(), 0, -1):
        m.RemovePrinter(printers.Value(i))


def write_step(items: dict, path: str | os.PathLike, name: str = "body") -> None:
    """STEP (AP214) through the OpenCascade document framework: the landmarks
    as named free vertices (STEP keeps vertices only as free shapes), and
    assemblies "curves" (named B-spline edges) and "surfaces" (named B-spline
    faces) under one assembly ``name``."""
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPCAFControl import STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_AsIs
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDocStd import TDocStd_Document
    from OCP.TopLoc import TopLoc_Location
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    _quiet_occt()
    verts, edges, faces = _shapes(items)
    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())

    def named(label, text: str):
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(text))
        return label

    for v in verts:  # vertices are kept only as free shapes, not as assembly components
        named(tool.AddShape(v.wrapped, False), v.label)
    top = named(tool.NewShape(), name)
    for group, shapes in (("curves", edges), ("surfaces", faces)):
        if not shapes:
            continue
        g = named(tool.NewShape(), group)
        for sh in shapes:
            part = named(tool.AddShape(sh.wrapped, False), sh.label)
            tool.AddComponent(g, part, TopLoc_Location())
        tool.AddComponent(top, g, TopLoc_Location())
    tool.UpdateAssemblies()
    w = STEPCAFControl_Writer()
    w.SetNameMode(True)
    if not w.Transfer(doc, STEPControl_AsIs) or w.Write(str(path)) != IFSelect_RetDone:
        raise OSError(f"could not write STEP file {path}")


def write_iges(items: dict, path: str | os.PathLike) -> None:
    """IGES (5.3, millimetres) of the same points, edges and faces."""
    from OCP.IGESControl import IGESControl_Controller, IGESControl_Writer

    _quiet_occt()
    IGESControl_Controller.Init_s()
    verts, edges, faces = _shapes(items)
    w = IGESControl_Writer("MM", 1)  # BRep mode
    for s in (*verts, *edges, *faces):
        w.AddShape(s.wrapped)
    w.ComputeModel()
    if not w.Write(str(path)):
        raise OSError(f"could not write IGES file {path}")


def write_3dm(items: dict, path: str | os.PathLike, units: str = "mm", scan_mesh=None) -> None:
    """Rhino .3dm: named landmark points on the layers of :data:`LANDMARK_LAYERS`,
    NURBS curves on "curves" (sections on "sections"), NURBS surfaces on
    "surfaces", the scan mesh on "scan" when given, model units set."""
    import rhino3dm

    from surfacing.rhino import to_rhino_curve, to_rhino_surface

    model = rhino3dm.File3dm()
    model.Settings.ModelUnitSystem = {"mm": rhino3dm.UnitSystem.Millimeters, "cm": rhino3dm.UnitSystem.Centimeters,
                                      "m": rhino3dm.UnitSystem.Meters, "in": rhino3dm.UnitSystem.Inches}[units]
    layers: dict[str, int] = {}

    def layer(name: str) -> int:
        if name not in layers:
            lay = rhino3dm.Layer()
            lay.Name = name
            layers[name] = model.Layers.Add(lay)
        return layers[name]

    for lname, _ in LANDMARK_LAYERS:
        layer(lname)
    for k, p in items["points"].items():
        a = rhino3dm.ObjectAttributes()
        a.Name, a.LayerIndex = k, layer(landmark_layer(k))
        model.Objects.AddPoint(rhino3dm.Point3d(*map(float, p)), a)
    for k, (curve, pl) in items["curves"].items():
        a = rhino3dm.ObjectAttributes()
        a.Name, a.LayerIndex = k, layer("sections" if k.startswith("section_") else "curves")
        model.Objects.AddCurve(to_rhino_curve(curve, pl), a)
    for k, s in items["surfaces"].items():
        a = rhino3dm.ObjectAttributes()
        a.Name, a.LayerIndex = k, layer("surfaces")
        model.Objects.AddSurface(to_rhino_surface(s), a)
    if scan_mesh is not None:
        verts, faces = scan_mesh
        m = rhino3dm.Mesh()
        for v in np.asarray(verts, dtype=float):
            m.Vertices.Add(float(v[0]), float(v[1]), float(v[2]))
        for f in np.asarray(faces, dtype=int):
            m.Faces.AddFace(int(f[0]), int(f[1]), int(f[2]))
        a = rhino3dm.ObjectAttributes()
        a.Name, a.LayerIndex = "scan", layer("scan")
        model.Objects.AddMesh(m, a)
    if not model.Write(str(path), 7):
        raise OSError(f"could not write 3dm file {path}")
