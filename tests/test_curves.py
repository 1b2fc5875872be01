"""surfacing.curves: fits of analytic sections, girth and curvature against the
formulas, and the curve finders."""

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
