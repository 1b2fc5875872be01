"""Front neck point (study neck step 4) on analytic sagittal profiles."""

import numpy as np

from landmarks.neck import _front_half, _innermost
from landmarks.params import NeckParams
from surfacing import ClosedCurve, Plane, SectionCurve

F0 = np.array([0.0, -150.0, 1400.0])  # front point of the minimum neck girth


def _leaning_profile(z_hollow=1320.0, depth=15.0, width=12.0, lean=1.0, thickness=120.0):
    """Sagittal loop of a neck leaning forward by ``lean`` (dy/dz, 45 deg at 1):
    the front runs backward as it falls, with a Gaussian hollow ``depth`` mm
    deep at ``z_hollow``; the back is ``thickness`` mm behind it."""
    z = np.linspace(1450.0, 1150.0, 600)
    front = F0[1] + (F0[2] - z) * lean + depth * np.exp(-(((z - z_hollow) / width) ** 2))
    back = front + thickness
    y = np.concatenate([front, back[::-1]])
    zz = np.concatenate([z, z[::-1]])
    plane = Plane.vertical(F0, 0.0)
    local = plane.to_local(np.column_stack([np.zeros_like(y), y, zz]))
    return SectionCurve(plane, ClosedCurve.fit(local[:, :2]), "torso")


def test_front_half_follows_the_lean():
    sag = _leaning_profile()
    pts = sag.points3d(np.arange(4096) / 4096)
    front = _front_half(pts, 2.0)
    band = (pts[:, 2] > 1200) & (pts[:, 2] < 1440)
    # at every height the front samples lie ahead of the back ones, far behind F0 lower down
    expect = pts[:, 1] < F0[1] + (F0[2] - pts[:, 2]) + 60.0
    assert np.array_equal(front[band], expect[band])


def test_innermost_point_of_a_forward_neck_is_the_hollow():
    p = NeckParams()
    found, (lo, hi) = _innermost(_leaning_profile(), F0, p, 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and lo <= found[2] <= hi
    # the hollow lies 95 mm behind F0: behind the upper neck's centre, which a
    # fixed front/back split at the neck's centre depth would have cut off
    assert found[1] > F0[1] + 60.0


def test_no_hollow_no_point():
    p = NeckParams()
    assert _innermost(_leaning_profile(depth=0.0), F0, p, 1.0) is None
