"""Calibration profiles: known offsets recovered from synthetic differences, and
a profile calibrated from real landmark files moving the points it should."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from landmarks import find_landmarks, load_profile
from landmarks.calibrate import CalibrationParams, Sample, apply_heights, calibrate, profile_to_toml
from surfacing import prepare_scan


def _samples(seed=0):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(15):
        bmi = ("thin", "normal", "obese")[i % 3]
        ref = {"back_neck": 1360.0 + rng.normal(0, 20), "bust_left": 1150.0 + rng.normal(0, 20),
               "shoulder_left": 1300.0 + rng.normal(0, 20)}
        meas = {"back_neck": ref["back_neck"] + 12.0 + rng.normal(0, 1.0),
                "bust_left": ref["bust_left"] + {"thin": 10.0, "normal": 0.0, "obese": -8.0}[bmi] + rng.normal(0, 0.5),
                "shoulder_left": ref["shoulder_left"] + rng.normal(0, 1.0)}
        out.append(Sample(f"s{i}", {"bmi": bmi, "neck": ("forward", "normal")[i % 2]}, meas, ref))
    return out


def test_known_offsets_are_recovered():
    prof = calibrate(_samples())
    rules = {(r.landmarks[0], r.factor, r.group): r.offset_mm for r in prof.rules}
    # one offset for every body where the difference is the same for all
    assert rules[("back_neck", "all", "all")][2] == pytest.approx(-12.0, abs=1.0)
    # per BMI group where it depends on BMI; the normal group has none to correct
    assert rules[("bust_left", "bmi", "thin")][2] == pytest.approx(-10.0, abs=0.6)
    assert rules[("bust_left", "bmi", "obese")][2] == pytest.approx(8.0, abs=0.6)
    assert ("bust_left", "bmi", "normal") not in rules
    # no significant difference, no rule
    assert not [k for k in rules if k[0] == "shoulder_left"]
    # corrected heights: the group differences are gone
    for s in _samples(1):
        z = apply_heights(prof, s.groups, s.measured)
        assert abs(z["bust_left"] - s.reference["bust_left"]) < 3.0
        assert abs(z["back_neck"] - s.reference["back_neck"]) < 4.0


def test_thresholds_and_toml_round_trip(tmp_path):
    # a stricter p keeps fewer rules; groups smaller than min_group_n get none
    loose = calibrate(_samples(), params=CalibrationParams(max_p=0.5))
    strict = calibrate(_samples(), params=CalibrationParams(max_p=1e-12))
    assert len(strict.rules) < len(loose.rules)
    assert not calibrate(_samples(), params=CalibrationParams(min_group_n=20)).rules
    f = tmp_path / "p.toml"
    f.write_text(profile_to_toml(loose))
    back = load_profile(str(f))
    assert back.rules == loose.rules and back.name == loose.name


def _run(*args):
    return subprocess.run([sys.executable, "-m", "scanblock", *map(str, args)],
                          capture_output=True, text=True, timeout=600)


def test_cli_calibrates_from_landmark_files_and_the_profile_moves_the_points(sample_paths, tmp_path):
    results = {}
    for p in sample_paths:
        res = find_landmarks(prepare_scan(p))
        (tmp_path / f"{p.stem}.json").write_text(json.dumps(res.to_dict()))
        results[p.stem] = res
    # reference heights: back neck 12 mm below and bust 5 mm above what was found
    ref = tmp_path / "ref.csv"
    with open(ref, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["subject", "back_neck", "bust_left", "note"])
        for name, res in results.items():
            w.writerow([name, f"{(res.landmarks['back_neck'].position[2] - 12.0) / 10:.4f}",
                        f"{(res.landmarks['bust_left'].position[2] + 5.0) / 10:.4f}", "x"])
    out = tmp_path / "myscanner.toml"
    r = _run("calibrate", tmp_path, "--reference", ref, "--units", "cm", "--out", out)
    assert r.returncode == 0, r.stderr
    assert "back_neck" in r.stdout and out.is_file()
    prof = load_profile(str(out))
    assert prof.name == "myscanner"
    scan = prepare_scan(sample_paths[1])
    res = find_landmarks(scan, profile=str(out))
    base = results[sample_paths[1].stem]
    assert res.landmarks["back_neck"].position[2] == pytest.approx(base.landmarks["back_neck"].position[2] - 12.0,
                                                                  abs=1e-3)
    assert res.landmarks["bust_left"].position[2] == pytest.approx(base.landmarks["bust_left"].position[2] + 5.0,
                                                                  abs=1e-3)
    assert res.landmarks["back_neck"].uncorrected == base.landmarks["back_neck"].position
    assert {c.landmark for c in res.corrections} == {"back_neck", "bust_left"}


def test_cli_calibrate_user_errors(tmp_path, sample_paths):
    ref = tmp_path / "ref.csv"
    ref.write_text("subject,back_neck\nnobody,1360\n")
    (tmp_path / "lm").mkdir()
    r = _run("calibrate", tmp_path / "lm", "--reference", ref, "--out", tmp_path / "p.toml")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "calibration needs" in r.stderr
    assert not (tmp_path / "p.toml").exists()
    r = _run("calibrate", tmp_path / "missing", "--reference", ref, "--out", tmp_path / "p.toml")
    assert r.returncode == 2 and "no such file" in r.stderr and not (tmp_path / "p.toml").exists()
    ref.write_text("subject,height\nx,1\n")
    r = _run("calibrate", tmp_path / "lm", "--reference", ref, "--out", tmp_path / "p.toml")
    assert r.returncode == 2 and "no landmark columns" in r.stderr
