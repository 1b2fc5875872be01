"""Small holes of a scanner mesh closed, so that its sections stay closed loops.

Scattered small holes (dropped triangles, a scanner's missing patches a few
millimetres across) break every section that crosses them into open pieces.
Each small hole is closed by a fan of triangles from one new vertex at the
mean of its rim.  Large holes (the occlusion holes under the arms, at the
crotch and on the head top) are left as they are: the section code bridges
them per section.
"""

from __future__ import annotations

import numpy as np


def edge_keys(faces: np.ndarray) -> np.ndarray:
    """(3m,) int64: one key per directed edge of ``faces`` (face order: edges 0-1,
    1-2, 2-0 of each face), the same for both directions of an undirected edge.
    Built a column at a time, so the work arrays stay a third of the result."""
    n = np.int64(max(int(faces.max()) + 1, 1)) if len(faces) else np.int64(1)
    key = np.empty((len(faces), 3), dtype=np.int64)
    for c in range(3):
        a, b = faces[:, c], faces[:, (c + 1) % 3]
        key[:, c] = np.minimum(a, b).astype(np.int64) * n + np.maximum(a, b)
    return key.ravel()


def run_lengths(sorted_keys: np.ndarray) -> np.ndarray:
    """(u,) int: the length of each run of equal values in a sorted array."""
    start = np.flatnonzero(np.concatenate(([True], sorted_keys[1:] != sorted_keys[:-1])))
    return np.diff(np.append(start, len(sorted_keys)))


def edge_runs(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every directed edge of ``faces`` with how many faces share its undirected edge.

    Memory stays near four integers per edge (an undirected edge is one int64
    key; no (k, 2) unique), which matters at millions of faces.

    Args:
        faces: (m, 3) int vertex indices.

    Returns:
        (a, b, count): (3m,) each: the edges a -> b in face order, and the
        number of edges (of any direction) on the same two vertices.
    """
    a = faces.ravel()
    b = faces[:, [1, 2, 0]].ravel()
    key = edge_keys(faces)
    order = np.argsort(key, kind="stable")
    run = run_lengths(key[order])
    del key
    count = np.empty(len(order), dtype=np.int64)
    count[order] = np.repeat(run, run)
    return a, b, count


def boundary_edges(faces: np.ndarray) -> np.ndarray:
    """The edges on one triangle only, directed as in that triangle.

    Args:
        faces: (m, 3) int vertex indices.

    Returns:
        (k, 2) int: each open edge (a, b) in the order its one face runs.
    """
    a, b, count = edge_runs(faces)
    one = count == 1
    return np.column_stack([a[one], b[one]])


def fill_small_holes(vertices: np.ndarray, faces: np.ndarray, max_perimeter: float,
                     rounds: int = 3) -> tuple[np.ndarray, np.ndarray, int]:
    """Close every hole whose rim is at most ``max_perimeter`` long.

    A hole is a connected set of open edges.  Where holes touch at a vertex
    (it lies on more than two open edges) the faces around that vertex are
    taken out, merging them into one hole with a simple rim, and the search
    is repeated, at most ``rounds`` times.  Each fan keeps the orientation of
    the faces along its rim.

    Args:
        vertices: (n, 3) float coordinates.
        faces: (m, 3) int triangles.
        max_perimeter: longest rim closed, in the vertices' units (0: none).
        rounds: how often touching holes are merged and the search repeated.

    Returns:
        (vertices, faces, number of holes closed); the input arrays
        unchanged when none is closed.  Vertices whose faces were taken out
        stay, unreferenced.
    """
    if max_perimeter <= 0 or len(faces) == 0:
        return vertices, faces, 0
    closed, before = 0, None
    for i in range(rounds + 1):
        vertices, faces, n, pinches = _fill_round(vertices, faces, max_perimeter)
        if before is not None and n == 0:  # taking the pinches out closed nothing: put them back
            return vertices, before, closed
        closed += n
        if not len(pinches) or i == rounds:
            break
        before, faces = faces, faces[~np.isin(faces, pinches).any(axis=1)]
    return vertices, faces, closed


def _holes(faces: np.ndarray):
    """The open edges and the hole each lies on: (edges (k, 2), rim vertex ids
    (r,), each edge's two rim indices (k, 2), number of holes, each rim
    vertex's hole (r,)); None when the mesh is closed."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    edges = boundary_edges(faces)
    if not len(edges):
        return None
    used, local = np.unique(edges, return_inverse=True)
    local = local.reshape(-1, 2)
    g = coo_matrix((np.ones(len(local)), (local[:, 0], local[:, 1])), shape=(len(used), len(used)))
    n_holes, label = connected_components(g, directed=False)
    return edges, used, local, n_holes, label


def _fill_round(vertices: np.ndarray, faces: np.ndarray, max_perimeter: float):
    """One pass of :func:`fill_small_holes`: (vertices, faces, holes closed,
    the rim vertices where small holes touch)."""
    found = _holes(faces)
    if found is None:
        return vertices, faces, 0, np.zeros(0, dtype=np.int64)
    edges, used, local, n_holes, label = found
    edge_hole = label[local[:, 0]]
    length = np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1)
    perimeter = np.bincount(edge_hole, weights=length, minlength=n_holes)
    degree = np.bincount(local.ravel(), minlength=len(used))
    pinched = np.bincount(label, weights=degree > 2, minlength=n_holes) > 0
    small = perimeter <= max_perimeter
    pinches = used[(degree > 2) & small[label]]
    small &= ~pinched
    if not small.any():
        return vertices, faces, 0, pinches
    keep_rim = small[label]
    sums = np.zeros((n_holes, 3))
    np.add.at(sums, label[keep_rim], vertices[used[keep_rim]])
    counts = np.bincount(label[keep_rim], minlength=n_holes)
    holes = np.flatnonzero(small)
    centre_index = np.full(n_holes, -1, dtype=np.int64)
    centre_index[holes] = len(vertices) + np.arange(len(holes))
    centres = sums[holes] / counts[holes, None]
    sel = small[edge_hole]
    fan = np.column_stack([edges[sel, 1], edges[sel, 0], centre_index[edge_hole[sel]]])
    return np.vstack([vertices, centres]), np.vstack([faces, fan.astype(faces.dtype)]), int(len(holes)), pinches


def count_holes(faces: np.ndarray) -> tuple[int, int]:
    """(holes, open edges) of a triangle mesh: connected sets of open edges."""
    found = _holes(faces)
    return (0, 0) if found is None else (int(found[3]), int(len(found[0])))
