"""A close-fitting women's bodice block, back and front, drafted from a scan.

The construction follows the order of Winifred Aldrich's close-fitting bodice
block (*Metric Pattern Cutting for Women's Wear*): centre back and nape, back
neck, shoulder with a back shoulder dart, scye depth, across back, side seam
at the bust line; centre front, front neck, shoulder, across chest, bust
point and bust dart, waist darts.  Where the textbook uses proportions of the
bust girth, this block takes the scan's own values:

* the back/front split of the bust line is the scan's back and front bust
  arcs (``bust_back``, ``bust_front``), scaled to bust girth + ease;
* the back shoulder dart points at the scapular point
  (``scapular_from_centre_back``, ``scapular_below_side_neck``);
* the bust dart points at the bust point (``bust_span``, ``side_neck_to_bust``)
  and ends ``bust_dart_apex_offset_mm`` short of it; its angle is a fraction of
  the front's bend over the bust (``bust_dart_angle``);
* the waist suppression (bust-line width minus waist width) is shared between
  the centre back seam, the waist darts and the side seams in proportion to the
  scan's bust-to-waist difference in the sector beside each of them
  (``bust_waist_difference_*``): a seam or dart takes the difference of the
  body sectors on either side of it (half of each; the centre front is on the
  fold, so the front dart takes all of its sector).

Coordinates are millimetres, x from the centre line towards the side, y up from
the waist line; each piece is drafted in its own frame.
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import asdict, dataclass, field

import numpy as np

from surfacing.errors import ScanblockError

from .geometry import P, Path, Segment, point_along, smooth_through, unit
from .part import Dart, Notch, Part

#: Measurements the block needs (IDs of :data:`landmarks.CATALOGUE`).
REQUIRED = (
    "bust_girth", "waist_girth", "bust_front", "bust_back", "waist_back", "back_waist_length",
    "front_waist_length", "side_neck_to_waist_back", "side_neck_to_waist_front", "side_neck_to_bust",
    "bust_span", "shoulder_length", "shoulder_slope", "across_back", "across_chest", "armscye_depth",
    "neck_width", "scapular_from_centre_back", "scapular_below_side_neck", "bust_dart_angle",
    "bust_waist_difference_back_centre", "bust_waist_difference_back_side",
    "bust_waist_difference_front_side", "bust_waist_difference_front_centre",
)


#: Waist suppression shares (back: centre back, dart, side; front: side, dart)
#: used when the scan's bust-to-waist differences are all zero or negative.
DEFAULT_BACK_SHARES = (0.2, 0.5, 0.3)
DEFAULT_FRONT_SHARES = (0.35, 0.65)
#: Checks that the measurements make a block: the scye line at least this far
#: above the waist, the front armhole at least this deep, the bust point at
#: least this far inside the front's width beyond the dart's end.
MIN_SCYE_HEIGHT_MM = 50.0
MIN_ARMHOLE_DEPTH_MM = 20.0
BUST_POINT_MARGIN_MM = 10.0
#: Grainline from this far above the waist to this far below the armhole, at
#: this fraction of the bust-line width (back) / of the bust point's x (front);
#: label anchor as fractions of (width, scye height).
GRAIN_ENDS_MM = (40.0, 30.0)
GRAIN_AT = {"back": 0.35, "front": 0.5}
LABEL_AT = {"back": (0.4, 0.55), "front": (0.5, 0.5)}


class BlockError(ScanblockError, ValueError):
    """The measurements cannot make a block (missing or contradictory)."""


@dataclass(frozen=True)
class BlockOptions:
    """Ease and dart options of the block.

    Attributes:
        bust_ease_mm: added to the bust girth (whole body) at the bust line.
        waist_ease_mm: added to the waist girth (whole body).
        neck_ease_mm: added to half the neck width at the side neck point.
        armhole_drop_mm: the scye line lies this far below the axilla level.
        across_back_ease_mm, across_chest_ease_mm: added to half the across
            back / across chest.
        back_shoulder_dart_mm: intake of the back shoulder dart.
        back_waist_dart_height: back waist dart apex height as a fraction of
            the scye depth above the waist.
        bust_dart_fraction: the bust dart angle as a fraction of the front's
            bend over the bust (``bust_dart_angle``); the rest is left to ease.
        bust_dart_apex_offset_mm: darts end this far short of the bust point.
        bust_dart_below_armhole_mm: the side bust dart's centre lies at least
            this far below the armhole.
        front_waist_dart_apex_offset_mm: the front waist dart ends this far
            below the bust point.
        max_centre_back_shaping_mm: the centre back seam takes at most this.
        shoulder_dart_min_fraction, shoulder_dart_max_fraction: the back
            shoulder dart's centre stays within this part of the shoulder line
            (from the side neck point) however far the scapular point lies.
        min_dart_length_mm: the back shoulder dart is at least this long.
        min_back_neck_rise_mm: the back side neck point lies at least this far
            above the nape.
        min_front_neck_depth_mm: the front side neck point lies at least this
            far above the centre front neck point.
        notch_depth_mm: depth of balance notches.
        double_notch_mm: spacing of the back armhole's double notch.
    """

    bust_ease_mm: float = 60.0
    waist_ease_mm: float = 30.0
    neck_ease_mm: float = 3.0
    armhole_drop_mm: float = 15.0
    across_back_ease_mm: float = 5.0
    across_chest_ease_mm: float = 3.0
    back_shoulder_dart_mm: float = 15.0
    back_waist_dart_height: float = 0.75
    bust_dart_fraction: float = 0.4
    bust_dart_apex_offset_mm: float = 20.0
    bust_dart_below_armhole_mm: float = 50.0
    front_waist_dart_apex_offset_mm: float = 15.0
    max_centre_back_shaping_mm: float = 20.0
    shoulder_dart_min_fraction: float = 0.3
    shoulder_dart_max_fraction: float = 0.7
    min_dart_length_mm: float = 40.0
    min_back_neck_rise_mm: float = 10.0
    min_front_neck_depth_mm: float = 20.0
    notch_depth_mm: float = 6.0
    double_notch_mm: float = 8.0

    def __post_init__(self) -> None:
        for k, v in asdict(self).items():
            if not np.isfinite(v) or v < 0:
                raise BlockError(f"block option {k} must be a non-negative number, got {v}")
        if not 0.2 <= self.back_waist_dart_height <= 0.95:
            raise BlockError("block option back_waist_dart_height must be between 0.2 and 0.95")
        if self.bust_dart_fraction > 1.0:
            raise BlockError("block option bust_dart_fraction must be at most 1")
        if not self.shoulder_dart_min_fraction <= self.shoulder_dart_max_fraction <= 1.0:
            raise BlockError("block options: shoulder_dart_min_fraction <= shoulder_dart_max_fraction <= 1")


@dataclass(frozen=True)
class Block:
    """The drafted block: its pieces and what they were drafted from."""

    parts: tuple[Part, ...]
    measurements: dict
    options: BlockOptions
    subject: str = ""
    warnings: tuple[str, ...] = ()
    checks: dict = field(default_factory=dict)

    def part(self, name: str) -> Part:
        return next(p for p in self.parts if p.name == name)


def _shares(weights: list[float], total: float, default: list[float]) -> list[float]:
    w = [max(x, 0.0) for x in weights]
    if sum(w) <= 1e-9:
        w = list(default)
    s = sum(w)
    return [total * x / s for x in w]


def _notches_at(edge: Path, distances: list[float], inward_sign: float, depth: float, name: str) -> list[Notch]:
    out = []
    for i, d in enumerate(distances):
        p, t = point_along(edge, d)
        inward = unit((-t[1] * inward_sign, t[0] * inward_sign))
        out.append(Notch(f"{name}_{i + 1}" if len(distances) > 1 else name, p, inward, depth))
    return out


def _grainline(x: float, armhole_y: float) -> tuple[np.ndarray, np.ndarray]:
    """A grainline parallel to the centre line at ``x``."""
    return P(x, GRAIN_ENDS_MM[0]), P(x, armhole_y - GRAIN_ENDS_MM[1])


def _label(piece: str, subject: str, qty: int, fold: bool) -> tuple[str, ...]:
    return (f"Piece: {piece}", f"Subject: {subject or '-'}",
            f"Quantity: {qty}" + (" on fold" if fold else ""), f"Date: {_dt.date.today().isoformat()}",
            "scanblock close-fitting bodice block")


def _shoulder_directions(m: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(along the shoulder line from the side neck point, its normal down
    towards the centre, its normal up and out) for the measured shoulder slope."""
    th = np.radians(m["shoulder_slope"])
    return P(np.cos(th), -np.sin(th)), P(-np.sin(th), -np.cos(th)), P(np.sin(th), np.cos(th))


def _side_neck(m: dict, o: BlockOptions, length_id: str, min_y: float) -> np.ndarray:
    """The side neck point: half the neck width plus ease out, the side-neck-to-
    waist length up (at least ``min_y``)."""
    return P(0.5 * m["neck_width"] + o.neck_ease_mm, max(m[length_id], min_y))


def draft_back(m: dict, o: BlockOptions, wb: float, subject: str) -> tuple[Part, dict]:
    sdir, down_in, up_out = _shoulder_directions(m)
    nape = P(0.0, m["back_waist_length"])
    sn = _side_neck(m, o, "side_neck_to_waist_back", nape[1] + o.min_back_neck_rise_mm)
    total_sh = m["shoulder_length"] + o.back_shoulder_dart_mm
    sh = sn + total_sh * sdir
    y_s = nape[1] - m["armscye_depth"] - o.armhole_drop_mm
    if y_s < MIN_SCYE_HEIGHT_MM:
        raise BlockError("the scye line falls below the waist: check armscye_depth and back_waist_length")
    top = P(wb, y_s)
    ab = P(0.5 * m["across_back"] + o.across_back_ease_mm, 0.5 * (sh[1] + y_s))
    # shoulder dart: centred where the shoulder line passes over the scapular point
    scx = m["scapular_from_centre_back"]
    t_c = float(np.clip((scx - sn[0]) / max(sdir[0], 1e-6), o.shoulder_dart_min_fraction * total_sh,
                        o.shoulder_dart_max_fraction * total_sh))
    c = sn + t_c * sdir
    legs = (c - 0.5 * o.back_shoulder_dart_mm * sdir, c + 0.5 * o.back_shoulder_dart_mm * sdir)
    apex = P(scx, sn[1] - m["scapular_below_side_neck"])
    if apex[1] > c[1] - o.min_dart_length_mm:
        apex = P(apex[0], c[1] - o.min_dart_length_mm)
    # waist suppression
    target = 0.5 * m["waist_back"] + 0.25 * o.waist_ease_mm
    supp = wb - target
    c1, c2 = m["bust_waist_difference_back_centre"], m["bust_waist_difference_back_side"]
    cb, dart, side = _shares([0.5 * c1, 0.5 * c1 + 0.5 * c2, 0.5 * c2], max(supp, 0.0), DEFAULT_BACK_SHARES)
    if cb > o.max_centre_back_shaping_mm:
        dart, cb = dart + cb - o.max_centre_back_shaping_mm, o.max_centre_back_shaping_mm
    w_side = P(wb - side, 0.0)
    wd = (P(scx - 0.5 * dart, 0.0), P(scx + 0.5 * dart, 0.0))
    wd_apex = P(scx, o.back_waist_dart_height * y_s)
    edges = {
        "waist": Path((Segment.line((cb, 0.0), w_side),)),
        "side_seam": Path((Segment.line(w_side, top),)),
        "armhole": Path(tuple(smooth_through([top, ab, sh], _inward_normal(w_side, top), up_out))),
        "shoulder": Path((Segment.line(sh, sn),)),
        "neckline": Path(tuple(smooth_through([sn, nape], down_in, (-1.0, 0.0)))),
        "centre_back": Path((Segment.line(nape, (0.0, y_s)), Segment.line((0.0, y_s), (cb, 0.0)))),
    }
    outline = Path(tuple(s for k in ("waist", "side_seam", "armhole", "shoulder", "neckline", "centre_back")
                         for s in edges[k].segments), closed=True)
    side_len = edges["side_seam"].length
    at = _dist_to(edges["armhole"], ab)
    notches = (_notches_at(edges["armhole"], [at, at + o.double_notch_mm], 1.0, o.notch_depth_mm, "armhole_back")
               + _notches_at(edges["side_seam"], [0.5 * side_len], 1.0, o.notch_depth_mm, "side"))
    pts = {"nape": nape, "side_neck": sn, "shoulder": sh, "across_back": ab, "side_top": top, "waist_side": w_side,
           "centre_back_waist": P(cb, 0.0), "scye_centre_back": P(0.0, y_s), "scapular_dart_apex": apex,
           "waist_dart_apex": wd_apex}
    part = Part("back", outline, edges, pts,
                (Dart("shoulder_dart", legs[0], legs[1], apex), Dart("waist_dart", wd[0], wd[1], wd_apex)),
                tuple(notches), _grainline(GRAIN_AT["back"] * wb, y_s), _label("back", subject, 2, False),
                P(LABEL_AT["back"][0] * wb, LABEL_AT["back"][1] * y_s), 2, False,
                ("back_waist_length", "side_neck_to_waist_back", "neck_width", "shoulder_length", "shoulder_slope",
                 "armscye_depth", "across_back", "bust_back", "bust_front", "bust_girth", "waist_back",
                 "scapular_from_centre_back", "scapular_below_side_neck", "bust_waist_difference_back_centre",
                 "bust_waist_difference_back_side"), asdict(o))
    return part, {"side_length": side_len, "shoulder_total": total_sh, "y_scye": y_s,
                  "suppression": {"centre_back": cb, "waist_dart": dart, "side": side}}


def _inward_normal(a, b) -> np.ndarray:
    """Unit normal of the seam a -> b turned towards the centre line (for a
    side seam running up at +x): the armhole leaves the seam square to it, so
    front and back armholes join without a kink."""
    u = unit(np.asarray(b) - np.asarray(a))
    return P(-u[1], u[0])


def _dist_to(path: Path, q) -> float:
    """Arc length along a path to its point nearest ``q``."""
    pts = path.polyline(0.25)
    k = int(np.argmin(np.linalg.norm(pts - np.asarray(q), axis=1)))
    return float(np.sum(np.linalg.norm(np.diff(pts[: k + 1], axis=0), axis=1)))


def draft_front(m: dict, o: BlockOptions, wf: float, back_side_len: float, subject: str) -> tuple[Part, dict]:
    sdir, down_in, up_out = _shoulder_directions(m)
    fn = P(0.0, m["front_waist_length"])
    sn = _side_neck(m, o, "side_neck_to_waist_front", fn[1] + o.min_front_neck_depth_mm)
    sh = sn + m["shoulder_length"] * sdir
    bx = 0.5 * m["bust_span"]
    reach = m["side_neck_to_bust"]
    if reach <= abs(bx - sn[0]):
        raise BlockError("side_neck_to_bust is shorter than the horizontal distance to the bust point")
    bp = P(bx, sn[1] - np.sqrt(reach ** 2 - (bx - sn[0]) ** 2))
    if not 0.0 < bx < wf - o.bust_dart_apex_offset_mm - BUST_POINT_MARGIN_MM:
        raise BlockError("the bust point does not lie inside the front bust width")
    # waist suppression
    target = 0.5 * (m["waist_girth"] - m["waist_back"]) + 0.25 * o.waist_ease_mm
    supp = wf - target
    c3, c4 = m["bust_waist_difference_front_side"], m["bust_waist_difference_front_centre"]
    side, dart = _shares([0.5 * c3, 0.5 * c3 + c4], max(supp, 0.0), DEFAULT_FRONT_SHARES)
    w_side = P(wf - side, 0.0)
    wd = (P(bx - 0.5 * dart, 0.0), P(bx + 0.5 * dart, 0.0))
    wd_apex = P(bx, bp[1] - o.front_waist_dart_apex_offset_mm)
    # side bust dart, centred on the side seam line below the armhole, aimed at the bust point
    alpha = np.radians(o.bust_dart_fraction * m["bust_dart_angle"])
    r = wf - bx
    intake = 2.0 * r * np.tan(0.5 * alpha)
    y_hi_limit = back_side_len - o.bust_dart_below_armhole_mm  # above this the side seam has no room
    y_c = min(bp[1], y_hi_limit - 0.5 * intake)
    lower = P(wf, y_c - 0.5 * intake)
    lower_len = float(np.hypot(*(lower - w_side)))
    upper = P(lower[0], lower[1] + intake)
    top = P(upper[0], upper[1] + (back_side_len - lower_len))
    dart_mid = 0.5 * (lower + upper)
    apex = bp + o.bust_dart_apex_offset_mm * unit(dart_mid - bp)
    ac = P(0.5 * m["across_chest"] + o.across_chest_ease_mm, 0.5 * (sh[1] + top[1]))
    if top[1] >= sh[1] - MIN_ARMHOLE_DEPTH_MM:
        raise BlockError("the front armhole is too shallow: check the bust dart and armscye_depth")
    edges = {
        "waist": Path((Segment.line((0.0, 0.0), w_side),)),
        "side_seam": Path((Segment.line(w_side, lower), Segment.line(lower, upper), Segment.line(upper, top))),
        "armhole": Path(tuple(smooth_through([top, ac, sh], _inward_normal(upper, top), up_out))),
        "shoulder": Path((Segment.line(sh, sn),)),
        "neckline": Path(tuple(smooth_through([sn, fn], down_in, (-1.0, 0.0)))),
        "centre_front": Path((Segment.line(fn, (0.0, 0.0)),)),
    }
    outline = Path(tuple(s for k in ("waist", "side_seam", "armhole", "shoulder", "neckline", "centre_front")
                         for s in edges[k].segments), closed=True)
    notches = (_notches_at(edges["armhole"], [_dist_to(edges["armhole"], ac)], 1.0, o.notch_depth_mm, "armhole_front")
               + _notches_at(edges["side_seam"], [0.5 * back_side_len if 0.5 * back_side_len <= lower_len
                                                  else 0.5 * back_side_len + intake], 1.0, o.notch_depth_mm, "side"))
    pts = {"centre_front_neck": fn, "side_neck": sn, "shoulder": sh, "bust_point": bp, "across_chest": ac,
           "side_top": top, "waist_side": w_side, "bust_dart_apex": apex, "waist_dart_apex": wd_apex}
    part = Part("front", outline, edges, pts,
                (Dart("bust_dart", lower, upper, apex), Dart("waist_dart", wd[0], wd[1], wd_apex)),
                tuple(notches), _grainline(GRAIN_AT["front"] * bx, top[1]), _label("front", subject, 1, True),
                P(LABEL_AT["front"][0] * wf, LABEL_AT["front"][1] * top[1]), 1, True,
                ("front_waist_length", "side_neck_to_waist_front", "side_neck_to_bust", "bust_span", "neck_width",
                 "shoulder_length", "shoulder_slope", "across_chest", "bust_front", "bust_back", "bust_girth",
                 "waist_girth", "waist_back", "bust_dart_angle", "bust_waist_difference_front_side",
                 "bust_waist_difference_front_centre"), asdict(o))
    return part, {"side_length_with_dart": edges["side_seam"].length, "bust_dart_intake": intake,
                  "bust_dart_angle_deg": float(np.degrees(alpha)), "suppression": {"waist_dart": dart, "side": side}}


def draft_block(values: dict, options: BlockOptions = BlockOptions(), subject: str = "") -> Block:
    """Draft the back and front of the block.

    Args:
        values: ``{measurement_id: value}`` (mm; degrees for angles), at least :data:`REQUIRED`.
        options: ease and dart options.
        subject: written on the piece labels.

    Returns:
        The block; ``checks`` holds the construction's balance figures.

    Raises:
        BlockError: a required measurement is missing or the values contradict each other.
    """
    missing = [k for k in REQUIRED if values.get(k) is None or not np.isfinite(values[k])]
    if missing:
        raise BlockError("the block needs measurements that are missing: " + ", ".join(missing))
    m = {k: float(values[k]) for k in REQUIRED}
    half = 0.5 * (m["bust_girth"] + options.bust_ease_mm)
    wb = half * m["bust_back"] / (m["bust_back"] + m["bust_front"])
    wf = half - wb
    back, bc = draft_back(m, options, wb, subject)
    front, fc = draft_front(m, options, wf, bc["side_length"], subject)
    warn = []
    for name, part in (("back", back), ("front", front)):
        if not part.is_valid():
            raise BlockError(f"the {name} outline intersects itself: check the measurements")
    if m["bust_girth"] + options.bust_ease_mm < m["waist_girth"] + options.waist_ease_mm:
        warn.append("the waist is wider than the bust line: no waist suppression")
    checks = {"bust_line_girth": 2.0 * (wb + wf), "back": bc, "front": fc,
              "half_bust_back": wb, "half_bust_front": wf}
    return Block((back, front), m, options, subject, tuple(warn), checks)
