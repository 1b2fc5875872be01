"""Small mesh holes closed by fans: checked on a sphere with faces taken out."""

import numpy as np
import trimesh

from surfacing import count_holes, fill_small_holes


def _sphere():
    m = trimesh.creation.icosphere(4, radius=100.0)
    return np.asarray(m.vertices), np.asarray(m.faces)


def test_one_missing_face_is_closed_watertight_with_its_winding():
    v, f = _sphere()
    v2, f2, n = fill_small_holes(v, f[1:], 250.0)
    assert n == 1 and len(v2) == len(v) + 1 and len(f2) == len(f) + 2  # a fan of 3 for the 1 face
    m = trimesh.Trimesh(v2, f2, process=False)
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    assert np.allclose(v2[-1], v[f[0]].mean(axis=0))  # the fan's centre: the rim's mean
    assert count_holes(f2) == (0, 0)


def test_holes_touching_at_a_vertex_are_merged_then_closed():
    v, f = _sphere()
    corner = f[0, 0]
    around = np.flatnonzero((f == corner).any(axis=1))
    # two faces of one vertex's fan that share only that vertex: two holes pinched at it
    a = around[0]
    b = next(j for j in around[1:] if len(set(f[a]) & set(f[j])) == 1)
    v2, f2, n = fill_small_holes(v, np.delete(f, [a, b], axis=0), 250.0)
    m = trimesh.Trimesh(v2, f2, process=False)
    assert n >= 1 and count_holes(f2) == (0, 0)
    assert m.is_winding_consistent and abs(m.volume - trimesh.Trimesh(v, f).volume) < 0.01 * m.volume


def test_a_hole_over_the_limit_is_left_open():
    v, f = _sphere()
    c = trimesh.Trimesh(v, f, process=False).triangles_center
    keep = np.linalg.norm(c - [0.0, 0.0, 100.0], axis=1) > 40.0  # a rim of about 2 pi 40 = 250 mm and more
    holes, rim = count_holes(f[keep])
    assert holes == 1 and rim > 0
    v2, f2, n = fill_small_holes(v, f[keep], 200.0)
    assert n == 0 and np.array_equal(f2, f[keep])
    assert fill_small_holes(v, f[keep], 0.0)[2] == 0  # 0: none closed
    assert fill_small_holes(v, f[keep], 1000.0)[2] == 1
