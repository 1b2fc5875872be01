"""The command line's main job on a bundled sample, read back independently."""

import json
import subprocess
import sys

import numpy as np
import pytest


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
    trimesh.PointCloud(m.vertices).export(cloud)
    r = _run("run", cloud, "--out", tmp_path / "o", "--no-picture")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "o"
    for name in ("landmarks.json", "measurements.json", "body.step", "body.3dm", "report.html"):
        assert (out / name).is_file(), name
    if "no bodice block" in r.stderr:
        assert not (out / "block.dxf").exists() and "no bodice block" in (out / "report.html").read_text()
    else:
        assert (out / "block.dxf").is_file()
