"""Smoothing B-spline fits of section loops and profiles.

Closed loops are fitted as periodic cubic P-splines (penalised regression
splines, Eilers & Marx) on uniform knots (:mod:`surfacing.periodic`).  Open
profiles use clamped knots and a generalised eigenbasis.  In both cases the
penalty weight is not a constant: it follows from the noise
variance estimated from the data itself (second differences of the raw points
normal to the curve), so a clean scan keeps its detail and a noisy
one is smoothed as much as its noise demands: the penalty weight is the
largest whose residual stays within the noise budget (discrepancy principle).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline

from .errors import ParameterError
from .params import Bounds, Params, param
from .noise import estimate_noise, merge_clusters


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


def choose_lambdas(ghat2: np.ndarray, beta: np.ndarray, delta: np.ndarray, sq_norm: np.ndarray,
                   target: np.ndarray, grid: tuple[float, float, int]) -> np.ndarray:
    """The largest penalty weight whose residual stays within the noise budget,
    for each of G fits sharing one basis.

    This is the discrepancy principle (Reinsch's criterion for smoothing
    splines): the smoothest curve that is statistically consistent with the
    measured noise.

    Args:
        ghat2: (G, K) squared norms of the right-hand side in a basis that
            diagonalises both B^T B and the penalty, summed over coordinates.
        beta, delta: (K,) eigenvalues of B^T B and of the penalty.
        sq_norm: (G,) squared norm of the (centred) data.
        target: (G,) the residual sum of squares the noise alone explains.
        grid: log10 range and count of the weights tried.

    Returns:
        (G,) penalty weights.
    """
    lo, hi, n = grid
    lams = np.max(beta) * 10.0 ** np.linspace(lo, hi, int(n))
    den = beta[None, :] + lams[:, None] * delta[None, :]
    rss = sq_norm[:, None] - np.sum(ghat2[:, None, :] * (2.0 / den - beta[None, :] / den**2)[None], axis=2)
    ok = rss <= target[:, None]
    found = ok.any(axis=1)
    i = np.where(found, len(lams) - 1 - np.argmax(ok[:, ::-1], axis=1), 0)
    out = lams[i]
    g = np.flatnonzero(found & (i + 1 < len(lams)))  # interpolate the crossing in log(lambda)
    if g.size:
        j = i[g]
        r0, r1 = rss[g, j], rss[g, j + 1]
        f = np.where(r1 > r0, (target[g] - r0) / np.where(r1 > r0, r1 - r0, 1.0), 0.0)
        out[g] = np.exp(np.log(lams[j]) + f * (np.log(lams[j + 1]) - np.log(lams[j])))
    return out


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
    lam = float(choose_lambdas(np.sum(ghat**2, axis=1)[None], np.ones(n), evals, np.array([sq_norm]),
                               np.array([target]), params.lambda_grid)[0])
    c = li.T @ (evecs @ (ghat / (1.0 + lam * evals)[:, None])) + mean
    return t, c, sigma
