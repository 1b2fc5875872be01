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


def _tube_scan(with_cavity: bool):
    """A 'neck' tube of radius 60 mm (z 0-300) centred at y = 25 mm, and inside
    it, around the body axis, a closed tube of radius 15 mm (a mouth cavity)
    when asked."""
    from surfacing import Frame, Scan
    from surfacing.cleaning import CleaningReport

    outer = trimesh.creation.cylinder(radius=60, height=300, sections=128)
    outer.apply_translation([0.0, 25.0, 0.0])  # the cavity lies in front of the neck's centre
    parts = [outer]
    if with_cavity:
        inner = trimesh.creation.cylinder(radius=15, height=200, sections=64)
        inner.invert()  # faces the outer skin, as a cavity's wall does
        parts.insert(0, inner)
    m = trimesh.util.concatenate(parts)
    m.apply_translation([0.0, 0.0, 150.0])
    ident = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    return Scan(np.asarray(m.vertices), np.asarray(m.faces), Frame("mm", "+z", (0.0, -1.0, 0.0), ident, 1.0,
                                                                     (0.0, 0.0, 0.0)), CleaningReport())


@pytest.mark.parametrize("cavity", [False, True])
def test_the_torso_loop_is_the_skin_not_a_cavity_inside_it(cavity):
    from surfacing import Plane
    from surfacing.sections import horizontal_sections, plane_section

    scan = _tube_scan(cavity)
    sec = plane_section(scan, Plane.horizontal(150.0))
    assert len(sec.loops) == (2 if cavity else 1)
    assert sec.torso.area == pytest.approx(np.pi * 60.0**2, rel=0.01)
    for s in horizontal_sections(scan, 100.0, 200.0):
        assert s.torso.area == pytest.approx(np.pi * 60.0**2, rel=0.01)
