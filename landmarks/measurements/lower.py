"""Measurements of the lower body, for skirts and trousers: stature and the
heights of the hip, the crotch and the knee, waist to knee and to floor, the
crotch length, and the thigh, knee, calf and ankle girths.

The legs are found on horizontal sections of the scan below the crotch,
every :attr:`~landmarks.params.MeasureParams.leg_section_spacing_mm`: on each
side the largest loop (a hand hanging beside the thigh is smaller) whose
centre lies within ``leg_max_offset_fraction`` of stature of the body's
centre line and which lies wholly on its side of it.  Each girth is that loop's tape girth (convex hull), as a tape
measure takes it; the levels follow the leg's own girth profile (the
narrowest above the calf is the knee, the fullest below it the calf, the
narrowest above the ankle bones the ankle).  Where the legs touch, the loop
across both is cut at the centre line (a tape around one thigh passes between
them there), with a warning.

The crotch length is measured on the section of the scan by the vertical
plane through the front and back waist points (the mid-sagittal plane), cut
off just below the crotch height (thighs that touch below it are bridged
there, as a tape passes them): the arc from the front waist down through the
crotch to the back waist, taken taut (a tape held at both ends bridges the
gap between the buttocks), split at its lowest point into front and back.
"""

from __future__ import annotations

import numpy as np

from surfacing import Plane

from .catalogue import Missing, Taken, measurement
from .paths import Arc

#: Fewest leg sections in a search range for its smallest or largest girth to be taken.
MIN_LEG_SECTIONS = 3
#: The crotch length's section is cut from the scan this far below the crotch
#: and above the waist points (mm), and resampled every CROTCH_STEP_MM where cut at the crotch.
CROTCH_CUT_BELOW_MM = 100.0
CROTCH_CUT_ABOVE_MM = 20.0
CROTCH_STEP_MM = 2.0
#: A section's straight span whose middle lies further than this off the scan bridges a hole (mm).
HOLE_OFF_SURFACE_MM = 2.0
#: Points sampled along the crotch arc to find its lowest point; the crotch
#: point is the middle of the arc's samples within CROTCH_BOTTOM_MM of it (mm).
CROTCH_ARC_SAMPLES = 2000
CROTCH_BOTTOM_MM = 1.0


def _leg_profile(ctx) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """{side: (heights, tape girths, split)} of each leg, from the ankle up to
    just below the crotch; NaN where that side has no leg loop; split where
    the legs touch and the loop across both is cut at the centre line."""
    from surfacing import horizontal_sections
    from surfacing.hull import hull_perimeters

    if "legs" in ctx.cache:
        return ctx.cache["legs"]
    scan, p = ctx.body.scan, ctx.params
    top = scan.crotch_height - p.leg_below_crotch_mm
    if top <= p.leg_section_spacing_mm:
        raise Missing("the scan has no legs below the crotch")
    secs = horizontal_sections(scan, p.leg_section_spacing_mm, top, ctx.body.section_params)
    cx = float(ctx.p("back_neck")[0])
    far = p.leg_max_offset_fraction * scan.stature
    z = np.array([s.plane.origin[2] for s in secs])
    out = {}
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        g = np.full(len(secs), np.nan)
        picked, split = {}, set()
        for i, s in enumerate(secs):
            # a leg's own loop lies wholly on its side (thighs that touch make one loop across the centre line)
            loops = [lp for lp in s.loops if sgn * (s.plane.to_world(lp.centroid[None])[0][0] - cx) < far
                     and np.all(sgn * (s.plane.to_world(lp.points)[:, 0] - cx) > 0.0)]
            if loops:
                lp = max(loops, key=lambda q: q.area)
                if len(lp.points) >= 3:
                    picked[i] = lp.points
            else:
                half = _touching_half(s, cx, sgn)
                if half is not None:
                    picked[i] = half
                    split.add(i)
        if picked:
            g[list(picked)] = hull_perimeters(list(picked.values()))
        out[side] = (z, g, np.isin(np.arange(len(secs)), list(split)))
    ctx.cache["legs"] = out
    return out


def _touching_half(sec, cx: float, sgn: float) -> np.ndarray | None:
    """Where the thighs touch: the half on one side (``sgn`` +1 left, -1
    right) of the largest loop crossing the centre line x = ``cx``, cut
    there (a tape around one thigh passes between them at the midline), as
    (n, 2) points in the section's plane; None when no loop crosses it."""
    from surfacing.polygons import largest_part_in_box

    best = None
    for lp in sec.loops:
        x = sec.plane.to_world(lp.points)[:, 0]
        if x.min() < cx < x.max() and (best is None or lp.area > best.area):
            best = lp
    if best is None:
        return None
    w = sec.plane.to_world(best.points)
    (x0, y0), (x1, y1) = w[:, :2].min(axis=0) - 1.0, w[:, :2].max(axis=0) + 1.0
    ring = largest_part_in_box(w[:, :2], (cx, y0, x1, y1) if sgn > 0 else (x0, y0, cx, y1))
    return None if ring is None else sec.plane.to_local(np.column_stack([ring, np.full(len(ring), w[0, 2])]))


def _extreme(ctx, side: str, lo: float, hi: float, pick: str) -> tuple[float, float]:
    """(height, girth) of the smallest ("min") or largest ("max") leg girth
    between ``lo`` and ``hi`` (fractions of stature) on one side."""
    z, g, split = _leg_profile(ctx)[side]
    st = ctx.body.scan.stature
    sel = (z >= lo * st) & (z <= hi * st) & np.isfinite(g)
    if sel.sum() < MIN_LEG_SECTIONS:
        raise Missing(f"no separate {side} leg between {lo * st:.0f} and {hi * st:.0f} mm")
    k = np.flatnonzero(sel)[int(np.argmin(g[sel]) if pick == "min" else np.argmax(g[sel]))]
    if split[k]:
        ctx.notes.append(f"the legs touch at {z[k]:.0f} mm: the {side} leg's girth is cut at the centre line")
    return float(z[k]), float(g[k])


def _knee(ctx, side: str) -> tuple[float, float]:
    return _extreme(ctx, side, *ctx.params.knee_range, "min")


@measurement("stature", "height", seamly2d="height")
def stature(ctx):
    """Stature: vertical distance from the floor to the top of the head."""
    return Taken(float(ctx.body.scan.stature), "highest point of the scan above the floor")


@measurement("hip_height", "height", seamly2d="height_hip")
def hip_height(ctx):
    """Hip height: vertical distance from the floor to the hip level (the
    fullest horizontal girth between the waist and the crotch)."""
    z, _, warn = ctx.hip()
    return Taken(z, "height of the fullest section below the waist", ("back_waist",), {}, warn)


@measurement("crotch_height", "height", seamly2d="leg_crotch_to_floor", freesewing="inseam")
def crotch_height(ctx):
    """Crotch height (inside leg length): vertical distance from the floor to
    the crotch."""
    if not ctx.body.scan.crotch_found:
        raise Missing("no crotch surface found (a hole in the scan at the crotch?)")
    return Taken(float(ctx.body.scan.crotch_height), "lowest downward-facing surface between the legs")


@measurement("waist_to_floor", "height", seamly2d="leg_waist_side_to_floor", freesewing="waistToFloor")
def waist_to_floor(ctx):
    """Waist to floor: vertical distance from the waist level to the floor."""
    return Taken(float(ctx.p("back_waist")[2]), "height of the back waist point", ("back_waist",))


@measurement("knee_height", "height", seamly2d="height_knee", bilateral=True)
def knee_height(ctx):
    """Knee height: vertical distance from the floor to the knee level, where
    the leg is narrowest between the thigh and the calf."""
    v, sides = ctx.bilateral(lambda s: _knee(ctx, s)[0])
    return Taken(v, "height of the leg's narrowest section between the thigh and the calf", (), sides)


@measurement("waist_to_knee", "length", seamly2d="leg_waist_side_to_knee", freesewing="waistToKnee",
             bilateral=True)
def waist_to_knee(ctx):
    """Waist to knee: vertical distance from the waist level down to the knee level."""
    w = float(ctx.p("back_waist")[2])
    v, sides = ctx.bilateral(lambda s: w - _knee(ctx, s)[0])
    return Taken(v, "waist height minus knee height", ("back_waist",), sides)


@measurement("thigh_girth", "large_girth", seamly2d="leg_thigh_upper_circ", freesewing="upperLeg", bilateral=True)
def thigh_girth(ctx):
    """Thigh girth: horizontal girth of the thigh at its fullest, just below
    the crotch, taken as a tape."""
    st = ctx.body.scan.stature
    hi = (ctx.body.scan.crotch_height - ctx.params.leg_below_crotch_mm) / st
    v, sides = ctx.bilateral(lambda s: _extreme(ctx, s, hi - ctx.params.thigh_depth_fraction, hi, "max")[1])
    return Taken(v, "largest leg tape girth just below the crotch", (), sides)


@measurement("knee_girth", "small_girth", seamly2d="leg_knee_circ", freesewing="knee", bilateral=True)
def knee_girth(ctx):
    """Knee girth: horizontal girth of the leg at the knee level, taken as a tape."""
    v, sides = ctx.bilateral(lambda s: _knee(ctx, s)[1])
    return Taken(v, "leg tape girth at the knee level", (), sides)


@measurement("calf_girth", "small_girth", seamly2d="leg_calf_circ", bilateral=True)
def calf_girth(ctx):
    """Calf girth: largest horizontal girth of the calf, below the knee, taken as a tape."""
    st = ctx.body.scan.stature

    def side(s):
        return _extreme(ctx, s, ctx.params.calf_range[0], min(ctx.params.calf_range[1], _knee(ctx, s)[0] / st),
                        "max")[1]
    v, sides = ctx.bilateral(side)
    return Taken(v, "largest leg tape girth below the knee", (), sides)


@measurement("ankle_girth", "small_girth", seamly2d="leg_ankle_circ", freesewing="ankle", bilateral=True)
def ankle_girth(ctx):
    """Ankle girth: smallest horizontal girth of the leg above the ankle bones,
    taken as a tape."""
    v, sides = ctx.bilateral(lambda s: _extreme(ctx, s, *ctx.params.ankle_range, "min")[1])
    return Taken(v, "smallest leg tape girth above the ankle bones", (), sides)


def _above(plane: Plane, loop: np.ndarray, z: float) -> np.ndarray:
    """The loop (n, 2) of a vertical plane cut off below the height ``z`` (the
    largest part), resampled every ``CROTCH_STEP_MM``: thighs that touch below
    the crotch are bridged at its height."""
    from surfacing.polygons import largest_part_in_box

    q = plane.to_world(loop)
    if q[:, 2].min() >= z:
        return loop
    # cut in (distance along the plane horizontally, height): the plane is vertical
    u = np.asarray(plane.xdir)[:2] / np.linalg.norm(np.asarray(plane.xdir)[:2])
    hz = np.column_stack([(q[:, :2] - q[0, :2]) @ u, q[:, 2]])
    (h0, _), (h1, top) = hz.min(axis=0) - 1.0, hz.max(axis=0) + 1.0
    ring = largest_part_in_box(hz, (h0, z, h1, top), CROTCH_STEP_MM)
    return plane.to_local(np.column_stack([q[0, :2] + ring[:, :1] * u, ring[:, 1]]))


def _largest_hole(region, q: np.ndarray, lo: float, hi: float) -> float:
    """Longest straight span of a section's loop ``q`` (n, 3) between the
    heights ``lo`` and ``hi`` whose middle lies off the scan's surface (a
    bridged hole), mm; 0 when there is none.  A span of the surface itself
    lies on its faces."""
    import trimesh

    seg = np.roll(q, -1, axis=0) - q
    mid = q + 0.5 * seg
    length = np.linalg.norm(seg, axis=1)
    cand = np.flatnonzero((mid[:, 2] > lo) & (mid[:, 2] < hi) & (length > 2.0 * HOLE_OFF_SURFACE_MM))
    if not len(cand) or region.faces is None or not len(region.faces):
        return 0.0
    mesh = trimesh.Trimesh(region.vertices, region.faces, process=False)
    _, off, _ = trimesh.proximity.closest_point(mesh, mid[cand])
    holes = length[cand][off > HOLE_OFF_SURFACE_MM]
    return float(holes.max()) if len(holes) else 0.0


def _crotch_arcs(ctx) -> tuple[Arc, Arc]:
    """(front, back) arcs of the crotch length: front waist to the crotch's
    lowest point, and on to the back waist."""
    from .paths import arc_between

    if "crotch" in ctx.cache:
        return ctx.cache["crotch"]
    body, p = ctx.body, ctx.params
    scan = body.scan
    if not scan.crotch_found:
        raise Missing("no crotch surface found (a hole in the scan at the crotch?)")
    a, b = ctx.p("front_waist"), ctx.p("back_waist")
    ab = b - a
    n = np.cross(ab, (0.0, 0.0, 1.0))
    if np.linalg.norm(n) < 1e-6 * max(np.linalg.norm(ab), 1.0):
        raise Missing("the front and back waist points lie one above the other")
    plane = Plane.make(0.5 * (a + b), n, ab)
    zc, z_hi = scan.crotch_height, max(a[2], b[2]) + CROTCH_CUT_ABOVE_MM
    region = body.region(zc - CROTCH_CUT_BELOW_MM, z_hi)
    lp = body.section(plane, zc - CROTCH_CUT_BELOW_MM, z_hi).torso
    if lp is None:
        raise Missing("the mid-sagittal plane misses the torso")
    q = plane.to_world(lp.points)
    if q[:, 2].min() > zc + p.crotch_max_gap_mm:
        raise Missing("the mid-sagittal section does not reach the crotch")
    hole = _largest_hole(region, q, zc, min(a[2], b[2]))
    if hole > p.crotch_max_gap_mm:
        raise Missing(f"a hole in the scan on the crotch's path ({hole:.0f} mm)")
    curve = body.fit_loop(plane, _above(plane, lp.points, zc), "path")
    arc = arc_between(curve, a, b, (0.0, 0.0, -1.0))
    u = arc.params(CROTCH_ARC_SAMPLES)
    z = curve.points3d(u)[:, 2]
    # the crotch point: the middle of the arc's bottom (a flat one where touching thighs are bridged)
    low = np.flatnonzero(z <= z.min() + CROTCH_BOTTOM_MM)
    k = int(low[len(low) // 2])
    if k in (0, len(u) - 1):
        raise Missing("the crotch arc has no lowest point between the waists")
    ctx.cache["crotch"] = (Arc(curve, arc.u0, float(u[k])), Arc(curve, float(u[k]), arc.u1))
    return ctx.cache["crotch"]


@measurement("crotch_length", "length", seamly2d="crotch_length", freesewing="crossSeam")
def crotch_length(ctx):
    """Crotch length: length from the front waist point down through the
    crotch and up to the back waist point, on the mid-sagittal plane, taken
    as a tape held taut."""
    f, b = _crotch_arcs(ctx)
    return Taken(f.taut_length + b.taut_length, "taut arc of the mid-sagittal section through the crotch",
                 ("front_waist", "back_waist"))


@measurement("crotch_length_front", "length", seamly2d="crotch_length_f", freesewing="crossSeamFront")
def crotch_length_front(ctx):
    """Crotch length, front: the front part of the crotch length, from the
    front waist point to the crotch point (the middle of the arc's bottom)."""
    return Taken(_crotch_arcs(ctx)[0].taut_length, "taut arc from the front waist to the crotch",
                 ("front_waist",))


@measurement("crotch_length_back", "length", seamly2d="crotch_length_b")
def crotch_length_back(ctx):
    """Crotch length, back: the back part of the crotch length, from the
    crotch point (the middle of the arc's bottom) to the back waist point."""
    return Taken(_crotch_arcs(ctx)[1].taut_length, "taut arc from the crotch to the back waist",
                 ("back_waist",))
