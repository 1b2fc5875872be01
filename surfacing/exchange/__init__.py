"""Exchange of the fitted geometry with CAD: exact conversions (no refit) to
OpenCascade / build123d / cadquery, geomdl and rhino3dm, and a typed CAD
document written as STEP, IGES or Rhino .3dm through one registry.

The CAD kernel and rhino3dm are imported only when a conversion runs or a
file is written.
"""

from .document import CadCurve, CadDocument, CadMesh, CadPoint, CadSurface
from .occ import (
    to_build123d,
    to_build123d_face,
    to_cadquery,
    to_geomdl,
    to_occ_curve,
    to_occ_edge,
    to_occ_face,
    to_occ_surface,
    world_control_points,
)
from .rhino import to_rhino_curve, to_rhino_surface
from .writers import WRITERS, stable_step_ids, write_3dm, write_cad, write_iges, write_step, write_step_shapes

__all__ = ["CadCurve", "CadDocument", "CadMesh", "CadPoint", "CadSurface", "WRITERS", "to_build123d",
           "to_build123d_face", "to_cadquery", "to_geomdl", "to_occ_curve", "to_occ_edge", "to_occ_face",
           "to_occ_surface", "to_rhino_curve", "to_rhino_surface", "world_control_points", "write_3dm",
           "write_cad", "write_iges", "write_step", "write_step_shapes", "stable_step_ids"]
