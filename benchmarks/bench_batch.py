"""Batch throughput on this machine: 50 scans with 1 and 2 local workers (and,
with --dask, on a local Dask cluster of 2 single-thread workers).

The 50 scans are the bundled samples, each copy moved and turned by a small
random rigid motion (and some written in metres), so that every file is a new
scan for the pipeline.

    python benchmarks/bench_batch.py [--scans 50] [--dask]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

from scanblock.batch import run_batch

DATA = Path(__file__).resolve().parent.parent / "examples" / "data"


def make_scans(folder: Path, n: int, seed: int = 0) -> list[Path]:
    """n scan files made from the samples by random yaw, translation and units."""
    rng = np.random.default_rng(seed)
    samples = sorted(DATA.glob("*.ply"))
    meshes = [trimesh.load(p, process=False) for p in samples]
    out = []
    for i in range(n):
        m = meshes[i % len(meshes)].copy()
        a = np.radians(rng.uniform(-10, 10))
        rot = trimesh.transformations.rotation_matrix(a, [0, 0, 1])
        rot[:3, 3] = [rng.uniform(-300, 300), rng.uniform(-300, 300), 0.0]
        m.apply_transform(rot)
        if i % 5 == 4:
            m.apply_scale(0.001)  # metres
        f = folder / f"scan_{i:03d}.ply"
        m.export(f)
        out.append(f)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scans", type=int, default=50)
    ap.add_argument("--dask", action="store_true", help="also time a local Dask cluster (2 workers)")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="scanblock_bench_batch_"))
    try:
        make_scans(tmp / "in", args.scans) if (tmp / "in").mkdir() is None else None
        times = {}
        for w in (1, 2):
            t0 = time.perf_counter()
            s = run_batch([str(tmp / "in")], tmp / f"out{w}", workers=w, progress=False)
            times[f"{w} worker{'s' if w > 1 else ''}"] = time.perf_counter() - t0
            assert not s.failed, s.failed
        if args.dask:
            from distributed import LocalCluster

            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
                t0 = time.perf_counter()
                s = run_batch([str(tmp / "in")], tmp / "outd", scheduler=cl.scheduler_address, progress=False)
                times["dask, 2 workers"] = time.perf_counter() - t0
                assert not s.failed, s.failed
        base = times["1 worker"]
        print(f"{args.scans} scans ({len(trimesh.load(next((tmp / 'in').iterdir())).vertices)} vertices each)")
        print("| run | seconds | scans/s | speedup |\n| --- | --- | --- | --- |")
        for k, t in times.items():
            print(f"| {k} | {t:.1f} | {args.scans / t:.2f} | {base / t:.2f}x |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
