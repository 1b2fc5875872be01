#!/usr/bin/env python3
"""Write the template torso that ``landmarks.torso_template`` ships: the
parametric torso of the bundled average sample body (a generated anny
body, CC0 assets), 160 points a section, a row every 4 mm.

    python examples/make_template_torso.py [--out landmarks/templates/torso_average.json.gz]
"""

from __future__ import annotations

import argparse
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "landmarks" / "templates" / "torso_average.json.gz"))
    args = ap.parse_args()
    from dataclasses import replace

    import scanblock
    from landmarks.torso_scan import torso_from_result
    from landmarks.torso_template import write_template

    scan = scanblock.prepare_scan(ROOT / "examples" / "data" / "female_average.ply")
    result = scanblock.find_landmarks(scan)
    torso = torso_from_result(result, scanblock.measure(result), n_points=160, row_mm=4.0)
    write_template(replace(torso, source="female_average.ply (scanblock sample)"), scan.stature, args.out)
    print(f"wrote {args.out} ({Path(args.out).stat().st_size // 1024} KB)")


if __name__ == "__main__":
    main()
