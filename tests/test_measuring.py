"""landmarks.measurements.measuring: every measurement taken on the samples,
heights from the landmarks, girths against trimesh's own sections, and their
order across the bodies."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull


@pytest.fixture(scope="module")
def measured(landmark_results, measurement_sets):
    return {name: (landmark_results[name], measurement_sets[name]) for name in landmark_results}


#: The high-BMI sample holds its hands against its thighs: no wrist is seen, and
#: what is measured from it is missing, saying why.
WRIST_BOUND = ("wrist_girth", "elbow_girth", "shoulder_to_elbow", "shoulder_to_wrist")


def test_every_measurement_taken_on_every_sample(measured):
    for name, (_, ms) in measured.items():
        missing = {k: m.missing_reason for k, m in ms.measurements.items() if not m.found}
        if name == "female_high_bmi":
            assert all("hand" in missing.pop(k) for k in WRIST_BOUND), missing
            assert ms.measurements["upper_arm_girth"].warnings  # its elbow placed from stature, and said so
        assert not missing, (name, missing)


def test_heights_are_the_landmark_heights(measured):
    for r, ms in measured.values():
        z = {k: l.position[2] for k, l in r.landmarks.items()}
        assert ms.value("back_neck_height") == pytest.approx(z["back_neck"])
        assert ms.value("bust_height") == pytest.approx(0.5 * (z["bust_left"] + z["bust_right"]))
        assert ms.value("axilla_above_waist") == pytest.approx(
            0.5 * (z["axilla_left"] + z["axilla_right"]) - z["back_waist"])
        assert ms.value("armscye_depth") == pytest.approx(ms.value("back_neck_height") - ms.value("axilla_height"))
        span = np.linalg.norm(np.subtract(r.landmarks["bust_left"].position, r.landmarks["bust_right"].position))
        assert ms.value("bust_span") == pytest.approx(span)


def _trimesh_torso_loop(mesh: trimesh.Trimesh, z: float, centre) -> np.ndarray:
    """The closed polygon of trimesh's own section at z that contains the torso centre."""
    sec = mesh.section(plane_origin=[0, 0, z], plane_normal=[0, 0, 1])
    planar, to3d = sec.to_2D()
    import shapely.geometry as sg
    for poly in planar.polygons_closed:
        pts = trimesh.transform_points(np.column_stack([np.asarray(poly.exterior.coords), np.zeros(len(poly.exterior.coords))]), to3d)
        if sg.Polygon(pts[:, :2]).contains(sg.Point(centre)):
            return pts[:, :2]
    raise AssertionError("no torso loop")


def test_girths_match_trimesh_sections(measured):
    for r, ms in measured.values():
        s = r.scan
        mesh = trimesh.Trimesh(s.vertices, s.faces, process=False)
        c = r.curves["waistline"]
        z = c.plane.origin[2]
        loop = _trimesh_torso_loop(mesh, z, c.curve.centroid)
        perim = np.linalg.norm(np.diff(np.vstack([loop, loop[:1]]), axis=0), axis=1).sum()
        assert ms.value("waist_girth") == pytest.approx(perim, rel=0.005)
        zb = ms.value("bust_height")
        loop = _trimesh_torso_loop(mesh, zb, (0.0, 0.0))
        assert ms.value("bust_girth") == pytest.approx(ConvexHull(loop).area, rel=0.005)


def test_girths_are_ordered_and_grow_with_bmi(measured):
    for _, ms in measured.values():
        v = ms.value
        assert v("hip_girth") > v("waist_girth")
        assert v("bust_girth") > v("underbust_girth")
        assert v("neck_base_girth") > v("neck_girth")
        assert v("shoulder_to_shoulder") > v("across_back") > 0.5 * v("shoulder_to_shoulder")
        assert v("side_neck_to_waist_front") > v("side_neck_to_bust")
    order = ["female_thin", "female_average", "female_high_bmi"]
    for mid in ("bust_girth", "waist_girth", "hip_girth", "underbust_girth", "neck_girth", "armscye_girth"):
        vals = [measured[n][1].value(mid) for n in order]
        assert vals == sorted(vals), (mid, vals)


def test_leg_girths_match_trimesh_sections_and_survey_ranges(measured):
    """Each leg girth is the convex hull perimeter of that leg's loop of
    trimesh's own section at the level the measurement reports; the levels lie
    in order (ankle < calf < knee < thigh); the heights are the scan's."""
    import shapely.geometry as sg

    for name, (r, ms) in measured.items():
        s = r.scan
        mesh = trimesh.Trimesh(s.vertices, s.faces, process=False)
        m = ms.measurements
        assert ms.value("stature") == pytest.approx(s.stature)
        assert ms.value("crotch_height") == pytest.approx(s.crotch_height)
        assert ms.value("waist_to_floor") == pytest.approx(r.landmarks["back_waist"].position[2])
        assert ms.value("waist_to_knee") == pytest.approx(ms.value("waist_to_floor") - ms.value("knee_height"))
        for side, sgn in (("left", 1.0), ("right", -1.0)):
            z = m["knee_height"].sides[side]
            sec = mesh.section(plane_origin=[0, 0, z], plane_normal=[0, 0, 1])
            planar, to3d = sec.to_2D()
            legs = []
            for poly in planar.polygons_closed:
                pts = trimesh.transform_points(np.column_stack([np.asarray(poly.exterior.coords),
                                                                np.zeros(len(poly.exterior.coords))]), to3d)
                c = sg.Polygon(pts[:, :2]).centroid
                if sgn * c.x > 0:
                    legs.append((sg.Polygon(pts[:, :2]).area, pts[:, :2]))
            leg = max(legs, key=lambda t: t[0])[1]
            assert m["knee_girth"].sides[side] == pytest.approx(ConvexHull(leg).area, rel=0.01), (name, side)
        v = ms.value
        assert v("thigh_girth") > v("knee_girth") > v("ankle_girth") and v("calf_girth") > v("ankle_girth")
        assert v("crotch_height") < v("hip_height") < v("waist_to_floor") < v("stature")
        assert 0.22 <= v("knee_height") / v("stature") <= 0.34
        # within ANSUR II women's 1st-99th percentile ratios to stature, widened by a fifth
        for mid, (lo, hi) in {"thigh_girth": (0.31, 0.463), "calf_girth": (0.193, 0.274),
                              "ankle_girth": (0.114, 0.155)}.items():
            assert 0.8 * lo <= v(mid) / v("stature") <= 1.2 * hi, (name, mid)


def test_a_section_joined_by_the_arms_is_cut_at_the_armpit_lines():
    """A chest ellipse (300 x 200 mm) joined by two arm circles at its sides,
    as when the arms touch the chest, the axillae 10 mm inside the chest's
    side (as on the real scans: csr0052a's at x = +-140 mm, its chest wall at
    +-155): cut 10 mm outside the axillae, its tape girth is the ellipse's
    perimeter within 10 mm (with the arms, 150 mm more), and the measurement
    is told so; above the axillae nothing is cut."""
    from types import SimpleNamespace

    from shapely.geometry import Point
    from shapely.geometry import Polygon as SPolygon

    from landmarks import MeasureParams
    from landmarks.measurements.measuring import Context
    from surfacing import ClosedCurve, FitParams, Plane, SectionCurve

    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    chest = SPolygon(np.column_stack([150 * np.cos(t), 100 * np.sin(t)]))
    shape = chest.union(Point(185, 0).buffer(45)).union(Point(-185, 0).buffer(45))
    ring = shape.exterior
    pts = np.array([[ring.interpolate(d).x, ring.interpolate(d).y] for d in np.arange(0, ring.length, 2.0)])
    plane = Plane.make((0.0, 0.0, 1200.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))
    c = SectionCurve(plane, ClosedCurve.fit(pts, FitParams()), "torso")
    lm = {"axilla_left": (140.0, 0.0, 1250.0), "axilla_right": (-140.0, 0.0, 1250.0), "back_waist": (0.0, 80.0, 1000.0)}
    result = SimpleNamespace(landmarks={k: SimpleNamespace(found=True, position=v) for k, v in lm.items()},
                             body=SimpleNamespace(fit_params=FitParams()))
    ctx = Context(result, MeasureParams())
    cut, note = ctx._arm_clipped(c, 1200.0)
    a, b = 150.0, 100.0
    ellipse = np.pi * (3 * (a + b) - np.sqrt((3 * a + b) * (a + 3 * b)))
    assert c.tape_girth > ellipse + 150.0  # the arms inside the tape
    assert cut.tape_girth == pytest.approx(ellipse, abs=10.0)
    assert note and "armpit" in note
    same, none = ctx._arm_clipped(c, 1300.0)  # above the axillae: the arms are arms
    assert same is c and none is None


def test_arm_girths_are_ordered_and_in_survey_ranges(measured):
    """Upper arm > elbow > wrist, and each within ANSUR II women's range
    (5th-95th percentile, widened by a fifth: upper arm flexed 259-360 mm,
    wrist 142-168 mm) relative to stature; the wrist lies on the arm below the
    elbow at the ANSUR proportion."""
    for name, (_, ms) in measured.items():
        if name == "female_high_bmi":
            continue  # hands against the thighs: no wrist (see WRIST_BOUND)
        v = ms.value
        st = v("stature")
        assert v("upper_arm_girth") > v("elbow_girth") > v("wrist_girth")
        assert 0.8 * 259 / 1627 <= v("upper_arm_girth") / st <= 1.2 * 360 / 1627
        assert 0.8 * 142 / 1627 <= v("wrist_girth") / st <= 1.2 * 168 / 1627
        assert v("shoulder_to_elbow") == pytest.approx(0.56 * v("shoulder_to_wrist"))
        assert 0.28 <= v("shoulder_to_wrist") / st <= 0.40


def test_crotch_length_matches_trimesh_midsagittal_section(measured):
    """The crotch length is the taut length of trimesh's own section by the
    vertical plane through the waist points, below the waist and cut at the
    crotch height: the convex hull of that arc, less its chord, within 1 %;
    front + back is the whole, each above its straight chord; and the shoulder
    to armpit depth is the landmarks' height difference."""
    import shapely.geometry as sg

    for name, (r, ms) in measured.items():
        s, lm = r.scan, r.landmarks
        a, b = np.asarray(lm["front_waist"].position), np.asarray(lm["back_waist"].position)
        n = np.cross(b - a, (0.0, 0.0, 1.0))
        mesh = trimesh.Trimesh(s.vertices, s.faces, process=False)
        sec = mesh.section(plane_origin=0.5 * (a + b), plane_normal=n / np.linalg.norm(n))
        u = (b - a)[:2] / np.linalg.norm((b - a)[:2])
        # in the plane: (along the waist-to-waist direction, height); the loop below the waists, cut at the crotch
        polys = [sg.Polygon(np.column_stack([(q[:, :2] - a[:2]) @ u, q[:, 2]])).buffer(0) for q in sec.discrete
                 if len(q) > 3]
        body = max(polys, key=lambda p: p.area if p.contains(sg.Point(0.5 * np.linalg.norm((b - a)[:2]), a[2] - 50))
                   else 0.0)
        top = min(a[2], b[2])
        cut = body.intersection(sg.box(-1e4, s.crotch_height, 1e4, top))
        cut = max(getattr(cut, "geoms", [cut]), key=lambda g: g.area)
        # the hull's top edge (the chord between the section's ends at the waists' height) is not part of the
        # tape; the lift to the higher waist point is
        ends = np.asarray(cut.exterior.coords)
        ends = ends[np.abs(ends[:, 1] - top) < 1e-6]
        chord = float(np.ptp(ends[:, 0]))
        expected = cut.convex_hull.length - chord + abs(a[2] - b[2])
        v = ms.value
        assert v("crotch_length") == pytest.approx(expected, rel=0.01), (name, v("crotch_length"), expected)
        assert v("crotch_length") == pytest.approx(v("crotch_length_front") + v("crotch_length_back"))
        for part, end in (("crotch_length_front", a), ("crotch_length_back", b)):
            assert v(part) > np.hypot(end[2] - s.crotch_height, 0.0), (name, part)
        assert v("crotch_length_front") > 0.3 * v("crotch_length") and v("crotch_length_back") > 0.3 * v("crotch_length")
        for side in ("left", "right"):
            d = lm[f"shoulder_{side}"].position[2] - lm[f"axilla_{side}"].position[2]
            assert ms.measurements["shoulder_to_armpit"].sides[side] == pytest.approx(d)
