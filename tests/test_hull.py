"""Hull perimeters (surfacing.hull, GEOS through shapely) against Qhull and analytic perimeters."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from surfacing.hull import hull_perimeter, hull_perimeters


def _qhull(p: np.ndarray) -> float:
    h = p[ConvexHull(p).vertices]
    return float(np.linalg.norm(h - np.roll(h, -1, axis=0), axis=1).sum())


def _loop(n: int, r) -> np.ndarray:
    t = np.arange(n) / n * 2 * np.pi
    rad = r(t)
    return np.column_stack([rad * np.cos(t), rad * np.sin(t)])


def test_circle_is_its_own_hull():
    p = _loop(4096, lambda t: np.full_like(t, 150.0))
    exact = 4096 * 2 * 150.0 * np.sin(np.pi / 4096)  # the inscribed regular polygon
    assert hull_perimeter(p) == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("lobes,depth", [(2, 0.15), (3, 0.3), (5, 0.1), (7, 0.05), (12, 0.02)])
def test_dented_loops_match_qhull(lobes, depth):
    p = _loop(4096, lambda t: 150.0 * (1.0 - depth * np.cos(lobes * t) ** 2))
    assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12, abs=1e-9)
    assert hull_perimeter(p[::-1]) == pytest.approx(_qhull(p), rel=1e-12, abs=1e-9)
    assert hull_perimeter(p) < np.linalg.norm(p - np.roll(p, -1, axis=0), axis=1).sum()


def test_random_section_like_loops_match_qhull():
    rng = np.random.default_rng(7)
    for _ in range(60):
        k = rng.integers(2, 9, size=3)
        a = rng.uniform(0.0, 0.12, size=3)
        ph = rng.uniform(0, 2 * np.pi, size=3)

        def r(t):
            return 140.0 + sum(140.0 * ai * np.cos(ki * t + pi) for ai, ki, pi in zip(a, k, ph))

        p = _loop(int(rng.choice([2048, 4096, 4608])), r) * np.array([1.0, rng.uniform(0.5, 1.0)])
        assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12, abs=1e-9)


def test_a_loop_that_crosses_itself_gets_qhulls_answer():
    t = np.arange(4096) / 4096 * 2 * np.pi
    p = np.column_stack([150.0 * np.sin(t), 80.0 * np.sin(2 * t)])  # a figure eight
    assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12)


def test_many_at_once_equal_one_by_one_whatever_their_sizes():
    rng = np.random.default_rng(11)
    loops = [_loop(int(n), lambda t, a=rng.uniform(0, 0.2): 120.0 * (1 + a * np.cos(3 * t)))
             for n in rng.choice([100, 4096, 4097, 5000], size=12)]
    together = hull_perimeters(loops)
    assert together.shape == (12,)
    assert together.tolist() == [hull_perimeter(p) for p in loops]
    assert together == pytest.approx([_qhull(p) for p in loops], rel=1e-12)


def test_degenerate_point_sets():
    seg = np.column_stack([np.linspace(0.0, 30.0, 7), np.linspace(0.0, 40.0, 7)])
    assert hull_perimeter(seg) == pytest.approx(100.0)  # a segment 50 long, both ways
    assert hull_perimeter(np.array([[3.0, 4.0]])) == 0.0
    assert hull_perimeters([]).shape == (0,)


def test_tape_lengths_of_many_curves_are_each_curves_own():
    from surfacing import ClosedCurve, tape_lengths

    rng = np.random.default_rng(4)
    curves = [ClosedCurve.fit(_loop(300, lambda t, a=a: 150.0 * (1 - a * np.cos(2 * t) ** 2)))
              for a in rng.uniform(0.0, 0.3, 5)]
    alone = [ClosedCurve(ctrl=c.ctrl).tape_length for c in curves]
    assert tape_lengths(curves).tolist() == alone
    assert [c.tape_length for c in curves] == alone  # kept on each curve
    assert all(t <= c.length + 1e-9 for t, c in zip(alone, curves))
