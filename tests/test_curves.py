"""Fits of analytic sections: girth and curvature against the formulas."""

import numpy as np
import pytest

from shapes import ellipse_curvature_at, ellipse_perimeter, elliptic_cylinder
from surfacing import ClosedCurve, OpenCurve, SectionParams, close_chains, slab_points, slice_mesh

HEIGHTS = np.array([101.0, 201.0, 301.0])
U = np.linspace(0.0, 1.0, 2000, endpoint=False)


def _mesh_loops(a, b, noise):
    m = elliptic_cylinder(a, b, noise=noise, segments=256, rings=110)
    ch = slice_mesh(m.vertices, m.faces, np.array([0.0, 0.0, 1.0]), HEIGHTS)
    loops = []
    for k in range(len(HEIGHTS)):
        lps = close_chains([(p[:, :2], c) for p, c in ch.chains_of(k)], SectionParams())
        assert len(lps) == 1 and not lps[0].bridged
        loops.append(lps[0].points)
    return loops


def _curvature_error(c, a, b):
    truth = ellipse_curvature_at(c(U), a, b)
    return np.abs(c.curvature(U) / truth - 1.0)


@pytest.mark.parametrize("a,b", [(150.0, 150.0), (160.0, 120.0)])
@pytest.mark.parametrize("noise", [0.0, 1.0])
def test_mesh_section_girth_within_0p1_percent(a, b, noise):
    for pts in _mesh_loops(a, b, noise):
        c = ClosedCurve.fit(pts)
        assert abs(c.length / ellipse_perimeter(a, b) - 1.0) < 1e-3
        # convex section: tape girth equals contour girth
        assert abs(c.tape_length / c.length - 1.0) < 1e-4


@pytest.mark.parametrize("a,b", [(150.0, 150.0), (160.0, 120.0), (150.0, 100.0)])
def test_clean_curvature_within_1_percent(a, b):
    for pts in _mesh_loops(a, b, 0.0)[:1]:
        err = _curvature_error(ClosedCurve.fit(pts), a, b)
        assert err.max() < 0.011


def test_noisy_circle_curvature_within_1_percent():
    for pts in _mesh_loops(150.0, 150.0, 1.0):
        c = ClosedCurve.fit(pts)
        err = _curvature_error(c, 150.0, 150.0)
        assert np.sqrt(np.mean(err**2)) < 0.01
        assert err.max() < 0.02
        assert 0.6 < c.noise < 1.4  # the noise is measured, not assumed


def test_noisy_ellipse_curvature_rms():
    # Known limit: 1 mm vertex noise leaves 2-4 % RMS curvature error on a
    # 160 x 120 ellipse (the harmonics that carry its curvature peaks are at the
    # noise level); the 1 % of the circle is not reached.
    for pts in _mesh_loops(160.0, 120.0, 1.0):
        err = _curvature_error(ClosedCurve.fit(pts), 160.0, 120.0)
        assert np.sqrt(np.mean(err**2)) < 0.05


def test_noise_free_fit_keeps_detail_noisy_fit_smooths():
    th = np.linspace(0, 2 * np.pi, 600, endpoint=False)
    bump = 150.0 + 3.0 * np.cos(12 * th)  # a 3 mm ripple, 78 mm wavelength
    p = np.column_stack([bump * np.cos(th), bump * np.sin(th)])
    c = ClosedCurve.fit(p)
    r = np.linalg.norm(c(U), axis=1)
    assert r.max() - r.min() > 5.8  # ripple kept (6 mm peak to peak)
    rng = np.random.default_rng(1)
    c2 = ClosedCurve.fit(p + rng.normal(0, 1.0, p.shape))
    assert c2.lam > 10 * c.lam


def test_point_cloud_section_matches_formula():
    a, b = 160.0, 120.0
    rng = np.random.default_rng(3)
    th = rng.uniform(0, 2 * np.pi, 200000)
    z = rng.uniform(0, 400, th.size)
    cloud = np.column_stack([a * np.cos(th), b * np.sin(th), z])
    # a noisy cloud, ordered by angle, is fitted less well than a mesh section
    for noise, tol in ((0.0, 1e-3), (1.0, 2.5e-3)):
        pts = cloud + rng.normal(0, noise, cloud.shape) if noise else cloud
        slab = slab_points(pts, np.array([0.0, 0.0, 1.0]), np.array([200.0]), 2.0)[0]
        from surfacing.sections import _order_cloud_loops

        (loop,) = _order_cloud_loops(slab[:, :2], SectionParams())
        c = ClosedCurve.fit(loop.points)
        assert abs(c.length / ellipse_perimeter(a, b) - 1.0) < tol


def test_curve_finders_on_ellipse():
    a, b = 160.0, 120.0
    th = np.linspace(0, 2 * np.pi, 800, endpoint=False)
    c = ClosedCurve.fit(np.column_stack([a * np.cos(th), b * np.sin(th)]))
    # curvature maxima at the ends of the major axis, minima at the minor axis
    umax = c.curvature_extrema("max")
    assert len(umax) == 2
    assert np.allclose(np.sort(np.abs(c(umax)[:, 0])), [a, a], atol=0.05)
    assert np.allclose(np.abs(c(c.curvature_extrema("min"))[:, 1]), b, atol=0.05)
    assert c.curvature(umax).min() == pytest.approx(a / b**2, rel=0.01)
    # most prominent along +y and most recessed along a diagonal
    assert c(c.extreme_param([0, 1]))[1] == pytest.approx(b, abs=0.02)
    assert c.extreme_point([0, 1]) == pytest.approx(c(c.extreme_param([0, 1])))
    # tangent parallel to x at the top and bottom
    up = c.tangent_parallel([1, 0])
    assert np.allclose(np.abs(c(up)[:, 1]), b, atol=0.05)
    assert len(c.inflections()) == 0
    # closest point
    u = c.closest_param([0.0, 200.0])
    assert c(u) == pytest.approx([0.0, b], abs=0.02)


def test_inflections_of_a_peanut():
    th = np.linspace(0, 2 * np.pi, 800, endpoint=False)
    r = 150 - 40 * np.cos(2 * th)
    c = ClosedCurve.fit(np.column_stack([r * np.cos(th), 1.3 * r * np.sin(th)]))
    assert len(c.inflections()) == 4


def test_open_curve_fit_of_a_profile():
    z = np.linspace(0, 300, 301)
    y = 20 * np.sin(z / 60.0)
    c = OpenCurve.fit(np.column_stack([y, z]))
    p = c(np.linspace(0, 1, 500))
    assert np.abs(p[:, 0] - 20 * np.sin(p[:, 1] / 60.0)).max() < 0.05
    zz = np.linspace(0, 300, 300001)
    assert c.length == pytest.approx(np.sum(np.hypot(np.diff(20 * np.sin(zz / 60.0)), np.diff(zz))), rel=5e-4)
    hi, lo = c.extremes_along([1, 0])
    assert len(hi) == 1 and c(hi)[0, 0] == pytest.approx(20.0, abs=0.05)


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
