"""Smoothing B-spline fits of section loops and profiles.

Closed loops are fitted as periodic cubic P-splines (penalised regression
splines, Eilers & Marx) on uniform knots: the points are resampled at uniform
arc length, so the normal equations are circulant and are solved exactly with
the FFT.  Open profiles use clamped knots and a generalised eigenbasis.  In
both cases the penalty weight is not a constant: it follows from the noise
variance estimated from the data itself (second differences of the raw points
normal to the curve), so a clean scan keeps its detail and a noisy
one is smoothed as much as its noise demands: the penalty weight is the
largest whose residual stays within the noise budget (discrepancy principle).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.interpolate import BSpline

from .errors import ParameterError
from .params import Bounds, Params, param
from .noise import estimate_noise, fast_median, merge_clusters


@dataclass(frozen=True)
class FitParams(Params, relations=(("min_knots", "<=", "max_knots"), ("lambda_grid[0]", "<", "lambda_grid[1]"))):
    """Tunable numbers of the B-spline fits.

    Attributes:
        knot_spacing_mm: target arc length between knots (the finest detail a
            curve can hold), mm.
        min_knots, max_knots: bounds on the number of knot spans.
        samples_per_span: resampled points per knot span.
        penalty_order: order of the difference penalty on control points.
        lambda_grid: (from, to, count): log10 range and count of the penalty
            weights tried.
        noise_factor: multiplies the estimated noise variance (1: as measured).
        parameter_window_mm: arc length over which points are averaged when
            measuring the chord-length parameter, mm.
        reparameterise: passes that re-measure each point's parameter on the
            previous fit (0: chord length only).
        pilot_smoothing: the pilot fit that only supplies the parameter may
            leave this many times the noise in its residual.
        reparameterise_above_mm: only data noisier than this gets the smoothed
            chord length and the second pass, mm.
        knot_quantum: knot counts are rounded to a multiple of this.
        noise_tolerance_sd: the residual may exceed the noise estimate by this
            many standard deviations of a chi-square residual.
        noise_correlation: raw points per independent noise value.
        min_noise_mm: floor of the noise estimate, mm.
        noise_scale_mm: arc length of the neighbourhood that predicts each
            point when the noise is measured, mm.
        noise_correlation_mm: neighbours closer than this are left out of that
            prediction, mm.
        cluster_fraction: runs of points spanning less than this fraction of
            the mean point spacing are merged before fitting...
        cluster_majority: ...where the steps inside such runs are more than
            this share of all steps.
        seam_direction: the closed curve's parameter 0 is where the ray from
            the loop centroid along this in-plane direction meets the loop
            ((0, 0): no fixed seam).
    """

    knot_spacing_mm: float = param(6.0, ge=0.1, le=200.0)
    min_knots: int = param(16, ge=4, le=1000)
    max_knots: int = param(400, ge=4, le=5000)
    samples_per_span: int = param(4, ge=1, le=64)
    penalty_order: int = param(4, ge=1, le=10)
    lambda_grid: tuple[float, float, int] = param((-6.0, 8.0, 57), items=(
        Bounds(ge=-30.0, le=20.0), Bounds(ge=-20.0, le=30.0), Bounds(ge=2, le=10000)))
    noise_factor: float = param(1.0, gt=0.0, le=100.0)
    parameter_window_mm: float = param(10.0, ge=0.0, le=200.0)
    reparameterise: int = param(1, ge=0, le=10)
    pilot_smoothing: float = param(4.0, gt=0.0, le=100.0)
    reparameterise_above_mm: float = param(0.2, ge=0.0, le=100.0)
    knot_quantum: int = param(8, ge=1, le=64)
    noise_tolerance_sd: float = param(2.0, ge=0.0, le=20.0)
    noise_correlation: float = param(3.0, ge=1.0, le=100.0)
    min_noise_mm: float = param(0.005, ge=0.0, le=10.0)
    noise_scale_mm: float = param(15.0, gt=0.0, le=500.0)
    noise_correlation_mm: float = param(4.0, ge=0.0, le=100.0)
    cluster_fraction: float = param(0.1, ge=0.0, lt=1.0)
    cluster_majority: float = param(0.5, ge=0.0, le=1.0)
    seam_direction: tuple[float, float] = param((0.0, 1.0), ge=-1.0, le=1.0, length=2)


def periodic_knots(k: int) -> np.ndarray:
    """Extended uniform knot vector of a periodic cubic spline with k spans on [0, 1]."""
    return np.arange(-3, k + 4, dtype=float) / k


def periodic_coefficients(ctrl: np.ndarray) -> np.ndarray:
    """Wrap k periodic control points into the k + 3 coefficients scipy needs."""
    k = len(ctrl)
    return ctrl[(np.arange(k + 3) - 3) % k]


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


def _choose_lambda(ghat2: np.ndarray, beta: np.ndarray, delta: np.ndarray, sq_norm: float,
                   target: float, grid: tuple[float, float, int]) -> float:
    """The largest penalty weight whose residual stays within the noise budget.

    This is the discrepancy principle (Reinsch's criterion for smoothing
    splines): the smoothest curve that is statistically consistent with the
    measured noise.

    Args:
        ghat2: (K,) squared norms of the right-hand side in a basis that
            diagonalises both B^T B and the penalty, summed over coordinates.
        beta, delta: (K,) eigenvalues of B^T B and of the penalty.
        sq_norm: squared norm of the (centred) data.
        target: the residual sum of squares the noise alone explains.
        grid: log10 range and count of the weights tried.
    """
    lo, hi, n = grid
    lams = np.max(beta) * 10.0 ** np.linspace(lo, hi, int(n))
    den = beta[None, :] + lams[:, None] * delta[None, :]
    rss = sq_norm - np.sum(ghat2[None, :] * (2.0 / den - beta[None, :] / den**2), axis=1)
    ok = np.flatnonzero(rss <= target)
    if ok.size == 0:
        return float(lams[0])
    i = int(ok.max())
    if i + 1 < len(lams):  # interpolate the crossing in log(lambda)
        r0, r1 = rss[i], rss[i + 1]
        f = (target - r0) / (r1 - r0) if r1 > r0 else 0.0
        return float(np.exp(np.log(lams[i]) + f * (np.log(lams[i + 1]) - np.log(lams[i]))))
    return float(lams[i])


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


def _noise_rss(sigma: float, frac: np.ndarray, components: float) -> float:
    """Residual sum of squares that noise alone puts into the resampled points.

    Each sample interpolates two raw points a fraction ``frac`` apart, so it
    carries ``frac**2 + (1 - frac)**2`` of their variance.  ``components`` is 2
    when tangential scatter counts as much as the measured normal ``sigma``
    (chord-length parameter), 1 when each point sits at its own foot
    parameter so that only the normal scatter remains.
    """
    return components * sigma**2 * float(np.sum(frac**2 + (1.0 - frac) ** 2))


def _apply_basis(c: np.ndarray, k: int, r: int) -> np.ndarray:
    """The curve at its k*r uniform samples, B @ c, from the four control
    points that act on each sample."""
    _, w, _ = _periodic_system(k, r)
    j = np.arange(k * r)
    span, rem = j // r, j % r
    out = np.zeros((k * r, c.shape[1]))
    for t in range(4):
        out += w[rem + r * t][:, None] * c[(span - t) % k]
    return out


def _solve_periodic(samp: np.ndarray, frac: np.ndarray, k: int, r: int, sigma: float,
                    n_raw: int, params: FitParams, components: float) -> tuple[np.ndarray, float]:
    """Penalised fit of k*r uniform samples; returns (control points, lambda)."""
    idx, w, beta = _periodic_system(k, r)
    mean = samp.mean(axis=0)
    cen = samp - mean
    g = np.einsum("kij,i->kj", cen[idx], w)
    ghat = np.fft.fft(g, axis=0)
    delta = (2.0 * np.sin(np.pi * np.arange(k) / k)) ** (2 * params.penalty_order)
    ghat2 = np.sum(np.abs(ghat) ** 2, axis=1) / k
    tol = 1.0 + params.noise_tolerance_sd * np.sqrt(2.0 * params.noise_correlation / n_raw)
    target = params.noise_factor * tol * _noise_rss(sigma, frac, components)
    lam = _choose_lambda(ghat2, beta, delta, float(np.sum(cen**2)), target, params.lambda_grid)
    c = np.real(np.fft.ifft(ghat / (beta + lam * delta)[:, None], axis=0)) + mean
    return c, lam


def _project_params(pts: np.ndarray, spline: BSpline, dense: np.ndarray, guess: np.ndarray,
                    reach: int) -> np.ndarray:
    """Parameter of each point's foot on a closed spline: the nearest of the
    ``dense`` samples within ``reach`` of the guessed sample index, then two
    Newton steps on (C(u) - p) . C'(u) = 0."""
    nd = len(dense)
    off = np.arange(-reach, reach + 1)
    cand = (np.round(guess).astype(np.int64)[:, None] + off[None, :]) % nd
    diff = dense[cand] - pts[:, None, :]
    j = cand[np.arange(len(pts)), np.argmin(np.einsum("ijk,ijk->ij", diff, diff), axis=1)]
    u = j / nd
    d1s, d2s = spline.derivative(1), spline.derivative(2)
    for _ in range(2):
        c, d1, d2 = spline(u), d1s(u), d2s(u)
        e = c - pts
        g = np.einsum("ij,ij->i", e, d1)
        h = np.einsum("ij,ij->i", d1, d1) + np.einsum("ij,ij->i", e, d2)
        u = u - np.where(h > 0, g / np.where(h > 0, h, 1.0), 0.0)
    return np.mod(u, 1.0)


def fit_periodic(points: np.ndarray, params: FitParams = FitParams()) -> PeriodicFit:
    """Fit a periodic cubic smoothing B-spline to an ordered closed loop.

    Two passes: a pilot fit on the (window-smoothed) chord-length parameter,
    then a fit on the parameter of each point's foot on the pilot curve, which
    removes the random-walk drift that noise puts into chord lengths.

    Args:
        points: (N, 2) ordered loop points in mm.
        params: fit parameters.

    Returns:
        Control points (K, 2) on uniform knots, the noise estimate, the penalty
        weight and the RMS normal residual at the raw points.
    """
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
    r = params.samples_per_span
    m = k * r
    seam = np.asarray(params.seam_direction, dtype=float)
    seam = seam / np.linalg.norm(seam) if np.linalg.norm(seam) > 0 else None
    samp, frac, u_raw = resample_closed(pts, m, seam, window, sm)
    passes = params.reparameterise if noisy else 0
    c, lam = _solve_periodic(samp, frac, k, r, sigma, n, params,
                             components=2 * params.pilot_smoothing if passes else 2)
    for _ in range(passes):
        spline = BSpline(periodic_knots(k), periodic_coefficients(c), 3, extrapolate="periodic")
        nd = 2 * m
        dense = spline(np.arange(nd) / nd)
        seglen = np.linalg.norm(np.diff(np.vstack([dense, dense[:1]]), axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seglen)])
        uf = _project_params(pts, spline, dense, u_raw * nd, reach=max(8, nd // 32))
        u_new = np.interp(uf * nd, np.arange(nd + 1), cum) / cum[-1]
        order = np.argsort(u_new, kind="stable")
        us, ps = u_new[order], pts[order]
        u_ext = np.concatenate([us - 1.0, us, us + 1.0])
        p_ext = np.vstack([ps, ps, ps])
        uj = np.arange(m) / m
        j = np.clip(np.searchsorted(u_ext, uj, side="right") - 1, 0, len(u_ext) - 2)
        du = u_ext[j + 1] - u_ext[j]
        frac = np.where(du > 0, (uj - u_ext[j]) / np.where(du > 0, du, 1.0), 0.0)
        samp = p_ext[j] + frac[:, None] * (p_ext[j + 1] - p_ext[j])
        c, lam = _solve_periodic(samp, frac, k, r, sigma, n, params, components=1)
    res = _apply_basis(c, k, r) - samp
    return PeriodicFit(ctrl=c, noise=sigma, lam=lam, rms=float(np.sqrt(np.mean(np.sum(res**2, axis=1)))))


def clamped_knots(k: int) -> np.ndarray:
    """Clamped uniform cubic knot vector with k spans on [0, 1]."""
    inner = np.arange(k + 1, dtype=float) / k
    return np.concatenate([[0.0] * 3, inner, [1.0] * 3])


def fit_open(points: np.ndarray, params: FitParams = FitParams()) -> tuple[np.ndarray, np.ndarray, float]:
    """Fit a clamped cubic smoothing B-spline to an ordered open polyline.

    Args:
        points: (N, D) ordered points.
        params: fit parameters.

    Returns:
        (knots, control points (K+3, D), noise estimate)
    """
    pts = merge_clusters(points, False, params.cluster_fraction, params.cluster_majority)
    if len(pts) < 4:
        raise ParameterError("an open curve needs at least 4 points")
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(s[-1])
    if length <= 0:
        raise ParameterError("an open curve needs distinct points")
    k = int(np.clip(round(length / params.knot_spacing_mm), 1, params.max_knots))
    k = max(1, min(k, len(pts) // 2))
    m = max(k * params.samples_per_span + 1, len(pts))
    u = np.linspace(0.0, 1.0, m)
    samp = np.column_stack([np.interp(u * length, s, pts[:, j]) for j in range(pts.shape[1])])
    t = clamped_knots(k)
    b = BSpline.design_matrix(u, t, 3).toarray()
    n = b.shape[1]
    q = min(params.penalty_order, n - 1)
    d = np.diff(np.eye(n), n=q, axis=0)
    a = b.T @ b
    pen = d.T @ d
    ll = np.linalg.cholesky(a + 1e-12 * np.trace(a) / n * np.eye(n))
    li = np.linalg.inv(ll)
    evals, evecs = np.linalg.eigh(li @ pen @ li.T)
    evals = np.maximum(evals, 0.0)
    mean = samp.mean(axis=0)
    g = b.T @ (samp - mean)
    ghat = evecs.T @ (li @ g)
    sigma = max(estimate_noise(pts[:, :2], False, params.noise_scale_mm, params.noise_correlation_mm),
                params.min_noise_mm)
    sq_norm = float(np.sum((samp - mean) ** 2))
    tol = 1.0 + params.noise_tolerance_sd * np.sqrt(2.0 / len(pts))
    target = params.noise_factor * tol * sigma**2 * m * (2.0 / 3.0) * 2.0
    lam = _choose_lambda(np.sum(ghat**2, axis=1), np.ones(n), evals, sq_norm, target, params.lambda_grid)
    c = li.T @ (evecs @ (ghat / (1.0 + lam * evals)[:, None])) + mean
    return t, c, sigma
