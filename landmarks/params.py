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
from .params_upper import ArmscyeParams, NeckParams  # noqa: F401 (re-exported)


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
        if self.min_sections < 4:  # the back centre profile is a cubic B-spline
            raise ParameterError(f"waist.min_sections must be at least 4, got {self.min_sections}")
        if self.range_margin_mm < 0:
            raise ParameterError(f"waist.range_margin_mm must be 0 or more, got {self.range_margin_mm}")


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
        arms_close_mm: an arm gap (not a study factor: the median gap between
            arm and torso below the armpit, mean of the sides measured) at or below
            this is "close", else "apart".  Arms held close to the body move
            the armpit points; a calibration can learn that per group.  On the
            test bodies arms apart give 6-27 mm (one with sloped shoulders and
            a high BMI 3.7), arms touching 2.6-3.5 (a thin body 7.7).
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
    arms_close_mm: float = 5.0

    def __post_init__(self) -> None:
        if self.arms_close_mm < 0:
            raise ParameterError("shape.arms_close_mm must be 0 or more")
        if not self.density_kg_l > 0:
            raise ParameterError(f"shape.density_kg_l must be positive, got {self.density_kg_l}")
        for lo, hi in (("bmi_thin", "bmi_obese"), ("neck_slope_forward", "neck_slope_backward"),
                       ("shoulder_raised_deg", "shoulder_sloped_deg"),
                       ("upper_body_forward_deg", "upper_body_backward_deg")):
            if not getattr(self, lo) <= getattr(self, hi):  # equal: two groups, no middle one
                raise ParameterError(f"shape.{lo} must not exceed shape.{hi}, got {getattr(self, lo)} and "
                                     f"{getattr(self, hi)}")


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
class CorrectionParams:
    """Where corrected points are put.

    Attributes:
        onto_surface: a corrected point is moved horizontally onto the
            surface at its corrected height: the nearest point of the
            horizontal section there.  Heights are kept.  A parameter rule sets
            a point's height (across the body it stays where the method found
            it), and the point always goes onto the surface; an offset's point
            only when the offset left it in the air (one moved inside the body
            stays: the study's axilla offsets lift the axilla into the
            armpit).  False: corrected points stay where the corrections put
            them.
        onto_surface_max_mm: ...but a point farther than this from the surface
            stays, with a warning.
        onto_surface_min_mm: a point nearer the surface than this is on it.
    """

    onto_surface: bool = True
    onto_surface_max_mm: float = 60.0
    onto_surface_min_mm: float = 1.0

    def __post_init__(self) -> None:
        if not 0 <= self.onto_surface_min_mm < self.onto_surface_max_mm:
            raise ParameterError("correction.onto_surface_min_mm and _max_mm must satisfy 0 <= min < max, got "
                                 f"{self.onto_surface_min_mm} and {self.onto_surface_max_mm}")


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
