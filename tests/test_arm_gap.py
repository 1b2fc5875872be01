"""Arm gap (a shape factor of ours): the median arm-to-torso gap below the
armpit on stand-in stacks with a known gap, its groups, and a calibration that
learns offsets for arms held close."""

import numpy as np
import pytest

from landmarks.armscye import arm_gap
from landmarks.calibrate import GROUPINGS, CalibrationParams, Sample, calibrate
from landmarks.params import ArmscyeParams, ShapeParams
from surfacing import ParameterError

AXILLA = np.array([110.0, 20.0, 1200.0])
_TH = np.linspace(0, 2 * np.pi, 120, endpoint=False)  # holds 0 and pi: the closest pair is exact


class _Stack:
    """Stand-in stack: a torso circle (radius 100 about x = 0) and, on each
    side, an arm circle (radius 45) ``gap(z)`` mm outside it; the arm is no
    loop of its own where the gap is None (it touches the torso)."""

    def __init__(self, gap, right=None):
        from surfacing.sections import Loop

        self.heights = np.arange(1000.0, 1210.0, 2.0)
        self.stack = []
        for z in self.heights:
            torso = Loop(np.column_stack([100 * np.cos(_TH), 20 + 100 * np.sin(_TH)]), label="torso")
            loops = [torso]
            for side, sgn, f in (("left", 1.0, gap), ("right", -1.0, right or gap)):
                g = f(z)
                if g is not None:
                    cx = sgn * (100.0 + g + 45.0)
                    loops.append(Loop(np.column_stack([cx + 45 * np.cos(_TH), 20 + 45 * np.sin(_TH)]),
                                      label=f"arm_{side}"))
            self.stack.append(type("S", (), {"loops": loops, "torso": torso})())


@pytest.mark.parametrize("gap", [2.0, 12.0, 30.0])
def test_arm_gap_is_the_gap_between_the_loops(gap):
    p = ArmscyeParams()
    body = _Stack(lambda z: gap, right=lambda z: gap + 7.0)
    assert arm_gap(body, AXILLA, "left", p) == pytest.approx(gap, abs=1e-6)
    assert arm_gap(body, AXILLA * [-1, 1, 1], "right", p) == pytest.approx(gap + 7.0, abs=1e-6)


def test_arm_touching_over_most_of_the_span_counts_as_no_gap():
    p = ArmscyeParams()
    # the span is 20-80 mm below the armpit (1120-1180 mm); the arm is its own
    # loop, 20 mm out, only in its lowest 20 mm: the median section touches
    body = _Stack(lambda z: 20.0 if z < 1140.0 else None)
    assert arm_gap(body, AXILLA, "left", p) == 0.0
    # a gap widening downward: the median is the gap at mid span (1150 mm)
    body = _Stack(lambda z: 0.1 * (1200.0 - z))
    assert arm_gap(body, AXILLA, "left", p) == pytest.approx(5.0, abs=0.11)
    with pytest.raises(ParameterError):
        ArmscyeParams(arm_gap_span_mm=(80.0, 20.0))
    with pytest.raises(ParameterError):
        ShapeParams(arms_close_mm=-1.0)


def test_sections_without_a_torso_loop_are_left_out():
    p = ArmscyeParams()
    body = _Stack(lambda z: 12.0)
    for i in np.flatnonzero(body.heights > 1150.0):  # a scanner hole takes the torso of the upper half
        body.stack[i].torso = None
    assert arm_gap(body, AXILLA, "left", p) == pytest.approx(12.0, abs=1e-6)


def test_calibration_learns_offsets_for_arms_held_close():
    rng = np.random.default_rng(3)
    samples = []
    for i in range(16):
        arms = ("close", "apart", "apart", "apart")[i % 4]
        ref = {"shoulder_left": 1300.0 + rng.normal(0, 20)}
        meas = {"shoulder_left": ref["shoulder_left"] + (4.0 if arms == "close" else 0.0) + rng.normal(0, 0.7)}
        samples.append(Sample(f"s{i}", {"bmi": ("thin", "normal")[i % 2], "arms": arms}, meas, ref))
    params = CalibrationParams(groupings=GROUPINGS + ("arms",))
    rules = {(r.factor, r.group): r.offset_mm[2] for r in calibrate(samples, params=params).rules}
    assert rules.keys() == {("arms", "close")}
    assert rules[("arms", "close")] == pytest.approx(-4.0, abs=0.8)
    # not a study factor: the default groupings leave it out
    assert all(r.factor != "arms" for r in calibrate(samples).rules)
    # bodies whose gap was not measured (or landmark files without the factor)
    # get no offset and no rule of their own
    for s in samples[1:3]:  # two bodies with arms apart
        s.groups["arms"] = None
    samples[3].groups.pop("arms")
    got = calibrate(samples, params=params).rules
    assert {(r.factor, r.group) for r in got} == {("arms", "close")}
    # one grouping only: no second one to try
    assert calibrate(samples, params=CalibrationParams(groupings=("arms",))).rules
    with pytest.raises(ParameterError):
        CalibrationParams(groupings=("all", "posture"))
