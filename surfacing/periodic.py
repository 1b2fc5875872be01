"""Periodic cubic smoothing B-splines of closed section loops, one loop or many at once.

Each loop is resampled at uniform arc length, so its normal equations are
circulant and solved exactly with the FFT (:mod:`surfacing.fitting` explains
the penalty and how its weight follows from the noise).  Loops that share a
knot count are fitted together: the solves, the pilot curves and the
projections onto them run on stacked arrays, which is what makes a stack of
hundreds of sections cheap; each loop gets the fit it gets alone (to rounding).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.interpolate import BSpline

from .errors import ParameterError
from .fitting import FitParams, choose_lambdas
from .noise import estimate_noise, fast_median, merge_clusters


def _cardinal_weights(r: int) -> np.ndarray:
    """Values of the cardinal cubic B-spline (support [0, 4]) at i / r, i < 4r."""
    x = np.arange(4 * r) / r
    t = np.arange(5, dtype=float)
    return BSpline.basis_element(t, extrapolate=False)(x)


@lru_cache(maxsize=64)
def _periodic_system(k: int, r: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sample indices and weights of B^T and the eigenvalues of B^T B.

    With k uniform spans sampled r times each, column j of the design matrix
    B is the cardinal B-spline at samples r*j ... r*j + 4r - 1 (mod k*r), so
    B^T B is circulant and diagonal in the Fourier basis.
    """
    m = k * r
    w = np.nan_to_num(_cardinal_weights(r))
    idx = (r * np.arange(k)[:, None] + np.arange(4 * r)[None, :]) % m
    col = np.zeros(k)
    for shift in range(4):  # overlap of column 0 with column `shift`
        if shift < k:
            ov = float(np.sum(w[r * shift:] * w[: 4 * r - r * shift]))
            col[shift % k] += ov
            if shift:
                col[(-shift) % k] += ov
    beta = np.real(np.fft.fft(col))
    return idx, w, beta


@dataclass(frozen=True, eq=False)
class PeriodicFit:
    """Result of a closed fit: control points and the fit's diagnostics."""

    ctrl: np.ndarray
    noise: float
    lam: float
    rms: float


def smooth_loop(points: np.ndarray, window: int) -> np.ndarray:
    """Circular moving average of an ordered loop over ``window`` points."""
    p = np.asarray(points, dtype=float)
    if window <= 1 or len(p) <= 2 * window:
        return p
    kern = np.ones(window) / window
    ext = np.vstack([p[-(window // 2):], p, p[: window - 1 - window // 2]])
    return np.column_stack([np.convolve(ext[:, j], kern, mode="valid") for j in range(p.shape[1])])


def resample_closed(points: np.ndarray, m: int, seam: np.ndarray | None = None,
                    window: int = 1, smoothed: np.ndarray | None = None
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Resample a closed polyline at m points of uniform arc length.

    Args:
        points: (N, 2) ordered loop (not repeating the first point).
        m: number of samples.
        seam: optional (2,) unit direction; sampling starts where the ray from
            the polygon centroid along it crosses the loop.
        window: the arc length is measured on a copy of the loop smoothed by a
            circular moving average of this many points, so that noise does
            not jitter the parameter (the samples still interpolate the raw
            points).
        smoothed: the loop already smoothed with ``window`` (saves the work).

    Returns:
        (samples, fraction of the way along its polyline segment of each
        sample, parameter in [0, 1) of each input point)
    """
    p = np.asarray(points, dtype=float)
    n = len(p)
    q = smooth_loop(p, window) if smoothed is None else smoothed
    qc = np.vstack([q, q[:1]])
    seg = np.linalg.norm(np.diff(qc, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(s[-1])
    s0 = 0.0
    if seam is not None:
        c = q.mean(axis=0)
        d = qc - c
        side = d[:, 0] * seam[1] - d[:, 1] * seam[0]
        along = d @ seam
        cross = np.flatnonzero(((side[:-1] <= 0) & (side[1:] > 0)) | ((side[:-1] > 0) & (side[1:] <= 0)))
        if cross.size:
            f = side[cross] / (side[cross] - side[cross + 1])
            proj = along[cross] + f * (along[cross + 1] - along[cross])
            j = int(np.argmax(proj))
            s0 = float(s[cross[j]] + f[j] * seg[cross[j]])
    target = (s0 + total * np.arange(m) / m) % total
    idx = np.clip(np.searchsorted(s, target, side="right") - 1, 0, n - 1)
    frac = np.where(seg[idx] > 0, (target - s[idx]) / np.where(seg[idx] > 0, seg[idx], 1.0), 0.0)
    pc = np.vstack([p, p[:1]])
    samples = pc[idx] + frac[:, None] * (pc[idx + 1] - pc[idx])
    u_raw = np.mod(s[:-1] - s0, total) / total
    return samples, frac, u_raw


def _noise_rss(sigma: np.ndarray, frac: np.ndarray, components: float) -> np.ndarray:
    """(G,) residual sum of squares that noise alone puts into each fit's resampled points.

    Each sample interpolates two raw points a fraction ``frac`` (G, m) apart, so
    it carries ``frac**2 + (1 - frac)**2`` of their variance.  ``components`` is
    2 when tangential scatter counts as much as the measured normal ``sigma``
    (G,) (chord-length parameter), 1 when each point sits at its own foot
    parameter so that only the normal scatter remains.
    """
    return components * sigma**2 * np.sum(frac**2 + (1.0 - frac) ** 2, axis=1)


def _apply_basis(c: np.ndarray, k: int, r: int) -> np.ndarray:
    """(G, k*r, D) the curves at their k*r uniform samples, B @ c, from the four
    control points of c (G, k, D) that act on each sample."""
    _, w, _ = _periodic_system(k, r)
    j = np.arange(k * r)
    span, rem = j // r, j % r
    out = np.zeros((len(c), k * r, c.shape[2]))
    for t in range(4):
        out += w[rem + r * t][None, :, None] * c[:, (span - t) % k]
    return out


def _solve(samp: np.ndarray, frac: np.ndarray, k: int, r: int, sigma: np.ndarray, n_raw: np.ndarray,
           params: FitParams, components: float) -> tuple[np.ndarray, np.ndarray]:
    """Penalised fits of G loops' k*r uniform samples (G, k*r, 2), with their
    interpolation fractions (G, k*r), noise (G,) and raw point counts (G,);
    returns (control points (G, k, 2), penalty weights (G,))."""
    idx, w, beta = _periodic_system(k, r)
    mean = samp.mean(axis=1, keepdims=True)
    cen = samp - mean
    g = np.einsum("gkij,i->gkj", cen[:, idx], w)
    ghat = np.fft.fft(g, axis=1)
    delta = (2.0 * np.sin(np.pi * np.arange(k) / k)) ** (2 * params.penalty_order)
    ghat2 = np.sum(np.abs(ghat) ** 2, axis=2) / k
    tol = 1.0 + params.noise_tolerance_sd * np.sqrt(2.0 * params.noise_correlation / n_raw)
    target = params.noise_factor * tol * _noise_rss(sigma, frac, components)
    lam = choose_lambdas(ghat2, beta, delta, np.sum(cen**2, axis=(1, 2)), target, params.lambda_grid)
    c = np.real(np.fft.ifft(ghat / (beta[None, :] + lam[:, None] * delta[None, :])[:, :, None], axis=1)) + mean
    return c, lam


def _evaluate(c: np.ndarray, loop: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points, first and second derivatives (each (N, 2)) of the periodic splines
    c (G, k, 2) on uniform knots, curve ``loop[i]`` at parameter ``u[i]``."""
    k = c.shape[1]
    s = np.mod(u, 1.0) * k
    span = np.minimum(np.floor(s).astype(np.int64), k - 1)
    t = s - span
    t2, t3, v = t * t, t * t * t, 1.0 - t
    basis = (v * v * v / 6.0, (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0, (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
             t3 / 6.0)
    first = (-0.5 * v * v, 1.5 * t2 - 2.0 * t, -1.5 * t2 + t + 0.5, 0.5 * t2)
    second = (v, 3.0 * t - 2.0, 1.0 - 3.0 * t, t)
    p = np.zeros((len(u), c.shape[2]))
    d1, d2 = np.zeros_like(p), np.zeros_like(p)
    for a in range(4):
        q = c[loop, (span + a - 3) % k]
        p += basis[a][:, None] * q
        d1 += first[a][:, None] * q
        d2 += second[a][:, None] * q
    return p, d1 * k, d2 * (k * k)


def _project(pts: np.ndarray, loop: np.ndarray, c: np.ndarray, dense: np.ndarray, guess: np.ndarray,
             reach: int) -> np.ndarray:
    """(N,) parameter of each point's foot on its loop's spline (``loop`` (N,) indexes
    c (G, k, 2) and its ``dense`` (G, nd, 2) samples): the nearest dense sample
    within ``reach`` of the guessed sample index, then two Newton steps on
    (C(u) - p) . C'(u) = 0."""
    nd = dense.shape[1]
    off = np.arange(-reach, reach + 1)
    cand = (np.round(guess).astype(np.int64)[:, None] + off[None, :]) % nd
    diff = dense[loop[:, None], cand] - pts[:, None, :]
    u = cand[np.arange(len(pts)), np.argmin(np.einsum("ijk,ijk->ij", diff, diff), axis=1)] / nd
    for _ in range(2):
        cu, d1, d2 = _evaluate(c, loop, u)
        e = cu - pts
        g = np.einsum("ij,ij->i", e, d1)
        h = np.einsum("ij,ij->i", d1, d1) + np.einsum("ij,ij->i", e, d2)
        u = u - np.where(h > 0, g / np.where(h > 0, h, 1.0), 0.0)
    return np.mod(u, 1.0)


@dataclass(frozen=True, eq=False)
class _Loop:
    """A loop ready to fit: its merged points, noise, knot count, passes and samples."""

    pts: np.ndarray
    sigma: float
    k: int
    passes: int
    samp: np.ndarray
    frac: np.ndarray
    u_raw: np.ndarray


def _prepare(points: np.ndarray, params: FitParams, seam: np.ndarray | None) -> _Loop:
    pts = merge_clusters(points, True, params.cluster_fraction, params.cluster_majority)
    n = len(pts)
    if n < 4:
        raise ParameterError("a closed curve needs at least 4 points")
    seg = np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1)
    if not np.isfinite(seg).all():
        raise ParameterError("a closed curve needs finite points")
    spread = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
    if spread[-1] <= 1e-9 * spread[0] or np.ptp(pts, axis=0).max() < 1e-6:  # coincident or collinear
        raise ParameterError("a closed curve needs points that span an area")
    med = fast_median(seg)
    step = med if med > 0 else float(seg.mean() + 1e-12)
    sigma = max(estimate_noise(pts, True, params.noise_scale_mm, params.noise_correlation_mm),
                params.min_noise_mm)
    noisy = sigma > params.reparameterise_above_mm
    window = int(max(1, round(params.parameter_window_mm / step))) if noisy else 1
    window += 1 - window % 2
    sm = smooth_loop(pts, window)
    perim = float(np.linalg.norm(np.diff(np.vstack([sm, sm[:1]]), axis=0), axis=1).sum())
    q = params.knot_quantum
    k = int(np.clip(q * round(perim / params.knot_spacing_mm / q), params.min_knots, params.max_knots))
    samp, frac, u_raw = resample_closed(pts, k * params.samples_per_span, seam, window, sm)
    return _Loop(pts, sigma, k, params.reparameterise if noisy else 0, samp, frac, u_raw)


def _reparameterised(lp: _Loop, uf: np.ndarray, cum: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """A loop's m uniform samples and their fractions on the arc-length parameter
    of its points' feet ``uf`` on the pilot curve (``cum``: the pilot's
    cumulative length at its dense samples)."""
    nd = len(cum) - 1
    u_new = np.interp(uf * nd, np.arange(nd + 1), cum) / cum[-1]
    order = np.argsort(u_new, kind="stable")
    us, ps = u_new[order], lp.pts[order]
    u_ext = np.concatenate([us - 1.0, us, us + 1.0])
    p_ext = np.vstack([ps, ps, ps])
    uj = np.arange(m) / m
    j = np.clip(np.searchsorted(u_ext, uj, side="right") - 1, 0, len(u_ext) - 2)
    du = u_ext[j + 1] - u_ext[j]
    frac = np.where(du > 0, (uj - u_ext[j]) / np.where(du > 0, du, 1.0), 0.0)
    return p_ext[j] + frac[:, None] * (p_ext[j + 1] - p_ext[j]), frac


def _fit_group(loops: list[_Loop], params: FitParams) -> list[PeriodicFit]:
    """Fits of loops that share their knot count and passes."""
    k, passes, r = loops[0].k, loops[0].passes, params.samples_per_span
    m = k * r
    samp = np.array([lp.samp for lp in loops])
    frac = np.array([lp.frac for lp in loops])
    sigma = np.array([lp.sigma for lp in loops])
    counts = np.array([len(lp.pts) for lp in loops])
    n_raw = counts.astype(float)
    c, lam = _solve(samp, frac, k, r, sigma, n_raw, params, components=2 * params.pilot_smoothing if passes else 2)
    # every loop's raw points stacked, with the loop each belongs to
    pts = np.vstack([lp.pts for lp in loops])
    loop = np.repeat(np.arange(len(loops)), counts)
    guess = np.concatenate([lp.u_raw for lp in loops])
    starts = np.concatenate([[0], np.cumsum(counts)])
    for _ in range(passes):
        nd = 2 * m
        dense = _apply_basis(c, k, 2 * r)  # (G, nd, 2): the pilot curves at nd uniform parameters
        seglen = np.linalg.norm(np.roll(dense, -1, axis=1) - dense, axis=2)
        cum = np.concatenate([np.zeros((len(loops), 1)), np.cumsum(seglen, axis=1)], axis=1)
        uf = _project(pts, loop, c, dense, guess * nd, reach=max(8, nd // 32))
        re = [_reparameterised(lp, uf[a:b], cum[i], m) for i, (lp, a, b) in enumerate(zip(loops, starts, starts[1:]))]
        samp = np.array([s for s, _ in re])
        frac = np.array([f for _, f in re])
        c, lam = _solve(samp, frac, k, r, sigma, n_raw, params, components=1)
    res = _apply_basis(c, k, r) - samp
    rms = np.sqrt(np.mean(np.sum(res**2, axis=2), axis=1))
    return [PeriodicFit(ctrl=c[i], noise=float(sigma[i]), lam=float(lam[i]), rms=float(rms[i]))
            for i in range(len(loops))]


def fit_periodic_many(loops: list[np.ndarray], params: FitParams = FitParams()) -> list[PeriodicFit]:
    """Fit a periodic cubic smoothing B-spline to each of many ordered closed loops.

    Two passes: a pilot fit on the (window-smoothed) chord-length parameter,
    then a fit on the parameter of each point's foot on the pilot curve, which
    removes the random-walk drift that noise puts into chord lengths.  Loops
    with the same knot count are fitted together.

    Args:
        loops: (N_i, 2) ordered loop points in mm, each.
        params: fit parameters.

    Returns:
        One fit per loop, in order: control points (K, 2) on uniform knots, the
        noise estimate, the penalty weight and the RMS residual at the resampled points.

    Raises:
        ParameterError: a loop of fewer than 4 points, or of points that span no area.
    """
    seam = np.asarray(params.seam_direction, dtype=float)
    seam = seam / np.linalg.norm(seam) if np.linalg.norm(seam) > 0 else None
    prepared = [_prepare(p, params, seam) for p in loops]
    groups: dict[tuple[int, int], list[int]] = {}
    for i, lp in enumerate(prepared):
        groups.setdefault((lp.k, lp.passes), []).append(i)
    out: list[PeriodicFit | None] = [None] * len(prepared)
    for ids in groups.values():
        for i, f in zip(ids, _fit_group([prepared[i] for i in ids], params)):
            out[i] = f
    return out


def fit_periodic(points: np.ndarray, params: FitParams = FitParams()) -> PeriodicFit:
    """Fit a periodic cubic smoothing B-spline to an ordered closed loop
    (:func:`fit_periodic_many` of one loop).

    Args:
        points: (N, 2) ordered loop points in mm.
        params: fit parameters.

    Returns:
        Control points (K, 2) on uniform knots, the noise estimate, the penalty
        weight and the RMS residual at the resampled points.
    """
    return fit_periodic_many([points], params)[0]
