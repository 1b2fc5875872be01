"""The crotch on analytic shapes: a torso of flat bottom at 500 mm on two legs
(vertical cylinders), the legs either apart up to the torso or touching
below it down to 350 mm (where they part).  The crotch is the torso's
bottom in both; where the thighs touch, the lowest downward-facing surface
is the bottom of their contact, and the notch rule finds the crotch."""

from types import SimpleNamespace

import numpy as np
import pytest

from surfacing import ScanParams
from surfacing.crotch import downward_surface, find_crotch, midline_notches

R_LEG, R_TORSO, BOTTOM, PART = 60.0, 150.0, 500.0, 350.0
VOXEL = 3.0


def _cylinder(p: np.ndarray, x: float, r: float, z0: float, z1: float) -> np.ndarray:
    """Signed distance to a vertical capped cylinder about (x, 0)."""
    d = np.stack([np.hypot(p[:, 0] - x, p[:, 1]) - r, np.maximum(z0 - p[:, 2], p[:, 2] - z1)], -1)
    return np.minimum(d.max(axis=1), 0.0) + np.linalg.norm(np.maximum(d, 0.0), axis=1)


def _body(touching: bool) -> SimpleNamespace:
    from skimage.measure import marching_cubes

    lo = np.array([-200.0, -170.0, -6.0])
    n = np.ceil((np.array([200.0, 170.0, 1006.0]) - lo) / VOXEL).astype(int) + 1
    g = np.stack(np.meshgrid(*[lo[i] + VOXEL * np.arange(n[i]) for i in range(3)], indexing="ij"), -1).reshape(-1, 3)
    parts = [_cylinder(g, 0.0, R_TORSO, BOTTOM, 1000.0)]
    for s in (-1.0, 1.0):
        if touching:  # 55 mm from the midline above PART (overlapping), 110 below
            parts += [_cylinder(g, 55.0 * s, R_LEG, PART, BOTTOM + 20.0), _cylinder(g, 110.0 * s, R_LEG, 0.0, PART)]
        else:
            parts.append(_cylinder(g, 110.0 * s, R_LEG, 0.0, BOTTOM + 20.0))
    sdf = np.min(parts, axis=0).reshape(n)
    v, f, _, _ = marching_cubes(sdf, 0.0, spacing=(VOXEL,) * 3)
    v = v + lo
    return SimpleNamespace(vertices=v, faces=f, face_cross=None, stature=float(v[:, 2].max()),
                           params=ScanParams(), is_point_cloud=False)


@pytest.fixture(scope="module", params=[False, True], ids=["apart", "touching"])
def body(request):
    return request.param, _body(request.param)


def test_notches_of_two_overlapping_circles():
    r, d = 60.0, 55.0
    t = np.linspace(0.0, 2 * np.pi, 2000, endpoint=False)
    a = np.column_stack([d + r * np.cos(t), r * np.sin(t)])
    keep = lambda q, sgn: q[sgn * q[:, 0] >= 0.0]  # noqa: E731 -- each circle's outer part
    ring = np.vstack([keep(a, 1.0), keep(a * [-1, 1], -1.0)])
    ring = ring[np.argsort(np.arctan2(ring[:, 1], ring[:, 0]))]
    ring3 = np.column_stack([ring, np.zeros(len(ring))])
    front, back = midline_notches([ring3])
    expected = r - np.sqrt(r * r - d * d)  # the union's edge at x = 0 against the hull's
    assert front == pytest.approx(expected, abs=0.2) and back == pytest.approx(expected, abs=0.2)
    assert midline_notches([ring3 + [150.0, 0.0, 0.0]]) is None  # not crossing the midline


def test_crotch_is_the_torso_bottom_whether_the_legs_touch_or_not(body):
    touching, scan = body
    z, found = find_crotch(scan)
    assert found
    assert z == pytest.approx(BOTTOM, abs=2 * VOXEL), z
    low = downward_surface(scan)
    if touching:  # the lowest downward surface is where the legs part: the notch rule finds the crotch
        assert low == pytest.approx(PART, abs=2 * VOXEL), low
    else:
        assert low == pytest.approx(BOTTOM, abs=2 * VOXEL), low


def test_the_notch_rule_is_used_only_where_the_thighs_touch(body):
    touching, scan = body
    from dataclasses import replace

    # a notch needed deeper than two touching 60 mm legs 55 mm off the midline make (72 mm): not touching
    deep = SimpleNamespace(**{**vars(scan), "params": replace(scan.params, crotch_notch_mm=100.0)})
    z, _ = find_crotch(deep)
    assert z == pytest.approx(PART if touching else BOTTOM, abs=2 * VOXEL), z
