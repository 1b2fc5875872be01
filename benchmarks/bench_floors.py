"""The time no code of ours can save: the libraries' imports, and decimation.

1. The modules ``scanblock run`` ends up importing (third-party and standard
   library alike, everything in ``sys.modules`` after a run on the bundled
   sample that is not scanblock's own) are imported again in a fresh process,
   in the order the run first imported them: that is the run's import floor.
   The same for ``scanblock landmarks`` (what a landmark run imports).  Each
   floor is the best of ``--repeat`` fresh processes, the interpreter's own
   start-up (``python -c pass``) taken off.
2. With ``--decimate SCAN``, the fast quadric decimators (fast-simplification,
   and pyfqmr if installed) bring that scan down to ``--target`` vertices: the
   cost of "decimate a 2M scan to the density the method needs".

    python benchmarks/bench_floors.py [--repeat 3] [--decimate big.ply --target 200000] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SAMPLE = HERE.parent / "examples" / "data" / "female_average.ply"
OURS = ("scanblock", "surfacing", "landmarks", "patterns")

_COLLECT = """
import json, sys
before = set(sys.modules)
from scanblock.cli import main
main({argv!r})
mods = [m for m in sys.modules if m not in before and m.split('.')[0] not in {ours!r}]
print(json.dumps(mods))
"""

_IMPORT = """
import importlib, json, sys, time
mods = json.loads(sys.argv[1])
t = time.perf_counter()
failed = 0
for m in mods:
    if m not in sys.modules:
        try:
            importlib.import_module(m)
        except Exception:
            failed += 1
print(json.dumps({"s": time.perf_counter() - t, "failed": failed}))
"""


def _python(code: str, *args: str) -> str:
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, check=True).stdout


def modules_of(argv: list[str]) -> list[str]:
    """The modules (not ours) a scanblock command imports, in first-import order."""
    out = _python(_COLLECT.format(argv=argv, ours=OURS))
    return json.loads(out.strip().splitlines()[-1])


def import_floor(mods: list[str], repeat: int) -> tuple[float, int]:
    """Best seconds of importing ``mods`` in a fresh process (and how many failed)."""
    best, failed = float("inf"), 0
    for _ in range(repeat):
        r = json.loads(_python(_IMPORT, json.dumps(mods)))
        best, failed = min(best, r["s"]), r["failed"]
    return best, failed


def startup(repeat: int) -> float:
    """Best wall seconds of ``python -c pass``."""
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", "pass"], check=True)
        best = min(best, time.perf_counter() - t)
    return best


def decimate(path: str, target: int) -> list[tuple[str, float, int]]:
    """(decimator, seconds, vertices after) for each decimator installed."""
    import numpy as np
    import trimesh

    m = trimesh.load(path, process=False)
    v, f = np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces)
    out = []
    try:
        import fast_simplification

        t = time.perf_counter()
        v2, _ = fast_simplification.simplify(v, f, 1.0 - target / len(v))
        out.append(("fast-simplification", time.perf_counter() - t, len(v2)))
    except ImportError:
        pass
    try:
        import pyfqmr

        s = pyfqmr.Simplify()
        s.setMesh(v, f)
        t = time.perf_counter()
        # its target counts triangles (about twice the vertices); 7 is its default aggressiveness
        s.simplify_mesh(target_count=2 * target, aggressiveness=7, preserve_border=True, verbose=False)
        out.append(("pyfqmr", time.perf_counter() - t, len(s.getMesh()[0])))
    except ImportError:
        pass
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--decimate", help="a large scan to decimate")
    ap.add_argument("--target", type=int, default=200_000, help="vertices after decimation")
    ap.add_argument("--out", help="write the tables as Markdown here")
    a = ap.parse_args()
    base = startup(a.repeat)
    lines = ["| command | modules imported (not scanblock's) | import floor |", "| --- | --- | --- |"]
    with tempfile.TemporaryDirectory() as tmp:
        for name, argv in (("scanblock run", ["run", str(SAMPLE), "--out", str(Path(tmp) / "run")]),
                           ("scanblock landmarks", ["landmarks", str(SAMPLE), "--json", str(Path(tmp) / "lm.json")])):
            mods = modules_of(argv)
            s, failed = import_floor(mods, a.repeat)
            note = f" ({failed} not importable alone)" if failed else ""
            lines.append(f"| `{name}` | {len(mods)}{note} | {s:.2f} s |")
    lines.append("")
    lines.append(f"Interpreter start-up (`python -c pass`): {base:.3f} s, not included above.")
    if a.decimate:
        lines += ["", f"Decimating {Path(a.decimate).name} to about {a.target:,} vertices:", "",
                  "| decimator | seconds | vertices after |", "| --- | --- | --- |"]
        for name, s, n in decimate(a.decimate, a.target):
            lines.append(f"| {name} | {s:.2f} s | {n:,} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.out:
        Path(a.out).write_text(text)


if __name__ == "__main__":
    main()
