"""Exact conversion of fitted curves and surfaces to rhino3dm NURBS objects.

Rhino stores a periodic cubic as an unclamped NURBS with its first three
control points repeated at the end; its knot vector has no end knots beyond
the domain (length = points + degree - 1), and the domain is [0, 1], as here.
rhino3dm is imported only when these functions run.
"""

from __future__ import annotations

import numpy as np

from ..curves import ClosedCurve, OpenCurve
from ..fitting import periodic_coefficients, periodic_knots
from .occ import world_control_points


def to_rhino_curve(curve: ClosedCurve | OpenCurve, plane=None):
    """The curve as a ``rhino3dm.NurbsCurve`` (3D; 2D curves lie in ``plane``)."""
    import rhino3dm

    pts = world_control_points(curve, plane)
    if isinstance(curve, ClosedCurve):
        pts = periodic_coefficients(pts)
        knots = periodic_knots(len(curve.ctrl))[1:-1]
    else:
        knots = np.asarray(curve.knots, dtype=float)[1:-1]
    nc = rhino3dm.NurbsCurve(3, False, 4, len(pts))
    for i, p in enumerate(pts):
        nc.Points[i] = rhino3dm.Point4d(float(p[0]), float(p[1]), float(p[2]), 1.0)
    for i, k in enumerate(knots):
        nc.Knots[i] = float(k)
    return nc


def to_rhino_surface(surface):
    """A :class:`~surfacing.surface.BSplineSurface` as a ``rhino3dm.NurbsSurface``
    (u around the body, v up)."""
    import rhino3dm

    ctrl = np.asarray(surface.ctrl, dtype=float)  # (nv, nu, 3)
    nv, nu, _ = ctrl.shape
    wrapped = ctrl[:, (np.arange(nu + 3) - 3) % nu, :]
    ns = rhino3dm.NurbsSurface.Create(3, False, 4, 4, nu + 3, nv)
    for i in range(nu + 3):
        for j in range(nv):
            p = wrapped[j, i]
            ns.Points[i, j] = rhino3dm.Point4d(float(p[0]), float(p[1]), float(p[2]), 1.0)
    for i, k in enumerate(periodic_knots(nu)[1:-1]):
        ns.KnotsU[i] = float(k)
    for i, k in enumerate(np.asarray(surface.v_knots, dtype=float)[1:-1]):
        ns.KnotsV[i] = float(k)
    return ns
