"""Reference landmarks from another scanner or a survey: a Size Stream
landmark export and a CAESAR ``.lnd`` file, as reference data for
``scanblock calibrate`` and ``scanblock validate``.

Both readers return a :class:`ReferenceLandmarks`: per subject, the file's own
landmark names and their points, in the frame the file gives them in.

* A **Size Stream export** (tab-separated text) gives every subject's points in
  the frame and units of its own scan (the mesh Size Stream wrote).  Such
  points go to the canonical frame through the very transform the scan takes,
  ``scan.frame.to_canonical`` (:func:`canonical_points`), so a frame detection
  that turns or shifts the body moves the reference with it.
* A **CAESAR .lnd file** gives one subject's palpated landmarks in CAESAR's
  frame (mm, Z up, its own origin and heading).  Its points are aligned
  rigidly to the scan's surface first (:func:`align_caesar`): the stickers lie
  on the skin, so a rigid fit of the points onto the surface recovers the map.

Subjects are named by :func:`subject_id`: a CAESAR number (``csr0014a``) where
the name holds one (``SS_OUT_csr0014a-F-CFW-NkAll.obj``, ``CSR0014A``,
``csr0014a.lnd``), so scan files, export rows and ``.lnd`` files match;
otherwise the file stem without Size Stream's ``SS_OUT_`` prefix.

Only landmarks with a counterpart among scanblock's (:data:`SIZESTREAM_IDS`,
:data:`CAESAR_IDS`) become reference heights; the rest (hips, knees...) are
kept in :attr:`ReferenceLandmarks.points` for other uses.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from surfacing import ParameterError, ScanNotFoundError

#: Size Stream landmark name -> scanblock landmark ID.  The subject's left is
#: Size Stream's "Left" (+X in its meshes, which face +Z with +Y up: checked
#: against CAESAR's palpated Lt./Rt. points).  ``ArmpitLeft/Right`` is a
#: construction point about 33 mm off the surface, under the arm.
SIZESTREAM_IDS: dict[str, str] = {
    "NeckBack": "back_neck", "NeckFront": "front_neck",
    "NeckLeft": "side_neck_left", "NeckRight": "side_neck_right",
    "ShoulderLeft": "shoulder_left", "ShoulderRight": "shoulder_right",
    "ArmpitLeft": "axilla_left", "ArmpitRight": "axilla_right",
    "ApexBustLeft": "bust_left", "ApexBustRight": "bust_right",
    "WaistBack": "back_waist", "WaistFront": "front_waist",
    "WaistLeft": "side_waist_left", "WaistRight": "side_waist_right",
}

#: CAESAR landmark name (trailing dots dropped) -> scanblock landmark ID.
#: CAESAR's Lt./Rt. are the subject's left and right.  The anterior and
#: posterior axilla points are the folds' lowest points, the study's axilla
#: fold points.
CAESAR_IDS: dict[str, str] = {
    "Cervicale": "back_neck", "Suprasternale": "front_neck",
    "Lt. Acromion": "shoulder_left", "Rt. Acromion": "shoulder_right",
    "Lt. Axilla, Ant": "front_axilla_fold_left", "Rt. Axilla, Ant": "front_axilla_fold_right",
    "Lt. Axilla, Post": "back_axilla_fold_left", "Rt. Axilla, Post": "back_axilla_fold_right",
    "Lt. Thelion/Bustpoint": "bust_left", "Rt. Thelion/Bustpoint": "bust_right",
    "Waist, Preferred, Post": "back_waist",
}

#: Height measurements (catalogue IDs) and the landmarks they are the height
#: of (bilateral ones: the mean of both sides, as ``scanblock measure``).
HEIGHT_MEASUREMENTS: dict[str, tuple[str, ...]] = {
    "back_neck_height": ("back_neck",), "front_neck_height": ("front_neck",),
    "side_neck_height": ("side_neck_left", "side_neck_right"),
    "shoulder_height": ("shoulder_left", "shoulder_right"),
    "axilla_height": ("axilla_left", "axilla_right"),
    "bust_height": ("bust_left", "bust_right"),
    "waist_height": ("back_waist",),
}

#: Values of a Size Stream export that mean "not measured".
_MISSING = {"", "unavailable", "n/a", "na", "nan", "none", "-"}

_CAESAR_NUMBER = re.compile(r"(?<![A-Za-z0-9])csr(\d{1,5})([A-Za-z]?)(?![0-9])", re.IGNORECASE)
_SCAN_EXT = re.compile(r"\.(obj|ply|stl|off|glb|gltf|xyz|pts|txt|csv|lnd|json|wrl)$", re.IGNORECASE)

#: Formats :func:`read_reference` reads.


def _file_name(name: str | os.PathLike) -> str:
    return str(name).strip().replace("\\", "/").rsplit("/", 1)[-1].strip()


def scan_key(name: str | os.PathLike) -> str:
    """A scan's name without folder, scan extension and Size Stream's
    ``SS_OUT_`` prefix (``csr0590a-F-CFW-LRSh-NkAll``): what tells two scans
    of one subject apart."""
    s = _SCAN_EXT.sub("", _file_name(name))
    return re.sub(r"^SS_OUT_", "", s, flags=re.IGNORECASE).strip()


def subject_id(name: str | os.PathLike) -> str:
    """The subject a file or row name stands for: its CAESAR number
    (``csr0014a``: four digits, lower case; ``CSR14A`` and ``csr00014a`` are
    the same subject) where it holds one, else :func:`scan_key`."""
    m = _CAESAR_NUMBER.search(_file_name(name))
    return f"csr{int(m.group(1)):04d}{m.group(2).lower()}" if m else scan_key(name)


@dataclass(frozen=True, eq=False)
class ReferenceLandmarks:
    """Reference landmarks of one or more subjects.

    Attributes:
        source: the file read.
        format: "sizestream" or "caesar_lnd".
        frame: "scan" (each subject's points are in the frame and units of its
            own scan: map them with the scan's :class:`surfacing.Frame`) or
            "caesar" (CAESAR's frame, mm, Z up, own origin: align to the scan
            with :func:`align_caesar`).
        units: of the points: "scan" (the scan's own units) or "mm".
        points: subject key -> {the file's landmark name: (3,) point};
            landmarks the file marks as not measured are left out.  The key
            is the subject ID (:func:`subject_id`), or, for a subject with
            several scans (rows), each scan's :func:`scan_key`.
        names: subject key -> the row's or file's own name for it (the scan
            file named in a Size Stream row, the .lnd file's name).
        ids: the file's landmark name -> scanblock landmark ID, for the
            landmarks that have one.
    """

    source: str
    format: str
    frame: str
    units: str
    points: dict[str, dict[str, np.ndarray]]
    names: dict[str, str] = field(default_factory=dict)
    ids: dict[str, str] = field(default_factory=dict)

    @property
    def subjects(self) -> tuple[str, ...]:
        return tuple(self.points)

    def key_for(self, scan: str | os.PathLike) -> str | None:
        """The subject key of a scan file (or name): the row naming that very
        file, else its subject ID or its :func:`scan_key` where that is a key;
        None when the reference has no such subject."""
        fname = _file_name(scan).lower()
        for k, n in self.names.items():
            if _file_name(n).lower() == fname:
                return k
        for k in (subject_id(scan), scan_key(scan)):
            if k in self.points:
                return k
        return None

    def landmarks(self, subject: str) -> dict[str, np.ndarray]:
        """A subject's points by scanblock landmark ID, in the file's frame."""
        pts = self.points[subject]
        return {lid: pts[name] for name, lid in self.ids.items() if name in pts}


def detect_format(path: str | os.PathLike) -> str | None:
    """"sizestream" or "caesar_lnd" when the file is one of those (by its
    extension or first line; a folder holding .lnd files is "caesar_lnd"),
    None otherwise (a CSV table, say)."""
    p = Path(path)
    if p.suffix.lower() == ".lnd":
        return "caesar_lnd"
    if p.is_dir():
        return "caesar_lnd" if any(q.suffix.lower() == ".lnd" for q in p.iterdir()) else None
    if not p.is_file():
        return None
    try:
        with open(p, "rb") as fh:
            head = fh.read(4096)
    except OSError:
        return None
    line = _decode(head).split("\n", 1)[0].rstrip("\r")
    if line.lstrip().upper().startswith("SUBJECT_ID"):
        return "caesar_lnd"
    cells = line.split("\t")
    if len(cells) >= 4 and cells[0].strip() == "" and cells[1].strip() and not cells[2].strip() \
            and not cells[3].strip():
        return "sizestream"
    return None


def read_reference(path: str | os.PathLike, subjects: set[str] | None = None) -> ReferenceLandmarks:
    """Read a Size Stream export, a CAESAR .lnd file or a folder of .lnd
    files (one subject each), by :func:`detect_format`.

    Args:
        path: the file or folder.
        subjects: only these subject IDs (:func:`subject_id`); default: all.
            The files of a folder are chosen by their names.
    """
    p = Path(path)
    fmt = detect_format(p)
    if not p.exists():
        raise ScanNotFoundError(f"{p}: no such file")
    if fmt == "sizestream":
        return read_sizestream(p, subjects)
    if fmt == "caesar_lnd" and p.is_dir():
        points: dict[str, dict[str, np.ndarray]] = {}
        names: dict[str, str] = {}
        ids: dict[str, str] = {}
        for f in sorted(q for q in p.iterdir() if q.suffix.lower() == ".lnd"):
            if subjects is not None and subject_id(f.name) not in subjects:
                continue
            one = read_lnd(f)
            for k, v in one.points.items():
                if k in points:
                    raise ParameterError(f"{f}: subject {k} again (also in {names[k]})")
                points[k], names[k] = v, one.names[k]
            ids.update(one.ids)
        return ReferenceLandmarks(str(p), "caesar_lnd", "caesar", "mm", points, names, ids)
    if fmt == "caesar_lnd":
        ref = read_lnd(p)
        if subjects is not None:
            ref = ReferenceLandmarks(ref.source, ref.format, ref.frame, ref.units,
                                     {k: v for k, v in ref.points.items() if k in subjects},
                                     {k: v for k, v in ref.names.items() if k in subjects}, ref.ids)
        return ref
    raise ParameterError(f"{p}: neither a Size Stream landmark export nor a CAESAR .lnd file")


def _decode(data: bytes) -> str:
    for enc in ("utf-8-sig", "latin-1"):
        try:
            return data.decode(enc)
        except UnicodeDecodeError:
            continue
    return data.decode("latin-1", errors="replace")  # pragma: no cover -- latin-1 decodes any byte


def _read_text(path: str | os.PathLike) -> str:
    p = Path(path)
    if not p.is_file():
        raise ScanNotFoundError(f"{p}: no such file")
    data = p.read_bytes()
    if b"\x00" in data[:4096]:
        raise ParameterError(f"{p}: a binary file, not a landmark text file")
    return _decode(data)


def read_sizestream(path: str | os.PathLike, subjects: set[str] | None = None) -> ReferenceLandmarks:
    """Read a Size Stream landmark export.

    The file is tab-separated: a header row naming each landmark in the first
    of three cells (the other two empty), after one empty cell; then one row per
    scan: the scan's file name, then x, y, z of each landmark in that scan's
    frame and units.  "Unavailable" (or an empty cell) marks a landmark not
    found.

    Args:
        path: the export.
        subjects: read only the rows of these subject IDs (:func:`subject_id`);
            the others are skipped unparsed.  Default: every row.

    Returns:
        The reference, keyed by subject ID; a subject with several rows (two
        scans of one person) gets one key per row, its :func:`scan_key`.

    Raises:
        ScanNotFoundError, ParameterError (one line: the file, the line and what is wrong).
    """
    p = Path(path)
    lines = _read_text(p).splitlines()
    if not lines:
        raise ParameterError(f"{p}: empty file")
    head = lines[0].split("\t")
    if len(head) < 4 or head[0].strip() or not head[1].strip():
        raise ParameterError(f"{p}: not a Size Stream landmark export (the header must start with an empty cell, "
                             "then name each landmark followed by two empty cells)")
    names: list[str] = []
    for k in range(1, len(head), 3):
        name = head[k].strip()
        if not name:
            if any(c.strip() for c in head[k:]):
                raise ParameterError(f"{p}: header cell {k + 1} is empty where a landmark name is due")
            break
        if any(c.strip() for c in head[k + 1:k + 3]):
            raise ParameterError(f"{p}: landmark {name!r} of the header is not followed by two empty cells")
        names.append(name)
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ParameterError(f"{p}: landmark names repeated in the header: {', '.join(dup)}")
    rows: list[tuple[int, str, str, list[str]]] = []
    for i, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split("\t")
        name = cells[0].strip()
        if not name:
            raise ParameterError(f"{p} line {i}: no scan name in the first cell")
        sid = subject_id(name)
        if subjects is not None and sid not in subjects:
            continue  # left unparsed
        rows.append((i, name, sid, cells[1:]))
    count: dict[str, int] = {}
    for _, _, sid, _ in rows:
        count[sid] = count.get(sid, 0) + 1
    points: dict[str, dict[str, np.ndarray]] = {}
    row_names: dict[str, str] = {}
    first_line: dict[str, int] = {}
    for i, name, sid, values in rows:
        key = sid if count[sid] == 1 else scan_key(name)
        if key in first_line:
            raise ParameterError(f"{p} line {i}: a second row for scan {name!r} (first on line {first_line[key]})")
        if len(values) < 3 * len(names) or any(c.strip() for c in values[3 * len(names):]):
            raise ParameterError(f"{p} line {i}: {len(values)} values where the header asks for "
                                 f"{3 * len(names)} (x, y, z of {len(names)} landmarks)")
        pts: dict[str, np.ndarray] = {}
        for k, lname in enumerate(names):
            xyz = [c.strip() for c in values[3 * k:3 * k + 3]]
            if all(c.lower() in _MISSING for c in xyz):
                continue
            try:
                v = np.array([float(c) for c in xyz])
            except ValueError:
                raise ParameterError(f"{p} line {i}: landmark {lname!r} has no number in {' / '.join(xyz)!r}") from None
            if not np.all(np.isfinite(v)):
                continue
            pts[lname] = v
        first_line[key] = i
        points[key] = pts
        row_names[key] = name
    if subjects is None and not points:
        raise ParameterError(f"{p}: a header but no rows")
    ids = {n: SIZESTREAM_IDS[n] for n in names if n in SIZESTREAM_IDS}
    return ReferenceLandmarks(str(p), "sizestream", "scan", "scan", points, row_names, ids)


def _lnd_key(name: str) -> str:
    """A CAESAR landmark name without the trailing dots and spaces some files carry."""
    return " ".join(name.split()).rstrip(". ")


def read_lnd(path: str | os.PathLike) -> ReferenceLandmarks:
    """Read a CAESAR landmark file (``.lnd``).

    After header lines ``KEY = value`` up to ``AUX =``, each line is
    ``INDEX LONGITUDE LATITUDE RADIUS X Y Z NAME``: the last three numbers are
    the point in CAESAR's frame (mm, Z up); a longitude or latitude of -999
    marks a landmark not picked.  ``END =`` ends the list.  The subject is the
    file's ``SUBJECT_ID`` where that holds a CAESAR number, else the file's
    name (:func:`subject_id`).

    Raises:
        ScanNotFoundError, ParameterError (one line).
    """
    p = Path(path)
    text = _read_text(p)
    header: dict[str, str] = {}
    pts: dict[str, np.ndarray] = {}
    body = False
    for i, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if not body:
            key, eq, val = line.partition("=")
            if not eq:
                raise ParameterError(f"{p} line {i}: not a CAESAR .lnd file (header lines are KEY = value)")
            header[key.strip().upper()] = val.strip()
            if key.strip().upper() == "AUX":
                body = True
            continue
        if line.upper().replace(" ", "").startswith("END="):
            break
        parts = line.split()
        try:
            int(parts[0])
            lon, lat = float(parts[1]), float(parts[2])
            xyz = np.array([float(x) for x in parts[4:7]])
            if len(parts) < 8:
                raise ValueError
        except (ValueError, IndexError):
            raise ParameterError(f"{p} line {i}: expected INDEX LONGITUDE LATITUDE RADIUS X Y Z NAME, "
                                 f"got {line[:60]!r}") from None
        if lon == -999 or lat == -999 or not np.all(np.isfinite(xyz)):
            continue
        pts[_lnd_key(" ".join(parts[7:]))] = xyz
    if "SUBJECT_ID" not in header:
        raise ParameterError(f"{p}: not a CAESAR .lnd file (no SUBJECT_ID line)")
    if not body:
        raise ParameterError(f"{p}: no landmarks (no 'AUX =' line before the landmark list)")
    if not pts:
        raise ParameterError(f"{p}: no landmark picked")
    sid_text = header.get("SUBJECT_ID", "")
    sid = subject_id(sid_text) if _CAESAR_NUMBER.search(sid_text) else subject_id(p.name)
    ids = {n: CAESAR_IDS[n] for n in pts if n in CAESAR_IDS}
    return ReferenceLandmarks(str(p), "caesar_lnd", "caesar", "mm", {sid: pts}, {sid: p.name}, ids)


# --- into the canonical frame ----------------------------------------------------
