"""Every number of the landmark method, named, documented, range-checked and overridable.

Defaults follow the study (Table 1 and the numbered steps under Results); a
user tunes them as the Grasshopper sliders were tuned, from a TOML file
(``--config FILE``) or one by one (``--set neck.tilt_max_deg=25``).  Each
field declares its range (:mod:`surfacing.params`); why each default has its
value is in ``docs/parameters.md``.
"""

from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

from surfacing import ParameterError
from surfacing.params import Params, param, span

from .paramfile import coerce, params_toml, parse_assignments  # noqa: F401 (parse_assignments re-exported)
from .params_measure import MeasureParams  # noqa: F401 (re-exported)
from .params_upper import ArmscyeParams, NeckParams  # noqa: F401 (re-exported)


@dataclass(frozen=True)
class StackParams(Params, group="stack"):
    """The horizontal stack every finder reads (crotch to head top).

    Attributes:
        spacing_mm: distance between sections, mm (study: 2 for the neck and
            waist searches).
    """

    spacing_mm: float = param(2.0, ge=0.5, le=20.0)


@dataclass(frozen=True)
class WaistParams(Params, group="waist"):
    """Waist points (Table 1, 10-12).

    Attributes:
        range_margin_mm: the waist lies at least this far above the crotch and
            below the axilla, mm.
        profile_above_axilla_mm: the back centre profile, whose back plane
            rests on the buttocks and shoulder blades, reaches this far above
            the (temporary) axilla, mm.
        height_fraction: (from, to) fractions of stature the back waist point
            lies within (a waist is no lower or higher on a woman).
        profile_floor_fraction: the back centre profile starts no lower than
            this fraction of stature, whatever the crotch height.
        midline_x_mm: the back and front centre points are read where the
            section crosses the mid-sagittal plane x = this, mm.
        recess: "back_plane": the back waist is the deepest point below the
            plane resting on buttocks and shoulder blades; "minimum": the
            least posterior point of the back centre profile.
        back_plane_min_cos: hull edges whose outward normal points backward
            by more than this cosine can be the back plane.
        min_sections: fewer waist sections crossing the mid-sagittal plane
            than this and the waist is missing (the back centre profile is a
            cubic B-spline).
        profile_outlier_mm: a section whose back centre point lies further
            than this in depth from the running median of its neighbours
            (``profile_median_sections`` of them) is left out of the profile
            (a bridge across a scanner hole), mm.
        profile_median_sections: the running median's width, sections.
        side_points: "half_depth": the side waist points are where the waist
            section crosses half the depth between front and back waist points
            (the study's); "widest": its outermost points on either side (a
            scanner's side waist, as Size Stream's).
    """

    range_margin_mm: float = param(40.0, ge=0.0, le=300.0)
    profile_above_axilla_mm: float = param(40.0, ge=-300.0, le=300.0)
    height_fraction: tuple[float, float] = span((0.52, 0.70), ge=0.0, le=1.0)
    profile_floor_fraction: float = param(0.45, ge=0.0, le=1.0)
    midline_x_mm: float = param(0.0, ge=-100.0, le=100.0)
    recess: str = param("back_plane", choices=("back_plane", "minimum"))
    back_plane_min_cos: float = param(0.5, ge=0.0, lt=1.0)
    min_sections: int = param(8, ge=4, le=200)
    profile_outlier_mm: float = param(20.0, gt=0.0, le=1000.0)
    profile_median_sections: int = param(31, ge=3, le=201)
    side_points: str = param("half_depth", choices=("half_depth", "widest"))


@dataclass(frozen=True)
class BustParams(Params, group="bust"):
    """Bust point (Table 1, 13).

    Attributes:
        contour_angle_deg: the contour planes are turned this far outward from
            the coronal plane, deg (study: 35).
        range_below_axilla_mm: (from, to) depth below the temporary axilla searched, mm
            (a negative from: above it; the bust point stays medial of the armpit).
        height_fraction: (from, to) fractions of stature the search keeps
            within as well.  A maximum at the band's lower end is taken only
            where no section inside the band is a local maximum.
    """

    contour_angle_deg: float = param(35.0, ge=0.0, le=90.0)
    range_below_axilla_mm: tuple[float, float] = span((-100.0, 200.0), ge=-200.0, le=600.0)
    height_fraction: tuple[float, float] = span((0.64, 0.80), ge=0.0, le=1.0)


@dataclass(frozen=True)
class BackParams(Params, group="back"):
    """Scapular and back protrusion points (Table 1, 14-15).

    Attributes:
        region_margin_mm: the back line is cut from the scan between this far
            below M2 and this far above M1, mm.
    """

    region_margin_mm: float = param(80.0, ge=0.0, le=400.0)


@dataclass(frozen=True)
class ShapeParams(Params, group="shape", relations=(
        ("bmi_thin", "<=", "bmi_obese"), ("neck_slope_forward", "<=", "neck_slope_backward"),
        ("shoulder_raised_deg", "<=", "shoulder_sloped_deg"),
        ("upper_body_forward_deg", "<=", "upper_body_backward_deg"))):
    """Body-shape factors and group criteria (Table 2).

    Two limits of a factor may be equal (two groups, no middle one).

    Attributes:
        density_kg_l: body density turning scan volume into mass, kg/l.
        volume_spacing_mm: spacing of the sections that integrate the volume
            below the crotch, mm (above it the landmark stack is used).
        volume_min_loop_mm, volume_min_loop_points: loops of those sections
            shorter than this (mm), or with fewer points, are left out of the volume.
        back_length_margin_mm: margin of the sagittal section that measures
            the centre back length, beyond back neck and back waist, mm.
        back_profile_inset_mm: that section's plane passes through a point this
            far in front of the back (inside the body), mm.
        bmi_thin, bmi_obese: BMI < thin is "thin", >= obese is "obese", kg/m^2 (WHO).
        neck_slope_forward, neck_slope_backward: neck slope (deg per cm of
            centre back length) <= forward is "forward", >= backward is "backward".
        shoulder_raised_deg, shoulder_sloped_deg: shoulder slope <= raised is
            "raised", >= sloped is "sloped", deg.
        upper_body_forward_deg, upper_body_backward_deg: upper-body slope
            <= forward is "forward", >= backward is "backward", deg.
        arms_close_mm: an arm gap (the median gap between arm and torso below
            the armpit; not a study factor) at or below this is "close", else "apart", mm.
    """

    density_kg_l: float = param(1.01, ge=0.5, le=1.5)
    volume_spacing_mm: float = param(5.0, ge=0.5, le=50.0)
    volume_min_loop_mm: float = param(5.0, ge=0.0, le=1000.0)
    volume_min_loop_points: int = param(4, ge=3, le=1000)
    back_length_margin_mm: float = param(60.0, ge=0.0, le=300.0)
    back_profile_inset_mm: float = param(60.0, ge=0.0, le=300.0)
    bmi_thin: float = param(18.5, ge=10.0, le=60.0)
    bmi_obese: float = param(25.0, ge=10.0, le=60.0)
    neck_slope_forward: float = param(0.70, ge=-10.0, le=10.0)
    neck_slope_backward: float = param(0.89, ge=-10.0, le=10.0)
    shoulder_raised_deg: float = param(21.5, ge=-90.0, le=90.0)
    shoulder_sloped_deg: float = param(26.0, ge=-90.0, le=90.0)
    upper_body_forward_deg: float = param(9.5, ge=-90.0, le=90.0)
    upper_body_backward_deg: float = param(13.6, ge=-90.0, le=90.0)
    arms_close_mm: float = param(5.0, ge=0.0, le=200.0)


@dataclass(frozen=True)
class ConfidenceParams(Params, group="confidence"):
    """How landmark confidence is reported.

    Attributes:
        flat_tolerance_mm: a landmark's height range spans the heights where
            its criterion (hollow depth, prominence) is within this of the optimum, mm.
    """

    flat_tolerance_mm: float = param(1.0, gt=0.0, le=50.0)


@dataclass(frozen=True)
class CorrectionParams(Params, group="correction", relations=(("onto_surface_min_mm", "<", "onto_surface_max_mm"),)):
    """Where corrected points are put.

    Attributes:
        onto_surface: a corrected point is moved horizontally onto the surface
            at its corrected height (its height kept); a parameter rule's point
            always, an offset's only when the offset left it in the air.
            False: corrected points stay where the corrections put them.
        onto_surface_max_mm: ...but a point farther than this from the surface
            stays, with a warning, mm.
        onto_surface_min_mm: a point nearer the surface than this is on it, mm.
    """

    onto_surface: bool = param(True)
    onto_surface_max_mm: float = param(60.0, gt=0.0, le=500.0)
    onto_surface_min_mm: float = param(1.0, ge=0.0, le=100.0)


@dataclass(frozen=True)
class CheckParams(Params, group="checks"):
    """Plausibility checks of the result (:mod:`landmarks.plausibility`).

    Attributes:
        enabled: run the checks (False: no check warnings, no body-level error).
        order_slack_mm: a point may lie this far above the point it should lie
            above before it is out of order, mm.
        symmetry_max_mm: left and right side neck, shoulder, axilla, bust and
            side waist points further apart in height than this warn, mm.
        derived_symmetry_max_mm: the same for the axilla folds, mid-axilla,
            scapular and back protrusion points, mm.
        surface_max_mm: a point further than this from the scan's surface
            warns (the armpit's crease, inside by definition, excepted), mm.
        surface_radius_mm: the neighbourhood searched for the surface and in
            which the missing surface is measured, mm.
        max_missing_fraction: more than this share of the surface missing
            within ``surface_radius_mm`` of a point (a scanner hole) warns.
        max_arm_abduction_deg: an arm raised further than this from hanging
            down is a body warning (a T-pose), degrees.
        arm_lateral_mm: the arm's angle is read from the shoulder point to the
            farthest vertex lying more than this outside it (the fingertips), mm.
        back_neck_fraction: (from, to) fraction of stature the back neck
            point's height lies in on adult bodies; outside it warns.
        front_neck_fraction: the same for the front neck point.
        side_neck_fraction: the same for the side neck points.
        shoulder_fraction: the same for the shoulder points.
        axilla_fraction: the same for the axillae.
        axilla_fold_fraction: the same for the front and back axilla folds.
        mid_axilla_fraction: the same for the mid-axilla and scapular points.
        back_protrusion_fraction: the same for the back protrusion points.
        bust_fraction: the same for the bust points.
        waist_fraction: the same for the four waist points.
    """

    enabled: bool = param(True)
    order_slack_mm: float = param(10.0, ge=0.0, le=500.0)
    symmetry_max_mm: float = param(60.0, gt=0.0, le=1000.0)
    derived_symmetry_max_mm: float = param(110.0, gt=0.0, le=1000.0)
    surface_max_mm: float = param(10.0, gt=0.0, le=500.0)
    surface_radius_mm: float = param(25.0, gt=0.0, le=500.0)
    max_missing_fraction: float = param(0.35, ge=0.0, le=1.0)
    max_arm_abduction_deg: float = param(60.0, ge=0.0, le=180.0)
    arm_lateral_mm: float = param(30.0, ge=0.0, le=500.0)
    back_neck_fraction: tuple[float, float] = span((0.79, 0.90), ge=0.0, le=1.0)
    front_neck_fraction: tuple[float, float] = span((0.76, 0.87), ge=0.0, le=1.0)
    side_neck_fraction: tuple[float, float] = span((0.79, 0.90), ge=0.0, le=1.0)
    shoulder_fraction: tuple[float, float] = span((0.75, 0.87), ge=0.0, le=1.0)
    axilla_fraction: tuple[float, float] = span((0.69, 0.81), ge=0.0, le=1.0)
    axilla_fold_fraction: tuple[float, float] = span((0.65, 0.82), ge=0.0, le=1.0)
    mid_axilla_fraction: tuple[float, float] = span((0.70, 0.84), ge=0.0, le=1.0)
    back_protrusion_fraction: tuple[float, float] = span((0.60, 0.82), ge=0.0, le=1.0)
    bust_fraction: tuple[float, float] = span((0.64, 0.78), ge=0.0, le=1.0)
    waist_fraction: tuple[float, float] = span((0.53, 0.68), ge=0.0, le=1.0)


@dataclass(frozen=True)
class LandmarkParams:
    """All parameters of the landmark method."""

    stack: StackParams = field(default_factory=StackParams)
    neck: NeckParams = field(default_factory=NeckParams)
    armscye: ArmscyeParams = field(default_factory=ArmscyeParams)
    waist: WaistParams = field(default_factory=WaistParams)
    bust: BustParams = field(default_factory=BustParams)
    back: BackParams = field(default_factory=BackParams)
    shape: ShapeParams = field(default_factory=ShapeParams)
    measure: MeasureParams = field(default_factory=MeasureParams)
    confidence: ConfidenceParams = field(default_factory=ConfidenceParams)
    correction: CorrectionParams = field(default_factory=CorrectionParams)
    checks: CheckParams = field(default_factory=CheckParams)

    def to_dict(self) -> dict:
        """Nested plain dict (tuples as lists)."""
        return dataclasses.asdict(self)

    def to_toml(self) -> str:
        """The parameters as a TOML file that :meth:`from_toml` reads back, one
        comment line per parameter (its meaning and range)."""
        return params_toml({f.name: getattr(self, f.name) for f in fields(self)},
                           "scanblock landmark parameters (defaults follow the study; why: docs/parameters.md)")

    def with_overrides(self, values: dict) -> "LandmarkParams":
        """A copy with ``{"group": {"name": value}}`` or ``{"group.name": value}`` applied.

        Each changed group is constructed once with all its changes, so its
        range checks (:mod:`surfacing.params`) run on them together.

        Raises:
            ParameterError: an unknown group or name, a value of the wrong kind
                or out of its range.
        """
        flat: dict[str, object] = {}
        for k, v in values.items():
            if isinstance(v, dict):
                for k2, v2 in v.items():
                    flat[f"{k}.{k2}"] = v2
            else:
                flat[k] = v
        groups = {f.name: getattr(self, f.name) for f in fields(self)}
        changes: dict[str, dict[str, object]] = {}
        for key, val in flat.items():
            if "." not in key:
                raise ParameterError(f"parameter {key!r} must be written group.name")
            g, name = key.split(".", 1)
            if g not in groups:
                raise ParameterError(f"unknown parameter group {g!r} (one of {', '.join(groups)})")
            cur = groups[g]
            if name not in {f.name for f in fields(cur)}:
                raise ParameterError(f"unknown parameter {key!r}")
            changes.setdefault(g, {})[name] = coerce(getattr(cur, name), val, key)
        # each group validated once, with all its changes (limits that must stay
        # ordered can be moved together in any order)
        for g, kw in changes.items():
            groups[g] = replace(groups[g], **kw)
        return LandmarkParams(**groups)

    @classmethod
    def from_toml(cls, path: str | Path) -> "LandmarkParams":
        """Defaults overridden by a TOML file of ``[group] name = value`` tables."""
        p = Path(path)
        if not p.is_file():
            raise ParameterError(f"{p}: no such configuration file")
        try:
            data = tomllib.loads(p.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise ParameterError(f"{p}: not a valid TOML file ({exc})") from exc
        return cls().with_overrides(data)
