"""Corrected points are put back on the surface when an offset leaves them in the air."""

import numpy as np
import pytest
import trimesh

from landmarks import find_landmarks
from landmarks.corrections import CorrectionRule, Profile
from landmarks import measure
from landmarks.params import CorrectionParams, LandmarkParams
from surfacing import ParameterError, prepare_scan


@pytest.fixture(scope="module")
def average(average_path):
    return prepare_scan(average_path)


def _off_surface(scan, pts) -> np.ndarray:
    mesh = trimesh.Trimesh(scan.vertices, scan.faces, process=False)
    return trimesh.proximity.closest_point(mesh, np.asarray(pts, dtype=float))[1]


def test_a_point_lifted_into_the_air_is_put_on_the_surface_at_its_height(average):
    # 20 mm up and 15 mm forward of the hollow above the sternum is in the air in
    # front of the neck; 40 mm up from the armpit is inside the shoulder
    prof = Profile("lift", "", (CorrectionRule("all", "all", ("front_neck",), (0.0, -15.0, 20.0)),
                                CorrectionRule("all", "all", ("axilla_left",), (0.0, 0.0, 40.0))))
    res = find_landmarks(average, profile=prof)
    fn, ax = res.landmarks["front_neck"], res.landmarks["axilla_left"]
    assert fn.position[2] == pytest.approx(fn.uncorrected[2] + 20.0, abs=1e-9)
    d = _off_surface(average, [fn.position, fn.uncorrected])
    assert d[0] < 1.5 and d[1] < 1.5
    moved = [c for c in res.corrections if c.group == "surface"]
    assert [c.landmark for c in moved] == ["front_neck"] and np.hypot(*moved[0].offset_mm[:2]) > 3.0
    assert moved[0].offset_mm[2] == 0.0 and "on the surface" in fn.method
    # the axilla lifted inside the body stays where the offset put it
    assert ax.position == pytest.approx(tuple(np.add(ax.uncorrected, (0.0, 0.0, 40.0))))
    # without the placement the lifted front neck floats
    off = find_landmarks(average, LandmarkParams(correction=CorrectionParams(onto_surface=False)), profile=prof)
    assert _off_surface(average, [off.landmarks["front_neck"].position])[0] > 3.0
    # its height range moves with it
    lo, hi = fn.height_range
    assert lo <= fn.position[2] <= hi


def test_the_anny_profile_keeps_points_on_the_body_and_measurements_whole(sample_paths):
    for path in sample_paths:
        scan = prepare_scan(path)
        res = find_landmarks(scan, profile="anny")
        # the side neck points (their deviation rule moves them out over the shoulders, the
        # offsets lift them) are back on the body; points an offset moved inside stay there
        d = _off_surface(scan, [res.landmarks[k].position for k in ("side_neck_left", "side_neck_right")])
        assert d.max() < 1.5, path.name
        d = _off_surface(scan, [res.landmarks[k].position for k in ("front_neck", "back_neck", "back_waist")])
        assert d.max() < 6.0, path.name
        missing = [k for k, v in measure(res).to_dict()["measurements"].items() if v.get("value") is None]
        assert not missing, (path.name, missing)


def test_placement_parameters_are_checked():
    with pytest.raises(ParameterError):
        CorrectionParams(onto_surface_min_mm=5.0, onto_surface_max_mm=2.0)
    assert LandmarkParams().with_overrides({"correction.onto_surface": False}).correction.onto_surface is False
