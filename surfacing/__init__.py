"""surfacing: scan in, smooth geometry out.

Loading and cleaning scans, units and the canonical body frame, planar
sections, periodic and open B-spline fits, curvature analysis, and exact
conversion of the curves and surfaces to geomdl, OpenCascade/build123d and
Rhino, and CAD documents written as STEP, IGES or .3dm (:mod:`.exchange`).
"""

from .cleaning import CleaningParams, CleaningReport
from .curves import ClosedCurve, OpenCurve, tape_lengths
from .holes import count_holes, fill_small_holes
from .stamp import source_date, stamp_time, step_timestamp
from .exchange.writers import stable_step_ids, write_step_shapes
from .errors import (
    CorruptScanError,
    ScanblockError,
    EmptyScanError,
    NotAPersonError,
    SparseScanError,
    ParameterError,
    ScanError,
    ScanNotFoundError,
    UnknownFormatError,
)
from .fitting import FitParams, estimate_noise
from .frame import Frame, FrameParams, UNIT_SCALE, detect_frame
from .exchange import (
    CadCurve,
    CadDocument,
    CadMesh,
    CadPoint,
    CadSurface,
    WRITERS,
    write_cad,
    to_build123d,
    to_build123d_face,
    to_cadquery,
    to_geomdl,
    to_occ_curve,
    to_occ_edge,
    to_occ_face,
    to_occ_surface,
)
from .surface import BSplineSurface, SurfaceParams, loft, surface_between
from .loading import MESH_FORMATS, POINT_FORMATS, RawScan, load_scan
from .planes import Plane
from .reconstruct import ReconstructParams, mesh_from_cloud
from .scan import Scan, ScanParams, prepare_scan
from .sections import (
    Loop,
    Section,
    SectionCurve,
    SectionParams,
    body_sections,
    fit_sections,
    close_chains,
    horizontal_sections,
    plane_section,
)
from .slicing import Chains, slab_points, slice_mesh

__all__ = [
    "Chains", "CleaningParams", "CleaningReport", "ClosedCurve", "CorruptScanError",
    "EmptyScanError", "FitParams", "Frame", "FrameParams", "Loop", "MESH_FORMATS",
    "NotAPersonError", "SparseScanError", "source_date", "stable_step_ids", "stamp_time", "step_timestamp",
    "write_step_shapes",
    "count_holes", "fill_small_holes", "OpenCurve", "POINT_FORMATS", "ParameterError", "Plane", "RawScan",
    "Scan", "ScanError", "ScanNotFoundError", "ScanParams", "Section", "SectionCurve",
    "SectionParams", "UNIT_SCALE", "UnknownFormatError", "body_sections", "close_chains", "fit_sections",
    "detect_frame", "estimate_noise", "horizontal_sections", "load_scan", "plane_section",
    "prepare_scan", "slab_points", "slice_mesh", "to_build123d", "to_geomdl",
    "to_occ_curve", "to_occ_edge", "BSplineSurface", "SurfaceParams", "loft", "surface_between",
    "to_build123d_face", "to_cadquery", "to_occ_face", "to_occ_surface",
    "ReconstructParams", "mesh_from_cloud", "ScanblockError", "CadCurve", "CadDocument", "CadMesh",
    "CadPoint", "CadSurface", "WRITERS", "write_cad", "tape_lengths",
]
