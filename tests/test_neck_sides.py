"""The temporary side neck points of the step-3 section, on an analytic
egg-shaped neck section (wider at the back) whose extreme points and centroid
crossing are known."""

import numpy as np
import pytest

from landmarks.neck import _temporary_sides
from landmarks.params import NeckParams, ParameterError
from surfacing import ClosedCurve, Plane, SectionCurve

Z = 1380.0
X0 = 25.0   # the neck off the x = 0 plane: the sides are split at the section's own centroid


def egg(t):
    return np.column_stack([X0 + 60.0 * np.cos(t) * (1.0 + 0.3 * np.sin(t)), 50.0 * np.sin(t)])


@pytest.fixture(scope="module")
def section():
    t = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    return SectionCurve(Plane.horizontal(Z), ClosedCurve.fit(egg(t)), "torso")


def test_extreme_sides_are_the_widest_points(section):
    t = np.linspace(0.0, 2 * np.pi, 200001)
    e = egg(t)
    l, r = _temporary_sides(section, NeckParams())
    assert l[0] == pytest.approx(e[:, 0].max(), abs=0.05) and r[0] == pytest.approx(e[:, 0].min(), abs=0.05)
    assert l[1] == pytest.approx(e[np.argmax(e[:, 0]), 1], abs=1.5)     # towards the back (+y)
    assert l[1] > 10.0 and l[2] == pytest.approx(Z)


def test_mid_depth_sides_cross_the_centroid_plane(section):
    cy = float(section.curve.centroid[1])
    l, r = _temporary_sides(section, NeckParams(temporary_side="mid_depth"))
    assert l[1] == pytest.approx(cy, abs=1e-6) and r[1] == pytest.approx(cy, abs=1e-6)
    # the egg at y = cy: sin t = cy / 50, x = +-60 cos t (1 + 0.3 sin t)
    s = cy / 50.0
    half = 60.0 * np.sqrt(1 - s * s) * (1 + 0.3 * s)
    assert l[0] == pytest.approx(X0 + half, abs=0.05)
    assert r[0] == pytest.approx(X0 - half, abs=0.05)
    e = egg(np.linspace(0.0, 2 * np.pi, 200001))
    x, y = e[:-1, 0], e[:-1, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    assert cy == pytest.approx(((y + yn) * cross).sum() / (3.0 * cross.sum()), abs=0.05)  # polygon centroid
    assert abs(cy - e[np.argmax(e[:, 0]), 1]) > 5.0   # not the depth of the extreme points


def test_temporary_side_is_checked():
    with pytest.raises(ParameterError):
        NeckParams(temporary_side="widest")
