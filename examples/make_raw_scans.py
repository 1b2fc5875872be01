#!/usr/bin/env python3
"""Raw-scanner-like copies of the generated test bodies, with their truth.

A booth scanner's own mesh is not the clean closed surface of a body model:
it has holes where no camera sees (under the arms, under the chin, at the
crotch, on the head top), it is re-meshed by the scanner's software, which
leaves non-manifold edges, and its vertices are noisy.  This script takes the
clean bodies that ``examples/make_test_bodies.py`` wrote (and their
``truth.json``) and writes, for each, a copy made like that:

* occlusion holes: faces within ``armpit_mm`` of each axilla and in the gap
  below it, under the chin, at the crotch and between the thighs, on the head
  top and the soles (together 11-16 % of the faces);
* re-meshed by vertex clustering on a ``cluster_mm`` grid (vertices merged to
  their cell's centroid, faces that collapse dropped), which leaves
  non-manifold edges and vertices as scanner software does;
* a few stray triangles inside the body (a scanner's inner surface);
* Gaussian vertex noise of 0.5, 1.0 or 1.5 mm (in turn).

The files keep the clean bodies' canonical frame (mm, Z up); the truth is the
clean bodies' landmarks (``landmarks_canonical_mm``), so
``benchmarks/accuracy.py --bodies OUT`` reads the output as it reads the
clean set.  Test data only, written outside the repository.

    python examples/make_test_bodies.py --out /tmp/scanblock_bodies
    python examples/make_raw_scans.py --bodies /tmp/scanblock_bodies --out /tmp/scanblock_raw
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

NOISE_MM = (0.5, 1.0, 1.5)


def occlusion_mask(v: np.ndarray, f: np.ndarray, ref: dict, armpit_mm: float = 60.0) -> np.ndarray:
    """Faces no booth camera sees (True = delete).

    Args:
        v: (n, 3) float canonical vertices, mm.
        f: (m, 3) int faces.
        ref: landmark name -> canonical position (the truth's).
        armpit_mm: radius of the hole about each axilla, mm.

    Returns:
        (m,) bool.
    """
    c = v[f].mean(axis=1)
    nrm = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True) + 1e-12
    top = v[:, 2].max()
    hole = c[:, 2] > top - 25.0  # head top
    for side in ("left", "right"):
        ax = np.asarray(ref[f"axilla_{side}"])
        hole |= np.linalg.norm(c - ax, axis=1) < armpit_mm
        # the inner arm and the torso's side facing it, down to the elbow
        below = (c[:, 2] < ax[2]) & (c[:, 2] > ax[2] - 200.0)
        hole |= below & (np.abs(c[:, 0] - ax[0]) < 40.0) & (np.abs(c[:, 1] - ax[1]) < 40.0)
    fn = np.asarray(ref["front_neck"])
    # under the chin: downward-facing skin above the front neck point
    hole |= (nrm[:, 2] < -0.3) & (c[:, 2] > fn[2]) & (c[:, 2] < fn[2] + 90.0) & (np.abs(c[:, 0]) < 70.0) \
        & (c[:, 1] < fn[1] + 40.0)
    hole |= (c[:, 2] < 40.0) & (nrm[:, 2] < -0.5)  # soles on the platform
    # crotch and inner thighs
    hole |= (np.abs(c[:, 0]) < 70.0) & (c[:, 2] < 0.50 * top) & (c[:, 2] > 0.25 * top) & (np.abs(nrm[:, 0]) > 0.3)
    hole |= (np.abs(c[:, 0]) < 50.0) & (c[:, 2] < 0.50 * top) & (c[:, 2] > 0.40 * top) & (nrm[:, 2] < -0.3)
    return hole


def cluster(v: np.ndarray, f: np.ndarray, cell_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertex clustering: each vertex to its grid cell's centroid; faces whose
    corners merge are dropped, duplicates kept once."""
    key = np.floor(v / cell_mm).astype(np.int64)
    _, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.ravel()
    n = inv.max() + 1
    out = np.zeros((n, 3))
    for k in range(3):
        out[:, k] = np.bincount(inv, weights=v[:, k], minlength=n)
    out /= np.bincount(inv, minlength=n)[:, None]
    g = inv[f]
    ok = (g[:, 0] != g[:, 1]) & (g[:, 1] != g[:, 2]) & (g[:, 0] != g[:, 2])
    g = g[ok]
    _, first = np.unique(np.sort(g, axis=1), axis=0, return_index=True)
    return out, g[np.sort(first)]


def inner_sheet(v: np.ndarray, ref: dict, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A small stray sheet of triangles inside the chest (a scanner's inner surface)."""
    c = 0.5 * (np.asarray(ref["bust_left"]) + np.asarray(ref["bust_right"]))
    c = c + np.array([0.0, 60.0, 0.0])
    pts = c + rng.uniform(-25.0, 25.0, size=(12, 3)) * np.array([1.0, 0.2, 1.0])
    tri = np.array([[0, 1, 2], [2, 3, 0], [4, 5, 6], [6, 7, 4], [8, 9, 10], [10, 11, 8]])
    return pts, tri


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bodies", type=Path, required=True, help="output folder of make_test_bodies.py")
    ap.add_argument("--out", type=Path, default=Path("/tmp/scanblock_raw"))
    ap.add_argument("--cluster-mm", type=float, default=4.0, help="re-meshing grid (default %(default)s mm)")
    args = ap.parse_args(argv)
    out_dir = args.out.resolve()
    if HERE.parent == out_dir or HERE.parent in out_dir.parents:
        ap.error(f"--out {out_dir} is inside the repository; write the scans elsewhere")
    import trimesh

    truth = json.loads((args.bodies / "truth.json").read_text())
    clean = [b for b in truth["bodies"] if b["corruption"] is None]
    out_dir.mkdir(parents=True, exist_ok=True)
    records = []
    for k, b in enumerate(clean):
        rng = np.random.default_rng(2000 + k)
        m = trimesh.load(args.bodies / b["file"], process=False)
        v, f = np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces)
        ref = b["landmarks_canonical_mm"]
        drop = occlusion_mask(v, f, ref)
        v, f = cluster(v, f[~drop], args.cluster_mm)
        used = np.unique(f)
        remap = np.full(len(v), -1)
        remap[used] = np.arange(len(used))
        v, f = v[used], remap[f]
        sv, sf = inner_sheet(v, ref, rng)
        f = np.vstack([f, sf + len(v)])
        v = np.vstack([v, sv])
        noise = NOISE_MM[k % len(NOISE_MM)]
        v = v + rng.normal(0.0, noise, v.shape)
        e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        _, cnt = np.unique(e, axis=0, return_counts=True)
        name = f"{b['name']}__raw"
        trimesh.Trimesh(v.astype(np.float32), f, process=False).export(out_dir / f"{name}.ply", file_type="ply",
                                                                       encoding="binary")
        rec = {**b, "name": name, "file": f"{name}.ply", "vertices": int(len(v)), "landmark_vertices": None,
               "landmarks_file": b["landmarks_canonical_mm"],
               "corruption": {"points": 0, "noise_sigma_mm": noise, "holes": True, "seed": 2000 + k,
                              "raw": {"faces_occluded": float(drop.mean()), "cluster_mm": args.cluster_mm,
                                      "open_edges": int(np.sum(cnt == 1)),
                                      "non_manifold_edges": int(np.sum(cnt > 2)), "inner_triangles": len(sf)},
                              "landmarks_in_holes": []}}
        records.append(rec)
        print(f"{name:40s} {len(v):6d} vertices, {100 * drop.mean():4.1f} % of faces occluded, "
              f"{rec['corruption']['raw']['open_edges']} open / {rec['corruption']['raw']['non_manifold_edges']} "
              f"non-manifold edges, noise {noise} mm")
    (out_dir / "truth.json").write_text(json.dumps({**truth, "generator": "examples/make_raw_scans.py",
                                                    "bodies": records}, indent=1) + "\n")
    print(f"wrote {len(records)} raw-like scans and truth.json to {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
