"""scanblock.tuning, the calibrate command: a profile calibrated from real
landmark files or scans moving the points it should, its inputs and its user
errors."""

import csv
import json
import subprocess
import sys

import pytest

from landmarks import find_landmarks, load_profile


def _run(*args):
    return subprocess.run([sys.executable, "-m", "scanblock", *map(str, args)],
                          capture_output=True, text=True, timeout=600)


def test_cli_calibrates_from_landmark_files_and_the_profile_moves_the_points(sample_paths, tmp_path,
                                                                             sample_scans, landmark_results):
    results = {}
    for p in sample_paths:
        res = landmark_results[p.stem]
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
    scan = sample_scans[sample_paths[1].stem]
    res = find_landmarks(scan, profile=str(out))
    base = results[sample_paths[1].stem]
    assert res.landmarks["back_neck"].position[2] == pytest.approx(base.landmarks["back_neck"].position[2] - 12.0,
                                                                  abs=1e-3)
    assert res.landmarks["bust_left"].position[2] == pytest.approx(base.landmarks["bust_left"].position[2] + 5.0,
                                                                  abs=1e-3)
    assert res.landmarks["back_neck"].uncorrected == base.landmarks["back_neck"].position
    assert {c.landmark for c in res.corrections} == {"back_neck", "bust_left"}
    # landmark files were found with their own parameters: --set is for scans
    r = _run("calibrate", tmp_path, "--reference", ref, "--units", "cm", "--out", tmp_path / "s.toml",
             "--set", "waist.side_points=widest")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--set applies to scans" in r.stderr
    assert not (tmp_path / "s.toml").exists()


def test_cli_calibrate_user_errors(tmp_path, sample_paths):
    ref = tmp_path / "ref.csv"
    ref.write_text("subject,back_neck\nnobody,1360\n")
    (tmp_path / "lm").mkdir()
    r = _run("calibrate", tmp_path / "lm", "--reference", ref, "--out", tmp_path / "p.toml")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "calibration needs" in r.stderr
    assert not (tmp_path / "p.toml").exists()
    r = _run("calibrate", tmp_path / "missing", "--reference", ref, "--out", tmp_path / "p.toml")
    assert r.returncode == 2 and "no such file" in r.stderr and not (tmp_path / "p.toml").exists()
    r = _run("calibrate", tmp_path / "lm", "--reference", ref, "--out", tmp_path / "p.toml", "--groupings", "all,posture")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "groupings" in r.stderr
    ref.write_text("subject,height\nx,1\n")
    r = _run("calibrate", tmp_path / "lm", "--reference", ref, "--out", tmp_path / "p.toml")
    assert r.returncode == 2 and "no landmark columns" in r.stderr


def test_cli_calibrates_the_girth_deviation_from_scans(sample_paths, tmp_path, sample_scans, landmark_results):
    from landmarks.neck import deviation_sweep

    # reference: the back and side neck points that a 17 % deviation finds
    ref = tmp_path / "ref.csv"
    rows, mixed = [], []
    for p in sample_paths:
        res = landmark_results[p.stem]
        z = deviation_sweep(res.body, res.params.neck, (0.17,))[0.17]
        rows.append([p.stem] + [f"{z[k]:.3f}" for k in ("back_neck", "side_neck_left", "side_neck_right")])
        # the side neck points as found (9 %): nothing to tune for them
        mixed.append(rows[-1][:2] + [f"{res.landmarks[k].position[2]:.3f}" for k in ("side_neck_left", "side_neck_right")])
    header = ["subject", "back_neck", "side_neck_left", "side_neck_right"]
    with open(ref, "w", newline="") as fh:
        csv.writer(fh).writerows([header] + rows)
    with open(tmp_path / "mixed.csv", "w", newline="") as fh:
        csv.writer(fh).writerows([header] + mixed)
    r3 = _run("calibrate", *sample_paths, "--reference", tmp_path / "mixed.csv", "--out", tmp_path / "m.toml")
    assert r3.returncode == 0, r3.stderr
    assert "neck.girth_deviation = 0.17 (back_neck); side_neck_left, side_neck_right: kept the 9%" in r3.stdout
    assert [r.landmarks for r in load_profile(str(tmp_path / "m.toml")).rules if r.parameter is not None] == [
        ("back_neck",)]
    out = tmp_path / "scanner.toml"
    r = _run("calibrate", *sample_paths, "--reference", ref, "--out", out, "--set", "waist.side_points=widest")
    assert r.returncode == 0, r.stderr
    # the scans were landmarked with it, and the profile keeps it
    assert load_profile(str(out)).parameters == (("waist.side_points", "widest"),)
    assert "neck.girth_deviation = 0.17 (back_neck)" in r.stdout
    assert [r.landmarks for r in load_profile(str(out)).rules if r.parameter is not None] == [
        ("back_neck",), ("side_neck_left", "side_neck_right")]
    r2 = _run("calibrate", *sample_paths, "--reference", ref, "--out", tmp_path / "joint.toml", "--tune-together")
    assert r2.returncode == 0, r2.stderr
    assert [len(r.landmarks) for r in load_profile(str(tmp_path / "joint.toml")).rules if r.parameter is not None] == [3]
    res = find_landmarks(sample_scans[sample_paths[0].stem], profile=str(out))
    want = {k: float(v) for k, v in zip(("back_neck", "side_neck_left", "side_neck_right"), rows[0][1:])}
    for k, z in want.items():
        assert res.landmarks[k].position[2] == pytest.approx(z, abs=0.01)
        assert res.landmarks[k].uncorrected is not None


def test_calibration_inputs_split_scans_from_landmark_files(tmp_path, sample_paths):
    from scanblock.tuning import calibration_inputs

    scans = tmp_path / "scans"
    (scans / "sub").mkdir(parents=True)
    (scans / "a.ply").write_bytes(sample_paths[0].read_bytes())
    (scans / "sub" / "b.stl").write_text("solid x\nendsolid x\n")
    (scans / "heights.csv").write_text("subject,back_neck\na,1\n")      # a table, not a point cloud
    lm = tmp_path / "lm"
    lm.mkdir()
    (lm / "a.json").write_text("{}")
    (lm / "a.ply").write_text("ply")                                    # beside landmark files: not a scan
    got_scans, got_files = calibration_inputs([scans, lm, sample_paths[1]])
    assert got_scans == [scans / "a.ply", scans / "sub" / "b.stl", sample_paths[1]]
    assert got_files == [lm / "a.json"]


def test_a_set_that_contradicts_the_profile_is_refused(sample_paths, tmp_path):
    # sizestream's corrections were calibrated with the widest-point side waist
    out = tmp_path / "lm.json"
    r = _run("landmarks", sample_paths[0], "--profile", "sizestream", "--set", "waist.side_points=half_depth",
             "--json", out)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "conflicts with profile sizestream" in r.stderr
    assert not out.exists()
    r = _run("landmarks", sample_paths[0], "--profile", "sizestream", "--set", "waist.side_points=widest",
             "--json", out)
    assert r.returncode == 0, r.stderr
    assert json.loads(out.read_text())["parameters"]["waist"]["side_points"] == "widest"
