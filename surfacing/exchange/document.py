"""A CAD document: named points, curves, surfaces and meshes on layers.

It is what the writers of :mod:`.writers` take, whatever the format; the
geometry stays exact (the fits' own knots and control points).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np


class Placement(Protocol):
    """Where a 2D curve lies: maps its (n, 2) points to (n, 3) world points."""

    def to_world(self, uv: np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True, eq=False)
class CadPoint:
    """A named point.

    Attributes:
        name: its name in the file.
        xyz: (3,) float, in the document's units.
        layer: the layer it goes on.
    """

    name: str
    xyz: np.ndarray
    layer: str = "points"


@dataclass(frozen=True, eq=False)
class CadCurve:
    """A named B-spline curve (:class:`~surfacing.ClosedCurve` or
    :class:`~surfacing.OpenCurve`), placed in 3D by ``placement`` (None for a
    curve whose control points are already 3D)."""

    name: str
    curve: Any
    placement: Placement | None = None
    layer: str = "curves"


@dataclass(frozen=True, eq=False)
class CadSurface:
    """A named :class:`~surfacing.BSplineSurface`."""

    name: str
    surface: Any
    layer: str = "surfaces"


@dataclass(frozen=True, eq=False)
class CadMesh:
    """A named triangle mesh: vertices (n, 3) float, faces (m, 3) int."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    layer: str = "scan"


@dataclass(frozen=True, eq=False)
class CadDocument:
    """Everything one CAD file holds.

    Attributes:
        name: the document's (STEP assembly's) name.
        units: "mm", "cm", "m" or "in".
        points, curves, surfaces, meshes: the named items.
        layers: layers created first, in this order (others follow as used).
    """

    name: str = "body"
    units: str = "mm"
    points: tuple[CadPoint, ...] = ()
    curves: tuple[CadCurve, ...] = ()
    surfaces: tuple[CadSurface, ...] = ()
    meshes: tuple[CadMesh, ...] = ()
    layers: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        if self.units not in ("mm", "cm", "m", "in"):
            raise ValueError(f"units must be mm, cm, m or in, not {self.units!r}")
