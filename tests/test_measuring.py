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


def test_every_measurement_taken_on_every_sample(measured):
    for name, (_, ms) in measured.items():
        missing = {k: m.missing_reason for k, m in ms.measurements.items() if not m.found}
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
