"""A block as a Valentina pattern (``.val``, format 0.8.0, which Valentina 0.7
reads) or a Seamly2D pattern (``.sm2d``, format 0.6.0, the last format the
two programs share: Seamly2D and Valentina both read it) whose points are
formulas of the measurement names of the measurement file beside it (``.vit``
or ``.smis``), so that a measurement changed in the pattern CAD moves them.

The formulas are first order: each point is its drafted place plus, for
each measurement, its rate of change with that measurement (central
differences of the draft) times the measurement's change.  At the drafted
measurements the pattern is the block exactly; for changes of a few
centimetres the error is what the tests measure (docs/patterns.md).
Measurements without a Valentina name are custom ones (``@id``) in the
``.vit`` (:func:`~patterns.measurement_files.to_valentina` with ``custom``).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping

import numpy as np

from .block import Block, BlockOptions

#: Pattern file kind -> the format version written.
PATTERN_FORMATS = {"val": "0.8.0", "sm2d": "0.6.0"}
#: Offset of the formulas' origin below and left of the piece's, so every
#: length Valentina draws is positive (mm).
ORIGIN_OFFSET_MM = 3000.0
#: Step of the central differences (mm, degrees for angles).
DIFFERENCE_STEP = 1.0
#: Rates smaller than this are left out of a formula.
MIN_RATE = 1e-6


def _control_points(block: Block) -> dict[str, np.ndarray]:
    """{piece: (n, 2) float} of every segment's control points, in outline order."""
    return {p.name: np.array([c for s in p.outline.segments for c in s.ctrl]) for p in block.parts}


def rates(draft: Callable[..., Block], values: Mapping[str, float], ids: list[str],
          options: BlockOptions) -> tuple[Block, dict[str, dict[str, np.ndarray]]]:
    """The block and, per piece and measurement, the rate of change of its
    control points: ``{piece: {id: (n, 2) float}}`` (mm per mm)."""
    base = draft(values, options, "")
    pts = _control_points(base)
    out: dict[str, dict[str, np.ndarray]] = {k: {} for k in pts}
    for mid in ids:
        hi = _control_points(draft({**values, mid: values[mid] + DIFFERENCE_STEP}, options, ""))
        lo = _control_points(draft({**values, mid: values[mid] - DIFFERENCE_STEP}, options, ""))
        for k in pts:
            if hi[k].shape != pts[k].shape or lo[k].shape != pts[k].shape:
                raise ValueError(f"the {k} piece changes its construction with {mid}: no formula can follow it")
            out[k][mid] = (hi[k] - lo[k]) / (2 * DIFFERENCE_STEP)
    return base, out


def _formula(v0: float, rate: dict[str, float], values: Mapping[str, float], names: Mapping[str, str]) -> str:
    terms = [f"{v0 + ORIGIN_OFFSET_MM:.4f}"]
    for mid, a in rate.items():
        if abs(a) >= MIN_RATE:
            terms.append(f"{a:+.6f}*({names[mid]}-{values[mid]:.4f})")
    return "".join(terms)


def to_valentina_pattern(block: Block, draft: Callable[..., Block], values: Mapping[str, float],
                         names: Mapping[str, str], vit_file: str, options: BlockOptions = BlockOptions(),
                         kind: str = "val") -> str:
    """The block as a Valentina (``kind`` "val") or Seamly2D ("sm2d") pattern (XML text).

    Args:
        block: the drafted block (its pieces become the pattern's details).
        draft: the function that drafted it (``(values, options, subject) -> Block``).
        values: the measurements it was drafted from (those in ``names`` enter the formulas).
        names: ``{measurement id: name in the measurement file}``.
        vit_file: the measurement file's path, as the pattern refers to it
            (a ``.vit`` for Valentina, a ``.smis`` for Seamly2D).
        options: the options it was drafted with.
        kind: "val" or "sm2d" (:data:`PATTERN_FORMATS`).
    """
    if kind not in PATTERN_FORMATS:
        raise ValueError(f"unknown pattern kind {kind!r}: one of {', '.join(PATTERN_FORMATS)}")
    ids = [k for k in names if k in values and values[k] is not None]
    base, rate = rates(draft, {k: float(v) for k, v in values.items() if v is not None}, ids, options)
    root = ET.Element("pattern")
    for tag, text in (("version", PATTERN_FORMATS[kind]), ("unit", "mm"), ("description", "scanblock " + (
            block.subject or "block")), ("notes", "Points are first-order formulas of the measurements."),
            ("measurements", vit_file)):
        ET.SubElement(root, tag).text = text
    ET.SubElement(root, "increments")
    if kind == "val":  # not in format 0.6.0
        ET.SubElement(root, "previewCalculations")
    ids_iter = iter(range(1, 1 << 30))
    for part in base.parts:
        draw = ET.SubElement(root, "draw", {"name": part.name})
        calc, model, details = (ET.SubElement(draw, t) for t in ("calculation", "modeling", "details"))
        ET.SubElement(draw, "groups")
        origin = str(next(ids_iter))
        ET.SubElement(calc, "point", {"id": origin, "name": "O", "type": "single", "x": "0", "y": "0",
                                      "mx": "1", "my": "2"})
        pts = _control_points(base)[part.name]
        pid = []
        for k, (x0, y0) in enumerate(pts):
            fx = _formula(float(x0), {m: float(r[k, 0]) for m, r in rate[part.name].items()}, values, names)
            fy = _formula(float(y0), {m: float(r[k, 1]) for m, r in rate[part.name].items()}, values, names)
            h, p = str(next(ids_iter)), str(next(ids_iter))
            common = {"lineColor": "black", "typeLine": "none", "mx": "1", "my": "2", "type": "endLine"}
            # from the origin, offset below and left: right by x, then up by y (lengths stay positive)
            ET.SubElement(calc, "point", {**common, "id": h, "name": f"H{k}", "basePoint": origin,
                                          "angle": "0", "length": fx})
            ET.SubElement(calc, "point", {**common, "id": p, "name": f"P{k}", "basePoint": h,
                                          "angle": "90", "length": fy})
            pid.append(p)
        nodes = []
        k = 0
        for s in part.outline.segments:
            start = pid[k]
            mp = str(next(ids_iter))
            ET.SubElement(model, "point", {"id": mp, "idObject": start, "type": "modeling"})
            nodes.append((mp, "NodePoint"))
            if not s.is_line:
                sp = str(next(ids_iter))
                ET.SubElement(calc, "spline", {"id": sp, "type": "cubicBezier", "point1": pid[k], "point2": pid[k + 1],
                                               "point3": pid[k + 2], "point4": pid[k + 3], "color": "black",
                                               "penStyle": "hair"})
                ms = str(next(ids_iter))
                ET.SubElement(model, "spline", {"id": ms, "idObject": sp, "type": "modelingSpline"})
                nodes.append((ms, "NodeSpline"))
            k += len(s.ctrl)
        detail = ET.SubElement(details, "detail", {"id": str(next(ids_iter)), "name": part.name, "mx": "0", "my": "0",
                                                   "seamAllowance": "false", "version": "2", "width": "10"})
        ET.SubElement(detail, "data", {"annotation": "", "foldPosition": "", "height": "10", "letter": "", "mx": "0",
                                       "my": "0", "onFold": "false", "orientation": "", "quantity": str(part.quantity),
                                       "rotation": "0", "rotationWay": "", "tilt": "", "visible": "false",
                                       "width": "10"})
        ET.SubElement(detail, "patternInfo", {"height": "10", "mx": "0", "my": "0", "rotation": "0",
                                              "visible": "false", "width": "10"})
        ET.SubElement(detail, "grainline", {"arrows": "0", "length": "10", "mx": "0", "my": "0", "rotation": "90",
                                            "visible": "false"})
        nd = ET.SubElement(detail, "nodes")
        for obj, kind in nodes:
            ET.SubElement(nd, "node", {"idObject": obj, "type": kind, **({"reverse": "0"} if kind == "NodeSpline"
                                                                           else {})})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
