"""Shoulder point (Table 1, point 4): the arm's angle and the shoulder sections."""

import numpy as np
import pytest

from landmarks.armscye import arm_abduction
from landmarks.params import ArmscyeParams
from surfacing import ParameterError

AXILLA = np.array([140.0, 20.0, 1200.0])


class _Arms:
    """A stand-in stack: a round arm loop on each side whose centre runs
    outward by tan(angle) per mm going down from the armpit."""

    def __init__(self, angle_deg, z_top=1200.0):
        from surfacing.sections import Loop

        self.heights = np.arange(900.0, 1300.0, 2.0)
        th = np.linspace(0, 2 * np.pi, 120, endpoint=False)
        t = np.tan(np.radians(angle_deg))
        self.stack = []
        for z in self.heights:
            loops = []
            if z < z_top:
                for side, sgn in (("left", 1.0), ("right", -1.0)):
                    cx = sgn * (AXILLA[0] + 45.0 + t * (AXILLA[2] - z))
                    loops.append(Loop(np.column_stack([cx + 45 * np.cos(th), 20 + 45 * np.sin(th)]),
                                      label=f"arm_{side}"))
            self.stack.append(type("S", (), {"loops": loops})())


@pytest.mark.parametrize("angle", [0.0, 10.0, 25.0, 40.0])
def test_arm_abduction_is_the_arm_axis_angle(angle):
    p = ArmscyeParams()
    body = _Arms(angle)
    assert arm_abduction(body, AXILLA, "left", p) == pytest.approx(angle, abs=1e-6)
    assert arm_abduction(body, AXILLA * [-1, 1, 1], "right", p) == pytest.approx(angle, abs=1e-6)


def test_no_arm_loops_no_angle():
    p = ArmscyeParams()
    # the arm is a loop of its own only below 1064 mm: two sections of the span
    # (1060-1160 mm) hold it, too few for a line
    assert arm_abduction(_Arms(20.0, z_top=1064.0), AXILLA, "left", p) is None
    with pytest.raises(ParameterError):
        ArmscyeParams(shoulder_abduction_span_mm=(140.0, 40.0))


def test_shoulder_shift_is_clamped_and_checked():
    from landmarks.armscye import shoulder_shift

    p = ArmscyeParams()
    assert shoulder_shift(None, p) == 0.0
    assert shoulder_shift(25.0, p) == pytest.approx(0.0)
    assert shoulder_shift(10.0, p) == pytest.approx(0.68 * 15)      # arm closer: out
    assert shoulder_shift(35.0, p) == pytest.approx(-0.68 * 10)     # arm further out: in
    assert shoulder_shift(90.0, p) == pytest.approx(-0.68 * 20)     # T pose: clamped at 45 deg
    assert shoulder_shift(-20.0, p) == pytest.approx(0.68 * 25)     # arm slanting in: clamped at 0
    for bad in ({"shoulder_adduction_shift_mm_per_deg": -1.0}, {"shoulder_abduction_limits_deg": (30.0, 45.0)},
                {"shoulder_abduction_min_sections": 1}):
        with pytest.raises(ParameterError):
            ArmscyeParams(**bad)


def test_the_shift_brings_the_shoulder_to_the_reference(sample_paths):
    """female_high_bmi holds its arms 35 deg out: the sections move in, and
    the point comes to the reference vertex (over the acromion)."""
    import json
    from pathlib import Path

    from landmarks import LandmarkParams, find_landmarks
    from landmarks.armscye import shoulder_shift, temporary_axilla
    from surfacing import prepare_scan

    ref = json.loads((Path(__file__).parent.parent / "examples" / "data" / "reference_landmarks.json").read_text())
    path = next(q for q in sample_paths if q.stem == "female_high_bmi")
    scan = prepare_scan(path)
    base = find_landmarks(scan)
    p = base.params.armscye
    fixed = find_landmarks(scan, LandmarkParams().with_overrides({"armscye.shoulder_adduction_shift_mm_per_deg": 0.0}))
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        ax = temporary_axilla(base.body, side, p)
        angle = arm_abduction(base.body, ax, side, p)
        assert 30.0 < angle < 40.0
        shift = shoulder_shift(angle, p)
        got, study = base.landmarks[f"shoulder_{side}"], fixed.landmarks[f"shoulder_{side}"]
        # the point lies on the middle section, moved by the shift
        assert sgn * (got.position[0] - ax[0]) == pytest.approx(40.0 + shift, abs=1e-6)
        assert sgn * (study.position[0] - ax[0]) == pytest.approx(40.0, abs=1e-6)
        assert f"{shift:+.1f} mm" in got.method
        truth = scan.frame.to_canonical(np.asarray(ref["samples"][path.name]["landmarks"][f"shoulder_{side}"]
                                                   ["position_mm"])[None])[0]
        assert abs(got.position[2] - truth[2]) < 2.0 < abs(study.position[2] - truth[2])
