"""Calibration profiles from reference data: the study's way of correcting
landmarks per body-shape group, derived for a user's own scanner and measurers.

The study compared its points with SizeKorea's and moved the points of the
groups whose mean difference was significant (its Tables 5-10 and Fig. 4).
:func:`calibrate` does the same for any set of bodies with reference heights:
for each landmark it chooses the grouping (one offset for every body, or one
per group of BMI, neck, shoulder or upper-body slope) that predicts held-out
bodies best, and keeps an offset only where the paired t-test finds the mean
difference significant.  Offsets are vertical, as the study's are: reference
data are heights.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from surfacing import ParameterError

from .corrections import CorrectionRule, Profile
from .paramfile import toml_value as q

#: Groupings a landmark's offsets may follow ("all": one offset for every body).
GROUPINGS = ("all", "bmi", "neck", "shoulder", "upper_body")


@dataclass(frozen=True)
class CalibrationParams:
    """Thresholds of :func:`calibrate`.

    Attributes:
        min_group_n: a group needs this many bodies to get an offset of its own.
        max_p: an offset is kept only where the paired t-test p of its group's
            mean difference is below this (the study: 0.05).
        min_offset_mm: ...and the offset is at least this large.
    """

    min_group_n: int = 3
    max_p: float = 0.05
    min_offset_mm: float = 1.0

    def __post_init__(self) -> None:
        if self.min_group_n < 2:
            raise ParameterError(f"min_group_n must be at least 2, got {self.min_group_n}")
        if not 0 < self.max_p <= 1:
            raise ParameterError(f"max_p must be in (0, 1], got {self.max_p}")


@dataclass(frozen=True)
class Sample:
    """One body of the calibration set.

    Attributes:
        name: subject ID.
        groups: the algorithm's groups of the body (factor -> group).
        measured: uncorrected landmark heights found by the algorithm, mm.
        reference: reference heights, mm.
    """

    name: str
    groups: dict
    measured: dict
    reference: dict


def _offsets(d: np.ndarray, g: np.ndarray, p: CalibrationParams) -> dict[str, float]:
    """Significant per-group mean differences (group -> offset to add)."""
    out = {}
    for grp in np.unique(g):
        x = d[g == grp]
        if len(x) < p.min_group_n:
            continue
        if float(np.std(x, ddof=1)) == 0.0:
            pval = 0.0 if x.mean() != 0 else 1.0
        else:
            pval = float(stats.ttest_1samp(x, 0.0).pvalue)
        if pval < p.max_p and abs(x.mean()) >= p.min_offset_mm:
            out[str(grp)] = -float(x.mean())
    return out


def _loo_error(d: np.ndarray, g: np.ndarray, p: CalibrationParams) -> float:
    """Sum of squared residuals of each body corrected by offsets fitted without it."""
    sse = 0.0
    for i in range(len(d)):
        keep = np.arange(len(d)) != i
        off = _offsets(d[keep], g[keep], p).get(str(g[i]), 0.0)
        sse += (d[i] + off) ** 2
    return sse


def calibrate(samples: list[Sample], landmarks: list[str] | None = None,
              params: CalibrationParams = CalibrationParams(), name: str = "calibrated",
              description: str = "") -> Profile:
    """A correction profile from bodies with reference heights.

    Args:
        samples: the calibration bodies.
        landmarks: landmark IDs to calibrate (default: every one with data).
        params: thresholds.
        name, description: of the profile.

    Returns:
        The profile: per landmark, the offsets of the grouping that predicts
        held-out bodies best (no rule where no offset is significant).
    """
    ids = landmarks or sorted({k for s in samples for k in s.measured if k in s.reference})
    rules: list[CorrectionRule] = []
    for lid in ids:
        rows = [s for s in samples if s.measured.get(lid) is not None and s.reference.get(lid) is not None]
        if len(rows) < params.min_group_n:
            continue
        d = np.array([s.measured[lid] - s.reference[lid] for s in rows], dtype=float)
        best = None
        for grouping in GROUPINGS:
            g = np.array(["all" if grouping == "all" else str(s.groups.get(grouping, "?")) for s in rows])
            err = _loo_error(d, g, params)
            if best is None or err < best[0] - 1e-9:
                best = (err, grouping, _offsets(d, g, params))
        _, grouping, offs = best
        for grp, off in sorted(offs.items()):
            rules.append(CorrectionRule(grouping, grp, (lid,), (0.0, 0.0, round(off, 2))))
    return Profile(name, description, tuple(rules))


def profile_to_toml(profile: Profile) -> str:
    """The profile as a TOML file that :func:`landmarks.load_profile` reads."""
    lines = [f"name = {q(profile.name)}", f"description = {q(profile.description)}", ""]
    for r in profile.rules:
        lines += ["[[correction]]", f"factor = {q(r.factor)}", f"group = {q(r.group)}",
                  "landmarks = [" + ", ".join(q(x) for x in r.landmarks) + "]"]
        if r.offset_mm is not None:
            lines.append("offset_mm = [" + ", ".join(repr(float(x)) for x in r.offset_mm) + "]")
        else:
            lines += [f"parameter = {q(str(r.parameter))}", f"value = {r.value!r}"]
        lines.append("")
    return "\n".join(lines)


def apply_heights(profile: Profile, groups: dict, measured: dict) -> dict:
    """Heights corrected by the profile's offsets for a body in ``groups``."""
    out = dict(measured)
    for r in profile.rules:
        if r.offset_mm is None or not (r.factor == "all" or groups.get(r.factor) == r.group):
            continue
        for k in r.landmarks:
            if out.get(k) is not None and not math.isnan(out[k]):
                out[k] = out[k] + r.offset_mm[2]
    return out
