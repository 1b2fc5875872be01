"""Property-based tests (hypothesis): the loaders and the curve fits on random
input never crash, hang or compute silently with NaNs; they return a sound
result or raise a scanblock error."""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from surfacing import ClosedCurve, OpenCurve, ParameterError, ScanblockError, load_scan

# (points, half-axes, noise, seed, one far outlier): includes coincident points
# (both half-axes 0), lines (one 0) and sub-micrometre loops
LOOPS = st.tuples(st.integers(3, 300), st.floats(0.0, 400.0), st.floats(0.0, 400.0),
                  st.one_of(st.just(0.0), st.floats(1e-300, 30.0)), st.integers(0, 2**32 - 1), st.booleans())


def _loop(n, rx, ry, noise, seed, spike) -> np.ndarray:
    """``points : (n, 2) float`` around an ellipse, in order."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 2.0 * np.pi, n))
    p = np.column_stack([rx * np.cos(t), ry * np.sin(t)]) + rng.normal(0.0, noise, (n, 2))
    if spike:
        p[n // 2] *= 20.0
    return p


def _fit(cls, p):
    """The fit with NaN arithmetic an error: (curve or None if refused)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            return cls.fit(p)
        except ParameterError:
            return None


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(LOOPS)
def test_a_closed_fit_is_finite_or_refused(loop):
    c = _fit(ClosedCurve, _loop(*loop))
    if c is not None:
        assert np.isfinite(c.ctrl).all() and np.isfinite(c.sample(64)).all() and c.length > 0


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(LOOPS)
def test_an_open_fit_is_finite_or_refused(loop):
    p = _loop(*loop)
    c = _fit(OpenCurve, p[np.argsort(p[:, 0], kind="stable")])
    if c is not None:
        assert np.isfinite(c.ctrl).all() and np.isfinite(c.sample(64)).all()


@settings(max_examples=60, deadline=None)
@given(st.floats(60.0, 300.0), st.floats(60.0, 300.0), st.floats(0.0, 1.0), st.integers(0, 2**32 - 1))
def test_a_noisy_ellipse_is_fitted_within_its_noise(rx, ry, noise, seed):
    """Independent truth: every fitted point lies near the true ellipse (its
    implicit equation, to first order the distance over the gradient)."""
    c = ClosedCurve.fit(_loop(400, rx, ry, noise, seed, False))
    q = c.sample(200)
    f = (q[:, 0] / rx) ** 2 + (q[:, 1] / ry) ** 2 - 1.0
    grad = 2.0 * np.hypot(q[:, 0] / rx**2, q[:, 1] / ry**2)
    assert np.abs(f / grad).max() < 1.0 + 3.0 * noise


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("bytes")


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.one_of(st.binary(max_size=2000),
                 st.lists(st.sampled_from([b"ply\n", b"format ascii 1.0\n", b"element vertex 3\n", b"element face 1\n",
                                           b"property float x\n", b"end_header\n", b"v 1 2 3\n", b"f 1 2 3\n",
                                           b"1 2 3\n", b"nan inf -inf\n", b"solid x\n", b"OFF\n3 1 0\n"]),
                          max_size=40).map(b"".join)),
       st.sampled_from(["ply", "obj", "stl", "off", "xyz", "csv", "txt", "glb"]))
def test_any_bytes_load_or_raise_a_scan_error(folder, data, ext):
    path = folder / f"scan.{ext}"
    path.write_bytes(data)
    try:
        raw = load_scan(path)
    except ScanblockError:
        return
    assert raw.vertices.ndim == 2 and raw.vertices.shape[1] == 3 and len(raw.vertices) > 0
