"""surfacing.periodic: fitting many loops at once gives each loop its own fit,
and the stacked spline evaluation is scipy's."""

import numpy as np
import pytest
from scipy.interpolate import BSpline

from shapes import ellipse_perimeter
from surfacing import ClosedCurve
from surfacing.errors import ParameterError
from surfacing.fitting import FitParams, periodic_coefficients, periodic_knots
from surfacing.periodic import _evaluate, fit_periodic, fit_periodic_many


def _loops(seed: int = 5):
    """Noisy and clean ellipses of several sizes (so several knot counts), 60-900 points."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(14):
        a, b = rng.uniform(60, 200), rng.uniform(50, 140)
        n = int(rng.integers(60, 900))
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        p = np.column_stack([a * np.cos(t), b * np.sin(t)])
        p += rng.normal(scale=[0.0, 0.05, 0.6][i % 3], size=p.shape)
        out.append((a, b, p))
    return out


def test_many_loops_fitted_together_each_get_their_own_fit():
    loops = _loops()
    together = fit_periodic_many([p for _, _, p in loops])
    assert len({len(f.ctrl) for f in together}) >= 3  # several knot-count groups
    for (a, b, p), f in zip(loops, together):
        alone = fit_periodic(p)
        np.testing.assert_allclose(f.ctrl, alone.ctrl, rtol=0, atol=1e-8)
        assert f.noise == alone.noise and abs(f.lam - alone.lam) <= 1e-7 * alone.lam
        # and the fit is the ellipse: its perimeter to 0.5 %
        c = ClosedCurve(ctrl=f.ctrl)
        assert abs(c.length - ellipse_perimeter(a, b)) < 5e-3 * ellipse_perimeter(a, b)


def test_fit_many_keeps_the_order_and_the_curve_class():
    loops = [p for _, _, p in _loops(7)]
    curves = ClosedCurve.fit_many(loops, FitParams())
    assert [len(c.ctrl) for c in curves] == [len(ClosedCurve.fit(p).ctrl) for p in loops]
    assert fit_periodic_many([]) == []


def test_a_bad_loop_among_many_is_refused():
    good = _loops()[0][2]
    with pytest.raises(ParameterError):
        fit_periodic_many([good, np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])])


def test_stacked_evaluation_is_scipys_spline_and_derivatives():
    rng = np.random.default_rng(2)
    c = rng.normal(size=(3, 24, 2)) * 50
    loop = rng.integers(0, 3, 500)
    u = np.concatenate([rng.uniform(-0.5, 1.5, 497), [0.0, 1.0, 23 / 24]])  # wraps, and knots exactly
    p, d1, d2 = _evaluate(c, loop, u)
    for g in range(3):
        s = BSpline(periodic_knots(24), periodic_coefficients(c[g]), 3, extrapolate="periodic")
        m = loop == g
        for got, nu in ((p, 0), (d1, 1), (d2, 2)):
            want = s(np.mod(u[m], 1.0), nu=nu)
            np.testing.assert_allclose(got[m], want, rtol=0, atol=1e-9 * max(1.0, np.abs(want).max()))
