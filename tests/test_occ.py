"""surfacing.exchange.occ: exact conversion of fitted curves to geomdl,
OpenCascade, build123d and cadquery, and of a sample's surfaces and curves to
build123d and cadquery shapes for scripting."""

import numpy as np
import pytest

from surfacing import ClosedCurve, OpenCurve, Plane
from surfacing.exchange import to_geomdl, to_occ_curve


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


@pytest.fixture(scope="module")
def average(landmark_results, sample_surfaces):
    return landmark_results["female_average"], sample_surfaces["female_average"]


def test_build123d_shapes_for_scripting(average):
    from surfacing.exchange import to_build123d, to_build123d_face

    r, surfs = average
    face = to_build123d_face(surfs["torso"])
    assert face.is_valid and face.area > 3e5
    c = r.curves["waistline"]
    edge = to_build123d(c.curve, c.plane)
    assert edge.length == pytest.approx(c.girth, rel=1e-6)


def test_cadquery_shapes_for_scripting(average):
    from surfacing import to_cadquery

    r, surfs = average
    face = to_cadquery(surfs["neck"])
    assert face.isValid() and face.Area() > 1e4
    c = r.curves["neck_line"]
    assert to_cadquery(c.curve, c.plane).Length() == pytest.approx(c.girth, rel=1e-6)
