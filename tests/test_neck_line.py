"""The neck-base line (neck step 6): a closed curve on the scan around the
neck, checked against the sample meshes with trimesh's closest-point query."""

import numpy as np
import pytest
import trimesh

from landmarks import find_landmarks
from landmarks.params import NeckParams, ParameterError
from surfacing import prepare_scan


@pytest.fixture(scope="module")
def lines(sample_paths):
    out = {}
    for p in sample_paths:
        scan = prepare_scan(p)
        out[p.stem] = (scan, find_landmarks(scan))
    return out


def test_neck_line_lies_on_the_scan_around_the_neck(lines):
    for name, (scan, r) in lines.items():
        c = r.curves["neck_line"]
        pts = c.points3d(np.arange(300) / 300)
        _, d, _ = trimesh.proximity.closest_point(trimesh.Trimesh(scan.vertices, scan.faces), pts)
        # the thin and heavy samples' former curve, fitted to the two halves,
        # ran over the shoulders (1455 and 1194 mm) and lay up to 26 mm off the body
        assert d.max() < 1.5, name
        ratio = c.girth / r.curves["neck_min_girth"].girth
        assert 1.0 < ratio < 1.6, (name, ratio)
        # around the neck, between the front and back neck heights
        lm = r.landmarks
        assert pts[:, 2].min() < lm["back_neck"].position[2] + 30.0
        assert np.abs(pts[:, 0]).max() < 2.0 * abs(lm["side_neck_left"].position[0])
        m = r.to_dict()
        assert m["landmarks"]  # the result still serializes


def test_no_plausible_section_gives_no_neck_line(lines):
    scan, r = lines["female_average"]
    # a girth range no neck line can meet: the line is missing, the points are not
    tight = find_landmarks(scan, r.params.with_overrides({"neck.neck_line_girth_range": (3.0, 3.1)}))
    assert "neck_line" not in tight.curves
    assert all(tight.landmarks[k].found for k in ("side_neck_left", "side_neck_right", "front_neck"))
    with pytest.raises(ParameterError):
        NeckParams(neck_line_girth_range=(1.6, 1.0))
