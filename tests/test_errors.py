"""Every bad input gets its own error; the CLI says one line and exits 2."""

import subprocess
import sys

import numpy as np
import pytest
import trimesh

from surfacing import (
    CorruptScanError,
    EmptyScanError,
    NotAPersonError,
    ParameterError,
    ScanNotFoundError,
    UnknownFormatError,
    prepare_scan,
)


def _write(path, data: bytes):
    path.write_bytes(data)
    return path


def _ascii_ply(points) -> bytes:
    """A point-cloud PLY (vertices only) of ``points : (n, 3) float``."""
    head = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "end_header\n" % len(points))
    return (head + "".join("%.9g %.9g %.9g\n" % tuple(p) for p in points)).encode()


def _bad_inputs(tmp_path, sample):
    good = sample.read_bytes()
    head_end = good.index(b"end_header\n") + len(b"end_header\n")
    cube = trimesh.creation.box(extents=[1.7, 1.7, 1.7])
    cube.export(tmp_path / "cube.stl")
    sphere = trimesh.creation.icosphere(4, radius=850.0)
    sphere.export(tmp_path / "sphere.ply")
    head = trimesh.creation.icosphere(4, radius=0.11)
    head.export(tmp_path / "head.obj")
    pole = trimesh.creation.cylinder(radius=150, height=1650)
    pole.export(tmp_path / "pole.off")
    stl = (tmp_path / "cube.stl").read_bytes()
    rng = np.random.default_rng(2)
    plane = trimesh.creation.box(extents=[600.0, 0.0, 1650.0])  # a vertical sheet, no thickness
    plane.apply_translation([0.0, 0.0, 825.0])
    plane.export(tmp_path / "sheet.ply")
    huge = rng.uniform(-1.0, 1.0, (1000, 3)) * np.finfo(np.float32).max
    m = trimesh.load(sample, process=False)
    return [
        (_write(tmp_path / "one_vertex.ply", _ascii_ply([[0.0, 0.0, 0.0]])), EmptyScanError),
        (_write(tmp_path / "same_point.ply", _ascii_ply([[1.0, 2.0, 3.0]] * 1000)), EmptyScanError),
        (tmp_path / "sheet.ply", EmptyScanError),
        (_write(tmp_path / "float32_max.ply", _ascii_ply(huge)), NotAPersonError),
        (tmp_path / "missing.ply", ScanNotFoundError),
        (_write(tmp_path / "empty.obj", b""), EmptyScanError),
        (_write(tmp_path / "scan.fbx", b"Kaydara FBX Binary"), UnknownFormatError),
        (_write(tmp_path / "truncated.ply", good[: head_end + 1000]), CorruptScanError),
        (_write(tmp_path / "garbage.ply", np.random.default_rng(0).bytes(5000)), CorruptScanError),
        (_write(tmp_path / "garbage.stl", np.random.default_rng(1).bytes(5000)), CorruptScanError),
        (_write(tmp_path / "short.stl", stl[:300]), CorruptScanError),
        (_write(tmp_path / "text.xyz", b"x y z\n1 2 3\nhello world\n"), CorruptScanError),
        (_write(tmp_path / "header_only.csv", b"x,y,z\n"), EmptyScanError),
        (tmp_path / "cube.stl", NotAPersonError),
        (tmp_path / "sphere.ply", NotAPersonError),
        (tmp_path / "head.obj", NotAPersonError),
        (tmp_path / "pole.off", NotAPersonError),
        (_write(tmp_path / "scan", good), UnknownFormatError),  # no extension
        (_write(tmp_path / "no_faces.ply", _ascii_ply(m.vertices[:500]).replace(
            b"end_header", b"element face 900\nproperty list uchar int vertex_indices\nend_header")), CorruptScanError),
    ]


def test_each_bad_input_has_its_error(tmp_path, average_path):
    for path, err in _bad_inputs(tmp_path, average_path):
        with pytest.raises(err):
            prepare_scan(path)
    with pytest.raises(UnknownFormatError, match="no file extension"):
        prepare_scan(tmp_path / "scan")
    with pytest.raises(CorruptScanError, match="truncated PLY: the header declares 500 vertex and 900 face"):
        prepare_scan(tmp_path / "no_faces.ply")


def test_impossible_parameters(average_path):
    from surfacing import FitParams, SectionParams

    with pytest.raises(ParameterError):
        prepare_scan(average_path, units="furlong")
    with pytest.raises(ParameterError):
        prepare_scan(average_path, up="w")
    with pytest.raises(ParameterError):
        SectionParams(spacing_mm=0)
    with pytest.raises(ParameterError):
        FitParams(knot_spacing_mm=-1)


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "scanblock", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=300)


def test_cli_bad_inputs_exit_2_with_one_line(tmp_path, average_path):
    cases = _bad_inputs(tmp_path, average_path)
    for path, _ in cases[:9] + cases[13:15] + cases[-2:]:
        out = tmp_path / f"out_{path.stem}"
        r = _cli("sections", path, "--out", out)
        assert r.returncode == 2, (path, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("scanblock: error: "), r.stderr
        assert "Traceback" not in r.stderr
        assert not out.exists()  # nothing half-written


def test_cli_bad_parameter_exit_2(tmp_path, average_path):
    r = _cli("sections", average_path, "--out", tmp_path / "o", "--spacing", "-2")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()
    r = _cli("sections", average_path, "--out", tmp_path / "o", "--up", "sideways")
    assert r.returncode == 2 and "axis" in r.stderr


def test_cli_usage_errors_are_one_line(tmp_path):
    for args in (["landmarks"], ["landmarks", "--bogus", "x.ply"], ["frob"], ["landmarks", "x.ply", "--set"]):
        r = _cli(*args)
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1 and lines[0].startswith("scanblock: error: "), (args, r.stderr)
    assert "landmarks: the following arguments are required: scan" in _cli("landmarks").stderr


def test_a_reader_that_stops_early_is_no_error():
    # `scanblock defaults | head -1`: the pipe closes under a long output
    r = subprocess.run(f'"{sys.executable}" -m scanblock defaults | head -1', shell=True, capture_output=True,
                       text=True, timeout=120, executable="/bin/bash")
    assert r.stdout.startswith("# scanblock") and r.stderr == ""
    r = subprocess.run(f'"{sys.executable}" -m scanblock defaults | head -1; exit ${{PIPESTATUS[0]}}', shell=True,
                       capture_output=True, text=True, timeout=120, executable="/bin/bash")
    assert r.returncode == 0


def test_an_upside_down_body_is_refused_not_measured(tmp_path, average_path):
    """A wrong --up turns the body upside down: its feet end at the top is
    refused (the detected frame puts it at the bottom)."""
    m = trimesh.load(average_path, process=False)
    m.vertices = m.vertices * [1.0, 1.0, -1.0]
    m.faces = m.faces[:, ::-1]
    path = tmp_path / "upside.ply"
    m.export(path)
    with pytest.raises(NotAPersonError, match="upside down"):
        prepare_scan(path, up="+z")
    assert prepare_scan(path).frame.up == "-z"
    r = _cli("landmarks", path, "--up", "+z", "--json", tmp_path / "lm.json")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "upside down" in r.stderr
    assert not (tmp_path / "lm.json").exists()


def test_a_tilted_body_warns_and_an_upright_one_does_not(tmp_path, average_path):
    """The average sample tilted 10 deg about x (forward) and about y (sideways):
    the sole plane says so; upright, no warning (its soles lie 0.6 deg off)."""
    from surfacing.frame import FrameParams
    from surfacing.person import sole_tilt_deg

    m = trimesh.load(average_path, process=False)
    upright = prepare_scan(average_path)
    assert upright.report.warnings == () and sole_tilt_deg(upright.vertices) < 1.5
    for axis in ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]):
        t = m.copy()
        t.apply_transform(trimesh.transformations.rotation_matrix(np.radians(10.0), axis))
        t.export(tmp_path / "tilted.ply")
        scan = prepare_scan(tmp_path / "tilted.ply")
        assert 8.5 < sole_tilt_deg(scan.vertices) < 11.0
        assert len(scan.report.warnings) == 1 and "upright" in scan.report.warnings[0]
    assert FrameParams().max_sole_tilt_deg < 8.5
    r = _cli("landmarks", tmp_path / "tilted.ply", "--strict", "--json", tmp_path / "t.json")
    assert r.returncode == 2 and "--strict: scan: the soles lie" in r.stderr and not (tmp_path / "t.json").exists()


def test_a_write_error_names_the_users_file_not_the_temporary_one(tmp_path, capsys):
    from scanblock.output import atomic_write

    target = tmp_path / "body.step"

    def failing(tmp: str) -> None:
        open(tmp, "w").write("half")
        raise OSError(f"could not write STEP file {tmp}")

    with pytest.raises(OSError) as err:
        atomic_write(target, failing)
    assert str(err.value) == f"could not write STEP file {target}"
    assert list(tmp_path.iterdir()) == []  # the half-written temporary file is gone

    def denied(tmp: str) -> None:
        raise PermissionError(13, "Permission denied", tmp)

    with pytest.raises(PermissionError) as err:
        atomic_write(target, denied)
    assert err.value.filename == str(target) and list(tmp_path.iterdir()) == []


def test_cli_unwritable_output_is_one_line_naming_it(average_path, capsys):
    from scanblock.cli import main

    assert main(["landmarks", str(average_path), "--json", "/proc/scanblock_out.json"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].endswith("/proc/scanblock_out.json") and ".scanblock_out.json." not in err[0]
