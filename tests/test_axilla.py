"""Axilla (Table 1 point 5): the bottom of the armscye curve under the arm, on
an analytic armscye whose lower arc has a noise dip on the torso side."""

import numpy as np

from landmarks.armscye import _lowest_near
from landmarks.params import ArmscyeParams
from surfacing import ClosedCurve, Plane, SectionCurve

Z0 = 1190.0  # bottom of the armpit's U
X = 140.0  # the armscye plane (normal +x, local u = +y, v = +z)


def _armscye(dip_mm: float) -> SectionCurve:
    """A loop 100 mm front to back: a flat-bottomed U (lowest at y = 0, z = Z0)
    with a Gaussian dip ``dip_mm`` deep 35 mm in front of it, closed by an arc
    over the shoulder."""
    y = np.linspace(-50.0, 50.0, 400)
    low = Z0 + 40.0 * (y / 50.0) ** 4 - dip_mm * np.exp(-(((y + 35.0) / 6.0) ** 2))
    high = Z0 + 40.0 + 120.0 * np.sqrt(np.clip(1.0 - (y / 50.0) ** 2, 0.0, None))
    ys = np.concatenate([y, y[::-1][1:-1]])
    zs = np.concatenate([low, high[::-1][1:-1]])
    plane = Plane.make((X, 0.0, Z0 + 60.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    local = plane.to_local(np.column_stack([np.full_like(ys, X), ys, zs]))
    return SectionCurve(plane, ClosedCurve.fit(local), "armscye")


def test_noise_dip_below_the_armpit_is_not_the_axilla():
    # the dip's floor lies 9 mm below the U's bottom; the temporary axilla
    # (the highest section holding the arm apart) is 1.5 mm above the bottom
    arm, ax0 = _armscye(19.0), np.array([X, 5.0, Z0 + 1.5])
    p = ArmscyeParams()
    found = _lowest_near(arm, ax0, 1.0, p.axilla_medial_mm, p.axilla_below_temporary_mm)
    assert abs(found[2] - Z0) < 1.0 and abs(found[1]) < 5.0
    # with the former 12 mm reach the dip wins
    dip = _lowest_near(arm, ax0, 1.0, p.axilla_medial_mm, 12.0)
    assert dip[2] < Z0 - 7.0 and dip[1] < -25.0


def test_clean_armscye_gives_its_bottom():
    arm, ax0 = _armscye(0.0), np.array([X, 5.0, Z0 + 1.5])
    p = ArmscyeParams()
    found = _lowest_near(arm, ax0, 1.0, p.axilla_medial_mm, p.axilla_below_temporary_mm)
    assert abs(found[2] - Z0) < 1.0 and abs(found[1]) < 5.0


def test_a_hole_over_the_armpit_is_reported(average_path, tmp_path):
    import json

    import trimesh

    from landmarks import find_landmarks
    from surfacing import prepare_scan

    ref = json.loads((average_path.parent / "reference_landmarks.json").read_text())
    ax = np.array(ref["samples"][average_path.name]["landmarks"]["axilla_left"]["position_mm"])
    mesh = trimesh.load(average_path, process=False)
    # a scanner cannot see under the arm: cut the faces within 30 mm of the left armpit
    keep = np.linalg.norm(mesh.triangles_center - ax, axis=1) > 30.0
    holed = trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False)
    path = tmp_path / "holed.ply"
    holed.export(path)
    r = find_landmarks(prepare_scan(path))
    assert any("scanner hole" in w for w in r.landmarks["axilla_left"].warnings)
    assert not any("scanner hole" in w for w in r.landmarks["axilla_right"].warnings)
    # a hole of the same size on the back at armpit height is no armpit hole
    back = ax + np.array([-80.0, 90.0, 0.0])
    keep = np.linalg.norm(mesh.triangles_center - back, axis=1) > 30.0
    trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False).export(tmp_path / "back.ply")
    rb = find_landmarks(prepare_scan(tmp_path / "back.ply"))
    assert not any("scanner hole" in w for s in ("left", "right") for w in rb.landmarks[f"axilla_{s}"].warnings)
    clean = find_landmarks(prepare_scan(average_path))
    assert not any("scanner hole" in w for s in ("left", "right") for w in clean.landmarks[f"axilla_{s}"].warnings)
