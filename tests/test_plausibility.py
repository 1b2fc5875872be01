"""Plausibility checks: against analytic shapes and hand-made landmark sets."""

import numpy as np
import pytest
import trimesh

from landmarks import CheckParams, Landmark
from landmarks.plausibility import check_body, check_landmarks, surface_near
from surfacing import NotAPersonError, ParameterError, RawScan, ScanParams, prepare_scan


class _Sphere:
    """Just what surface_near reads of a Scan: an icosphere of radius 100 mm."""

    def __init__(self, hole_at=None, hole_mm=0.0):
        m = trimesh.creation.icosphere(6, radius=100.0)
        f = np.asarray(m.faces)
        if hole_at is not None:
            f = f[np.linalg.norm(m.triangles_center - hole_at, axis=1) > hole_mm]
        self.vertices, self.faces = np.asarray(m.vertices), f
        v = self.vertices[f]
        self.face_cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])


def test_distance_and_missing_surface_on_a_sphere():
    """On a sphere the area within chord r of a surface point is exactly pi r^2:
    nothing missing; a hole of radius 15 about the point takes (15/25)^2 of it."""
    top = np.array([0.0, 0.0, 100.0])
    d, m = surface_near(_Sphere(), np.array([top, [0.0, 0.0, 115.0], [0.0, 0.0, 160.0]]), 25.0)
    assert d[0] == pytest.approx(0.0, abs=0.05) and d[1] == pytest.approx(15.0, abs=0.05)
    assert m[0] < 0.02 and m[1] < 0.02
    assert np.isinf(d[2]) and m[2] == 1.0  # no surface within the radius
    d, m = surface_near(_Sphere(top, 15.0), np.array([[0.0, 20.0, np.sqrt(100.0**2 - 20.0**2)]]), 25.0)
    assert d[0] == pytest.approx(0.0, abs=0.05)
    # the hole (chord radius 15 about the top) seen from 20 mm away: the lens of two circles
    r, h, c = 25.0, 15.0, 20.0
    lens = (r**2 * np.arccos((c**2 + r**2 - h**2) / (2 * c * r)) + h**2 * np.arccos((c**2 + h**2 - r**2) / (2 * c * h))
            - 0.5 * np.sqrt((-c + r + h) * (c + r - h) * (c - r + h) * (c + r + h)))
    assert m[0] == pytest.approx(lens / (np.pi * r**2), abs=0.03)


class _Flat:
    """A scan stand-in for the height checks only (no faces: no surface checks)."""

    stature, crotch_height, faces, vertices = 1600.0, 760.0, None, np.zeros((0, 3))


def _lm(**pos):
    return {k: Landmark.at(k, p, "test") for k, p in pos.items()}


def _good():
    return _lm(back_neck=(0, 60, 1370), front_neck=(0, -60, 1310), side_neck_left=(60, 0, 1360),
               side_neck_right=(-60, 0, 1360), shoulder_left=(180, 0, 1300), shoulder_right=(-180, 0, 1300),
               axilla_left=(150, 0, 1200), axilla_right=(-150, 0, 1200), bust_left=(90, -120, 1150),
               bust_right=(-90, -120, 1150), back_waist=(0, 80, 1000), side_waist_left=(140, 0, 1000),
               side_waist_right=(-140, 0, 1000))


def test_a_plausible_set_passes_unchanged():
    good = _good()
    assert check_landmarks(_Flat(), good, CheckParams()) == good
    assert check_body(_Flat(), good, CheckParams()) == ()


@pytest.mark.parametrize("change, lid, words", [
    ({"bust_left": (90, -120, 1230)}, "bust_left", "above axilla_left"),
    ({"bust_left": (90, -120, 1230)}, "axilla_left", "below bust_left"),
    ({"shoulder_right": (40, 0, 1300)}, "shoulder_right", "other half of the body"),
    ({"axilla_right": (-150, 0, 1130)}, "axilla_left", "70 mm apart in height"),
    ({"back_neck": (0, 60, 1100)}, "back_neck", "of stature, outside"),
    ({"back_waist": (0, 80, 700)}, "back_waist", "below the crotch"),
    ({"front_neck": (0, -60, 1400)}, "front_neck", "above back_neck"),
])
def test_each_implausible_point_is_named(change, lid, words):
    lm = {**_good(), **_lm(**change)}
    out = check_landmarks(_Flat(), lm, CheckParams())
    assert out[lid].status == "warning" and any(words in w for w in out[lid].warnings), out[lid].warnings
    assert len(set(out[lid].warnings)) == len(out[lid].warnings)  # each said once
    untouched = [k for k in lm if k not in change and k != lid and out[k].warnings]
    assert len(untouched) <= 2  # only the partner of an order or symmetry check


def test_a_body_out_of_order_is_not_a_person():
    lm = {**_good(), **_lm(shoulder_left=(180, 0, 1000), shoulder_right=(-180, 0, 1000))}
    with pytest.raises(NotAPersonError, match="shoulders"):
        check_body(_Flat(), lm, CheckParams())


@pytest.mark.parametrize("name, value", [("surface_max_mm", 0.0), ("max_missing_fraction", 1.5),
                                         ("waist_fraction", (0.7, 0.6)), ("max_arm_abduction_deg", 181.0)])
def test_impossible_check_parameters_are_refused(name, value):
    with pytest.raises(ParameterError, match=name):
        CheckParams(**{name: value})


def test_two_runs_with_source_date_epoch_are_byte_identical(tmp_path, average_path, monkeypatch):
    """Every file of ``scanblock run`` but the .3dm (openNURBS stamps its own
    write time) is the same byte for byte, and carries the given date."""
    import ezdxf

    from scanblock.cli import main

    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1766300000")  # 2025-12-21 06:53:20 UTC
    for d in ("a", "b"):
        assert main(["run", str(average_path), "--out", str(tmp_path / d)]) == 0
    a, b = sorted((tmp_path / "a").iterdir()), sorted((tmp_path / "b").iterdir())
    assert [p.name for p in a] == [p.name for p in b] and len(a) > 15
    differ = [p.name for p, q in zip(a, b) if p.read_bytes() != q.read_bytes()]
    assert differ == ["body.3dm"], differ
    assert b"2025-12-21T06:53:20" in (tmp_path / "a" / "body.step").read_bytes()
    assert b"2025-12-21T06:53:20" in (tmp_path / "a" / "block.step").read_bytes()
    assert b"15H20251221.065320" in (tmp_path / "a" / "body.igs").read_bytes()
    assert b"D:20251221065320" in (tmp_path / "a" / "block.pdf").read_bytes()
    assert b"Date: 2025-12-21" in (tmp_path / "a" / "block.svg").read_bytes()
    text = (tmp_path / "a" / "block.dxf").read_text(encoding="utf-8", errors="replace")
    assert "$TDCREATE\n 40\n2461031.287037037\n" in text  # the Julian date of that time
    assert ezdxf.readfile(tmp_path / "a" / "block_aama.dxf").blocks  # still a DXF ezdxf reads


def test_a_bad_source_date_epoch_is_a_one_line_error(tmp_path, average_path, monkeypatch, capsys):
    from scanblock.cli import main

    monkeypatch.setenv("SOURCE_DATE_EPOCH", "yesterday")
    assert main(["block", str(average_path), "--out", str(tmp_path / "b")]) == 2
    assert "SOURCE_DATE_EPOCH" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()  # refused before anything is written
