"""What every block shares: its options, the drafted result, the error, and
the small drafting steps (suppression shares, notches, trued darts, grainline,
label) the pieces are built with."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from surfacing import stamp_time
from surfacing.errors import ScanblockError

from .geometry import P, Path, point_along, unit
from .part import Dart, Notch, Part

#: Iterations of a trued dart's width (its intake or angle then within 1e-6 of the target).
DART_TRUING_ITERATIONS = 6
#: Grainline from this far above its lower reference line (the waist, the hem)
#: to this far below its upper one (the armhole, the waist).
GRAIN_ENDS_MM = (40.0, 30.0)


class BlockError(ScanblockError, ValueError):
    """The measurements cannot make a block (missing or contradictory)."""


@dataclass(frozen=True)
class BlockOptions:
    """Ease and dart options of the block, lengths in mm.

    Attributes:
        bust_ease_mm: added to the bust girth at the bust line.
        waist_ease_mm: added to the waist girth.
        neck_ease_mm: added to half the neck width.
        armhole_drop_mm: least depth of the scye line below the axilla level.
        armhole_ease_mm: the back and front armholes together are at least
            the body's armscye girth plus this (the scye line goes lower
            until they are; :func:`~patterns.bodice.armhole_options`).
        across_back_ease_mm: added to half the across back.
        across_chest_ease_mm: added to half the across chest.
        back_shoulder_dart_mm: back shoulder dart intake.
        back_waist_dart_height: back waist dart apex height, fraction of the
            scye line's height.
        bust_dart_fraction: bust dart angle, fraction of ``bust_dart_angle``.
        bust_dart_apex_offset_mm: bust dart end short of the bust point.
        bust_dart_below_armhole_mm: least depth of the bust dart's centre
            below the armhole.
        front_waist_dart_apex_offset_mm: front waist dart end below the bust point.
        max_centre_back_shaping_mm: most waist suppression at the centre back.
        shoulder_dart_min_fraction: least distance of the back shoulder
            dart's centre from the side neck point, fraction of the shoulder.
        shoulder_dart_max_fraction: most such distance.
        min_dart_length_mm: least back shoulder dart length.
        min_back_neck_rise_mm: least rise of the back side neck point over
            the nape.
        min_front_neck_depth_mm: least rise of the front side neck point
            over the centre front neck.
        notch_depth_mm: balance notch depth.
        double_notch_mm: spacing of the back armhole's double notch.
        hip_ease_mm: added to the hip girth (skirt and torso blocks).
        skirt_length_mm: waist to hem of the skirt block.
        skirt_back_dart_fraction: back skirt dart length, fraction of
            ``waist_to_hip``.
        skirt_front_dart_fraction: front skirt dart length, fraction of
            ``waist_to_hip``.
        crown_ease_mm: the sleeve crown's length beyond the armholes' (eased in).
        bicep_ease_mm: the least ease of the sleeve at the underarm line
            over the upper arm girth (less is a warning).
        crown_height_fraction: the sleeve crown's height, fraction of its length.
        wrist_ease_mm: added to the wrist girth at the sleeve's wrist.
        sleeve_length_fraction, elbow_length_fraction: where the arm's
            lengths are not measured (a hand held against the body hides the
            wrist), the sleeve's shoulder-to-wrist and shoulder-to-elbow
            lengths as fractions of stature, with a warning.
        wrist_upper_arm_ratio: where the wrist girth is not measured, it is
            this fraction of the upper arm girth, with a warning.
    """

    bust_ease_mm: float = 60.0
    waist_ease_mm: float = 30.0
    neck_ease_mm: float = 3.0
    armhole_drop_mm: float = 15.0
    armhole_ease_mm: float = 40.0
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
    hip_ease_mm: float = 40.0
    skirt_length_mm: float = 600.0
    skirt_back_dart_fraction: float = 0.7
    skirt_front_dart_fraction: float = 0.45
    crown_ease_mm: float = 25.0
    bicep_ease_mm: float = 40.0
    crown_height_fraction: float = 0.3
    wrist_ease_mm: float = 60.0
    sleeve_length_fraction: float = 0.327
    elbow_length_fraction: float = 0.183
    wrist_upper_arm_ratio: float = 0.541

    def __post_init__(self) -> None:
        for k, v in asdict(self).items():
            if not np.isfinite(v) or v < 0:
                raise BlockError(f"block option {k} must be a non-negative number, got {v}")
        if not 0.2 <= self.back_waist_dart_height <= 0.95:
            raise BlockError("block option back_waist_dart_height must be between 0.2 and 0.95")
        if self.bust_dart_fraction > 1.0:
            raise BlockError("block option bust_dart_fraction must be at most 1")
        if not 0.05 <= self.crown_height_fraction <= 0.45:
            raise BlockError("block option crown_height_fraction must be between 0.05 and 0.45")
        for k in ("skirt_back_dart_fraction", "skirt_front_dart_fraction"):
            if not 0.1 <= getattr(self, k) <= 0.95:
                raise BlockError(f"block option {k} must be between 0.1 and 0.95")
        for k, lo, hi in (("sleeve_length_fraction", 0.2, 0.45), ("elbow_length_fraction", 0.1, 0.3),
                          ("wrist_upper_arm_ratio", 0.3, 0.9)):
            if not lo <= getattr(self, k) <= hi:
                raise BlockError(f"block option {k} must be between {lo} and {hi}")
        if self.elbow_length_fraction >= self.sleeve_length_fraction:
            raise BlockError("block options: elbow_length_fraction < sleeve_length_fraction")
        if not self.shoulder_dart_min_fraction <= self.shoulder_dart_max_fraction <= 1.0:
            raise BlockError("block options: shoulder_dart_min_fraction <= shoulder_dart_max_fraction <= 1")


@dataclass(frozen=True)
class Block:
    """The drafted block: its pieces and what they were drafted from.

    Attributes:
        parts: the pieces, back then front.
        measurements: ``{id: value}`` of :data:`REQUIRED` used.
        options: the ease and dart options used.
        subject: written on the piece labels.
        warnings: remarks on the draft (e.g. no waist suppression).
        checks: the construction's balance figures (mm, degrees):
            ``bust_line_girth``, ``back`` and ``front`` (per piece: side seam
            length, dart intake, waist suppression shares), ``half_bust_back``,
            ``half_bust_front``.
    """

    parts: tuple[Part, ...]
    measurements: dict[str, float]
    options: BlockOptions
    subject: str = ""
    warnings: tuple[str, ...] = ()
    checks: dict[str, Any] = field(default_factory=dict)

    def part(self, name: str) -> Part:
        """The piece named ``name``.

        Raises:
            KeyError: the block has no piece of that name.
        """
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(f"the block has no part {name!r}; its parts are " + ", ".join(p.name for p in self.parts))


#: Measurements a block uses when they are given (the armscye girth sets the
#: armholes' least length, :func:`~patterns.bodice.armhole_options`).
OPTIONAL = ("armscye_girth",)


def required_values(values: Mapping[str, float | None], required: Sequence[str], block: str) -> dict[str, float]:
    """The ``required`` measurements of ``values`` as floats, and those of
    :data:`OPTIONAL` that are given (the block records them all, so that it
    can be drafted again from its own ``measurements``).

    Raises:
        BlockError: naming every one that is missing or not finite (``block``: "the skirt", ...).
    """
    missing = [k for k in required if values.get(k) is None or not np.isfinite(values[k])]
    if missing:
        raise BlockError(f"{block} needs measurements that are missing: " + ", ".join(missing))
    out = {k: float(values[k]) for k in required}
    out.update({k: float(values[k]) for k in OPTIONAL
                if k not in out and values.get(k) is not None and np.isfinite(values[k])})
    return out


def shares(weights: list[float], total: float, default: tuple[float, ...]) -> list[float]:
    """``total`` split in proportion to the positive ``weights`` (``default`` when none is)."""
    w = [max(x, 0.0) for x in weights]
    if sum(w) <= 1e-9:
        w = list(default)
    s = sum(w)
    return [total * x / s for x in w]


def notches_at(edge: Path, distances: list[float], inward_sign: float, depth: float, name: str) -> list[Notch]:
    """Notches at arc lengths along an edge, cut towards its left (``inward_sign`` 1) or right (-1)."""
    out = []
    for i, d in enumerate(distances):
        p, t = point_along(edge, d)
        inward = unit((-t[1] * inward_sign, t[0] * inward_sign))
        out.append(Notch(f"{name}_{i + 1}" if len(distances) > 1 else name, p, inward, depth))
    return out


def trued_dart(name: str, centre: np.ndarray, along: np.ndarray, apex: np.ndarray, keep: str,
                target: float) -> Dart:
    """A dart whose legs leave a straight seam (unit direction ``along``)
    either side of ``centre``, trued (:meth:`Dart.trued`), its width at the
    seam chosen so that after truing its ``keep`` ("intake" or "angle_deg")
    is ``target``."""
    w = 0.0
    d = Dart(name, centre, centre, apex)
    for _ in range(DART_TRUING_ITERATIONS):
        w = target if w == 0.0 else w * target / max(getattr(d, keep), 1e-9)
        d = Dart(name, centre - 0.5 * w * along, centre + 0.5 * w * along, apex).trued()
    return d


def grainline(x: float, low_y: float, high_y: float) -> tuple[np.ndarray, np.ndarray]:
    """A grainline parallel to the centre line at ``x``, from
    :data:`GRAIN_ENDS_MM` above ``low_y`` to below ``high_y``."""
    return P(x, low_y + GRAIN_ENDS_MM[0]), P(x, high_y - GRAIN_ENDS_MM[1])


def label_lines(piece: str, subject: str, qty: int, fold: bool, title: str) -> tuple[str, ...]:
    """The label's lines: piece, subject, quantity, date, the block's title."""
    return (f"Piece: {piece}", f"Subject: {subject or '-'}",
            f"Quantity: {qty}" + (" on fold" if fold else ""), f"Date: {stamp_time().date().isoformat()}",
            f"scanblock {title}")
