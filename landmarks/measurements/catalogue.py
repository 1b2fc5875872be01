"""Measurement catalogue and results: IDs, ISO 20685-1 measurement types and
tolerances, names in Seamly2D's and FreeSewing's catalogues.

Each measurement is one function in :mod:`.measure`, registered with
:func:`measurement`; its docstring's first paragraph is its definition, in the
style of ISO 8559-1 (what is measured, between which points, how).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from surfacing.errors import ScanblockError

#: Version of the measurement JSON schema.
MEASUREMENT_SCHEMA = "scanblock.measurements/0.1"

#: ISO 20685-1:2018 maximum allowable mean error per measurement type (mm).
ISO_TOLERANCE_MM = {
    "height": 4.0, "breadth": 4.0, "small_girth": 4.0,
    "length": 5.0, "depth": 5.0,
    "large_girth": 9.0,
    "angle": None,
}


@dataclass(frozen=True)
class MeasurementDef:
    """What a measurement is.

    Attributes:
        id: stable snake_case ID.
        kind: ISO 20685-1 type: height, breadth, depth, length, small_girth,
            large_girth or angle.
        definition: ISO 8559-1 style definition (the function's docstring).
        unit: "mm" or "deg".
        seamly2d: the known name in Seamly2D's measurement catalogue, if any.
        freesewing: the name in FreeSewing's measurements, if any.
        bilateral: measured on both sides; the value is the mean of the sides.
    """

    id: str
    kind: str
    definition: str
    unit: str = "mm"
    seamly2d: str | None = None
    freesewing: str | None = None
    bilateral: bool = False

    @property
    def tolerance_mm(self) -> float | None:
        """ISO 20685-1 maximum allowable error for this measurement type."""
        return ISO_TOLERANCE_MM[self.kind]


@dataclass(frozen=True)
class Measurement:
    """One measurement of one scan.

    Attributes:
        id: the measurement ID (see :data:`CATALOGUE`).
        value: mm (deg for angles); None when it could not be taken.
        method: how it was taken, in a few words.
        landmarks: the landmark IDs it was taken from.
        sides: left and right values of a bilateral measurement.
        warnings: anything a user should know.
        missing_reason: why it is missing.
    """

    id: str
    value: float | None
    method: str = ""
    landmarks: tuple[str, ...] = ()
    sides: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
    missing_reason: str = ""

    @property
    def found(self) -> bool:
        """True when the measurement has a value."""
        return self.value is not None

    @property
    def definition(self) -> MeasurementDef:
        """The catalogue entry."""
        return CATALOGUE[self.id]

    def to_dict(self) -> dict:
        d = self.definition
        out = {"value": self.value, "unit": d.unit, "kind": d.kind, "tolerance_mm": d.tolerance_mm,
               "method": self.method, "landmarks": list(self.landmarks)}
        if self.sides:
            out["sides"] = dict(self.sides)
        if self.warnings:
            out["warnings"] = list(self.warnings)
        if not self.found:
            out["missing_reason"] = self.missing_reason
        return out


@dataclass(frozen=True)
class Taken:
    """What a measurement function returns: the value and how it was taken.

    Attributes:
        value: mm (deg for angles).
        method: how it was taken, in a few words.
        landmarks: the landmark IDs it was taken from.
        sides: left and right values of a bilateral measurement.
        warnings: anything a user should know.
    """

    value: float
    method: str
    landmarks: tuple[str, ...] = ()
    sides: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()


class Missing(ScanblockError, LookupError):
    """Raised by a measurement function that cannot take its measurement."""


#: Every measurement, in report order.
CATALOGUE: dict[str, MeasurementDef] = {}
#: The function computing each measurement.
FUNCTIONS: dict[str, Callable] = {}


def _definition(doc: str | None) -> str:
    first = (doc or "").strip().split("\n\n")[0]
    return " ".join(first.split())


def measurement(mid: str, kind: str, *, seamly2d: str | None = None, freesewing: str | None = None,
                unit: str = "mm", bilateral: bool = False) -> Callable:
    """Register a measurement function under ``mid`` (decorator)."""
    if kind not in ISO_TOLERANCE_MM:
        raise ValueError(f"unknown measurement kind {kind!r}")

    def wrap(fn: Callable) -> Callable:
        CATALOGUE[mid] = MeasurementDef(mid, kind, _definition(fn.__doc__), unit, seamly2d, freesewing, bilateral)
        FUNCTIONS[mid] = fn
        return fn

    return wrap
