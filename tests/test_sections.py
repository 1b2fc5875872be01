"""surfacing.sections: chains closed into loops, counter-clockwise and apart, and a
scan hole bridged and flagged."""

import numpy as np
import pytest
import trimesh

from shapes import ellipse_perimeter, elliptic_cylinder
from surfacing import ClosedCurve, SectionParams, close_chains, slice_mesh


def test_loops_counter_clockwise_and_separate():
    a = trimesh.creation.cylinder(radius=60, height=300, sections=128)
    b = a.copy()
    b.apply_translation([300, 0, 0])
    m = trimesh.util.concatenate([a, b])
    ch = slice_mesh(m.vertices, m.faces, np.array([0.0, 0.0, 1.0]), np.array([0.0, 10.0]))
    loops = close_chains([(p[:, :2], c) for p, c in ch.chains_of(0)], SectionParams())
    assert len(loops) == 2
    assert all(not lp.bridged for lp in loops)
    cents = sorted(lp.centroid[0] for lp in loops)
    assert cents == pytest.approx([0.0, 300.0], abs=1e-6)
    for lp in loops:
        x, y = lp.points[:, 0], lp.points[:, 1]
        assert np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0


def test_hole_is_bridged_and_flagged():
    m = elliptic_cylinder(160.0, 120.0, segments=256, rings=110)
    c = m.triangles_center
    keep = ~((c[:, 0] > 100) & (np.abs(c[:, 2] - 200) < 40))  # a 'scanner hole' on the side
    ch = slice_mesh(m.vertices, m.faces[keep], np.array([0.0, 0.0, 1.0]), np.array([200.0, 300.0]))
    (holed,) = close_chains([(p[:, :2], cl) for p, cl in ch.chains_of(0)], SectionParams())
    (whole,) = close_chains([(p[:, :2], cl) for p, cl in ch.chains_of(1)], SectionParams())
    assert holed.bridged and not whole.bridged
    assert holed.gap_mm > 100
    # the bridge is a straight chord; the fit spans it and stays closed
    curve = ClosedCurve.fit(holed.points)
    assert curve.length < ellipse_perimeter(160.0, 120.0)
    assert curve.length > 0.9 * ellipse_perimeter(160.0, 120.0)
