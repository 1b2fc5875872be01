"""Body-shape factors of Table 2 and the study's group criteria.

* BMI: from a weight the user gives, else from the scan's volume (sum of the
  areas of all loops of horizontal sections, times their spacing, times body
  density) and the stature.
* Neck slope: the angle (deg) of the line from front neck to back neck point
  above the horizontal, divided by the centre back length (cm, back neck to
  back waist along the mid-sagittal back surface).  Table 2 gives this
  "angle ... / center back length" with cut-offs 0.70 and 0.89; the division
  by the length in cm is our reading of it (it yields values of that size).
* Shoulder slope: the angle (deg) below the horizontal of the line from side
  neck to shoulder point, seen from the front; the mean of both sides.
* Upper-body slope: the angle (deg) from the vertical of the line from back
  waist to back protrusion point, seen from the side; the mean of both sides.
* Arm gap (ours, not the study's): the median gap between arm and torso below
  the armpit (:func:`landmarks.armscye.arm_gap`), the mean of the sides measured;
  groups "close" and "apart".
"""

from __future__ import annotations

import numpy as np

from surfacing import Plane, SectionParams, horizontal_sections

from .body import Body
from .params import ShapeParams
from .results import Landmark, ShapeFactors


def scan_volume_l(body: Body, p: ShapeParams) -> float:
    """Body volume (litres) from the areas of every loop of horizontal sections:
    above the crotch the body's own stack (each plane the middle of its slab),
    below it sections about ``p.volume_spacing_mm`` apart that end at the
    stack's lowest slab."""
    s = body.scan
    step = body.section_params.spacing_mm  # the stack's spacing
    upper = sum(lp.area for sec in body.stack for lp in sec.loops) * step
    z_join = float(body.heights[0]) - 0.5 * step if len(body.heights) else s.stature
    if z_join <= 0.0:
        return upper / 1e6
    n = max(1, int(np.ceil(z_join / p.volume_spacing_mm)))
    h = z_join / n
    sp = SectionParams(spacing_mm=h, min_loop_length_mm=p.volume_min_loop_mm,
                       min_loop_points=p.volume_min_loop_points)
    legs = horizontal_sections(s, 0.5 * h, z_join - 0.25 * h, sp)  # the quarter step keeps the top plane
    lower = sum(lp.area for sec in legs for lp in sec.loops) * h
    return (upper + lower) / 1e6


def centre_back_length(body: Body, back_neck: np.ndarray, back_waist: np.ndarray,
                       margin_mm: float, inset_mm: float) -> float | None:
    """Back neck to back waist along the mid-sagittal back surface (mm)."""
    zm = 0.5 * (back_neck[2] + back_waist[2])
    c = body.curve(Plane.vertical((0.0, 0.5 * (back_neck[1] + back_waist[1]) - inset_mm, zm), 0.0),
                   back_waist[2] - margin_mm, back_neck[2] + margin_mm)
    if c is None:
        return None
    cv = c.curve
    u1 = cv.closest_param(c.plane.to_local(back_neck[None])[0])
    u2 = cv.closest_param(c.plane.to_local(back_waist[None])[0])
    a, b = sorted((u1, u2))
    inner = cv.arc_length(a, b)
    mid_inner = cv(0.5 * (a + b))[0]  # local u is world y
    mid_outer = cv((0.5 * (a + b) + 0.5) % 1.0)[0]
    return inner if mid_inner >= mid_outer else cv.length - inner


def _group(v: float | None, lo: float, hi: float, names: tuple[str, str, str], lo_incl: bool) -> str | None:
    if v is None:
        return None
    if (v <= lo) if lo_incl else (v < lo):
        return names[0]
    if v >= hi:
        return names[2]
    return names[1]


def _pos(lm: dict[str, Landmark], k: str) -> np.ndarray | None:
    l = lm.get(k)
    return None if l is None or l.uncorrected is None else np.asarray(l.uncorrected)


def shape_factors(body: Body, lm: dict[str, Landmark], p: ShapeParams,
                  weight_kg: float | None = None, arm_gap_mm: float | None = None) -> ShapeFactors:
    """Compute the factors from uncorrected landmarks and classify them
    (``arm_gap_mm``: measured by the armscye step, None if it was not)."""
    h_m = body.scan.stature / 1000.0
    if weight_kg is not None:
        bmi, src = weight_kg / h_m**2, "weight given"
    else:
        vol = scan_volume_l(body, p)
        bmi, src = vol * p.density_kg_l / h_m**2, f"scan volume {vol:.1f} L x {p.density_kg_l} kg/L"
    fn, bn, bw = _pos(lm, "front_neck"), _pos(lm, "back_neck"), _pos(lm, "back_waist")
    neck = None
    if fn is not None and bn is not None and bw is not None:
        ang = np.degrees(np.arctan2(bn[2] - fn[2], bn[1] - fn[1]))
        cbl = centre_back_length(body, bn, bw, p.back_length_margin_mm, p.back_profile_inset_mm)
        if cbl:
            neck = float(ang / (cbl / 10.0))
    sl = []
    for side in ("left", "right"):
        sn, sh = _pos(lm, f"side_neck_{side}"), _pos(lm, f"shoulder_{side}")
        if sn is not None and sh is not None:
            sl.append(np.degrees(np.arctan2(sn[2] - sh[2], abs(sh[0] - sn[0]))))
    ub = []
    for side in ("left", "right"):
        bp = _pos(lm, f"back_protrusion_{side}")
        if bp is not None and bw is not None:
            ub.append(np.degrees(np.arctan2(bp[1] - bw[1], bp[2] - bw[2])))
    shoulder = float(np.mean(sl)) if sl else None
    upper = float(np.mean(ub)) if ub else None
    groups = {
        "bmi": _group(bmi, p.bmi_thin, p.bmi_obese, ("thin", "normal", "obese"), lo_incl=False),
        "neck": _group(neck, p.neck_slope_forward, p.neck_slope_backward, ("forward", "normal", "backward"), True),
        "shoulder": _group(shoulder, p.shoulder_raised_deg, p.shoulder_sloped_deg, ("raised", "normal", "sloped"), True),
        "upper_body": _group(upper, p.upper_body_forward_deg, p.upper_body_backward_deg,
                             ("forward", "normal", "backward"), True),
        "arms": None if arm_gap_mm is None else ("close" if arm_gap_mm <= p.arms_close_mm else "apart"),
    }
    return ShapeFactors(float(bmi), src, neck, shoulder, upper, groups, arm_gap_mm)
