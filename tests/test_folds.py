"""Axilla folds on an analytic armscye curve whose front and back settle at
known heights."""

import numpy as np
import pytest
from dataclasses import replace

from landmarks.armscye import _folds
from landmarks.params import ArmscyeParams, ParameterError
from surfacing import ClosedCurve, Plane, SectionCurve

Z0, Z1 = 1150.0, 1290.0     # armpit and shoulder heights
SF, SB = 15.0, 25.0          # the front settles faster than the back


def y_front(z):
    return -40.0 - 30.0 * (1.0 - np.exp(-(z - Z0) / SF))


def y_back(z):
    return 40.0 + 30.0 * (1.0 - np.exp(-(z - Z0) / SB))


@pytest.fixture(scope="module")
def arm():
    z = np.linspace(Z0, Z1, 400)
    t = np.linspace(np.pi, 2 * np.pi, 80)[1:-1]
    bottom = np.column_stack([40.0 * np.cos(t), Z0 + 20.0 * np.sin(t)])           # the U under the arm
    top = np.column_stack([np.linspace(y_back(Z1), y_front(Z1), 60)[1:-1], np.full(58, Z1 + 20.0)])
    loop = np.vstack([bottom, np.column_stack([y_back(z), z]), top, np.column_stack([y_front(z[::-1]), z[::-1]])])
    plane = Plane.make((60.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))   # local (u, v) = world (y, z)
    return SectionCurve(plane, ClosedCurve.fit(loop), "armscye")


def _settle(scale, step, limit):
    # where the end moves by `limit` per `step`: |dy/dz| = (30 / scale) exp(-(z - Z0) / scale) = limit / step
    return Z0 + scale * np.log(30.0 * step / (scale * limit))


def test_ends_mode_finds_each_fold_at_its_own_height(arm):
    p = ArmscyeParams()
    f, b = _folds(arm, Z0 - 20.0, Z1, p)
    assert p.fold_mode == "ends"
    assert f[2] == pytest.approx(_settle(SF, 2.0, 0.4), abs=0.3)
    assert b[2] == pytest.approx(_settle(SB, 2.0, 0.4), abs=0.3)
    assert b[2] - f[2] > 8.0                       # the back fold higher, as on bodies
    assert f[1] == pytest.approx(y_front(f[2]), abs=0.5) and b[1] == pytest.approx(y_back(b[2]), abs=0.5)


def test_width_mode_puts_both_folds_on_one_line(arm):
    f, b = _folds(arm, Z0 - 20.0, Z1, replace(ArmscyeParams(), fold_mode="width"))
    assert f[2] == pytest.approx(b[2], abs=1e-6)
    ends = _folds(arm, Z0 - 20.0, Z1, ArmscyeParams())
    assert ends[0][2] - 1.0 < f[2] < ends[1][2] + 1.0


def test_fold_parameters_are_checked():
    with pytest.raises(ParameterError):
        ArmscyeParams(fold_mode="middle")
    with pytest.raises(ParameterError):
        ArmscyeParams(fold_confirm_steps=0)


def test_back_side_moving_forward_above_the_armpit_does_not_settle_the_search():
    # a bridged armpit, as a point cloud meshed across a narrow gap leaves it:
    # above a shallow U the back side first runs forward (its end moves to -y,
    # a "growth" below any limit) for D mm before the armscye widens; the back
    # fold is where that widening settles, not on the first line
    d = 20.0

    def yb(z):
        r = np.clip(z - Z0 - d, 0.0, None)
        return 40.0 + 20.0 * np.clip(1.0 - (z - Z0) / d, 0.0, None) + 30.0 * (1.0 - np.exp(-r / SB))

    z = np.linspace(Z0, Z1, 400)
    t = np.linspace(np.pi, 2 * np.pi, 80)[1:-1]
    bottom = np.column_stack([10.0 + 50.0 * np.cos(t), Z0 + 8.0 * np.sin(t)])      # shallow U, -40 .. 60
    top = np.column_stack([np.linspace(yb(Z1), y_front(Z1), 60)[1:-1], np.full(58, Z1 + 20.0)])
    loop = np.vstack([bottom, np.column_stack([yb(z), z]), top, np.column_stack([y_front(z[::-1]), z[::-1]])])
    plane = Plane.make((60.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    arm = SectionCurve(plane, ClosedCurve.fit(loop), "armscye")
    f, b = _folds(arm, Z0 - 8.0, Z1, ArmscyeParams())
    assert b[2] == pytest.approx(_settle(SB, 2.0, 0.4) + d, abs=1.5)
    assert f[2] == pytest.approx(_settle(SF, 2.0, 0.4), abs=0.5)


def _leaning_arm(s):
    """The analytic armscye of a body leaning by dy/dz = s (sheared about the armpit)."""
    z = np.linspace(Z0, Z1, 400)
    t = np.linspace(np.pi, 2 * np.pi, 80)[1:-1]
    bottom = np.column_stack([40.0 * np.cos(t), Z0 + 20.0 * np.sin(t)])
    top = np.column_stack([np.linspace(y_back(Z1), y_front(Z1), 60)[1:-1], np.full(58, Z1 + 20.0)])
    loop = np.vstack([bottom, np.column_stack([y_back(z), z]), top, np.column_stack([y_front(z[::-1]), z[::-1]])])
    loop[:, 0] += s * (loop[:, 1] - Z0)
    plane = Plane.make((60.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    return SectionCurve(plane, ClosedCurve.fit(loop), "armscye")


def test_back_fold_measured_from_the_back_line_follows_the_lean():
    p = ArmscyeParams()
    upright = _settle(SB, 2.0, 0.4)
    for s in (-0.15, 0.1):
        arm = _leaning_arm(s)
        # measured in world y, a lean moves the back fold (forward: lower; backward: higher)
        moved = _folds(arm, Z0 - 20.0, Z1, p)[1][2]
        assert (moved - upright) * s > 0 and abs(moved - upright) > 5.0
        # measured from the lean's own line it stays where the upright body has it
        assert _folds(arm, Z0 - 20.0, Z1, p, back_slope=s)[1][2] == pytest.approx(upright, abs=0.5)


class _Stack:
    """A stand-in body: horizontal torso loops (ellipses) whose centre moves by
    dy/dz = s, and an upright arm stuck to the side reaching further back
    (which, were it counted, would pull the slope towards 0)."""

    def __init__(self, s, z_arm_back=60.0):
        from surfacing.sections import Loop

        self.heights = np.arange(800.0, 1300.0, 2.0)
        th = np.linspace(0, 2 * np.pi, 200, endpoint=False)
        self.stack = []
        for z in self.heights:
            pts = np.column_stack([150 * np.cos(th), 100 * np.sin(th) + s * (z - 1000.0)])
            arm = np.column_stack([165 + 10 * np.cos(th[:50]), 100 + z_arm_back * np.sin(th[:50])])  # upright
            self.stack.append(type("S", (), {"torso": Loop(np.vstack([pts, arm]), label="torso")})())


def test_back_line_slope_is_the_centre_back_slope():
    from landmarks.armscye import back_line_slope

    p = ArmscyeParams(fold_back_reference="back_line")
    for s in (-0.2, 0.0, 0.12):
        assert back_line_slope(_Stack(s), 1250.0, p) == pytest.approx(s, abs=1e-6)
    assert back_line_slope(_Stack(0.1), 820.0, p) is None       # no sections below the span
    with pytest.raises(ParameterError):
        ArmscyeParams(fold_back_reference="spine")
    with pytest.raises(ParameterError):
        ArmscyeParams(fold_back_line_span_mm=(300.0, 100.0))


def test_the_lean_is_read_close_below_the_armpit():
    """A back that leans one way up to 210 mm below the armpit and another
    further down (the upper and the lower back): the default span reads the
    upper back's slope, the lower back's 100-300 mm span a mix."""
    from landmarks.armscye import back_line_slope
    from surfacing.sections import Loop

    stack = _Stack(0.0)
    th = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    z_axilla, z_knee = 1250.0, 1040.0
    for sec, z in zip(stack.stack, stack.heights):
        dy = 0.25 * (z - z_knee) if z >= z_knee else -0.15 * (z - z_knee)
        sec.torso = Loop(np.column_stack([150 * np.cos(th), 100 * np.sin(th) + dy]), label="torso")
    assert back_line_slope(stack, z_axilla, ArmscyeParams()) == pytest.approx(0.25, abs=1e-6)
    lower = back_line_slope(stack, z_axilla, ArmscyeParams(fold_back_line_span_mm=(100.0, 300.0)))
    assert lower < 0.2


def test_the_upright_slope_moves_the_back_fold_of_a_scan(average_path):
    from landmarks import LandmarkParams, find_landmarks
    from surfacing import prepare_scan

    scan = prepare_scan(average_path)
    z = {}
    for ref in (0.0, 0.21, 0.4):
        res = find_landmarks(scan, LandmarkParams().with_overrides({"armscye.fold_back_line_upright_slope": ref}))
        z[ref] = res.landmarks["back_axilla_fold_left"].position[2]
        assert not res.landmarks["back_axilla_fold_left"].warnings
        # the front fold does not depend on it
        assert res.landmarks["front_axilla_fold_left"].position == find_landmarks(scan).landmarks[
            "front_axilla_fold_left"].position
    # the smaller the upright slope, the more the body's own back reads as
    # running backward going up (leaning back): the fold settles lower
    assert z[0.0] < z[0.21] < z[0.4]
    with pytest.raises(ParameterError):
        ArmscyeParams(fold_back_line_half_width_mm=0.0)
