"""Slicing, bridging of scan holes, planes and exact CAD conversion."""

import numpy as np
import pytest
import trimesh

from shapes import ellipse_perimeter, elliptic_cylinder
from surfacing import ClosedCurve, OpenCurve, Plane, SectionParams, close_chains, slice_mesh
from surfacing.exchange import to_geomdl, to_occ_curve


def test_stack_matches_trimesh_section():
    m = trimesh.creation.icosphere(5, radius=200.0)
    z = np.arange(-190.0, 191.0, 2.0)
    ch = slice_mesh(m.vertices, m.faces, np.array([0.0, 0.0, 1.0]), z)
    assert ch.closed.all()
    for k in (0, 47, 95, 150, len(z) - 1):
        (pts, closed), = ch.chains_of(k)
        ref = m.section(plane_origin=[0, 0, z[k]], plane_normal=[0, 0, 1])
        ref_len = float(sum(e.length(ref.vertices) for e in ref.entities))
        mine = np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1).sum()
        assert mine == pytest.approx(ref_len, rel=1e-9)
        assert np.allclose(pts[:, 2], z[k])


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


def test_tilted_section_of_cylinder_is_an_ellipse():
    m = elliptic_cylinder(150.0, 150.0, segments=512, rings=200)
    pl = Plane.tilted((0.0, 0.0, 200.0), 20.0)
    ch = slice_mesh(m.vertices, m.faces, np.asarray(pl.normal), np.array([pl.offset]))
    (loop,) = close_chains([(pl.to_local(p), c) for p, c in ch.chains_of(0)], SectionParams())
    c = ClosedCurve.fit(loop.points)
    b = 150.0 / np.cos(np.radians(20.0))
    assert c.length == pytest.approx(ellipse_perimeter(150.0, b), rel=1e-3)


def _closed_curve():
    th = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    return ClosedCurve.fit(np.column_stack([150 * np.cos(th) + 10 * np.cos(3 * th), 100 * np.sin(th)]))


def test_geomdl_conversion_is_exact():
    c = _closed_curve()
    u = np.linspace(0, 1, 97, endpoint=False)
    pl = Plane.tilted((5.0, 6.0, 700.0), 7.0)
    g = to_geomdl(c, pl)
    assert g.degree == 3 and len(g.ctrlpts) == len(c.ctrl) + 3
    assert np.abs(np.array(g.evaluate_list(list(u))) - pl.to_world(c(u))).max() < 1e-6
    o = OpenCurve.fit(np.column_stack([np.linspace(0, 100, 50), np.sin(np.linspace(0, 3, 50)) * 10]))
    go = to_geomdl(o)
    assert np.abs(np.array(go.evaluate_list(list(u)))[:, :2] - o(u)).max() < 1e-6


def test_occ_conversion_is_exact():
    from OCP.gp import gp_Pnt

    c = _closed_curve()
    pl = Plane.horizontal(1234.0)
    occ = to_occ_curve(c, pl)
    assert occ.IsPeriodic() and occ.NbPoles() == len(c.ctrl) and occ.Degree() == 3
    u = np.linspace(0, 1, 97, endpoint=False)
    pts = []
    for x in u:
        p = gp_Pnt()
        occ.D0(float(x), p)
        pts.append([p.X(), p.Y(), p.Z()])
    assert np.abs(np.array(pts) - pl.to_world(c(u))).max() < 1e-6
    # the OCCT poles are the fitted control points themselves (rolled), not a refit
    poles = np.array([[occ.Pole(i).X(), occ.Pole(i).Y()] for i in range(1, occ.NbPoles() + 1)])
    assert np.abs(np.roll(poles, -3, axis=0) - c.ctrl).max() < 1e-12


def test_build123d_edge_length():
    from surfacing import to_build123d

    c = _closed_curve()
    e = to_build123d(c, Plane.horizontal(0.0))
    assert e.length == pytest.approx(c.length, rel=1e-6)
    assert e.is_closed
