"""Readers of other scanners' landmarks (scanblock.reference): a Size Stream
export and CAESAR .lnd files, their frames, and their use by calibrate and
validate.  Every fixture is synthetic, written here."""

import json
import math

import numpy as np
import pytest

from scanblock.reference import (CAESAR_IDS, SIZESTREAM_IDS, detect_format, read_lnd, read_reference,
                                 read_sizestream, scan_key, subject_id)
from scanblock.reference_frame import align_caesar, canonical_points, height_row
from surfacing import Frame, ParameterError, ScanNotFoundError

NAMES = ["HipBack", "NeckBack", "NeckFront", "NeckLeft", "NeckRight", "ShoulderLeft", "ShoulderRight",
         "ArmpitLeft", "ArmpitRight", "ApexBustLeft", "ApexBustRight", "WaistBack", "WaistFront",
         "WaistLeft", "WaistRight"]

#: A Size Stream mesh's frame (+Y up, facing +Z, left at +X) -> canonical, floor at y = -2.
SS_FRAME = Frame(units="mm", up="+y", facing=(0.0, 0.0, 1.0),
                 rotation=((1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0)), scale=1.0,
                 translation=(0.0, 0.0, 2.0))


def _point(row: int, k: int) -> list[float]:
    return [round(10.0 * k - 70.0 + 0.25 * row, 2), round(900.0 + 37.5 * k + row, 2), round(-50.0 + 7.0 * k, 2)]


def write_export(path, rows: list[str], unavailable: dict | None = None, names=NAMES):
    head = "\t" + "".join(f"{n}\t\t\t" for n in names)
    lines = [head]
    for i, r in enumerate(rows):
        cells = [r]
        for k, n in enumerate(names):
            if unavailable and n in unavailable.get(r, ()):
                cells += ["Unavailable"] * 3
            else:
                cells += [f"{x:.2f}" for x in _point(i, k)]
        lines.append("\t".join(cells) + "\t")
    path.write_text("\n".join(lines) + "\n")
    return path


LND = """SUBJECT_ID = NO SUBJECT
SCAN_TYPE  = NO TYPE
STUDY_NAME = * * *  NO STUDY  * * *
LAND_STUDY = New Study
STD_LAND = 0
AUX_LAND = 5
STANDARD =
AUX =
 1   0 4604  464.02   -4.01   17.60  464.00 Sellion
11   2 1727  272.18   47.53   72.01  268.00 Suprasternale
19 -999 -999    0.00    0.00    0.00    0.00 Lt. ASIS
24   0  15  365.72  112.46  131.57  348.00 Cervicale
42   0 7262  253.72  156.12  -50.23  200.00 Lt. Axilla, Ant
END =
"""


def test_subject_ids_are_caesar_numbers():
    assert subject_id("SS_OUT_csr0014a-F-CFW-NkAll.obj") == "csr0014a"
    assert subject_id("/data/scans/SS_OUT_csr0014a-F-CFW-NkAll.obj") == "csr0014a"
    assert subject_id("C:\\scans\\CSR0014A.ply") == "csr0014a"
    assert subject_id("csr0014a.lnd") == "csr0014a"
    assert subject_id("SS_OUT_csr00635a-F-CFW.obj") == "csr0635a"  # a stray leading zero
    assert subject_id("SS_OUT_alice_02.obj") == "alice_02"  # no CAESAR number: the stem without SS_OUT_
    assert subject_id("xcsr0014a.obj") == "xcsr0014a"  # not a CAESAR number inside a word
    assert scan_key("SS_OUT_csr0590a-F-CFW-NKAll- AllSh.obj") == "csr0590a-F-CFW-NKAll- AllSh"


def test_sizestream_round_trip_and_names(tmp_path):
    rows = ["SS_OUT_csr0014a-F-CFW-NkAll.obj", "SS_OUT_CSR0020A-F.obj"]
    f = write_export(tmp_path / "ss.txt", rows, unavailable={rows[1]: ["NeckFront"]})
    assert detect_format(f) == "sizestream"
    ref = read_sizestream(f)
    assert ref.format == "sizestream" and ref.frame == "scan"
    assert ref.subjects == ("csr0014a", "csr0020a")
    assert ref.names["csr0014a"] == rows[0]
    for i, sid in enumerate(ref.subjects):
        for k, n in enumerate(NAMES):
            if sid == "csr0020a" and n == "NeckFront":
                assert n not in ref.points[sid]  # "Unavailable": left out
                continue
            np.testing.assert_allclose(ref.points[sid][n], _point(i, k), atol=1e-9)
    lm = ref.landmarks("csr0014a")
    assert set(lm) == set(SIZESTREAM_IDS.values())  # HipBack has no scanblock counterpart
    np.testing.assert_allclose(lm["bust_left"], _point(0, NAMES.index("ApexBustLeft")))
    np.testing.assert_allclose(lm["axilla_right"], _point(0, NAMES.index("ArmpitRight")))
    assert "front_neck" not in ref.landmarks("csr0020a")
    assert ref.key_for("/elsewhere/SS_OUT_csr0014a-F-CFW-NkAll.obj") == "csr0014a"
    assert ref.key_for("csr0020a.ply") == "csr0020a"
    assert ref.key_for("csr0099a.obj") is None


def test_sizestream_mapping_sides():
    assert SIZESTREAM_IDS["ApexBustLeft"] == "bust_left" and SIZESTREAM_IDS["ArmpitRight"] == "axilla_right"
    assert SIZESTREAM_IDS["NeckBack"] == "back_neck" and SIZESTREAM_IDS["WaistLeft"] == "side_waist_left"
    assert all(v.endswith("_left") for k, v in SIZESTREAM_IDS.items() if k.endswith("Left"))
    assert all(v.endswith("_right") for k, v in CAESAR_IDS.items() if k.startswith("Rt."))


def test_sizestream_reads_only_the_subjects_asked_for(tmp_path):
    f = write_export(tmp_path / "ss.txt", ["SS_OUT_csr0014a-F.obj", "SS_OUT_csr1014a-F.obj"])
    with open(f, "a") as fh:  # a malformed row of a subject not asked for is never parsed
        fh.write("SS_OUT_csr2000a.obj\tgarbage\n")
    ref = read_sizestream(f, subjects={"csr0014a"})
    assert ref.subjects == ("csr0014a",)
    with pytest.raises(ParameterError, match="line 4"):
        read_sizestream(f)


def test_sizestream_two_scans_of_one_subject(tmp_path):
    rows = ["SS_OUT_csr0590a-F-CFW-LRSh-NkAll.obj", "SS_OUT_csr0590a-F-CFW-NKAll- AllSh.obj", "SS_OUT_csr0014a.obj"]
    ref = read_sizestream(write_export(tmp_path / "ss.txt", rows))
    assert set(ref.subjects) == {"csr0590a-F-CFW-LRSh-NkAll", "csr0590a-F-CFW-NKAll- AllSh", "csr0014a"}
    assert ref.key_for(rows[1]) == "csr0590a-F-CFW-NKAll- AllSh"
    np.testing.assert_allclose(ref.points[ref.key_for(rows[1])]["HipBack"], _point(1, 0))


@pytest.mark.parametrize("text, match", [
    ("x\tNeckBack\t\t\n", "not a Size Stream"),
    ("\tNeckBack\t1\t\t\n", "two empty cells"),
    ("\tNeckBack\t\t\tNeckBack\t\t\t\n", "repeated"),
    ("\tNeckBack\t\t\t\n", "no rows"),
    ("\tNeckBack\t\t\t\ncsr0001a.obj\t1\t2\n", "line 2: 2 values"),
    ("\tNeckBack\t\t\t\ncsr0001a.obj\t1\t2\tthree\n", "no number"),
    ("\tNeckBack\t\t\t\n\t1\t2\t3\n", "no scan name"),
    ("\tNeckBack\t\t\t\ncsr0001a.obj\t1\t2\t3\ncsr0001a.obj\t1\t2\t3\n", "line 3: a second row"),
])
def test_sizestream_errors(tmp_path, text, match):
    f = tmp_path / "bad.txt"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match) as e:
        read_sizestream(f)
    assert "\n" not in str(e.value)


def test_sizestream_missing_and_binary(tmp_path):
    with pytest.raises(ScanNotFoundError):
        read_sizestream(tmp_path / "none.txt")
    with pytest.raises(ScanNotFoundError):
        read_reference(tmp_path / "none.txt")
    b = tmp_path / "bin.txt"
    b.write_bytes(b"\t\x00\x01\x02" * 10)
    with pytest.raises(ParameterError, match="binary"):
        read_sizestream(b)
    c = tmp_path / "table.csv"
    c.write_text("id,back_neck\nA,1400\n")
    assert detect_format(c) is None
    with pytest.raises(ParameterError, match="neither"):
        read_reference(c)


def test_lnd_round_trip(tmp_path):
    f = tmp_path / "CSR0052A.lnd"
    f.write_text(LND)
    assert detect_format(f) == "caesar_lnd"
    ref = read_lnd(f)
    assert ref.subjects == ("csr0052a",) and ref.frame == "caesar" and ref.units == "mm"
    pts = ref.points["csr0052a"]
    assert set(pts) == {"Sellion", "Suprasternale", "Cervicale", "Lt. Axilla, Ant"}  # Lt. ASIS not picked
    np.testing.assert_allclose(pts["Cervicale"], [112.46, 131.57, 348.0])  # X Y Z: the last three numbers
    np.testing.assert_allclose(pts["Sellion"], [-4.01, 17.60, 464.0])
    assert ref.landmarks("csr0052a").keys() == {"back_neck", "front_neck", "front_axilla_fold_left"}
    # a SUBJECT_ID holding a CAESAR number names the subject; the file name does otherwise
    g = tmp_path / "other.lnd"
    g.write_text(LND.replace("NO SUBJECT", "csr0283a.ply"))
    assert read_lnd(g).subjects == ("csr0283a",)
    # a folder of .lnd files: one subject each, chosen by file name
    both = read_reference(tmp_path)
    assert set(both.subjects) == {"csr0052a", "csr0283a"}
    assert read_reference(tmp_path, {"csr0052a"}).subjects == ("csr0052a",)


@pytest.mark.parametrize("text, match", [
    ("", "no SUBJECT_ID"),
    ("SUBJECT_ID = x\nSTD_LAND = 0\n", "no 'AUX ='"),
    ("SUBJECT_ID = x\nAUX =\nEND =\n", "no landmark"),
    ("SUBJECT_ID = x\nAUX =\n 1 0 0 1.0 2.0 Sellion\nEND =\n", "line 3"),
    ("SUBJECT_ID = x\nthis is not a header\n", "line 2"),
])
def test_lnd_errors(tmp_path, text, match):
    f = tmp_path / "bad.lnd"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match) as e:
        read_lnd(f)
    assert "\n" not in str(e.value)
    with pytest.raises(ScanNotFoundError):
        read_lnd(tmp_path / "none.lnd")


def test_sizestream_points_follow_the_scans_frame(tmp_path):
    ref = read_sizestream(write_export(tmp_path / "ss.txt", ["SS_OUT_csr0014a.obj"]))
    pts = canonical_points(ref, "csr0014a", frame=SS_FRAME)
    raw = ref.landmarks("csr0014a")
    for k, p in pts.items():
        q = raw[k]
        np.testing.assert_allclose(p, [q[0], -q[2], q[1] + 2.0])  # +Y up -> Z; facing +Z -> -Y; floor +2
    # the same through a 4x4 matrix and through a landmark JSON's frame
    for fr in (SS_FRAME.matrix, {"scan_to_canonical": SS_FRAME.matrix.tolist()}):
        other = canonical_points(ref, "csr0014a", frame=fr)
        assert all(np.allclose(other[k], pts[k]) for k in pts)
    row = height_row(pts)
    assert row["back_neck"] == pytest.approx(pts["back_neck"][2])
    assert row["bust_height"] == pytest.approx(0.5 * (pts["bust_left"][2] + pts["bust_right"][2]))
    assert row["waist_height"] == pytest.approx(pts["back_waist"][2])
    with pytest.raises(ParameterError, match="frame"):
        canonical_points(ref, "csr0014a")
    with pytest.raises(ParameterError, match="no subject"):
        canonical_points(ref, "csr9999a", frame=SS_FRAME)
    with pytest.raises(ParameterError, match="4x4"):
        canonical_points(ref, "csr0014a", frame=np.eye(3))


class _Scan:
    def __init__(self, vertices, faces):
        self.vertices, self.faces = vertices, faces


def _lumpy_body():
    """A closed, asymmetric surface about body-sized (mm, floor z = 0)."""
    import trimesh

    m = trimesh.creation.icosphere(subdivisions=4)
    v = m.vertices.copy()
    v = v * [180.0, 110.0, 800.0]
    v[:, 2] += 800.0
    v[:, 0] += 30.0 * np.sin(v[:, 2] / 90.0)  # unlike any rotation of itself
    v[:, 1] += 20.0 * np.cos(v[:, 2] / 130.0) + 0.0001 * v[:, 0] ** 2
    return v, m.faces


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_align_caesar_recovers_a_rigid_map():
    v, f = _lumpy_body()
    rng = np.random.default_rng(3)
    idx = rng.choice(len(v), 40, replace=False)
    canon = {f"p{i}": v[j] for i, j in enumerate(idx)}
    # left/right pairs: +X is the subject's left
    left, right = np.argmax(v[:, 0] - 0.01 * np.abs(v[:, 2] - 1300)), np.argmin(v[:, 0] + 0.01 * np.abs(v[:, 2] - 1300))
    canon["Lt. Acromion"], canon["Rt. Acromion"] = v[left], v[right]
    canon["Lt. Digit II"] = v[np.argmin(v[:, 2])]
    r = _rot_z(math.radians(47.0))  # CAESAR's heading and origin differ
    t = np.array([35.0, -80.0, -1000.0])
    caesar = {k: r.T @ (p - t) for k, p in canon.items()}
    m, resid = align_caesar(caesar, _Scan(v, f))
    assert resid < 3.0
    for k, p in caesar.items():
        assert np.linalg.norm(m[:3, :3] @ p + m[:3, 3] - canon[k]) < 4.0, k
    # points of another subject do not fit
    far = {k: p * 1.6 for k, p in caesar.items()}
    with pytest.raises(ParameterError, match="do not fit"):
        align_caesar(far, _Scan(v, f))
    with pytest.raises(ParameterError, match="at least 4"):
        align_caesar(dict(list(caesar.items())[:3]), _Scan(v, f))


def _landmark_json(path, source, groups, z, frame=SS_FRAME):
    d = {"schema": "scanblock.landmarks/0.1", "source": str(source), "frame": frame.to_dict(),
         "details": {k: {"uncorrected_canonical_mm": [0.0, 0.0, h]} for k, h in z.items()},
         "shape": {"groups": groups}}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(d))


def test_calibrate_and_validate_against_a_sizestream_export(tmp_path):
    from scanblock.tuning import run_calibrate
    from scanblock.validation import run_validate

    rows = [f"SS_OUT_csr00{10 + i}a-F.obj" for i in range(5)]
    ref = read_sizestream(write_export(tmp_path / "ss.txt", rows))
    batch = tmp_path / "batch"
    csv = ["name,back_neck_height,bust_height"]
    for r in rows:
        key = ref.key_for(r)
        truth = height_row(canonical_points(ref, key, frame=SS_FRAME))
        z = {k: truth[k] + 10.0 + (0.5 if i % 2 else -0.5) for i, k in enumerate(SIZESTREAM_IDS.values())}
        _landmark_json(batch / r[:-4] / "landmarks.json", f"/scans/{r}", {"bmi": "normal"}, z)
        csv.append(f"{r[:-4]},{truth['back_neck_height'] + 3.0:.3f},{truth['bust_height'] - 2.0:.3f}")
    md = run_calibrate([batch], tmp_path / "ss.txt", tmp_path / "prof.toml")
    assert "5 subjects" in md and (tmp_path / "prof.toml").is_file()
    text = (tmp_path / "prof.toml").read_text()
    assert "back_neck" in text and "-10" in text  # the +10 mm offset is taken out
    (batch / "measurements.csv").write_text("\n".join(csv) + "\n")
    md, _ = run_validate(batch / "measurements.csv", tmp_path / "ss.txt")
    line = next(x for x in md.splitlines() if x.startswith("| back_neck_height | all | 5 |"))
    assert "+3.00" in line
    assert "| -2.00 |" in next(x for x in md.splitlines() if x.startswith("| bust_height | all | 5 |"))
    # in cm, and with the frames given explicitly
    cm = tmp_path / "cm.csv"
    cm.write_text("\n".join([csv[0]] + [",".join([c.split(",")[0]] + [f"{float(x) / 10:.4f}" for x in c.split(",")[1:]])
                                        for c in csv[1:]]) + "\n")
    md, _ = run_validate(cm, tmp_path / "ss.txt", units="cm", scans=[batch])
    assert "+0.30" in next(x for x in md.splitlines() if x.startswith("| back_neck_height | all |"))
    with pytest.raises(ParameterError, match="--scans"):
        run_validate(cm, tmp_path / "ss.txt", scans=[tmp_path / "ss.txt"])
