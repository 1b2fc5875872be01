"""A scan in the canonical frame: load, clean, find units and frame."""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from .cleaning import CleaningParams, CleaningReport, compact, remove_floor, remove_invalid, remove_stray
from .errors import EmptyScanError
from .frame import Frame, FrameParams, check_person, detect_frame
from .loading import RawScan, load_scan


@dataclass(frozen=True)
class ScanParams:
    """Parameters of scan preparation.

    Attributes:
        cleaning: thresholds of the cleaning steps.
        frame: thresholds of units and frame detection.
        crotch_band_mm: half-width of the strip about the mid-sagittal plane in
            which the crotch (lowest torso point between the legs) is sought.
        crotch_range: fractions of stature searched for the crotch.
        check_person: reject geometry that is not a standing person.
    """

    cleaning: CleaningParams = field(default_factory=CleaningParams)
    frame: FrameParams = field(default_factory=FrameParams)
    crotch_band_mm: float = 15.0
    crotch_range: tuple[float, float] = (0.30, 0.62)
    check_person: bool = True


@dataclass(frozen=True, eq=False)
class Scan:
    """A cleaned scan in the canonical frame (mm, Z up, floor z = 0, facing -Y).

    Attributes:
        vertices: (N, 3) canonical coordinates in mm.
        faces: (M, 3) triangles, or None for a point cloud.
        frame: the exact map between the scan's own frame and the canonical one.
        report: what cleaning removed.
        source: the file it was read from.
    """

    vertices: np.ndarray
    faces: np.ndarray | None
    frame: Frame
    report: CleaningReport
    source: str = ""
    params: ScanParams = field(default_factory=ScanParams, repr=False)

    @property
    def is_point_cloud(self) -> bool:
        """True when the scan has no faces."""
        return self.faces is None

    @cached_property
    def stature(self) -> float:
        """Height of the highest point above the floor, mm."""
        return float(self.vertices[:, 2].max())

    @cached_property
    def crotch_height(self) -> float:
        """Height of the crotch: the lowest point near the mid-sagittal plane
        between ``crotch_range`` of stature, mm."""
        v = self.vertices
        lo, hi = self.params.crotch_range
        z = v[:, 2]
        sel = (np.abs(v[:, 0]) < self.params.crotch_band_mm) & (z > lo * self.stature) & (z < hi * self.stature)
        if not sel.any():
            return 0.47 * self.stature
        return float(z[sel].min())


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
    v, f, n_bad, n_deg = remove_invalid(raw.vertices, raw.faces)
    if len(v) == 0:
        raise EmptyScanError(f"{raw.path or 'scan'}: no valid vertices")
    v, f, n_comp, n_stray = remove_stray(v, f, params.cleaning)
    notes: list[str] = []

    frame = detect_frame(v, f, units=units, up=up, facing=facing, params=params.frame)
    canon = frame.to_canonical(v)
    cv, cf, n_floor, floor_z = remove_floor(canon, f, params.cleaning)
    if floor_z is None and up is None:
        # a platform pulls the area centroid down and can flip the up guess
        flipped = canon * np.array([1.0, -1.0, -1.0])
        _, _, n2, z2 = remove_floor(flipped, f, params.cleaning)
        if z2 is not None:
            up_flip = ("-" if frame.up[0] == "+" else "+") + frame.up[1]
            frame = detect_frame(v, f, units=frame.units, up=up_flip, facing=facing, params=params.frame)
            canon = frame.to_canonical(v)
            cv, cf, n_floor, floor_z = remove_floor(canon, f, params.cleaning)
            notes.append("up axis taken from the platform side")
    if floor_z is not None:
        keep = canon[:, 2] > floor_z + params.cleaning.floor_tolerance_mm
        lowest_kept = float(canon[keep, 2].min())
        v, f = compact(v, f, keep)
        frame = detect_frame(v, f, units=frame.units, up=frame.up, facing=facing, params=params.frame)
        # The subject stands on the platform: its top plane becomes z = 0.
        t = frame.translation
        frame = replace(frame, translation=(t[0], t[1], t[2] + lowest_kept - floor_z))
        notes.append(f"platform removed ({n_floor} vertices)")
    canon = frame.to_canonical(v)
    if params.check_person:
        check_person(canon, params.frame)
    report = CleaningReport(
        invalid_vertices=n_bad,
        degenerate_faces=n_deg,
        stray_components=n_comp,
        stray_vertices=n_stray,
        floor_removed=n_floor,
        floor_height=floor_z,
        notes=tuple(notes),
    )
    return Scan(vertices=canon, faces=f, frame=frame, report=report, source=raw.path, params=params)
