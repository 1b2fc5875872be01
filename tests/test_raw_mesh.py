"""A raw-scanner-like mesh (occlusion holes, re-meshed with non-manifold edges,
an inner sheet, noise; made by examples/make_raw_scans.py) gives every
landmark, near where the clean sample gives it, and none on the wrong side
of the body."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import make_raw_scans as raw  # noqa: E402

# |found on the raw copy - found on the clean sample|, mm, per landmark prefix: the
# holes take the armpit (its point moves along the flat bottom of the armscye, and
# the folds and mid-axilla points with it) and the skin under the chin
NEAR_MM = {"axilla": 60.0, "front_axilla_fold": 45.0, "back_axilla_fold": 45.0, "front_mid_axilla": 45.0,
           "back_mid_axilla": 45.0, "front_neck": 45.0}
DEFAULT_NEAR_MM = 30.0


@pytest.fixture(scope="module")
def raw_result(average_path, tmp_path_factory):
    from landmarks import find_landmarks
    from surfacing import prepare_scan
    from surfacing.cleaning import edge_defects

    ref = json.loads((average_path.parent / "reference_landmarks.json").read_text())
    pts = {k: np.asarray(v["position_mm"]) for k, v in ref["samples"][average_path.name]["landmarks"].items()}
    m = trimesh.load(average_path, process=False)
    v, f = np.asarray(m.vertices, dtype=float), np.asarray(m.faces)
    drop = raw.occlusion_mask(v, f, pts)
    v, f = raw.cluster(v, f[~drop], 4.0)
    sv, sf = raw.inner_sheet(v, pts, np.random.default_rng(7))
    f = np.vstack([f, sf + len(v)])
    v = np.vstack([v, sv]) + np.random.default_rng(8).normal(0.0, 1.0, (len(v) + len(sv), 3))
    n_open, n_nonmanifold = edge_defects(f)
    path = tmp_path_factory.mktemp("raw") / "raw.ply"
    trimesh.Trimesh(v, f, process=False).export(path)
    return find_landmarks(prepare_scan(path)), float(drop.mean()), n_open, n_nonmanifold


def test_the_copy_is_raw(raw_result):
    _, occluded, n_open, n_nonmanifold = raw_result
    assert 0.08 < occluded < 0.25 and n_open > 100 and n_nonmanifold > 10


def test_every_landmark_is_found_near_the_clean_one(raw_result, landmark_results):
    res = raw_result[0]
    clean = landmark_results["female_average"]
    for k, lm in res.landmarks.items():
        assert lm.found, (k, lm.missing_reason)
        prefix = k.replace("_left", "").replace("_right", "")
        d = np.linalg.norm(np.asarray(lm.position) - clean.landmarks[k].position)
        assert d < NEAR_MM.get(prefix, DEFAULT_NEAR_MM), (k, d)


def test_no_landmark_on_the_wrong_side(raw_result):
    lm = {k: np.asarray(v.position) for k, v in raw_result[0].landmarks.items()}
    for k, p in lm.items():
        if k.endswith("_left"):
            assert p[0] > 0 and lm[k[:-5] + "_right"][0] < 0, k
    assert lm["back_waist"][1] > lm["front_waist"][1] + 150.0  # the back waist on the back
    assert lm["back_neck"][1] > lm["front_neck"][1]


def test_the_crotch_is_not_a_stray_face_when_a_hole_takes_it(average_path, landmark_results, tmp_path):
    # a scanner hole takes the crotch, and one noisy face on the belly faces
    # down: that face is no crotch, the crotch is then the stature fraction
    from surfacing import prepare_scan

    clean = landmark_results["female_average"].scan
    m = trimesh.load(average_path, process=False)
    v, f = np.asarray(m.vertices, dtype=float), np.asarray(m.faces)
    cv = clean.frame.to_canonical(v)
    c = cv[f].mean(axis=1)
    hole = (np.abs(c[:, 0]) < 60.0) & (np.abs(c[:, 2] - clean.crotch_height) < 80.0)
    # a flap on the front of the belly, hinged on a mesh edge there, facing down
    z = clean.crotch_height + 250.0
    front = np.flatnonzero((np.abs(c[:, 0]) < 10.0) & (np.abs(c[:, 2] - z) < 10.0) & (c[:, 1] < 0))
    a, b = f[front[np.argmin(c[front, 1])]][:2]
    tip = 0.5 * (cv[a] + cv[b]) + [0.0, 6.0, 0.0]
    tip[2] = 0.5 * (cv[a, 2] + cv[b, 2])
    flap = np.array([a, b, len(v)])
    if np.cross(cv[b] - cv[a], tip - cv[a])[2] > 0:  # wind it to face down
        flap = flap[[1, 0, 2]]
    v2 = np.vstack([v, clean.frame.to_scan(tip[None])])
    f2 = np.vstack([f[~hole], flap])
    path = tmp_path / "holed.ply"
    trimesh.Trimesh(v2, f2, process=False).export(path)
    scan = prepare_scan(path)
    assert scan.crotch_height < z - 100.0, scan.crotch_height
    assert abs(scan.crotch_height - clean.crotch_height) < 60.0, (scan.crotch_height, clean.crotch_height)
    assert clean.crotch_found and not scan.crotch_found  # a fallback: crotch_height and crotch_length are missing
