"""The one-piece fitted sleeve: drafted to the bodice's own armholes (crown
lengths, notches), the arm's measurements plus ease, seams that meet as
long, and the warning when the armholes are too short for the arm."""

import numpy as np
import pytest

from patterns import BlockError, BlockOptions, draft_block, draft_sleeve
from patterns.geometry import arc_length_to
from shapes import angle_deg

SLEEVED = ("female_thin", "female_average")  # the high-BMI sample's hands touch its thighs: no wrist (below)


@pytest.fixture(scope="module")
def sleeves(values):
    return {k: draft_sleeve(values[k], subject=k) for k in SLEEVED}


def test_bodice_armholes_are_the_armscye_plus_ease(values):
    o = BlockOptions()
    for name, v in values.items():
        b = draft_block(v)
        ah = b.part("back").edges["armhole"].length + b.part("front").edges["armhole"].length
        assert ah == pytest.approx(v["armscye_girth"] + o.armhole_ease_mm, abs=0.1), name
        assert b.checks["armhole_drop_mm"] >= o.armhole_drop_mm
        assert b.options == o  # the options as given; drafted again from them, the same block
        assert draft_block(b.measurements, b.options).part("back") == b.part("back")


def test_crown_fits_the_armholes_with_the_ease(sleeves, values):
    o = BlockOptions()
    for name, b in sleeves.items():
        bodice = draft_block(values[name])
        p = b.part("sleeve")
        ab, af = (bodice.part(k).edges["armhole"].length for k in ("back", "front"))
        cb, cf = p.edges["crown_back"].length, p.edges["crown_front"].length
        assert cb + cf == pytest.approx(ab + af + o.crown_ease_mm, abs=0.1)
        assert cb / ab == pytest.approx(cf / af, abs=1e-3)  # the ease shared as the armholes' lengths are
        assert b.checks["crown_height"] == pytest.approx(o.crown_height_fraction * (cb + cf), abs=0.1)
        # the notches: as far along the crown, eased, as the bodice's are from its side seams
        back_notches = [n for n in bodice.part("back").notches if n.name.startswith("armhole")]
        for n in back_notches:
            d = arc_length_to(bodice.part("back").edges["armhole"], n.point) * cb / ab
            m = min((x for x in p.notches if x.name.startswith("armhole_back")),
                    key=lambda x: abs(cb - arc_length_to(p.edges["crown_back"], x.point) - d))
            assert cb - arc_length_to(p.edges["crown_back"], m.point) == pytest.approx(d, abs=0.5)
        assert sum(x.name.startswith("armhole_back") for x in p.notches) == len(back_notches) == 2
        assert sum(x.name.startswith("armhole_front") for x in p.notches) == 1


def test_widths_lengths_seams_and_corners(sleeves, values):
    o = BlockOptions()
    for name, b in sleeves.items():
        v, p = values[name], b.part("sleeve")
        assert p.is_valid() and p.outline.gaps() < 1e-9 and p.quantity == 2
        top, wb, wf = p.points["top"], p.points["wrist_back"], p.points["wrist_front"]
        assert wf[0] - wb[0] == pytest.approx(v["wrist_girth"] + o.wrist_ease_mm)
        assert top[1] - wb[1] == pytest.approx(v["shoulder_to_wrist"])
        assert p.edges["underarm_back"].length == pytest.approx(p.edges["underarm_front"].length, abs=1e-9)
        w = p.points["underarm_front"][0] - p.points["underarm_back"][0]
        assert w == pytest.approx(b.checks["bicep_width"])
        assert w >= v["upper_arm_girth"] + o.bicep_ease_mm and not b.warnings
        wrist = p.edges["wrist"].segments
        # the wrist square to both underarm seams: no point or dip when the sleeve is sewn
        assert angle_deg(wrist[0].tangent(0.0), p.edges["underarm_back"].segments[0].tangent(1.0)) == pytest.approx(
            90.0, abs=0.01)
        assert angle_deg(wrist[-1].tangent(1.0), p.edges["underarm_front"].segments[0].tangent(0.0)) == pytest.approx(
            90.0, abs=0.01)
        # the crown level at the top, and square to the underarm seams at the underarm (smooth across them)
        assert angle_deg(p.edges["crown_front"].segments[-1].tangent(1.0), (-1.0, 0.0)) < 0.01
        assert np.allclose(p.edges["crown_front"].end, p.edges["crown_back"].start)


def test_arm_lengths_not_measured_are_estimated_with_a_warning(values):
    v = values["female_high_bmi"]
    assert v["wrist_girth"] is None and v["shoulder_to_wrist"] is None and v["stature"] > 1000
    o = BlockOptions()
    b = draft_sleeve(v, subject="high")
    p = b.part("sleeve")
    est = b.checks["estimated"]
    assert est == pytest.approx({"wrist_girth": o.wrist_upper_arm_ratio * v["upper_arm_girth"],
                                 "shoulder_to_wrist": o.sleeve_length_fraction * v["stature"],
                                 "shoulder_to_elbow": o.elbow_length_fraction * v["stature"]})
    assert p.points["wrist_front"][0] - p.points["wrist_back"][0] == pytest.approx(est["wrist_girth"] + o.wrist_ease_mm)
    assert p.points["top"][1] - p.points["wrist_back"][1] == pytest.approx(est["shoulder_to_wrist"])
    assert any("not measured: estimated" in w and "shoulder_to_wrist" in w for w in b.warnings)
    assert p.label[-1] == "Estimated: wrist, length, elbow" and len(b.warnings) == 1  # on the piece too, placed
    assert "shoulder_to_wrist" not in b.measurements  # what was given: drafted again, the same sleeve
    assert draft_sleeve(b.measurements, b.options, "high").part("sleeve") == p
    # measured ones are used as they are, and nothing is estimated
    assert draft_sleeve(values["female_average"]).checks["estimated"] == {}


def test_too_short_armholes_are_a_warning_and_missing_arms_an_error(values):
    tight = draft_sleeve(values["female_average"], BlockOptions(bicep_ease_mm=150.0))
    assert any("upper arm girth plus ease" in w for w in tight.warnings)
    no_stature = {k: v for k, v in values["female_high_bmi"].items() if k != "stature"}
    with pytest.raises(BlockError, match="shoulder_to_wrist, or stature"):
        draft_sleeve(no_stature)
    with pytest.raises(BlockError, match="upper_arm_girth"):
        draft_sleeve({k: v for k, v in values["female_average"].items() if k != "upper_arm_girth"})
    with pytest.raises(BlockError, match="sleeve_length_fraction"):
        BlockOptions(sleeve_length_fraction=0.9)
    with pytest.raises(BlockError, match="crown_height_fraction"):
        BlockOptions(crown_height_fraction=0.9)
