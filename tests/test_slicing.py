"""surfacing.slicing: plane sections of meshes against trimesh's own and against
the ellipse a tilted plane cuts from a cylinder."""

import numpy as np
import pytest
import trimesh

from shapes import ellipse_perimeter, elliptic_cylinder
from surfacing import ClosedCurve, Plane, SectionParams, close_chains, slice_mesh


def test_stack_matches_trimesh_section():
    m = trimesh.creation.icosphere(5, radius=200.0)
    z = np.arange(-190.0, 191.0, 2.0)
    ch = slice_mesh(m.vertices, m.faces, np.array([0.0, 0.0, 1.0]), z)
    assert ch.closed.all()
    for k in (0, 47, 95, 150, len(z) - 1):
        (pts, closed), = ch.chains_of(k)
        ref = m.section(plane_origin=[0, 0, z[k]], plane_normal=[0, 0, 1])
        ref_len = float(sum(e.length(ref.vertices) for e in ref.entities))
        mine = np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1).sum()
        assert mine == pytest.approx(ref_len, rel=1e-9)
        assert np.allclose(pts[:, 2], z[k])


def test_tilted_section_of_cylinder_is_an_ellipse():
    m = elliptic_cylinder(150.0, 150.0, segments=512, rings=200)
    pl = Plane.tilted((0.0, 0.0, 200.0), 20.0)
    ch = slice_mesh(m.vertices, m.faces, np.asarray(pl.normal), np.array([pl.offset]))
    (loop,) = close_chains([(pl.to_local(p), c) for p, c in ch.chains_of(0)], SectionParams())
    c = ClosedCurve.fit(loop.points)
    b = 150.0 / np.cos(np.radians(20.0))
    assert c.length == pytest.approx(ellipse_perimeter(150.0, b), rel=1e-3)


def test_a_family_cut_in_groups_of_planes_is_the_same(monkeypatch):
    """Above MAX_CROSSINGS the planes are cut a group at a time (bounded memory):
    every chain, open or closed, comes out the same, in the same order."""
    import surfacing.slicing as slicing

    a = trimesh.creation.icosphere(4, radius=200.0)
    b = trimesh.creation.icosphere(3, radius=80.0)
    b.apply_translation([320.0, 0.0, 40.0])
    m = trimesh.util.concatenate([a, b])
    faces = np.delete(m.faces, np.random.default_rng(3).choice(len(m.faces), 40, replace=False), axis=0)
    normal = np.array([0.2, -0.1, 1.0]) / np.linalg.norm([0.2, -0.1, 1.0])
    offsets = np.arange(-210.0, 210.0, 1.5)
    whole = slice_mesh(m.vertices, faces, normal, offsets)
    assert (~whole.closed).any() and whole.closed.any()  # the holes leave open chains
    calls = []
    inner = slicing._slice
    monkeypatch.setattr(slicing, "_slice", lambda *args: calls.append(1) or inner(*args))
    monkeypatch.setattr(slicing, "MAX_CROSSINGS", 2_000)
    grouped = slice_mesh(m.vertices, faces, normal, offsets)
    assert len(calls) > 5
    for k in ("points", "starts", "plane", "closed"):
        assert np.array_equal(getattr(whole, k), getattr(grouped, k)), k


def test_cutting_only_the_cells_a_plane_passes_through_is_the_same():
    """FaceCells: a single plane looks at the faces of the grid cells it passes
    through only; every chain comes out the same, for planes of any tilt."""
    from surfacing.slicing import FaceCells

    m = trimesh.creation.icosphere(5, radius=300.0)
    m.vertices[:, 2] *= 2.5  # a tall body-like ellipsoid
    faces = np.delete(m.faces, np.random.default_rng(5).choice(len(m.faces), 30, replace=False), axis=0)
    cells = FaceCells.build(m.vertices, faces, cell=40.0)
    assert np.array_equal(np.sort(cells.order), np.arange(len(faces)))
    rng = np.random.default_rng(11)
    picked = 0
    for _ in range(25):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        off = np.array([rng.uniform(-250.0, 250.0)])
        near = cells.near(n, off[0], off[0])
        picked += near is not None and len(near) < len(faces) / 3
        whole = slice_mesh(m.vertices, faces, n, off)
        fast = slice_mesh(m.vertices, faces, n, off, cells)
        for k in ("points", "starts", "plane", "closed"):
            assert np.array_equal(getattr(whole, k), getattr(fast, k)), k
    assert picked > 15  # most planes looked at a small part of the mesh
