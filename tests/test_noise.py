"""surfacing.noise: vertex clusters merged before the noise estimate (they do not
fake noise), evenly spaced and densely sampled points kept."""

import numpy as np

from shapes import ellipse_perimeter
from surfacing import ClosedCurve


def _clustered_ellipse(a, b, n_vertices=40, seed=1):
    """Points of a coarse ellipse where each vertex comes as a cluster of 2-6
    near-copies (0.02 mm apart): what a plane next to mesh vertices cuts."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2 * np.pi, n_vertices, endpoint=False)
    pts = [np.array([a * np.cos(ti), b * np.sin(ti)]) + rng.normal(0.0, 0.02, 2)
           for ti in t for _ in range(rng.integers(2, 7))]
    return np.array(pts)


def test_vertex_clusters_do_not_fake_noise():
    from surfacing import FitParams
    from surfacing.noise import merge_clusters

    a, b = 160.0, 120.0
    pts = _clustered_ellipse(a, b)
    assert len(merge_clusters(pts, True, 0.1)) == 40
    c = ClosedCurve.fit(pts)
    s = c.sample(4000)
    radial = np.abs(np.hypot(s[:, 0] / a, s[:, 1] / b) - 1.0) * b
    assert c.noise < 0.1 and radial.max() < 1.0
    assert abs(c.length / ellipse_perimeter(a, b) - 1.0) < 3e-3
    # counted point by point, the clusters make the noise estimate span half the
    # loop: mm of fake noise, and the fit cuts the ellipse's ends
    raw = ClosedCurve.fit(pts, FitParams(cluster_fraction=0.0))
    assert raw.noise > 1.0


def test_merge_clusters_keeps_evenly_spaced_points():
    from surfacing.noise import merge_clusters

    t = np.linspace(0.0, 2 * np.pi, 500, endpoint=False)
    pts = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    assert np.array_equal(merge_clusters(pts, True, 0.1), pts)
    # a few clusters leave the median spacing alone: kept
    few = np.vstack([pts[:10], pts[9:10] + 1e-4, pts[10:20]])
    assert np.array_equal(merge_clusters(few, False, 0.1), few)
    # most points in clusters (every point doubled): merged, in order
    doubled = np.repeat(pts[:20], 2, axis=0) + np.tile([[0.0, 0.0], [1e-4, 0.0]], (20, 1))
    opened = merge_clusters(doubled, False, 0.1)
    assert len(opened) == 20 and np.allclose(opened, pts[:20] + [5e-5, 0.0])


def test_merge_clusters_across_the_seam_and_without_chaining():
    from surfacing.noise import merge_clusters

    t = np.linspace(0.0, 2 * np.pi, 40, endpoint=False)
    pts = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    tripled = np.repeat(pts, 3, axis=0) + np.tile([[0.0, 0.0], [0.01, 0.0], [0.02, 0.0]], (40, 1))
    for shift in (0, 1, 2):  # a cluster split by the loop's first point is still one cluster
        merged = merge_clusters(np.roll(tripled, shift, axis=0), True, 0.1)
        assert len(merged) == 40
        assert np.min(np.linalg.norm(merged - np.roll(merged, 1, axis=0), axis=1)) > 10.0
    # dense samples along a curve are no cluster: a 30 mm arc sampled every 0.1 mm
    # on a coarse circle keeps points every ~0.1 x mean spacing, not one point
    arc = np.linspace(0.0, 0.3, 300, endpoint=False)
    coarse = np.linspace(0.3, 2 * np.pi, 60, endpoint=False)
    th = np.concatenate([arc, coarse])
    dense = np.column_stack([100 * np.cos(th), 100 * np.sin(th)])
    kept = merge_clusters(dense, True, 0.1)
    assert len(kept) > 60 + 30
    # never fewer than four points left
    few = np.repeat(pts[::14], 3, axis=0) + np.tile([[0.0, 0.0], [0.01, 0.0], [0.02, 0.0]], (3, 1))
    assert len(merge_clusters(few, True, 0.1)) == 9
