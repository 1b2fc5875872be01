"""Speed of the landmark stage on one core: all 26 landmark points of a scan,
loading and sections included, per stage (median of ``--repeat`` runs).

Target (issue #3): under 2 s at 200k vertices.

    python benchmarks/bench_landmarks.py [--sizes 12k,200k] [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from threadpoolctl import threadpool_limits

from bench_sections import make_mesh, median_runs, parse_sizes
from landmarks import find_landmarks
from surfacing import load_scan, prepare_scan


def run_once(path: Path) -> dict[str, float]:
    t0 = time.perf_counter()
    raw = load_scan(path)
    t1 = time.perf_counter()
    scan = prepare_scan(raw)
    t2 = time.perf_counter()
    res = find_landmarks(scan)
    t3 = time.perf_counter()
    out = {"load": t1 - t0, "frame": t2 - t1}
    out.update(res.timings)
    out["total"] = t3 - t0
    out["found"] = float(sum(l.found for l in res.landmarks.values()))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="12k,200k")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sizes = parse_sizes(args.sizes)
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            nv, med = median_runs(run_once, make_mesh(n, Path(tmp)), args.repeat)
            stages = "  ".join(f"{k} {v:.3f}" for k, v in med.items() if k not in ("total", "found"))
            print(f"{nv:>8} vertices: total {med['total']:.3f} s ({int(med['found'])}/26 found)  |  {stages}")


if __name__ == "__main__":
    main()
