"""Landmark results: plain frozen dataclasses that serialise to JSON."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Version of the landmark JSON schema.
LANDMARK_SCHEMA = "scanblock.landmarks/0.1"

#: The study's landmarks in Table 1 order; bilateral ones get _left/_right.
BILATERAL = (
    "side_neck", "shoulder", "axilla", "front_axilla_fold", "back_axilla_fold",
    "front_mid_axilla", "back_mid_axilla", "side_waist", "bust", "scapular", "back_protrusion",
)
LANDMARK_IDS = (
    "back_neck", "front_neck",
    *(f"{b}_{s}" for b in BILATERAL[:7] for s in ("left", "right")),
    "back_waist", "front_waist",
    *(f"{b}_{s}" for b in BILATERAL[7:] for s in ("left", "right")),
)


@dataclass(frozen=True)
class Landmark:
    """One landmark in the canonical frame.

    Attributes:
        id: stable snake_case ID (see :data:`LANDMARK_IDS`).
        position: canonical (x, y, z) in mm, after corrections; None if missing.
        method: how it was found, in a few words.
        uncorrected: the position before any group correction.
        warnings: anything a user should know about this point.
        missing_reason: why the landmark is missing (position None).
        height_range: (low, high) canonical heights, mm, over which the
            landmark's criterion (the depth of a hollow, a prominence) stays
            within ``confidence.flat_tolerance_mm`` of its optimum: how sharply
            the definition pins the height down on this body (before any group
            correction).  None where the criterion is not a hollow or a prominence.
    """

    id: str
    position: tuple[float, float, float] | None
    method: str = ""
    uncorrected: tuple[float, float, float] | None = None
    warnings: tuple[str, ...] = ()
    missing_reason: str = ""
    height_range: tuple[float, float] | None = None

    @property
    def found(self) -> bool:
        """True when the landmark has a position."""
        return self.position is not None

    @property
    def status(self) -> str:
        """"ok", "warning" (see ``warnings``) or "missing" (see ``missing_reason``)."""
        return "missing" if self.position is None else ("warning" if self.warnings else "ok")

    @classmethod
    def at(cls, lid: str, point, method: str, warnings: tuple[str, ...] = (),
           height_range: tuple[float, float] | None = None) -> "Landmark":
        """A found landmark at ``point`` (uncorrected = position)."""
        p = tuple(float(x) for x in np.asarray(point, dtype=float)[:3])
        hr = None if height_range is None else (float(min(height_range[0], p[2])), float(max(height_range[1], p[2])))
        return cls(lid, p, method, p, warnings, height_range=hr)

    @classmethod
    def missing(cls, lid: str, reason: str) -> "Landmark":
        """A landmark that could not be found."""
        return cls(lid, None, missing_reason=reason)


@dataclass(frozen=True)
class Correction:
    """A group correction that was applied."""

    landmark: str
    group: str
    offset_mm: tuple[float, float, float]
    note: str = ""


@dataclass(frozen=True)
class ShapeFactors:
    """The study's body-shape factors (Table 2) and the groups they fall in."""

    bmi: float | None
    bmi_source: str
    neck_slope: float | None
    shoulder_slope_deg: float | None
    upper_body_slope_deg: float | None
    groups: dict = field(default_factory=dict)
    arm_gap_mm: float | None = None  # not a study factor: see ShapeParams.arms_close_mm

    def to_dict(self) -> dict:
        return {
            "bmi": self.bmi, "bmi_source": self.bmi_source, "neck_slope": self.neck_slope,
            "shoulder_slope_deg": self.shoulder_slope_deg,
            "upper_body_slope_deg": self.upper_body_slope_deg, "arm_gap_mm": self.arm_gap_mm,
            "groups": dict(self.groups),
        }
