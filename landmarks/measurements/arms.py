"""Measurements of the arm, for the sleeve: upper arm (biceps), elbow and
wrist girths, shoulder to elbow and shoulder to wrist.

Each arm is followed down its loops in the horizontal sections (the stack
labels them by side), from just below the axilla to its lowest point (the
fingertips): their centres make the arm's axis, which starts at the
shoulder point.  The arm is cut square to that axis every
``arm_section_step_mm`` and each cut's loop around the axis gives a tape
girth.  Along the axis, from the shoulder point: the wrist at the narrowest
girth within ``wrist_range`` of stature where the hand widens below it
(else the hand is not seen apart, held against the body, and the wrist is
missing), the elbow at ``elbow_fraction`` of the way to the wrist (ANSUR II
women: shoulder to elbow 0.191 of stature, to the wrist 0.339), the upper
arm girth the fullest between the axilla and the elbow.  An arm whose loops
join the torso's has no axis of its own: its measurements are missing with
the reason.
"""

from __future__ import annotations

import numpy as np

from surfacing import Plane

from .catalogue import Missing, Taken, measurement

#: Arm loops may be missing from this many stack sections in a row (scanner holes).
ARM_MAX_MISSING = 5
#: The arm is cut from a region of the scan this far above and below its axis's
#: ends and this far around it (mm).
ARM_REGION_MARGIN_MM = 50.0
ARM_REGION_RADIUS_MM = 150.0
#: Fewest arm loops below the axilla for the arm to have an axis of its own.
MIN_ARM_LOOPS = 20
#: Fewest sections square to the arm's axis to take its girths from.
MIN_ARM_SECTIONS = 10
#: The upper arm girth is sought down to this far above the elbow (mm).
UPPER_ARM_ABOVE_ELBOW_MM = 30.0
#: The elbow girth is the arm's section nearest the elbow within this distance (mm).
ELBOW_WINDOW_MM = 30.0
#: The hand is sought this far below the wrist along the arm's axis (mm).
HAND_SEARCH_MM = 100.0


def _axis(ctx, side: str) -> tuple[np.ndarray, np.ndarray]:
    """(points (n, 3), arc lengths (n,)) of the arm's axis from the shoulder
    point down to the fingertips."""
    key = ("arm_axis", side)
    if key in ctx.cache:
        return ctx.cache[key]
    body, p = ctx.body, ctx.params
    sh, ax = ctx.p(f"shoulder_{side}"), ctx.p(f"axilla_{side}")
    label = f"arm_{side}"
    pts, prev, misses = [], None, 0
    for i in range(body.index(ax[2] - p.arm_below_axilla_mm), -1, -1):
        sec = body.stack[i]
        loops = [lp for lp in sec.loops if lp.label == label]
        if prev is not None:
            loops = [lp for lp in loops
                     if np.linalg.norm(sec.plane.to_world(lp.centroid[None])[0][:2] - prev[:2]) < p.arm_max_step_mm]
        if not loops:
            misses += 1
            if prev is not None and misses > ARM_MAX_MISSING:
                break
            continue
        misses = 0
        lp = max(loops, key=lambda q: q.area)
        prev = sec.plane.to_world(lp.centroid[None])[0]
        pts.append(prev)
    if len(pts) < MIN_ARM_LOOPS:
        raise Missing(f"the {side} arm has no loops of its own below the axilla")
    # every arm_section_step_mm of height, from the shoulder point down
    pts = np.array(pts)[:: max(1, int(round(p.arm_section_step_mm / body.section_params.spacing_mm)))]
    path = np.vstack([sh[None], pts])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    ctx.cache[key] = (path, s)
    return path, s


def _profile(ctx, side: str) -> tuple[np.ndarray, np.ndarray]:
    """(arc lengths, tape girths) of the arm's sections square to its axis, below the axilla."""
    from surfacing.hull import hull_perimeters

    key = ("arm_profile", side)
    if key in ctx.cache:
        return ctx.cache[key]
    path, s = _axis(ctx, side)
    body = ctx.body
    lo, hi = float(path[:, 2].min()) - ARM_REGION_MARGIN_MM, float(path[1:, 2].max()) + ARM_REGION_MARGIN_MM
    centre = path[1:].mean(axis=0)
    radius = float(np.linalg.norm(path[1:, :2] - centre[:2], axis=1).max()) + ARM_REGION_RADIUS_MM
    out_s, loops = [], []
    for k in range(2, len(path) - 2):
        t = path[k + 2] - path[k - 2]
        t /= np.linalg.norm(t)
        x = np.cross(t, (0.0, 1.0, 0.0))
        x = x / np.linalg.norm(x) if np.linalg.norm(x) > 1e-6 else np.array([1.0, 0.0, 0.0])
        lp = body.section(Plane.make(tuple(path[k]), tuple(t), tuple(x)), lo, hi, centre, radius).torso
        if lp is not None and len(lp.points) >= 3:
            out_s.append(s[k])
            loops.append(lp.points)
    out_g = list(hull_perimeters(loops)) if loops else []
    if len(out_s) < MIN_ARM_SECTIONS:
        raise Missing(f"the {side} arm could not be cut square to its axis")
    ctx.cache[key] = (np.array(out_s), np.array(out_g))
    return ctx.cache[key]


def _at(ctx, side: str, lo: float, hi: float, pick: str) -> tuple[float, float]:
    """(arc length, girth) of the smallest / largest girth between arc lengths lo and hi."""
    s, g = _profile(ctx, side)
    sel = (s >= lo) & (s <= hi)
    if sel.sum() < 2:
        raise Missing(f"the {side} arm has no sections between {lo:.0f} and {hi:.0f} mm from the shoulder")
    k = np.flatnonzero(sel)[int(np.argmin(g[sel]) if pick == "min" else np.argmax(g[sel]))]
    return float(s[k]), float(g[k])


def _wrist(ctx, side: str) -> tuple[float, float]:
    """(arc length, girth) of the wrist: the narrowest girth in ``wrist_range``
    of stature along the axis, the hand widening below it."""
    st = ctx.body.scan.stature
    lo, hi = ctx.params.wrist_range
    sw, gw = _at(ctx, side, lo * st, hi * st, "min")
    s, g = _profile(ctx, side)
    below = (s > sw) & (s <= sw + HAND_SEARCH_MM)
    if not below.any() or g[below].max() < gw + ctx.params.hand_rise_mm:
        raise Missing(f"no hand widens below the {side} wrist (held against the body, or cut off)")
    return sw, gw


def _elbow_s(ctx, side: str) -> tuple[float, tuple[str, ...]]:
    """(arc length of the elbow, warnings): from the wrist, or where no wrist
    is seen, from stature (the middle of ``wrist_range``), with a warning."""
    try:
        return ctx.params.elbow_fraction * _wrist(ctx, side)[0], ()
    except Missing as exc:
        st = ctx.body.scan.stature
        return (ctx.params.elbow_fraction * 0.5 * sum(ctx.params.wrist_range) * st,
                (f"{side} elbow placed from stature: {exc}",))


def _axilla_s(ctx, side: str) -> float:
    path, s = _axis(ctx, side)
    return float(s[1])


@measurement("upper_arm_girth", "small_girth", seamly2d="arm_upper_circ", freesewing="biceps", bilateral=True)
def upper_arm_girth(ctx):
    """Upper arm girth: the fullest girth of the upper arm between the axilla
    and the elbow, square to the arm's axis, taken as a tape."""
    warn: list[str] = []

    def side(s):
        e, w = _elbow_s(ctx, s)
        warn.extend(w)
        return _at(ctx, s, _axilla_s(ctx, s), e - UPPER_ARM_ABOVE_ELBOW_MM, "max")[1]
    v, sides = ctx.bilateral(side)
    return Taken(v, "largest tape girth square to the arm's axis between axilla and elbow",
                 ("shoulder_left", "axilla_left", "shoulder_right", "axilla_right"), sides, tuple(warn))


@measurement("elbow_girth", "small_girth", seamly2d="arm_elbow_circ", bilateral=True)
def elbow_girth(ctx):
    """Elbow girth: girth of the arm at the elbow, square to the arm's axis,
    taken as a tape."""
    def side(s):
        e = _wrist(ctx, s)[0] * ctx.params.elbow_fraction
        prof_s, prof_g = _profile(ctx, s)
        near = np.abs(prof_s - e) <= ELBOW_WINDOW_MM
        if not near.any():
            raise Missing(f"the {s} arm has no section within {ELBOW_WINDOW_MM:.0f} mm of the elbow")
        return float(prof_g[near][np.argmin(np.abs(prof_s[near] - e))])
    v, sides = ctx.bilateral(side)
    return Taken(v, "tape girth square to the arm's axis at the elbow", ("shoulder_left", "shoulder_right"), sides)


@measurement("wrist_girth", "small_girth", seamly2d="arm_wrist_circ", freesewing="wrist", bilateral=True)
def wrist_girth(ctx):
    """Wrist girth: the smallest girth of the forearm above the hand, square to
    the arm's axis, taken as a tape."""
    v, sides = ctx.bilateral(lambda s: _wrist(ctx, s)[1])
    return Taken(v, "smallest tape girth square to the arm's axis above the hand", ("shoulder_left", "shoulder_right"),
                 sides)


@measurement("shoulder_to_elbow", "length", seamly2d="arm_shoulder_tip_to_elbow", freesewing="shoulderToElbow",
             bilateral=True)
def shoulder_to_elbow(ctx):
    """Shoulder to elbow: length from the shoulder point down the arm to the elbow."""
    v, sides = ctx.bilateral(lambda s: _wrist(ctx, s)[0] * ctx.params.elbow_fraction)
    return Taken(v, "along the arm's axis from the shoulder point to the elbow", ("shoulder_left", "shoulder_right"),
                 sides)


@measurement("shoulder_to_wrist", "length", seamly2d="arm_shoulder_tip_to_wrist", freesewing="shoulderToWrist",
             bilateral=True)
def shoulder_to_wrist(ctx):
    """Shoulder to wrist (arm length): length from the shoulder point down the
    arm over the elbow to the wrist."""
    v, sides = ctx.bilateral(lambda s: _wrist(ctx, s)[0])
    return Taken(v, "along the arm's axis from the shoulder point to the wrist", ("shoulder_left", "shoulder_right"),
                 sides)


@measurement("shoulder_to_armpit", "length", seamly2d="arm_shoulder_tip_to_armfold_line", bilateral=True)
def shoulder_to_armpit(ctx):
    """Shoulder to armpit level (armscye depth on the arm): vertical distance
    from the shoulder point down to the axilla level on the same side."""
    v, sides = ctx.bilateral(lambda s: ctx.p(f"shoulder_{s}")[2] - ctx.p(f"axilla_{s}")[2])
    return Taken(v, "shoulder point height minus axilla height",
                 ("shoulder_left", "axilla_left", "shoulder_right", "axilla_right"), sides)
