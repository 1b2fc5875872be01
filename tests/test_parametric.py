"""The parametric torso: the round trip from the scan, edits by measurement,
landmark, posture and blending (exact when measured again, local, smooth),
the saved parameters, and the dress-form solid read back by OpenCascade
and trimesh."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from landmarks.parametric import GIRTHS, ParametricTorso
from landmarks.torso_scan import torso_from_result
from surfacing import ParameterError
from surfacing.surface import own_points


@pytest.fixture(scope="module")
def torsos(landmark_results, measurement_sets):
    return {k: torso_from_result(r, measurement_sets[k]) for k, r in landmark_results.items()}


def _trimesh_girth(t: ParametricTorso, z: float) -> float:
    """Tape girth by trimesh's own section of the torso's mesh, and scipy's hull."""
    v, f = t.mesh()
    sec = trimesh.Trimesh(v, f, process=False).section(plane_origin=[0, 0, z], plane_normal=[0, 0, 1])
    pts = np.vstack([np.asarray(p)[:, :2] for p in sec.discrete])
    return float(ConvexHull(pts).area)


def _girth_extrema(t: ParametricTorso) -> int:
    z = np.arange(t.z[0] + 4.0, t.z[-1] - 4.0, 4.0)
    g = t.girths(z)
    d = np.sign(np.diff(g))
    d = d[d != 0]
    return int((d[1:] != d[:-1]).sum())


def test_round_trip_reproduces_the_scan_torso(torsos, landmark_results):
    for name, t in torsos.items():
        r = landmark_results[name]
        assert t.levels[0] == "bottom" and t.levels[-1] == "top"
        assert {"hip", "waist", "bust", "axilla"} <= set(t.levels)
        surf = t.to_surface()
        own = own_points(r.scan, t.z[0], t.z[-1])
        dev = surf.measure_deviation(own, 5.0)
        assert dev["p95_mm"] <= 1.5 and dev["n"] > 0.85 * dev["of"], (name, dev)
        # the levels' heights are the landmarks'
        assert t.level_z("waist") == pytest.approx(r.landmarks["back_waist"].position[2])


def test_girth_edit_is_exact_local_and_smooth(torsos):
    t = torsos["female_average"]
    before = t.measure()
    e = t.set("waist_girth", 700.0)
    after = e.measure()
    assert after["waist_girth"] == pytest.approx(700.0, abs=0.1)
    # measured by another library (the torso's own girth; the offset keeps it in scanblock's measurement)
    assert _trimesh_girth(e, e.level_z("waist")) + e.offsets["waist_girth"] == pytest.approx(700.0, abs=0.3)
    for k in ("hip_girth", "bust_girth", "underbust_girth"):
        assert after[k] == pytest.approx(before[k], abs=0.1), k
    assert all(after[k] == before[k] for k in before if k.endswith("_height"))
    # rows beyond the neighbouring levels do not move
    k = t.levels.index("waist")
    lo, hi = t.z[k - 2], t.z[k + 2]
    for (z0, a), (_, b) in zip(t.rows(), e.rows()):
        if z0 <= lo or z0 >= hi:
            assert np.abs(a - b).max() < 1e-9, z0
    assert _girth_extrema(e) <= _girth_extrema(t)  # no new bulge or hollow up the body
    s = t.scale("bust_girth", 1.05)
    assert s.measure()["bust_girth"] == pytest.approx(1.05 * before["bust_girth"], abs=0.1)


def test_landmark_posture_and_blend_edits(torsos):
    t = torsos["female_average"]
    m = t.moved("bust", -10.0)
    assert m.level_z("bust") == pytest.approx(t.level_z("bust") - 10.0)
    assert m.girth("bust") == pytest.approx(t.girth("bust"), abs=0.1)  # the shape moved with it, its girth kept
    assert m.measure()["waist_girth"] == pytest.approx(t.measure()["waist_girth"], abs=0.1)
    lean = t.leaned(5.0)
    k = t.levels.index("axilla")
    shift = t.centres[k, 1] - lean.centres[k, 1]
    assert shift == pytest.approx((t.z[k] - t.level_z("waist")) * np.tan(np.radians(5.0)))
    assert lean.girth("bust") == pytest.approx(t.girth("bust"), abs=0.1)  # leaned, not reshaped
    other = torsos["female_high_bmi"]
    assert other.levels == t.levels
    half = t.blended(other, 0.5)
    for mid in GIRTHS:
        a, b, c = t.measure()[mid], other.measure()[mid], half.measure()[mid]
        assert min(a, b) - 2.0 <= c <= max(a, b) + 2.0, mid
    assert np.allclose(t.blended(other, 0.0).rows()[5][1], t.rows()[5][1])
    from dataclasses import replace

    with pytest.raises(ParameterError, match="same levels"):
        t.blended(replace(other, levels=other.levels[:-1] + ("neck",)), 0.5)
    with pytest.raises(ParameterError):
        t.moved("bust", 500.0)
    with pytest.raises(ParameterError):
        t.set("knee_girth", 300.0)


def test_parameters_round_trip_through_their_file(torsos, tmp_path):
    t = torsos["female_thin"]
    path = tmp_path / "torso.json"
    t.save(path)
    back = ParametricTorso.load(path)
    assert back.levels == t.levels
    assert back.measure()["waist_girth"] == pytest.approx(t.measure()["waist_girth"], abs=0.05)
    path.write_text('{"schema": "other"}')
    with pytest.raises(ParameterError, match="not a scanblock torso"):
        ParametricTorso.load(path)


def test_dress_form_is_a_valid_watertight_solid_of_the_scan_volume(torsos, landmark_results, tmp_path):
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    from landmarks.dressform import dress_form, scan_torso_volume, solid_volume, write_dress_form, write_stl

    for name in ("female_average", "female_high_bmi"):
        t = torsos[name]
        surf = t.to_surface()
        solid = dress_form(surf)
        assert solid.is_valid
        v = solid_volume(solid)
        assert v == pytest.approx(scan_torso_volume(landmark_results[name], t.z[0], t.z[-1]), rel=0.005), name
        step, stl = tmp_path / f"{name}.step", tmp_path / f"{name}.stl"
        write_dress_form(solid, step)
        write_stl(*t.mesh(surf), stl)
        reader = STEPControl_Reader()
        assert reader.ReadFile(str(step)) == 1 and reader.TransferRoots() > 0
        shape = reader.OneShape()
        exp = TopExp_Explorer(shape, TopAbs_SOLID)
        assert exp.More() and BRepCheck_Analyzer(shape).IsValid()
        m = trimesh.load(stl)
        assert m.is_watertight and m.volume == pytest.approx(v, rel=0.005)
    import cadquery

    assert cadquery.Solid(solid.wrapped).isValid()  # to keep modelling on in cadquery too
    with pytest.raises(ParameterError):
        write_dress_form(solid, tmp_path / "form.stl")


def test_the_block_follows_the_edited_torso(torsos, values):
    from patterns import BlockOptions, draft_block

    t = torsos["female_average"].set("waist_girth", 700.0)
    edited = {**values["female_average"], **{k: v for k, v in t.measure().items() if k in GIRTHS}}
    b = draft_block(edited)
    total = sum(p.edges["waist"].length - next(d for d in p.darts if d.name == "waist_dart").intake for p in b.parts)
    assert 2 * total == pytest.approx(700.0 + BlockOptions().waist_ease_mm, abs=0.5)  # the block's waist: 700 + ease


def test_a_body_from_measurements_alone(values):
    from landmarks.torso_template import from_measurements, template_torso

    t, stature = template_torso()
    assert stature == pytest.approx(1600.0, abs=1.0) and "waist" in t.levels
    for name in ("female_thin", "female_high_bmi"):
        v = values[name]
        got = from_measurements(v).measure()
        for k in GIRTHS:
            assert got[k] == pytest.approx(v[k], abs=0.1), (name, k)
        for k in ("hip_height", "waist_height", "bust_height", "axilla_height"):
            assert got[k] == pytest.approx(v[k], abs=1e-6), (name, k)
    # a height out of order is not followed, and the torso says so
    odd = {**values["female_thin"], "bust_height": values["female_thin"]["waist_height"] - 5.0}
    assert "bust_height" in from_measurements(odd).source
    with pytest.raises(ParameterError, match="none that the torso follows"):
        from_measurements({"knee_girth": 350.0})


def test_cli_torso_writes_its_files_or_one_error_line(average_path, tmp_path):
    import json
    import subprocess
    import sys

    out = tmp_path / "t"
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "torso", str(average_path), "--set",
                        "waist_girth=700", "--set", "bust_height=1150", "--out", str(out)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    d = json.loads((out / "torso_measurements.json").read_text())
    assert d["after"]["waist_girth"] == pytest.approx(700.0, abs=0.1)
    assert d["after"]["bust_height"] == pytest.approx(1150.0, abs=1e-6)
    assert d["after"]["hip_girth"] == pytest.approx(d["before"]["hip_girth"], abs=0.1)
    back = ParametricTorso.load(out / "torso.json")
    assert back.level_z("bust") == pytest.approx(1150.0, abs=0.01)
    m = trimesh.load(out / "dressform.stl")
    assert m.is_watertight and m.volume == pytest.approx(d["volume_mm3"], rel=0.002)
    assert (out / "dressform.step").read_text(errors="replace").startswith("ISO-10303-21")
    for bad in (["--set", "waist=7"], ["--set", "knee_girth=300"], ["--set", "waist_girth"]):
        p = subprocess.run([sys.executable, "-m", "scanblock.cli", "torso", str(average_path), *bad, "--out",
                            str(tmp_path / "bad")], capture_output=True, text=True)
        assert p.returncode == 2 and p.stderr.startswith("scanblock: error: ") and p.stderr.count("\n") == 1, p.stderr
        assert not (tmp_path / "bad").exists()


def test_measurement_tables_are_read_from_every_format(values, tmp_path):
    import json

    from landmarks import CATALOGUE
    from patterns import to_freesewing, to_seamly2d, to_valentina
    from scanblock.torso import read_measurement_table

    v = {k: x for k, x in values["female_average"].items() if x is not None}
    (tmp_path / "a.smis").write_text(to_seamly2d(v, CATALOGUE, "t", custom=True))
    (tmp_path / "a.vit").write_text(to_valentina(v, CATALOGUE, "t", custom=True))
    (tmp_path / "fs.json").write_text(json.dumps(to_freesewing(v, CATALOGUE, "t")))
    (tmp_path / "a.csv").write_text("".join(f"{k},{x}\n" for k, x in v.items()))
    for name in ("a.smis", "a.vit", "a.csv"):
        got = read_measurement_table(tmp_path / name)
        assert set(got) == set(v), name
        assert all(abs(got[k] - v[k]) <= 0.051 for k in v), name  # the XML files keep 0.1 mm
    fs = read_measurement_table(tmp_path / "fs.json")  # FreeSewing knows fewer names
    assert fs["waist_girth"] == pytest.approx(v["waist_girth"], abs=0.05) and "crotch_length" in fs
    (tmp_path / "bad.txt").write_text("x")
    (tmp_path / "bad.smis").write_text("<smis><m name=")
    for bad in ("bad.txt", "bad.smis"):
        with pytest.raises(ParameterError):
            read_measurement_table(tmp_path / bad)
