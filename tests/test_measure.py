"""Measurements: surface paths on analytic curves, girths against trimesh's own
sections, heights from the landmarks, and the pattern-software files."""

import json
import subprocess
import sys

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from landmarks import CATALOGUE, ISO_TOLERANCE_MM, find_landmarks, measure
from scanblock.files import freesewing_set as to_freesewing
from patterns import to_seamly2d
from landmarks import CATALOGUE
from landmarks.measurements.paths import arc_between
from surfacing import ClosedCurve, Plane, SectionCurve, prepare_scan


@pytest.fixture(scope="module")
def measured(sample_paths):
    out = {}
    for p in sample_paths:
        r = find_landmarks(prepare_scan(p))
        out[p.stem] = (r, measure(r))
    return out


def _curve(points: np.ndarray) -> SectionCurve:
    return SectionCurve(Plane.horizontal(0.0), ClosedCurve.fit(points))


def test_arc_on_a_circle_is_r_theta():
    t = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    c = _curve(np.column_stack([150 * np.cos(t), 150 * np.sin(t)]))
    arc = arc_between(c, (150, 0, 0), (0, 150, 0), (1, 1, 0))
    assert arc.length == pytest.approx(150 * np.pi / 2, rel=1e-3)
    assert arc.taut_length == pytest.approx(150 * np.pi / 2, rel=1e-3)  # convex: the tape lies on it
    other = arc_between(c, (150, 0, 0), (0, 150, 0), (-1, -1, 0))
    assert other.length == pytest.approx(150 * 3 * np.pi / 2, rel=1e-3)
    assert arc_between(c, (150, 0, 0), (0, 150, 0)).length == pytest.approx(arc.length)  # shorter


def test_taut_length_bridges_a_hollow():
    # a peanut: r = 100 (1 + 0.6 cos 2t) is concave near t = +-90 deg
    t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    r = 100 * (1 + 0.6 * np.cos(2 * t))
    pts = np.column_stack([r * np.cos(t), r * np.sin(t)])
    c = _curve(pts)
    a, b = pts[np.argmin(np.abs(t - np.radians(20)))], pts[np.argmin(np.abs(t - np.radians(160)))]
    arc = arc_between(c, (*a, 0), (*b, 0), (0, 1, 0))
    # truth from the analytic points: the hull of the analytic arc minus its chord
    sel = (t >= np.radians(20)) & (t <= np.radians(160))
    q = pts[sel]
    truth = ConvexHull(q).area - np.linalg.norm(q[-1] - q[0])
    surface = np.linalg.norm(np.diff(q, axis=0), axis=1).sum()
    assert arc.taut_length == pytest.approx(truth, rel=5e-3)
    assert arc.length == pytest.approx(surface, rel=5e-3)
    assert arc.taut_length < arc.length - 10.0  # the hollow is really bridged


def test_catalogue_types_and_names():
    assert len(CATALOGUE) >= 30
    for mid, d in CATALOGUE.items():
        assert d.kind in ISO_TOLERANCE_MM and d.definition, mid
        assert d.unit == ("deg" if d.kind == "angle" else "mm")
    assert CATALOGUE["bust_girth"].tolerance_mm == 9.0
    assert CATALOGUE["shoulder_length"].tolerance_mm == 5.0
    assert CATALOGUE["bust_height"].tolerance_mm == 4.0
    fs = {d.freesewing for d in CATALOGUE.values()}
    for name in ("highBust", "chest", "underbust", "waist", "waistBack", "bustSpan", "neck", "hpsToBust",
                 "hpsToWaistFront", "hpsToWaistBack", "shoulderToShoulder", "shoulderSlope"):
        assert name in fs


def test_every_measurement_taken_on_every_sample(measured):
    for name, (_, ms) in measured.items():
        missing = {k: m.missing_reason for k, m in ms.measurements.items() if not m.found}
        assert not missing, (name, missing)


def test_heights_are_the_landmark_heights(measured):
    for r, ms in measured.values():
        z = {k: l.position[2] for k, l in r.landmarks.items()}
        assert ms.value("back_neck_height") == pytest.approx(z["back_neck"])
        assert ms.value("bust_height") == pytest.approx(0.5 * (z["bust_left"] + z["bust_right"]))
        assert ms.value("axilla_above_waist") == pytest.approx(
            0.5 * (z["axilla_left"] + z["axilla_right"]) - z["back_waist"])
        assert ms.value("armscye_depth") == pytest.approx(ms.value("back_neck_height") - ms.value("axilla_height"))
        span = np.linalg.norm(np.subtract(r.landmarks["bust_left"].position, r.landmarks["bust_right"].position))
        assert ms.value("bust_span") == pytest.approx(span)


def _trimesh_torso_loop(mesh: trimesh.Trimesh, z: float, centre) -> np.ndarray:
    """The closed polygon of trimesh's own section at z that contains the torso centre."""
    sec = mesh.section(plane_origin=[0, 0, z], plane_normal=[0, 0, 1])
    planar, to3d = sec.to_2D()
    import shapely.geometry as sg
    for poly in planar.polygons_closed:
        pts = trimesh.transform_points(np.column_stack([np.asarray(poly.exterior.coords), np.zeros(len(poly.exterior.coords))]), to3d)
        if sg.Polygon(pts[:, :2]).contains(sg.Point(centre)):
            return pts[:, :2]
    raise AssertionError("no torso loop")


def test_girths_match_trimesh_sections(measured):
    for r, ms in measured.values():
        s = r.scan
        mesh = trimesh.Trimesh(s.vertices, s.faces, process=False)
        c = r.curves["waistline"]
        z = c.plane.origin[2]
        loop = _trimesh_torso_loop(mesh, z, c.curve.centroid)
        perim = np.linalg.norm(np.diff(np.vstack([loop, loop[:1]]), axis=0), axis=1).sum()
        assert ms.value("waist_girth") == pytest.approx(perim, rel=0.005)
        zb = ms.value("bust_height")
        loop = _trimesh_torso_loop(mesh, zb, (0.0, 0.0))
        assert ms.value("bust_girth") == pytest.approx(ConvexHull(loop).area, rel=0.005)


def test_girths_are_ordered_and_grow_with_bmi(measured):
    for _, ms in measured.values():
        v = ms.value
        assert v("hip_girth") > v("waist_girth")
        assert v("bust_girth") > v("underbust_girth")
        assert v("neck_base_girth") > v("neck_girth")
        assert v("shoulder_to_shoulder") > v("across_back") > 0.5 * v("shoulder_to_shoulder")
        assert v("side_neck_to_waist_front") > v("side_neck_to_bust")
    order = ["female_thin", "female_average", "female_high_bmi"]
    for mid in ("bust_girth", "waist_girth", "hip_girth", "underbust_girth", "neck_girth", "armscye_girth"):
        vals = [measured[n][1].value(mid) for n in order]
        assert vals == sorted(vals), (mid, vals)


def test_seamly2d_file_reads_back(measured, tmp_path):
    from lxml import etree

    _, ms = measured["female_average"]
    text = to_seamly2d(ms.flat(), CATALOGUE, ms.source, given_name="Ada")
    root = etree.fromstring(text.encode())
    assert root.tag == "smis"
    assert [c.tag for c in root] == ["version", "read-only", "notes", "unit", "pm_system", "personal",
                                     "body-measurements"]
    assert root.findtext("unit") == "mm" and root.findtext("version") == "0.3.4"
    vals = {m.get("name"): float(m.get("value")) for m in root.find("body-measurements")}
    assert vals["bust_circ"] == pytest.approx(ms.value("bust_girth"), abs=0.05)
    assert vals["neck_side_to_waist_b"] == pytest.approx(ms.value("side_neck_to_waist_back"), abs=0.05)
    assert len(vals) == sum(1 for k, d in CATALOGUE.items() if d.seamly2d and ms.value(k) is not None)


def test_cli_measure_writes_every_file(tmp_path, average_path):
    out = {k: tmp_path / f"m.{k}" for k in ("json", "csv", "smis", "fs")}
    cmd = [sys.executable, "-m", "scanblock.cli", "measure", str(average_path), "--json", str(out["json"]),
           "--csv", str(out["csv"]), "--seamly2d", str(out["smis"]), "--freesewing", str(out["fs"])]
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    data = json.loads(out["json"].read_text())
    assert data["schema"] == "scanblock.measurements/0.1"
    assert data["landmarks"]["schema"] == "scanblock.landmarks/0.1"
    assert data["measurements"]["bust_girth"]["kind"] == "large_girth"
    rows = out["csv"].read_text().splitlines()
    assert rows[0].startswith("id,value") and len(rows) == len(CATALOGUE) + 1
    fs = json.loads(out["fs"].read_text())
    assert fs["measurements"]["chest"] == pytest.approx(data["measurements"]["bust_girth"]["value"], abs=0.05)
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "measure", str(tmp_path / "nope.ply"),
                        "--json", str(tmp_path / "x.json")], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and not (tmp_path / "x.json").exists()


def test_freesewing_set_has_the_bella_measurements(measured):
    fs = to_freesewing(measured["female_thin"][1])
    assert fs["measurements"]["shoulderSlope"] == pytest.approx(measured["female_thin"][1].value("shoulder_slope"),
                                                                abs=0.05)
    assert all(isinstance(v, float) for v in fs["measurements"].values())
