"""A one-piece fitted sleeve drafted to the bodice block's own armholes: its
crown as long as the back and front armholes plus a stated crown ease, and
as tall as a stated fraction of its length, its notches where the bodice's
are, the wrist from the body plus ease, the length from shoulder to wrist.
Where the arm's lengths or the wrist are not measured (a hand held against
the body hides the wrist), they are estimated from stature and the upper arm
girth (:data:`ESTIMATED`, ratios in :class:`~.block.BlockOptions`), with a
warning.

Coordinates are millimetres, x across the sleeve (the back half at x < 0,
the front at x > 0), y up from the underarm (bicep) line; the crown's top at
y = crown height, the wrist below.  The width at the underarm line is found,
with the top's sideways place, so that the back and front crowns are each as
long as their armholes plus their share of the ease; narrower than the upper
arm plus ``bicep_ease_mm`` it is a warning (the armholes are too short for
the arm).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict
from typing import Any

import numpy as np

from .block import Block, BlockError, BlockOptions, grainline, label_lines, notches_at, required_values
from .bodice import REQUIRED as BODICE_REQUIRED
from .bodice import draft_block
from .geometry import P, Path, Segment, arc_length_to, reversed_segments, smooth_through
from .labels import placed_marks
from .part import Part

#: Measurements the sleeve needs: the upper arm's and the bodice's (for its armholes).
REQUIRED = tuple(dict.fromkeys(("upper_arm_girth",) + BODICE_REQUIRED))
#: The arm's measurements the sleeve uses when given, each estimated when not:
#: id -> (the measurement it is estimated from, the BlockOptions field of the ratio).
ESTIMATED = {"wrist_girth": ("upper_arm_girth", "wrist_upper_arm_ratio"),
             "shoulder_to_wrist": ("stature", "sleeve_length_fraction"),
             "shoulder_to_elbow": ("stature", "elbow_length_fraction")}
#: How the label names an estimated measurement.
SHORT = {"wrist_girth": "wrist", "shoulder_to_wrist": "length", "shoulder_to_elbow": "elbow"}
#: Iterations that find the crown height and the top's place.
CROWN_ITERATIONS = 40
#: Where the crown's middle point stands: fraction of the way from the
#: underarm to the top, across and up.
CROWN_MID = (0.4, 0.5)
#: Slope of the crown where it leaves the underarm point (rise per run; the
#: underarm seams are nearly vertical, so it leaves them nearly square).
CROWN_START_RISE = 0.35
#: The block's name on its labels.
TITLE = "one-piece fitted sleeve block"


def _crown(under: np.ndarray, top: np.ndarray, sign: float) -> list[Segment]:
    """One half of the crown, from the underarm point up to the top: leaving
    the underarm square to the underarm seam, level at the top."""
    mid = under + np.array(CROWN_MID) * (top - under)
    return smooth_through([under, mid, top], (sign, CROWN_START_RISE), (sign, 0.0))


def _halves(w: float, h: float, tx: float) -> tuple[list[Segment], list[Segment]]:
    """(back, front) crowns, each from its underarm point to the top (tx, h)."""
    top = P(tx, h)
    return _crown(P(-0.5 * w, 0.0), top, 1.0), _crown(P(0.5 * w, 0.0), top, -1.0)


def _length(segs: list[Segment]) -> float:
    return float(sum(s.length for s in segs))


def _arm(m: Mapping[str, float], o: BlockOptions) -> tuple[dict[str, float], dict[str, float]]:
    """(the arm's measurements the sleeve is drafted from, those of them estimated)."""
    est = {}
    for k, (base, ratio) in ESTIMATED.items():
        if k not in m:
            if base not in m:
                raise BlockError(f"the sleeve needs {k}, or {base} to estimate it from")
            est[k] = getattr(o, ratio) * m[base]
    return {**m, **est}, est


def draft_sleeve(values: Mapping[str, float | None], options: BlockOptions = BlockOptions(),
                 subject: str = "") -> Block:
    """Draft the sleeve to the armholes of the bodice drafted from the same
    measurements and options.

    Returns:
        The block of one piece, "sleeve"; ``checks`` holds the armhole and
        crown lengths (``armhole_back``, ``armhole_front``, ``crown_back``,
        ``crown_front``), ``crown_height``, ``bicep_width``, ``wrist_width``
        and ``underarm_seams`` (mm), and ``estimated``: the arm's
        measurements that were not given and were estimated (:data:`ESTIMATED`).

    Raises:
        BlockError: a required measurement is missing, or no crown fits the armholes.
    """
    m = required_values(values, REQUIRED, "the sleeve")
    m.update({k: float(values[k]) for k in (*ESTIMATED, "stature")
              if values.get(k) is not None and np.isfinite(values[k])})
    o = options
    a, est = _arm(m, o)
    bodice = draft_block(m, o, subject)
    back, front = bodice.part("back"), bodice.part("front")
    ah_b, ah_f = back.edges["armhole"].length, front.edges["armhole"].length
    target_b = ah_b + o.crown_ease_mm * ah_b / (ah_b + ah_f)
    target_f = ah_f + o.crown_ease_mm * ah_f / (ah_b + ah_f)
    # the crown as tall as a fraction of its length; its width at the underarm line follows from the armholes
    h, w, tx = o.crown_height_fraction * (target_b + target_f), 0.5 * (target_b + target_f), 0.0
    for _ in range(CROWN_ITERATIONS):
        cb, cf = _halves(w, h, tx)
        lb, lf = _length(cb), _length(cf)
        w -= (lb - target_b) + (lf - target_f)  # a wider sleeve has longer crowns on both sides
        tx += 0.5 * ((target_b - lb) - (target_f - lf))  # the top towards the front lengthens the back
    cb, cf = _halves(w, h, tx)
    if w <= 0 or abs(_length(cb) - target_b) > 0.05 or abs(_length(cf) - target_f) > 0.05:
        raise BlockError("no sleeve crown fits the armholes: lower crown_height_fraction")
    warn = [f"the sleeve's {', '.join(est)} not measured: estimated ("
            + ", ".join(f"{k} {v:.0f} mm" for k, v in est.items()) + "); check them on the body"] if est else []
    need = m["upper_arm_girth"] + o.bicep_ease_mm
    if w < need:
        warn.append(f"the sleeve is {w:.0f} mm wide at the underarm line, less than the upper arm girth plus "
                    f"ease ({need:.0f} mm): deepen the bodice's armholes (armhole_drop_mm) or lower "
                    "crown_height_fraction")
    length = a["shoulder_to_wrist"]
    ww = a["wrist_girth"] + o.wrist_ease_mm
    y_w = h - length
    wb, wf = P(-0.5 * ww, y_w), P(0.5 * ww, y_w)
    ub, uf = P(-0.5 * w, 0.0), P(0.5 * w, 0.0)
    # the wrist leaves the back underarm seam and reaches the front one at right angles
    down, up = (wb - ub) / np.hypot(*(wb - ub)), (uf - wf) / np.hypot(*(uf - wf))
    wrist = smooth_through([wb, wf], (-down[1], down[0]), (up[1], -up[0]))
    back_crown = reversed_segments(cb)
    # counter-clockwise: down the back underarm seam, along the wrist, up the front seam, over the crown
    edges = {
        "underarm_back": Path((Segment.line(ub, wb),)),
        "wrist": Path(tuple(wrist)),
        "underarm_front": Path((Segment.line(wf, uf),)),
        "crown_front": Path(tuple(cf)),
        "crown_back": Path(tuple(back_crown)),
    }
    outline = Path(tuple(s for k in ("underarm_back", "wrist", "underarm_front", "crown_front", "crown_back")
                         for s in edges[k].segments), closed=True)
    # notches where the bodice's are: their distance from the side seam along the armhole, eased
    nb = [arc_length_to(back.edges["armhole"], n.point) for n in back.notches if n.name.startswith("armhole")]
    nf = [arc_length_to(front.edges["armhole"], n.point) for n in front.notches if n.name.startswith("armhole")]
    ease_b, ease_f = target_b / ah_b, target_f / ah_f
    notches = notches_at(edges["crown_front"], [d * ease_f for d in nf], 1.0, o.notch_depth_mm, "armhole_front")
    crown_back_len = edges["crown_back"].length
    notches += notches_at(edges["crown_back"], [crown_back_len - d * ease_b for d in nb], 1.0, o.notch_depth_mm,
                          "armhole_back")
    notches += notches_at(edges["crown_back"], [0.0], 1.0, o.notch_depth_mm, "shoulder")
    elbow_y = h - a["shoulder_to_elbow"]
    elbow_t = (elbow_y - 0.0) / (y_w - 0.0)
    notches += notches_at(edges["underarm_back"], [elbow_t * edges["underarm_back"].length], 1.0, o.notch_depth_mm,
                          "elbow")
    part = Part(name="sleeve", outline=outline, edges=edges,
                points={"top": P(tx, h), "underarm_back": ub, "underarm_front": uf, "wrist_back": wb,
                        "wrist_front": wf, "elbow_centre": P(tx, elbow_y)},
                notches=tuple(notches), grainline=grainline(tx, y_w, h),
                label=label_lines("sleeve", subject, 2, False, TITLE)
                + (("Estimated: " + ", ".join(SHORT[k] for k in est),) if est else ()), label_anchor=P(-0.25 * w, -0.25 * length),
                quantity=2, measurements=tuple(m), options=asdict(o))
    if not part.is_valid():
        raise BlockError("the sleeve outline intersects itself: check the arm measurements")
    part, w_marks = placed_marks(part)
    warn += w_marks
    checks: dict[str, Any] = {
        "armhole_back": ah_b, "armhole_front": ah_f, "crown_back": edges["crown_back"].length,
        "crown_front": edges["crown_front"].length, "crown_ease": edges["crown_back"].length
        + edges["crown_front"].length - ah_b - ah_f, "crown_height": h, "bicep_width": w, "bicep_needed": need, "wrist_width": ww,
        "underarm_seams": [edges["underarm_back"].length, edges["underarm_front"].length],
        "estimated": est,
    }
    return Block((part,), m, o, subject, tuple(warn), checks)
