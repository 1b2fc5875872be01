"""Meshing point clouds: an analytic shape with a narrow slot, and a body
sampled as a scanner cloud whose landmarks must match the references."""

import json
from pathlib import Path

import numpy as np
import pytest
import trimesh

from landmarks import find_landmarks
from surfacing import ParameterError, ReconstructParams, mesh_from_cloud, prepare_scan

REF = json.loads((Path(__file__).parent.parent / "examples" / "data" / "reference_landmarks.json").read_text())

R = 40.0          # prong radius, mm
GAP = 10.0        # slot between the two prongs, mm
X = R + GAP / 2   # prong axes at x = +-X
Z0, Z1 = 0.0, 300.0


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((p - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def fork_sdf(p: np.ndarray) -> np.ndarray:
    """Two vertical capsules 10 mm apart joined by a horizontal one on top."""
    segs = [((-X, 0, Z0), (-X, 0, Z1)), ((X, 0, Z0), (X, 0, Z1)), ((-X, 0, Z1), (X, 0, Z1))]
    return np.min([_seg_dist(p, np.array(a, float), np.array(b, float)) - R for a, b in segs], axis=0)


@pytest.fixture(scope="module")
def fork_cloud():
    """About 3 mm spaced random samples of the fork's surface (the zero set of its
    distance, from a 1 mm marching-cubes mesh then projected onto it exactly)."""
    from skimage.measure import marching_cubes

    lo = np.array([-X - R - 3, -R - 3, Z0 - R - 3])
    n = np.ceil((np.array([X + R + 3, R + 3, Z1 + R + 3]) - lo) / 1.0).astype(int) + 1
    g = np.stack(np.meshgrid(*[lo[i] + np.arange(n[i]) for i in range(3)], indexing="ij"), -1)
    v, f, _, _ = marching_cubes(fork_sdf(g.reshape(-1, 3)).reshape(g.shape[:3]), 0.0)
    m = trimesh.Trimesh(v + lo, f)
    pts, _ = trimesh.sample.sample_surface(m, int(m.area / 9.0), seed=3)
    for _ in range(3):  # onto the exact surface along the numerical gradient
        e = 1e-3
        grad = np.stack([(fork_sdf(pts + e * d) - fork_sdf(pts - e * d)) / (2 * e) for d in np.eye(3)], -1)
        pts = pts - fork_sdf(pts)[:, None] * grad
    return pts, m


def test_fork_mesh_lies_on_the_surface_and_keeps_the_slot_open(fork_cloud):
    pts, truth = fork_cloud
    spacing = float(np.median(trimesh.points.PointCloud(pts).kdtree.query(pts, k=2)[0][:, 1]))
    v, f, h = mesh_from_cloud(pts, spacing)
    d = np.abs(fork_sdf(v))
    assert np.percentile(d, 95) < 0.5 * h and d.max() < 1.5 * h, (np.percentile(d, 95), d.max(), h)
    m = trimesh.Trimesh(v, f, process=False)
    assert m.is_watertight and m.volume > 0
    assert m.volume == pytest.approx(truth.volume, rel=0.01)
    # halfway up, the 10 mm slot separates two loops (the rough solid bridges it)
    for z in (60.0, 150.0, 240.0):
        sec = m.section([0, 0, 1], [0, 0, z])
        assert len(sec.discrete) == 2, z
        (a, b) = sorted(sec.discrete, key=lambda c: c[:, 0].mean())
        assert a[:, 0].max() == pytest.approx(-GAP / 2, abs=1.5) and b[:, 0].min() == pytest.approx(GAP / 2, abs=1.5)


def test_bad_reconstruction_parameters_are_refused():
    with pytest.raises(ParameterError):
        ReconstructParams(min_voxel_mm=3.0, max_voxel_mm=2.0)
    with pytest.raises(ParameterError):
        ReconstructParams(neighbours=2)


# on a sampled cloud, every landmark is found and its height is near the reference
# (shoulder: the ridge's bend lies 11 mm below this sample's anny reference vertex; the
# axilla, the armpit's crease, 10-35 mm above the study's reference armpit: test_finder.BOUNDS)
CLOUD_BOUNDS = {"back_neck": 20.0, "front_neck": 25.0, "side_neck": 30.0, "shoulder": 18.0,
                "back_mid_axilla": 12.0, "bust": 10.0, "back_waist": 30.0}


def test_body_cloud_is_meshed_and_its_landmarks_match(average_path, tmp_path):
    m = trimesh.load(average_path, process=False)
    pts, _ = trimesh.sample.sample_surface(m, 150000, seed=5)
    pts = pts + np.random.default_rng(5).normal(0, 0.5, pts.shape)
    path = tmp_path / "cloud.xyz"
    np.savetxt(path, pts * 1e-3, fmt="%.6f")      # metres, as some scanners write
    scan = prepare_scan(path)
    assert not scan.is_point_cloud and scan.cloud_points == len(pts)
    assert any("meshed" in n for n in scan.report.notes)
    res = find_landmarks(scan)
    missing = [k for k, lm in res.landmarks.items() if not lm.found]
    assert not missing, missing
    ref = REF["samples"][average_path.name]["landmarks"]
    checked = 0
    for lid, rec in ref.items():
        prefix = lid.replace("_left", "").replace("_right", "")
        if prefix not in CLOUD_BOUNDS:
            continue
        truth = scan.frame.to_canonical(np.asarray(rec["position_mm"])[None] * 1e-3)[0]
        err = res.landmarks[lid].position[2] - truth[2]
        assert abs(err) <= CLOUD_BOUNDS[prefix], (lid, err)
        checked += 1
    assert checked >= 9
    for side in ("left", "right"):
        truth = scan.frame.to_canonical(np.asarray(ref[f"axilla_{side}"]["position_mm"])[None] * 1e-3)[0]
        assert 10.0 <= res.landmarks[f"axilla_{side}"].position[2] - truth[2] <= 35.0, side


def _with_fin(v, f) -> trimesh.Trimesh:
    """The closed mesh with a closed fin (two faces back to back) on its first
    face's first edge: one non-manifold edge, no hole."""
    a, b, p = f[0, 0], f[0, 1], len(v)
    return trimesh.Trimesh(np.vstack([v, v[f[0]].mean(axis=0) + [0.0, 0.0, 5.0]]),
                           np.vstack([f, [[a, b, p], [b, a, p]]]), process=False)


def test_a_closed_mesh_that_crosses_itself_is_meshed_again_one_with_holes_is_not(average_path, tmp_path):
    from surfacing import ReconstructParams, ScanParams

    m = trimesh.load(average_path, process=False)
    # subdivided once, its vertices are dense enough to mesh again
    dense = _with_fin(*trimesh.remesh.subdivide(m.vertices, m.faces))
    dense.export(tmp_path / "dense_fin.ply")
    s = prepare_scan(tmp_path / "dense_fin.ply")
    assert any("0 open and 1 non-manifold edges meshed again" in n for n in s.report.notes)
    assert s.cloud_points == len(dense.vertices) and not s.report.warnings
    assert s.vertices[:, 2].min() < 5.0  # the feet are still there
    # the sample's own vertices are too sparse on the legs: its mesh is sectioned as it is, with a warning
    fin = _with_fin(np.asarray(m.vertices), np.asarray(m.faces))
    fin.export(tmp_path / "fin.ply")
    sparse = prepare_scan(tmp_path / "fin.ply")
    assert sparse.cloud_points == 0 and len(sparse.faces) == len(fin.faces)
    assert any("too sparse to mesh again" in w for w in sparse.report.warnings)
    never = prepare_scan(tmp_path / "fin.ply", params=ScanParams(reconstruct=ReconstructParams(meshes="never")))
    assert never.cloud_points == 0 and not any("meshed again" in n for n in never.report.notes)
    # a large hole as well (a rim over hole_fill_max_mm): sectioned as it is (bridged per section)
    c = fin.triangles_center
    big = np.linalg.norm(c - c[0], axis=1) < 80.0
    trimesh.Trimesh(fin.vertices, fin.faces[~big], process=False).export(tmp_path / "holed.ply")
    assert prepare_scan(tmp_path / "holed.ply").cloud_points == 0
    # a small hole is closed first: the mesh is then closed, with its fin
    trimesh.Trimesh(dense.vertices, np.delete(dense.faces, [1000, 1001], axis=0),
                    process=False).export(tmp_path / "small_hole.ply")
    small = prepare_scan(tmp_path / "small_hole.ply")
    assert small.cloud_points > 0 and any("1 small holes closed" in n for n in small.report.notes)
