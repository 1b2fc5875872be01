"""Body surfaces against analytic shapes and the scans, and the CAD files read
back by OpenCascade (STEP, IGES) and rhino3dm (.3dm)."""

import numpy as np
import pytest

from landmarks import find_landmarks
from landmarks.body_cad import body_surfaces, cad_document, landmark_layer
from surfacing.exchange import write_3dm, write_iges, write_step
from surfacing import prepare_scan
from surfacing.surface import SurfaceParams, loft


@pytest.fixture(scope="module")
def average(average_path):
    r = find_landmarks(prepare_scan(average_path))
    return r, body_surfaces(r)


def _ellipse_axes(z):
    return 150.0 + 0.1 * (z - 1000.0) + 10 * np.sin(z / 40.0), 110.0 - 0.05 * (z - 1000.0)


def test_loft_of_analytic_sections_is_the_analytic_surface():
    zs = np.arange(900.0, 1101.0, 2.0)
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    loops = []
    for z in zs:
        a, b = _ellipse_axes(z)
        loops.append((z, np.column_stack([a * np.cos(t), b * np.sin(t)])))
    s = loft(loops, SurfaceParams(u_ctrl=96, v_knot_spacing_mm=4.0))
    rng = np.random.default_rng(3)
    p = s(rng.random(2000), rng.uniform(0.02, 0.98, 2000))
    a, b = _ellipse_axes(p[:, 2])
    r = np.hypot(p[:, 0] / a, p[:, 1] / b)  # 1 on the analytic surface
    assert np.abs(r - 1).max() * 110.0 < 0.05  # mm, roughly
    # periodic: the seam closes with a continuous tangent
    v = np.linspace(0.05, 0.95, 9)
    g0, g1 = s.grid([0.0, 1e-6], v), s.grid([1 - 1e-6, 1.0 - 2e-6], v)
    assert np.abs(g0[:, 0] - s.grid([1.0], v)[:, 0]).max() < 1e-9
    d_after, d_before = g0[:, 1] - g0[:, 0], g1[:, 0] - g1[:, 1]
    assert np.allclose(d_after, d_before, atol=1e-8)
    # the seam is at the back (+y) of every section
    assert (s.grid([0.0], v)[:, 0, 1] > 100.0).all()


@pytest.mark.parametrize("name", ["female_thin", "female_high_bmi"])
def test_torso_surface_p95_within_1_6_mm(sample_paths, name):
    path = next(p for p in sample_paths if p.stem == name)
    t = body_surfaces(find_landmarks(prepare_scan(path)))["torso"]
    # p95 1.51 mm on female_thin, whose torso ends at a front neck point 11 mm below the
    # shoulder tops (the top sections cut through the shoulder slopes)
    assert t.deviation["p95_mm"] <= 1.6 and t.deviation["mean_mm"] < 0.6 and t.deviation["n"] > 1000


def test_torso_and_neck_surfaces_fit_the_scan(average):
    _, surfs = average
    t, n = surfs["torso"], surfs["neck"]
    assert t.deviation["mean_mm"] < 0.6 and t.deviation["p95_mm"] <= 1.5
    assert n.deviation["p95_mm"] < 1.5 and n.deviation["n"] > 200
    assert t.z_range[1] == pytest.approx(n.z_range[0], abs=1e-6)  # they meet at the front neck point
    ring_t, ring_n = t.grid(np.linspace(0, 1, 90, endpoint=False), [1.0])[0], n.grid(np.linspace(0, 1, 90, endpoint=False), [0.0])[0]
    # the same section, fitted twice (as the end of each loft: 2.3 mm apart at worst, near
    # the shoulders, where the sections change fastest with height)
    assert np.abs(ring_t - ring_n).max() < 2.5


def _xcaf_read(path):
    from OCP.STEPCAFControl import STEPCAFControl_Reader
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDF import TDF_LabelSequence
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    rd = STEPCAFControl_Reader()
    rd.SetNameMode(True)
    rd.ReadFile(str(path))
    assert rd.Transfer(doc)
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    labels = TDF_LabelSequence()
    tool.GetShapes(labels)
    out = {}
    for i in range(1, labels.Length() + 1):
        lab = labels.Value(i)
        nm = TDataStd_Name()
        if lab.FindAttribute(TDataStd_Name.GetID_s(), nm):
            out.setdefault(nm.Get().ToExtString(), []).append(tool.GetShape_s(lab))
    return out


def _curve_of(edge):
    from OCP.BRep import BRep_Tool
    from OCP.TopoDS import TopoDS

    return BRep_Tool.Curve_s(TopoDS.Edge_s(edge), 0.0, 1.0)


def test_step_names_points_curves_and_surfaces(average, tmp_path):
    from OCP.BRep import BRep_Tool
    from OCP.GeomAPI import GeomAPI_ProjectPointOnCurve, GeomAPI_ProjectPointOnSurf
    from OCP.gp import gp_Pnt
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_VERTEX
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    r, surfs = average
    doc = cad_document(r, surfs)
    f = tmp_path / "body.step"
    write_step(doc, f)
    shapes = _xcaf_read(f)
    for pt in doc.points:
        lid, p = pt.name, pt.xyz
        exp = TopExp_Explorer(shapes[lid][0], TopAbs_VERTEX)
        v = BRep_Tool.Pnt_s(TopoDS.Vertex_s(exp.Current()))
        assert np.allclose([v.X(), v.Y(), v.Z()], p, rtol=1e-6, atol=1e-9), lid
    for cc in doc.curves:
        name, curve, pl = cc.name, cc.curve, cc.placement
        sh = shapes[name][0]
        exp = TopExp_Explorer(sh, TopAbs_EDGE)
        c = _curve_of(exp.Current())
        pts = pl.to_world(curve(np.linspace(0, 1, 25, endpoint=False)))
        for q in pts:
            d = GeomAPI_ProjectPointOnCurve(gp_Pnt(*map(float, q)), c).LowerDistance()
            assert d < 1e-6, (name, d)
    for cs in doc.surfaces:
        name, s = cs.name, cs.surface
        exp = TopExp_Explorer(shapes[name][0], TopAbs_FACE)
        srf = BRep_Tool.Surface_s(TopoDS.Face_s(exp.Current()))
        rng = np.random.default_rng(0)
        for q in s(rng.random(30), rng.random(30)):
            assert GeomAPI_ProjectPointOnSurf(gp_Pnt(*map(float, q)), srf).LowerDistance() < 1e-6


def test_iges_reads_back(average, tmp_path):
    from OCP.BRep import BRep_Tool
    from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
    from OCP.gp import gp_Pnt
    from OCP.IGESControl import IGESControl_Reader
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    r, surfs = average
    doc = cad_document(r, surfs, section_every_mm=0)
    f = tmp_path / "body.igs"
    write_iges(doc, f)
    rd = IGESControl_Reader()
    rd.ReadFile(str(f))
    rd.TransferRoots()
    shape = rd.OneShape()
    faces = []
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    while exp.More():
        faces.append(BRep_Tool.Surface_s(TopoDS.Face_s(exp.Current())))
        exp.Next()
    assert len(faces) == len(doc.surfaces)
    n_edges = 0
    exp = TopExp_Explorer(shape, TopAbs_EDGE)
    while exp.More():
        n_edges += 1
        exp.Next()
    assert n_edges >= len(doc.curves)
    rng = np.random.default_rng(1)
    for s in (cs.surface for cs in doc.surfaces):
        for q in s(rng.random(20), rng.random(20)):
            d = min(GeomAPI_ProjectPointOnSurf(gp_Pnt(*map(float, q)), f_).LowerDistance() if
                    GeomAPI_ProjectPointOnSurf(gp_Pnt(*map(float, q)), f_).NbPoints() else 1e9 for f_ in faces)
            assert d < 1e-6 * 1500


def test_3dm_layers_names_units_and_exact_geometry(average, tmp_path):
    import rhino3dm

    r, surfs = average
    doc = cad_document(r, surfs, frame="scan", with_scan=True)
    f = tmp_path / "body.3dm"
    write_3dm(doc, f)
    m = rhino3dm.File3dm.Read(str(f))
    layers = {i: m.Layers[i].Name for i in range(len(m.Layers))}
    assert set(layers.values()) >= {"neck", "shoulder", "axilla", "waist", "bust", "back", "curves", "sections",
                                    "surfaces", "scan"}
    assert m.Settings.ModelUnitSystem == rhino3dm.UnitSystem.Millimeters
    objs = {o.Attributes.Name: o for o in m.Objects}
    for pt in doc.points:
        lid, p = pt.name, pt.xyz
        o = objs[lid]
        assert layers[o.Attributes.LayerIndex] == landmark_layer(lid)
        q = o.Geometry.Location
        assert np.allclose([q.X, q.Y, q.Z], p, rtol=1e-6)
    t = np.linspace(0, 1, 40, endpoint=False)
    for cc in doc.curves:
        name, curve, pl = cc.name, cc.curve, cc.placement
        g = objs[name].Geometry
        got = np.array([[g.PointAt(float(x)).X, g.PointAt(float(x)).Y, g.PointAt(float(x)).Z] for x in t])
        assert np.abs(got - pl.to_world(curve(t))).max() < 1e-6, name
    for cs in doc.surfaces:
        name, s = cs.name, cs.surface
        g = objs[name].Geometry
        rng = np.random.default_rng(2)
        u, v = rng.random(30), rng.random(30)
        got = np.array([[g.PointAt(float(a), float(b)).X, g.PointAt(float(a), float(b)).Y,
                         g.PointAt(float(a), float(b)).Z] for a, b in zip(u, v)])
        assert np.abs(got - s(u, v)).max() < 1e-6
    assert len(objs["scan"].Geometry.Vertices) == len(r.scan.vertices)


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
