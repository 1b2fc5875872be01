"""landmarks.armscye: the axilla folds on an analytic armscye whose front and
back settle at known heights, the axilla at the bottom of an armscye with a
noise dip, the shoulder point's arm angle, the arm gap on stand-in stacks
with known geometry, and the armpit on the samples."""

from dataclasses import replace

import numpy as np
import pytest

from landmarks import LandmarkParams
from landmarks.armscye import _folds, _lowest_near, arm_abduction, arm_gap
from landmarks.params import ArmscyeParams, ParameterError, ShapeParams
from surfacing import ClosedCurve, Plane, SectionCurve

# --- axilla folds ----------------------------------------------------------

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


class _LeaningStack:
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
        assert back_line_slope(_LeaningStack(s), 1250.0, p) == pytest.approx(s, abs=1e-6)
    assert back_line_slope(_LeaningStack(0.1), 820.0, p) is None       # no sections below the span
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

    stack = _LeaningStack(0.0)
    th = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    z_axilla, z_knee = 1250.0, 1040.0
    for sec, z in zip(stack.stack, stack.heights):
        dy = 0.25 * (z - z_knee) if z >= z_knee else -0.15 * (z - z_knee)
        sec.torso = Loop(np.column_stack([150 * np.cos(th), 100 * np.sin(th) + dy]), label="torso")
    assert back_line_slope(stack, z_axilla, ArmscyeParams()) == pytest.approx(0.25, abs=1e-6)
    lower = back_line_slope(stack, z_axilla, ArmscyeParams(fold_back_line_span_mm=(100.0, 300.0)))
    assert lower < 0.2


def test_the_upright_slope_moves_the_back_fold_of_a_scan(sample_landmarks, landmark_results):
    z = {}
    for ref in (0.0, 0.21, 0.4):
        res = sample_landmarks("female_average",
                               LandmarkParams().with_overrides({"armscye.fold_back_line_upright_slope": ref}))
        z[ref] = res.landmarks["back_axilla_fold_left"].position[2]
        assert not res.landmarks["back_axilla_fold_left"].warnings
        # the front fold does not depend on it
        assert res.landmarks["front_axilla_fold_left"].position == landmark_results["female_average"].landmarks[
            "front_axilla_fold_left"].position
    # the smaller the upright slope, the more the body's own back reads as
    # running backward going up (leaning back): the fold settles lower
    assert z[0.0] < z[0.21] < z[0.4]
    with pytest.raises(ParameterError):
        ArmscyeParams(fold_back_line_half_width_mm=0.0)


# --- axilla (Table 1 point 5) ------------------------------------------------

U_Z0 = 1190.0  # bottom of the armpit's U
U_X = 140.0  # the armscye plane (normal +x, local u = +y, v = +z)


def _armscye(dip_mm: float) -> SectionCurve:
    """A loop 100 mm front to back: a flat-bottomed U (lowest at y = 0, z = U_Z0)
    with a Gaussian dip ``dip_mm`` deep 35 mm in front of it, closed by an arc
    over the shoulder."""
    y = np.linspace(-50.0, 50.0, 400)
    low = U_Z0 + 40.0 * (y / 50.0) ** 4 - dip_mm * np.exp(-(((y + 35.0) / 6.0) ** 2))
    high = U_Z0 + 40.0 + 120.0 * np.sqrt(np.clip(1.0 - (y / 50.0) ** 2, 0.0, None))
    ys = np.concatenate([y, y[::-1][1:-1]])
    zs = np.concatenate([low, high[::-1][1:-1]])
    plane = Plane.make((U_X, 0.0, U_Z0 + 60.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    local = plane.to_local(np.column_stack([np.full_like(ys, U_X), ys, zs]))
    return SectionCurve(plane, ClosedCurve.fit(local), "armscye")


def test_noise_dip_below_the_armpit_is_not_the_axilla():
    # the dip's floor lies 9 mm below the U's bottom; the temporary axilla
    # (the highest section holding the arm apart) is 1.5 mm above the bottom
    arm, ax0 = _armscye(19.0), np.array([U_X, 5.0, U_Z0 + 1.5])
    p = ArmscyeParams()
    found = _lowest_near(arm, ax0, 1.0, p.axilla_medial_mm, p.axilla_below_temporary_mm)
    assert abs(found[2] - U_Z0) < 1.0 and abs(found[1]) < 5.0
    # with the former 12 mm reach the dip wins
    dip = _lowest_near(arm, ax0, 1.0, p.axilla_medial_mm, 12.0)
    assert dip[2] < U_Z0 - 7.0 and dip[1] < -25.0


def test_clean_armscye_gives_its_bottom():
    arm, ax0 = _armscye(0.0), np.array([U_X, 5.0, U_Z0 + 1.5])
    p = ArmscyeParams()
    found = _lowest_near(arm, ax0, 1.0, p.axilla_medial_mm, p.axilla_below_temporary_mm)
    assert abs(found[2] - U_Z0) < 1.0 and abs(found[1]) < 5.0


def test_a_hole_over_the_armpit_is_reported(average_path, tmp_path, landmark_results):
    import json

    import trimesh

    from landmarks import find_landmarks
    from surfacing import CleaningParams, ScanParams, prepare_scan

    ref = json.loads((average_path.parent / "reference_landmarks.json").read_text())
    ax = np.array(ref["samples"][average_path.name]["landmarks"]["axilla_left"]["position_mm"])
    mesh = trimesh.load(average_path, process=False)
    # a scanner cannot see under the arm: cut the faces within 30 mm of the left armpit
    keep = np.linalg.norm(mesh.triangles_center - ax, axis=1) > 30.0
    holed = trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False)
    path = tmp_path / "holed.ply"
    holed.export(path)
    # closed before sectioning (CleaningParams.hole_fill_max_mm) or left open, it is reported
    for fill in (250.0, 0.0):
        r = find_landmarks(prepare_scan(path, params=ScanParams(cleaning=CleaningParams(hole_fill_max_mm=fill))))
        assert any("scanner hole" in w for w in r.landmarks["axilla_left"].warnings)
    assert not any("scanner hole" in w for w in r.landmarks["axilla_right"].warnings)
    # a hole of the same size on the back at armpit height is no armpit hole
    back = ax + np.array([-80.0, 90.0, 0.0])
    keep = np.linalg.norm(mesh.triangles_center - back, axis=1) > 30.0
    trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False).export(tmp_path / "back.ply")
    rb = find_landmarks(prepare_scan(tmp_path / "back.ply", params=ScanParams(cleaning=CleaningParams(hole_fill_max_mm=0.0))))
    assert not any("scanner hole" in w for s in ("left", "right") for w in rb.landmarks[f"axilla_{s}"].warnings)
    clean = landmark_results["female_average"]
    assert not any("scanner hole" in w for s in ("left", "right") for w in clean.landmarks[f"axilla_{s}"].warnings)


def test_coronal_armpit_agrees_with_the_separated_arm(landmark_results):
    # the fallback for arms touching the torso finds the same armpit where both apply
    from landmarks.armscye import coronal_axilla, temporary_axilla

    for name in ("female_thin", "female_average", "female_high_bmi"):
        body = landmark_results[name].body  # Body(scan) with the default sections and fit
        for side in ("left", "right"):
            a = temporary_axilla(body, side, ArmscyeParams())
            b = coronal_axilla(body, side, ArmscyeParams())
            assert a is not None and b is not None
            assert abs(a[2] - b[2]) < 5.0 and abs(a[0] - b[0]) < 3.0, (name, side, a, b)


# --- shoulder point (Table 1 point 4) ------------------------------------------

ARM_AXILLA = np.array([140.0, 20.0, 1200.0])


class _Arms:
    """A stand-in stack: a round arm loop on each side whose centre runs
    outward by tan(angle) per mm going down from the armpit."""

    def __init__(self, angle_deg, z_top=1200.0):
        from surfacing.sections import Loop

        self.heights = np.arange(900.0, 1300.0, 2.0)
        th = np.linspace(0, 2 * np.pi, 120, endpoint=False)
        t = np.tan(np.radians(angle_deg))
        self.stack = []
        torso = Loop(np.column_stack([(ARM_AXILLA[0] - 5.0) * np.cos(th), 20 + 120 * np.sin(th)]), label="torso")
        for z in self.heights:
            loops = [torso]
            if z < z_top:
                for side, sgn in (("left", 1.0), ("right", -1.0)):
                    cx = sgn * (ARM_AXILLA[0] + 45.0 + t * (ARM_AXILLA[2] - z))
                    loops.append(Loop(np.column_stack([cx + 45 * np.cos(th), 20 + 45 * np.sin(th)]),
                                      label=f"arm_{side}"))
            self.stack.append(type("S", (), {"loops": loops, "torso": torso})())


@pytest.mark.parametrize("angle", [0.0, 10.0, 25.0, 40.0])
def test_arm_abduction_is_the_arm_axis_angle(angle):
    p = ArmscyeParams()
    body = _Arms(angle)
    assert arm_abduction(body, ARM_AXILLA, "left", p) == pytest.approx(angle, abs=1e-6)
    assert arm_abduction(body, ARM_AXILLA * [-1, 1, 1], "right", p) == pytest.approx(angle, abs=1e-6)


def test_no_arm_loops_no_angle():
    p = ArmscyeParams()
    # the arm is a loop of its own only below 1064 mm: two sections of the span
    # (1060-1160 mm) hold it, too few for a line
    assert arm_abduction(_Arms(20.0, z_top=1064.0), ARM_AXILLA, "left", p) is None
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


def test_the_shift_brings_the_shoulder_to_the_reference(sample_paths, sample_scans, landmark_results,
                                                        sample_landmarks):
    """female_high_bmi holds its arms 35 deg out: the sections move in, and
    the point comes to the reference vertex (over the acromion)."""
    import json
    from pathlib import Path

    from landmarks.armscye import shoulder_shift, temporary_axilla

    ref = json.loads((Path(__file__).parent.parent / "examples" / "data" / "reference_landmarks.json").read_text())
    path = next(q for q in sample_paths if q.stem == "female_high_bmi")
    scan = sample_scans[path.stem]
    offsets = {"armscye.shoulder_mode": "offsets"}
    base = sample_landmarks(path.stem, LandmarkParams().with_overrides(offsets))
    p = base.params.armscye
    fixed = sample_landmarks(path.stem, LandmarkParams().with_overrides(
        {**offsets, "armscye.shoulder_adduction_shift_mm_per_deg": 0.0}))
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


# --- arm gap (a shape factor of ours) ------------------------------------------

GAP_AXILLA = np.array([110.0, 20.0, 1200.0])
_TH = np.linspace(0, 2 * np.pi, 120, endpoint=False)  # holds 0 and pi: the closest pair is exact


class _GapStack:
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
    body = _GapStack(lambda z: gap, right=lambda z: gap + 7.0)
    assert arm_gap(body, GAP_AXILLA, "left", p) == pytest.approx(gap, abs=1e-6)
    assert arm_gap(body, GAP_AXILLA * [-1, 1, 1], "right", p) == pytest.approx(gap + 7.0, abs=1e-6)


def test_arm_touching_over_most_of_the_span_counts_as_no_gap():
    p = ArmscyeParams()
    # the span is 20-80 mm below the armpit (1120-1180 mm); the arm is its own
    # loop, 20 mm out, only in its lowest 20 mm: the median section touches
    body = _GapStack(lambda z: 20.0 if z < 1140.0 else None)
    assert arm_gap(body, GAP_AXILLA, "left", p) == 0.0
    # a gap widening downward: the median is the gap at mid span (1150 mm)
    body = _GapStack(lambda z: 0.1 * (1200.0 - z))
    assert arm_gap(body, GAP_AXILLA, "left", p) == pytest.approx(5.0, abs=0.11)
    with pytest.raises(ParameterError):
        ArmscyeParams(arm_gap_span_mm=(80.0, 20.0))
    with pytest.raises(ParameterError):
        ShapeParams(arms_close_mm=-1.0)


def test_sections_without_a_torso_loop_are_left_out():
    p = ArmscyeParams()
    body = _GapStack(lambda z: 12.0)
    for i in np.flatnonzero(body.heights > 1150.0):  # a scanner hole takes the torso of the upper half
        body.stack[i].torso = None
    assert arm_gap(body, GAP_AXILLA, "left", p) == pytest.approx(12.0, abs=1e-6)


# --- arm against the chest above the temporary axilla ------------------------------


class _ContactStack:
    """Stand-in stack: one horizontal section 100 mm above the temporary axilla
    whose torso loop is a torso circle (radius 120) merged, when ``arm``, with
    an arm circle (radius 45) pressed against its side (centre at x = 155)."""

    def __init__(self, arm: bool):
        from shapely.geometry import Point

        from surfacing.sections import Loop

        shape = Point(0.0, 0.0).buffer(120.0, 256)
        if arm:
            shape = shape.union(Point(155.0, 0.0).buffer(45.0, 128))
        pts = np.asarray(shape.exterior.coords)[:-1]
        torso = Loop(pts, label="torso")
        self.heights = np.array([CONTACT_AX[2] + 100.0])
        self.stack = [type("S", (), {"loops": [torso], "torso": torso})()]

    def index(self, z):
        return 0


CONTACT_AX = np.array([150.0, 0.0, 1150.0])


def test_the_arm_torso_notch_is_measured_where_the_arm_presses_the_chest():
    from landmarks.armscye import contact_notch

    p = ArmscyeParams()
    # the junction of the two circles lies inside their common hull by the
    # distance from it to the circles' outer tangent line
    x_j = (155.0**2 + 120.0**2 - 45.0**2) / (2 * 155.0)
    y_j = np.sqrt(120.0**2 - x_j**2)
    sin_a = (120.0 - 45.0) / 155.0                    # the tangent line's slope angle
    n = np.array([sin_a, np.sqrt(1 - sin_a**2)])      # its unit normal, outward (+y side)
    depth = 120.0 - np.array([x_j, y_j]) @ n
    got = contact_notch(_ContactStack(True), CONTACT_AX, "left", p)
    assert got == pytest.approx(depth, abs=1.0) and got > p.contact_notch_mm
    assert contact_notch(_ContactStack(False), CONTACT_AX, "left", p) < 1.0  # a torso alone has no notch
    # the right side's band holds no junction
    assert contact_notch(_ContactStack(True), CONTACT_AX * [-1, 1, 1], "right", p) < 1.0


# --- the armpit's crease: where the notches shallow going up --------------------


def _notch_depth(c: float, big: float = 120.0, small: float = 45.0) -> float:
    """Depth of the junction of two circles (centres ``c`` apart) inside their hull."""
    x_j = (c**2 + big**2 - small**2) / (2 * c)
    y_j = np.sqrt(big**2 - x_j**2)
    sin_a = (big - small) / c
    return float(big - np.array([x_j, y_j]) @ np.array([sin_a, np.sqrt(1 - sin_a**2)]))


class _CreaseStack:
    """Stand-in stack: horizontal sections every 2 mm above the temporary
    axilla whose torso loop is a torso circle (radius 120) merged with an arm
    circle (radius 45) whose centre moves in from x = 160 at the temporary
    axilla by 0.5 mm per mm of height: the arm merges into the shoulder."""

    def __init__(self):
        from shapely.geometry import Point

        from surfacing.sections import Loop

        self.heights = np.arange(CONTACT_AX[2] + 2.0, CONTACT_AX[2] + 260.0, 2.0)
        self.stack = []
        for z in self.heights:
            shape = Point(0.0, 0.0).buffer(120.0, 512)
            if _CreaseStack.centre(z) > 75.0:  # the arm circle inside the torso's beyond that
                shape = shape.union(Point(_CreaseStack.centre(z), 0.0).buffer(45.0, 256))
            torso = Loop(np.asarray(shape.exterior.coords)[:-1], label="torso")
            self.stack.append(type("S", (), {"loops": [torso], "torso": torso})())

    @staticmethod
    def centre(z: float) -> float:
        return 160.0 - 0.5 * (z - CONTACT_AX[2])


def test_the_crease_is_where_the_notches_shallow_to_the_fraction():
    from scipy.optimize import brentq

    from landmarks.armpit import notch_axilla, notch_profile

    p = ArmscyeParams()
    body = _CreaseStack()
    rows = notch_profile(body, CONTACT_AX, "left", p)
    assert len(rows) == np.sum(body.heights <= CONTACT_AX[2] + p.notch_search_mm)  # the search's end
    # the notches are deepest just above the temporary axilla: the fraction is of that depth
    deepest = _notch_depth(_CreaseStack.centre(body.heights[0]))
    for fraction in (0.3, 0.5):
        want = brentq(lambda z: _notch_depth(_CreaseStack.centre(z)) - fraction * deepest,
                      CONTACT_AX[2] + 2.0, CONTACT_AX[2] + 160.0)
        got = notch_axilla(rows, CONTACT_AX, p, fraction)
        assert got[2] == pytest.approx(want, abs=1.5)
        assert abs(got[1]) < 1.0  # halfway between the front and back notches
        c = _CreaseStack.centre(want)
        assert got[0] == pytest.approx((c**2 + 120.0**2 - 45.0**2) / (2 * c), abs=2.0)
    # notches that never shallow so far within the search: none
    assert notch_axilla(rows[:10], CONTACT_AX, p, 0.3) is None


def test_a_profile_can_raise_the_axillae_to_the_crease(landmark_results):
    """The default axilla is the crease; the study's is the lowest point of the
    armscye curve, lower; a profile's parameter rule (as calibration writes)
    moves the study's axilla to the crease height that axilla_notch_fraction finds."""
    from landmarks import find_landmarks
    from landmarks.corrections import CorrectionRule, Profile
    from landmarks.params import LandmarkParams

    res = landmark_results["female_average"]  # the default: the crease at 0.3
    prof = Profile("t", "", (CorrectionRule("all", "all", ("axilla_left", "axilla_right"), None,
                                            "armscye.axilla_notch_fraction", 0.3),))
    study = LandmarkParams().with_overrides({"armscye.axilla_notch_fraction": 0.0})
    lowest = find_landmarks(res.scan, study)
    ruled = find_landmarks(res.scan, study, profile=prof)
    for side in ("left", "right"):
        k = f"axilla_{side}"
        assert res.landmarks[k].method.startswith("armpit crease")
        assert lowest.landmarks[k].method == "lowest point of the armscye curve"
        assert res.landmarks[k].position[2] > lowest.landmarks[k].position[2] + 5.0
        assert ruled.landmarks[k].position[2] == pytest.approx(res.landmarks[k].position[2], abs=1e-6)
        assert ruled.landmarks[k].uncorrected == pytest.approx(lowest.landmarks[k].position)
    with pytest.raises(ParameterError):
        ArmscyeParams(axilla_notch_fraction=1.0)
