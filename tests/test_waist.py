"""The back waist on analytic back profiles (landmarks/waist.py)."""

import numpy as np

from landmarks.waist import _deepest_below_back_plane
from surfacing import FitParams, OpenCurve


def _profile() -> OpenCurve:
    """A back centre profile (y back, z up) from 800 to 1400 mm: shoulder
    blades at 1350, a waist hollow at 1000, buttocks at 870 and a deeper fold
    below them at 820 (as on a heavy body whose crotch is found too low)."""
    z = np.linspace(800.0, 1400.0, 601)
    y = (80.0 + 25.0 * np.exp(-((z - 1350.0) / 60.0) ** 2) - 30.0 * np.exp(-((z - 1000.0) / 80.0) ** 2)
         + 40.0 * np.exp(-((z - 870.0) / 40.0) ** 2) - 60.0 * np.exp(-((z - 805.0) / 15.0) ** 2))
    return OpenCurve.fit(np.column_stack([y, z]), FitParams())


def test_the_point_keeps_to_the_height_window():
    prof = _profile()
    anywhere = _deepest_below_back_plane(prof, 0.5, 1.0)
    waist = _deepest_below_back_plane(prof, 0.5, 1.0, (900.0, 1200.0))
    low = _deepest_below_back_plane(prof, 0.5, 1.0, (880.0, 940.0))
    assert anywhere is not None and waist is not None and low is not None
    assert abs(anywhere[0][1] - 1000.0) < 15.0 and abs(waist[0][1] - 1000.0) < 15.0
    assert 880.0 <= low[0][1] <= 940.0  # a window below the hollow gives a point inside it, not the hollow
    assert _deepest_below_back_plane(prof, 0.5, 1.0, (800.0, 860.0)) is None  # below the back plane
    assert _deepest_below_back_plane(prof, 0.5, 1.0, (1500.0, 1600.0)) is None
