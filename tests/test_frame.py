"""surfacing.frame: units and frame detection on the bundled sample scans."""

import numpy as np
import pytest
import trimesh

from surfacing import RawScan, load_scan, prepare_scan


def _rot_z(deg):
    a = np.radians(deg)
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])


Y_UP = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])  # canonical z -> file y


def _variants():
    yield "mm", np.eye(3), 1.0, np.zeros(3)
    yield "m", np.eye(3), 1e-3, np.zeros(3)
    yield "cm, yawed +15", _rot_z(15), 0.1, np.array([12.0, -40.0, 3.0])
    yield "mm, y-up, yawed -15, moved", Y_UP @ _rot_z(-15), 1.0, np.array([250.0, 900.0, -300.0])
    yield "m, y-up, yawed +15", Y_UP @ _rot_z(15), 1e-3, np.array([0.5, 1.0, 2.0])


@pytest.mark.parametrize("which", range(3))
def test_canonical_frame_is_invariant(sample_paths, sample_scans, tmp_path, which):
    raw = load_scan(sample_paths[which])
    base = sample_scans[sample_paths[which].stem]
    assert base.frame.units == "mm" and base.frame.up == "+z"
    for name, rot, scale, shift in _variants():
        v = scale * (raw.vertices @ rot.T) + shift
        path = tmp_path / f"v{which}.ply"
        trimesh.Trimesh(v, raw.faces, process=False).export(path)
        s = prepare_scan(path)
        assert s.frame.units == {1.0: "mm", 1e-3: "m", 0.1: "cm"}[scale], name
        assert np.abs(s.vertices - base.vertices).max() < 0.01, name
        # the stored transform maps the canonical result back onto the file exactly
        back = s.frame.to_scan(s.vertices)
        assert np.abs(back - load_scan(path).vertices).max() < 1e-6 * max(1.0, 1000 * scale)


def test_canonical_conventions(sample_scans):
    s = sample_scans["female_average"]
    v = s.vertices
    assert v[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    assert 1500 < s.stature < 1700
    # facing -Y: the nose is the most forward point of the head
    head = v[v[:, 2] > s.stature - 250]
    nose = head[np.argmin(head[:, 1])]
    assert abs(nose[0]) < 20
    # left at +X: the canonical frame is right-handed and undoes nothing odd
    assert np.linalg.det(np.asarray(s.frame.rotation)) == pytest.approx(1.0)
    # the torso band is centred on x = y = 0
    band = v[(v[:, 2] > 0.55 * s.stature) & (v[:, 2] < 0.75 * s.stature)]
    assert abs(np.median(band[:, 0])) < 15


def test_overrides_win(average_path):
    raw = load_scan(average_path)
    v = raw.vertices * 0.001
    s = prepare_scan(RawScan(v, raw.faces, "x", "ply"), units="m", up="z", facing="-y")
    assert s.frame.units == "m" and s.frame.up == "+z"
    assert s.frame.facing == pytest.approx((0.0, -1.0, 0.0))
    # facing given: no yaw estimate, the axes are taken as they are
    assert np.asarray(s.frame.rotation) == pytest.approx(np.eye(3))


def test_point_cloud_gives_the_same_frame(average_path, sample_scans, tmp_path):
    raw = load_scan(average_path)
    mesh_scan = sample_scans["female_average"]
    # an evenly sampled cloud of the same surface, written as XYZ text in metres
    m = trimesh.Trimesh(raw.vertices, raw.faces, process=False)
    pts, _ = trimesh.sample.sample_surface_even(m, 60000, seed=1)
    path = tmp_path / "cloud.xyz"
    np.savetxt(path, pts * 1e-3, fmt="%.6f")
    s = prepare_scan(path)
    assert s.cloud_points == len(pts) and not s.is_point_cloud and s.frame.units == "m"
    assert s.stature == pytest.approx(mesh_scan.stature, abs=3.0)
    yaw = np.degrees(np.arctan2(s.frame.rotation[1][0], s.frame.rotation[0][0]))
    yaw0 = np.degrees(np.arctan2(mesh_scan.frame.rotation[1][0], mesh_scan.frame.rotation[0][0]))
    assert abs(yaw - yaw0) < 1.0


def _bottom_heavy(vertices: np.ndarray) -> np.ndarray:
    """The sample's vertices plus a dense ring of points around the shins,
    so that the surface centroid falls below mid-height."""
    z = vertices[:, 2]
    lo, hi = z.min(), z.max()
    shins = vertices[(z > lo + 0.08 * (hi - lo)) & (z < lo + 0.2 * (hi - lo))]
    extra = np.repeat(shins, 12, axis=0)
    return np.vstack([vertices, extra])


@pytest.mark.parametrize("flip", [False, True])
def test_up_comes_from_the_feet_not_the_centroid(sample_scans, flip):
    """With most of the points on the lower legs (as where a long-haired,
    heavy-legged or bottom-heavy scan puts the centroid below mid-height),
    the head still goes up: the feet end is wide, the head end a small cap."""
    from surfacing import detect_frame

    v = _bottom_heavy(sample_scans["female_average"].vertices)
    c = v[:, 2].mean()
    assert c < 0.5 * (v[:, 2].min() + v[:, 2].max())  # the centroid rule alone would turn it over
    if flip:
        v = v * np.array([1.0, 1.0, -1.0])
    fr = detect_frame(v)
    assert fr.up == ("-z" if flip else "+z")


def test_a_pose_arms_are_no_reason_to_refuse(sample_scans):
    """Arms held out widen a person to about her stature at hand level, not
    over her height: the typical (median) width decides, and a cube is still refused."""
    from surfacing import NotAPersonError
    from surfacing.person import check_person

    v = sample_scans["female_average"].vertices.copy()
    z = v[:, 2]
    stature = z.max() - z.min()
    t = np.linspace(0.0, 1.0, 400)
    for sign in (1.0, -1.0):  # two straight arms from the shoulders out to 1.1 m apart
        arm = np.column_stack([sign * (180 + t * 370), np.zeros_like(t), 0.8 * stature - t * 330])
        v = np.vstack([v, arm])
    assert np.ptp(v[:, 0]) > 1000 and stature < 1.5 * np.ptp(v[:, 0])
    check_person(v)
    g = np.random.default_rng(0).random((5000, 3)) * 1500.0
    with pytest.raises(NotAPersonError, match="wide"):
        check_person(g)
