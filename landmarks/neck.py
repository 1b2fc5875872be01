"""Neck points (study: neck steps 1-6, Table 1 points 1-3).

The study's six neck steps on the body's sections: the minimum-girth
horizontal section below the head top (1) and, tilting sections through its
centre forward, the minimum neck circumference (2); the back neck point on the
lowest horizontal section within the girth deviation of it, whose left and
right points are the temporary side neck points (3); the front neck point, the
innermost point of the sagittal profile below the minimum girth (4); the side
neck points where the neck line crosses the plane at half the depth between
front and back neck points (5); and the neck line, a planar section of the scan
through the neck points (6).  The choices the study leaves open and why they
were made: ``docs/method.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from surfacing import ParameterError, Plane, SectionCurve

from .body import Body, extreme, flat_range, hull_edges, midline_points, run_order, side_points
from .params import ConfidenceParams, NeckParams
from .results import Landmark


@dataclass(frozen=True, eq=False)
class NeckResult:
    """Neck landmarks and curves."""

    landmarks: dict[str, Landmark]
    min_girth_curve: SectionCurve | None = None
    neck_line: SectionCurve | None = None
    min_girth_mm: float | None = None
    tilt_deg: float | None = None
    minimum: "MinimumGirth | None" = None


def _best_plane(points: np.ndarray) -> Plane:
    """Least-squares plane of 3D points, normal pointing up, x axis near world x."""
    c = points.mean(axis=0)
    w, v = np.linalg.eigh((points - c).T @ (points - c))
    n = v[:, 0] if v[2, 0] >= 0 else -v[:, 0]
    return Plane.make(c, n, (1.0, 0.0, 0.0))


#: Samples of the sagittal profile (uniform in the curve parameter) searched for the front neck.
_PROFILE_SAMPLES = 4096


def _front_half(pts: np.ndarray, bin_mm: float) -> np.ndarray:
    """Which samples of a sagittal loop belong to its front profile: those in
    front of the loop's mid depth at their own height (bins of ``bin_mm``).
    A fixed depth such as the neck's centre would cut off the base of a neck
    that leans far forward, which lies behind the centre of its upper part."""
    b = np.floor(pts[:, 2] / bin_mm).astype(np.int64)
    _, inv = np.unique(b, return_inverse=True)
    lo = np.full(inv.max() + 1, np.inf)
    hi = np.full(inv.max() + 1, -np.inf)
    np.minimum.at(lo, inv, pts[:, 1])
    np.maximum.at(hi, inv, pts[:, 1])
    return pts[:, 1] < 0.5 * (lo + hi)[inv]


def _local_max_y(sag: SectionCurve, f0: np.ndarray, p: NeckParams) -> np.ndarray | None:
    """The most posterior local maximum of y on the front profile in the window."""
    wlo, whi = f0[2] - p.front_window_mm[1], f0[2] - p.front_window_mm[0]
    maxima, _ = sag.curve.extremes_along([1.0, 0.0])  # local u is world y
    if not len(maxima):
        return None
    dense = sag.points3d(np.arange(_PROFILE_SAMPLES) / _PROFILE_SAMPLES)
    front = _front_half(dense, p.profile_bin_mm)
    pts = sag.points3d(maxima)
    near = np.rint(np.mod(maxima, 1.0) * _PROFILE_SAMPLES).astype(np.int64) % _PROFILE_SAMPLES
    ok = (pts[:, 2] >= wlo) & (pts[:, 2] <= whi) & front[near]
    return pts[ok][np.argmax(pts[ok, 1])] if ok.any() else None


def _innermost(sag: SectionCurve, f0: np.ndarray, p: NeckParams,
               tol: float) -> tuple[np.ndarray, tuple[float, float], str | None] | None:
    """Deepest point of the front profile's hollow below the neck: the point of
    the sagittal curve furthest inside the convex hull of the front profile
    within the height window (a chin-to-chest chord bridges the hollow), the
    heights where the depth is within ``tol`` of it, and a note if the most
    posterior point replaced it (``front_max_rise_mm``)."""
    pts = sag.points3d(np.arange(_PROFILE_SAMPLES) / _PROFILE_SAMPLES)
    wlo, whi = f0[2] - p.front_window_mm[1], f0[2] - p.front_window_mm[0]
    sel = (pts[:, 2] >= wlo) & (pts[:, 2] <= whi) & _front_half(pts, p.profile_bin_mm)
    if sel.sum() < 5:
        return None
    w = pts[run_order(sel)]
    q = w[:, 1:]  # (y, z)
    # depth of each point inside the hull's front-facing edges (normals toward -y),
    # for the points between the edge's two ends (beyond them the profile may
    # curve away from the edge's line without being any hollow)
    best, depth = None, p.min_recess_mm
    for nrm, off, simplex in hull_edges(q, (-1.0, 0.0), 0.0):
        z0, z1 = sorted(q[simplex, 1])
        d = np.where((q[:, 1] > z0) & (q[:, 1] < z1), -(q @ nrm + off), -np.inf)
        k = int(np.argmax(d))
        if d[k] > depth:
            best, depth = (w[k], flat_range(w[:, 2], d, k, tol), None), d[k]
    post = _most_posterior(w, p.front_posterior_recess_mm)
    if best is not None and post is not None and best[0][2] > w[post, 2] + p.front_max_rise_mm:
        # the chord bridges a neck leaning forward over the chest: its deepest
        # point slid up the neck, above the profile's own innermost point
        note = f"hull point {best[0][2] - w[post, 2]:.0f} mm above the most posterior point"
        best = (w[post], flat_range(w[:, 2], w[:, 1], post, tol), note)
    return best


def _most_posterior(w: np.ndarray, recess: float) -> int | None:
    """Index of the most posterior sample of a window of the front profile if
    the profile comes forward by ``recess`` at the window's lowest and highest
    samples, else None (a profile still running backward at, or only turning
    near, the window's end has no innermost point of its own)."""
    k = int(np.argmax(w[:, 1]))
    lo, hi = int(np.argmin(w[:, 2])), int(np.argmax(w[:, 2]))
    if min(w[k, 1] - w[lo, 1], w[k, 1] - w[hi, 1]) < recess:
        return None
    return k


def _temporary_sides(low: SectionCurve, p: NeckParams) -> tuple[np.ndarray, np.ndarray]:
    """The step-3 section's left and right points: its extreme points along
    +-x ("extreme"), or where it crosses the coronal plane through its centroid
    ("mid_depth": a crossing, well conditioned where the neck's sides are flat)."""
    if p.temporary_side == "mid_depth":
        l, r = side_points(low, float(low.curve.centroid[1]), float(low.curve.centroid[0]))
        if l is not None and r is not None:
            return l, r
    return extreme(low, (1.0, 0.0, 0.0)), extreme(low, (-1.0, 0.0, 0.0))


@dataclass(frozen=True, eq=False)
class MinimumGirth:
    """Steps 1-2: the minimum-girth horizontal section and the tilted minimum."""

    index: int
    horizontal: SectionCurve
    centre: np.ndarray
    tilted: SectionCurve
    girth_mm: float
    tilt_deg: float


def minimum_girth(body: Body, p: NeckParams) -> MinimumGirth | None:
    """Steps 1-2 (None when the search range holds no neck section)."""
    top = body.scan.stature
    lo, hi = top - p.search_from_top_mm[1], top - p.search_from_top_mm[0]
    idx = [i for i, z in enumerate(body.heights) if lo <= z <= hi and body.stack[i].torso is not None]
    if idx:
        # fit only around the shortest raw loop: the fitted girths decide among those
        raw = np.array([body.stack[i].torso.length for i in idx])
        k = int(np.argmin(raw))
        idx = idx[max(0, k - p.refine_sections): k + p.refine_sections + 1]
    cands = list(zip(idx, body.torsos(idx)))
    cands = [(i, c) for i, c in cands if c is not None]
    if not cands:
        return None
    # step 1: minimum-girth horizontal section
    i0, c0 = min(cands, key=lambda t: t[1].girth)
    z0 = float(body.heights[i0])
    cen = np.array([*c0.curve.centroid, z0])
    # step 2: tilt forward 1 deg at a time about the section's centre
    best, best_g, best_a = c0, c0.girth, 0.0
    # only the neck matters: a cylinder about the section's centre
    reach = p.region_radius_factor * c0.girth / (2.0 * np.pi)
    z_lo, z_hi = z0 - reach * np.tan(np.radians(p.tilt_max_deg)) - p.tilt_region_margin_mm, z0 + reach
    angles = [float(a) for a in np.arange(p.tilt_step_deg, p.tilt_max_deg + 1e-9, p.tilt_step_deg)]
    for a, c in zip(angles, body.curves([Plane.tilted(cen, a) for a in angles], z_lo, z_hi, cen, reach)):
        if c is not None and best_g > c.girth > p.min_tilted_fraction * c0.girth:
            best, best_g, best_a = c, c.girth, float(a)
    return MinimumGirth(i0, c0, cen, best, float(best_g), best_a)


def _lowest_within(body: Body, m: MinimumGirth, p: NeckParams, dev: float) -> SectionCurve:
    """Step 3: the lowest horizontal section within ``dev`` of the minimum girth."""
    low = m.horizontal
    ref_g = m.girth_mm if p.deviation_reference == "tilted" else m.horizontal.girth
    steps = int(p.deviation_search_mm / max(body.heights[1] - body.heights[0], 1e-9)) if len(body.heights) > 1 else 0
    for k in range(m.index - 1, max(-1, m.index - 1 - steps), -1):
        c = body.torso(k)
        if c is None or (c.girth - ref_g) / ref_g >= dev:
            break
        low = c
    return low


def find_neck(body: Body, p: NeckParams, deviation: float | None = None,
              tol: float = ConfidenceParams.flat_tolerance_mm, minimum: MinimumGirth | None = None) -> NeckResult:
    """Find back neck, front neck and side neck points and the neck line.

    Args:
        body: the sections of the scan.
        p: neck parameters.
        deviation: girth deviation for the back neck point (defaults to
            ``p.girth_deviation``; group corrections pass the thin group's).
        tol: criterion tolerance of the reported height ranges, mm.
        minimum: steps 1-2 already done with ``p`` (:func:`minimum_girth`).
    """
    dev = p.girth_deviation if deviation is None else deviation
    ids = ("back_neck", "front_neck", "side_neck_left", "side_neck_right")
    m = minimum if minimum is not None else minimum_girth(body, p)
    if m is None:
        return NeckResult({k: Landmark.missing(k, "no neck sections in the search range") for k in ids})
    cen, best, best_g, best_a = m.centre, m.tilted, m.girth_mm, m.tilt_deg
    low = _lowest_within(body, m, p, dev)
    back = midline_points(low, float(cen[0]))[1]
    if back is None:
        back = extreme(low, (0.0, 1.0, 0.0))
    side_l0, side_r0 = _temporary_sides(low, p)
    out = {"back_neck": Landmark.at("back_neck", back,
                                    f"back point of the lowest section within {dev:.0%} of the minimum neck girth")}
    # step 4: innermost point of the sagittal profile through the front of the minimum girth
    f0 = midline_points(best, float(cen[0]))[0]
    if f0 is None:
        f0 = extreme(best, (0.0, -1.0, 0.0))
    sag = body.curve(Plane.vertical(f0, 0.0), f0[2] - p.profile_region_mm[0], f0[2] + p.profile_region_mm[1])
    front, span, note = None, None, None
    lowest = back[2] - p.front_max_drop_fraction * body.scan.stature
    warn: tuple[str, ...] = ()
    if sag is not None:
        if p.front_recess == "local_max":
            front = _local_max_y(sag, f0, p)
        if front is None:
            hit = _innermost(sag, f0, p, tol)
            front, span, note = (None, None, None) if hit is None else hit
        if front is not None and front[2] < lowest and f0[2] - lowest > p.front_window_mm[0]:
            # below any suprasternale: the hollow of the chest, not of the neck
            hit = _innermost(sag, f0, replace(p, front_window_mm=(p.front_window_mm[0], f0[2] - lowest)), tol)
            front, span, note = (None, None, None) if hit is None else hit
            warn = (f"the first front neck point lay more than {p.front_max_drop_fraction:.1%} of stature "
                    "below the back neck point; sought again above that",)
    if front is None:
        out["front_neck"] = Landmark.at("front_neck", f0, "front point of the minimum neck girth",
                                        warn + ("no recess found on the sagittal profile",))
        front = f0
    else:
        how = "innermost point of the sagittal profile below the minimum neck girth"
        out["front_neck"] = Landmark.at("front_neck", front, how + (f" (most posterior: {note})" if note else ""),
                                        warn, height_range=span)
    # step 5-6: neck line and side neck points
    neck_line = None
    try:
        nrm = np.cross(side_l0 - front, side_r0 - front)
        nrm = nrm if nrm[2] >= 0 else -nrm
        origin = (front + side_l0 + side_r0 + back) / 4.0
        fplane = Plane.make(origin, nrm, (1.0, 0.0, 0.0))
        fsec = body.section(fplane, front[2] - p.neck_line_region_mm, back[2] + p.neck_line_region_mm).torso
        y_cut = 0.5 * (side_l0[1] + side_r0[1])
        front_pts = fplane.to_world(fsec.points) if fsec is not None else np.zeros((0, 3))
        # the front half runs from the temporary side points to the front neck:
        # where the tilted plane runs on over the shoulders it is no neck
        half_width = max(abs(side_l0[0] - cen[0]), abs(side_r0[0] - cen[0])) + p.neck_line_side_margin_mm
        front_pts = front_pts[(front_pts[:, 1] < y_cut) & (np.abs(front_pts[:, 0] - cen[0]) <= half_width)]
        back_pts = low.points3d(np.arange(400) / 400)
        back_pts = back_pts[back_pts[:, 1] >= y_cut]
        allp = np.vstack([front_pts, back_pts])
        pl = _best_plane(allp)
        # on the scan: the section by the best-fit plane of the four neck points
        # (the halves' own best-fit plane is horizontal where the front half
        # runs off over the shoulders), else by the plane through the front and
        # back neck points holding the left-right direction, else by the
        # halves' plane; none where every one runs into the chin or shoulders
        key = np.vstack([front, back, side_l0, side_r0])
        n_fb = np.cross(back - front, (1.0, 0.0, 0.0))
        planes = (_best_plane(key), Plane.make(0.5 * (front + back), n_fb if n_fb[2] >= 0 else -n_fb, (1.0, 0.0, 0.0)), pl)
        neck_line = next((c for c in (_on_surface(body, q, np.vstack([allp, key]), p, best_g) for q in planes)
                          if c is not None), None)
        # side neck points on the surface curve of the half that holds that depth
        y_mid = front[1] + p.side_depth_fraction * (back[1] - front[1])
        if y_mid < y_cut and fsec is not None:
            half = body.fit_loop(fplane, fsec.points)
        else:
            half = low
        on_neck = None
        for i, (side, pt) in enumerate(zip(("left", "right"), side_points(half, y_mid, float(cen[0])))):
            lid = f"side_neck_{side}"
            off = abs(pt[0] - cen[0]) if pt is not None else 0.0
            if deviation is None and off > half_width:
                # the neck line ran on over the shoulder: the neck's own section (at the
                # method's own deviation; a profile's parameter rule was calibrated without it)
                on_neck = on_neck or side_points(low, y_mid, float(cen[0]))
                alt = on_neck[i] if on_neck[i] is not None else (side_l0, side_r0)[i]
                out[lid] = Landmark.at(lid, alt, "step-3 section at the side depth (the neck line runs over the "
                                       "shoulder)", (f"the neck line's side point lay {off:.0f} mm from the neck "
                                                     f"centre, beyond the neck's {half_width:.0f} mm",))
            elif pt is not None:
                out[lid] = Landmark.at(lid, pt, "neck line at the side depth between front and back neck points")
            else:
                out[lid] = Landmark.missing(lid, "the neck line does not reach mid depth on this side")
    except (ParameterError, np.linalg.LinAlgError) as exc:
        # a degenerate neck line: the front and temporary side points in line (no
        # plane through them), a half with fewer than 4 points to fit, or no
        # best-fit plane; anything else is a bug and propagates
        for side in ("left", "right"):
            out[f"side_neck_{side}"] = Landmark.missing(f"side_neck_{side}", f"no neck line ({exc})")
    return NeckResult(out, best, neck_line, best_g, best_a, m)


def _on_surface(body: Body, pl: Plane, pts: np.ndarray, p: NeckParams, min_girth: float) -> SectionCurve | None:
    """The neck line on the scan: the section of the scan by the plane ``pl``
    near the neck points ``pts``, if it is a closed loop around the neck whose
    girth is within ``neck_line_girth_range`` of the minimum neck girth (None:
    it ran into the chin or the shoulders, or across a hole)."""
    c = np.asarray(pl.origin)
    reach = p.neck_line_reach_factor * float(np.max(np.linalg.norm(pts[:, :2] - c[:2], axis=1)))
    # the slab holds the whole plane within the cylinder (it rises reach x
    # tan(tilt) across it), so the cylinder alone clips the section
    n = np.asarray(pl.normal)
    rise = reach * float(np.hypot(n[0], n[1])) / max(abs(float(n[2])), 1e-6) + p.neck_line_margin_mm
    try:
        sec = body.section(pl, float(c[2]) - rise, float(c[2]) + rise, centre=c, radius=reach).torso
        if sec is None or sec.bridged:
            return None
        cut = body.fit_loop(pl, sec.points, "neck_line")
    except (ValueError, np.linalg.LinAlgError):  # a degenerate candidate: try the next
        return None
    lo, hi = p.neck_line_girth_range
    return cut if lo * min_girth <= cut.girth <= hi * min_girth else None


#: The point sets that the girth deviation (step 3) moves: the back neck
#: point, and the two side neck points, found together on one neck line.
DEVIATION_SETS = (("back_neck",), ("side_neck_left", "side_neck_right"))
#: The landmarks that the girth deviation moves.
DEVIATION_LANDMARKS = tuple(k for s in DEVIATION_SETS for k in s)


def deviation_sweep(body: Body, p: NeckParams, values, tol: float = ConfidenceParams.flat_tolerance_mm,
                    minimum: MinimumGirth | None = None) -> dict[float, dict[str, float]]:
    """Heights of the back and side neck points for each girth deviation in
    ``values``: the data :func:`landmarks.calibrate.calibrate` chooses the
    deviation from (the study tuned it so for its thin group).

    Returns:
        deviation -> {landmark ID: canonical height, mm} (points not found left out).
    """
    m = minimum if minimum is not None else minimum_girth(body, p)
    out: dict[float, dict[str, float]] = {}
    for v in values:
        lm = find_neck(body, p, float(v), tol, m).landmarks if m is not None else {}
        out[float(v)] = {k: float(lm[k].position[2]) for k in DEVIATION_LANDMARKS if k in lm and lm[k].found}
    return out
