"""surfacing.loading: every supported format loads to the same body."""

import numpy as np
import pytest
import trimesh

from surfacing import body_sections, load_scan, prepare_scan


@pytest.fixture(scope="module")
def reference(sample_scans):
    return sample_scans["female_average"]


@pytest.fixture(scope="module")
def reference_sections(reference):
    return body_sections(reference)


@pytest.mark.parametrize("ext", ["obj", "stl", "off", "glb", "ply"])
def test_mesh_formats_agree(average_path, tmp_path, reference, reference_sections, ext):
    m = trimesh.load(average_path, process=False)
    path = tmp_path / f"body.{ext}"
    m.export(path)
    s = prepare_scan(path)
    assert not s.is_point_cloud
    assert len(s.faces) == len(reference.faces)
    assert s.stature == pytest.approx(reference.stature, abs=1e-3)
    # the same sections: chains must close through shared edges in every format
    _, curves = body_sections(s)
    _, ref_curves = reference_sections
    assert len(curves) == len(ref_curves)
    assert not any(c.bridged for c in curves)
    g = np.array([c.girth for c in curves])
    g0 = np.array([c.girth for c in ref_curves])
    assert np.abs(g - g0).max() < 0.05


@pytest.mark.parametrize("ext", ["ply", "csv", "xyz"])
def test_point_cloud_formats(average_path, tmp_path, reference, reference_sections, ext):
    m = trimesh.load(average_path, process=False)
    pts, _ = trimesh.sample.sample_surface_even(m, 80000, seed=2)
    path = tmp_path / f"cloud.{ext}"
    if ext == "ply":
        trimesh.PointCloud(pts).export(path)
    elif ext == "csv":
        np.savetxt(path, pts, delimiter=",", header="x,y,z", comments="", fmt="%.4f")
    else:
        np.savetxt(path, pts, fmt="%.4f")
    raw = load_scan(path)
    assert raw.is_point_cloud and len(raw.vertices) == len(pts)
    s = prepare_scan(raw)
    assert s.stature == pytest.approx(reference.stature, abs=3.0)
    # waist-level torso girth from the cloud within 1.5 % of the mesh's
    _, curves = body_sections(s)
    _, ref = reference_sections
    gz = {round(c.plane.origin[2] - curves[0].plane.origin[2]): c.girth for c in curves}
    near = [c for c in ref if 990 < c.plane.origin[2] < 1010]
    cloud_near = [c for c in curves if 990 < c.plane.origin[2] < 1010]
    assert near and cloud_near and gz
    assert np.median([c.girth for c in cloud_near]) == pytest.approx(np.median([c.girth for c in near]), rel=0.015)
