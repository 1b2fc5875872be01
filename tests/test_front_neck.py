"""Front neck point (study neck step 4) on analytic sagittal profiles."""

import numpy as np

from landmarks.neck import _front_half, _innermost
from landmarks.params import NeckParams
from surfacing import ClosedCurve, Plane, SectionCurve

F0 = np.array([0.0, -150.0, 1400.0])  # front point of the minimum neck girth


def _loop(z, front, thickness=120.0):
    """Sagittal loop whose front profile is ``front`` (y at heights ``z``,
    falling) and whose back is ``thickness`` mm behind it."""
    back = front + thickness
    y = np.concatenate([front, back[::-1]])
    zz = np.concatenate([z, z[::-1]])
    plane = Plane.vertical(F0, 0.0)
    local = plane.to_local(np.column_stack([np.zeros_like(y), y, zz]))
    return SectionCurve(plane, ClosedCurve.fit(local[:, :2]), "torso")


def _leaning_profile(z_hollow=1320.0, depth=15.0, width=12.0, lean=1.0):
    """A neck leaning forward by ``lean`` (dy/dz, 45 deg at 1): the front runs
    backward as it falls, with a Gaussian hollow ``depth`` mm deep at ``z_hollow``."""
    z = np.linspace(1450.0, 1150.0, 600)
    return _loop(z, F0[1] + (F0[2] - z) * lean + depth * np.exp(-(((z - z_hollow) / width) ** 2)))


def _forward_over_chest(z_corner=1290.0, chest_slope=0.25):
    """A neck leaning far forward over a heavy chest: from F0 the front runs
    back along a quarter sine, vertical at ``z_corner`` (95 mm behind F0), below
    which the chest comes forward ``chest_slope`` mm per mm."""
    z = np.linspace(1450.0, 1150.0, 600)
    s = np.clip((F0[2] - z) / (F0[2] - z_corner), 0.0, 1.0)
    front = F0[1] + 95.0 * np.sin(0.5 * np.pi * s) - np.clip(z_corner - z, 0.0, None) * chest_slope
    return _loop(z, front)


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
    found, (lo, hi), note = _innermost(_leaning_profile(), F0, p, 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and lo <= found[2] <= hi
    # the hollow lies 95 mm behind F0: behind the upper neck's centre, which a
    # fixed front/back split at the neck's centre depth would have cut off
    assert found[1] > F0[1] + 60.0
    # the profile still runs backward at the window's end: no most posterior
    # point of its own to replace the hollow
    assert note is None


def test_neck_leaning_over_the_chest_gives_its_most_posterior_point():
    sag = _forward_over_chest()
    found, (lo, hi), note = _innermost(sag, F0, NeckParams(), 1.0)
    assert abs(found[2] - 1290.0) < 3.0 and lo <= found[2] <= hi and note
    # the hull alone (a rise limit never reached) slides up the neck
    hull, _, none = _innermost(sag, F0, NeckParams(front_max_rise_mm=1e3), 1.0)
    assert hull[2] > 1300.0 and none is None


def test_hollow_of_a_leaning_neck_is_kept_when_the_chest_turns_late():
    # a real 15 mm hollow at 1320 on a neck leaning 45 deg; the chest starts
    # coming forward (0.25 mm/mm) only 12 mm above the window's end, 3 mm by it
    z = np.linspace(1450.0, 1150.0, 600)
    front = (F0[1] + (F0[2] - z) + 15.0 * np.exp(-(((z - 1320.0) / 12.0) ** 2))
             - 1.25 * np.clip(1262.0 - z, 0.0, None))
    found, _, note = _innermost(_loop(z, front), F0, NeckParams(), 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and note is None


def test_upright_hollow_is_its_own_most_posterior_point():
    found, _, note = _innermost(_leaning_profile(lean=0.0), F0, NeckParams(), 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and note is None


def test_no_hollow_no_point():
    p = NeckParams()
    assert _innermost(_leaning_profile(depth=0.0), F0, p, 1.0) is None
