"""The parametric torso of a scan: its torso surface, the heights of the
landmark levels from its measurements, and the offsets that keep the
torso's girths in scanblock's measurements."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from surfacing import ParameterError
from surfacing.surface import SurfaceParams

from .body_cad import BodySurfaceParams, body_surfaces
from .finder import LandmarkResult
from .measurements import MeasurementSet, Missing, measure
from .measurements.definitions import underbust_height
from .measurements.measuring import Context
from .params import MeasureParams
from .parametric import GIRTHS, LEVELS, NOISE_FACTOR, ParametricTorso


def level_heights(result: LandmarkResult, ms: MeasurementSet) -> dict[str, float]:
    """{level: height (mm)} of :data:`~landmarks.parametric.LEVELS` that a
    landmark result and its measurements give: the measured heights; the high
    hip halfway between the waist and the hip; the underbust the mean of both
    sides' fold."""
    out = {lv: ms.value(m) for lv, m in LEVELS.items() if m is not None and ms.value(m) is not None}
    if "hip" in out and "waist" in out:
        out["high_hip"] = 0.5 * (out["hip"] + out["waist"])
    ctx, zs = Context(result, MeasureParams()), []
    for side in ("left", "right"):
        try:
            zs.append(underbust_height(ctx, side)[0])
        except Missing:
            pass
    if zs:
        out["underbust"] = float(np.mean(zs))
    return out


def torso_from_result(result: LandmarkResult, measurements: MeasurementSet | None = None,
                      n_points: int = 320, row_mm: float = 2.0) -> ParametricTorso:
    """The parametric torso of a landmark result (:func:`landmarks.find_landmarks`).

    Args:
        result: the landmark result.
        measurements: its measurements (measured if None).
        n_points: points per section.
        row_mm: height between detail rows.

    Raises:
        ParameterError: the result has no torso surface (no front neck point).
    """
    ms = measure(result) if measurements is None else measurements
    surf = body_surfaces(result, BodySurfaceParams(surface=SurfaceParams(section_noise_factor=NOISE_FACTOR)))
    if "torso" not in surf:
        raise ParameterError("no torso surface: the front neck point is missing")
    t = ParametricTorso.from_surface(surf["torso"], level_heights(result, ms), n_points, row_mm,
                                  result.scan.source)
    own = t.measure()
    offsets = {m: ms.value(m) - own[m] for m in GIRTHS if m in own and ms.value(m) is not None}
    return replace(t, offsets=offsets)
