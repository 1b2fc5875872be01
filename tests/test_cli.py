"""scanblock.cli: the main job (``run``), ``info``, ``landmarks`` and ``measure`` on a
bundled sample, their files read back independently, and their user errors."""

import json
import subprocess
import sys

import numpy as np
import pytest

from landmarks import CATALOGUE


def _run(*args):
    return subprocess.run([sys.executable, "-m", "scanblock", *map(str, args)],
                          capture_output=True, text=True, timeout=600)


def test_version_and_help():
    r = _run("--version")
    assert r.returncode == 0 and r.stdout.startswith("scanblock ")
    r = _run("--help")
    assert r.returncode == 0 and "sections" in r.stdout and "run" in r.stdout


def test_run_writes_sections_and_picture(tmp_path, average_path):
    out = tmp_path / "out"
    r = _run("run", average_path, "--out", out)
    assert r.returncode == 0, r.stderr
    data = json.loads((out / "sections.json").read_text())
    assert data["schema"].startswith("scanblock.sections/")
    assert data["units"] == "mm"
    secs = data["sections"]
    assert len(secs) > 300
    h = np.array([s["height_mm"] for s in secs])
    assert np.allclose(np.diff(h), 2.0)  # the study's 2 mm spacing
    assert h[0] == pytest.approx(data["crotch_height_mm"] + 2.0)
    assert h[-1] > data["stature_mm"] - 3.0
    # the scan-frame control points are the canonical ones mapped back exactly
    m = np.array(data["frame"]["canonical_to_scan"])
    c = np.array(secs[100]["control_points"])
    back = (m[:3, :3] @ c.T).T + m[:3, 3]
    assert np.abs(back - np.array(secs[100]["control_points_scan"])).max() < 1e-3
    # girths are plausible for a woman: waist-level loop between 550 and 1100 mm
    g = {round(s["height_mm"]): s["girth_mm"] for s in secs}
    assert all(550 < g[k] < 1100 for k in g if 950 < k < 1050)
    # the CSV agrees with the JSON
    rows = (out / "sections.csv").read_text().splitlines()
    assert rows[0].startswith("height_mm,girth_mm")
    assert len(rows) == len(secs) + 1
    # the picture is a real PNG, read back by a second library
    import matplotlib.image as mpimg

    img = mpimg.imread(out / "sections.png")
    assert img.shape[0] > 500 and img.shape[1] > 1000
    assert img[..., :3].std() > 0.05  # not blank
    # a used folder: refused in one line, before any work, unless --overwrite
    before = sorted(p.name for p in out.iterdir())
    r = _run("run", average_path, "--out", out)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--overwrite" in r.stderr
    assert sorted(p.name for p in out.iterdir()) == before
    # with it, what the earlier run wrote goes first (a file of another subject, the
    # picture this run skips); a file no run wrote stays
    manifest = json.loads((out / ".scanblock-run.json").read_text())
    assert "sections.png" in manifest["files"] and manifest["scan"] == str(average_path.resolve())
    (out / "someone_else.smis").write_text("<smis/>")
    (out / "notes.txt").write_text("mine")
    manifest["files"].append("someone_else.smis")
    (out / ".scanblock-run.json").write_text(json.dumps(manifest))
    r = _run("run", average_path, "--out", out, "--overwrite", "--no-picture")
    assert r.returncode == 0, r.stderr
    left = {p.name for p in out.iterdir()}
    assert "someone_else.smis" not in left and "sections.png" not in left
    assert (out / "notes.txt").read_text() == "mine" and "landmarks.json" in left
    assert "notes.txt" not in json.loads((out / ".scanblock-run.json").read_text())["files"]


def test_info_reports_frame(average_path):
    r = _run("info", average_path)
    assert r.returncode == 0
    info = json.loads(r.stdout)
    assert info["frame"]["units"] == "mm" and info["frame"]["up"] == "+z"
    assert 1500 < info["stature_mm"] < 1700


def test_landmarks_and_measurements_do_not_load_the_cad_kernel(tmp_path, average_path):
    code = ("import sys; from scanblock.cli import main; "
            f"main(['measure', {str(average_path)!r}, '--csv', {str(tmp_path / 'm.csv')!r}]); "
            "print(sorted(m for m in ('build123d', 'OCP', 'cadquery') if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]"
    assert (tmp_path / "m.csv").is_file()


def test_run_on_a_point_cloud_writes_what_it_can(tmp_path, average_path):
    import trimesh

    m = trimesh.load(average_path, process=False)
    cloud = tmp_path / "cloud.ply"
    # a cloud as dense as a scanner's (the sample's own vertices are too sparse on the legs to mesh)
    trimesh.PointCloud(trimesh.sample.sample_surface_even(m, 40000, seed=3)[0]).export(cloud)
    r = _run("run", cloud, "--out", tmp_path / "o", "--no-picture")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "o"
    for name in ("landmarks.json", "measurements.json", "body.step", "body.3dm", "report.html"):
        assert (out / name).is_file(), name
    if "no bodice block" in r.stderr:
        assert not (out / "block.dxf").exists() and "no bodice block" in (out / "report.html").read_text()
    else:
        assert (out / "block.dxf").is_file()


def test_cli_landmarks(tmp_path, average_path):
    cfg = tmp_path / "cfg.toml"
    cfg.write_text("[bust]\ncontour_angle_deg = 30.0\n")
    r = _run("landmarks", average_path, "--json", tmp_path / "l.json", "--csv", tmp_path / "l.csv",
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
        r = _run("landmarks", average_path, "--json", out, *bad)
        assert r.returncode == 2, bad
        assert len(r.stderr.strip().splitlines()) == 1 and r.stderr.startswith("scanblock: error:")
        assert not out.exists()


def test_cli_measure_writes_every_file(tmp_path, average_path):
    out = {k: tmp_path / f"m.{k}" for k in ("json", "csv", "smis", "vit", "fs")}
    cmd = [sys.executable, "-m", "scanblock.cli", "measure", str(average_path), "--json", str(out["json"]),
           "--csv", str(out["csv"]), "--seamly2d", str(out["smis"]), "--valentina", str(out["vit"]),
           "--freesewing", str(out["fs"])]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    data = json.loads(out["json"].read_text())
    assert data["schema"] == "scanblock.measurements/0.1"
    assert data["landmarks"]["schema"] == "scanblock.landmarks/0.1"
    assert data["measurements"]["bust_girth"]["kind"] == "large_girth"
    rows = out["csv"].read_text().splitlines()
    assert rows[0].startswith("id,value") and len(rows) == len(CATALOGUE) + 1
    # the .smis and the .vit: the measurements with a known name, and the others as custom "@id" ones
    known = sum(d.seamly2d is not None for d in CATALOGUE.values())
    assert known > 20
    for k in ("smis", "vit"):
        text = out[k].read_text()
        assert text.count("<m ") == len(CATALOGUE) and 'name="@bust_front"' in text and 'name="bust_circ"' in text
    assert "<vit>" in out["vit"].read_text() and "<smis>" in out["smis"].read_text()
    fs = json.loads(out["fs"].read_text())
    assert fs["measurements"]["chest"] == pytest.approx(data["measurements"]["bust_girth"]["value"], abs=0.05)
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "measure", str(tmp_path / "nope.ply"),
                        "--json", str(tmp_path / "x.json")], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and not (tmp_path / "x.json").exists()


def test_run_refuses_a_folder_of_other_files(tmp_path, average_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("x")
    r = _run("run", average_path, "--out", out)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "not empty" in r.stderr
    assert [p.name for p in out.iterdir()] == ["thesis.tex"]
    (tmp_path / "file").write_text("x")
    r = _run("run", average_path, "--out", tmp_path / "file")
    assert r.returncode == 2 and "not a folder" in r.stderr


def test_strict_makes_a_warning_an_error(tmp_path, sample_paths):
    """--strict: the heavy sample's front neck warning (sought again above the
    drop limit) fails the command before any file is written; a clean sample passes."""
    by = {p.stem: p for p in sample_paths}
    r = _run("landmarks", by["female_high_bmi"], "--strict", "--json", tmp_path / "h.json")
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "--strict: front_neck: the first front neck point" in r.stderr
    assert not (tmp_path / "h.json").exists()
    r = _run("run", by["female_high_bmi"], "--strict", "--out", tmp_path / "run")
    assert r.returncode == 2 and not (tmp_path / "run").exists()
    r = _run("landmarks", by["female_average"], "--strict", "--json", tmp_path / "a.json")
    assert r.returncode == 0, r.stderr
    assert not any(v["warnings"] for v in json.loads((tmp_path / "a.json").read_text())["details"].values())
