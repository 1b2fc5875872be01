"""The ordered-loop convex hull (surfacing.hull) against Qhull and analytic perimeters."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

import surfacing.hull as hull
from surfacing.hull import hull_perimeter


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
def test_dented_loops_match_qhull(lobes, depth, monkeypatch):
    p = _loop(4096, lambda t: 150.0 * (1.0 - depth * np.cos(lobes * t) ** 2))
    real = hull._qhull_perimeter
    monkeypatch.setattr(hull, "_qhull_perimeter", lambda q: pytest.fail("fell back to Qhull") or real(q))
    assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12, abs=1e-9)
    assert hull_perimeter(p[::-1]) == pytest.approx(_qhull(p), rel=1e-12, abs=1e-9)
    monkeypatch.setattr(hull, "_qhull_perimeter", real)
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


def test_a_loop_that_crosses_itself_gets_qhulls_answer(monkeypatch):
    t = np.arange(4096) / 4096 * 2 * np.pi
    p = np.column_stack([150.0 * np.sin(t), 80.0 * np.sin(2 * t)])  # a figure eight
    calls = []
    real = hull._qhull_perimeter
    monkeypatch.setattr(hull, "_qhull_perimeter", lambda q: calls.append(1) or real(q))
    assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12)
    assert calls


def test_short_or_uneven_loops_fall_back():
    p = _loop(100, lambda t: 100.0 + 10.0 * np.cos(3 * t))
    assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12)
    p = _loop(4097, lambda t: 100.0 + 10.0 * np.cos(3 * t))
    assert hull_perimeter(p) == pytest.approx(_qhull(p), rel=1e-12)
