"""Point clouds: meshing time and landmark stage on one core, for clouds of
several sizes sampled (with 0.5 mm noise) from the bundled average sample.

    python benchmarks/bench_clouds.py [--sizes 60k,200k,1M] [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh
from threadpoolctl import threadpool_limits

from bench_sections import parse_sizes
from landmarks import find_landmarks
from surfacing import ScanParams, load_scan, mesh_from_cloud, prepare_scan
from surfacing.cleaning import point_spacing
from surfacing.reconstruct import ReconstructParams

SAMPLE = Path(__file__).resolve().parent.parent / "examples" / "data" / "female_average.ply"


def run_once(path: Path) -> dict[str, float]:
    t0 = time.perf_counter()
    raw = load_scan(path)
    t1 = time.perf_counter()
    cloud = prepare_scan(raw, params=ScanParams(reconstruct=ReconstructParams(enabled=False)))
    t2 = time.perf_counter()
    v, f, h = mesh_from_cloud(cloud.vertices, point_spacing(cloud.vertices))
    t3 = time.perf_counter()
    scan = prepare_scan(raw)          # the real path: frame and meshing together
    t4 = time.perf_counter()
    res = find_landmarks(scan)
    t5 = time.perf_counter()
    return {"load": t1 - t0, "frame": t2 - t1, "mesh": t3 - t2, "prepare": t4 - t3, "landmarks": t5 - t4,
            "total": (t1 - t0) + (t4 - t3) + (t5 - t4), "grid_mm": h, "vertices": float(len(v)),
            "found": float(sum(l.found for l in res.landmarks.values()))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="60k,200k,1M")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    m = trimesh.load(SAMPLE, process=False)
    rng = np.random.default_rng(0)
    print(f"{'points':>8} {'load':>6} {'frame':>6} {'mesh':>6} {'landmarks':>9} {'total':>6}  grid  mesh vertices  found"
          f"  (median s of {args.repeat}, one core)")
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        for n in parse_sizes(args.sizes):
            pts, _ = trimesh.sample.sample_surface(m, n, seed=1)
            path = Path(tmp) / f"cloud_{n}.ply"
            trimesh.PointCloud(pts + rng.normal(0, 0.5, pts.shape)).export(path)
            runs = [run_once(path) for _ in range(args.repeat)]
            med = {k: float(np.median([r[k] for r in runs])) for k in runs[0]}
            print(f"{n:>8} {med['load']:6.2f} {med['frame']:6.2f} {med['mesh']:6.2f} {med['landmarks']:9.2f} "
                  f"{med['total']:6.2f}  {med['grid_mm']:.1f}  {int(med['vertices']):>13}  {int(med['found'])}/26")


if __name__ == "__main__":
    main()
