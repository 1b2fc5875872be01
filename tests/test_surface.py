"""surfacing.surface: the loft of analytic sections is the analytic surface,
periodic with its seam at the back."""

import numpy as np

from surfacing.surface import SurfaceParams, loft


def _ellipse_axes(z):
    return 150.0 + 0.1 * (z - 1000.0) + 10 * np.sin(z / 40.0), 110.0 - 0.05 * (z - 1000.0)


def test_loft_of_analytic_sections_is_the_analytic_surface():
    zs = np.arange(900.0, 1101.0, 2.0)
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    loops = []
    for z in zs:
        a, b = _ellipse_axes(z)
        loops.append((z, np.column_stack([a * np.cos(t), b * np.sin(t)])))
    s = loft(loops, SurfaceParams(u_ctrl=96, v_knot_spacing_mm=4.0))
    rng = np.random.default_rng(3)
    p = s(rng.random(2000), rng.uniform(0.02, 0.98, 2000))
    a, b = _ellipse_axes(p[:, 2])
    r = np.hypot(p[:, 0] / a, p[:, 1] / b)  # 1 on the analytic surface
    assert np.abs(r - 1).max() * 110.0 < 0.05  # mm, roughly
    # periodic: the seam closes with a continuous tangent
    v = np.linspace(0.05, 0.95, 9)
    g0, g1 = s.grid([0.0, 1e-6], v), s.grid([1 - 1e-6, 1.0 - 2e-6], v)
    assert np.abs(g0[:, 0] - s.grid([1.0], v)[:, 0]).max() < 1e-9
    d_after, d_before = g0[:, 1] - g0[:, 0], g1[:, 0] - g1[:, 1]
    assert np.allclose(d_after, d_before, atol=1e-8)
    # the seam is at the back (+y) of every section
    assert (s.grid([0.0], v)[:, 0, 1] > 100.0).all()



def test_sections_shared_with_the_own_points_give_the_separately_cut_surface(sample_scans):
    """A loft spacing that is a multiple of the own points' spacing takes its sections
    from their cut: the surface and deviation are those of separate cuts."""
    from dataclasses import replace

    from surfacing.sections import SectionParams, horizontal_sections
    from surfacing.surface import OWN_POINTS_SPACING_MM, own_points, surface_between

    scan = sample_scans["female_average"]
    p = SurfaceParams(section_spacing_mm=2.0 * OWN_POINTS_SPACING_MM)
    a = surface_between(scan, 900.0, 1000.0, params=p)
    secs = horizontal_sections(scan, 900.0 + p.margin_mm, 1000.0 - p.margin_mm,
                               replace(SectionParams(), spacing_mm=p.section_spacing_mm))
    b = loft([(float(s.plane.origin[2]), s.torso.points) for s in secs if s.torso is not None], p)
    assert np.array_equal(a.ctrl, b.ctrl)
    assert a.deviation == a.measure_deviation(own_points(scan, *a.z_range, reach_mm=p.own_points_mm))
    assert a.deviation["n"] > 150 and a.deviation["p95_mm"] < 3.0
    c = surface_between(scan, 900.0, 1000.0, params=replace(p, section_spacing_mm=2.5))  # cut on its own
    assert c.ctrl.shape[1] == a.ctrl.shape[1] and c.deviation["p95_mm"] < 3.0
