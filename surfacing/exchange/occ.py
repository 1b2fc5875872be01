"""Exact conversion of fitted curves to geomdl and to OpenCascade / build123d.

No refitting: the same degree, knots and control points are handed over.
The CAD kernel (OCP, build123d) is imported only when these functions run.
"""

from __future__ import annotations

import numpy as np

from ..curves import ClosedCurve, OpenCurve
from ..fitting import periodic_coefficients, periodic_knots

_OCC_PERIODIC_SHIFT = 3  # scipy's first span uses c[-3..0]; OCCT starts at its pole 1


def world_control_points(curve: ClosedCurve | OpenCurve, plane=None) -> np.ndarray:
    """A curve's control points in 3D.

    Args:
        curve: a fitted curve, 2D (in ``plane``) or 3D.
        plane: anything with ``to_world((n, 2)) -> (n, 3)``; None for a 3D
            curve, or a 2D one on z = 0.

    Returns:
        (k, 3) float: the control points.
    """
    c = np.asarray(curve.ctrl, dtype=float)
    if plane is not None:
        return plane.to_world(c)
    if c.shape[1] == 2:
        return np.column_stack([c, np.zeros(len(c))])
    return c


def to_geomdl(curve: ClosedCurve | OpenCurve, plane=None):
    """The curve as a ``geomdl.BSpline.Curve`` (3D; 2D curves lie in ``plane``
    or in z = 0).  A periodic curve becomes the equivalent unclamped curve
    with its first three control points repeated."""
    from geomdl import BSpline as GBSpline

    pts = world_control_points(curve, plane)
    g = GBSpline.Curve(normalize_kv=False)
    g.degree = 3
    if isinstance(curve, ClosedCurve):
        g.ctrlpts = periodic_coefficients(pts).tolist()
        g.knotvector = periodic_knots(len(pts)).tolist()
    else:
        g.ctrlpts = pts.tolist()
        g.knotvector = np.asarray(curve.knots, dtype=float).tolist()
    return g


def to_occ_curve(curve: ClosedCurve | OpenCurve, plane=None):
    """The curve as an OpenCascade ``Geom_BSplineCurve`` (periodic when closed)."""
    from OCP.Geom import Geom_BSplineCurve
    from OCP.gp import gp_Pnt
    from OCP.TColgp import TColgp_Array1OfPnt
    from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal

    pts = world_control_points(curve, plane)
    if isinstance(curve, ClosedCurve):
        pts = np.roll(pts, _OCC_PERIODIC_SHIFT, axis=0)
        k = len(pts)
        knots = np.arange(k + 1) / k
        mults = np.ones(k + 1, dtype=int)
        periodic = True
    else:
        t = np.asarray(curve.knots, dtype=float)
        knots, mults = np.unique(t, return_counts=True)
        periodic = False
    poles = TColgp_Array1OfPnt(1, len(pts))
    for i, p in enumerate(pts, start=1):
        poles.SetValue(i, gp_Pnt(*map(float, p)))
    kn = TColStd_Array1OfReal(1, len(knots))
    mu = TColStd_Array1OfInteger(1, len(knots))
    for i, (a, m) in enumerate(zip(knots, mults), start=1):
        kn.SetValue(i, float(a))
        mu.SetValue(i, int(m))
    return Geom_BSplineCurve(poles, kn, mu, 3, periodic)


def to_occ_edge(curve: ClosedCurve | OpenCurve, plane=None):
    """The curve as an OpenCascade ``TopoDS_Edge``."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge

    return BRepBuilderAPI_MakeEdge(to_occ_curve(curve, plane)).Edge()


def to_build123d(curve: ClosedCurve | OpenCurve, plane=None):
    """The curve as a ``build123d.Edge``."""
    from build123d import Edge

    return Edge(to_occ_edge(curve, plane))


def to_occ_surface(surface):
    """A :class:`~surfacing.surface.BSplineSurface` as an OpenCascade
    ``Geom_BSplineSurface``: the same poles and knots, periodic in u."""
    from OCP.Geom import Geom_BSplineSurface
    from OCP.gp import gp_Pnt
    from OCP.TColgp import TColgp_Array2OfPnt
    from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal

    ctrl = np.roll(np.asarray(surface.ctrl, dtype=float), _OCC_PERIODIC_SHIFT, axis=1)  # (nv, nu, 3)
    nv, nu, _ = ctrl.shape
    poles = TColgp_Array2OfPnt(1, nu, 1, nv)
    for i in range(nu):
        for j in range(nv):
            poles.SetValue(i + 1, j + 1, gp_Pnt(*map(float, ctrl[j, i])))
    uk, um = np.arange(nu + 1) / nu, np.ones(nu + 1, dtype=int)
    vk, vm = np.unique(np.asarray(surface.v_knots, dtype=float), return_counts=True)

    def arr(values, cls):
        a = cls(1, len(values))
        for i, x in enumerate(values, start=1):
            a.SetValue(i, float(x) if cls is TColStd_Array1OfReal else int(x))
        return a

    return Geom_BSplineSurface(poles, arr(uk, TColStd_Array1OfReal), arr(vk, TColStd_Array1OfReal),
                               arr(um, TColStd_Array1OfInteger), arr(vm, TColStd_Array1OfInteger), 3, 3,
                               True, False)


def to_occ_face(surface):
    """The surface as an OpenCascade ``TopoDS_Face`` (its natural bounds)."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace

    return BRepBuilderAPI_MakeFace(to_occ_surface(surface), 1e-6).Face()


def to_build123d_face(surface):
    """The surface as a ``build123d.Face``."""
    from build123d import Face

    return Face(to_occ_face(surface))


def to_cadquery(curve_or_surface, plane=None):
    """A fitted curve (a ``cadquery.Edge``) or surface (a ``cadquery.Face``) for
    cadquery scripts; needs the ``cadquery`` extra."""
    try:
        import cadquery as cq
    except ImportError:
        raise ImportError("cadquery is not installed: pip install 'scanblock[cadquery]'") from None
    if isinstance(curve_or_surface, (ClosedCurve, OpenCurve)):
        return cq.Edge(to_occ_edge(curve_or_surface, plane))
    return cq.Face(to_occ_face(curve_or_surface))
