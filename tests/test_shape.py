"""landmarks.shape: the shape factors of Table 2 from landmarks placed at known
angles and their groups, the centre back length and the scan volume against
trimesh, and the BMI of the samples."""

import math

import numpy as np
import pytest
import trimesh

from landmarks.body import Body
from landmarks.params import ShapeParams, WaistParams
from landmarks.results import Landmark
from landmarks.shape import _group, centre_back_length, scan_volume_l, shape_factors
from surfacing import ParameterError


@pytest.fixture(scope="module")
def average(landmark_results):
    return landmark_results["female_average"]


def _placed(res, neck_deg: float, shoulder_deg: float, upper_deg: float) -> dict[str, Landmark]:
    """The sample's back neck and back waist, the other points placed at the given angles."""
    lm = dict(res.landmarks)
    bn, bw = np.asarray(lm["back_neck"].position), np.asarray(lm["back_waist"].position)
    a = math.radians(neck_deg)
    lm["front_neck"] = Landmark.at("front_neck", bn - 90.0 * np.array([0.0, math.cos(a), math.sin(a)]), "placed")
    for side, sx in (("left", 1.0), ("right", -1.0)):
        sn = np.array([sx * 60.0, bn[1] - 40.0, bn[2] - 5.0])
        sh = sn + np.array([sx * 120.0, 0.0, -120.0 * math.tan(math.radians(shoulder_deg))])
        lm[f"side_neck_{side}"] = Landmark.at(f"side_neck_{side}", sn, "placed")
        lm[f"shoulder_{side}"] = Landmark.at(f"shoulder_{side}", sh, "placed")
        bp = bw + np.array([sx * 90.0, 250.0 * math.tan(math.radians(upper_deg)), 250.0])
        lm[f"back_protrusion_{side}"] = Landmark.at(f"back_protrusion_{side}", bp, "placed")
    return lm


def _back_length_by_trimesh(scan, bn: np.ndarray, bw: np.ndarray) -> float:
    """Back neck to back waist over the back in the plane x = 0, from trimesh's own section."""
    mesh = trimesh.Trimesh(scan.vertices, scan.faces, process=False)
    sec = mesh.section(plane_origin=(0.0, 0.0, 0.5 * (bn[2] + bw[2])), plane_normal=(1.0, 0.0, 0.0))
    best = None
    for poly in sec.discrete:  # the loop that passes nearest both points
        d = max(np.linalg.norm(poly - bn, axis=1).min(), np.linalg.norm(poly - bw, axis=1).min())
        if best is None or d < best[0]:
            best = (d, poly)
    poly = best[1]
    i, j = (int(np.argmin(np.linalg.norm(poly - p, axis=1))) for p in (bn, bw))
    seg = np.linalg.norm(np.diff(np.vstack([poly, poly[:1]]), axis=0), axis=1)
    a, b = sorted((i, j))
    one, other = seg[a:b].sum(), seg.sum() - seg[a:b].sum()
    mid = poly[(a + b) // 2]
    return float(one if mid[1] > 0.5 * (bn[1] + bw[1]) else other)  # the way over the back (+y)


def test_centre_back_length_agrees_with_trimesh(average):
    bn, bw = (np.asarray(average.landmarks[k].position) for k in ("back_neck", "back_waist"))
    p = ShapeParams()
    ours = centre_back_length(average.body, bn, bw, p.back_length_margin_mm, p.back_profile_inset_mm)
    ref = _back_length_by_trimesh(average.scan, bn, bw)
    assert 300.0 < ref < 500.0
    assert ours == pytest.approx(ref, rel=0.02)


def test_factors_from_placed_points_and_their_groups(average):
    p = ShapeParams()
    bn, bw = (np.asarray(average.landmarks[k].position) for k in ("back_neck", "back_waist"))
    cbl = centre_back_length(average.body, bn, bw, p.back_length_margin_mm, p.back_profile_inset_mm)
    for neck_deg, shoulder_deg, upper_deg, want in (
            (0.60 * cbl / 10.0, 20.0, 8.0, ("forward", "raised", "forward")),
            (0.80 * cbl / 10.0, 24.0, 11.0, ("normal", "normal", "normal")),
            (0.95 * cbl / 10.0, 28.0, 15.0, ("backward", "sloped", "backward"))):
        f = shape_factors(average.body, _placed(average, neck_deg, shoulder_deg, upper_deg), p, weight_kg=60.0)
        assert f.neck_slope == pytest.approx(neck_deg / (cbl / 10.0), abs=1e-6)
        assert f.shoulder_slope_deg == pytest.approx(shoulder_deg, abs=1e-6)
        assert f.upper_body_slope_deg == pytest.approx(upper_deg, abs=1e-6)
        assert (f.groups["neck"], f.groups["shoulder"], f.groups["upper_body"]) == want
    # just either side of the limits
    for eps, want in ((-1e-3, ("raised", "normal")), (1e-3, ("normal", "backward"))):
        f = shape_factors(average.body, _placed(average, 30.0, p.shoulder_raised_deg + eps,
                                                p.upper_body_backward_deg + eps), p, weight_kg=60.0)
        assert (f.groups["shoulder"], f.groups["upper_body"]) == want
    # Table 2's limits: <= forward / raised, >= backward / sloped, BMI < 18.5 thin, >= 25 obese
    names = ("a", "b", "c")
    assert [_group(v, 21.5, 26.0, names, True) for v in (21.5, 21.6, 26.0)] == ["a", "b", "c"]
    assert [_group(v, 18.5, 25.0, names, False) for v in (18.5, 18.4, 25.0)] == ["b", "a", "c"]
    h = average.scan.stature / 1000.0
    assert f.bmi == pytest.approx(60.0 / h ** 2) and f.groups["bmi"] == "normal"


def test_shape_and_waist_parameters_are_checked():
    for bad in ({"density_kg_l": 0.0}, {"bmi_thin": 26.0}, {"neck_slope_forward": 0.9},
                {"shoulder_sloped_deg": 20.0}, {"upper_body_backward_deg": 9.0}):
        with pytest.raises(ParameterError):
            ShapeParams(**bad)
    # limits moved together are checked together, in either order; equal limits split in two
    from landmarks.params import LandmarkParams

    for order in (("shape.bmi_thin", "shape.bmi_obese"), ("shape.bmi_obese", "shape.bmi_thin")):
        got = LandmarkParams().with_overrides({k: {"shape.bmi_thin": 26.0, "shape.bmi_obese": 30.0}[k] for k in order})
        assert (got.shape.bmi_thin, got.shape.bmi_obese) == (26.0, 30.0)
    ShapeParams(shoulder_raised_deg=24.0, shoulder_sloped_deg=24.0)
    # the back centre profile is a cubic B-spline: it needs four sections
    for bad in ({"min_sections": 3}, {"range_margin_mm": -1.0}):
        with pytest.raises(ParameterError):
            WaistParams(**bad)
    WaistParams(min_sections=4)


@pytest.mark.parametrize("name", ["female_thin", "female_high_bmi"])
def test_section_volume_matches_the_mesh_volume(sample_scans, name):
    scan = sample_scans[name]
    mesh = trimesh.Trimesh(scan.vertices, scan.faces, process=False)
    assert mesh.is_watertight
    v = scan_volume_l(Body(scan), ShapeParams())
    assert v == pytest.approx(mesh.volume / 1e6, abs=0.05)
    # coarser leg sections change the result only a little; a wrong slab join would not
    v10 = scan_volume_l(Body(scan), ShapeParams(volume_spacing_mm=10.0))
    assert v10 == pytest.approx(mesh.volume / 1e6, abs=0.1)


def test_bmi_from_volume_matches_the_generated_bodies(landmark_results):
    # make_sample_scans.py tuned the bodies to BMI 17.5 / 22 / 29.5 (volume x 1010 kg/m^3)
    want = {"female_thin": 17.5, "female_average": 22.0, "female_high_bmi": 29.5}
    for name, r in landmark_results.items():
        assert r.factors.bmi == pytest.approx(want[name], abs=0.2)
    assert [landmark_results[n].factors.groups["bmi"] for n in want] == ["thin", "normal", "obese"]
    # the samples hold their arms apart (make_sample_scans.py's A pose): measured
    # gaps are positive and put every body in the "apart" group
    for r in landmark_results.values():
        assert r.factors.arm_gap_mm is not None and r.factors.arm_gap_mm > 5.0
        assert r.factors.groups["arms"] == "apart"
