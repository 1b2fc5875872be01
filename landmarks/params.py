"""Every number of the landmark method, named, documented and overridable.

Defaults follow the study (Table 1 and the numbered steps under Results); a
user tunes them as the Grasshopper sliders were tuned, from a TOML file
(``--config FILE``) or one by one (``--set neck.tilt_max_deg=25``).
"""

from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

from surfacing import ParameterError

from .paramfile import coerce, field_docs, parse_assignments, toml_value  # noqa: F401 (parse_assignments re-exported)


@dataclass(frozen=True)
class StackParams:
    """The horizontal stack every finder reads (crotch to head top).

    Attributes:
        spacing_mm: distance between sections (study: 2 mm for the neck and
            waist searches).
    """

    spacing_mm: float = 2.0

    def __post_init__(self) -> None:
        if not self.spacing_mm > 0:
            raise ParameterError(f"stack.spacing_mm must be positive, got {self.spacing_mm}")


@dataclass(frozen=True)
class NeckParams:
    """Neck points (study: neck steps 1-6).

    Attributes:
        search_from_top_mm: the minimum-girth horizontal section is sought
            this far below the top of the head (study: 150-350 mm).
        tilt_step_deg: forward tilt added per tilted section (study: 1 deg).
        tilt_max_deg: largest forward tilt tried.
        girth_deviation: the back neck point lies on the lowest horizontal
            section whose girth exceeds the minimum neck girth by less than
            this fraction (study: 9 %; the thin group's 11 % is a correction).
        deviation_reference: "tilted" measures the deviation from the minimum
            neck circumference (the study's blue line); "horizontal" from the
            minimum horizontal section (on the anny test bodies this puts the
            back neck point 9 mm lower, closer to the cervicale).
        deviation_search_mm: how far below the minimum section that is sought.
        front_window_mm: (from, to) depth below the front point of the minimum
            neck girth: the window of the sagittal profile whose innermost point
            (deepest inside its convex hull) is the front neck point.
        min_recess_mm: a hollow shallower than this is no front neck point.
        profile_region_mm: (below, above) the step-2 front point, the part of
            the scan the sagittal profile is cut from.
        neck_line_region_mm: margin below the front and above the back neck
            point of the part of the scan the front half of the neck line is cut from.
        front_recess: "hull": the deepest point inside the profile's convex
            hull; "local_max": the most posterior local maximum of y (the
            literal "innermost point"), the hull where there is none.
        region_radius_factor: the tilted sections cut only the scan within this
            many neck radii of the neck axis (a speed-up; a section leaving the
            region is bridged and rejected by its girth).
        refine_sections: the minimum is first located on the raw loops; this
            many sections on either side of it are fitted to decide.
        min_tilted_fraction: a tilted section shorter than this fraction of the
            horizontal minimum is a stray loop, not the neck.
        tilt_region_margin_mm: the part of the scan the tilted sections are cut
            from reaches this much below the lowest tilted plane.
        temporary_side: the step-3 section's "left and right points" (the
            temporary side neck points, where the neck line's halves meet):
            "extreme" along +-x, or "mid_depth", where the section crosses the
            coronal plane through its centroid.
    """

    search_from_top_mm: tuple[float, float] = (150.0, 350.0)
    tilt_step_deg: float = 1.0
    tilt_max_deg: float = 30.0
    girth_deviation: float = 0.09
    deviation_reference: str = "tilted"
    deviation_search_mm: float = 120.0
    front_window_mm: tuple[float, float] = (10.0, 110.0)
    min_recess_mm: float = 1.0
    profile_region_mm: tuple[float, float] = (250.0, 150.0)
    neck_line_region_mm: float = 150.0
    front_recess: str = "hull"
    region_radius_factor: float = 2.0
    tilt_region_margin_mm: float = 10.0
    refine_sections: int = 5
    min_tilted_fraction: float = 0.5
    temporary_side: str = "extreme"

    def __post_init__(self) -> None:
        if self.front_recess not in ("hull", "local_max"):
            raise ParameterError("neck.front_recess must be 'hull' or 'local_max'")
        if self.temporary_side not in ("extreme", "mid_depth"):
            raise ParameterError("neck.temporary_side must be 'extreme' or 'mid_depth'")
        if self.deviation_reference not in ("tilted", "horizontal"):
            raise ParameterError("neck.deviation_reference must be 'tilted' or 'horizontal'")
        if not 0 < self.tilt_step_deg <= self.tilt_max_deg:
            raise ParameterError("neck.tilt_step_deg must be positive and at most tilt_max_deg")


@dataclass(frozen=True)
class ArmscyeParams:
    """Shoulder, axilla, axilla folds and mid-axilla points (Table 1, 4-9).

    Attributes:
        search_range: fractions of stature searched for the temporary axilla
            (the highest section in which the arm is a loop of its own).
        shoulder_offsets_mm: lateral offsets, from the temporary axilla, of the
            sagittal sections whose highest points are averaged into the
            shoulder point (study: 3 closed curves of the shoulder area).
        fold_step_mm: spacing of the transverse lines across the armscye curve
            from the axilla upward.
        fold_threshold_mm: the axilla folds are at the first line whose width
            grows by less than this over the previous one (study: 0.8).
        fold_min_rise_mm: the fold search starts this far above the axilla.
        fold_mode: "ends" (default): each end of the transverse lines is
            followed on its own, and a fold is where that end moves (forward or
            backward) by less than half the threshold from one line to the next,
            so the front fold may lie lower than the back one, as on bodies;
            "width": both folds are the ends of the first line whose width grows
            by less than ``fold_threshold_mm`` (the study's single line; on the
            test bodies the front fold 11 mm high and the back one 5 mm low).
        fold_confirm_steps: the growth must stay below the threshold on this
            many consecutive lines (a dent or a scanner hole just above the
            armpit must not stop the search).
        fold_back_reference: "back_line" (default, "ends" mode): the back
            end's growth is measured relative to the lean of the centre back,
            its slope between ``fold_back_line_span_mm`` below the axilla less
            that of an upright body, so a body leaning forward or backward is
            measured as if it stood upright; "vertical": in world y, as the
            study's horizontal lines do (on the test bodies that puts the back
            fold 7.5 mm low on bodies leaning forward, 4 mm high leaning back).
        fold_back_line_upright_slope: dy/dz of that part of the centre back on
            an upright body (it slopes forward going up: -0.13, about 7 deg,
            the value that centres the back folds of the generated test bodies).
        fold_back_line_span_mm: (from, to) depth below the axilla of the stack
            sections whose back-most points near the centre line give that slope.
        fold_back_line_half_width_mm: those points lie within this distance of
            the mid-sagittal plane (not an arm's back where the arms touch).
        armscye_below_mm, armscye_above_mm: the armscye section is cut from
            this far below the temporary axilla to this far above the shoulder.
        axilla_medial_mm: the axilla is the lowest armscye point at most this
            far medial of the temporary axilla.
        axilla_below_temporary_mm: ... and at most this far below it.
        min_arm_area_mm2: smaller arm loops (fingers, noise) are ignored when
            the arm is looked for as a loop of its own.
        shoulder_region_below_mm: the shoulder sections are cut from the scan
            above this depth below the temporary axilla...
        shoulder_reach_mm: ...and their loop is one whose centre lies within
            this distance front-to-back of the temporary axilla.
        fallback_axilla_fraction: the waist and bust searches take the axilla
            level as this fraction of stature when no armpit is found.
        crease_radius_mm: when the arm touches the torso, the armpit is the
            highest point of the coronal outline curving concavely tighter
            than this radius...
        crease_min_x_mm: ...at least this far from the mid-sagittal plane.
        coronal_margin_mm: the coronal outline is cut from the scan this far
            below and above the search range.
        shoulder_plane_rise_mm: the sagittal shoulder sections pass through a
            point this far above the temporary axilla.
    """

    search_range: tuple[float, float] = (0.62, 0.85)
    shoulder_offsets_mm: tuple[float, ...] = (30.0, 40.0, 50.0)
    fold_step_mm: float = 2.0
    fold_threshold_mm: float = 0.8
    fold_min_rise_mm: float = 10.0
    fold_mode: str = "ends"
    fold_confirm_steps: int = 2
    fold_back_reference: str = "back_line"
    fold_back_line_upright_slope: float = -0.13
    fold_back_line_span_mm: tuple[float, float] = (100.0, 300.0)
    fold_back_line_half_width_mm: float = 50.0
    crease_radius_mm: float = 40.0
    armscye_below_mm: float = 40.0
    axilla_medial_mm: float = 8.0
    axilla_below_temporary_mm: float = 12.0
    min_arm_area_mm2: float = 500.0
    shoulder_region_below_mm: float = 200.0
    shoulder_reach_mm: float = 150.0
    fallback_axilla_fraction: float = 0.75
    armscye_above_mm: float = 60.0
    crease_min_x_mm: float = 60.0
    coronal_margin_mm: float = 100.0
    shoulder_plane_rise_mm: float = 40.0

    def __post_init__(self) -> None:
        if self.fold_mode not in ("width", "ends"):
            raise ParameterError("armscye.fold_mode must be 'width' or 'ends'")
        if self.fold_back_reference not in ("vertical", "back_line"):
            raise ParameterError("armscye.fold_back_reference must be 'vertical' or 'back_line'")
        lo, hi = self.fold_back_line_span_mm
        if not 0 <= lo < hi:
            raise ParameterError("armscye.fold_back_line_span_mm must be (from, to) with 0 <= from < to")
        if self.fold_back_line_half_width_mm <= 0:
            raise ParameterError("armscye.fold_back_line_half_width_mm must be positive")
        if self.fold_confirm_steps < 1:
            raise ParameterError("armscye.fold_confirm_steps must be at least 1")


@dataclass(frozen=True)
class WaistParams:
    """Waist points (Table 1, 10-12).

    Attributes:
        range_margin_mm: the search stops this far short of axilla and crotch.
        midline_x_mm: the back and front centre points are read where the
            section crosses the mid-sagittal plane x = this.
        recess: "back_plane": the back waist is the deepest point below the
            plane resting on buttocks and shoulder blades; "minimum": the
            least posterior point of the back centre profile.
        back_plane_min_cos: hull edges whose outward normal points backward
            by more than this cosine can be the back plane.
        min_sections: fewer waist sections crossing the mid-sagittal plane
            than this and the waist is missing.
    """

    range_margin_mm: float = 40.0
    midline_x_mm: float = 0.0
    recess: str = "back_plane"
    back_plane_min_cos: float = 0.5
    min_sections: int = 8

    def __post_init__(self) -> None:
        if self.recess not in ("back_plane", "minimum"):
            raise ParameterError("waist.recess must be 'back_plane' or 'minimum'")


@dataclass(frozen=True)
class BustParams:
    """Bust point (Table 1, 13).

    Attributes:
        contour_angle_deg: the contour planes are turned this far outward from
            the coronal plane (study: 35 deg).
        range_below_axilla_mm: (from, to) depth below the temporary axilla searched.
    """

    contour_angle_deg: float = 35.0
    range_below_axilla_mm: tuple[float, float] = (20.0, 200.0)


@dataclass(frozen=True)
class BackParams:
    """Scapular and back protrusion points (Table 1, 14-15).

    Attributes:
        region_margin_mm: the back line is cut from the scan between this far
            below M2 and this far above M1.
    """

    region_margin_mm: float = 80.0


@dataclass(frozen=True)
class ShapeParams:
    """Body-shape factors and group criteria (Table 2).

    Attributes:
        density_kg_l: body density turning scan volume into mass.
        volume_spacing_mm: spacing of the sections that integrate the volume
            below the crotch (above it the body's own 2 mm stack is used).
        volume_min_loop_mm, volume_min_loop_points: loops of those sections
            shorter than this, or with fewer points, are left out of the volume
            (the stack's loops follow the sectioning parameters).
        back_length_margin_mm: margin of the sagittal section that measures
            the centre back length, beyond back neck and back waist.
        back_profile_inset_mm: that section's plane passes through a point this
            far in front of the back (inside the body), so its loop is the torso.
        bmi_thin, bmi_obese: BMI < thin is "thin", >= obese is "obese" (WHO).
        neck_slope_forward, neck_slope_backward: neck slope <= forward is
            "forward", >= backward is "backward".
        shoulder_raised_deg, shoulder_sloped_deg: shoulder slope <= raised is
            "raised", >= sloped is "sloped".
        upper_body_forward_deg, upper_body_backward_deg: upper-body slope
            <= forward is "forward", >= backward is "backward".
    """

    density_kg_l: float = 1.01
    volume_spacing_mm: float = 5.0
    volume_min_loop_mm: float = 5.0
    volume_min_loop_points: int = 4
    back_length_margin_mm: float = 60.0
    back_profile_inset_mm: float = 60.0
    bmi_thin: float = 18.5
    bmi_obese: float = 25.0
    neck_slope_forward: float = 0.70
    neck_slope_backward: float = 0.89
    shoulder_raised_deg: float = 21.5
    shoulder_sloped_deg: float = 26.0
    upper_body_forward_deg: float = 9.5
    upper_body_backward_deg: float = 13.6


@dataclass(frozen=True)
class MeasureParams:
    """Measurements taken from the landmarks and the fitted curves.

    Attributes:
        high_bust_below_axilla_mm: the high bust (chest) girth is taken on the
            horizontal section this far below the mean axilla height.
        underbust_search_mm: (from, to) depth below the bust point where the
            underbust (inframammary) fold is sought on the vertical profile
            through the bust point.
        underbust_min_recess_mm: a hollow under the breast shallower than this
            is no fold; the underbust is then taken ``underbust_fallback_mm``
            below the bust point, with a warning.
        underbust_fallback_mm: see ``underbust_min_recess_mm``.
        underbust_profile_margin_mm: the vertical profile through the bust
            point is cut from the scan this far beyond the search range.
        hip_margin_mm: the hip (fullest girth below the waist) is sought from
            this far above the crotch to this far below the waist; a maximum
            within this margin of the crotch end is reported with a warning.
        hip_refine_sections: the fullest raw loop is found first; this many
            stack sections on either side of it are fitted to decide.
        arc_margin_mm: surface lengths are measured on sections of the scan cut
            this far below and above their end points.
        arc_max_gap_mm: an end point further than this from its section curve
            makes the surface length missing.
    """

    high_bust_below_axilla_mm: float = 15.0
    underbust_search_mm: tuple[float, float] = (20.0, 180.0)
    underbust_min_recess_mm: float = 1.0
    underbust_fallback_mm: float = 70.0
    underbust_profile_margin_mm: float = 20.0
    hip_margin_mm: float = 20.0
    hip_refine_sections: int = 5
    arc_margin_mm: float = 80.0
    arc_max_gap_mm: float = 15.0


@dataclass(frozen=True)
class ConfidenceParams:
    """How landmark confidence is reported.

    Attributes:
        flat_tolerance_mm: a landmark's height range spans the heights where
            its criterion (hollow depth, prominence) is within this of the optimum.
    """

    flat_tolerance_mm: float = 1.0

    def __post_init__(self) -> None:
        if not self.flat_tolerance_mm > 0:
            raise ParameterError(f"confidence.flat_tolerance_mm must be positive, got {self.flat_tolerance_mm}")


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

    def to_dict(self) -> dict:
        """Nested plain dict (tuples as lists)."""
        return dataclasses.asdict(self)

    def to_toml(self) -> str:
        """The parameters as a TOML file that :meth:`from_toml` reads back,
        with each field's documentation as a comment."""
        lines = ["# scanblock landmark parameters (defaults follow the study)", ""]
        for f in fields(self):
            group = getattr(self, f.name)
            lines.append(f"[{f.name}]")
            docs = field_docs(type(group))
            for g in fields(group):
                v = getattr(group, g.name)
                if g.name in docs:
                    lines.append(f"# {docs[g.name]}")
                lines.append(f"{g.name} = {toml_value(v)}")
            lines.append("")
        return "\n".join(lines)

    def with_overrides(self, values: dict) -> "LandmarkParams":
        """A copy with ``{"group": {"name": value}}`` or ``{"group.name": value}`` applied."""
        flat: dict[str, object] = {}
        for k, v in values.items():
            if isinstance(v, dict):
                for k2, v2 in v.items():
                    flat[f"{k}.{k2}"] = v2
            else:
                flat[k] = v
        groups = {f.name: getattr(self, f.name) for f in fields(self)}
        for key, val in flat.items():
            if "." not in key:
                raise ParameterError(f"parameter {key!r} must be written group.name")
            g, name = key.split(".", 1)
            if g not in groups:
                raise ParameterError(f"unknown parameter group {g!r} (one of {', '.join(groups)})")
            cur = groups[g]
            types = {f.name: f for f in fields(cur)}
            if name not in types:
                raise ParameterError(f"unknown parameter {key!r}")
            groups[g] = replace(cur, **{name: coerce(getattr(cur, name), val, key)})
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
