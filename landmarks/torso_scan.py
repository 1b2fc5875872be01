"""The parametric torso of a scan: its torso surface, the heights of the
landmark levels from its measurements, and the offsets that keep the
torso's girths in scanblock's measurements."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from surfacing import ParameterError
from surfacing.surface import BSplineSurface, SurfaceParams, surface_between

from .body_cad import BodySurfaceParams, torso_cuts
from .finder import LandmarkResult
from .measurements import MeasurementSet, Missing, measure
from .measurements.definitions import underbust_height
from .measurements.measuring import Context
from .params import MeasureParams
from .parametric import GIRTHS, LEVELS, NOISE_FACTOR, ParametricTorso

#: The parametric torso reaches this far above the higher shoulder point (mm), where
#: that is above the front neck point (the CAESAR women's shoulders, 30-40 mm above it).
SHOULDER_TOP_MM = 20.0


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


def torso_surface(result: LandmarkResult) -> BSplineSurface:
    """The torso surface the parametric torso is made from: as the body's
    (:func:`landmarks.body_surfaces`: the arms cut off at the armscye), from
    the crotch up to the front neck point or ``SHOULDER_TOP_MM`` above the
    higher shoulder point, whichever is higher (the dress form's shoulders).

    Raises:
        ParameterError: no front neck point.
    """
    lm = result.landmarks
    if not lm["front_neck"].found:
        raise ParameterError("no torso surface: the front neck point is missing")
    top = lm["front_neck"].position[2]
    shoulders = [lm[f"shoulder_{s}"].position[2] for s in ("left", "right") if lm[f"shoulder_{s}"].found]
    if shoulders:
        top = max(top, max(shoulders) + SHOULDER_TOP_MM)
    p = BodySurfaceParams(surface=SurfaceParams(section_noise_factor=NOISE_FACTOR))
    cuts, cut_z = torso_cuts(result, p)
    scan = result.scan
    return surface_between(scan, scan.crotch_height, top, cuts, p.surface, label="torso", cut_from_z=cut_z)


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
    t = ParametricTorso.from_surface(torso_surface(result), level_heights(result, ms), n_points, row_mm,
                                  result.scan.source)
    own = t.measure()
    offsets = {m: ms.value(m) - own[m] for m in GIRTHS if m in own and ms.value(m) is not None}
    return replace(t, offsets=offsets)
