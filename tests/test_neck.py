"""landmarks.neck: the temporary side neck points of an analytic egg-shaped
section, the front neck point (step 4) on analytic sagittal profiles, the
girth deviation sweep (step 3) and the neck-base line (step 6) on the samples,
checked with trimesh's closest-point query."""

import numpy as np
import pytest
import trimesh

from landmarks import LandmarkParams, find_landmarks
from landmarks.neck import _front_half, _innermost, _temporary_sides
from landmarks.params import NeckParams, ParameterError
from surfacing import ClosedCurve, Plane, SectionCurve


# --- temporary side neck points (step 3) ---------------------------------------

Z = 1380.0
X0 = 25.0   # the neck off the x = 0 plane: the sides are split at the section's own centroid


def egg(t):
    return np.column_stack([X0 + 60.0 * np.cos(t) * (1.0 + 0.3 * np.sin(t)), 50.0 * np.sin(t)])


@pytest.fixture(scope="module")
def section():
    t = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    return SectionCurve(Plane.horizontal(Z), ClosedCurve.fit(egg(t)), "torso")


def test_extreme_sides_are_the_widest_points(section):
    t = np.linspace(0.0, 2 * np.pi, 200001)
    e = egg(t)
    l, r = _temporary_sides(section, NeckParams())
    assert l[0] == pytest.approx(e[:, 0].max(), abs=0.05) and r[0] == pytest.approx(e[:, 0].min(), abs=0.05)
    assert l[1] == pytest.approx(e[np.argmax(e[:, 0]), 1], abs=1.5)     # towards the back (+y)
    assert l[1] > 10.0 and l[2] == pytest.approx(Z)


def test_mid_depth_sides_cross_the_centroid_plane(section):
    cy = float(section.curve.centroid[1])
    l, r = _temporary_sides(section, NeckParams(temporary_side="mid_depth"))
    assert l[1] == pytest.approx(cy, abs=1e-6) and r[1] == pytest.approx(cy, abs=1e-6)
    # the egg at y = cy: sin t = cy / 50, x = +-60 cos t (1 + 0.3 sin t)
    s = cy / 50.0
    half = 60.0 * np.sqrt(1 - s * s) * (1 + 0.3 * s)
    assert l[0] == pytest.approx(X0 + half, abs=0.05)
    assert r[0] == pytest.approx(X0 - half, abs=0.05)
    e = egg(np.linspace(0.0, 2 * np.pi, 200001))
    x, y = e[:-1, 0], e[:-1, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    assert cy == pytest.approx(((y + yn) * cross).sum() / (3.0 * cross.sum()), abs=0.05)  # polygon centroid
    assert abs(cy - e[np.argmax(e[:, 0]), 1]) > 5.0   # not the depth of the extreme points


def test_temporary_side_is_checked():
    with pytest.raises(ParameterError):
        NeckParams(temporary_side="widest")


# --- front neck point (step 4) -------------------------------------------------

F0 = np.array([0.0, -150.0, 1400.0])  # front point of the minimum neck girth


def _loop(z, front, thickness=120.0):
    """Sagittal loop whose front profile is ``front`` (y at heights ``z``,
    falling) and whose back is ``thickness`` mm behind it."""
    back = front + thickness
    y = np.concatenate([front, back[::-1]])
    zz = np.concatenate([z, z[::-1]])
    plane = Plane.vertical(F0, 0.0)
    local = plane.to_local(np.column_stack([np.zeros_like(y), y, zz]))
    return SectionCurve(plane, ClosedCurve.fit(local[:, :2]), "torso")


def _leaning_profile(z_hollow=1320.0, depth=15.0, width=12.0, lean=1.0):
    """A neck leaning forward by ``lean`` (dy/dz, 45 deg at 1): the front runs
    backward as it falls, with a Gaussian hollow ``depth`` mm deep at ``z_hollow``."""
    z = np.linspace(1450.0, 1150.0, 600)
    return _loop(z, F0[1] + (F0[2] - z) * lean + depth * np.exp(-(((z - z_hollow) / width) ** 2)))


def _forward_over_chest(z_corner=1290.0, chest_slope=0.25):
    """A neck leaning far forward over a heavy chest: from F0 the front runs
    back along a quarter sine, vertical at ``z_corner`` (95 mm behind F0), below
    which the chest comes forward ``chest_slope`` mm per mm."""
    z = np.linspace(1450.0, 1150.0, 600)
    s = np.clip((F0[2] - z) / (F0[2] - z_corner), 0.0, 1.0)
    front = F0[1] + 95.0 * np.sin(0.5 * np.pi * s) - np.clip(z_corner - z, 0.0, None) * chest_slope
    return _loop(z, front)


def test_front_half_follows_the_lean():
    sag = _leaning_profile()
    pts = sag.points3d(np.arange(4096) / 4096)
    front = _front_half(pts, 2.0)
    band = (pts[:, 2] > 1200) & (pts[:, 2] < 1440)
    # at every height the front samples lie ahead of the back ones, far behind F0 lower down
    expect = pts[:, 1] < F0[1] + (F0[2] - pts[:, 2]) + 60.0
    assert np.array_equal(front[band], expect[band])


def test_innermost_point_of_a_forward_neck_is_the_hollow():
    p = NeckParams()
    found, (lo, hi), note = _innermost(_leaning_profile(), F0, p, 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and lo <= found[2] <= hi
    # the hollow lies 95 mm behind F0: behind the upper neck's centre, which a
    # fixed front/back split at the neck's centre depth would have cut off
    assert found[1] > F0[1] + 60.0
    # the profile still runs backward at the window's end: no most posterior
    # point of its own to replace the hollow
    assert note is None


def test_neck_leaning_over_the_chest_gives_its_most_posterior_point():
    sag = _forward_over_chest()
    found, (lo, hi), note = _innermost(sag, F0, NeckParams(), 1.0)
    assert abs(found[2] - 1290.0) < 3.0 and lo <= found[2] <= hi and note
    # the hull alone (a rise limit never reached) slides up the neck
    hull, _, none = _innermost(sag, F0, NeckParams(front_max_rise_mm=1e3), 1.0)
    assert hull[2] > 1300.0 and none is None


def test_hollow_of_a_leaning_neck_is_kept_when_the_chest_turns_late():
    # a real 15 mm hollow at 1320 on a neck leaning 45 deg; the chest starts
    # coming forward (0.25 mm/mm) only 12 mm above the window's end, 3 mm by it
    z = np.linspace(1450.0, 1150.0, 600)
    front = (F0[1] + (F0[2] - z) + 15.0 * np.exp(-(((z - 1320.0) / 12.0) ** 2))
             - 1.25 * np.clip(1262.0 - z, 0.0, None))
    found, _, note = _innermost(_loop(z, front), F0, NeckParams(), 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and note is None


def test_upright_hollow_is_its_own_most_posterior_point():
    found, _, note = _innermost(_leaning_profile(lean=0.0), F0, NeckParams(), 1.0)
    assert abs(found[2] - 1320.0) < 2.0 and note is None


def test_no_hollow_no_point():
    p = NeckParams()
    assert _innermost(_leaning_profile(depth=0.0), F0, p, 1.0) is None


# --- on the samples: the deviation sweep and the neck-base line ----------------

def test_deviation_sweep_follows_step_3(landmark_results):
    from landmarks.neck import deviation_sweep, minimum_girth

    res = landmark_results["female_average"]
    body, p = res.body, res.params.neck
    values = (0.05, 0.09, 0.13, 0.17, 0.21)
    sweep = deviation_sweep(body, p, values)
    # at the method's own deviation the sweep repeats the landmarks found
    for k in ("back_neck", "side_neck_left", "side_neck_right"):
        assert sweep[0.09][k] == pytest.approx(res.landmarks[k].position[2], abs=1e-6)
    m = minimum_girth(body, p)
    girth = {round(float(z), 3): c.girth for z, c in ((body.heights[i], body.torso(i)) for i in range(m.index + 1))
             if c is not None}
    dz = float(body.heights[1] - body.heights[0])
    for v in values:
        z = sweep[v]["back_neck"]
        # the back neck's section is within v of the minimum girth (or is the
        # step-1 section itself, where even that one is not), the one below it is not
        zs = min(girth, key=lambda h: abs(h - z))
        assert abs(zs - z) < 0.5 * dz
        assert (girth[zs] - m.girth_mm) / m.girth_mm < v or zs == round(float(body.heights[m.index]), 3)
        below = round(zs - dz, 3)
        assert below not in girth or (girth[below] - m.girth_mm) / m.girth_mm >= v
    zb = [sweep[v]["back_neck"] for v in values]
    assert all(a >= b for a, b in zip(zb, zb[1:])) and zb[0] > zb[-1]


def test_neck_deviation_reference(landmark_results):
    scan = landmark_results["female_average"].scan
    horiz = find_landmarks(scan, LandmarkParams().with_overrides({"neck.deviation_reference": "horizontal"}))
    tilted = landmark_results["female_average"]
    # a deviation measured from the (longer) horizontal minimum admits lower sections
    assert horiz.landmarks["back_neck"].position[2] < tilted.landmarks["back_neck"].position[2] - 2.0
    with pytest.raises(ParameterError):
        LandmarkParams().with_overrides({"neck.deviation_reference": "sideways"})


@pytest.fixture(scope="module")
def lines(sample_scans, landmark_results):
    return {name: (sample_scans[name], landmark_results[name]) for name in landmark_results}


def test_neck_line_lies_on_the_scan_around_the_neck(lines):
    for name, (scan, r) in lines.items():
        c = r.curves["neck_line"]
        pts = c.points3d(np.arange(300) / 300)
        _, d, _ = trimesh.proximity.closest_point(trimesh.Trimesh(scan.vertices, scan.faces), pts)
        # the thin and heavy samples' former curve, fitted to the two halves,
        # ran over the shoulders (1455 and 1194 mm) and lay up to 26 mm off the body
        assert d.max() < 1.5, name
        ratio = c.girth / r.curves["neck_min_girth"].girth
        assert 1.0 < ratio < 1.6, (name, ratio)
        # near the neck points it is cut through (a plane cannot hold all four:
        # the side necks lie 1-12 mm off it, the front and back 6-32 mm) and
        # no wider than the neck
        lm = r.landmarks
        near = {k: float(np.min(np.linalg.norm(pts - np.asarray(lm[k].position), axis=1)))
                for k in ("side_neck_left", "side_neck_right", "front_neck", "back_neck")}
        assert near["side_neck_left"] < 15.0 and near["side_neck_right"] < 15.0, (name, near)
        assert near["front_neck"] < 35.0 and near["back_neck"] < 35.0, (name, near)
        assert np.abs(pts[:, 0]).max() < 1.5 * abs(lm["side_neck_left"].position[0]), name
        assert pts[:, 2].max() < lm["back_neck"].position[2] + 40.0, name


def test_no_plausible_section_gives_no_neck_line(lines):
    scan, r = lines["female_average"]
    # a girth range no neck line can meet: the line is missing, the points are not
    tight = find_landmarks(scan, r.params.with_overrides({"neck.neck_line_girth_range": (3.0, 3.1)}))
    assert "neck_line" not in tight.curves
    assert all(tight.landmarks[k].found for k in ("side_neck_left", "side_neck_right", "front_neck"))
    with pytest.raises(ParameterError):
        NeckParams(neck_line_girth_range=(1.6, 1.0))


def test_a_front_neck_below_any_suprasternale_is_sought_again(sample_scans):
    """With a limit tighter than the sample's own drop, the front neck is
    sought again above it and says so; with a looser one the point stands."""
    scan = sample_scans["female_high_bmi"]
    base = find_landmarks(scan, LandmarkParams(neck=NeckParams(front_max_drop_fraction=0.3)))
    drop = base.landmarks["back_neck"].position[2] - base.landmarks["front_neck"].position[2]
    frac = 0.5 * drop / scan.stature
    res = find_landmarks(scan, LandmarkParams(neck=NeckParams(front_max_drop_fraction=frac)))
    fn, bn = res.landmarks["front_neck"], res.landmarks["back_neck"]
    assert fn.found and bn.position == base.landmarks["back_neck"].position
    assert fn.position[2] >= bn.position[2] - frac * scan.stature - 1e-6
    assert any("sought again" in w for w in fn.warnings)
    assert not any("sought again" in w for w in base.landmarks["front_neck"].warnings)
