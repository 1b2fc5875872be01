"""A scan in the canonical frame: load, clean, find units and frame."""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from .cleaning import (CleaningParams, CleaningReport, compact, edge_defects, point_spacing, remove_floor,
                       remove_invalid, remove_stray)
from .errors import EmptyScanError, SparseScanError
from .holes import count_holes, fill_small_holes
from .frame import Frame, FrameParams, apply_linear, detect_frame, face_cross
from .person import check_person, sole_tilt_deg
from .loading import RawScan, load_scan
from .params import Params, nested, param, span
from .reconstruct import ReconstructParams, mesh_from_cloud


@dataclass(frozen=True)
class ScanParams(Params):
    """Parameters of scan preparation.

    Attributes:
        cleaning: thresholds of the cleaning steps.
        frame: thresholds of units and frame detection.
        crotch_band_mm: half-width of the strip about the mid-sagittal plane in
            which the crotch (lowest torso point between the legs) is sought, mm.
        crotch_range: (from, to) fractions of stature searched for the crotch.
        crotch_normal_z: a crotch face's unit normal points down by at least this.
        crotch_min_faces, crotch_cluster_mm: the crotch is a surface, not a
            stray face: the lowest face (point) that qualifies with at least
            the first number of qualifying ones within the second distance
            above it (a noisy face on the belly, with the crotch in a scanner
            hole, does not).
        crotch_notch_mm: below the crotch, where the thighs touch, a horizontal
            section is notched at the mid-sagittal plane from the front and
            the back by at least this together, mm (see :mod:`surfacing.crotch`).
        crotch_contact_mm: the thighs touch above the lowest downward-facing
            surface when the section this far above it is so notched, mm.
        crotch_min_rise_mm: the notch's level is the crotch only this far or
            more above the lowest downward-facing surface, mm (a narrow
            perineum is notched for a few centimetres above the crotch).
        crotch_step_mm: the sections searched for that notch are this far apart, mm.
        crotch_fallback: crotch height as a fraction of stature when none is found.
        check_person: reject geometry that is not a standing person.
        reconstruct: how a point cloud is meshed before it is sectioned.
    """

    cleaning: CleaningParams = nested(CleaningParams)
    frame: FrameParams = nested(FrameParams)
    crotch_band_mm: float = param(15.0, gt=0.0, le=300.0)
    crotch_range: tuple[float, float] = span((0.30, 0.62), ge=0.0, le=1.0)
    crotch_normal_z: float = param(0.5, ge=0.0, le=1.0)
    crotch_min_faces: int = param(5, ge=1, le=1000)
    crotch_cluster_mm: float = param(10.0, ge=0.0, le=200.0)
    crotch_notch_mm: float = param(60.0, gt=0.0, le=500.0)
    crotch_contact_mm: float = param(40.0, gt=0.0, le=300.0)
    crotch_min_rise_mm: float = param(50.0, ge=0.0, le=300.0)
    crotch_step_mm: float = param(2.0, gt=0.0, le=50.0)
    crotch_fallback: float = param(0.47, gt=0.0, lt=1.0)
    check_person: bool = param(True)
    reconstruct: ReconstructParams = nested(ReconstructParams)


@dataclass(frozen=True, eq=False)
class Scan:
    """A cleaned scan in the canonical frame (mm, Z up, floor z = 0, facing -Y).

    Attributes:
        vertices: (N, 3) canonical coordinates in mm.
        faces: (M, 3) triangles, or None for a point cloud.
        frame: the exact map between the scan's own frame and the canonical one.
        report: what cleaning removed.
        source: the file it was read from.
        params: the parameters it was prepared with.
        face_cross: unnormalised canonical face normals (twice the face areas).
        cloud_points: for a point cloud meshed on loading, its number of points
            (0 for a scanner mesh).
    """

    vertices: np.ndarray
    faces: np.ndarray | None
    frame: Frame
    report: CleaningReport
    source: str = ""
    params: ScanParams = field(default_factory=ScanParams, repr=False)
    face_cross: np.ndarray | None = field(default=None, repr=False)
    cloud_points: int = 0

    @property
    def is_point_cloud(self) -> bool:
        """True when the scan has no faces."""
        return self.faces is None

    @cached_property
    def face_cells(self):
        """The faces grouped by grid cell (:class:`surfacing.slicing.FaceCells`), for
        sections by single planes (kept with the scan: a body region is cut many times)."""
        from .slicing import FaceCells

        return FaceCells.build(self.vertices, self.faces)

    @cached_property
    def stature(self) -> float:
        """Height of the highest point above the floor, mm."""
        return float(self.vertices[:, 2].max())

    @cached_property
    def point_spacing(self) -> float:
        """Median distance between neighbouring points (mm): the scan's resolution."""
        return point_spacing(self.vertices)

    @property
    def crotch_height(self) -> float:
        """Height of the crotch, mm: the top of the gap between the legs
        (:func:`surfacing.crotch.find_crotch`).  Where none is found,
        ``crotch_fallback`` of stature (see :attr:`crotch_found`)."""
        return self._crotch[0]

    @property
    def crotch_found(self) -> bool:
        """True when the crotch surface was found (else :attr:`crotch_height` is a fallback)."""
        return self._crotch[1]

    @cached_property
    def _crotch(self) -> tuple[float, bool]:
        from .crotch import find_crotch

        return find_crotch(self)


def _uncovered(cloud: np.ndarray, meshed: np.ndarray, h: float, rp: ReconstructParams) -> str:
    """What of ``cloud`` the ``meshed`` vertices leave out, in words, if more
    than ``rp.max_uncovered_fraction`` of it (a sample of at most 20,000
    points) lies over ``rp.uncovered_voxels`` grid edges ``h`` from them;
    else ""."""
    from scipy.spatial import cKDTree

    sample = cloud[:: max(1, len(cloud) // 20000)]
    dist = cKDTree(meshed).query(sample, distance_upper_bound=rp.uncovered_voxels * h)[0]
    out = ~np.isfinite(dist)
    if out.mean() <= rp.max_uncovered_fraction:
        return ""
    z = sample[out, 2]
    return (f"{100 * out.mean():.0f} % of its points (at heights {z.min():.0f}-{z.max():.0f} mm) lie over "
            f"{rp.uncovered_voxels * h:.0f} mm from the meshed surface")


def _extent_text(extent: np.ndarray) -> str:
    """A bounding box's size in words, for messages."""
    return " x ".join(f"{e:.3g}" for e in extent) + " (scan units)"


def prepare_scan(
    source: str | os.PathLike | RawScan,
    units: str | None = None,
    up: str | None = None,
    facing: str | None = None,
    params: ScanParams = ScanParams(),
) -> Scan:
    """Load (if needed) and clean a scan and bring it into the canonical frame.

    Args:
        source: a scan file path, or a :class:`RawScan`.
        units: the scan's units ("mm", "cm", "m", "in"); detected when None.
        up: the scan axis pointing up ("+z", "y", "-x"...); detected when None.
        facing: the scan axis the subject faces; detected when None.
        params: thresholds.

    Returns:
        The canonical scan.

    Raises:
        ScanError subclasses for every user error.
    """
    raw = source if isinstance(source, RawScan) else load_scan(source)
    v, f, cross, n_bad, n_deg = remove_invalid(raw.vertices, raw.faces)
    if len(v) == 0:
        raise EmptyScanError(f"{raw.path or 'scan'}: no valid vertices")
    extent = np.ptp(v.astype(np.float64), axis=0)
    if len(v) < 4 or not np.all(np.isfinite(extent)) or np.count_nonzero(extent > 0) < 3:
        raise EmptyScanError(f"{raw.path or 'scan'}: {len(v)} vertices spanning {_extent_text(extent)}: "
                             "no solid to measure (a scan needs points spread in three dimensions)")
    v, f, cross, n_comp, n_stray = remove_stray(v, f, params.cleaning, cross)
    notes: list[str] = []

    def canonical(fr: Frame):
        cc = None if cross is None else fr.scale**2 * apply_linear(cross, np.asarray(fr.rotation))
        return fr.to_canonical(v), cc

    frame = detect_frame(v, f, units=units, up=up, facing=facing, params=params.frame, cross=cross)
    canon, ccross = canonical(frame)
    n_floor, floor_z = remove_floor(canon, f, params.cleaning, ccross)[2:]
    if floor_z is None and up is None:
        # a platform pulls the area centroid down and can flip the up guess
        flip = np.array([1.0, -1.0, -1.0])
        z2 = remove_floor(canon * flip, f, params.cleaning, None if ccross is None else ccross * flip)[3]
        if z2 is not None:
            up_flip = ("-" if frame.up[0] == "+" else "+") + frame.up[1]
            frame = detect_frame(v, f, units=frame.units, up=up_flip, facing=facing, params=params.frame,
                                 cross=cross)
            canon, ccross = canonical(frame)
            n_floor, floor_z = remove_floor(canon, f, params.cleaning, ccross)[2:]
            notes.append("up axis taken from the platform side")
    if floor_z is not None:
        keep = canon[:, 2] > floor_z + params.cleaning.floor_tolerance_mm
        lowest_kept = float(canon[keep, 2].min())
        v, f, cross = compact(v, f, keep, cross)
        frame = detect_frame(v, f, units=frame.units, up=frame.up, facing=facing, params=params.frame,
                             cross=cross)
        # The subject stands on the platform: its top plane becomes z = 0.
        t = frame.translation
        frame = replace(frame, translation=(t[0], t[1], t[2] + lowest_kept - floor_z))
        notes.append(f"platform removed ({n_floor} vertices)")
    canon, ccross = canonical(frame)
    if params.check_person:
        check_person(canon, params.frame)
    warnings: list[str] = []
    tilt = sole_tilt_deg(canon, params.frame)
    if tilt > params.frame.max_sole_tilt_deg:
        warnings.append(f"the soles lie {tilt:.0f} deg off the floor: the scan may not stand upright "
                        "(a tilted body moves every landmark)")
    n_cloud = 0
    defects = None if f is None else edge_defects(f)
    if defects is not None and defects[0]:  # open edges: close the small holes
        f_before = f
        canon, f, n_holes = fill_small_holes(canon, f, params.cleaning.hole_fill_max_mm)
        if f is not f_before:
            ccross = face_cross(canon, f)
            notes.append(f"{n_holes} small holes closed (rims of at most {params.cleaning.hole_fill_max_mm:g} mm)")
            defects = edge_defects(f)
        n_left, n_rim = count_holes(f) if defects[0] else (0, 0)
        if n_left > params.cleaning.max_open_holes:
            warnings.append(f"the mesh has {n_left} holes left open ({n_rim} open edges): sections across "
                            "them are bridged, and landmarks near them may be off")
    rp = params.reconstruct
    mesh_kept = None
    if f is not None and rp.enabled and rp.meshes != "never":
        n_open, n_nonmanifold = defects
        if rp.meshes == "always" or (n_nonmanifold > 0 and n_open <= rp.max_open_edges):
            # a closed mesh that crosses itself breaks its sections into
            # fragments; its vertices are meshed again as a cloud is (holes
            # are bridged better per section)
            mesh_kept = (canon, f, ccross, f"mesh with {n_open} open and {n_nonmanifold} non-manifold edges")
            f = None
    if f is None and rp.enabled:
        cloud = canon
        canon, f, h = mesh_from_cloud(cloud, point_spacing(cloud), rp)
        lost = _uncovered(cloud, canon, h, rp)
        if lost and mesh_kept is None:
            raise SparseScanError(f"{raw.path or 'scan'}: the point cloud is too sparse to mesh whole: {lost}")
        if lost:  # too sparse to mesh again: the scanner's own mesh is sectioned as it is
            canon, f, ccross, what = mesh_kept
            warnings.append(f"{what} sectioned as it is: its vertices are too sparse to mesh again ({lost})")
        else:
            n_cloud = len(cloud)
            ccross = face_cross(canon, f)
            if mesh_kept is not None:
                notes.append(f"{mesh_kept[3]} meshed again from its vertices")
            notes.append(f"point cloud of {n_cloud} points meshed on a {h:.1f} mm grid ({len(canon)} vertices)")
    report = CleaningReport(
        invalid_vertices=n_bad,
        degenerate_faces=n_deg,
        stray_components=n_comp,
        stray_vertices=n_stray,
        floor_removed=n_floor,
        floor_height=floor_z,
        notes=tuple(notes),
        warnings=tuple(warnings),
    )
    return Scan(vertices=canon, faces=f, frame=frame, report=report, source=raw.path, params=params,
                face_cross=ccross, cloud_points=n_cloud)
