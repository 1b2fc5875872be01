"""Speed of the section stage: load + canonical frame + 2 mm horizontal sections
from crotch to head top + B-spline fits of every torso loop, on one core.

The bundled average sample is subdivided (Loop subdivision) to about 50k, 200k and
1M vertices and written as binary PLY; each size runs ``--repeat`` times and the
median is reported per stage.  Target (issue #2): under 1 s at 200k vertices.

    python benchmarks/bench_sections.py [--sizes 50k,200k,1M] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh
from threadpoolctl import threadpool_limits

from surfacing import body_sections, load_scan, prepare_scan

SAMPLE = Path(__file__).resolve().parent.parent / "examples" / "data" / "female_average.ply"


def make_mesh(target: int, folder: Path, exact: bool = False) -> Path:
    """The sample subdivided until it has at least 0.7 times ``target`` vertices;
    with ``exact``, subdivided past it and then simplified to ``target`` vertices
    (quadric decimation: needs ``pip install fast-simplification``)."""
    m = trimesh.load(SAMPLE, process=False)
    v, f = m.vertices, m.faces
    while len(v) < (1.0 if exact else 0.7) * target:
        v, f = trimesh.remesh.subdivide_loop(v, f, iterations=1)
    if exact and len(v) > 1.01 * target:
        import fast_simplification

        v, f = fast_simplification.simplify(np.asarray(v, np.float32), np.asarray(f, np.int32),
                                            target_reduction=1.0 - 2.0 * target / len(f))
        v, f = np.asarray(v, np.float64), np.asarray(f, np.int64)
    path = folder / f"body_{len(v)}.ply"
    trimesh.Trimesh(v, f, process=False).export(path)
    return path


def make_mesh_apart(target: int, folder: Path) -> Path:
    """:func:`make_mesh` with ``exact``, in a fresh process: the caller stays small
    (a forked child's ``ru_maxrss`` counts its parent's pages too)."""
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(1) as pool:
        return pool.apply(make_mesh, (target, folder, True))


def parse_sizes(text: str) -> list[int]:
    """"50k,200k,1M" -> [50000, 200000, 1000000]."""
    return [int(float(t.lower().replace("k", "e3").replace("m", "e6"))) for t in text.split(",")]


def median_runs(run, path: Path, repeat: int) -> tuple[int, dict[str, float]]:
    """Vertex count of ``path`` and the per-key median of ``repeat`` runs after a warm-up."""
    nv = len(load_scan(path).vertices)
    run(path)  # warm caches and imports
    runs = [run(path) for _ in range(repeat)]
    return nv, {k: statistics.median(r[k] for r in runs) for k in runs[0]}


def sized_runs(run, doc: str, sizes: str, repeat: int, header=None):
    """Parse ``--sizes`` and ``--repeat`` (defaults given), then yield
    ``(vertices, median stage times)`` per size, on one core, meshes in a temp dir."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default=sizes)
    ap.add_argument("--repeat", type=int, default=repeat)
    args = ap.parse_args()
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        if header is not None:
            print(header(args.repeat))
        for n in parse_sizes(args.sizes):
            yield median_runs(run, make_mesh(n, Path(tmp)), args.repeat)


def timed_scan(path: Path):
    """(canonical scan, start time, time after loading, time after the frame)."""
    t0 = time.perf_counter()
    raw = load_scan(path)
    t1 = time.perf_counter()
    scan = prepare_scan(raw)
    return scan, t0, t1, time.perf_counter()


def run_once(path: Path) -> dict[str, float]:
    scan, t0, t1, t2 = timed_scan(path)
    _, curves = body_sections(scan, fit=None)
    t3 = time.perf_counter()
    _, curves = body_sections(scan)
    t4 = time.perf_counter()
    fit_only = (t4 - t3) - (t3 - t2)
    return {"load": t1 - t0, "frame+clean": t2 - t1, "sections": t3 - t2, "fits": fit_only,
            "total": (t1 - t0) + (t2 - t1) + (t4 - t3), "n_curves": float(len(curves))}


def main() -> None:
    def header(repeat: int) -> str:
        return (f"{'vertices':>9} {'load':>7} {'frame':>7} {'sections':>9} {'fits':>7} {'total':>7}  curves  "
                f"(median s of {repeat})")

    for nv, med in sized_runs(run_once, __doc__, "50k,200k,1M", 5, header):
        print(f"{nv:>9} {med['load']:7.3f} {med['frame+clean']:7.3f} {med['sections']:9.3f} "
              f"{med['fits']:7.3f} {med['total']:7.3f}  {int(med['n_curves'])}")


if __name__ == "__main__":
    main()
