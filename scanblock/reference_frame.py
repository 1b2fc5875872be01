"""Reference landmarks in the canonical frame: a reference file's points mapped
through a scan's own detected frame (Size Stream), or fitted rigidly onto the
scan's surface first (CAESAR ``.lnd``, in CAESAR's own frame), and the
reference heights that calibration and validation compare with."""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import numpy as np

from surfacing import MESH_FORMATS, ParameterError, ScanNotFoundError
from surfacing.frame import apply_linear, face_cross

from .reference import HEIGHT_MEASUREMENTS, ReferenceLandmarks

def _matrix(frame) -> np.ndarray:
    """A 4x4 scan -> canonical matrix from a :class:`surfacing.Frame`, a 4x4
    array or a landmark JSON's ``frame`` dict."""
    if isinstance(frame, dict):
        m = frame.get("scan_to_canonical")
        if m is None:
            raise ParameterError("the landmark file's frame has no scan_to_canonical matrix")
        frame = m
    m = np.asarray(getattr(frame, "matrix", frame), dtype=float)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise ParameterError("a frame must be a 4x4 scan-to-canonical matrix")
    return m


def _apply(m: np.ndarray, pts: np.ndarray) -> np.ndarray:
    return apply_linear(pts, m[:3, :3]) + m[:3, 3]


#: Residual (median distance of the .lnd points from the scan's surface after
#: the fit, mm) above which the points are taken not to belong to the scan.
MAX_ALIGN_RESIDUAL_MM = 10.0
#: Surface samples the .lnd points are fitted to.
ALIGN_SAMPLES = 200_000
#: A left-right pair of .lnd points this far apart (mm, horizontally) gives the heading.
ALIGN_PAIR_MIN_MM = 50.0
#: Headings tried about the pairs' heading (deg), or every this many degrees without pairs.
ALIGN_SEEDS_DEG = (-20.0, -10.0, 0.0, 10.0, 20.0)
ALIGN_SEED_STEP_DEG = 30
#: Height of the lowest foot landmark above the floor at the start of the fit, mm.
ALIGN_FEET_MM = 15.0
#: Points kept in each fit step: within this many median distances, and at least this far (mm).
ALIGN_TRIM_MEDIANS, ALIGN_TRIM_MIN_MM = 3.0, 10.0
#: The fit stops when a step moves the points less than this, mm.
ALIGN_TOL_MM = 1e-3


def _surface_samples(vertices: np.ndarray, faces: np.ndarray | None, n: int = ALIGN_SAMPLES) -> np.ndarray:
    """Points spread over the surface by area (the vertices of a point cloud)."""
    if faces is None or len(faces) == 0:
        return np.asarray(vertices, dtype=float)
    v = np.asarray(vertices, dtype=float)
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    area = 0.5 * np.linalg.norm(face_cross(v, faces), axis=1)
    if area.sum() <= 0:
        return v
    rng = np.random.default_rng(0)
    f = rng.choice(len(faces), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    return (1 - s)[:, None] * a[f] + (s * (1 - r2))[:, None] * b[f] + (s * r2)[:, None] * c[f]


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _kabsch(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Proper rotation R and translation t minimising |R a + t - b|."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    r = vt.T @ d @ u.T
    return r, cb - r @ ca


def align_caesar(points: dict[str, np.ndarray], scan, iterations: int = 60) -> tuple[np.ndarray, float]:
    """The rigid map of CAESAR-frame landmarks onto a canonical scan's surface.

    CAESAR's frame has Z up, so the fit starts upright: heading from the
    subject's left-right landmark pairs (acromia, ASIS, trochanters...: the
    subject's left goes to +X) or, without any pair, from twelve headings;
    the lowest foot landmarks a little above the floor.  A trimmed
    iterative-closest-point fit onto the surface (points farther than three
    times the median distance, at least 10 mm, are left out of each step: the
    crotch and other constructed points) then sets all six degrees of freedom.

    Args:
        points: {CAESAR landmark name: (3,) point, mm}.
        scan: the :class:`surfacing.Scan` (canonical frame) of the same subject.

    Returns:
        (4x4 matrix CAESAR -> canonical, median distance of the points from the surface, mm).

    Raises:
        ParameterError: fewer than 4 points, or the best fit leaves the points
            more than :data:`MAX_ALIGN_RESIDUAL_MM` (median) off the surface.
    """
    from scipy.spatial import cKDTree

    names = list(points)
    p = np.array([points[n] for n in names], dtype=float)
    if len(p) < 4:
        raise ParameterError(f"only {len(p)} landmarks: at least 4 are needed to align a .lnd file to the scan")
    target = _surface_samples(scan.vertices, scan.faces)
    tree = cKDTree(target)
    left = []
    for n in names:
        if n.startswith("Lt. ") and "Rt. " + n[4:] in points:
            d = points[n] - points["Rt. " + n[4:]]
            if np.hypot(d[0], d[1]) > ALIGN_PAIR_MIN_MM:
                left.append(d[:2] / np.hypot(d[0], d[1]))
    if left:
        m = np.mean(left, axis=0)
        base = -math.atan2(m[1], m[0])
        seeds = [base + math.radians(a) for a in ALIGN_SEEDS_DEG]
    else:
        seeds = [math.radians(a) for a in range(0, 360, ALIGN_SEED_STEP_DEG)]
    feet = [i for i, n in enumerate(names) if re.search(r"malleolus|digit|metatarsal|calcaneous|sphyrion", n, re.I)]
    best: tuple[float, np.ndarray] | None = None
    for yaw in seeds:
        r = _rz(yaw)
        q = p @ r.T
        t = np.zeros(3)
        t[:2] = np.median(target[:, :2], axis=0) - np.median(q[:, :2], axis=0)
        t[2] = (ALIGN_FEET_MM - q[feet, 2].min()) if feet else float(np.median(target[:, 2]) - np.median(q[:, 2]))
        r_tot, t_tot = r, t
        for _ in range(iterations):
            y = p @ r_tot.T + t_tot
            d, i = tree.query(y)
            keep = d <= max(ALIGN_TRIM_MEDIANS * float(np.median(d)), ALIGN_TRIM_MIN_MM)
            if keep.sum() < 4:
                break
            dr, dt = _kabsch(y[keep], target[i[keep]])
            r_tot, t_tot = dr @ r_tot, dr @ t_tot + dt
            if np.linalg.norm(dt) < ALIGN_TOL_MM and abs(np.trace(dr) - 3.0) < 1e-9:
                break
        d, _ = tree.query(p @ r_tot.T + t_tot)
        med = float(np.median(d))
        if best is None or med < best[0]:
            m4 = np.eye(4)
            m4[:3, :3], m4[:3, 3] = r_tot, t_tot
            best = (med, m4)
    assert best is not None
    if best[0] > MAX_ALIGN_RESIDUAL_MM:
        raise ParameterError(f"the .lnd landmarks do not fit the scan: {best[0]:.0f} mm (median) off its surface "
                             "after the best rigid fit (another subject, or another pose?)")
    return best[1], best[0]


def canonical_points(ref: ReferenceLandmarks, subject: str, frame=None, scan=None) -> dict[str, np.ndarray]:
    """A subject's reference landmarks (scanblock IDs) in the canonical frame.

    Args:
        ref: the reference.
        subject: its subject ID.
        frame: the scan's frame (:class:`surfacing.Frame`, its 4x4
            scan -> canonical matrix or a landmark JSON's ``frame``): needed
            for points in the scan's frame (a Size Stream export).
        scan: the canonical :class:`surfacing.Scan`: needed for CAESAR-frame
            points (.lnd), which are fitted onto its surface; its frame also
            serves as ``frame``.

    Raises:
        ParameterError: the subject is not in the reference, or the frame or
            scan it needs is not given.
    """
    if subject not in ref.points:
        raise ParameterError(f"{ref.source}: no subject {subject}")
    lms = ref.landmarks(subject)
    if not lms:
        return {}
    ids = list(lms)
    pts = np.array([lms[k] for k in ids], dtype=float)
    if ref.frame == "scan":
        if frame is None and scan is not None:
            frame = scan.frame
        if frame is None:
            raise ParameterError(f"{ref.source}: its points are in each scan's own frame; "
                                 f"subject {subject} needs its scan's frame")
        out = _apply(_matrix(frame), pts)
    elif ref.frame == "caesar":
        if scan is None:
            raise ParameterError(f"{ref.source}: CAESAR-frame points are fitted onto the scan; "
                                 f"subject {subject} needs its scan")
        m, _ = align_caesar(ref.points[subject], scan)
        out = _apply(m, pts)
    else:  # pragma: no cover -- the readers set one of the two
        raise ParameterError(f"{ref.source}: unknown frame {ref.frame!r}")
    return {k: out[j] for j, k in enumerate(ids)}


def height_row(points: dict[str, np.ndarray]) -> dict[str, float]:
    """Heights above the floor (canonical z, mm) of canonical reference points:
    one per landmark ID, and the height measurements of :data:`HEIGHT_MEASUREMENTS`
    whose landmarks are all there."""
    row = {k: float(v[2]) for k, v in points.items()}
    for mid, base in HEIGHT_MEASUREMENTS.items():
        if all(b in row for b in base):
            row[mid] = float(np.mean([row[b] for b in base]))
    return row


# --- the frames of landmark files and scans ------------------------------------------


def read_landmark_json(path: str | os.PathLike) -> dict | None:
    """A scanblock landmark JSON (``scanblock landmarks``/``batch`` output), or
    None when the file is JSON of another kind."""
    import json

    p = Path(path)
    try:
        d = json.loads(p.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ParameterError(f"{p}: not a JSON file ({exc})") from exc
    except OSError as exc:
        raise ScanNotFoundError(f"{p}: cannot be read ({exc.strerror or exc})") from None
    if not isinstance(d, dict) or not str(d.get("schema", "")).startswith("scanblock.landmarks/"):
        return None
    return d


def landmark_json_names(path: str | os.PathLike, d: dict) -> list[str]:
    """The names a landmark JSON may go by: its scan's file name, its own stem
    and its folder's name (``OUT/NAME/landmarks.json`` of a batch)."""
    p = Path(path)
    return [n for n in (Path(str(d.get("source", ""))).name, p.stem, p.parent.name) if n]


class _Surface:
    """The vertices and faces :func:`align_caesar` fits onto."""

    def __init__(self, vertices: np.ndarray, faces: np.ndarray | None):
        self.vertices, self.faces = vertices, faces


def json_canonical_points(ref: ReferenceLandmarks, key: str, path: str | os.PathLike, d: dict) -> dict[str, np.ndarray]:
    """A subject's reference points in the canonical frame of a landmark JSON:
    through the frame it records; CAESAR points are fitted onto the scan it
    names, brought into that same frame."""
    if ref.frame == "scan":
        return canonical_points(ref, key, frame=d.get("frame") or {})
    from surfacing import load_scan

    src = Path(str(d.get("source", "")))
    if not src.is_file():
        raise ParameterError(f"{path}: {ref.source} is fitted onto the scan, and the scan this landmark file "
                             f"names ({src}) is not there; give the scans instead")
    raw = load_scan(src)
    m = _matrix(d.get("frame") or {})
    return canonical_points(ref, key, scan=_Surface(_apply(m, np.asarray(raw.vertices, dtype=float)), raw.faces))


#: Files taken as scans by :func:`source_points` (anything else: a landmark JSON).
SCAN_FILES = tuple("." + f for f in MESH_FORMATS + ("xyz", "pts"))


def source_points(ref: ReferenceLandmarks, sources: list[str | os.PathLike],
                  keys: set[str] | None = None) -> dict[str, dict[str, np.ndarray]]:
    """Canonical reference points of the subjects the sources stand for.

    Args:
        ref: the reference.
        sources: scan files (prepared with the default detection, as
            ``scanblock landmarks`` does), landmark JSON files, or folders of
            either (a ``scanblock batch`` output folder).
        keys: only these subject keys (default: every one found).

    Returns:
        subject key -> {landmark ID: canonical (3,) point}.
    """
    files: list[Path] = []
    for s in sources:
        p = Path(s)
        if p.is_dir():
            files += sorted(q for q in p.rglob("*") if q.is_file()
                            and (q.suffix.lower() in SCAN_FILES or (q.suffix.lower() == ".json"
                                                                    and q.name != "summary.json")))
        elif p.is_file():
            files.append(p)
        else:
            raise ScanNotFoundError(f"{p}: no such file or folder")
    out: dict[str, dict[str, np.ndarray]] = {}
    for f in files:
        if f.suffix.lower() in SCAN_FILES:
            key = ref.key_for(f.name)
            if key is None or key in out or (keys is not None and key not in keys):
                continue
            from surfacing import prepare_scan

            out[key] = canonical_points(ref, key, scan=prepare_scan(f))
            continue
        if f.suffix.lower() != ".json":
            continue
        d = read_landmark_json(f)
        if d is None:
            continue
        key = next((k for k in map(ref.key_for, landmark_json_names(f, d)) if k is not None), None)
        if key is None or key in out or (keys is not None and key not in keys):
            continue
        out[key] = json_canonical_points(ref, key, f, d)
    return out
