"""Vectorised planar slicing of triangle meshes and point clouds.

A whole family of parallel planes is cut in one pass: every (face, plane)
crossing is found with numpy, each crossing yields one directed segment between
two mesh-edge points, and the segments are chained into polylines by pointer
jumping (list ranking) instead of a Python loop per plane.  Open chains
(sections through a hole in the scan) are returned open; :mod:`surfacing.sections`
bridges them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Chains:
    """Polylines of a family of parallel planes, stored flat.

    Attributes:
        points: (P, 3) points of every chain, chain after chain, in order.
        starts: (C + 1,) offsets into ``points``; chain i is
            ``points[starts[i]:starts[i + 1]]``.
        plane: (C,) index of the plane (into the offsets given) of each chain.
        closed: (C,) True where the chain is a closed loop.
    """

    points: np.ndarray
    starts: np.ndarray
    plane: np.ndarray
    closed: np.ndarray

    def chains_of(self, k: int) -> list[tuple[np.ndarray, bool]]:
        """The (points, closed) chains cut by plane ``k``."""
        idx = np.flatnonzero(self.plane == k)
        return [(self.points[self.starts[i]:self.starts[i + 1]], bool(self.closed[i])) for i in idx]

    def by_plane(self, n_planes: int) -> list[list[tuple[np.ndarray, bool]]]:
        """All chains grouped per plane, for planes 0..n_planes-1."""
        out: list[list[tuple[np.ndarray, bool]]] = [[] for _ in range(n_planes)]
        pts, st, cl = self.points, self.starts, self.closed
        for i, k in enumerate(self.plane.tolist()):
            out[k].append((pts[st[i]:st[i + 1]], bool(cl[i])))
        return out


#: Grid cell of :class:`FaceCells` (mesh units, mm on a canonical scan): a plane
#: through a region passes through a band of cells about this thick either side.
FACE_CELL_MM = 40.0


@dataclass(frozen=True, eq=False)
class FaceCells:
    """The faces of a mesh grouped by the grid cell of their first corner, each
    cell with a sphere holding all its faces: a plane that misses a cell's sphere
    crosses none of its faces, so one plane's section need look at the faces of
    the few cells it passes through only.

    Attributes:
        order: (F,) face indices, cell after cell.
        starts: (C + 1,) offsets into ``order``; cell i is ``order[starts[i]:starts[i + 1]]``.
        centres: (C, 3) the cells' centres.
        radii: (C,) the spheres' radii.
    """

    order: np.ndarray
    starts: np.ndarray
    centres: np.ndarray
    radii: np.ndarray

    @classmethod
    def build(cls, vertices: np.ndarray, faces: np.ndarray, cell: float = FACE_CELL_MM) -> "FaceCells":
        """Group ``faces`` (F, 3) of ``vertices`` (V, 3) by a grid of ``cell``."""
        first = vertices[faces[:, 0]]
        g = np.floor((first - first.min(axis=0)) / cell).astype(np.int64)
        size = g.max(axis=0) + 1
        _, label = np.unique((g[:, 0] * size[1] + g[:, 1]) * size[2] + g[:, 2], return_inverse=True)
        label = label.ravel()
        order = np.argsort(label, kind="stable")
        counts = np.bincount(label)
        starts = np.concatenate([[0], np.cumsum(counts)])
        centres = np.column_stack([np.bincount(label, first[:, a]) for a in range(3)]) / counts[:, None]
        far = np.zeros(len(faces))
        for k in range(3):
            far = np.maximum(far, np.linalg.norm(vertices[faces[:, k]] - centres[label], axis=1))
        radii = np.zeros(len(counts))
        np.maximum.at(radii, label, far)
        return cls(order, starts, centres, radii * (1.0 + 1e-9) + 1e-9)  # a hair over: rounding

    def near(self, normal: np.ndarray, lo: float, hi: float) -> np.ndarray | None:
        """Indices, ascending, of the faces that may cross a plane ``x . normal = t``
        for some t in [lo, hi]; None when that is more than half of them (all are
        looked at then: picking them would cost more than it saves)."""
        d = self.centres @ normal
        hit = np.flatnonzero((d + self.radii >= lo) & (d - self.radii <= hi))
        sizes = self.starts[hit + 1] - self.starts[hit]
        if 2 * int(sizes.sum()) > len(self.order):
            return None
        parts = [self.order[self.starts[i]:self.starts[i + 1]] for i in hit]
        return np.sort(np.concatenate(parts)) if parts else np.zeros(0, np.int64)


# Lookup tables indexed by the 3-bit "corner is above" code of a crossing face.
_LONE = np.array([0, 0, 1, 2, 2, 1, 0, 0], dtype=np.int64)
_LONE_ABOVE = np.array([False, True, True, False, True, False, False, False])


def _pointer_rank(nxt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """List ranking on a forest of chains given by successor pointers.

    Args:
        nxt: successor of each node, -1 at chain ends (no cycles).

    Returns:
        (rank, tail): distance of each node to the end of its chain, and the
        index of that end node.
    """
    n = len(nxt)
    has = nxt >= 0
    rank = has.astype(np.int64)
    ptr = np.where(has, nxt, np.arange(n))
    while True:
        active = rank[ptr] > 0
        if not active.any():
            break
        rank = rank + np.where(active, rank[ptr], 0)
        ptr = ptr[ptr]
    return rank, ptr


def _break_cycles(nxt: np.ndarray, max_len: int) -> np.ndarray:
    """Turn every cycle of successor pointers into a chain.

    Args:
        nxt: successor of each node, -1 at chain ends; modified in place: each
            cycle is cut before its smallest node id.
        max_len: an upper bound on the length of any chain or cycle.

    Returns:
        Boolean mask of the nodes that were on a cycle.
    """
    n = len(nxt)
    steps = max(1, int(np.ceil(np.log2(max(max_len, 2)))) + 1)
    terminal = nxt < 0
    ptr = np.where(terminal, np.arange(n), nxt)
    for _ in range(steps):
        ptr = ptr[ptr]
    cyc = ~terminal[ptr]  # never reaches a chain end
    if cyc.any():
        m = np.arange(n)
        ptr = np.where(cyc, nxt, np.arange(n))
        for _ in range(steps):
            m = np.minimum(m, m[ptr])
            ptr = ptr[ptr]
        cut = cyc & (nxt == m)
        nxt[cut] = -1
    return cyc


#: Most (face, plane) crossings :func:`slice_mesh` handles in one pass; a family
#: with more is cut in groups of consecutive planes (same result, bounded memory:
#: each crossing costs ~200 bytes of work arrays).
MAX_CROSSINGS = 400_000

_EMPTY = Chains(np.zeros((0, 3)), np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0, bool))


def slice_mesh(
    vertices: np.ndarray,
    faces: np.ndarray,
    normal: np.ndarray,
    offsets: np.ndarray,
    cells: FaceCells | None = None,
) -> Chains:
    """Cut a triangle mesh with the planes ``x . normal = offset``.

    Args:
        vertices: (V, 3) float coordinates.
        faces: (F, 3) consistently wound triangles.
        normal: unit plane normal shared by all planes.
        offsets: (K,) plane offsets along ``normal``, ascending.
        cells: :class:`FaceCells` of the same faces: only the faces of the cells
            the planes pass through are looked at (the same result, faster for a
            few planes through a large mesh).

    Returns:
        The polylines of every plane; loops of a consistently wound mesh share
        one orientation.
    """
    normal = np.asarray(normal, dtype=np.float64)
    offsets = np.asarray(offsets, dtype=np.float64)
    if len(faces) == 0 or len(offsets) == 0:
        return _EMPTY
    near = None if cells is None else cells.near(normal, float(offsets[0]), float(offsets[-1]))
    if near is not None:
        faces = faces[near]
        if len(faces) == 0:
            return _EMPTY
    d = vertices @ normal
    fd = d[faces]
    # elementwise over the three columns: numpy's axis-1 reduce of length 3 is ~10x slower
    f0, f1, f2 = fd[:, 0], fd[:, 1], fd[:, 2]
    lo = np.minimum(np.minimum(f0, f1), f2)
    hi = np.maximum(np.maximum(f0, f1), f2)
    # plane k crosses face f iff lo < off_k <= hi ("above" means d >= off)
    k0 = np.searchsorted(offsets, lo, side="right")
    k1 = np.searchsorted(offsets, hi, side="right")
    cnt = np.maximum(k1 - k0, 0)
    total = int(cnt.sum())
    if total == 0:
        return _EMPTY
    if total <= MAX_CROSSINGS:
        return _slice(vertices, faces, offsets, d, fd, k0, cnt, total)
    # per plane: its crossings (a face crossing planes k0..k1-1 adds one to each)
    per_plane = np.cumsum(np.bincount(k0, minlength=len(offsets) + 1)
                          - np.bincount(k1, minlength=len(offsets) + 1))[:len(offsets)]
    parts, g0, acc = [], 0, 0
    for k, c in enumerate(per_plane.tolist() + [None]):
        if c is None or (acc + c > MAX_CROSSINGS and k > g0):
            sel = np.flatnonzero((k0 < k) & (k1 > g0))
            kk = np.clip(k0[sel], g0, k) - g0
            ck = np.minimum(k1[sel], k) - g0 - kk
            part = _slice(vertices, faces[sel], offsets[g0:k], d, fd[sel], kk, ck, int(ck.sum()))
            parts.append(Chains(part.points, part.starts, part.plane + g0, part.closed))
            g0, acc = k, 0
        if c is not None:
            acc += c
    shift = np.cumsum([0] + [len(p.points) for p in parts])
    return Chains(np.vstack([p.points for p in parts]),
                  np.concatenate([[0]] + [p.starts[1:] + s for p, s in zip(parts, shift)]).astype(np.int64),
                  np.concatenate([p.plane for p in parts]), np.concatenate([p.closed for p in parts]))


def _slice(vertices: np.ndarray, faces: np.ndarray, offsets: np.ndarray, d: np.ndarray, fd: np.ndarray,
           k0: np.ndarray, cnt: np.ndarray, total: int) -> Chains:
    """The chains of the planes ``offsets``: faces (F, 3) with their corner offsets
    ``fd`` (F, 3), first plane crossed ``k0`` and number of planes crossed ``cnt``."""
    if total == 0:
        return _EMPTY
    fidx = np.repeat(np.arange(len(faces)), cnt)
    first = np.repeat(np.cumsum(cnt) - cnt, cnt)
    kidx = np.repeat(k0, cnt) + (np.arange(total) - first)

    # Corner classification; "above" means d >= offset.  Exactly one corner
    # (the lone one) lies on the other side from the other two.
    off = offsets[kidx]
    above = fd[fidx] >= off[:, None]
    code = above[:, 0] + 2 * above[:, 1] + 4 * above[:, 2]
    lone = _LONE[code]
    lone_above = _LONE_ABOVE[code]
    base = 3 * fidx
    flat = faces.ravel()
    v_l = flat[base + lone]
    v_p = flat[base + (lone + 1) % 3]
    v_m = flat[base + (lone + 2) % 3]
    # With faces wound counter-clockwise seen from outside, the edge leaving
    # the lone corner forward is the "down" edge when the lone corner is above.
    dn_other = np.where(lone_above, v_p, v_m)
    up_other = np.where(lone_above, v_m, v_p)
    nv = np.int64(len(vertices))
    kk = kidx.astype(np.int64) * nv

    def edge(other: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        a = np.minimum(v_l, other)
        b = np.maximum(v_l, other)
        return (kk + a) * nv + b, a, b

    def point(a: np.ndarray, b: np.ndarray, o: np.ndarray) -> np.ndarray:
        da = d[a] - o
        t = da / (da - (d[b] - o))
        va = vertices[a]
        return va + t[:, None] * (vertices[b] - va)

    key_dn, a_dn, b_dn = edge(dn_other)
    key_up, a_up, b_up = edge(up_other)
    # Segment i runs from its "down" point to its "up" point; its successor is
    # the segment whose down point is its up point (the neighbouring face).
    sort_dn = np.argsort(key_dn, kind="stable")
    sorted_dn = key_dn[sort_dn]
    pos = np.searchsorted(sorted_dn, key_up)
    pos_c = np.minimum(pos, total - 1)
    found = sorted_dn[pos_c] == key_up
    nxt = np.where(found, sort_dn[pos_c], -1).astype(np.int64)
    pts = point(a_dn, b_dn, off)
    node_plane = kidx.astype(np.int64)
    ends = np.flatnonzero(~found)
    if ends.size:  # open chains: add their last point as an extra node
        extra = total + np.arange(ends.size)
        pts = np.vstack([pts, point(a_up[ends], b_up[ends], off[ends])])
        nxt[ends] = extra
        nxt = np.concatenate([nxt, np.full(ends.size, -1, np.int64)])
        node_plane = np.concatenate([node_plane, node_plane[ends]])
    n = len(nxt)

    cyc = _break_cycles(nxt, int(np.bincount(kidx).max()) + 2)
    rank, tail = _pointer_rank(nxt)
    order = np.lexsort((-rank, tail, node_plane[tail]))
    tails = tail[order]
    brk = np.flatnonzero(np.diff(tails) != 0) + 1
    starts = np.concatenate([[0], brk, [n]]).astype(np.int64)
    chain_tail = tails[starts[:-1]]
    closed = cyc[chain_tail]
    return Chains(pts[order], starts, node_plane[chain_tail], closed)


def slab_points(
    points: np.ndarray, normal: np.ndarray, offsets: np.ndarray, thickness: float
) -> list[np.ndarray]:
    """Points of a cloud within ``thickness / 2`` of each plane.

    Args:
        points: (N, 3) cloud.
        normal: unit plane normal.
        offsets: (K,) plane offsets along ``normal``.
        thickness: slab thickness (same units as the points).

    Returns:
        One (n_k, 3) array per plane, projected onto the plane.
    """
    normal = np.asarray(normal, dtype=np.float64)
    d = points @ normal
    order = np.argsort(d)
    ds = d[order]
    half = 0.5 * thickness
    lo = np.searchsorted(ds, np.asarray(offsets) - half, side="left")
    hi = np.searchsorted(ds, np.asarray(offsets) + half, side="right")
    out = []
    for off, a, b in zip(np.asarray(offsets, dtype=float), lo, hi):
        sel = order[a:b]
        p = points[sel]
        out.append(p - np.outer(d[sel] - off, normal))
    return out
