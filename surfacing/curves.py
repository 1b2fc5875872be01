"""Smooth B-spline curves and their analysis: length, girth, tangent,
curvature, and finders for the geometric features landmarks are defined by.

Curves are plain containers of knots and control points (cubic, non-rational)
wrapped around :class:`scipy.interpolate.BSpline`; every finder returns curve
parameters located by root finding on the spline's own derivatives, not by
picking sample points.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.interpolate import BSpline
from scipy.optimize import brentq

from .fitting import FitParams, fit_open, periodic_coefficients, periodic_knots
from .periodic import PeriodicFit, fit_periodic, fit_periodic_many
from .hull import hull_perimeters
from .polygons import area_centroid, signed_area

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)
#: The tape girth is the hull of the curve sampled at this many points at least...
TAPE_MIN_SAMPLES = 4096
#: ...and at this many per control point (a long curve with many).
TAPE_SAMPLES_PER_CTRL = 16


class _CurveBase:
    """Shared evaluation and analysis of cubic B-spline curves in 2D or 3D."""

    degree = 3
    closed: bool

    @property
    def domain(self) -> tuple[float, float]:
        return (0.0, 1.0)

    @cached_property
    def _d1(self) -> BSpline:
        return self.spline.derivative(1)

    @cached_property
    def _d2(self) -> BSpline:
        return self.spline.derivative(2)

    @cached_property
    def _d3(self) -> BSpline:
        return self.spline.derivative(3)

    def __call__(self, u) -> np.ndarray:
        """Points at parameters u (scalar -> (D,), array -> (N, D))."""
        return self.spline(self._wrap(u))

    evaluate = __call__

    def derivative(self, u, order: int = 1) -> np.ndarray:
        """Derivative vectors of the given order at u."""
        s = {1: self._d1, 2: self._d2, 3: self._d3}[order]
        return s(self._wrap(u))

    def _wrap(self, u):
        u = np.asarray(u, dtype=float)
        return np.mod(u, 1.0) if self.closed else np.clip(u, 0.0, 1.0)

    @cached_property
    def _spans(self) -> np.ndarray:
        t = np.unique(self.spline.t)
        return t[(t >= 0.0) & (t <= 1.0)]

    def sample(self, n: int = 512) -> np.ndarray:
        """n points at uniform parameter steps (closed curves omit the end point)."""
        u = np.arange(n) / n if self.closed else np.linspace(0.0, 1.0, n)
        return self(u)

    def arc_length(self, u0: float = 0.0, u1: float = 1.0) -> float:
        """Arc length between two parameters (Gauss-Legendre on every knot span)."""
        if u1 < u0:
            u0, u1 = u1, u0
        t = self._spans
        br = np.concatenate([[u0], t[(t > u0) & (t < u1)], [u1]])
        a, b = br[:-1], br[1:]
        x = 0.5 * (b - a)[:, None] * (_GAUSS_X[None, :] + 1.0) + a[:, None]
        sp = np.linalg.norm(self._d1(x.ravel()), axis=1).reshape(x.shape)
        return float(np.sum(0.5 * (b - a)[:, None] * _GAUSS_W[None, :] * sp))

    @cached_property
    def length(self) -> float:
        """Total arc length (the girth of a closed section)."""
        return self.arc_length(0.0, 1.0)

    # --- local geometry (2D curves) ---------------------------------------
    def tangent_angle(self, u) -> np.ndarray:
        """Direction of the tangent, radians from +x (2D curves)."""
        d = self.derivative(u, 1)
        return np.arctan2(d[..., 1], d[..., 0])

    def curvature(self, u) -> np.ndarray:
        """Signed curvature (1/mm); positive where a 2D curve turns left."""
        d1 = self.derivative(u, 1)
        d2 = self.derivative(u, 2)
        cr = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        return cr / np.linalg.norm(d1, axis=-1) ** 3

    def _curvature_slope(self, u) -> np.ndarray:
        d1, d2, d3 = (self.derivative(u, k) for k in (1, 2, 3))
        cr = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        dcr = d1[..., 0] * d3[..., 1] - d1[..., 1] * d3[..., 0]
        sp2 = np.sum(d1 * d1, axis=-1)
        return dcr * sp2 - 3.0 * cr * np.sum(d1 * d2, axis=-1)

    # --- root finding ------------------------------------------------------
    def _roots(self, f, n: int, within: tuple[float, float] | None = None) -> np.ndarray:
        """Parameters where the scalar function f changes sign, refined by brentq."""
        lo, hi = within if within is not None else (0.0, 1.0)
        if self.closed and within is not None and hi < lo:
            hi += 1.0
        u = np.linspace(lo, hi, n + 1) if (not self.closed or within is not None) else np.arange(n + 1) / n
        v = f(u)
        idx = np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)
        out = []
        for i in idx:
            out.append(brentq(lambda x: float(f(np.array([x]))[0]), u[i], u[i + 1], xtol=1e-12))
        out.extend(u[:-1][v[:-1] == 0.0].tolist())
        r = np.sort(np.asarray(out, dtype=float))
        return np.mod(r, 1.0) if self.closed else r

    def _grid(self) -> int:
        return max(256, 8 * (len(self._spans) - 1))

    def roots(self, f, within: tuple[float, float] | None = None) -> np.ndarray:
        """Parameters where a scalar function of the parameter, ``f(u)`` (vectorised),
        changes sign: sampled finely enough for the knot spacing, refined by brentq."""
        return self._roots(f, self._grid(), within)

    def curvature_extrema(self, kind: str = "max", within: tuple[float, float] | None = None) -> np.ndarray:
        """Parameters of local curvature maxima ("max"), minima ("min") or both."""
        r = self._roots(self._curvature_slope, self._grid(), within)
        if kind == "both" or len(r) == 0:
            return r
        eps = 1e-6
        up = self._curvature_slope(r + eps) if not self.closed else self._curvature_slope(np.mod(r + eps, 1))
        return r[up < 0] if kind == "max" else r[up > 0]

    def inflections(self, within: tuple[float, float] | None = None) -> np.ndarray:
        """Parameters where the signed curvature changes sign."""
        def f(u):
            d1 = self.derivative(u, 1)
            d2 = self.derivative(u, 2)
            return d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]

        return self._roots(f, self._grid(), within)

    def tangent_parallel(self, direction, within: tuple[float, float] | None = None) -> np.ndarray:
        """Parameters where the tangent is parallel to ``direction``: the points where
        the curve's tangent direction turns through it (local extremes across it)."""
        d = np.asarray(direction, dtype=float)
        nrm = np.array([-d[1], d[0]])
        return self._roots(lambda u: self.derivative(u, 1)[..., :2] @ nrm, self._grid(), within)

    def extremes_along(self, direction, within: tuple[float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Local maxima and minima of the projection on ``direction``.

        Returns:
            (maxima parameters, minima parameters)
        """
        d = np.asarray(direction, dtype=float)
        r = self._roots(lambda u: self.derivative(u, 1)[..., : len(d)] @ d, self._grid(), within)
        if len(r) == 0:
            return r, r
        sec = self.derivative(r, 2)[..., : len(d)] @ d
        return r[sec < 0], r[sec > 0]

    def extreme_param(self, direction, within: tuple[float, float] | None = None) -> float:
        """Parameter of the point furthest along ``direction`` ("most prominent";
        pass the opposite direction for "most recessed").

        Args:
            direction: (d,) float, in the curve's own coordinates.
            within: a parameter range to search (None: the whole curve).
        """
        d = np.asarray(direction, dtype=float)
        cands = list(self.extremes_along(d, within)[0])
        if within is not None:
            cands += [within[0] % 1.0 if self.closed else within[0], within[1] % 1.0 if self.closed else within[1]]
        elif not self.closed:
            cands += [0.0, 1.0]
        if not cands:
            u = np.linspace(0, 1, self._grid())
            cands = [u[int(np.argmax(self(u)[:, : len(d)] @ d))]]
        c = np.asarray(cands, dtype=float)
        return float(c[int(np.argmax(self(c)[:, : len(d)] @ d))])

    def extreme_point(self, direction, within: tuple[float, float] | None = None) -> np.ndarray:
        """The point furthest along ``direction``: (d,) float (see :meth:`extreme_param`)."""
        return self(self.extreme_param(direction, within))

    def closest_param(self, point) -> float:
        """Parameter of the curve point nearest ``point``."""
        p = np.asarray(point, dtype=float)
        u = np.arange(self._grid() * 2) / (self._grid() * 2) if self.closed else np.linspace(0, 1, self._grid() * 2)
        i = int(np.argmin(np.linalg.norm(self(u) - p, axis=1)))
        x = float(u[i])
        for _ in range(20):  # Newton on (C - p) . C' = 0
            c, d1, d2 = self(x), self.derivative(x, 1), self.derivative(x, 2)
            f = float((c - p) @ d1)
            g = float(d1 @ d1 + (c - p) @ d2)
            if g <= 0:
                break
            step = f / g
            x = x - step
            x = x % 1.0 if self.closed else min(max(x, 0.0), 1.0)
            if abs(step) < 1e-13:
                break
        return x


@dataclass(frozen=True, eq=False)
class ClosedCurve(_CurveBase):
    """Periodic cubic B-spline curve on uniform knots over u in [0, 1).

    Attributes:
        ctrl: (K, D) periodic control points (the first is not repeated).
        noise: noise estimated in the fitted data, mm.
        lam: penalty weight chosen for the fit.
        rms: RMS residual of the fit, mm.
    """

    ctrl: np.ndarray
    noise: float = 0.0
    lam: float = 0.0
    rms: float = 0.0
    closed: bool = field(default=True, init=False)

    @classmethod
    def fit(cls, points: np.ndarray, params: FitParams = FitParams()) -> "ClosedCurve":
        """Fit an ordered closed loop of (N, 2) points."""
        return cls._of(fit_periodic(points, params))

    @classmethod
    def fit_many(cls, loops: list[np.ndarray], params: FitParams = FitParams()) -> list["ClosedCurve"]:
        """Fit many ordered closed loops of (N_i, 2) points at once (each as :meth:`fit` would)."""
        return [cls._of(r) for r in fit_periodic_many(loops, params)]

    @classmethod
    def _of(cls, r: PeriodicFit) -> "ClosedCurve":
        return cls(ctrl=r.ctrl, noise=r.noise, lam=r.lam, rms=r.rms)

    @property
    def knots(self) -> np.ndarray:
        """The K + 1 distinct knots 0, 1/K, ..., 1 of the periodic spline."""
        return np.arange(len(self.ctrl) + 1) / len(self.ctrl)

    @cached_property
    def spline(self) -> BSpline:
        k = len(self.ctrl)
        return BSpline(periodic_knots(k), periodic_coefficients(self.ctrl), 3, extrapolate="periodic")

    @cached_property
    def area(self) -> float:
        """Signed enclosed area (positive counter-clockwise), 2D curves."""
        return signed_area(self.sample(4096))

    @cached_property
    def centroid(self) -> np.ndarray:
        """Area centroid of a 2D closed curve."""
        return area_centroid(self.sample(4096))

    @cached_property
    def tape_length(self) -> float:
        """Girth as a tape measure takes it: the perimeter of the convex hull."""
        return float(tape_lengths([self])[0])

    def _tape_samples(self) -> np.ndarray:
        """(n, 2) the samples whose hull is the tape girth."""
        return self.sample(max(TAPE_MIN_SAMPLES, TAPE_SAMPLES_PER_CTRL * len(self.ctrl)))[:, :2]


@dataclass(frozen=True, eq=False)
class OpenCurve(_CurveBase):
    """Clamped cubic B-spline curve over u in [0, 1] (profiles, lines on the body).

    Attributes:
        knots: full clamped knot vector.
        ctrl: (n, D) control points.
        noise: noise estimated in the fitted data.
    """

    knots: np.ndarray
    ctrl: np.ndarray
    noise: float = 0.0
    closed: bool = field(default=False, init=False)

    @classmethod
    def fit(cls, points: np.ndarray, params: FitParams = FitParams()) -> "OpenCurve":
        """Fit an ordered open polyline of (N, D) points."""
        t, c, s = fit_open(points, params)
        return cls(knots=t, ctrl=c, noise=s)

    @cached_property
    def spline(self) -> BSpline:
        return BSpline(np.asarray(self.knots, dtype=float), np.asarray(self.ctrl, dtype=float), 3)


def tape_lengths(curves: list[ClosedCurve]) -> np.ndarray:
    """(n,) the tape girths (:attr:`ClosedCurve.tape_length`) of many curves, their
    hulls taken in one call; each is kept on its curve as its tape length."""
    todo = [c for c in curves if "tape_length" not in c.__dict__]
    for c, v in zip(todo, hull_perimeters([c._tape_samples() for c in todo])):
        c.__dict__["tape_length"] = float(v)  # where functools.cached_property keeps it
    return np.array([c.__dict__["tape_length"] for c in curves])
