"""Speed of the landmark stage on one core: all 26 landmark points of a scan,
loading and sections included, per stage (median of ``--repeat`` runs).

Target (issue #3): under 2 s at 200k vertices.

    python benchmarks/bench_landmarks.py [--sizes 12k,200k] [--repeat 3]
"""

from __future__ import annotations

import time
from pathlib import Path

from bench_sections import sized_runs, timed_scan
from landmarks import find_landmarks


def run_once(path: Path) -> dict[str, float]:
    scan, t0, t1, t2 = timed_scan(path)
    res = find_landmarks(scan)
    t3 = time.perf_counter()
    out = {"load": t1 - t0, "frame": t2 - t1}
    out.update(res.timings)
    out["total"] = t3 - t0
    out["found"] = float(sum(l.found for l in res.landmarks.values()))
    return out


def main() -> None:
    for nv, med in sized_runs(run_once, __doc__, "12k,200k", 3):
        stages = "  ".join(f"{k} {v:.3f}" for k, v in med.items() if k not in ("total", "found"))
        print(f"{nv:>8} vertices: total {med['total']:.3f} s ({int(med['found'])}/26 found)  |  {stages}")


if __name__ == "__main__":
    main()
