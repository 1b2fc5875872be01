"""Cleaning raw scans: invalid vertices, degenerate faces, stray components,
and a scanner floor or platform.  Every step reports what it removed."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .frame import face_cross
from .params import Params, param, span


@dataclass(frozen=True)
class CleaningParams(Params):
    """Tunable thresholds of the cleaning steps.

    Attributes:
        stray_area_fraction: a mesh component with less than this fraction of
            the largest component's area is stray (noise, eyes, floating bits).
        stray_point_fraction: the same for point-cloud clusters, by point count.
        cluster_voxel_mm: voxel edge used to cluster point clouds into components, mm.
        outlier_spacings: a cloud point whose ``outlier_neighbours``-th
            nearest neighbour lies further than this many times the median of
            that distance is an outlier, removed before clustering (0: none).
        outlier_neighbours: see ``outlier_spacings``.
        floor_search_mm: height above the lowest point searched for a platform, mm.
        floor_tolerance_mm: geometry within this height of the platform plane is
            removed with it, mm.
        floor_min_area_mm2: a flat horizontal region larger than this at the
            bottom is a platform, mm^2.
        floor_normal_z: faces whose unit normal has |z| above this are flat.
        floor_bin_mm: height bins in which flat area is summed, mm.
        unit_guess_range_mm: (from, to): before the units are known, a cloud's
            largest extent in this range (mm, cm or m) sets the voxel size's units.
        fallback_voxels_per_extent: when no unit fits, the voxel is the
            cloud's largest extent divided by this.
        hole_fill_max_mm: a mesh hole whose rim is at most this long is
            closed by a fan of triangles before sectioning (0: none), mm;
            larger holes are bridged per section.
        max_open_holes: more holes than this left open (after the small
            ones are closed) give a scan warning: scattered defects, not the
            few occlusion holes of a booth scanner.
    """

    stray_area_fraction: float = param(0.005, ge=0.0, le=1.0)
    stray_point_fraction: float = param(0.005, ge=0.0, le=1.0)
    cluster_voxel_mm: float = param(12.0, ge=0.1, le=1000.0)
    outlier_spacings: float = param(10.0, ge=0.0, le=1000.0)
    outlier_neighbours: int = param(8, ge=1, le=100)
    floor_search_mm: float = param(150.0, ge=0.0, le=1000.0)
    floor_tolerance_mm: float = param(4.0, ge=0.0, le=200.0)
    floor_min_area_mm2: float = param(1.5e5, ge=0.0, le=1e8)
    floor_normal_z: float = param(0.95, ge=0.0, le=1.0)
    floor_bin_mm: float = param(2.0, ge=0.1, le=100.0)
    unit_guess_range_mm: tuple[float, float] = span((1200.0, 2600.0), gt=0.0, le=1e5)
    fallback_voxels_per_extent: float = param(150.0, ge=1.0, le=1e4)
    hole_fill_max_mm: float = param(250.0, ge=0.0, le=1e4)
    max_open_holes: int = param(20, ge=0, le=1_000_000)


@dataclass(frozen=True)
class CleaningReport:
    """What cleaning removed.  Counts refer to the raw scan."""

    invalid_vertices: int = 0
    degenerate_faces: int = 0
    stray_components: int = 0
    stray_vertices: int = 0
    floor_removed: int = 0
    floor_height: float | None = None
    notes: tuple[str, ...] = field(default=())
    warnings: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict:
        """Plain JSON-ready dict."""
        return {
            "invalid_vertices": self.invalid_vertices,
            "degenerate_faces": self.degenerate_faces,
            "stray_components": self.stray_components,
            "stray_vertices": self.stray_vertices,
            "floor_removed": self.floor_removed,
            "floor_height": self.floor_height,
            "notes": list(self.notes),
            "warnings": list(self.warnings),
        }


def _all3(b: np.ndarray) -> np.ndarray:
    """Row-wise ``all`` of an (N, 3) boolean array (numpy's axis-1 reduce of
    length 3 is several times slower than two elementwise ands)."""
    return b[:, 0] & b[:, 1] & b[:, 2]


def compact(vertices: np.ndarray, faces: np.ndarray | None, keep_v: np.ndarray,
            cross: np.ndarray | None = None):
    """Keep the vertices in mask ``keep_v`` and the faces that use only them.

    Returns:
        (vertices, faces, cross) with ``cross`` (per-face data) filtered alike.
    """
    if faces is None:
        return vertices[keep_v], None, None
    if keep_v.all():  # nothing to drop: keep the arrays as they are
        return vertices, faces, cross
    fkeep = _all3(keep_v[faces])
    remap = np.full(len(vertices), -1, dtype=np.int64)
    remap[keep_v] = np.arange(int(keep_v.sum()))
    return vertices[keep_v], remap[faces[fkeep]], (None if cross is None else cross[fkeep])


def remove_invalid(vertices: np.ndarray, faces: np.ndarray | None):
    """Drop NaN/inf vertices, degenerate faces and unreferenced vertices.

    Returns:
        (vertices, faces, face_cross, n_invalid_vertices, n_degenerate_faces)
    """
    finite = _all3(np.isfinite(vertices))
    n_bad = int((~finite).sum())
    if faces is None:
        return vertices[finite], None, None, n_bad, 0
    if n_bad:
        faces = faces[_all3(finite[faces])]
    cross = face_cross(vertices, faces)
    area2 = np.sqrt(np.einsum("ij,ij->i", cross, cross))
    scale = max(float(np.ptp(vertices[finite], axis=0).max()) if finite.any() else 1.0, 1e-30)
    ok = (
        (faces[:, 0] != faces[:, 1])
        & (faces[:, 1] != faces[:, 2])
        & (faces[:, 0] != faces[:, 2])
        & (area2 > 1e-12 * scale * scale)
    )
    n_deg = int((~ok).sum())
    if n_deg:  # (no copies of a clean mesh: they matter at millions of faces)
        faces, cross = faces[ok], cross[ok]
    used = np.zeros(len(vertices), dtype=bool)
    used[faces.ravel()] = True
    v, f, cr = compact(vertices, faces, used & finite, cross)
    return v, f, cr, n_bad, n_deg


def mesh_components(n_vertices: int, faces: np.ndarray) -> np.ndarray:
    """Connected-component label of each vertex of a triangle mesh."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    a = np.concatenate([faces[:, 0], faces[:, 1]])
    b = np.concatenate([faces[:, 1], faces[:, 2]])
    g = coo_matrix((np.ones(len(a), dtype=np.int8), (a, b)), shape=(n_vertices, n_vertices))
    return connected_components(g, directed=False)[1]


def point_clusters(points: np.ndarray, voxel: float) -> np.ndarray:
    """Cluster label of each point: connected occupied voxels (26-neighbourhood)."""
    from scipy import ndimage

    ijk = np.floor((points - points.min(axis=0)) / voxel).astype(np.int64)
    shape = ijk.max(axis=0) + 1
    if np.prod(shape) > 5e7:  # a huge sparse cloud: coarser grid
        return point_clusters(points, voxel * 2.0)
    grid = np.zeros(shape, dtype=bool)
    grid[ijk[:, 0], ijk[:, 1], ijk[:, 2]] = True
    lab, _ = ndimage.label(grid, structure=np.ones((3, 3, 3)))
    return lab[ijk[:, 0], ijk[:, 1], ijk[:, 2]] - 1


def remove_stray(vertices: np.ndarray, faces: np.ndarray | None, params: CleaningParams,
                 cross: np.ndarray | None = None):
    """Drop components much smaller than the largest one.

    Returns:
        (vertices, faces, face_cross, n_components_removed, n_vertices_removed)
    """
    if len(vertices) == 0:
        return vertices, faces, cross, 0, 0
    if faces is not None:
        label = mesh_components(len(vertices), faces)
        cr = face_cross(vertices, faces) if cross is None else cross
        area = 0.5 * np.sqrt(np.einsum("ij,ij->i", cr, cr))
        size = np.bincount(label[faces[:, 0]], weights=area, minlength=label.max() + 1)
        keep_comp = size >= params.stray_area_fraction * size.max()
    else:
        n0 = len(vertices)
        vertices = remove_outliers(vertices, params)
        n_out = n0 - len(vertices)
        label = point_clusters(vertices, _voxel_in_units(vertices, params))
        size = np.bincount(label).astype(float)
        keep_comp = size >= params.stray_point_fraction * size.max()
    keep_v = keep_comp[label]
    v, f, cr = compact(vertices, faces, keep_v, cross if faces is None else cr)
    if faces is None:
        return v, f, cr, int((~keep_comp).sum()) + n_out, int((~keep_v).sum()) + n_out
    return v, f, cr, int((~keep_comp).sum()), int((~keep_v).sum())


def remove_outliers(points: np.ndarray, params: CleaningParams) -> np.ndarray:
    """The cloud without its isolated points (``params.outlier_spacings``).

    Args:
        points: (n, 3) float cloud.
        params: the thresholds.

    Returns:
        (k, 3) float: the points kept, in their order.
    """
    k = params.outlier_neighbours
    if params.outlier_spacings <= 0 or len(points) <= k + 1:
        return points
    from scipy.spatial import cKDTree

    d = cKDTree(points).query(points, k=k + 1)[0][:, k]
    return points[d <= params.outlier_spacings * np.median(d)]


def _voxel_in_units(points: np.ndarray, params: CleaningParams) -> float:
    """Voxel edge in the cloud's own units, guessing the units from its extent."""
    extent = float(np.ptp(points, axis=0).max())
    lo, hi = params.unit_guess_range_mm
    for scale in (1.0, 10.0, 1000.0):
        if lo <= extent * scale <= hi:
            return params.cluster_voxel_mm / scale
    return extent / params.fallback_voxels_per_extent


def remove_floor(vertices: np.ndarray, faces: np.ndarray | None, params: CleaningParams,
                 cross: np.ndarray | None = None):
    """Remove a scanner floor or platform, in a frame with +Z up and mm units.

    The platform is the largest flat horizontal region within
    ``floor_search_mm`` of the lowest point, if it is larger than
    ``floor_min_area_mm2``.

    Returns:
        (vertices, faces, n_removed, platform_height or None)
    """
    z = vertices[:, 2]
    zmin = float(z.min())
    low = z < zmin + params.floor_search_mm
    if faces is not None:
        fl = _all3(low[faces])
        ff = faces[fl]
        cr = face_cross(vertices, ff) if cross is None else cross[fl]
        nrm = np.linalg.norm(cr, axis=1)
        flat = np.abs(cr[:, 2]) > params.floor_normal_z * np.maximum(nrm, 1e-30)
        if not flat.any():
            return vertices, faces, 0, None
        zc = z[ff[flat]].mean(axis=1)
        area = 0.5 * nrm[flat]
    else:
        zc = z[low]
        # a point's share of a flat region: the cloud's mean area per point
        area = np.full(len(zc), _area_per_point(vertices))
    bins = np.arange(zmin, zmin + params.floor_search_mm + params.floor_bin_mm, params.floor_bin_mm)
    hist, edges = np.histogram(zc, bins=bins, weights=area)
    k = int(np.argmax(hist))
    if hist[k] < params.floor_min_area_mm2:
        return vertices, faces, 0, None
    sel = (zc >= edges[k]) & (zc < edges[k + 1])
    plane_z = float(np.average(zc[sel], weights=area[sel]))
    cut = plane_z + params.floor_tolerance_mm
    keep_v = z > cut
    v, f, _ = compact(vertices, faces, keep_v)
    return v, f, int((~keep_v).sum()), plane_z


def edge_defects(faces: np.ndarray) -> tuple[int, int]:
    """Open edges (on one triangle: a hole's rim) and non-manifold edges (on
    three or more) of a triangle mesh.

    Args:
        faces: (m, 3) int vertex indices.

    Returns:
        (open edges, non-manifold edges).
    """
    from .holes import edge_keys, run_lengths

    key = edge_keys(faces)
    key.sort()
    run = run_lengths(key)  # faces on each undirected edge
    return int(np.sum(run == 1)), int(np.sum(run > 2))


def point_spacing(points: np.ndarray, sample_size: int = 5000) -> float:
    """Median distance from a point to its nearest neighbour (on a sample)."""
    from scipy.spatial import cKDTree

    sample = points[:: max(1, len(points) // sample_size)]
    dist, _ = cKDTree(points).query(sample, k=2)
    return float(np.median(dist[:, 1]))


def _area_per_point(points: np.ndarray) -> float:
    """Rough surface area per point of a cloud from its nearest-neighbour spacing."""
    return point_spacing(points) ** 2
