"""Parameters of the measurements taken from the landmarks and the fitted
curves: one group of :class:`landmarks.params.LandmarkParams`, which
re-exports it.

Why each default has its value: ``docs/parameters.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

from surfacing.params import Params, param, span


@dataclass(frozen=True)
class MeasureParams(Params, group="measure"):
    """Measurements taken from the landmarks and the fitted curves.

    Attributes:
        high_bust_below_axilla_mm: the high bust (chest) girth is taken on the
            horizontal section this far below the mean axilla height, mm.
        underbust_search_mm: (from, to) depth below the bust point where the
            underbust (inframammary) fold is sought on the vertical profile
            through the bust point, mm.
        underbust_min_recess_mm: a hollow under the breast shallower than this
            is no fold, mm.
        underbust_fallback_mm: where there is no fold, the underbust is taken
            this far below the bust point, with a warning, mm.
        underbust_profile_margin_mm: the vertical profile through the bust
            point is cut from the scan this far beyond the search range, mm.
        hip_margin_mm: the hip (fullest girth below the waist) is sought from
            this far above the crotch to this far below the waist, mm.
        hip_refine_sections: the fullest raw loop is found first; this many
            stack sections on either side of it are fitted to decide.
        arc_margin_mm: surface lengths are measured on sections of the scan cut
            this far below and above their end points, mm.
        arc_max_gap_mm: an end point further than this from its section curve
            makes the surface length missing, mm.
        bodice_sides: where the bodice's drafting measurements
            (``bust_front``/``bust_back``, the bust-to-waist sector
            differences) put the sides of the bust and waist sections:
            "axilla_depth", where a section crosses the depth of the axillae
            (a side seam hanging plumb from the armpits); "half_depth", half
            the depth between its centre back and centre front points;
            "widest", its outermost points.
        skirt_sides: the same for the skirt's (``hip_front``/``hip_back``,
            the hip-to-waist sector differences) on the hip and waist
            sections; "widest" puts the side seam over the fullest hip.
        arm_clip_mm: between the waist and the axillae a torso section that
            reaches further out than this beyond the axillae is cut there (the
            arms touch the chest and join its loop), mm.
        arm_below_axilla_mm: the arm's loops are followed from this far below
            the axilla down, mm.
        arm_max_step_mm: an arm loop whose centre lies further than this
            from the previous one's is not the arm's, mm.
        arm_section_step_mm: the arm is cut square to its axis every this
            many mm of height.
        elbow_fraction: the elbow lies this fraction of the way from the
            shoulder point to the wrist along the arm's axis.
        wrist_range: (from, to) fractions of stature, along the arm's axis
            from the shoulder point, where the wrist (the narrowest girth) is
            sought.
        hand_rise_mm: below the wrist the hand must widen the girth by this
            much, else the wrist is not taken (the hand is not seen apart), mm.
        leg_section_spacing_mm: the legs are cut every this many mm, from
            this height up.
        leg_below_crotch_mm: the highest leg section lies this far below the crotch.
        leg_max_offset_fraction: a leg's loop has its centre within this
            fraction of stature of the centre line (a hand lies further out).
        thigh_depth_fraction: the thigh girth is the fullest leg girth within
            this fraction of stature below the highest leg section.
        knee_range: (from, to) fractions of stature where the knee is sought
            (the narrowest leg girth).
        calf_range: (from, to) fractions of stature where the calf is sought
            (the fullest leg girth below the knee).
        crotch_max_gap_mm: the crotch length is not taken where its section
            of the scan has a hole longer than this below the waist, or does
            not come down to within this of the crotch height, mm.
        ankle_range: (from, to) fractions of stature where the ankle is sought
            (the narrowest leg girth).
    """

    high_bust_below_axilla_mm: float = param(15.0, ge=0.0, le=200.0)
    underbust_search_mm: tuple[float, float] = span((20.0, 180.0), ge=0.0, le=500.0)
    underbust_min_recess_mm: float = param(1.0, ge=0.0, le=50.0)
    underbust_fallback_mm: float = param(70.0, ge=0.0, le=300.0)
    underbust_profile_margin_mm: float = param(20.0, ge=0.0, le=300.0)
    hip_margin_mm: float = param(20.0, ge=0.0, le=300.0)
    hip_refine_sections: int = param(5, ge=0, le=100)
    arc_margin_mm: float = param(80.0, gt=0.0, le=500.0)
    arc_max_gap_mm: float = param(15.0, gt=0.0, le=200.0)
    bodice_sides: str = param("axilla_depth", choices=("axilla_depth", "half_depth", "widest"))
    skirt_sides: str = param("widest", choices=("axilla_depth", "half_depth", "widest"))
    arm_clip_mm: float = param(10.0, ge=0.0, le=200.0)
    arm_below_axilla_mm: float = param(30.0, ge=0.0, le=300.0)
    arm_max_step_mm: float = param(30.0, gt=0.0, le=300.0)
    arm_section_step_mm: float = param(10.0, gt=0.0, le=100.0)
    elbow_fraction: float = param(0.56, gt=0.0, lt=1.0)
    wrist_range: tuple[float, float] = span((0.28, 0.40), ge=0.0, le=1.0)
    hand_rise_mm: float = param(15.0, ge=0.0, le=200.0)
    leg_section_spacing_mm: float = param(10.0, gt=0.0, le=100.0)
    leg_below_crotch_mm: float = param(10.0, ge=0.0, le=200.0)
    leg_max_offset_fraction: float = param(0.12, gt=0.0, le=0.5)
    thigh_depth_fraction: float = param(0.04, gt=0.0, le=0.3)
    knee_range: tuple[float, float] = span((0.22, 0.34), ge=0.0, le=1.0)
    calf_range: tuple[float, float] = span((0.14, 0.26), ge=0.0, le=1.0)
    ankle_range: tuple[float, float] = span((0.03, 0.12), ge=0.0, le=1.0)
    crotch_max_gap_mm: float = param(20.0, gt=0.0, le=300.0)
