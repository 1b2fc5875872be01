"""A dress-form solid: the parametric torso's surface closed by flat caps at
the hip cut and the neck base into a watertight B-rep solid (OpenCascade,
through build123d), to keep modelling on: shell it, cut it, add a stand.

Needs the CAD kernel (``pip install 'scanblock[cad]'``), imported only here.
The STL is written from the torso's own triangle mesh (its grid and flat
caps), not by meshing the solid.
"""

from __future__ import annotations

import os

import numpy as np

from surfacing import ParameterError
from surfacing.polygons import signed_area
from surfacing.surface import BSplineSurface

#: Sewing tolerance of the side face and its caps (mm).
SEW_TOLERANCE_MM = 1e-3
#: Relative precision of the volume integration.
VOLUME_EPS = 1e-6


def dress_form(surface: BSplineSurface):
    """The closed solid of a torso surface (a build123d ``Solid``).

    Args:
        surface: a lofted torso surface (:meth:`ParametricTorso.to_surface`),
            its bottom and top rows horizontal.

    Raises:
        ParameterError: the side face and caps do not close into a valid solid.
    """
    from build123d import Solid
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakeSolid, \
        BRepBuilderAPI_MakeWire, BRepBuilderAPI_Sewing
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.ShapeFix import ShapeFix_Solid
    from OCP.TopAbs import TopAbs_SHELL
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    from surfacing.exchange.occ import to_occ_surface

    geom = to_occ_surface(surface)
    sew = BRepBuilderAPI_Sewing(SEW_TOLERANCE_MM)
    sew.Add(BRepBuilderAPI_MakeFace(geom, 1e-6).Face())
    for v in (0.0, 1.0):
        edge = BRepBuilderAPI_MakeEdge(geom.VIso(v)).Edge()
        cap = BRepBuilderAPI_MakeFace(BRepBuilderAPI_MakeWire(edge).Wire(), True)
        if not cap.IsDone():
            raise ParameterError(f"the torso's {'bottom' if v == 0 else 'top'} row is not flat: no cap")
        sew.Add(cap.Face())
    sew.Perform()
    exp = TopExp_Explorer(sew.SewedShape(), TopAbs_SHELL)
    if not exp.More():
        raise ParameterError("the torso's faces do not sew into a shell")
    solid = BRepBuilderAPI_MakeSolid(TopoDS.Shell_s(exp.Current())).Solid()
    fix = ShapeFix_Solid(solid)
    fix.Perform()
    shape = fix.Solid()
    if not BRepCheck_Analyzer(shape).IsValid():
        raise ParameterError("the dress form is not a valid solid (OpenCascade's checker)")
    out = Solid(shape)
    if not out.volume > 0:
        raise ParameterError("the dress form has no volume")
    return out


def write_dress_form(solid, path: str | os.PathLike) -> None:
    """Write a dress form as STEP (``.step``/``.stp``)."""
    from build123d import export_step

    p = os.fspath(path)
    if os.path.splitext(p)[1].lower() not in (".step", ".stp"):
        raise ParameterError(f"{p}: a dress form solid is written as .step (its mesh as .stl: write_stl)")
    export_step(solid, p)


def write_stl(vertices: np.ndarray, faces: np.ndarray, path: str | os.PathLike) -> None:
    """Write a closed triangle mesh (:meth:`ParametricTorso.mesh`) as binary STL.
    OpenCascade's own meshing of the solid takes minutes on a torso."""
    import trimesh

    p = os.fspath(path)
    if os.path.splitext(p)[1].lower() != ".stl":
        raise ParameterError(f"{p}: the mesh is written as .stl")
    trimesh.Trimesh(vertices, faces, process=False).export(p, file_type="stl")


def slab_volume(loops: list[tuple[float, np.ndarray]]) -> float:
    """Volume (mm^3) of a stack of horizontal loops (height, (n, 2) points):
    the trapezoid rule on their areas."""
    z = np.array([h for h, _ in loops])
    a = np.array([abs(signed_area(p)) for _, p in loops])
    return float(np.trapezoid(a, z))


def solid_volume(solid) -> float:
    """A solid's volume (mm^3), integrated to a relative 1e-6 (build123d's
    default integration is 0.5 % off on a torso)."""
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    g = GProp_GProps()
    BRepGProp.VolumeProperties_s(solid.wrapped, g, VOLUME_EPS)
    return float(g.Mass())


def scan_torso_volume(result, z_lo: float, z_hi: float, step_mm: float = 1.0) -> float:
    """Volume (mm^3) of the scan's own torso between two heights: its torso
    loops every ``step_mm``, the arms cut off as the torso surface cuts them
    (:func:`landmarks.body_cad.torso_cuts`)."""
    from dataclasses import replace

    from surfacing import horizontal_sections
    from surfacing.surface import cut_part

    from .body_cad import torso_cuts

    cuts, cut_z = torso_cuts(result)
    part = cut_part(result.scan, z_lo, z_hi, cuts, cut_z)
    params = replace(result.body.section_params, spacing_mm=step_mm)
    loops = [(float(s.plane.origin[2]), s.plane.to_world(s.torso.points)[:, :2])
             for s in horizontal_sections(part, z_lo, z_hi, params) if s.torso is not None]
    return slab_volume(loops)
