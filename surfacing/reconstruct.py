"""A triangle mesh from a point cloud: solid voxels, marching cubes, and a
projection of every vertex back onto the cloud.

A cloud carries no connectivity, so sectioning it directly has to guess which
points of a slab belong together and in which order; under the arms and at the
shoulders that guess goes wrong.  Meshing the cloud once, in the canonical
frame, lets every plane family be cut exactly as a scanner mesh is.

Steps:
1. occupancy of the points on a grid of ``voxel`` edge (about the cloud's
   point spacing), closed by ``closing_voxels`` so gaps between samples shut;
2. the interior filled, both per horizontal layer (the open ends of a body,
   the soles and scanner holes, leave no closed shell in 3D) and in 3D;
3. the iso-surface of the Gaussian-smoothed solid (scikit-image marching cubes);
4. each vertex moved onto the least-squares plane of its nearest cloud points
   (at most ``max_move_voxels`` voxels), so the mesh lies on the samples rather
   than on the voxel staircase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cleaning import point_spacing
from .params import Params, param


#: How :attr:`ReconstructParams.meshes` treats scanner meshes.
MESH_MODES = ("crossing", "never", "always")


@dataclass(frozen=True)
class ReconstructParams(Params, relations=(("min_voxel_mm", "<=", "max_voxel_mm"),)):
    """Parameters of meshing a point cloud.

    Attributes:
        enabled: mesh point clouds before sectioning (False: section the raw
            slabs of points).
        meshes: which scanner meshes are meshed again from their vertices, as
            a cloud is: "crossing" (a closed surface that crosses itself: some
            non-manifold edges, at most ``max_open_edges`` open ones), "never"
            (sectioned as they are, holes bridged per section) or "always".
        max_open_edges: a mesh with more open edges than this (holes) is
            sectioned as it is in "crossing" mode.
        voxel_spacings: grid edge as a multiple of the cloud's median point spacing...
        min_voxel_mm: ...but at least this, mm (memory and time grow as 1 / edge^3)...
        max_voxel_mm: ...and at most this, mm.
        closing_spacings: radius, in median point spacings, of the closing that
            shuts the gaps between samples to make the rough solid...
        min_closing_mm: ...and at least this, mm.
        orient_sigma_voxels: Gaussian sigma of the rough solid whose gradient
            orients the normals outward, voxels.
        neighbours: cloud points per normal estimate.
        weight_spacings: Gaussian weight radius of the implicit function, in
            median point spacings.
        field_neighbours: cloud points per implicit-function value.
        band_voxels: the implicit function is evaluated this many voxels about
            the samples; farther out the rough solid decides inside and outside.
        orient_iterations: rounds of making each normal's sign agree with its
            neighbours'.
        merge_voxels: a cloud denser than the grid is first merged to the
            centroids of cubes this many grid edges wide (0: never).
        max_uncovered_fraction: a cloud more of whose points than this lie
            over ``uncovered_voxels`` grid edges from the meshed surface is too
            sparse to mesh (a limb left out): an error, not landmarks on part
            of a body.
        uncovered_voxels: see ``max_uncovered_fraction``.
    """

    enabled: bool = param(True)
    meshes: str = param("crossing", choices=MESH_MODES)
    max_open_edges: int = param(0, ge=0, le=10**9)
    voxel_spacings: float = param(1.0, gt=0.0, le=20.0)
    min_voxel_mm: float = param(3.0, ge=0.5, le=50.0)
    max_voxel_mm: float = param(6.0, ge=0.5, le=50.0)
    closing_spacings: float = param(3.0, gt=0.0, le=50.0)
    min_closing_mm: float = param(10.0, ge=0.0, le=200.0)
    orient_sigma_voxels: float = param(3.0, gt=0.0, le=50.0)
    neighbours: int = param(10, ge=3, le=200)
    weight_spacings: float = param(2.0, gt=0.0, le=50.0)
    field_neighbours: int = param(6, ge=1, le=200)
    band_voxels: int = param(2, ge=1, le=50)
    orient_iterations: int = param(10, ge=0, le=1000)
    max_uncovered_fraction: float = param(0.01, ge=0.0, le=1.0)
    uncovered_voxels: float = param(4.0, gt=0.0, le=100.0)
    merge_voxels: float = param(1.0, ge=0.0, le=10.0)


def voxel_size(spacing_mm: float, params: ReconstructParams = ReconstructParams()) -> float:
    """Grid edge (mm) for a cloud of the given median point spacing."""
    return float(np.clip(params.voxel_spacings * spacing_mm, params.min_voxel_mm, params.max_voxel_mm))


def _merge(points: np.ndarray, edge: float) -> np.ndarray:
    """Centroids of the points in each cube of the given edge."""
    key = np.floor((points - points.min(axis=0)) / edge).astype(np.int64)
    _, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inv = inv.ravel()
    out = np.zeros((len(count), 3))
    for k in range(3):
        out[:, k] = np.bincount(inv, weights=points[:, k], minlength=len(count))
    return out / count[:, None]


def _rough_solid(points: np.ndarray, lo: np.ndarray, h: float, shape: tuple[int, int, int],
                 closing_mm: float) -> np.ndarray:
    """The body's rough solid on a grid twice as coarse as ``h`` (same origin):
    sample occupancy closed by ``closing_mm`` and filled.  It bridges gaps narrower than
    about twice the closing (armpits, between the thighs)."""
    from scipy import ndimage

    hc = 2.0 * h
    idx = np.rint((points - lo) / hc).astype(np.int64)
    coarse = tuple(int(np.ceil(s / 2.0)) + 1 for s in shape)
    occ = np.zeros(coarse, dtype=bool)
    occ[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    ball = ndimage.generate_binary_structure(3, 1)
    closing = max(1, int(np.ceil(closing_mm / hc)))
    occ = ndimage.binary_dilation(occ, ball, iterations=closing)
    layers = np.zeros_like(occ)
    for k in range(occ.shape[2]):   # open ends (soles, holes at the head top) still close per layer
        layers[:, :, k] = ndimage.binary_fill_holes(occ[:, :, k])
    solid = ndimage.binary_fill_holes(occ | layers)
    return ndimage.binary_erosion(solid, ball, iterations=closing, border_value=0)


def _fine(coarse: np.ndarray, shape: tuple[int, int, int]) -> np.ndarray:
    """A grid twice as coarse (same origin) sampled on the fine grid."""
    out = coarse.repeat(2, axis=0)[1:shape[0] + 1].repeat(2, axis=1)[:, 1:shape[1] + 1]
    return out.repeat(2, axis=2)[:, :, 1:shape[2] + 1]


def _oriented_normals(points: np.ndarray, nb: np.ndarray, rough: np.ndarray, lo: np.ndarray,
                      h: float, params: "ReconstructParams") -> np.ndarray:
    """Least-spread direction of each point's neighbours, pointing down the
    smoothed rough solid (on its coarse grid) (outward; across a bridged gap, into the gap), then
    made consistent with the neighbours where that test is weak."""
    from scipy import ndimage

    q = points[nb]
    d = q - q.mean(axis=1)[:, None, :]
    normal = np.linalg.eigh(np.einsum("vki,vkj->vij", d, d))[1][:, :, 0]
    smooth = ndimage.gaussian_filter(rough.astype(np.float32), params.orient_sigma_voxels / 2.0)
    step = h * normal

    def at(p: np.ndarray) -> np.ndarray:
        return ndimage.map_coordinates(smooth, ((p - lo) / (2.0 * h)).T, order=1, mode="nearest")

    vote = at(points - step) - at(points + step)     # > 0: the normal points outward
    for _ in range(params.orient_iterations):
        agree = np.einsum("vi,vki->vk", normal, normal[nb])
        vote = vote + (agree * vote[nb]).sum(axis=1) / nb.shape[1]
        vote /= max(float(np.abs(vote).max()), 1e-12)
    normal[vote < 0] *= -1.0
    return normal


def _one_solid(field: np.ndarray, eps: float) -> None:
    """Make ``field < 0`` one solid without cavities, in place: inside blobs apart
    from the largest become outside, and cavities (outside pockets not reaching
    the grid border, left by a normal turned the wrong way) become inside."""
    from scipy import ndimage

    inside = field < 0
    lab, n = ndimage.label(inside)
    if n > 1:
        big = 1 + int(np.argmax(ndimage.sum_labels(inside, lab, index=np.arange(1, n + 1))))
        field[inside & (lab != big)] = eps
        inside = lab == big
    field[ndimage.binary_fill_holes(inside) & ~inside] = -eps


def _largest_outward(verts: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The largest connected shell, wound outward (the others are blobs left
    inside bridged gaps or the limbs)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(verts)
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]]])
    _, lab = connected_components(coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)),
                                  directed=False)
    big = np.argmax(np.bincount(lab[faces[:, 0]]))
    f = faces[lab[faces[:, 0]] == big]
    used = np.unique(f)
    remap = np.zeros(n, dtype=np.int64)
    remap[used] = np.arange(len(used))
    v, f = verts[used], remap[f]
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    if np.einsum("ij,ij->i", a, np.cross(b, c)).sum() < 0:    # six times the signed volume
        f = f[:, ::-1]
    return v, np.ascontiguousarray(f, dtype=np.int64)


def mesh_from_cloud(points: np.ndarray, spacing_mm: float,
                    params: ReconstructParams = ReconstructParams()) -> tuple[np.ndarray, np.ndarray, float]:
    """Mesh a point cloud given in millimetres.

    Args:
        points: (N, 3) cloud, mm.
        spacing_mm: its median nearest-neighbour spacing.
        params: grid size, closing, orientation and weights.

    Returns:
        (vertices, faces, grid edge in mm); one shell, wound outward.
    """
    from scipy import ndimage
    from scipy.spatial import cKDTree
    from skimage.measure import marching_cubes

    points = np.asarray(points, dtype=float)
    h = voxel_size(spacing_mm, params)
    if params.merge_voxels > 0 and spacing_mm < 0.5 * params.merge_voxels * h:
        points = _merge(points, params.merge_voxels * h)
        spacing_mm = point_spacing(points)
    closing_mm = max(params.closing_spacings * spacing_mm, params.min_closing_mm)
    margin = int(np.ceil(closing_mm / h)) + params.band_voxels + 4
    lo = points.min(axis=0) - margin * h              # centre of voxel (0, 0, 0)
    idx = np.rint((points - lo) / h).astype(np.int64)
    shape = tuple(int(s) for s in idx.max(axis=0) + margin)
    rough = _rough_solid(points, lo, h, shape, closing_mm)
    tree = cKDTree(points)
    k = min(params.neighbours, len(points))
    nb = tree.query(points, k=k)[1]
    normal = _oriented_normals(points, nb, rough, lo, h, params)

    # signed distance, negative inside: the weighted distance to the samples'
    # tangent planes near them, the rough solid's side elsewhere
    limit = (params.band_voxels + 1) * h
    field = np.where(_fine(rough, shape), -limit, limit).astype(np.float32)
    near = np.zeros(shape, dtype=bool)
    near[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    near = ndimage.binary_dilation(near, ndimage.generate_binary_structure(3, 3),
                                   iterations=params.band_voxels)
    g = np.argwhere(near)
    x = lo + g * h
    dist, j = tree.query(x, k=params.field_neighbours)
    w = np.exp(-((dist / (params.weight_spacings * spacing_mm)) ** 2)) + 1e-12
    pn = np.einsum("pi,pi->p", points, normal)
    nj = normal[j]
    sd = np.einsum("gi,gki->gk", x, nj) - pn[j]
    field[g[:, 0], g[:, 1], g[:, 2]] = np.clip((w * sd).sum(axis=1) / w.sum(axis=1), -limit, limit)
    _one_solid(field, 0.1 * h)
    verts, faces, _, _ = marching_cubes(field, level=0.0, spacing=(h, h, h), allow_degenerate=False)
    verts, faces = _largest_outward(verts + lo, faces)
    return verts, faces, h
