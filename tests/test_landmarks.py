"""Landmarks on the bundled samples: completeness, symmetry, frames, corrections."""

import json
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from landmarks import LANDMARK_IDS, LandmarkParams, find_landmarks, load_profile
from surfacing import ParameterError, RawScan, load_scan, prepare_scan


@pytest.fixture(scope="module")
def results(sample_paths):
    return {p.stem: find_landmarks(prepare_scan(p)) for p in sample_paths}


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
                assert np.abs(a * [-1, 1, 1] - b).max() < 1.5, k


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


def test_bmi_from_volume_matches_the_generated_bodies(results):
    # make_sample_scans.py tuned the bodies to BMI 17.5 / 22 / 29.5 (volume x 1010 kg/m^3)
    want = {"female_thin": 17.5, "female_average": 22.0, "female_high_bmi": 29.5}
    for name, r in results.items():
        assert r.factors.bmi == pytest.approx(want[name], abs=0.2)
    assert [results[n].factors.groups["bmi"] for n in want] == ["thin", "normal", "obese"]
    # the samples hold their arms apart (make_sample_scans.py's A pose): measured
    # gaps are positive and put every body in the "apart" group
    for r in results.values():
        assert r.factors.arm_gap_mm is not None and r.factors.arm_gap_mm > 5.0
        assert r.factors.groups["arms"] == "apart"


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
        assert np.abs(np.array(r.landmarks[k].position) - base.landmarks[k].position).max() < 0.05, k
        # scan-frame output is the canonical point mapped back into the file's frame (metres)
        q = base.scan.frame.to_scan(np.array([base.landmarks[k].position]))[0]  # in the sample file
        expect = (rot @ q) * 1e-3 + [0.3, 1.0, -0.2]
        assert np.abs(np.array(d["landmarks"][k]) - expect).max() < 1e-4, k


def test_study_profile_corrections(sample_paths, results):
    thin = find_landmarks(results["female_thin"].scan, profile="study")
    assert thin.factors.groups["bmi"] == "thin"
    axl = thin.landmarks["axilla_left"]
    assert axl.position[2] - axl.uncorrected[2] == pytest.approx(37.0)
    assert any(c.landmark == "back_neck" and "girth_deviation" in c.note for c in thin.corrections)
    # the thin group's 11 % never puts the back neck higher than 9 % does
    assert thin.landmarks["back_neck"].position[2] <= results["female_thin"].landmarks["back_neck"].position[2]
    obese = find_landmarks(results["female_high_bmi"].scan, profile="study")
    assert obese.landmarks["axilla_right"].position[2] - obese.landmarks["axilla_right"].uncorrected[2] == \
        pytest.approx(68.0)
    none = results["female_average"]
    assert none.profile == "none" and none.corrections == ()
    assert all(l.position == l.uncorrected for l in none.landmarks.values())


def test_custom_profile_and_parameters(tmp_path, results):
    prof = tmp_path / "scanner.toml"
    prof.write_text('name = "booth"\n[[correction]]\nfactor = "bmi"\ngroup = "normal"\n'
                    'landmarks = ["bust_left"]\noffset_mm = [0.0, 0.0, 5.0]\n')
    scan = results["female_average"].scan
    r = find_landmarks(scan, profile=load_profile(str(prof)))
    assert r.profile == "booth"
    assert r.landmarks["bust_left"].position[2] - r.landmarks["bust_left"].uncorrected[2] == pytest.approx(5.0)
    # turning the bust contour back to the coronal plane draws the bust point toward the centre
    coronal = find_landmarks(scan, LandmarkParams().with_overrides({"bust.contour_angle_deg": 0.0}))
    assert coronal.landmarks["bust_left"].position[0] < results["female_average"].landmarks["bust_left"].position[0] - 5
    bad = tmp_path / "bad.toml"
    bad.write_text('[[correction]]\nfactor = "height"\ngroup = "x"\nlandmarks = ["bust_left"]\noffset_mm=[0,0,1]\n')
    with pytest.raises(ParameterError):
        load_profile(str(bad))
    # a group the factor does not have (the algorithm says "close", not "touching")
    bad.write_text('[[correction]]\nfactor = "arms"\ngroup = "touching"\nlandmarks = ["shoulder_left"]\n'
                   'offset_mm=[0,0,-3]\n')
    with pytest.raises(ParameterError, match="close, apart"):
        load_profile(str(bad))
    with pytest.raises(ParameterError):
        LandmarkParams().with_overrides({"bust.no_such": 1})


def test_missing_landmarks_have_reasons_and_the_rest_is_found(average_path, tmp_path):
    # cut the arms off: the armscye landmarks cannot be found, the others still are
    m = trimesh.load(average_path, process=False)
    c = m.triangles_center
    keep = ~((np.abs(c[:, 0]) > 150) & (c[:, 2] < 1300))
    r = find_landmarks(prepare_scan(RawScan(m.vertices, m.faces[keep], "noarms", "ply")))
    missing = {k: l.missing_reason for k, l in r.landmarks.items() if not l.found}
    assert "axilla_left" in missing and missing["axilla_left"]
    for k in ("back_neck", "front_neck", "side_neck_left", "back_waist", "front_waist", "side_waist_right"):
        assert r.landmarks[k].found, k
    d = r.to_dict()
    assert set(d["missing"]) == set(missing)
    assert not set(d["landmarks"]) & set(missing)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "scanblock", *map(str, args)],
                          capture_output=True, text=True, timeout=600)


def test_cli_landmarks(tmp_path, average_path):
    cfg = tmp_path / "cfg.toml"
    cfg.write_text("[bust]\ncontour_angle_deg = 30.0\n")
    r = _cli("landmarks", average_path, "--json", tmp_path / "l.json", "--csv", tmp_path / "l.csv",
             "--config", cfg, "--profile", "study", "--weight", "56.3", "--set", "neck.tilt_max_deg=25")
    assert r.returncode == 0, r.stderr
    d = json.loads((tmp_path / "l.json").read_text())
    assert d["schema"] == "scanblock.landmarks/0.1" and d["units"] == "mm" and d["profile"] == "study"
    assert len(d["landmarks"]) == 26
    assert d["parameters"]["bust"]["contour_angle_deg"] == 30.0
    assert d["parameters"]["neck"]["tilt_max_deg"] == 25.0
    assert d["shape"]["bmi_source"] == "weight given"
    assert d["shape"]["bmi"] == pytest.approx(56.3 / 1.6**2, rel=1e-3)
    rows = (tmp_path / "l.csv").read_text().splitlines()
    assert len(rows) == 27 and rows[0].startswith("id,x,y,z")
    for bad in (["--profile", "nosuch"], ["--weight", "-3"], ["--config", tmp_path / "none.toml"],
                ["--set", "neck"], ["--set", "neck.tilt_max_deg=abc"]):
        out = tmp_path / "never.json"
        r = _cli("landmarks", average_path, "--json", out, *bad)
        assert r.returncode == 2, bad
        assert len(r.stderr.strip().splitlines()) == 1 and r.stderr.startswith("scanblock: error:")
        assert not out.exists()


def test_default_configuration_round_trips(tmp_path):
    r = _cli("defaults")
    assert r.returncode == 0 and "[neck]" in r.stdout and "contour_angle_deg = 35.0" in r.stdout
    assert "girth_deviation = 0.09" in r.stdout and "fold_threshold_mm = 0.8" in r.stdout
    cfg = tmp_path / "d.toml"
    cfg.write_text(r.stdout)
    assert LandmarkParams.from_toml(cfg) == LandmarkParams()
    cfg.write_text(r.stdout.replace("tilt_step_deg = 1.0", "tilt_step_deg = 2.0"))
    assert LandmarkParams.from_toml(cfg).neck.tilt_step_deg == 2.0


def test_neck_deviation_reference(results):
    scan = results["female_average"].scan
    horiz = find_landmarks(scan, LandmarkParams().with_overrides({"neck.deviation_reference": "horizontal"}))
    tilted = results["female_average"]
    # a deviation measured from the (longer) horizontal minimum admits lower sections
    assert horiz.landmarks["back_neck"].position[2] < tilted.landmarks["back_neck"].position[2] - 2.0
    with pytest.raises(ParameterError):
        LandmarkParams().with_overrides({"neck.deviation_reference": "sideways"})


def test_coronal_armpit_agrees_with_the_separated_arm(results):
    # the fallback for arms touching the torso finds the same armpit where both apply
    from landmarks import ArmscyeParams, Body
    from landmarks.armscye import coronal_axilla, temporary_axilla

    for name in ("female_thin", "female_average", "female_high_bmi"):
        body = Body(results[name].scan)
        for side in ("left", "right"):
            a = temporary_axilla(body, side, ArmscyeParams())
            b = coronal_axilla(body, side, ArmscyeParams())
            assert a is not None and b is not None
            assert abs(a[2] - b[2]) < 5.0 and abs(a[0] - b[0]) < 3.0, (name, side, a, b)
