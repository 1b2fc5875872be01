"""Section planes with their own 2D coordinate systems."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n == 0:
        raise ParameterError("a plane direction must be a non-zero finite vector")
    return v / n


@dataclass(frozen=True)
class Plane:
    """A plane with an in-plane frame: local (u, v) = ((p - origin) . xdir, (p - origin) . ydir).

    ``ydir = normal x xdir``, so the local frame is right-handed seen from the
    side the normal points to.
    """

    origin: tuple[float, float, float]
    normal: tuple[float, float, float]
    xdir: tuple[float, float, float]

    @classmethod
    def make(cls, origin, normal, xdir) -> "Plane":
        """Plane through ``origin``; ``xdir`` is made orthogonal to ``normal``."""
        n = _unit(normal)
        x = np.asarray(xdir, dtype=float)
        x = _unit(x - (x @ n) * n)
        return cls(tuple(map(float, origin)), tuple(map(float, n)), tuple(map(float, x)))

    @classmethod
    def horizontal(cls, z: float) -> "Plane":
        """The plane z = const, local coordinates equal to world x, y."""
        return cls((0.0, 0.0, float(z)), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))

    @classmethod
    def tilted(cls, point, angle_deg: float) -> "Plane":
        """A horizontal plane through ``point`` tilted forward by ``angle_deg``:
        rotated about the subject's left-right (x) axis so that its front
        (-y side) goes down for positive angles."""
        a = np.radians(angle_deg)
        normal = (0.0, -np.sin(a), np.cos(a))
        return cls.make(point, normal, (1.0, 0.0, 0.0))

    @classmethod
    def vertical(cls, point, angle_deg: float = 0.0) -> "Plane":
        """A vertical plane through ``point``.  ``angle_deg`` = 0 is the sagittal
        plane (normal +x; local u = +y towards the back, v = +z up);
        90 is the coronal plane (normal -y).  Angles turn about +z."""
        a = np.radians(angle_deg)
        normal = (np.cos(a), -np.sin(a), 0.0)
        return cls.make(point, normal, np.cross((0.0, 0.0, 1.0), normal))

    @property
    def ydir(self) -> np.ndarray:
        """Second in-plane axis: normal x xdir."""
        n, x = self.normal, self.xdir
        return np.array([n[1] * x[2] - n[2] * x[1], n[2] * x[0] - n[0] * x[2], n[0] * x[1] - n[1] * x[0]])

    @property
    def is_horizontal(self) -> bool:
        """True for z = const planes whose local axes are world x and y."""
        return self.normal == (0.0, 0.0, 1.0) and self.xdir == (1.0, 0.0, 0.0)

    @property
    def offset(self) -> float:
        """Signed distance of the plane from the world origin along its normal."""
        return float(np.dot(self.origin, self.normal))

    def to_local(self, points: np.ndarray) -> np.ndarray:
        """Project (N, 3) world points to (N, 2) plane coordinates."""
        p = np.asarray(points, dtype=float)
        if self.is_horizontal:
            return p[:, :2] - np.asarray(self.origin[:2])
        d = p - np.asarray(self.origin)
        return np.column_stack([d @ np.asarray(self.xdir), d @ self.ydir])

    def to_world(self, uv: np.ndarray) -> np.ndarray:
        """Map (N, 2) plane coordinates to (N, 3) world points."""
        uv = np.asarray(uv, dtype=float)
        return np.asarray(self.origin) + uv[..., :1] * np.asarray(self.xdir) + uv[..., 1:2] * self.ydir

    def to_dict(self) -> dict:
        """JSON-ready description."""
        return {"origin": list(self.origin), "normal": list(self.normal), "xdir": list(self.xdir)}
