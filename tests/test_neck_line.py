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
        # near the neck points it is cut through (a plane cannot hold all four:
        # the side necks lie 1-12 mm off it, the front and back 6-32 mm) and
        # no wider than the neck
        lm = r.landmarks
        near = {k: float(np.min(np.linalg.norm(pts - np.asarray(lm[k].position), axis=1)))
                for k in ("side_neck_left", "side_neck_right", "front_neck", "back_neck")}
        assert near["side_neck_left"] < 15.0 and near["side_neck_right"] < 15.0, (name, near)
        assert near["front_neck"] < 35.0 and near["back_neck"] < 35.0, (name, near)
        assert np.abs(pts[:, 0]).max() < 1.5 * abs(lm["side_neck_left"].position[0]), name
        assert pts[:, 2].max() < lm["back_neck"].position[2] + 40.0, name


def test_no_plausible_section_gives_no_neck_line(lines):
    scan, r = lines["female_average"]
    # a girth range no neck line can meet: the line is missing, the points are not
    tight = find_landmarks(scan, r.params.with_overrides({"neck.neck_line_girth_range": (3.0, 3.1)}))
    assert "neck_line" not in tight.curves
    assert all(tight.landmarks[k].found for k in ("side_neck_left", "side_neck_right", "front_neck"))
    with pytest.raises(ParameterError):
        NeckParams(neck_line_girth_range=(1.6, 1.0))
