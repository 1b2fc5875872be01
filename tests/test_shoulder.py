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


def test_shoulder_sections_move_out_as_the_arm_comes_in(average_path):
    from landmarks import LandmarkParams, find_landmarks
    from landmarks.armscye import temporary_axilla
    from surfacing import prepare_scan

    scan = prepare_scan(average_path)
    base = find_landmarks(scan)
    p = base.params.armscye
    ax = temporary_axilla(base.body, "left", p)
    angle = arm_abduction(base.body, ax, "left", p)
    assert 15.0 < angle < 35.0  # the samples' A pose
    x = {}
    for k in (0.0, 0.68, 1.5):
        res = find_landmarks(scan, LandmarkParams().with_overrides({"armscye.shoulder_adduction_shift_mm_per_deg": k}))
        x[k] = res.landmarks["shoulder_left"].position[0] - ax[0]
    # the shoulder point lies on the middle section: the study's fixed 40 mm, plus the shift
    assert x[0.0] == pytest.approx(40.0, abs=1e-6)
    for k in (0.68, 1.5):
        assert x[k] == pytest.approx(40.0 + k * (p.shoulder_reference_abduction_deg - angle), abs=1e-6)
