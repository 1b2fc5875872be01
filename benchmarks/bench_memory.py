"""Peak memory of ``scanblock landmarks`` and ``scanblock run`` on large scans.

The bundled average sample is subdivided (Loop subdivision, as in
``bench_sections.py``) past each ``--sizes`` value and simplified to it (quadric
decimation, ``pip install fast-simplification``), and written as binary PLY; each command runs in a fresh process and its peak resident memory
(``ru_maxrss`` of the child) and wall time are printed.  Targets (issue #18): a
2M-vertex scan under 1.2 GB for ``landmarks`` and under 2 GB for ``run``.

    python benchmarks/bench_memory.py [--sizes 1M,2M] [--commands landmarks,run]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_sections import make_mesh_apart, parse_sizes

TARGET_MB = {"landmarks": 1200, "run": 2000}


def peak_of(cmd: list[str]) -> tuple[float, float, int]:
    """(peak resident MB, seconds, exit status) of ``cmd`` run on its own:
    a forked helper runs it, so the peak is that command's, plus the pages of this
    process that the fork copies (keep it small: :func:`make_mesh_apart`)."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the helper: run the command, report its children's peak
        os.close(r)
        t0 = time.perf_counter()
        rc = subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        dt = time.perf_counter() - t0
        kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        os.write(w, f"{kb} {dt} {rc}".encode())
        os._exit(0)
    os.close(w)
    text = os.read(r, 200).decode()
    os.waitpid(pid, 0)
    kb, dt, rc = text.split()
    return int(kb) / 1024.0, float(dt), int(rc)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="1M,2M")
    ap.add_argument("--commands", default="landmarks,run")
    args = ap.parse_args()
    exe = [sys.executable, "-m", "scanblock"]
    with tempfile.TemporaryDirectory() as tmp:
        for n in parse_sizes(args.sizes):
            path = make_mesh_apart(n, Path(tmp))  # this process stays small: see peak_of
            nv = int(path.stem.split("_")[1])
            for c in args.commands.split(","):
                out = Path(tmp) / f"out_{nv}_{c}"
                cmd = exe + (["landmarks", str(path), "--json", str(out) + ".json"] if c == "landmarks"
                             else ["run", str(path), "--out", str(out)])
                mb, dt, rc = peak_of(cmd)
                verdict = "ok" if mb < TARGET_MB[c] else "OVER"
                print(f"{nv:>9} vertices  {c:9s}  peak {mb:7.0f} MB  (target {TARGET_MB[c]} MB at 2M: {verdict})"
                      f"  {dt:6.1f} s  exit {rc}", flush=True)


if __name__ == "__main__":
    main()
