"""A body from measurements alone: the template torso (the average sample's
parametric torso, shipped as a small parameter file, not a mesh) morphed to
a measurement table.

The morph, in order: every height scaled by the stature's ratio to the
template's (when a stature is given); each level moved to its measured
height (``LEVEL_height``: ``hip_height``, ``waist_height``, ``bust_height``,
``axilla_height``, ``shoulder_height``; the top and the hip cut as far from
the shoulder and the hip as the template's, scaled); each girth of
:data:`~landmarks.parametric.GIRTHS` set, measured again.  What the table
does not give keeps the template's proportions.
"""

from __future__ import annotations

import gzip
import json
from collections.abc import Mapping
from dataclasses import replace
from importlib import resources

import numpy as np

from surfacing import ParameterError

from .parametric import GIRTHS, LEVELS, MIN_LEVEL_GAP_MM, ParametricTorso

#: Rounds of setting every girth in turn.
GIRTH_ROUNDS = 4
#: The template's parameter file (in :mod:`landmarks.templates`) and its stature (mm).
TEMPLATE_FILE = "torso_average.json.gz"


def template_torso() -> tuple[ParametricTorso, float]:
    """(the template torso, the stature of the body it was made from)."""
    with resources.files("landmarks.templates").joinpath(TEMPLATE_FILE).open("rb") as fh:
        d = json.loads(gzip.decompress(fh.read()).decode("utf-8"))
    return ParametricTorso.from_dict(d["torso"]), float(d["stature"])


def write_template(torso: ParametricTorso, stature: float, path) -> None:
    """Write a template parameter file (gzipped JSON)."""
    data = json.dumps({"torso": torso.to_dict(), "stature": round(float(stature), 2)}, separators=(",", ":"))
    with open(path, "wb") as fh:
        fh.write(gzip.compress(data.encode("utf-8"), mtime=0))


def _fill_ends(z: np.ndarray, scaled: np.ndarray) -> np.ndarray:
    """Levels below the lowest anchor and above the highest keep their
    (stature-scaled) distances from it."""
    ok = np.flatnonzero(np.isfinite(z))
    if not len(ok):
        return scaled
    out = z.copy()
    lo, hi = ok[0], ok[-1]
    out[:lo] = z[lo] - (scaled[lo] - scaled[:lo])
    out[hi + 1:] = z[hi] + (scaled[hi + 1:] - scaled[hi])
    return out


def from_measurements(values: Mapping[str, float | None],
                      template: tuple[ParametricTorso, float] | None = None) -> ParametricTorso:
    """The template torso morphed to a measurement table ``{id: mm}`` (see the module).

    Raises:
        ParameterError: the table gives none of the measurements the torso follows,
            or a value it cannot reach (levels out of order, a girth <= 0).
    """
    t, stature = template_torso() if template is None else template
    given = {k: float(v) for k, v in values.items() if v is not None and np.isfinite(v)}
    heights = [f"{lv}_height" for lv in LEVELS if f"{lv}_height" in given and lv in t.levels]
    girths = [m for m in GIRTHS if m in given and GIRTHS[m] in t.levels]
    if "stature" not in given and not heights and not girths:
        raise ParameterError("the measurements give none that the torso follows: stature, "
                             + ", ".join([*(f"{lv}_height" for lv in LEVELS), *GIRTHS]))
    scaled = t.z * (given["stature"] / stature if "stature" in given else 1.0)
    z = scaled
    # the measured levels as anchors, bottom to top, each above the last; the others
    # (and any measured out of order) placed between them as the template's are
    anchors, skipped = [], []
    for m in heights:
        k = t.levels.index(m[:-7])
        if anchors and given[m] < anchors[-1][1] + MIN_LEVEL_GAP_MM:
            skipped.append(m)
            continue
        anchors.append((z[k], given[m]))
    if anchors:
        ax, ay = np.array(anchors).T
        z = _fill_ends(np.interp(scaled, ax, ay, left=np.nan, right=np.nan), scaled)
    t = replace(t, z=z)
    for _ in range(GIRTH_ROUNDS):  # a girth set moves its neighbours' a little: again until all hold
        for m in girths:
            t = t.set(m, given[m])
        now = t.measure()
        if all(abs(now[m] - given[m]) <= 0.05 for m in girths):
            break
    note = f" (out of order, not followed: {', '.join(skipped)})" if skipped else ""
    return replace(t, source="template morphed to measurements" + note)
