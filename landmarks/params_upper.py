"""Parameters of the neck and armscye steps (Table 1, points 1-9): the two
largest groups of :class:`landmarks.params.LandmarkParams`, which re-exports them.

Why each default has its value: ``docs/parameters.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

from surfacing.params import Params, param, span


@dataclass(frozen=True)
class NeckParams(Params, group="neck", relations=(("tilt_step_deg", "<=", "tilt_max_deg"),
                                                  ("front_window_mm[1]", "<=", "profile_region_mm[0]"))):
    """Neck points (study: neck steps 1-6).

    Attributes:
        search_from_top_mm: (from, to) depth below the head top where the
            minimum-girth horizontal section is sought, mm (study: 150-350).
        tilt_step_deg: forward tilt added per tilted section, deg (study: 1).
        tilt_max_deg: largest forward tilt tried, deg.
        girth_deviation: the back neck point lies on the lowest horizontal
            section whose girth exceeds the minimum neck girth by less than
            this fraction (study: 0.09; thin group 0.11).
        deviation_reference: the girth the deviation is measured from:
            "tilted", the minimum neck circumference (the study's blue line),
            or "horizontal", the minimum horizontal section.
        deviation_search_mm: how far below the minimum section that section is sought, mm.
        front_max_drop_fraction: a front neck point lower than this fraction of
            stature below the back neck point is sought again above that height.
        front_window_mm: (from, to) depth below the front point of the minimum
            neck girth of the sagittal profile window holding the front neck point, mm.
        min_recess_mm: a hollow shallower than this is no front neck point, mm.
        front_max_rise_mm: the hull point may lie at most this far above the
            window's most posterior point, else that point is taken, mm.
        front_posterior_recess_mm: ...only where the profile comes forward by
            at least this above and below that most posterior point, mm.
        profile_region_mm: (below, above) the step-2 front point, the part of
            the scan the sagittal profile is cut from, mm.
        profile_bin_mm: the front profile is the part of the sagittal loop in
            front of its mid depth, per height band of this width, mm.
        neck_line_region_mm: margin below the front and above the back neck
            point of the part of the scan the neck line's front half is cut from, mm.
        neck_line_side_margin_mm: the front half's points fitted into the
            halves' plane lie at most this much further from the neck's centre
            plane than the temporary side points, mm.
        neck_line_margin_mm: the neck line is cut from a slab holding its plane
            across the search cylinder plus this margin, mm.
        neck_line_reach_factor: radius of that cylinder, in multiples of the
            neck points' largest distance from the plane's origin.
        neck_line_girth_range: (low, high) girth of an accepted neck line, in
            multiples of the minimum neck girth.
        front_recess: "hull": the deepest point inside the profile's convex
            hull; "local_max": the most posterior local maximum of y.
        region_radius_factor: the tilted sections cut only the scan within
            this many neck radii of the neck axis.
        tilt_region_margin_mm: the scan the tilted sections are cut from
            reaches this much below the lowest tilted plane, mm.
        refine_sections: the minimum is located on the raw loops; this many
            sections on either side of it are fitted to decide.
        min_tilted_fraction: a tilted section shorter than this fraction of
            the horizontal minimum is a stray loop, not the neck.
        temporary_side: the step-3 section's left and right points: "extreme"
            along +-x, or "mid_depth" on the coronal plane through its centroid.
        side_depth_fraction: the side neck points lie on the neck line where it
            crosses the coronal plane this fraction of the depth from the front
            neck point to the back neck point (study: 0.5, half the depth).
    """

    search_from_top_mm: tuple[float, float] = span((150.0, 350.0), ge=0.0, le=1000.0)
    tilt_step_deg: float = param(1.0, gt=0.0, le=45.0)
    tilt_max_deg: float = param(30.0, gt=0.0, le=80.0)
    girth_deviation: float = param(0.09, ge=0.01, le=0.6)
    deviation_reference: str = param("tilted", choices=("tilted", "horizontal"))
    deviation_search_mm: float = param(120.0, ge=0.0, le=500.0)
    front_window_mm: tuple[float, float] = span((10.0, 150.0), ge=0.0, le=1000.0)
    front_max_drop_fraction: float = param(0.065, gt=0.0, le=0.3)
    min_recess_mm: float = param(1.0, ge=0.0, le=50.0)
    front_max_rise_mm: float = param(20.0, ge=0.0, le=1000.0)
    front_posterior_recess_mm: float = param(5.0, ge=0.0, le=100.0)
    profile_region_mm: tuple[float, float] = param((250.0, 150.0), gt=0.0, le=1000.0, length=2)
    profile_bin_mm: float = param(2.0, ge=0.1, le=50.0)
    neck_line_region_mm: float = param(150.0, ge=0.0, le=1000.0)
    neck_line_side_margin_mm: float = param(20.0, ge=0.0, le=300.0)
    neck_line_margin_mm: float = param(30.0, ge=0.0, le=300.0)
    neck_line_reach_factor: float = param(1.6, gt=0.0, le=10.0)
    neck_line_girth_range: tuple[float, float] = span((1.0, 1.6), gt=0.0, le=5.0)
    front_recess: str = param("hull", choices=("hull", "local_max"))
    region_radius_factor: float = param(2.0, ge=1.0, le=10.0)
    tilt_region_margin_mm: float = param(10.0, ge=0.0, le=200.0)
    refine_sections: int = param(5, ge=0, le=100)
    min_tilted_fraction: float = param(0.5, ge=0.0, lt=1.0)
    temporary_side: str = param("extreme", choices=("extreme", "mid_depth"))
    side_depth_fraction: float = param(0.5, ge=0.2, le=0.8)


@dataclass(frozen=True)
class ArmscyeParams(Params, group="armscye", relations=(
        ("axilla_below_temporary_mm", "<", "armscye_below_mm"),
        ("notch_reference_mm", "<", "notch_search_mm"),
        ("shoulder_abduction_limits_deg[0]", "<=", "shoulder_reference_abduction_deg"),
        ("shoulder_reference_abduction_deg", "<=", "shoulder_abduction_limits_deg[1]"))):
    """Shoulder, axilla, axilla folds and mid-axilla points (Table 1, 4-9).

    Attributes:
        search_range: (from, to) fractions of stature searched for the
            temporary axilla (the highest section holding the arm as a loop of its own).
        shoulder_mode: "ridge": the shoulder point is where the ridge line of
            sagittal sections across the shoulder bends most into the arm;
            "offsets": the mean of the highest points of the sections at
            ``shoulder_offsets_mm`` (the study's).
        shoulder_offsets_mm: lateral offsets from the temporary axilla of the
            sagittal sections whose highest points are averaged into the
            shoulder point, mm (study: 3 closed curves of the shoulder area; "offsets" mode).
        shoulder_ridge_range_mm: (from, to) lateral offsets from the temporary
            axilla of the sagittal sections whose highest points form the
            shoulder's ridge line, mm ("ridge" mode).
        shoulder_ridge_step_mm: spacing of those sections, mm.
        shoulder_ridge_smoothing: weight of the roughness penalty of the
            smoothing spline through the ridge line (scipy's
            ``make_smoothing_spline`` ``lam``, heights and offsets in mm).
        shoulder_ridge_min_points: fewer ridge points below the neck's base
            than this find no shoulder point.
        fold_step_mm: spacing of the transverse lines across the armscye curve
            from the axilla upward, mm.
        fold_threshold_mm: the axilla folds are where a line grows by less
            than this over the one below, mm (study: 0.8).
        fold_min_rise_mm: the fold search starts this far above the axilla, mm.
        fold_mode: "ends": each end of the lines is followed on its own and a
            fold is where it moves by less than half the threshold; "width":
            both folds on the first line whose width grows by less than the threshold (the study's).
        fold_confirm_steps: the growth must stay below the threshold on this
            many consecutive lines.
        fold_back_reference: "back_line": the back end's growth is measured
            relative to the lean of the centre back ("ends" mode); "vertical": in world y.
        fold_back_line_upright_slope: the dy/dz of the centre back below the
            armpit that counts as no lean.
        fold_back_line_span_mm: (from, to) depth below the axilla of the stack
            sections whose back-most points near the centre line give that slope, mm.
        fold_back_line_half_width_mm: those points lie within this distance
            of the mid-sagittal plane, mm.
        fold_back_line_min_sections: fewer such sections give no slope (the
            back fold is then measured in world y).
        crease_radius_mm, crease_min_x_mm: when the arm touches the torso, the
            armpit is the highest point of the coronal outline curving concavely
            tighter than this radius, at least this far from the mid-sagittal plane, mm.
        armscye_below_mm, armscye_above_mm: the armscye section is cut from this
            far below the temporary axilla to this far above the shoulder point, mm.
        axilla_medial_mm: the axilla is the lowest armscye point at most this
            far medial of the temporary axilla, mm...
        axilla_below_temporary_mm: ...and at most this far below it, mm.
        min_arm_area_mm2: smaller arm loops (fingers, noise) are ignored, mm^2.
        arm_gap_min_lateral_fraction: an arm loop counts only where the torso
            point nearest to it lies at least this fraction of the torso's
            half width out from its centre (on its side, not its back).
        shoulder_region_below_mm: the shoulder sections are cut from the scan
            above this depth below the temporary axilla, mm...
        shoulder_reach_mm: ...and their loop is one whose centre lies within
            this distance front-to-back of the temporary axilla, mm.
        fallback_axilla_fraction: the waist and bust searches take the axilla
            level as this fraction of stature when no armpit is found.
        coronal_margin_mm: the coronal outline is cut from the scan this far
            below and above the search range, mm.
        shoulder_plane_rise_mm: the sagittal shoulder sections pass through a
            point this far above the temporary axilla, mm.
        shoulder_abduction_span_mm: (from, to) depth below the temporary axilla
            of the stack sections whose arm loop centroids give the arm's angle, mm.
        shoulder_abduction_min_sections: fewer arm loops than this in that
            span give no angle (the study's fixed offsets are used).
        shoulder_reference_abduction_deg: the arm angle at which the shoulder
            sections lie at ``shoulder_offsets_mm``, deg.
        shoulder_abduction_limits_deg: (low, high) the measured angle is clamped to, deg.
        shoulder_adduction_shift_mm_per_deg: the sections move this much
            further out per degree the arm hangs closer to the body than the
            reference angle, and in per degree it is held further out (0: the study's fixed offsets).
        axilla_hole_check_mm, axilla_hole_reach_mm: a torso loop bridged across
            a scanner hole, in the stack sections within the first distance of
            the temporary axilla's height and within the second of it
            horizontally, warns that the armpit lies in a hole, mm (meshes only).
        axilla_hole_bridge_spacings: a span of a bridged loop longer than this
            many median point spacings is a bridge across the hole.
        contact_check_above_mm, contact_band_mm, contact_notch_mm: a warning
            says the arm lies against the chest above the temporary axilla
            when, in the stack section the first distance above it, the
            notches between arm and torso within the second distance of it
            laterally are on average deeper than the third, mm.
        axilla_notch_fraction: above 0: the axilla is the armpit's crease,
            where going up from the temporary axilla the arm-torso notches of
            the stack sections (within ``contact_band_mm`` of it) have
            shallowed to this fraction of their deepest within
            ``notch_reference_mm`` above it, halfway between the front and
            back notches, inside the body (it holds above an arm lying against
            the chest); 0: the lowest point of the armscye curve (the study's
            letter, which the ``study`` profile keeps with its corrections).
            The folds are found from the armscye curve either way.
        notch_reference_mm, notch_search_mm: the depth the notches shallow
            from is the deepest within the first distance above the temporary
            axilla; the crease is searched within the second, mm (none
            found: the study's axilla, with a warning).
        arm_gap_span_mm: (from, to) depth below the temporary axilla of the
            stack sections whose arm-to-torso gaps give the arm gap, mm
            (:attr:`landmarks.ShapeFactors.arm_gap_mm`).
    """

    search_range: tuple[float, float] = span((0.62, 0.85), ge=0.0, le=1.0)
    shoulder_mode: str = param("ridge", choices=("ridge", "offsets"))
    shoulder_offsets_mm: tuple[float, ...] = param((30.0, 40.0, 50.0), ge=0.0, le=300.0, min_length=1)
    shoulder_ridge_range_mm: tuple[float, float] = span((-80.0, 140.0), ge=-300.0, le=400.0)
    shoulder_ridge_step_mm: float = param(4.0, ge=0.5, le=50.0)
    shoulder_ridge_smoothing: float = param(2000.0, gt=0.0, le=1e7)
    shoulder_ridge_min_points: int = param(10, ge=5, le=1000)
    fold_step_mm: float = param(2.0, ge=0.1, le=20.0)
    fold_threshold_mm: float = param(0.8, gt=0.0, le=20.0)
    fold_min_rise_mm: float = param(10.0, ge=0.0, le=200.0)
    fold_mode: str = param("ends", choices=("ends", "width"))
    fold_confirm_steps: int = param(2, ge=1, le=50)
    fold_back_reference: str = param("back_line", choices=("back_line", "vertical"))
    fold_back_line_upright_slope: float = param(0.21, ge=-2.0, le=2.0)
    fold_back_line_span_mm: tuple[float, float] = span((50.0, 200.0), ge=0.0, le=1000.0)
    fold_back_line_half_width_mm: float = param(50.0, gt=0.0, le=500.0)
    fold_back_line_min_sections: int = param(3, ge=2, le=500)
    crease_radius_mm: float = param(40.0, gt=0.0, le=1000.0)
    armscye_below_mm: float = param(40.0, gt=0.0, le=300.0)
    axilla_medial_mm: float = param(8.0, ge=0.0, le=200.0)
    axilla_below_temporary_mm: float = param(6.0, ge=0.0, le=100.0)
    min_arm_area_mm2: float = param(500.0, ge=0.0, le=1e5)
    arm_gap_min_lateral_fraction: float = param(0.5, ge=0.0, le=1.0)
    shoulder_region_below_mm: float = param(200.0, ge=0.0, le=1000.0)
    shoulder_reach_mm: float = param(150.0, gt=0.0, le=1000.0)
    fallback_axilla_fraction: float = param(0.75, gt=0.0, lt=1.0)
    armscye_above_mm: float = param(60.0, ge=0.0, le=300.0)
    crease_min_x_mm: float = param(60.0, ge=0.0, le=500.0)
    coronal_margin_mm: float = param(100.0, ge=0.0, le=500.0)
    shoulder_plane_rise_mm: float = param(40.0, ge=-200.0, le=300.0)
    shoulder_abduction_span_mm: tuple[float, float] = span((40.0, 140.0), ge=0.0, le=1000.0)
    shoulder_abduction_min_sections: int = param(3, ge=2, le=500)
    shoulder_reference_abduction_deg: float = param(25.0, gt=-90.0, lt=90.0)
    shoulder_abduction_limits_deg: tuple[float, float] = span((0.0, 45.0), gt=-90.0, lt=90.0)
    shoulder_adduction_shift_mm_per_deg: float = param(0.68, ge=0.0, le=10.0)
    axilla_hole_check_mm: float = param(10.0, ge=0.0, le=200.0)
    axilla_hole_reach_mm: float = param(40.0, gt=0.0, le=500.0)
    axilla_hole_bridge_spacings: float = param(5.0, gt=1.0, le=1000.0)
    arm_gap_span_mm: tuple[float, float] = span((20.0, 80.0), ge=0.0, le=1000.0)
    contact_check_above_mm: float = param(100.0, gt=0.0, le=500.0)
    contact_band_mm: float = param(40.0, gt=0.0, le=300.0)
    contact_notch_mm: float = param(15.0, gt=0.0, le=300.0)
    axilla_notch_fraction: float = param(0.3, ge=0.0, lt=1.0)
    notch_reference_mm: float = param(20.0, gt=0.0, le=200.0)
    notch_search_mm: float = param(200.0, ge=10.0, le=500.0)
