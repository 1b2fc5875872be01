"""Parameters of the neck and armscye steps (Table 1, points 1-9): the two
largest groups of :class:`landmarks.params.LandmarkParams`, which re-exports them."""

from __future__ import annotations

from dataclasses import dataclass

from surfacing import ParameterError


def _check_span(name: str, span: tuple[float, float], top: float = float("inf"), top_name: str = "") -> None:
    """A (from, to) depth span must have 0 <= from < to (<= ``top``)."""
    if not 0 <= span[0] < span[1] <= top:
        raise ParameterError(f"{name} must be (from, to) with 0 <= from < to" + (f" <= {top_name}" if top_name else ""))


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
            (deepest inside its convex hull) is the front neck point.  The depth
            is measured from the hull chord down to the window's end, so the end
            moves the point: on the anny test bodies a window to 150 mm puts it
            at a steady offset per BMI group (SD 0.5-1.9 mm for thin and normal
            bodies, which calibration removes), one to 110 mm scatters the thin
            bodies (SD 8 mm).
        min_recess_mm: a hollow shallower than this is no front neck point.
        front_max_rise_mm: the hull point may lie at most this far above the
            most posterior point of the window (the study's literal "innermost
            point").  Higher, the hull chord runs from a neck leaning forward
            over the chest down to the breast and its deepest point slides up
            the neck; the most posterior point is used instead.  On the anny
            test bodies this is what the two heavy bodies leaning forward need
            (hull 45 mm above the most posterior point, +13 to +18 mm against
            the reference, other heavy bodies -31); any value from 5 to 40 mm
            gives the same points there.
        front_posterior_recess_mm: ... and only where the profile comes
            forward by at least this much above and below that most posterior
            point within the window (there 8-10 mm: the chest below, the
            forward neck above).  A profile that only starts to come forward
            near the window's end keeps the hull's hollow.
        profile_region_mm: (below, above) the step-2 front point, the part of
            the scan the sagittal profile is cut from.
        profile_bin_mm: the front profile is the part of the sagittal loop in
            front of its mid depth, taken per height band of this width (wider
            than the profile's ~0.3 mm sample spacing, so each band holds both
            the front and the back of the loop).
        neck_line_region_mm: margin below the front and above the back neck
            point of the part of the scan the front half of the neck line is cut from.
        neck_line_side_margin_mm: the front half's points that go into the
            halves' best-fit plane (the neck line's last candidate plane) lie
            at most this much further from the neck's centre plane than the
            temporary side points (the tilted plane runs on over the shoulders
            of thin and heavy bodies).
        neck_line_margin_mm, neck_line_reach_factor: the neck line (the
            section of the scan by a plane through the neck points) is cut from
            the scan within this many times their largest distance from the
            plane's origin of its vertical axis, and in a slab holding the
            plane across that cylinder plus this margin.
        neck_line_girth_range: ... and kept only if it is a closed loop whose
            girth is within this range of the minimum neck girth (else the next
            candidate plane; no neck line where none is: on the 50 test scans
            47 have one, at 1.14-1.48 times the minimum girth).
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
    front_window_mm: tuple[float, float] = (10.0, 150.0)
    min_recess_mm: float = 1.0
    front_max_rise_mm: float = 20.0
    front_posterior_recess_mm: float = 5.0
    profile_region_mm: tuple[float, float] = (250.0, 150.0)
    profile_bin_mm: float = 2.0
    neck_line_region_mm: float = 150.0
    neck_line_side_margin_mm: float = 20.0
    neck_line_margin_mm: float = 30.0
    neck_line_reach_factor: float = 1.6
    neck_line_girth_range: tuple[float, float] = (1.0, 1.6)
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
        if self.profile_bin_mm <= 0:
            raise ParameterError("neck.profile_bin_mm must be positive")
        rng = tuple(self.neck_line_girth_range)
        if not (len(rng) == 2 and 0 < rng[0] < rng[1] and self.neck_line_reach_factor > 0
                and self.neck_line_margin_mm >= 0 and self.neck_line_side_margin_mm >= 0):
            raise ParameterError("neck.neck_line_girth_range must be (low, high) with 0 < low < high, "
                                 "neck_line_reach_factor positive, neck_line_margin_mm and "
                                 "neck_line_side_margin_mm 0 or more")
        if self.front_max_rise_mm < 0 or self.front_posterior_recess_mm < 0:
            raise ParameterError("neck.front_max_rise_mm and neck.front_posterior_recess_mm must be 0 or more")
        _check_span("neck.front_window_mm", self.front_window_mm, self.profile_region_mm[0], "profile_region_mm[0]")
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
        fold_back_line_upright_slope: the dy/dz of that part of the centre back
            read as no lean (there, just below the shoulder blades, the back
            runs backward going up).  Not the upright bodies' own slope (0.16
            on the test bodies, below) but the constant that centres the back
            folds of the generated test bodies: +0.8 and +0.4 mm on the 50
            scans at 0.21.
        fold_back_line_span_mm: (from, to) depth below the axilla of the stack
            sections whose back-most points near the centre line give that slope.
            Close below the armpit it follows the lean of the upper back, which
            the armscye leans with: on the 35 clean test bodies the slope over
            50-200 mm is 0.07 / 0.16 / 0.25 leaning forward / upright / leaning
            back (SD 0.01-0.04), over 100-300 mm (the lower back) -0.19 / -0.16
            / -0.11 (SD 0.04-0.06).  Calibrated without the body under test,
            the back folds of the bodies leaning forward went from -3.9 and
            -4.1 mm to within +-4 mm, and no group's mean difference of any
            point lies outside +-4 mm any more.
        fold_back_line_half_width_mm: those points lie within this distance of
            the mid-sagittal plane (not an arm's back where the arms touch).
        fold_back_line_min_sections: fewer such sections give no slope (the
            back fold is then measured in world y).
        armscye_below_mm, armscye_above_mm: the armscye section is cut from
            this far below the temporary axilla to this far above the shoulder.
        axilla_medial_mm: the axilla is the lowest armscye point at most this
            far medial of the temporary axilla.
        axilla_below_temporary_mm: ... and at most this far below it (three
            steps of the 2 mm stack: the temporary axilla is the highest
            section holding the arm apart, so the armpit's apex lies within a
            step above it and the armscye's lowest point near it; a minimum
            further down is a noise dip or a scanner hole on the torso side).  On the 50 test
            scans 6 mm rather than 12 takes the axilla height SD from 4.0 to
            3.0 mm (clean scans 2.6 -> 1.9, noisy and holed 5.9 -> 4.7).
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
        shoulder_abduction_span_mm: (from, to) depth below the temporary axilla
            of the stack sections whose arm loop centroids give the arm's angle.
        shoulder_abduction_min_sections: fewer arm loops than this in that
            span give no angle (the study's fixed offsets are used).
        shoulder_reference_abduction_deg: the arm angle at which the shoulder
            sections lie at ``shoulder_offsets_mm`` (the test bodies' A pose).
        shoulder_abduction_limits_deg: the measured angle is clamped to this
            range (the rule is not extrapolated to a T pose).
        shoulder_adduction_shift_mm_per_deg: the sections move this much
            further out per degree the arm hangs closer to the body than the
            reference angle, and in per degree it is held further out (0: the
            study's fixed offsets).  On the 35 generated test bodies the
            shoulder reference lies 57.4 - 0.68 x angle mm lateral of the
            temporary axilla (SD 2.1 mm about that line, 4.9 mm about a fixed
            40 mm): set on those bodies, so their accuracy figures are in-sample.
        axilla_hole_check_mm, axilla_hole_reach_mm: a torso loop bridged
            across a scanner hole within ``axilla_hole_reach_mm`` (horizontally)
            of the temporary axilla, in the stack sections within
            ``axilla_hole_check_mm`` of its height, warns that the armpit lies in
            a hole (the temporary axilla, and so the axilla, may then be off:
            15 mm low on a holed test scan).  Meshes only: the loops of a point
            cloud are never flagged as bridged.
        axilla_hole_bridge_spacings: a span of a bridged loop longer than this
            many times its median point spacing is a straight bridge across
            the hole (plain mesh edges reach about 4.5 spacings on the samples).
        arm_gap_span_mm: (from, to) depth below the temporary axilla of the
            stack sections whose arm-to-torso gaps give the body's arm gap
            (a shape factor, :attr:`landmarks.ShapeFactors.arm_gap_mm`).
    """

    search_range: tuple[float, float] = (0.62, 0.85)
    shoulder_offsets_mm: tuple[float, ...] = (30.0, 40.0, 50.0)
    fold_step_mm: float = 2.0
    fold_threshold_mm: float = 0.8
    fold_min_rise_mm: float = 10.0
    fold_mode: str = "ends"
    fold_confirm_steps: int = 2
    fold_back_reference: str = "back_line"
    fold_back_line_upright_slope: float = 0.21
    fold_back_line_span_mm: tuple[float, float] = (50.0, 200.0)
    fold_back_line_half_width_mm: float = 50.0
    fold_back_line_min_sections: int = 3
    crease_radius_mm: float = 40.0
    armscye_below_mm: float = 40.0
    axilla_medial_mm: float = 8.0
    axilla_below_temporary_mm: float = 6.0
    min_arm_area_mm2: float = 500.0
    shoulder_region_below_mm: float = 200.0
    shoulder_reach_mm: float = 150.0
    fallback_axilla_fraction: float = 0.75
    armscye_above_mm: float = 60.0
    crease_min_x_mm: float = 60.0
    coronal_margin_mm: float = 100.0
    shoulder_plane_rise_mm: float = 40.0
    shoulder_abduction_span_mm: tuple[float, float] = (40.0, 140.0)
    shoulder_abduction_min_sections: int = 3
    shoulder_reference_abduction_deg: float = 25.0
    shoulder_abduction_limits_deg: tuple[float, float] = (0.0, 45.0)
    shoulder_adduction_shift_mm_per_deg: float = 0.68
    axilla_hole_check_mm: float = 10.0
    axilla_hole_reach_mm: float = 40.0
    axilla_hole_bridge_spacings: float = 5.0
    arm_gap_span_mm: tuple[float, float] = (20.0, 80.0)

    def __post_init__(self) -> None:
        if self.fold_mode not in ("width", "ends"):
            raise ParameterError("armscye.fold_mode must be 'width' or 'ends'")
        if self.fold_back_reference not in ("vertical", "back_line"):
            raise ParameterError("armscye.fold_back_reference must be 'vertical' or 'back_line'")
        _check_span("armscye.fold_back_line_span_mm", self.fold_back_line_span_mm)
        if self.fold_back_line_half_width_mm <= 0:
            raise ParameterError("armscye.fold_back_line_half_width_mm must be positive")
        if self.fold_confirm_steps < 1:
            raise ParameterError("armscye.fold_confirm_steps must be at least 1")
        if self.fold_back_line_min_sections < 2:
            raise ParameterError("armscye.fold_back_line_min_sections must be at least 2")
        _check_span("armscye.shoulder_abduction_span_mm", self.shoulder_abduction_span_mm)
        _check_span("armscye.arm_gap_span_mm", self.arm_gap_span_mm)
        if not (self.axilla_hole_check_mm >= 0 and self.axilla_hole_reach_mm > 0
                and self.axilla_hole_bridge_spacings > 1):
            raise ParameterError("armscye.axilla_hole_check_mm must be 0 or more, axilla_hole_reach_mm positive "
                                 "and axilla_hole_bridge_spacings above 1")
        if not 0 <= self.axilla_below_temporary_mm < self.armscye_below_mm:
            raise ParameterError("armscye.axilla_below_temporary_mm must be 0 or more and less than armscye_below_mm")
        lo, hi = self.shoulder_abduction_limits_deg
        if not -90.0 < lo <= self.shoulder_reference_abduction_deg <= hi < 90.0:
            raise ParameterError("armscye.shoulder_abduction_limits_deg must be (low, high) within (-90, 90) "
                                 "around shoulder_reference_abduction_deg")
        if self.shoulder_adduction_shift_mm_per_deg < 0 or self.shoulder_abduction_min_sections < 2:
            raise ParameterError("armscye.shoulder_adduction_shift_mm_per_deg must be >= 0 and "
                                 "shoulder_abduction_min_sections >= 2")
