"""Reading scan files: triangle meshes and point clouds, via trimesh.

Supported: OBJ, PLY (mesh or vertices only), STL, OFF, GLB/GLTF meshes, and
XYZ / CSV / TXT text point clouds (three numeric columns, optional header).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import CorruptScanError, EmptyScanError, ScanNotFoundError, UnknownFormatError

#: File extensions read as triangle meshes (or, for PLY, point clouds).
MESH_FORMATS = ("obj", "ply", "stl", "off", "glb", "gltf")
#: Mesh formats whose coincident vertices are welded on loading.
MERGE_FORMATS = ("stl", "obj", "glb", "gltf")
#: File extensions read as whitespace- or comma-separated point clouds.
POINT_FORMATS = ("xyz", "csv", "txt", "pts")


@dataclass(frozen=True, eq=False)
class RawScan:
    """Geometry exactly as stored in the file, in the file's own frame and units.

    Attributes:
        vertices: (N, 3) float64 coordinates.
        faces: (M, 3) int64 triangle indices, or None for a point cloud.
        path: the file it came from ("" for in-memory data).
        format: lower-case file extension.
    """

    vertices: np.ndarray
    faces: np.ndarray | None = None
    path: str = ""
    format: str = ""
    notes: tuple[str, ...] = field(default=())

    @property
    def is_point_cloud(self) -> bool:
        """True when the scan has no faces."""
        return self.faces is None or len(self.faces) == 0


def _read_points_text(path: Path) -> np.ndarray:
    """Read an XYZ/CSV point cloud: the first three numeric columns of each row."""
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except UnicodeDecodeError as exc:
        raise CorruptScanError(f"{path}: not a text point cloud (undecodable bytes)") from exc
    rows = []
    bad = 0
    for line in text.splitlines():
        line = line.strip()
        if not line or line[0] in "#/%":
            continue
        parts = line.replace(",", " ").replace(";", " ").split()
        try:
            vals = [float(p) for p in parts[:3]]
        except ValueError as exc:
            bad += 1
            if rows:  # a non-numeric row after data: corrupt file
                raise CorruptScanError(f"{path}: non-numeric row in point cloud: {line[:40]!r}") from exc
            continue  # header row(s)
        if len(vals) < 3:
            raise CorruptScanError(f"{path}: row with fewer than 3 coordinates: {line[:40]!r}")
        rows.append(vals)
    if bad > 3 and not rows:
        raise CorruptScanError(f"{path}: no numeric x y z rows found")
    return np.asarray(rows, dtype=np.float64).reshape(-1, 3)


def _check_binary_stl(path: Path) -> None:
    """Binary STL states its triangle count: reject a truncated file."""
    size = path.stat().st_size
    with open(path, "rb") as fh:
        head = fh.read(84)
    if head[:5].lower() == b"solid" and b"facet" in path.read_bytes()[:2048]:
        return  # ASCII STL
    if len(head) < 84:
        raise CorruptScanError(f"{path}: truncated STL header")
    count = int.from_bytes(head[80:84], "little")
    if size < 84 + 50 * count:
        raise CorruptScanError(
            f"{path}: truncated STL: header says {count} triangles, file holds "
            f"{max(0, (size - 84) // 50)}"
        )


_PLY_SIZES = {"char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2, "int16": 2, "uint16": 2,
              "int": 4, "uint": 4, "int32": 4, "uint32": 4, "float": 4, "float32": 4, "double": 8, "float64": 8}


def _check_ply(path: Path) -> None:
    """A PLY header states its element counts: reject a file that ends before
    its data does (trimesh reads what is there, silently)."""
    with open(path, "rb") as fh:
        head = fh.read(65536)
    end = head.find(b"end_header")
    if not head.startswith(b"ply") or end < 0:
        return  # trimesh gives the error
    body_start = head.index(b"\n", end) + 1 if b"\n" in head[end:] else len(head)
    lines = head[:end].decode("ascii", "replace").splitlines()
    fmt = next((ln.split()[1] for ln in lines if ln.startswith("format")), "ascii")
    elements: list[list] = []  # [name, count, fixed size, list count size]
    for ln in lines:
        w = ln.split()
        if len(w) >= 3 and w[0] == "element":
            elements.append([w[1], int(w[2]) if w[2].isdigit() else 0, 0, 0])
        elif len(w) >= 3 and w[0] == "property" and elements:
            if w[1] == "list" and len(w) >= 5:
                elements[-1][3] += _PLY_SIZES.get(w[2], 1)
            else:
                elements[-1][2] += _PLY_SIZES.get(w[1], 4)
    declared = " and ".join(f"{n} {name}" for name, n, _, _ in elements) + " elements"
    size = path.stat().st_size - body_start
    if fmt == "ascii":
        with open(path, "rb") as fh:
            fh.seek(body_start)
            rows = sum(1 for ln in fh if ln.strip())
        want = sum(n for _, n, _, _ in elements)
        if rows < want:
            raise CorruptScanError(f"{path}: truncated PLY: the header declares {declared}, the file holds "
                                   f"{rows} data lines")
    elif size < sum(n * (fixed + listed) for _, n, fixed, listed in elements):
        raise CorruptScanError(f"{path}: truncated PLY: the header declares {declared}, the file holds "
                               f"{size} bytes of data")


def _from_trimesh(obj) -> tuple[np.ndarray, np.ndarray | None]:
    import trimesh

    if isinstance(obj, trimesh.Scene):
        geoms = [g for g in obj.dump() if hasattr(g, "vertices")]
        meshes = [g for g in geoms if isinstance(g, trimesh.Trimesh)]
        if meshes:
            obj = trimesh.util.concatenate(meshes)
        elif geoms:
            obj = geoms[0]
        else:
            return np.zeros((0, 3)), None
    verts = np.asarray(obj.vertices, dtype=np.float64)
    faces = getattr(obj, "faces", None)
    if faces is not None:
        faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        if len(faces) == 0:
            faces = None
        elif faces.min() < 0 or faces.max() >= len(verts):
            raise CorruptScanError("face indices point outside the vertex list")
    return verts, faces


def load_scan(path: str | os.PathLike) -> RawScan:
    """Read a scan file.

    Args:
        path: a mesh (OBJ, PLY, STL, OFF, GLB, GLTF) or point cloud (PLY with
            vertices only, XYZ, CSV, TXT, PTS).

    Returns:
        The raw geometry in the file's frame and units.

    Raises:
        ScanNotFoundError, UnknownFormatError, CorruptScanError, EmptyScanError.
    """
    p = Path(path)
    if not p.exists():
        raise ScanNotFoundError(f"{p}: no such file")
    if not p.is_file():
        raise ScanNotFoundError(f"{p}: not a regular file")
    ext = p.suffix.lower().lstrip(".")
    if ext not in MESH_FORMATS + POINT_FORMATS:
        known = ", ".join(MESH_FORMATS + POINT_FORMATS)
        what = f"unknown scan format '.{ext}'" if ext else "no file extension to tell the scan format by"
        raise UnknownFormatError(f"{p}: {what} (supported: {known})")
    if p.stat().st_size == 0:
        raise EmptyScanError(f"{p}: the file is empty")

    if ext in POINT_FORMATS:
        verts, faces = _read_points_text(p), None
    else:
        import trimesh

        if ext == "stl":
            _check_binary_stl(p)
        elif ext == "ply":
            _check_ply(p)
        try:
            obj = trimesh.load(str(p), file_type=ext, process=False, force=None)
            verts, faces = _from_trimesh(obj)
            if faces is not None and ext in MERGE_FORMATS:
                # STL stores every triangle with its own corners, glTF and OBJ split
                # vertices at texture seams: weld coincident vertices so that
                # neighbouring faces share edges (sections chain through them).
                m = trimesh.Trimesh(verts, faces, process=False)
                m.merge_vertices(merge_tex=True, merge_norm=True)
                verts, faces = np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces, dtype=np.int64)
        except (CorruptScanError, EmptyScanError):
            raise
        except Exception as exc:  # trimesh raises many types on bad bytes
            msg = str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__
            raise CorruptScanError(f"{p}: cannot read {ext.upper()} file ({msg})") from exc
    if verts.size == 0:
        raise EmptyScanError(f"{p}: no vertices in the file")
    return RawScan(vertices=verts, faces=faces, path=str(p), format=ext)
