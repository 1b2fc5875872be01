"""landmarks.measurements.paths: surface paths on analytic curves, along the
curve and as a taut tape."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from landmarks.measurements.paths import arc_between
from surfacing import ClosedCurve, Plane, SectionCurve


def _curve(points: np.ndarray) -> SectionCurve:
    return SectionCurve(Plane.horizontal(0.0), ClosedCurve.fit(points))


def test_arc_on_a_circle_is_r_theta():
    t = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    c = _curve(np.column_stack([150 * np.cos(t), 150 * np.sin(t)]))
    arc = arc_between(c, (150, 0, 0), (0, 150, 0), (1, 1, 0))
    assert arc.length == pytest.approx(150 * np.pi / 2, rel=1e-3)
    assert arc.taut_length == pytest.approx(150 * np.pi / 2, rel=1e-3)  # convex: the tape lies on it
    other = arc_between(c, (150, 0, 0), (0, 150, 0), (-1, -1, 0))
    assert other.length == pytest.approx(150 * 3 * np.pi / 2, rel=1e-3)
    assert arc_between(c, (150, 0, 0), (0, 150, 0)).length == pytest.approx(arc.length)  # shorter


def test_taut_length_bridges_a_hollow():
    # a peanut: r = 100 (1 + 0.6 cos 2t) is concave near t = +-90 deg
    t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    r = 100 * (1 + 0.6 * np.cos(2 * t))
    pts = np.column_stack([r * np.cos(t), r * np.sin(t)])
    c = _curve(pts)
    a, b = pts[np.argmin(np.abs(t - np.radians(20)))], pts[np.argmin(np.abs(t - np.radians(160)))]
    arc = arc_between(c, (*a, 0), (*b, 0), (0, 1, 0))
    # truth from the analytic points: the hull of the analytic arc minus its chord
    sel = (t >= np.radians(20)) & (t <= np.radians(160))
    q = pts[sel]
    truth = ConvexHull(q).area - np.linalg.norm(q[-1] - q[0])
    surface = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    assert arc.taut_length == pytest.approx(truth, rel=5e-3)
    assert arc.length == pytest.approx(surface, rel=5e-3)
    assert arc.taut_length < arc.length - 10.0  # the hollow is really bridged
