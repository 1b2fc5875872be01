"""surfacing.planes: tilted and vertical planes, their axes and local coordinates."""

import numpy as np
import pytest

from surfacing import Plane


def test_tilted_and_vertical_planes():
    pl = Plane.tilted((0.0, 0.0, 100.0), 10.0)
    n = np.asarray(pl.normal)
    assert np.degrees(np.arccos(n[2])) == pytest.approx(10.0)
    assert n[1] < 0  # front (-y) goes down
    uv = np.array([[10.0, -5.0], [3.0, 7.0]])
    assert pl.to_local(pl.to_world(uv)) == pytest.approx(uv)
    sag = Plane.vertical((0.0, 0.0, 0.0), 0.0)
    assert sag.normal == pytest.approx((1.0, 0.0, 0.0))
    assert sag.xdir == pytest.approx((0.0, 1.0, 0.0))
    assert sag.ydir == pytest.approx((0.0, 0.0, 1.0))
    cor = Plane.vertical((0.0, 0.0, 0.0), 90.0)
    assert cor.normal == pytest.approx((0.0, -1.0, 0.0), abs=1e-12)
