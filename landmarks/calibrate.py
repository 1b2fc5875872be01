"""Calibration profiles from reference data: the study's way of correcting
landmarks per body-shape group, derived for a user's own scanner and measurers.

The study compared its points with SizeKorea's and moved the points of the
groups whose mean difference was significant (its Tables 5-10 and Fig. 4).
:func:`calibrate` does the same for any set of bodies with reference heights:
for each landmark it chooses the grouping (one offset for every body, or one
per group of BMI, neck, shoulder or upper-body slope) that predicts held-out
bodies best, and keeps an offset only where the paired t-test finds the mean
difference significant.  Offsets are vertical, as the study's are, where the
reference data are heights; where they are points (another scanner's
landmark export), horizontal offsets are fitted the same way, per axis
(``CalibrationParams.horizontal``).

Where the samples carry the heights found with other values of a method
parameter (:attr:`Sample.variants`: the girth deviation of the back neck
point, :func:`landmarks.neck.deviation_sweep`), the value that predicts
held-out bodies best is chosen first and written as a parameter rule, as the
study changed 9 % to 11 % for its thin group; the offsets are then fitted to
the heights found with it.  Unlike an offset, a parameter moves the points
that depend on it too: both side neck points are found on one neck line, so
they take one value.  The back neck point gets a value of its own unless
``CalibrationParams.tune_together`` keeps the study's coupling (the side neck
points on the neck line through the back neck point's section).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from surfacing.params import Params, param, spec_of

from .corrections import FACTORS, WHOLE_POINT_PARAMETERS, CorrectionRule, Profile
from .armscye import notch_sweep
from .neck import DEVIATION_SETS, deviation_sweep
from .paramfile import toml_text
from .params import ArmscyeParams, NeckParams

#: Groupings a landmark's offsets may follow by default ("all": one offset for
#: every body): the study's factors.  "arms" (arm gap, ours) can be added with
#: ``CalibrationParams.groupings``.
GROUPINGS = ("all", "bmi", "neck", "shoulder", "upper_body")


#: The range of the girth deviation: the values calibration records must be
#: ones a profile's parameter rule may set.
_DEVIATION = spec_of(NeckParams, "girth_deviation")
_NOTCH = spec_of(ArmscyeParams, "axilla_notch_fraction")


@dataclass(frozen=True)
class CalibrationParams(Params):
    """Thresholds of :func:`calibrate`.

    Attributes:
        min_group_n: a group needs this many bodies to get an offset of its own.
        max_p: an offset is kept only where the paired t-test p of its group's
            mean difference is below this (the study: 0.05)...
        min_offset_mm: ...and the offset is at least this large, mm.
        deviation_grid: the girth deviations (step 3 of the neck) whose back
            and side neck heights :func:`landmarks.neck.deviation_sweep`
            records for calibration (the study: 0.09, thin group 0.11).
        notch_grid: the axilla notch fractions (the armpit's crease,
            :func:`landmarks.armscye.notch_sweep`) whose axilla heights are
            recorded for calibration (the study's axilla: 0).
        parameter_min_gain: a parameter value replaces the one the landmarks
            were found with only where it lowers the held-out squared error of
            the landmarks it moves by at least this fraction.
        back_neck_max_deviation: a point set holding the back neck point takes
            no girth deviation above this (the side neck points alone may).
        second_grouping_min_gain: after a landmark's best grouping, a second
            one (its offsets added to the first's) is kept only where it lowers
            the held-out squared error of what the first leaves by at least
            this fraction (1: never).
        groupings: the groupings a landmark's offsets may follow (:data:`GROUPINGS`;
            "arms", arms close / apart, can be added).
        tune_together: one value of a tunable parameter for every point it
            moves, as the study's thin-group 11 % moved the back and side neck
            points together; default: one value per point set of :data:`TUNABLE`.
        horizontal: also fit horizontal offsets (x and y, each as the heights
            are: its best grouping, significant offsets only) where the
            samples carry reference points, not only heights (a scanner's
            landmark export): a scanner that puts a point further back than
            the study's definition does.
    """

    min_group_n: int = param(3, ge=2, le=1000)
    max_p: float = param(0.05, gt=0.0, le=1.0)
    min_offset_mm: float = param(1.0, ge=0.0, le=100.0)
    deviation_grid: tuple[float, ...] = param((0.05, 0.07, 0.09, 0.11, 0.13, 0.15, 0.17, 0.19, 0.21, 0.23, 0.25,
                                               0.29, 0.33, 0.37, 0.41, 0.45, 0.49),
                                              ge=_DEVIATION.ge, le=_DEVIATION.le, min_length=1, distinct=True)
    notch_grid: tuple[float, ...] = param((0.2, 0.25, 0.3, 0.35, 0.4, 0.5), gt=_NOTCH.ge, lt=_NOTCH.lt,
                                          min_length=1, distinct=True)
    parameter_min_gain: float = param(0.1, ge=0.0, lt=1.0)
    back_neck_max_deviation: float = param(0.25, gt=0.0, le=1.0)
    second_grouping_min_gain: float = param(0.25, ge=0.0, le=1.0)
    groupings: tuple[str, ...] = param(GROUPINGS, choices=FACTORS, min_length=1)
    tune_together: bool = param(False)
    horizontal: bool = param(True)


@dataclass(frozen=True)
class Sample:
    """One body of the calibration set.

    Attributes:
        name: subject ID.
        groups: the algorithm's groups of the body (factor -> group).
        measured: uncorrected landmark heights found by the algorithm, mm.
        reference: reference heights, mm.
        variants: heights found with other values of a method parameter:
            parameter -> value -> {landmark ID: height, mm}.
        measured_xy, reference_xy: landmark ID -> (x, y), canonical mm, of
            the uncorrected and the reference points where the reference has
            points (horizontal offsets are fitted from them).
    """

    name: str
    groups: dict
    measured: dict
    reference: dict
    variants: dict = field(default_factory=dict)
    measured_xy: dict = field(default_factory=dict)
    reference_xy: dict = field(default_factory=dict)


#: Method parameters calibration may tune, and the sets of landmarks each one
#: moves.  Each set gets a value of its own (a set's points move together: both
#: side neck points are found on one neck line), unless
#: ``CalibrationParams.tune_together`` asks for one value for all of them.
TUNABLE: dict[str, tuple[tuple[str, ...], ...]] = {
    "neck.girth_deviation": DEVIATION_SETS,
    "armscye.axilla_notch_fraction": (("axilla_left", "axilla_right"),),
}


#: Bounds on a tunable parameter: a point set holding one of these landmarks
#: takes no value above the :class:`CalibrationParams` field named here.
VALUE_LIMITS: dict[str, dict[str, str]] = {
    "neck.girth_deviation": {"back_neck": "back_neck_max_deviation"},
}


def value_limit(par: str, points: tuple[str, ...], params: CalibrationParams) -> float:
    """The largest value of ``par`` the point set ``points`` may take (:data:`VALUE_LIMITS`)."""
    return min((getattr(params, f) for k, f in VALUE_LIMITS.get(par, {}).items() if k in points), default=math.inf)


def tunable_points(par: str) -> tuple[str, ...]:
    """Every landmark the tunable parameter ``par`` moves."""
    return tuple(k for s in TUNABLE[par] for k in s)


def tuned_sets(par: str, params: CalibrationParams) -> tuple[tuple[str, ...], ...]:
    """The point sets that each get a value of ``par`` of their own."""
    return (tunable_points(par),) if params.tune_together else TUNABLE[par]


def scan_variants(result, params: CalibrationParams = CalibrationParams()) -> dict:
    """:attr:`Sample.variants` of a landmark run (a
    :class:`landmarks.LandmarkResult`): the heights of the points each
    :data:`TUNABLE` parameter moves, found with every value of its grid."""
    return {"neck.girth_deviation": deviation_sweep(result.body, result.params.neck, params.deviation_grid,
                                                    result.params.confidence.flat_tolerance_mm),
            "armscye.axilla_notch_fraction": notch_sweep(result.body, result.params.armscye, params.notch_grid)}


def _offsets(d: np.ndarray, g: np.ndarray, p: CalibrationParams) -> dict[str, float]:
    """Significant per-group mean differences (group -> offset to add)."""
    out = {}
    for grp in np.unique(g):
        x = d[g == grp]
        if grp == _UNGROUPED or len(x) < p.min_group_n:
            continue
        if float(np.std(x, ddof=1)) == 0.0:
            pval = 0.0 if x.mean() != 0 else 1.0
        else:
            pval = float(stats.ttest_1samp(x, 0.0).pvalue)
        if pval < p.max_p and abs(x.mean()) >= p.min_offset_mm:
            out[str(grp)] = -float(x.mean())
    return out


def _loo_error(d: np.ndarray, g: np.ndarray, p: CalibrationParams) -> float:
    """Sum of squared residuals of each body corrected by offsets fitted without
    it (as :func:`_offsets` on the other bodies; from the group sums, so each
    held-out body costs no refit)."""
    sse = 0.0
    for grp in np.unique(g):
        x = d[g == grp]
        n = len(x) - 1  # the group without the held-out body
        if grp == _UNGROUPED or n < p.min_group_n:
            sse += float((x ** 2).sum())
            continue
        m = (x.sum() - x) / n
        var = np.maximum((((x ** 2).sum() - x ** 2) - n * m ** 2) / (n - 1), 0.0)
        flat = var <= 1e-12 * (1.0 + m ** 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.abs(m) / np.sqrt(var / n)
        pval = np.where(flat, np.where(m != 0, 0.0, 1.0), 2.0 * stats.t.sf(np.where(flat, 0.0, t), n - 1))
        off = np.where((pval < p.max_p) & (np.abs(m) >= p.min_offset_mm), -m, 0.0)
        sse += float(((x + off) ** 2).sum())
    return sse


def calibrate(samples: list[Sample], landmarks: list[str] | None = None,
              params: CalibrationParams = CalibrationParams(), name: str = "calibrated",
              description: str = "", parameters: dict | None = None) -> Profile:
    """A correction profile from bodies with reference heights.

    Args:
        samples: the calibration bodies.
        landmarks: landmark IDs to calibrate (default: every one with data).
        params: thresholds.
        name, description: of the profile.
        parameters: the method parameters ("group.name" -> value) the
            samples' landmarks were found with, kept in the profile.

    Returns:
        The profile: first a parameter rule for each point set of a
        :data:`TUNABLE` parameter (one for all its points with
        ``params.tune_together``) whose recorded value predicts held-out bodies best (where it does by
        ``params.parameter_min_gain``), then per landmark the offsets of the
        grouping that predicts held-out bodies best (no rule where no offset
        is significant).
    """
    ids = landmarks or sorted({k for s in samples for k in s.measured if k in s.reference})
    rules: list[CorrectionRule] = []
    heights = [dict(s.measured) for s in samples]
    for par in TUNABLE:
        for dependent in tuned_sets(par, params):
            # chosen on the set's points with references, applied to every
            # point of the set (both side neck points stay on one neck line)
            chosen = _choose_value(samples, par, tuple(k for k in dependent if k in ids), params,
                                   value_limit(par, dependent, params))
            if chosen is None:
                continue
            rules.append(CorrectionRule("all", "all", dependent, None, par, chosen))
            for h, s in zip(heights, samples):
                for k in dependent:  # as the pipeline: only points found both ways move
                    if h.get(k) is not None and s.variants[par][chosen].get(k) is not None:
                        h[k] = s.variants[par][chosen][k]
    for lid in ids:
        rows = [(h, s) for h, s in zip(heights, samples) if h.get(lid) is not None and s.reference.get(lid) is not None]
        if len(rows) < params.min_group_n:
            continue
        d = np.array([h[lid] - s.reference[lid] for h, s in rows], dtype=float)
        bodies = [s for _, s in rows]
        _, grouping, offs = _best_grouping(d, bodies, params)
        chosen = [(grouping, offs)]
        # a second grouping on what the first leaves (rules of both add up)
        left = d + np.array([offs.get(_group_of(s, grouping), 0.0) for s in bodies])
        second = (_best_grouping(left, bodies, params, exclude=(grouping, "all"))
                  if offs and params.second_grouping_min_gain < 1 else None)
        if second is not None:  # None: no grouping left to try
            err2, grouping2, offs2 = second
            if offs2 and err2 <= (1.0 - params.second_grouping_min_gain) * float((left ** 2).sum()):
                chosen.append((grouping2, offs2))
        rules += [CorrectionRule(g, grp, (lid,), (0.0, 0.0, round(off, 2)))
                  for g, o in chosen for grp, off in sorted(o.items())]
        whole = any(r.parameter in WHOLE_POINT_PARAMETERS and lid in r.landmarks for r in rules)
        if params.horizontal and not whole:  # a point found again whole is not where measured_xy says
            rules += _horizontal_rules(samples, lid, params)
    return Profile(name, description, tuple(rules), tuple(sorted((parameters or {}).items())))


def _horizontal_rules(samples: list[Sample], lid: str, params: CalibrationParams) -> list[CorrectionRule]:
    """Horizontal offset rules of one landmark: per axis the best grouping's
    significant offsets, the axes of one group in one rule."""
    rows = [s for s in samples if lid in s.measured_xy and lid in s.reference_xy]
    if len(rows) < params.min_group_n:
        return []
    acc: dict[tuple[str, str], list[float]] = {}
    for axis in (0, 1):
        d = np.array([s.measured_xy[lid][axis] - s.reference_xy[lid][axis] for s in rows], dtype=float)
        _, grouping, offs = _best_grouping(d, rows, params)
        for grp, off in offs.items():
            acc.setdefault((grouping, grp), [0.0, 0.0])[axis] = round(off, 2)
    return [CorrectionRule(g, grp, (lid,), (v[0], v[1], 0.0)) for (g, grp), v in sorted(acc.items())]


def horizontal_offsets(profile: Profile, groups: dict) -> dict[str, tuple[float, float]]:
    """Landmark ID -> the (x, y) the profile's offsets add for a body in ``groups``, mm."""
    out: dict[str, tuple[float, float]] = {}
    for r in profile.rules:
        if r.offset_mm is None or not r.applies(groups) or (r.offset_mm[0] == 0.0 and r.offset_mm[1] == 0.0):
            continue
        for k in r.landmarks:
            x, y = out.get(k, (0.0, 0.0))
            out[k] = (x + r.offset_mm[0], y + r.offset_mm[1])
    return out


#: The group of a body whose factor was not measured (or a landmark file that
#: predates the factor): it gets no offset and no rule is written for it.
_UNGROUPED = ""


def _group_of(s: Sample, grouping: str) -> str:
    if grouping == "all":
        return "all"
    g = s.groups.get(grouping)
    return _UNGROUPED if g is None else str(g)


def _best_grouping(d: np.ndarray, rows: list[Sample], params: CalibrationParams,
                   exclude: tuple[str, ...] = ()) -> tuple[float, str, dict] | None:
    """(held-out squared error, grouping, offsets) of the grouping that predicts
    best (None when ``exclude`` leaves none)."""
    best = None
    for grouping in (g for g in params.groupings if g not in exclude):
        g = np.array([_group_of(s, grouping) for s in rows])
        err = _loo_error(d, g, params)
        if best is None or err < best[0] - 1e-9:
            best = (err, grouping, _offsets(d, g, params))
    return best


def _held_out_error(samples: list[Sample], heights: list[dict], moved: tuple[str, ...],
                    params: CalibrationParams) -> float:
    """Summed held-out squared error of ``moved`` over the samples that have
    both a reference and a measured height for it (each landmark with its best
    grouping); infinite where ``heights`` lack one of those points (a value
    that loses points is not comparable)."""
    total = 0.0
    for lid in moved:
        rows = [(h, s) for h, s in zip(heights, samples)
                if s.reference.get(lid) is not None and s.measured.get(lid) is not None]
        if len(rows) < params.min_group_n:
            continue
        if any(h.get(lid) is None for h, _ in rows):
            return math.inf
        d = np.array([h[lid] - s.reference[lid] for h, s in rows], dtype=float)
        total += _best_grouping(d, [s for _, s in rows], params)[0]
    return total


def _choose_value(samples: list[Sample], par: str, moved: tuple[str, ...], params: CalibrationParams,
                  limit: float = math.inf) -> float | None:
    """The value of ``par``, at most ``limit``, that every sample has heights
    for and that predicts held-out bodies best, when it beats the heights
    found (None otherwise)."""
    if not moved or len(samples) < params.min_group_n or not all(par in s.variants for s in samples):
        return None
    values = set.intersection(*(set(s.variants[par]) for s in samples))
    base = _held_out_error(samples, [s.measured for s in samples], moved, params)
    if not math.isfinite(base) or base == 0.0:
        return None
    values = {v for v in values if v <= limit + 1e-12}
    best_v, best_e = None, math.inf
    for v in sorted(values):
        e = _held_out_error(samples, [s.variants[par][v] for s in samples], moved, params)
        if e < best_e - 1e-9:
            best_v, best_e = v, e
    if best_v is None or not best_e < (1.0 - params.parameter_min_gain) * base:
        return None
    return float(best_v)


def profile_to_toml(profile: Profile) -> str:
    """The profile as a TOML file that :func:`landmarks.load_profile` reads."""
    rules = []
    for r in profile.rules:
        rule: dict[str, object] = {"factor": r.factor, "group": r.group, "landmarks": list(r.landmarks)}
        if r.offset_mm is not None:
            rule["offset_mm"] = [float(x) for x in r.offset_mm]
        else:
            rule.update(parameter=str(r.parameter), value=float(r.value))
        rules.append(rule)
    data: dict[str, object] = {"name": profile.name, "description": profile.description}
    if profile.parameters:
        data["parameters"] = dict(profile.parameters)
    data["correction"] = rules
    return toml_text(data)


def apply_heights(profile: Profile, groups: dict, measured: dict, variants: dict | None = None) -> dict:
    """Heights corrected by the profile for a body in ``groups``: its parameter
    rules take the heights found with their value from ``variants`` (a
    :attr:`Sample.variants`; without it they change nothing), then its offsets."""
    out = dict(measured)
    rules = [r for r in profile.rules if r.applies(groups)]
    for r in rules:
        if r.parameter is not None:
            found = (variants or {}).get(r.parameter, {}).get(r.value)
            for k in r.landmarks:  # as the pipeline: only points found both ways move
                if found is not None and found.get(k) is not None and out.get(k) is not None:
                    out[k] = found[k]
    for r in rules:
        if r.offset_mm is None:
            continue
        for k in r.landmarks:
            if out.get(k) is not None and not math.isnan(out[k]):
                out[k] = out[k] + r.offset_mm[2]
    return out
