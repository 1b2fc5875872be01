"""surfacing.cleaning: a platform and stray bits removed from a scan, NaN
vertices cleaned instead of fatal."""

import numpy as np
import pytest
import trimesh

from surfacing import load_scan, prepare_scan


def test_platform_and_stray_bits_are_removed(average_path, tmp_path, sample_scans):
    raw = load_scan(average_path)
    body = trimesh.Trimesh(raw.vertices, raw.faces, process=False)
    plate = trimesh.creation.box(extents=[900, 900, 30])
    plate.apply_translation([0, 0, -15.0])  # top face at z = 0, under the feet
    speck = trimesh.creation.icosphere(2, radius=8)
    speck.apply_translation([400, 300, 1200])
    m = trimesh.util.concatenate([body, plate, speck])
    m.apply_translation([0, 0, 500])
    path = tmp_path / "booth.obj"
    m.export(path)
    s = prepare_scan(path)
    ref = sample_scans["female_average"]
    assert s.report.stray_components >= 1
    assert s.report.floor_removed > 0
    assert s.stature == pytest.approx(ref.stature, abs=1.0)
    assert s.vertices[:, 2].min() >= -1e-9


def test_nan_vertices_are_cleaned_not_fatal(average_path, tmp_path):
    m = trimesh.load(average_path, process=False)
    v = m.vertices.copy()
    v[5] = np.nan
    path = tmp_path / "nan.ply"
    trimesh.Trimesh(v, m.faces, process=False).export(path)
    s = prepare_scan(path)
    assert s.report.invalid_vertices == 1
    assert np.isfinite(s.vertices).all()


def test_edge_defects_count_open_and_non_manifold_edges():
    import trimesh

    from surfacing.cleaning import edge_defects

    box = trimesh.creation.box()
    f = np.asarray(box.faces)
    assert edge_defects(f) == (0, 0)
    assert edge_defects(f[1:]) == (3, 0)  # one triangle gone: a hole with a 3-edge rim
    fin = np.vstack([f, [[f[0, 0], f[0, 1], len(box.vertices)]]])  # a third triangle on one edge
    assert edge_defects(fin) == (2, 1)
