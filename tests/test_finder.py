"""landmarks.finder: every landmark found on the bundled samples, symmetric and in
anatomical order, their heights near vertex-defined references, frames and
units carried through, missing landmarks with reasons, and a profile's
parameter rules.

The references (examples/data/reference_landmarks.json) are anny template
vertices placed at the anatomical landmarks (examples/reference_landmarks.py)
and checked on renders.  The study's geometric definitions do not coincide with
the anatomical ones everywhere, so the bounds are the current accuracy with a
margin: they catch regressions, they do not claim the ISO 20685 target (see
benchmarks/accuracy.py for the full tables).
"""

import json
from pathlib import Path

import numpy as np
import pytest
import trimesh

from landmarks import LANDMARK_IDS, LandmarkParams, find_landmarks
from surfacing import RawScan, load_scan, prepare_scan

REF = json.loads((Path(__file__).parent.parent / "examples" / "data" / "reference_landmarks.json").read_text())


@pytest.fixture(scope="module")
def results(landmark_results):
    return landmark_results


def test_ids_are_the_study_set():
    assert len(LANDMARK_IDS) == 26 and len(set(LANDMARK_IDS)) == 26
    for k in ("back_neck", "front_neck", "back_waist", "front_waist", "bust_left", "scapular_right",
              "back_protrusion_left", "front_mid_axilla_right", "back_axilla_fold_left"):
        assert k in LANDMARK_IDS


def test_every_landmark_found_on_every_sample(results):
    for name, r in results.items():
        missing = {k: l.missing_reason for k, l in r.landmarks.items() if not l.found}
        assert not missing, (name, missing)


def test_left_and_right_mirror(results):
    # the sample bodies are mirror-symmetric about x = 0
    for r in results.values():
        for k in LANDMARK_IDS:
            if k.endswith("_left"):
                a = np.array(r.landmarks[k].position)
                b = np.array(r.landmarks[k[:-5] + "_right"].position)
                # the axilla is the bottom of a flat U: its depth (y) is the least well conditioned
                tol = np.array([1.5, 2.5, 1.5]) if k.startswith("axilla") else 1.5
                assert (np.abs(a * [-1, 1, 1] - b) < tol).all(), k


def test_anatomical_order(results):
    for r in results.values():
        z = {k: l.position[2] for k, l in r.landmarks.items()}
        y = {k: l.position[1] for k, l in r.landmarks.items()}
        x = {k: l.position[0] for k, l in r.landmarks.items()}
        assert z["back_neck"] > z["front_neck"]
        assert z["side_neck_left"] > z["shoulder_left"] > z["front_mid_axilla_left"] > z["front_axilla_fold_left"]
        assert z["front_axilla_fold_left"] > z["axilla_left"] > z["bust_left"] > z["front_waist"]
        assert y["front_neck"] < y["side_neck_left"] < y["back_neck"]
        assert y["front_axilla_fold_left"] < y["axilla_left"] < y["back_axilla_fold_left"]
        assert y["front_waist"] < y["side_waist_left"] < y["back_waist"]
        assert y["bust_left"] < y["front_axilla_fold_left"]
        assert x["shoulder_left"] > x["side_neck_left"] > 0
        # every bilateral point on its own side (a swap is mirror-consistent)
        for k in x:
            if k.endswith("_left"):
                assert x[k] > 10.0 and x[k.replace("_left", "_right")] < -10.0, k
        assert abs(x["back_neck"]) < 1 and abs(x["front_waist"]) < 1
        assert z["side_neck_left"] > z["scapular_left"] > z["back_waist"]
        assert y["back_protrusion_left"] > y["back_waist"]


# landmark prefix -> largest allowed |height error| in mm on the three samples
BOUNDS = {
    # front neck: thin bodies sit about 25 mm low without calibration (a steady offset
    # on the 50 test scans, which a calibration profile removes); heavy ones, whose first
    # point lies on the sternum, are sought again above front_max_drop_fraction, ~20 mm high
    # shoulder: the shoulder's ridge line bends 8-9 mm below the anny reference vertex (over
    # the acromion) on the generated test scans (SD 7 mm; 11 and 14 mm on two samples), a
    # definition offset the anny profile removes; on real scans it agrees with Size Stream's
    # axilla: the references are the study's (the lowest point of the armscye curve); the
    # default axilla, the armpit's crease, lies 10-35 mm above it (study's own: next test)
    "back_neck": 20.0, "front_neck": 30.0, "side_neck": 30.0, "shoulder": 18.0,
    "front_axilla_fold": 20.0, "back_axilla_fold": 10.0, "bust": 10.0, "back_waist": 30.0,
}


@pytest.mark.parametrize("name", ["female_thin", "female_average", "female_high_bmi"])
def test_heights_near_references(sample_paths, sample_scans, landmark_results, name):
    path = [p for p in sample_paths if p.stem == name][0]
    scan = sample_scans[path.stem]
    res = landmark_results[path.stem]
    ref = {k: np.asarray(v["position_mm"]) for k, v in REF["samples"][path.name]["landmarks"].items()}
    checked = 0
    for lid, pos in ref.items():
        prefix = lid.replace("_left", "").replace("_right", "")
        if prefix not in BOUNDS:
            continue
        truth = scan.frame.to_canonical(pos[None])[0]
        got = np.asarray(res.landmarks[lid].position)
        assert abs(got[2] - truth[2]) <= BOUNDS[prefix], (lid, got[2] - truth[2])
        checked += 1
    assert checked >= 13
    for side in ("left", "right"):
        rise = res.landmarks[f"axilla_{side}"].position[2] - scan.frame.to_canonical(ref[f"axilla_{side}"][None])[0][2]
        assert 10.0 <= rise <= 35.0, (side, rise)
    # bust points: close in 3D too (the nipple cap centre)
    for side in ("left", "right"):
        truth = scan.frame.to_canonical(ref[f"bust_{side}"][None])[0]
        assert np.linalg.norm(np.asarray(res.landmarks[f"bust_{side}"].position) - truth) < 12.0


@pytest.mark.parametrize("name", ["female_thin", "female_average", "female_high_bmi"])
def test_the_study_axilla_is_near_its_reference(sample_paths, sample_scans, name):
    """With axilla_notch_fraction 0 the axilla is the study's, the lowest point of
    the armscye curve: within 8 mm of the sample's vertex-defined armpit."""
    path = [p for p in sample_paths if p.stem == name][0]
    scan = sample_scans[name]
    res = find_landmarks(scan, LandmarkParams().with_overrides({"armscye.axilla_notch_fraction": 0.0}))
    for side in ("left", "right"):
        lid = f"axilla_{side}"
        truth = scan.frame.to_canonical(np.asarray(REF["samples"][path.name]["landmarks"][lid]["position_mm"])[None])[0]
        assert res.landmarks[lid].method == "lowest point of the armscye curve"
        assert abs(res.landmarks[lid].position[2] - truth[2]) <= 8.0, (lid, res.landmarks[lid].position[2] - truth[2])


def test_frames_and_units_carry_through(average_path, results):
    raw = load_scan(average_path)
    a = np.radians(12.0)
    rot = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]]) @ np.array(
        [[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    v = 1e-3 * (raw.vertices @ rot.T) + [0.3, 1.0, -0.2]
    r = find_landmarks(prepare_scan(RawScan(v, raw.faces, "m.ply", "ply")))
    base = results["female_average"]
    assert r.scan.frame.units == "m" and r.scan.frame.up == "+y"
    d = r.to_dict()
    for k in LANDMARK_IDS:
        # the crease height is interpolated where the notch depth crosses a fraction
        # of it: a few hundredths of a mm of depth from the resampled mesh move it more
        tol = 0.5 if k.startswith("axilla") else 0.05
        assert np.abs(np.array(r.landmarks[k].position) - base.landmarks[k].position).max() < tol, k
        # scan-frame output is the canonical point mapped back into the file's frame (metres)
        q = base.scan.frame.to_scan(np.array([base.landmarks[k].position]))[0]  # in the sample file
        expect = (rot @ q) * 1e-3 + [0.3, 1.0, -0.2]
        assert np.abs(np.array(d["landmarks"][k]) - expect).max() < 2e-3 * tol, k


def test_missing_landmarks_have_reasons_and_the_rest_is_found(average_path, tmp_path):
    # cut the arms off (up to the armpits' inner sides: a cut at 150 mm leaves the inner
    # upper arms, whose armpits are found with a hole warning): the armscye landmarks
    # cannot be found, the others still are
    m = trimesh.load(average_path, process=False)
    c = m.triangles_center
    keep = ~((np.abs(c[:, 0]) > 140) & (c[:, 2] < 1300))
    r = find_landmarks(prepare_scan(RawScan(m.vertices, m.faces[keep], "noarms", "ply")))
    missing = {k: l.missing_reason for k, l in r.landmarks.items() if not l.found}
    assert "axilla_left" in missing and missing["axilla_left"]
    for k in ("back_neck", "front_neck", "side_neck_left", "back_waist", "front_waist", "side_waist_right"):
        assert r.landmarks[k].found, k
    d = r.to_dict()
    assert set(d["missing"]) == set(missing)
    assert not set(d["landmarks"]) & set(missing)


def test_a_profile_with_a_deviation_per_point_set_moves_each_set(sample_scans, landmark_results):
    from landmarks.corrections import CorrectionRule, Profile
    from landmarks.neck import deviation_sweep

    scan = sample_scans["female_average"]
    base = landmark_results["female_average"]
    sweep = deviation_sweep(base.body, base.params.neck, (0.17, 0.25))
    assert abs(sweep[0.17]["back_neck"] - sweep[0.25]["back_neck"]) > 1.0  # the two values differ here
    prof = Profile("split", "", (
        CorrectionRule("all", "all", ("back_neck",), parameter="neck.girth_deviation", value=0.17),
        CorrectionRule("all", "all", ("side_neck_left", "side_neck_right"), parameter="neck.girth_deviation",
                       value=0.25)))
    res = find_landmarks(scan, profile=prof)
    assert res.landmarks["back_neck"].position[2] == pytest.approx(sweep[0.17]["back_neck"], abs=1e-6)
    for k in ("side_neck_left", "side_neck_right"):
        assert res.landmarks[k].position[2] == pytest.approx(sweep[0.25][k], abs=1e-6)
        assert res.landmarks[k].uncorrected[2] == pytest.approx(base.landmarks[k].position[2], abs=1e-6)
    # the rules move points, not the neck line found with the method's own deviation
    assert res.curves["neck_line"].girth == pytest.approx(base.curves["neck_line"].girth, abs=1e-9)
    # a rule sets heights: across the body the side neck points stay near where the method found
    # them, on the surface, while the 25 % run's own points lie out over the shoulders
    import trimesh

    from landmarks.neck import find_neck

    own = find_neck(base.body, base.params.neck, 0.25).landmarks
    mesh = trimesh.Trimesh(scan.vertices, scan.faces, process=False)
    for k in ("side_neck_left", "side_neck_right"):
        got, unc = np.asarray(res.landmarks[k].position), np.asarray(res.landmarks[k].uncorrected)
        assert trimesh.proximity.closest_point(mesh, got[None])[1][0] < 1.0
        assert abs(own[k].position[0]) - abs(unc[0]) > 2.0 * max(abs(got[0]) - abs(unc[0]), 1.0)
